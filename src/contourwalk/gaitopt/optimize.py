"""The gait optimizer and the gait check (Sec. VI.A): Bezier walking patterns phi(theta) whose
zero-error manifold is hybrid invariant (Theorem 2, A1-A3) as far as this model allows.

Reading of Theorem 2 in this code (docs/gait.md has the derivation and the numbers):

- q* is the manifold configuration at theta* in left stance with y_st = -y_std, y_std = phi_5(theta*):
  the inverse map D of eq. (16).  q̇⁻ is the manifold velocity there with θ̇ = 1 (it is linear in θ̇).
- The impact is :func:`contourwalk.model.impact.rigid_impact` with the right foot landing flat (6-D); the
  swap makes the right leg the stance leg with (x_st, y_st) = the landing sole's position.
- A1: the right-stance outputs vanish at q*.  With phi_1..3 = 0 this fixes a_0 from a_M:
  theta_0 = -phi_4(theta*), phi_4(theta_0) = -theta*, phi_5(theta_0) = phi_5(theta*), phi_6(theta_0) = 0,
  phi_7(theta_0) = phi_7(theta*).  Imposed exactly by elimination.
- A2: θ̇⁺ = θ̇⁻.  A3: every right-stance output rate vanishes after the impact.  The rates of
  x_h2sw, y_h2sw, z_sw, z_h are absorbed exactly by a_1 (phi'(theta_0)).  The other rows (A2, y_h, q9,
  theta_rh, theta_ph, and this model's two swing-foot tilt outputs) change only through the landing
  foot's velocity v = (v_x, v_y, v_z) (its yaw rate is identically zero: no hip yaw joints), linearly.
  The optimizer makes A2 and the contour row (y_h) exact with (v_x, v_y), i.e. with phi_4'(theta*)
  and phi_5'(theta*); with the landing foot under its hip (y_std = -w/2) the q9 and theta_ph rows
  then vanish too.  theta_rh cannot vanish with v_z < 0 (eq. 3): it is bounded (``bounded_max``) and
  minimized by the choice of the impact configuration and the touchdown slope.  The tilt rows
  (MuJoCo's addition) are reported.

Decision variables (left stance, order M >= 4): theta*, theta_0, z_h(theta*), the touchdown slope
dz_sw/dtheta(theta*), dz_h/dtheta(theta*), and the interior coefficients a_2 .. a_{M-2} of the rows
x_h2sw, y_h2sw, z_sw, z_h.  a_0, a_1, a_{M-1}, a_M follow from A1, A3, A2 + the y_h row, and the
impact configuration.  Cost: the integral of squared hinge torque per metre walked at the
nominal speed (relative to the initial guess's) plus a weighted curvature of the pattern.  Solver:
SLSQP (scipy) from the documented initial guess, with finite-difference gradients of the cost and
all constraints computed in one pass.

``optimize_main(argv)`` and ``check_main(argv)`` are the ``contourwalk gait optimize|check`` commands.
"""

from __future__ import annotations

import dataclasses
import sys
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
import scipy.linalg as sla
from scipy.optimize import minimize

from contourwalk.config.atomic import atomic_write
from contourwalk.config.errors import ConfigError
from contourwalk.config.schema import OptimizerFile, validate
from contourwalk.config.yamlio import load_yaml
from contourwalk.control.gait import GAIT_DIR, MIRROR_ROW, Gait, GaitFamily, load_gait_or_family, resolve_gait_path
from contourwalk.control.outputs import OUTPUT_NAMES, FootTilt, JointAngle, PointCoordinate, pattern_quantities
from contourwalk.model import foot
from contourwalk.model.biped import HINGES, PAPER, Biped, ModelParams, other
from contourwalk.model.coords import inverse_map, qpos_from_paper
from contourwalk.model.impact import cop_margin, rigid_impact, sole_corners
from contourwalk.model.kinematics import Kinematics

DEFAULT_CONFIG = GAIT_DIR / "optimize.yaml"
DEFAULT_OUT = GAIT_DIR / "default.yaml"

# rows of the 11 outputs (eq. 11 + swing tilt) as indices into OUTPUT_NAMES
PAPER_ROWS = tuple(range(9))
TILT_ROWS = (9, 10)
ABSORBED_ROWS = (5, 6, 7, 8)  # x_h2sw, y_h2sw, z_sw, z_h: absorbed by a_1
EXACT_ROWS = (0, 1)  # A2 (x_h - s_d rate) and the contour rate y_h: exact through phi_4', phi_5'(theta*)
SAGITTAL_ROWS = (2, 4)  # q9, theta_ph: vanish with EXACT_ROWS when y_std = -w/2, else bounded
BOUNDED_ROWS = (3,)  # theta_rh: the impact cannot zero it with v_z < 0 (docs/gait.md)
SMOOTH_ROWS = ("x_h2sw", "y_h2sw", "z_sw", "z_h")  # (+ the sway sigma, weight ``sway_smoothness``)
FINE_GRID = 81  # phase samples for the cheap kinematic constraints (clearance, leg extension)

# ----------------------------------------------------------------------------------- configuration


_F = OptimizerFile()  # the defaults, from the schema (contourwalk.config.schema.OptimizerFile)


@dataclass
class OptimizerConfig:
    """Settings of ``gait optimize`` and the bounds ``gait check`` holds a gait to (optimize.yaml), flattened;
    keys, meaning and defaults: :class:`contourwalk.config.schema.OptimizerFile`."""

    name: str = _F.name
    order: int = _F.order
    y_std: float = _F.y_std  # m, phi_5(theta*): the landing foot's lateral offset from the hip
    grid: int = _F.grid
    nominal_speed: float = _F.nominal_speed  # m/s
    speeds: tuple[float, float] = tuple(_F.speeds)  # m/s, ṡ_d range for the contact constraints
    accelerations: tuple[float, float] = tuple(_F.accelerations)  # m/s², s̈_d range
    support: str = _F.support
    # the sway (docs/ground.md): sigma(theta), the landing foot at y_land, the feet's lateral gap
    sway: bool = _F.sway
    y_land: float = _F.y_land
    sway_max: float = _F.sway_max
    sway_end: tuple[float, float] = tuple(_F.sway_end)
    sway_smoothness: float = _F.sway_smoothness
    feet_gap_min: float = _F.feet_gap_min
    lift_tol: float = _F.lift_tol
    continuation: tuple[float, ...] = tuple(_F.continuation)
    family: tuple[float, ...] = tuple(_F.family)
    step_time: float = _F.step_time
    step_min: float = _F.step_min
    # bounds of the decision variables
    theta_end: tuple[float, float] = tuple(_F.bounds.theta_end)
    theta0: tuple[float, float] = tuple(_F.bounds.theta0)
    z_h: tuple[float, float] = tuple(_F.bounds.z_h)
    touchdown_slope: tuple[float, float] = tuple(_F.bounds.touchdown_slope)
    hip_slope: tuple[float, float] = tuple(_F.bounds.hip_slope)
    step_length: tuple[float, float] = tuple(_F.bounds.step_length)
    # constraints
    clearance: float = _F.constraints.clearance
    knee_min: float = _F.constraints.knee_min
    joint_margin: float = _F.constraints.joint_margin
    normal_force_min: float = _F.constraints.normal_force_min
    mu_margin: float = _F.constraints.mu_margin
    cop_min: float = _F.constraints.cop_min
    bounded_max: float = _F.constraints.bounded_max
    equality_tol: float = _F.constraints.equality_tol
    condition_max: float = _F.constraints.condition_max
    # weights of the rows SMOOTH_ROWS
    smoothness: tuple[float, float, float, float] = tuple(getattr(_F.smoothness, r) for r in SMOOTH_ROWS)
    # initial guess
    init_theta_end: float = _F.initial.theta_end
    init_theta0: float = _F.initial.theta0
    init_z_h: float = _F.initial.z_h
    init_clearance: float = _F.initial.clearance
    init_touchdown_slope: float = _F.initial.touchdown_slope
    # solver
    maxiter: int = _F.solver.maxiter
    ftol: float = _F.solver.ftol
    fd_step: float = _F.solver.fd_step
    model: dict = field(default_factory=dict)  # ModelParams overrides
    source: str | None = None

    def biped(self) -> Biped:
        return Biped(ModelParams(**self.model) if self.model else ModelParams(), support=self.support)

    @classmethod
    def from_file(cls, f: OptimizerFile, source: str | None = None) -> OptimizerConfig:
        """The flattened settings of a validated optimizer file."""
        kw: dict = {"source": source, "name": f.name, "order": f.order, "y_std": f.y_std, "grid": f.grid,
                    "nominal_speed": f.nominal_speed, "speeds": tuple(f.speeds),
                    "accelerations": tuple(f.accelerations), "support": f.support, "sway": f.sway,
                    "y_land": f.y_land, "sway_max": f.sway_max, "sway_end": tuple(f.sway_end),
                    "sway_smoothness": f.sway_smoothness, "feet_gap_min": f.feet_gap_min, "lift_tol": f.lift_tol,
                    "continuation": tuple(f.continuation), "family": tuple(f.family),
                    "step_time": f.step_time, "step_min": f.step_min}
        kw.update({k: tuple(v) for k, v in f.bounds.model_dump().items()})
        kw.update(f.constraints.model_dump())
        kw.update({f"init_{k}": v for k, v in f.initial.model_dump().items()})
        kw.update(f.solver.model_dump())
        kw["smoothness"] = tuple(getattr(f.smoothness, r) for r in SMOOTH_ROWS)
        model = {} if f.model is None else f.model.model_dump(exclude_unset=True)
        model = {k: tuple(v) if isinstance(v, list) else v for k, v in model.items()}
        ModelParams(**model).validate(source)
        kw["model"] = model
        return cls(**kw)

    @classmethod
    def load(cls, path: str | Path | None) -> OptimizerConfig:
        if path is None:
            path = DEFAULT_CONFIG
            if not Path(path).exists():
                return cls()
        return cls.from_file(validate(OptimizerFile, load_yaml(path), str(path)), str(path))


# ----------------------------------------------------------------------------------- model pieces


class _Rows:
    """The 11 raw quantities of one stance leg: x_h, y_h, h_c (eq. 8), swing sole normal (n_x, n_y).

    ``jac(kin)`` returns values (11,), Jacobian (11, nv) and drift (11,) (ḧ = J q̈ + drift).
    """

    def __init__(self, biped: Biped, data: mujoco.MjData, stance: str):
        self.q = ([PointCoordinate("hip", 0), PointCoordinate("hip", 1)] + pattern_quantities(biped, stance)
                  + [FootTilt(other(stance), 0), FootTilt(other(stance), 1)])
        for q in self.q:
            if isinstance(q, JointAngle):
                q.bind(data)
        n = len(self.q)
        self.v, self.J, self.d = np.zeros(n), np.zeros((n, biped.nv)), np.zeros(n)

    def jac(self, kin: Kinematics):
        for i, q in enumerate(self.q):
            self.v[i], self.J[i], self.d[i] = q.evaluate(kin)
        return self.v, self.J, self.d


class GaitModel:
    """What the optimizer and the check evaluate on one biped: manifold configurations, velocities,
    torques and ground wrenches along a step, and the impact at its end.  Reuses one MjData."""

    def __init__(self, biped: Biped):
        self.biped = biped
        self.m = biped.model
        self.data = mujoco.MjData(self.m)
        self.kin = Kinematics(biped)
        self.rows = {s: _Rows(biped, self.data, s) for s in ("L", "R")}
        self.M = np.zeros((biped.nv, biped.nv))
        self.weight = biped.total_mass * biped.params.gravity
        self._hinge_adr = np.array([biped.qadr[n] for n in HINGES])
        jid = [mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in HINGES]
        self.ranges = self.m.jnt_range[jid].copy()
        self.knee_adr = [biped.qadr["knee_L"], biped.qadr["knee_R"]]

    # -------------------------------------------------------------- configuration (inverse map D)
    def configuration(self, theta: float, y_st: float, phi: np.ndarray, stance: str = "L",
                      sigma: float = 0.0) -> np.ndarray:
        """qpos of D(theta, sigma - y_st, phi) (eq. 16, the library's inverse map) with the stance sole
        flat at (0, y_st) and the swing sole level.  phi_1..3 are taken as zero; a leg out of reach is
        pulled straight (the optimizer's line searches meet such points)."""
        hc = np.array(phi, dtype=float)
        hc[:3] = 0.0
        q = inverse_map(self.biped, theta, sigma - y_st, hc, stance, clip=True)
        return qpos_from_paper(self.biped, q, stance, (0.0, y_st), self.data)

    # -------------------------------------------------------------- velocity and dynamics on the manifold
    def _velocity_matrix(self, stance: str):
        """[J_st; J_rows] (17 x nv) at the current configuration (qvel = 0), and the rows' values."""
        d = self.data
        d.qvel[:] = 0.0
        mujoco.mj_forward(self.m, d)
        kin = self.kin.update(d)
        Jst, _ = kin.foot_jacobian(stance)
        v, J, _ = self.rows[stance].jac(kin)
        return np.vstack([Jst, J]), v.copy()

    def step_point(self, qpos: np.ndarray, dphi: np.ndarray, ddphi: np.ndarray, stance: str = "L",
                   dsig: float = 0.0, ddsig: float = 0.0) -> dict:
        """Manifold quantities at one phase: q' = dq/dtheta, and the hinge torques u and the stance
        wrench as u = u_g + θ̈ u_a + θ̇² u_b (likewise the wrench), from three terms of M q̈ + bias.
        dsig, ddsig: the sway's dsigma/dtheta, d2sigma/dtheta2 (ẏ_h = sigma' θ̇)."""
        d = self.data
        d.qpos[:] = qpos
        A, vals = self._velocity_matrix(stance)
        mujoco.mj_fullM(self.m, d, self.M)
        g = d.qfrc_bias.copy()  # qvel = 0: gravity only
        Jst = A[:6].copy()
        lu, piv = sla.lu_factor(A, check_finite=False)
        rhs = np.zeros(17)
        rhs[6] = 1.0  # ẋ_h = θ̇ = 1
        rhs[7] = dsig  # ẏ_h = sigma' θ̇
        rhs[11:15] = dphi[3:7]  # ḣ_c = phi' θ̇ (rows 3..6; rows 0..2 of phi are zero)
        qp = sla.lu_solve((lu, piv), rhs, check_finite=False)
        d.qvel[:] = qp
        mujoco.mj_forward(self.m, d)
        kin = self.kin.update(d)
        _, dst = kin.foot_jacobian(stance)
        _, _, drift = self.rows[stance].jac(kin)
        acc = np.zeros(17)
        acc[:6] = -dst
        acc[6:] = -drift
        acc[11:15] += ddphi[3:7]
        acc[7] += ddsig
        qpp_b = sla.lu_solve((lu, piv), acc, check_finite=False)
        c = d.qfrc_bias - g
        tau = np.stack([g, self.M @ qp, self.M @ qpp_b + c])  # (3, nv): gravity, θ̈, θ̇²
        JbT = Jst[:, :6].T
        lam = sla.solve(JbT, tau[:, :6].T, check_finite=False).T  # (3, 6)
        u = tau[:, 6:] - lam @ Jst[:, 6:]
        return {"qpos": qpos, "qdot": qp, "u": u, "wrench": lam, "A": A, "values": vals}

    # -------------------------------------------------------------- impact
    def impact_map(self, qpos: np.ndarray, stance: str = "L") -> dict:
        """The impact at a touchdown configuration as affine maps of phi'(theta*) (rows 3..6) and the
        sway's sigma'(theta*) (column 5): q̇⁻ = v0 + V [dphi; dsigma] (θ̇⁻ = 1), and the new stance's raw
        row rates C q̇⁺ = r0 + R [dphi; dsigma]."""
        d = self.data
        new = other(stance)
        d.qpos[:] = qpos
        A, _ = self._velocity_matrix(stance)
        lu = sla.lu_factor(A, check_finite=False)
        rhs = np.zeros((17, 6))
        rhs[6, 0] = 1.0
        rhs[11:15, 1:5] = np.eye(4)
        rhs[7, 5] = 1.0  # ẏ_h = sigma' θ̇
        sol = sla.lu_solve(lu, rhs, check_finite=False)  # columns: v0, V
        mujoco.mj_fullM(self.m, d, self.M)
        kin = self.kin
        Jl, _ = kin.foot_jacobian(new)
        MiJ = sla.solve(self.M, Jl.T, assume_a="pos", check_finite=False)
        Lam = -sla.solve(Jl @ MiJ, Jl @ sol, check_finite=False)  # impulse per column
        post = sol + MiJ @ Lam
        _, C, _ = self.rows[new].jac(kin)
        rates = C @ post
        return {"v0": sol[:, 0], "V": sol[:, 1:], "r0": rates[:, 0], "R": rates[:, 1:], "foot_v": Jl @ sol}


# ----------------------------------------------------------------------------------- parametrization


class Parametrization:
    """Decision vector x <-> Gait, with A1, the absorbed A3 rows, A2 and the contour row eliminated.

    x = [theta*, theta_0, z_h*, dz_sw/dtheta(theta*), dz_h/dtheta(theta*), interior a_2..a_{M-2} of the
    rows x_h2sw, y_h2sw, z_sw, z_h (row-major)], and with a sway [sigma(theta*), dsigma/dtheta(theta*),
    interior a_2..a_{M-2} of sigma].  With a sway, A1 and A3 of the contour row y_h - sigma are absorbed
    by sigma's a_0, a_1 (like the rows 5..8), the landing foot's lateral velocity is zero
    (phi_5'(theta*) = -sigma'(theta*)) and A2 alone is solved with phi_4'(theta*).
    """

    ROWS = (3, 4, 5, 6)

    def __init__(self, cfg: OptimizerConfig, gm: GaitModel):
        self.cfg, self.gm = cfg, gm
        self.M = cfg.order
        self.n_int = self.M - 3  # a_2 .. a_{M-2}
        self.n = 5 + 4 * self.n_int + ((2 + self.n_int) if cfg.sway else 0)
        self._cache: dict = {}

    def bounds(self) -> list[tuple[float | None, float | None]]:
        c = self.cfg
        bnd = [c.theta_end, c.theta0, c.z_h, c.touchdown_slope, c.hip_slope]
        lim = {3: (-0.5, 0.5), 4: (-0.4, 0.0), 5: (0.0, 0.3), 6: (c.z_h[0] - 0.1, c.z_h[1] + 0.1)}
        for r in self.ROWS:
            bnd += [lim[r]] * self.n_int
        if c.sway:
            bnd += [tuple(c.sway_end), (-3.0, 3.0)] + [(-c.sway_max, c.sway_max)] * self.n_int
        return bnd

    def initial(self) -> np.ndarray:
        """The documented initial guess: x_h2sw linear from -theta* to -theta_0, the swing foot under its
        hip (y_h2sw = y_std), z_h constant, and a z_sw bump whose Bezier peak is ``init_clearance``;
        with a sway, sigma = 0 at both ends and a bump of 2 cm towards the stance foot."""
        c, M = self.cfg, self.M
        ks = np.arange(2, M - 1) / M
        x_int = -c.init_theta_end + ks * (c.init_theta_end - c.init_theta0)
        y_int = np.full(self.n_int, c.y_land if c.sway else c.y_std)
        # a symmetric bump: a_k = h * 4 s_k (1 - s_k) / peak factor so phi_6(0.5) ~ init_clearance
        z_int = 4 * ks * (1 - ks)
        from contourwalk.control.bezier import bernstein

        full = np.r_[0.0, 0.0, z_int, 0.0, 0.0]
        scale = c.init_clearance / float(full @ bernstein(M, 0.5))
        z_int = z_int * scale
        h_int = np.full(self.n_int, c.init_z_h)
        x = np.r_[c.init_theta_end, c.init_theta0, c.init_z_h, c.init_touchdown_slope, 0.0,
                  x_int, y_int, z_int, h_int]
        if c.sway:
            x = np.r_[x, 0.0, 0.0, 0.02 * z_int / max(float(z_int.max()), 1e-12)]
        return x

    def gait(self, x: np.ndarray) -> Gait:
        c, M, gm = self.cfg, self.M, self.gm
        th_end, th0, zh, sz, sh = x[:5]
        span = th_end - th0
        a = np.zeros((7, M + 1))
        sway = np.zeros(M + 1)
        k = 5 + 4 * self.n_int
        if c.sway:
            sig_end, dsig_end = x[k], x[k + 1]
            y5 = c.y_land - sig_end  # phi_5(theta*): the landing foot at y_land
            y5_0 = c.y_land + sig_end  # phi_5(theta_0): the old stance foot (at -y_land) from the hip (A1)
        else:
            sig_end = dsig_end = 0.0
            y5 = y5_0 = c.y_std
        aM = np.array([0, 0, 0, -th0, y5, 0.0, zh])
        a0 = np.array([0, 0, 0, -th_end, y5_0, 0.0, zh])  # A1
        key = (th_end, th0, zh, sig_end)
        imp = self._cache.get(key)
        if imp is None:
            qstar = gm.configuration(th_end, -(y5 + sig_end), aM, "L", sigma=sig_end)
            imp = gm.impact_map(qstar, "L")
            self._cache = {key: imp}  # the finite-difference sweeps reuse the last one
        r0, R = imp["r0"], imp["R"]
        fixed = np.array([sz, sh])
        if c.sway:
            # A2 exact with phi_4'(theta*); the landing foot's lateral velocity zero: phi_5' = -sigma'
            d5 = -dsig_end
            rest = R[0, 1] * d5 + R[0, 2:4] @ fixed + R[0, 4] * dsig_end
            dxy = np.array([(1.0 - r0[0] - rest) / R[0, 0], d5])
        else:
            # A2 and the contour row exact: rows 0, 1 of r0 + R dphi = [1, 0] for (phi_4', phi_5'), given phi_6', phi_7'
            rhs = np.array([1.0, 0.0]) - r0[:2] - R[:2, 2:4] @ fixed
            dxy = np.linalg.solve(R[:2, :2], rhs)
        dphi_end = np.r_[dxy, fixed]
        rates = r0 + R[:, :4] @ dphi_end + R[:, 4] * dsig_end  # new-stance raw rates per unit θ̇⁻; rates[0] = θ̇⁺
        dphi0_R = rates[2 + np.array(self.ROWS)] / rates[0]  # phi_R'(theta_0), rows 3..6
        dphi0_L = dphi0_R.copy()
        dphi0_L[MIRROR_ROW - 3] *= -1.0
        a[:, 0], a[:, M] = a0, aM
        a[3:7, M - 1] = aM[3:7] - dphi_end * span / M
        a[3:7, 1] = a0[3:7] + dphi0_L * span / M
        j = 5
        for r in self.ROWS:
            a[r, 2:M - 1] = x[j:j + self.n_int]
            j += self.n_int
        if c.sway:
            # A1, A3 of the contour row: sigma_R(theta_0) = y_h at q* and sigma_R'(theta_0) = ẏ_h⁺ / θ̇⁺,
            # sigma_L = -sigma_R
            sway[M], sway[M - 1] = sig_end, sig_end - dsig_end * span / M
            sway[0] = -sig_end
            sway[1] = sway[0] - (rates[1] / rates[0]) * span / M
            sway[2:M - 1] = x[k + 2:k + 2 + self.n_int]
        return Gait(a, th0, th_end, name=c.name, sway=sway, support=c.support)


# ----------------------------------------------------------------------------------- evaluation


@dataclass
class Residual:
    """One named residual or margin of ``gait check``."""

    name: str
    value: float
    bound: str  # e.g. "<= 1e-08", ">= 0.04", "report"
    ok: bool
    unit: str = ""
    note: str = ""


_FINE: dict[int, tuple[np.ndarray, np.ndarray]] = {}


def _fine_basis(M: int) -> tuple[np.ndarray, np.ndarray]:
    """The fine phase grid s (FINE_GRID,) and its Bernstein basis matrix (FINE_GRID, M+1)."""
    if M not in _FINE:
        from contourwalk.control.bezier import bernstein

        s = np.linspace(0.0, 1.0, FINE_GRID)
        _FINE[M] = (s, np.array([bernstein(M, si) for si in s]))
    return _FINE[M]


def _leg_extensions(theta: np.ndarray, y_st: float, phi: np.ndarray, thk: float,
                    sigma: np.ndarray | float = 0.0) -> np.ndarray:
    """|hip joint - ankle| (m) of the stance and swing legs (left stance) along the phase, (n, 2):
    smooth in phi, so the knee constraint is ``D_max(knee_min) - extension >= 0``."""
    w = PAPER["w"]
    d_st = np.stack([-theta, y_st - sigma - w / 2 + 0.0 * theta, thk - phi[:, 6]], axis=1)
    d_sw = np.stack([phi[:, 3], phi[:, 4] + w / 2, phi[:, 5] + thk - phi[:, 6]], axis=1)
    return np.stack([np.linalg.norm(d_st, axis=1), np.linalg.norm(d_sw, axis=1)], axis=1)


def _profile(s: np.ndarray) -> np.ndarray:
    """The clearance profile z_sw(s) >= clearance (4 s (1 - s))² (1 at mid-step, 0.56 at s = 1/4)."""
    return (4.0 * s * (1.0 - s)) ** 2


def _corners_box(cfg: OptimizerConfig) -> list[tuple[float, float]]:
    """(θ̇², θ̈) at the corners of the speed x acceleration box: the contact constraints are affine
    (normal force, centre of pressure) or convex (friction cone) in these, so corners suffice."""
    return [(v * v, a) for v in cfg.speeds for a in cfg.accelerations]


class Evaluator:
    """Residuals, margins and cost of a gait (any gait, not only the optimizer's)."""

    def __init__(self, cfg: OptimizerConfig, biped: Biped | None = None):
        self.cfg = cfg
        self.biped = biped if biped is not None else cfg.biped()
        self.gm = GaitModel(self.biped)
        self._core_cache: dict = {}

    # -------------------------------------------------------------- along the step
    def step(self, gait: Gait, grid: int | None = None) -> dict:
        cfg, gm = self.cfg, self.gm
        n = grid or cfg.grid
        phi, sig = gait.phi("L"), gait.sigma("L")
        y_st = -gait.y_land
        s = np.linspace(0.0, 1.0, n)
        thetas = gait.theta0 + s * gait.step_length
        pts = []
        for th in thetas:
            p, dp, ddp = phi.all(th)
            sg, dsg, ddsg = (float(v[0]) for v in sig.all(th))
            qpos = gm.configuration(th, y_st, p, "L", sigma=sg)
            pt = gm.step_point(qpos, dp, ddp, "L", dsig=dsg, ddsig=ddsg)
            pt["theta"], pt["phi"], pt["sigma"] = th, p, sg
            pts.append(pt)
        return {"s": s, "theta": thetas, "points": pts}

    def step_measures(self, gait: Gait, st: dict) -> dict:
        """Vectors of constraint margins (>= 0 is satisfied) and the cost from step()."""
        cfg, b, gm = self.cfg, self.biped, self.gm
        pts = st["points"]
        l1, l2 = PAPER["l1"], PAPER["l2"]
        D_max = np.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * np.cos(cfg.knee_min))
        v2 = cfg.nominal_speed**2
        U = np.array([p["u"][0] + v2 * p["u"][2] for p in pts])  # (n, 11) torques at the nominal speed
        usq = np.sum(U * U, axis=1)
        # ∫|u|² dt over a step / step length = mean over the phase of |u|² / θ̇ (trapezoid in theta)
        cost = float(np.trapezoid(usq, st["theta"]) / gait.step_length / cfg.nominal_speed)
        # clearance and leg extension are cheap (no dynamics): on a fine phase grid
        sf, B = _fine_basis(gait.order)
        phi = gait.phi("L")
        pf = B @ gait.a.T  # (FINE_GRID, 7): phi on the fine grid
        ext = _leg_extensions(gait.theta0 + sf * gait.step_length, -gait.y_land, pf, b.params.foot_thickness,
                              sigma=B @ gait.sway)
        knee_margin = (D_max - ext).ravel()  # leg extension below the knee_min extension
        q = np.array([p["qpos"][gm._hinge_adr] for p in pts])
        lim = np.concatenate([(q - gm.ranges[:, 0] - cfg.joint_margin).ravel(),
                              (gm.ranges[:, 1] - cfg.joint_margin - q).ravel()])
        mu = b.params.friction - cfg.mu_margin
        fmin = cfg.normal_force_min * gm.weight
        nf, fr, cop = [], [], []
        for p in pts:
            W = p["wrench"]
            for v2c, acc in _corners_box(cfg):
                w = W[0] + acc * W[1] + v2c * W[2]
                F, T = w[:3], w[3:]
                nf.append(F[2] - fmin)
                fr.append(mu * F[2] - np.hypot(F[0], F[1]))
                cop += list(foot.edge_distances(b.params, "L", foot.cop_from_wrench(F, T)))
        z = pf[:, 5]
        mid = float(phi(gait.theta0 + 0.5 * gait.step_length)[5])
        # lateral gap between the soles' edges (left stance at y_st = -y_land, the swing sole at sigma + phi_5)
        gap = (-gait.y_land - (B @ gait.sway) - pf[:, 4] - 2 * b.params.foot_inset - b.params.foot_width)
        return {"cost": cost, "U": U, "knee": knee_margin, "limits": lim, "normal": np.array(nf),
                "friction": np.array(fr), "cop": np.array(cop), "z_sw": z, "s_fine": sf, "mid": mid, "gap": gap}

    # -------------------------------------------------------------- impact
    def impact(self, gait: Gait) -> dict:
        """Theorem 2 at the gait's touchdown: q*, q̇⁻ (θ̇⁻ = 1), the rigid impact, and the new stance's
        output values (A1) and rates (A2, A3) per unit θ̇⁻."""
        M = gait.order
        phiL, phiR = gait.phi("L"), gait.phi("R")
        key = (gait.theta0, gait.theta_end, gait.a[:, M].tobytes(), gait.a[:, M - 1].tobytes(),
               gait.sway[M - 1:].tobytes())
        core = self._core_cache.get(key)
        if core is None:
            core = self._impact_core(gait)
            self._core_cache = {key: core}  # the finite-difference sweeps reuse the last one
        vals, rates = core["vals"], core["rates"]
        pR, dpR, _ = phiR.all(core["theta_plus"])
        y_val = np.zeros(11)
        y_val[0] = 0.0  # x_h - s_d: neither x_h nor s_d jumps at an impact
        sR, dsR = float(gait.sigma("R")(core["theta_plus"])[0]), float(gait.sigma("R").d(core["theta_plus"])[0])
        y_val[1] = vals[1] - sR  # y_h - sigma_R(theta+)
        y_val[2:9] = vals[2:9] - pR
        y_val[9:] = vals[9:]
        thd_pre = 1.0
        thd_post = rates[0]
        ydot = np.zeros(11)
        ydot[0] = thd_post - thd_pre  # ẋ_h⁺ - ṡ_d (ṡ_d = θ̇⁻)
        ydot[1] = rates[1] - dsR * thd_post
        ydot[2:9] = rates[2:9] - dpR * thd_post
        ydot[9:] = rates[9:]
        out = dict(core)
        out.update({"A1": y_val, "A3": ydot, "A2": thd_post / thd_pre - 1.0,
                    "dz_start": float(phiL.d(gait.theta0)[5])})
        return out

    def _impact_core(self, gait: Gait) -> dict:
        """The part of :meth:`impact` that depends only on phi(theta*) and phi'(theta*)."""
        gm, b = self.gm, self.biped
        th_end = gait.theta_end
        p, dp, _ = gait.phi("L").all(th_end)
        sg, dsg = float(gait.sway[-1]), float(gait.sigma("L").d(th_end)[0])
        y_st = -gait.y_land
        qstar = gm.configuration(th_end, y_st, p, "L", sigma=sg)
        imp = gm.impact_map(qstar, "L")
        dpe = np.r_[dp[3:7], dsg]
        qd_pre = imp["v0"] + imp["V"] @ dpe
        d = gm.data
        d.qpos[:] = qstar
        d.qvel[:] = qd_pre
        mujoco.mj_forward(b.model, d)
        kin = gm.kin.update(d)
        # eq. (16): the left-stance quantities at q* against their targets
        valsL, _, _ = gm.rows["L"].jac(kin)
        target16 = np.r_[th_end, sg - y_st, p]
        got16 = valsL[:9].copy()
        got16[1] -= y_st  # ȳ_h = y_h - y_st
        eq16 = np.abs(got16 - target16)
        res = rigid_impact(b, d, "R", kin=kin)
        # swap: right stance with (x_st, y_st) = the landing sole's position
        sole = d.site_xpos[b.sole["R"]].copy()
        knees = d.qpos[gm.knee_adr].copy()  # knee flexion at q*: the IK branch of D is unique in Q
        d.qvel[:] = res.qvel_post
        mujoco.mj_forward(b.model, d)
        kin = gm.kin.update(d)
        vals, J, _ = gm.rows["R"].jac(kin)
        vals = vals.copy()
        rates = J @ res.qvel_post
        # the old stance foot's sole corners after the impact (lift-off: none driven into the ground)
        Jp, Jr = np.zeros((3, b.nv)), np.zeros((3, b.nv))
        mujoco.mj_jacBody(b.model, d, Jp, Jr, b.foot["L"])
        vb, wb = Jp @ d.qvel, Jr @ d.qvel
        R = d.xmat[b.foot["L"]].reshape(3, 3)
        corner_vz = np.array([(vb + np.cross(wb, R @ c))[2] for c in sole_corners(b, "L")])
        return {"qstar": qstar, "qvel_pre": qd_pre, "result": res, "theta_plus": vals[0] - sole[0],
                "vals": vals, "rates": rates, "eq16": eq16, "knees": knees, "corner_vz": corner_vz,
                "dz_end": float(dp[5]), "z_end": float(p[5]),
                "foot_v": imp["foot_v"][:, 0] + imp["foot_v"][:, 1:] @ dpe}

    def impact_margins(self, imp: dict) -> dict:
        """Margins (>= 0 satisfied) of the impact map's own assumptions."""
        cfg, b = self.cfg, self.biped
        res = imp["result"]
        lam = res.impulse
        F, T = lam[:3], lam[3:]  # landing foot flat and facing +X: sole frame = world
        mu = b.params.friction - cfg.mu_margin
        Fz = np.r_[F[:2], F[2] if abs(F[2]) > 1e-12 else 1e-12]
        return {"normal": np.array([F[2]]), "friction": np.array([mu * F[2] - np.hypot(F[0], F[1])]),
                "cop": foot.edge_distances(b.params, "R", foot.cop_from_wrench(Fz, T)),
                "lift": imp["corner_vz"]}

    # -------------------------------------------------------------- the optimizer's vector
    def constraint_vector(self, gait: Gait, imp_map: dict | None = None) -> tuple[float, np.ndarray, dict]:
        """(cost, g >= 0, parts) for the optimizer: everything but the exact rows (eliminated)."""
        cfg = self.cfg
        st = self.step(gait)
        sm = self.step_measures(gait, st)
        imp = self.impact(gait)
        im = self.impact_margins(imp)
        A3 = imp["A3"]
        parts = {
            "step_length": np.array([gait.step_length - cfg.step_length[0], cfg.step_length[1] - gait.step_length]),
            "clearance.mid": np.array([sm["mid"] - cfg.clearance]),
            "clearance.profile": sm["z_sw"][1:-1] - cfg.clearance * _profile(sm["s_fine"][1:-1]),
            "clearance.coefficients": gait.a[5, 2:-2] - 1e-3,
            "knee": sm["knee"],
            "joint_limits": sm["limits"],
            "contact.normal_force": sm["normal"] / self.gm.weight,  # (scaled by the weight: SLSQP
            "contact.friction": sm["friction"] / self.gm.weight,  # needs constraints of one size)
            "impact.normal_impulse": im["normal"] - 1e-3,
            "impact.friction": im["friction"],
            "impact.cop": im["cop"],
            "impact.old_stance_lift": im["lift"] + cfg.lift_tol,
            "liftoff.slope": np.array([imp["dz_start"]]),
            "A3.bounded": np.r_[cfg.bounded_max - A3[list(BOUNDED_ROWS + SAGITTAL_ROWS)],
                                cfg.bounded_max + A3[list(BOUNDED_ROWS + SAGITTAL_ROWS)]],
        }
        if cfg.support == "contact":
            parts["contact.cop"] = sm["cop"] - cfg.cop_min
        if cfg.feet_gap_min > -1:
            parts["feet.lateral_gap"] = sm["gap"] - cfg.feet_gap_min
        g = np.concatenate(list(parts.values()))
        return sm["cost"], g, parts


# ----------------------------------------------------------------------------------- the check


def smoothness(gait: Gait, weights=(1.0, 1.0, 1.0, 1.0)) -> float:
    """S = sum over the rows x_h2sw, y_h2sw, z_sw, z_h of w_r ∫_0^1 (d²phi_r/ds²)² ds (m² w), exact by
    Gauss-Legendre quadrature (the integrand is a polynomial of degree 2(M-2))."""
    M = gait.order
    if M < 2:
        return 0.0
    x, w = np.polynomial.legendre.leggauss(M)
    s = 0.5 * (x + 1.0)
    bz = gait.phi("L")
    dd = np.array([bz.dda @ bz._basis(M - 2, si) for si in s])  # (n, 7): d²phi/ds²
    return float(0.5 * np.sum(w[:, None] * dd[:, 3:7] ** 2 * np.asarray(weights)[None, :]))


def sway_smoothness(gait: Gait) -> float:
    """∫_0^1 (d²sigma/ds²)² ds (m²) of the sway, exact by Gauss-Legendre quadrature."""
    M = gait.order
    x, w = np.polynomial.legendre.leggauss(max(M, 1))
    s = 0.5 * (x + 1.0)
    bz = gait.sigma("L")
    dd = np.array([float((bz.dda @ bz._basis(M - 2, si))[0]) for si in s])
    return float(0.5 * np.sum(w * dd**2))


def check(gait: Gait, cfg: OptimizerConfig, biped: Biped | None = None, fine: int = 41) -> list[Residual]:
    """Every residual and margin of a gait, named, each with its bound and whether it holds."""
    ev = Evaluator(cfg, biped)
    b = ev.biped
    tol = cfg.equality_tol
    out: list[Residual] = []

    def add(name, value, bound, ok, unit="", note=""):
        out.append(Residual(name, float(value), bound, bool(ok), unit, note))

    if gait.model_hash and gait.model_hash != b.hash():
        add("model_hash", 0.0, f"== {b.hash()}", False, note=f"gait made for model {gait.model_hash}")
    imp = ev.impact(gait)
    for i, nm in enumerate(OUTPUT_NAMES):
        unit = "rad" if nm in ("q9", "theta_rh", "theta_ph") else ("-" if i >= 9 else "m")
        tag = " (tilt, MuJoCo's addition)" if i >= 9 else ""
        add(f"A1[{nm}]", abs(imp["A1"][i]), f"<= {tol:g}", abs(imp["A1"][i]) <= tol, unit, tag.strip())
    add("A1[theta+ - theta0]", abs(imp["theta_plus"] - gait.theta0), f"<= {tol:g}",
        abs(imp["theta_plus"] - gait.theta0) <= tol, "m")
    add("A2[thetadot+/thetadot- - 1]", abs(imp["A2"]), f"<= {tol:g}", abs(imp["A2"]) <= tol, "-")
    # landing foot under its hip, no sway: q9, theta_ph exact
    sagittal = abs(gait.y_std + PAPER["w"] / 2) < 1e-12 and not gait.has_sway
    for i, nm in enumerate(OUTPUT_NAMES):
        v = abs(imp["A3"][i])
        unit = "rad/m" if nm in ("q9", "theta_rh", "theta_ph") else ("1/m" if i >= 9 else "m/m")
        if i in BOUNDED_ROWS or (i in SAGITTAL_ROWS and not sagittal):
            add(f"A3[{nm}]", v, f"<= {cfg.bounded_max:g}", v <= cfg.bounded_max, unit,
                "bounded: not exactly reachable with v_z < 0 (docs/gait.md)")
        elif i in TILT_ROWS:
            add(f"A3[{nm}]", v, "report", True, unit, "tilt, MuJoCo's addition; not reachable")
        else:
            add(f"A3[{nm}]", v, f"<= {tol:g}", v <= tol, unit, "per unit thetadot-")
    exact = EXACT_ROWS + ABSORBED_ROWS + (SAGITTAL_ROWS if sagittal else ())
    p9 = float(np.max(np.abs(np.r_[imp["A1"][:9], imp["A3"][list(exact)], imp["A2"]])))
    add("A1-A3 paper rows, exact (max)", p9, f"<= {tol:g}", p9 <= tol, "",
        "A1 all 9, A2, A3 all but " + ", ".join(OUTPUT_NAMES[i] for i in PAPER_ROWS if i not in exact))
    # eq. (16)
    add("eq16.residual", float(np.max(imp["eq16"])), f"<= {tol:g}", float(np.max(imp["eq16"])) <= tol, "m, rad")
    kmin = float(np.min(imp["knees"]))
    add("eq16.knee_branch", kmin, f">= {cfg.knee_min:g}", kmin >= cfg.knee_min, "rad",
        "knee flexion at q*: the positive IK branch is the unique solution in Q")
    # touchdown (eq. 3)
    add("touchdown.z_sw(theta*)", abs(imp["z_end"]), f"<= {tol:g}", abs(imp["z_end"]) <= tol, "m")
    add("touchdown.dz_sw/dtheta(theta*)", imp["dz_end"], f"<= {cfg.touchdown_slope[1]:g}",
        imp["dz_end"] <= cfg.touchdown_slope[1] + 1e-12, "m/m")
    add("liftoff.dz_sw/dtheta(theta0)", imp["dz_start"], ">= 0", imp["dz_start"] >= -1e-12, "m/m")
    res = imp["result"]
    add("impact.normal_impulse", res.normal_impulse, "> 0", res.normal_impulse > 0, "N s per m/s")
    add("impact.friction_ratio", res.friction_ratio, f"<= {b.params.friction - cfg.mu_margin:g}",
        res.friction_ratio <= b.params.friction - cfg.mu_margin + 1e-9)
    add("impact.cop_margin", res.cop_margin, ">= 0", res.cop_margin >= 0, "m")
    add("impact.old_stance_vz_min", res.old_stance_vz_min, f">= {-cfg.lift_tol:g}",
        res.old_stance_vz_min >= -cfg.lift_tol - 1e-9, "m/s per m/s")
    # the map's own assumptions, with the old stance foot's corners allowed lift_tol of downward speed
    viol = [v for v in res.violations if not (v.startswith("old stance") and res.old_stance_vz_min >= -cfg.lift_tol)]
    add("impact.assumptions_hold", float(not viol), "== 1", not viol, "", "; ".join(viol))
    # along the step, on a fine grid
    st = ev.step(gait, grid=fine)
    sm = ev.step_measures(gait, st)
    z = sm["z_sw"]
    add("clearance.mid_step", sm["mid"], f">= {cfg.clearance:g}", sm["mid"] >= cfg.clearance - 1e-9, "m")
    zin = float(np.min(z[1:-1]))
    add("clearance.z_sw_inside", zin, "> 0", zin > 0, "m")
    prof = float(np.min(z[1:-1] - cfg.clearance * _profile(sm["s_fine"][1:-1])))
    add("clearance.profile", prof, ">= 0", prof >= -1e-9, "m", "z_sw - clearance (4 s (1-s))^2, min over the step")
    knees = np.array([p["qpos"][ev.gm.knee_adr] for p in st["points"]])
    add("knee.min_flexion", float(knees.min()), f">= {cfg.knee_min:g}", knees.min() >= cfg.knee_min - 1e-9, "rad")
    q = np.array([p["qpos"][ev.gm._hinge_adr] for p in st["points"]])
    lo = q - ev.gm.ranges[:, 0]
    hi = ev.gm.ranges[:, 1] - q
    marg = np.minimum(lo, hi).min(axis=0)
    j = int(np.argmin(marg))
    add("joint_limits.min_margin", float(marg[j]), f">= {cfg.joint_margin:g}", marg[j] >= cfg.joint_margin - 1e-9,
        "rad", f"closest: {HINGES[j]}")
    conds = []
    for p in st["points"]:
        A = p["A"].copy()
        dphi = gait.phi("L").d(p["theta"])
        A[6 + 2:6 + 9] -= np.outer(dphi, A[6])
        conds.append(np.linalg.cond(A))
    add("decoupling.cond_max", float(max(conds)), f"<= {cfg.condition_max:g}", max(conds) <= cfg.condition_max,
        "", "cond([J_st; J_y]) over the step")
    # contact at the corners of the speed x acceleration box
    fmin = cfg.normal_force_min * ev.gm.weight
    W = []
    for p in st["points"]:
        for v2c, acc in _corners_box(cfg):
            W.append(p["wrench"][0] + acc * p["wrench"][1] + v2c * p["wrench"][2])
    W = np.array(W)
    add("contact.normal_force_min", float(W[:, 2].min()), f">= {fmin:.1f}", W[:, 2].min() >= fmin - 1e-9, "N",
        f"speeds {list(cfg.speeds)} m/s, accelerations {list(cfg.accelerations)} m/s^2")
    frs = np.hypot(W[:, 0], W[:, 1]) / W[:, 2]
    add("contact.friction_ratio_max", float(frs.max()), f"<= {b.params.friction - cfg.mu_margin:g}",
        frs.max() <= b.params.friction - cfg.mu_margin + 1e-9)
    cops = np.array([cop_margin(b, "L", np.array([-w[4] / w[2], w[3] / w[2]])) for w in W])
    cop_ok = True if cfg.support == "held" else cops.min() >= cfg.cop_min - 1e-9
    k = int(np.argmin(cops))
    add("contact.cop_margin_min", float(cops.min()), "report (support: held)" if cfg.support == "held"
        else f">= {cfg.cop_min:g}", cop_ok, "m",
        f"CoP at ({-W[k, 4] / W[k, 2]:+.3f}, {W[k, 3] / W[k, 2]:+.3f}) m from the sole site")
    # foot-to-foot lateral gap while the swing foot passes the stance foot
    ygap = float(sm["gap"].min())
    add("feet.lateral_gap_min", ygap, "report" if cfg.feet_gap_min <= -1 else f">= {cfg.feet_gap_min:g}",
        ygap >= cfg.feet_gap_min - 1e-9, "m", "between the soles' edges while the swing foot passes")
    add("cost", sm["cost"], "report", True, "N^2 m^2 s/m", f"integral of |u|^2 per metre at {cfg.nominal_speed} m/s")
    for i, r in enumerate(SMOOTH_ROWS):
        wt = np.zeros(4)
        wt[i] = 1.0
        add(f"smoothness.{r}", smoothness(gait, wt), "report", True, "m^2", "∫(d²phi/ds²)² ds")
    add("torque.max_abs", float(np.abs(sm["U"]).max()), "report", True, "N m", f"at {cfg.nominal_speed} m/s")
    L = gait.step_length
    add("step_length", L, f"in [{cfg.step_length[0]:g}, {cfg.step_length[1]:g}]",
        cfg.step_length[0] - 1e-9 <= L <= cfg.step_length[1] + 1e-9, "m")
    return out


def format_table(rows: list[Residual]) -> str:
    w = max(len(r.name) for r in rows)
    lines = [f"{'residual / margin':<{w}}  {'value':>12}  {'bound':<24} {'':4} note"]
    for r in rows:
        flag = "ok" if r.ok else "FAIL"
        lines.append(f"{r.name:<{w}}  {r.value:>12.4g}  {r.bound + (' ' + r.unit if r.unit else ''):<24} "
                     f"{flag:4} {r.note}")
    return "\n".join(lines)


# ----------------------------------------------------------------------------------- the optimizer


@dataclass
class OptimizationResult:
    gait: Gait
    x: np.ndarray
    cost: float
    max_violation: float
    iterations: int
    evaluations: int
    seconds: float
    success: bool
    message: str
    residuals: list[Residual]


class _Problem:
    """Cost and constraints of x, with finite-difference gradients computed in one pass and cached."""

    def __init__(self, cfg: OptimizerConfig, ev: Evaluator):
        self.cfg, self.ev = cfg, ev
        self.par = Parametrization(cfg, ev.gm)
        self.nevals = 0
        self._x = None
        self._gx = None
        self.cost_scale = 1.0

    SLACK = 1e-6  # the optimizer keeps every inequality this far inside its bound

    def evaluate(self, x: np.ndarray):
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            gait = self.par.gait(x)
            cost, g, parts = self.ev.constraint_vector(gait)
        self.nevals += 1
        self.last_cost = cost
        f = cost / self.cost_scale + smoothness(gait, self.cfg.smoothness)
        if self.cfg.sway:
            f += self.cfg.sway_smoothness * sway_smoothness(gait)
        if not (np.isfinite(f) and np.all(np.isfinite(g))):  # a singular pose met by a line search
            f = 1e6 if not np.isfinite(f) else f
            g = np.nan_to_num(g, nan=-1e3, posinf=1e3, neginf=-1e3)
        return f, g - self.SLACK, parts

    def _at(self, x):
        if self._x is None or not np.array_equal(x, self._x):
            self._x = x.copy()
            self._val = self.evaluate(x)
            self._val_cost = self.last_cost
            self._gx = None
        return self._val

    def _grad(self, x):
        self._at(x)
        if self._gx is None:
            f0, g0, _ = self._val
            h = self.cfg.fd_step
            n = len(x)
            gf = np.zeros(n)
            gg = np.zeros((len(g0), n))
            for i in range(n):
                xp = x.copy()
                xp[i] += h
                f1, g1, _ = self.evaluate(xp)
                gf[i] = (f1 - f0) / h
                gg[:, i] = (g1 - g0) / h
            self._gx = (gf, gg)
        return self._gx

    def f(self, x):
        return self._at(x)[0]

    def g(self, x):
        return self._at(x)[1]

    def df(self, x):
        return self._grad(x)[0]

    def dg(self, x):
        return self._grad(x)[1]


def optimize(cfg: OptimizerConfig, progress=print, x0: np.ndarray | None = None) -> OptimizationResult:
    """SLSQP from the documented initial guess (or ``x0``); ``progress`` gets one line per iteration.
    With ``cfg.continuation`` the speeds listed there come first, each started from the last result
    (the contact constraints' speed window keeps its width)."""
    if cfg.continuation:
        half = 0.5 * (cfg.speeds[1] - cfg.speeds[0])
        for v in cfg.continuation:
            if progress:
                progress(f"gait optimize: continuation at {v} m/s")
            step = dataclasses.replace(cfg, continuation=(), nominal_speed=v, speeds=(max(v - half, 0.0), v + half))
            x0 = optimize(step, progress, x0).x
        if progress:
            progress(f"gait optimize: the final speed {cfg.nominal_speed} m/s")
        cfg = dataclasses.replace(cfg, continuation=())
    t0 = time.perf_counter()
    ev = Evaluator(cfg)
    prob = _Problem(cfg, ev)
    x0 = prob.par.initial() if x0 is None else np.asarray(x0, dtype=float)
    prob.evaluate(x0)
    prob.cost_scale = max(prob.last_cost, 1e-12)
    c0, g0, _ = prob.evaluate(x0)
    prob._x = None
    it = [0]

    def worst(g):
        return float(max(0.0, -np.min(g)))

    if progress:
        progress(f"gait optimize: {prob.par.n} variables, {len(g0)} inequality constraints, order {cfg.order}, "
                 f"support {cfg.support}")
        progress(f"cost = J_u / J_u(x0) + S (smoothness weights {list(cfg.smoothness)}), J_u(x0) = {prob.cost_scale:.5g} N^2 m^2 s/m")
        progress(f"{'iter':>4} {'cost':>12} {'J_u':>12} {'worst viol.':>12} {'evals':>6} {'time s':>7}")
        progress(f"{0:>4} {c0:>12.6g} {prob.last_cost:>12.5g} {worst(g0):>12.3g} {prob.nevals:>6} "
                 f"{time.perf_counter() - t0:>7.1f}")

    def callback(xk):
        it[0] += 1
        f, g, _ = prob._at(xk)
        if progress:
            progress(f"{it[0]:>4} {f:>12.6g} {prob._val_cost:>12.5g} {worst(g + prob.SLACK):>12.3g} "
                     f"{prob.nevals:>6} {time.perf_counter() - t0:>7.1f}")

    sol = minimize(prob.f, x0, jac=prob.df, method="SLSQP", bounds=prob.par.bounds(),
                   constraints=[{"type": "ineq", "fun": prob.g, "jac": prob.dg}],
                   options={"maxiter": cfg.maxiter, "ftol": cfg.ftol}, callback=callback)
    x = sol.x
    gait = prob.par.gait(x)
    f, g, _ = prob.evaluate(x)
    g = g + prob.SLACK
    b = ev.biped
    gait.robot = b.params.as_dict()
    gait.model_hash = b.hash()
    gait.name = cfg.name
    if cfg.support == "contact":
        gait.speed = cfg.nominal_speed  # (a gait family's member says the speed it was made for)
    rows = check(gait, cfg, b)
    gait.margins = {r.name: r.value for r in rows if np.isfinite(r.value)}
    gait.notes = (f"gait optimize: SLSQP, {it[0]} iterations, {prob.nevals} evaluations, "
                  f"{time.perf_counter() - t0:.1f} s; cost = integral of |u|^2 per metre at "
                  f"{cfg.nominal_speed} m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by "
                  f"{cfg.bounded_max:g} rad/m (not exactly reachable with a downward touchdown velocity, "
                  "docs/gait.md); the swing-tilt rows are reported.")
    secs = time.perf_counter() - t0
    if progress:
        progress(f"done: {sol.message} ({it[0]} iterations, {prob.nevals} evaluations, {secs:.1f} s); "
                 f"cost {f:.6g}, J_u {prob.last_cost:.5g}, worst violation {worst(g):.3g}")
    return OptimizationResult(gait, x, f, worst(g), it[0], prob.nevals, secs,
                              bool(sol.success), str(sol.message), rows)


# ----------------------------------------------------------------------------------- command line


def member_config(cfg: OptimizerConfig, speed: float, length_ref: float) -> OptimizerConfig:
    """A gait family member's settings: at ``speed`` (m/s) with the step length L = max(step_time speed,
    step_min), theta* in [0.2, 0.9] L and theta_0 in [-0.8, -0.1] L (started at 0.583 L, -0.417 L), the
    touchdown slope's bounds scaled by length_ref / L (the same downward speed of the sole), the rows
    bounded per m of phase (A3, the old stance foot's lift) allowed max(1, length_ref / L) times more,
    the contact constraints over 0.75 .. 1.25 of its speed.  With the step time kept, the sway's lateral
    acceleration sigma'' θ̇² keeps its size at every speed: that is what lets it start from rest."""
    L = max(cfg.step_time * speed, cfg.step_min)
    k = length_ref / L
    return dataclasses.replace(
        cfg, family=(), continuation=(), name=f"{cfg.name}_{speed:.2f}", nominal_speed=speed,
        speeds=(0.75 * speed, 1.25 * speed), step_length=(0.97 * L, 1.03 * L),
        theta_end=(0.2 * L, 0.9 * L), theta0=(-0.8 * L, -0.1 * L), init_theta_end=0.583 * L, init_theta0=-0.417 * L,
        touchdown_slope=(cfg.touchdown_slope[0] * k, cfg.touchdown_slope[1] * k),
        init_touchdown_slope=cfg.init_touchdown_slope * k,
        bounded_max=cfg.bounded_max * max(1.0, k), lift_tol=cfg.lift_tol * max(1.0, k))


def scaled_start(x: np.ndarray, cfg: OptimizerConfig, f: float) -> np.ndarray:
    """The decision vector x of a gait stretched by f along the phase: the phase values and x_h2sw's
    interior coefficients times f, the slopes d/dtheta (touchdown, hip, sway) divided by f."""
    n = cfg.order - 3
    x = np.array(x, dtype=float)
    x[[0, 1]] *= f
    x[[3, 4]] /= f
    x[5:5 + n] *= f
    if cfg.sway:
        x[5 + 4 * n + 1] /= f
    return x


def optimize_family(cfg: OptimizerConfig, progress=print) -> list[OptimizationResult]:
    """A gait family: the gait at ``nominal_speed`` (after the continuation), then one member per speed of
    ``cfg.family`` in that order, each started from the member made so far nearest in speed, stretched
    to its step length (:func:`member_config`)."""
    first = optimize(dataclasses.replace(cfg, family=()), progress)
    first.gait.speed = cfg.nominal_speed
    results = [first]
    L_ref = cfg.step_length[0]
    for v in cfg.family:
        if progress:
            progress(f"gait optimize: family member at {v} m/s")
        near = min(results, key=lambda r: abs(r.gait.speed - v))
        mc = member_config(cfg, v, L_ref)
        L = 0.5 * (mc.step_length[0] + mc.step_length[1])
        res = optimize(mc, progress, scaled_start(near.x, mc, L / near.gait.step_length))
        res.gait.speed = v
        results.append(res)
    return results


def optimize_main(argv=None) -> int:
    """``contourwalk gait optimize [--out FILE] [--config FILE]``: 0 when the result passes the check."""
    from contourwalk.app.cli import parse_args

    return optimize_command(parse_args(["gait", "optimize", *(argv or [])]))


def check_main(argv=None) -> int:
    """``contourwalk gait check GAIT [--config FILE]``: 0 when every residual and margin holds, 1 otherwise."""
    from contourwalk.app.cli import parse_args

    return check_command(parse_args(["gait", "check", *(argv or [])]))


def optimize_command(a) -> int:
    """The command on parsed options (contourwalk.app.cli)."""
    cfg = OptimizerConfig.load(a.config)
    out = Path(a.out) if a.out else DEFAULT_OUT
    if cfg.family:  # members <out stem>_<speed>.yaml beside the family file ``out``
        results = optimize_family(cfg, progress=None if a.quiet else print)
        names = []
        for r in results:
            path = out.with_name(f"{out.stem}_{r.gait.speed:.2f}{out.suffix}")
            r.gait.save(path)
            names.append(path.name)
        atomic_write(out, "# contourwalk gait family (docs/ground.md): members made by `contourwalk gait optimize`\n"
                        f"name: {cfg.name}\nmembers: [{', '.join(sorted(names))}]\n")
        bad = [(r.gait.speed, x.name) for r in results for x in r.residuals if not x.ok]
        for r in results:
            print(f"member {r.gait.speed:.2f} m/s: {r.message}; worst violation {r.max_violation:.3g}")
        print(f"wrote {out} and {len(names)} members")
    else:
        res = optimize(cfg, progress=None if a.quiet else print)
        res.gait.save(out)
        bad = [(None, r.name) for r in res.residuals if not r.ok]
        print(format_table(res.residuals))
        print(f"wrote {out}")
    if bad:
        print("gait optimize: violated: " + ", ".join(n if v is None else f"{n} ({v:.2f} m/s)" for v, n in bad),
              file=sys.stderr)
        return 1
    return 0


def check_command(a) -> int:
    """The command on parsed options (contourwalk.app.cli); ``a.file`` a gait file or a shipped gait's name."""
    cfg = OptimizerConfig.load(a.config)
    path = resolve_gait_path(a.file)
    loaded = load_gait_or_family(path)  # (the schema holds the order to >= 2)
    b = cfg.biped()
    # a family: each member against its own settings (member_config: its speed window, step, bounds)
    members = loaded.members if isinstance(loaded, GaitFamily) else [loaded]
    bad = []
    for gait in members:
        mc = cfg if len(members) == 1 or gait.speed == cfg.nominal_speed else \
            member_config(cfg, gait.speed, cfg.step_length[0])
        try:
            with np.errstate(all="ignore"):
                rows = check(gait, mc, b)
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ConfigError(str(path), None, f"the gait cannot be evaluated on this model ({exc})") from None
        speed = f", made for {gait.speed:g} m/s" if gait.speed is not None else ""
        print(f"gait {gait.name} ({path}{speed}): order {gait.order}, theta0 {gait.theta0:.4f} m, "
              f"theta* {gait.theta_end:.4f} m, y_std {gait.y_std:.4f} m")
        print(format_table(rows))
        tag = f" ({gait.speed:g} m/s)" if len(members) > 1 else ""
        bad += [r.name + tag for r in rows if not r.ok]
    if bad:
        print(f"gait check: violated: {', '.join(bad)}", file=sys.stderr)
        return 1
    print("gait check: all residuals and margins hold")
    return 0
