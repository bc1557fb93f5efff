"""The double-support domain: both feet flat on the ground, before the first single-support step.

Outputs (rows of the single-support output vector of eq. 11, config.names.Output order):

    y_DS = [x_h − s_d(t), y_h − y_d(t), θ_rh, θ_ph, z_h − z_d(t)]

with y_d, z_d the standing plan's references (control.standing), which end on the gait's own state at
θ0 when the trailing foot lifts off.  The trunk joint q9 is not an output: with both feet flat and the hip
joints rolled (the feet are narrower than the hips), the legs' pitch axes are tilted in opposite
directions, and the pelvis can pitch only if both feet yaw.  The 12 foot constraints have full rank and
leave 5 degrees of freedom; the pelvis' pitch is the weakest of them (its singular value is ~2 % of the
largest), held by the feet's yaw friction alone.  The model keeps the motion on all 12 constraints
(q̈ in their null space) and lets the contact carry no force along the weakest one, so that the actuators,
not the feet's yaw friction, hold the pelvis.

Eq. (12) with two feet: q̈ = q̈_p + N ξ (J_c q̈ = −J̇_c q̇), ÿ_DS = J q̈ + drift, and the base rows of
M q̈ + c = [0; u] + J_cᵀ λ give λ = [λ_L; λ_R] (each [F; T about its sole point], world axes) up to the
internal wrenches: λ = λ_0 + Λ ξ + N_λ η.  :class:`DoubleSupportQP` picks (ξ, η) with each foot's
wrench within its own bounds (CoP inside its sole by cop_margin, the friction pyramid of μ', |T_z| ≤
torsion F_z, F_z ≥ normal_min; the trailing foot's F_z ≤ an upper bound that falls to zero over the
unloading window): first v = v_PD (eq. 13) and the split nearest even loads; where no split holds the
bounds, the feasible v nearest v_PD (weighted) as contact_qp.WrenchConstraint does in single support.

Compiled: :func:`control` (the outputs, the references, the PD law, contourwalk.control.two_foot_qp's
split and the torques) runs inside the compiled loop (contourwalk.hybrid.flow) while both feet stand
(the loop's lift-off guard is active),
from the :class:`DoubleSupportParts` record; :class:`DoubleSupport` is its view for Python callers.
:meth:`DoubleSupportQP.solve` (numpy's SVD and pinv, daqp.solve) is the specification the tests hold
the compiled split to.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import daqp
import mujoco
import numpy as np
from numba import njit

from contourwalk.config.names import Output
from contourwalk.control import two_foot_qp
from contourwalk.control.outputs import Work, linearize, pattern
from contourwalk.control.standing import StandingPlan
from contourwalk.model import foot
from contourwalk.model.biped import Biped
from contourwalk.model.kinematics import Data, Frame, Point, robot
from contourwalk.model.mjapi import mj_mulM

# the rows of the single-support outputs that double support tracks
ROWS = (int(Output.X_H), int(Output.Y_H), int(Output.THETA_RH), int(Output.THETA_PH), int(Output.Z_H))
Y_ROW, Z_ROW = int(Output.Y_H), int(Output.Z_H)  # the rows whose references are the standing plan's
NAMES = ("x_h - s_d", "y_h - y_d", "theta_rh", "theta_ph", "z_h - z_d")
WEIGHTS = (1.0, 1.0, 30.0, 30.0, 30.0)  # (as contact_qp.DEFAULT_WEIGHTS: the hip's rows give way first)
STRONG = two_foot_qp.STRONG
TRAILING_SCALE = 1.5  # the trailing foot's normal force bound before unloading, in weights
UNLOADED_BEFORE = 0.02  # s: the trailing foot's bound reaches zero this long before the planned lift-off


@njit(cache=True)
def _smoothstep(x: float) -> float:
    x = min(max(x, 0.0), 1.0)
    return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)


@dataclass
class DoubleSupportQP:
    """Bounds on both feet's ground wrenches, and the two-stage QP (DAQP) that enforces them.

    cop_margin (m), mu (−, the pyramid's), torsion (m) as contact_qp.WrenchConstraint; normal_min (N):
    each foot's smallest normal force while it is loaded; weights: w_i of ROWS.  ``compiled``: the same
    QP for the compiled loop (contourwalk.control.two_foot_qp); its stats are this object's
    diagnostics (active, slack, slack_max, calls, active_calls)."""

    biped: Biped
    cop_margin: float = 0.01
    mu: float = 0.6
    torsion: float = 0.05
    normal_min: float = 38.0
    weights: tuple[float, ...] = WEIGHTS
    slack_weight: float = 1e7  # (wrenches in units of the weight)
    _G: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        for side in "LR":  # each foot's bounds (model.foot.wrench_rows: normal force, pyramid, torsion, CoP)
            self._G[side] = foot.wrench_rows(self.biped.params, side, self.mu, self.torsion, self.cop_margin)
        self.W = np.asarray(self.weights, float)
        self.weight = self.biped.total_mass * self.biped.params.gravity
        self.compiled = two_foot_qp.make(np.stack([self._G["L"], self._G["R"]]), self.W, self.slack_weight,
                                         self.weight, self.biped.nv)

    active = property(lambda self: bool(self.compiled.stats[0].active), doc="the last call changed v from v_PD")
    slack = property(lambda self: float(self.compiled.stats[0].slack), doc="the last call's largest bound violation (N)")
    slack_max = property(lambda self: float(self.compiled.stats[0].slack_max))
    calls = property(lambda self: int(self.compiled.stats[0].calls))
    active_calls = property(lambda self: int(self.compiled.stats[0].active_calls))

    def rows(self, data: mujoco.MjData, normal_min: tuple, trailing_max: float) -> tuple[np.ndarray, np.ndarray]:
        """(G, h) with G λ ≤ h for λ = [λ_L; λ_R] (world axes): each foot's bounds with its smallest
        normal force ``normal_min`` = (N_L, N_R), and the trailing (right) foot's F_z ≤ trailing_max (N)."""
        G, h = np.zeros((2 * len(self._G["L"]) + 1, 12)), np.zeros(2 * len(self._G["L"]) + 1)
        n = len(self._G["L"])
        for k, side in enumerate("LR"):
            R = data.xmat[self.biped.foot[side]].reshape(3, 3)
            Rt = np.kron(np.eye(2), R.T)
            G[k * n:(k + 1) * n, 6 * k:6 * k + 6] = self._G[side] @ Rt
            h[k * n] = -normal_min[k]
        G[-1, 8], h[-1] = 1.0, trailing_max
        return G, h

    def _qp(self, H, f, A, b):
        """min ½xᵀHx + fᵀx s.t. A x ≤ b; where no x satisfies it, with a penalized slack s ≥ 0 on every
        row.  Returns (x, s)."""
        n, nc = H.shape[0], A.shape[0]
        H = H + two_foot_qp.REGULARIZATION * np.eye(n)
        x, _, flag, _ = daqp.solve(H, f.copy(), A.copy(), b.copy(), np.full(nc, -1e30), np.zeros(nc, dtype=np.int32))
        if flag >= 1:
            return x, np.zeros(nc)
        HH = np.zeros((n + nc, n + nc))
        HH[:n, :n], HH[n:, n:] = H, self.slack_weight * np.eye(nc)
        AA = np.zeros((2 * nc, n + nc))
        AA[:nc, :n], AA[:nc, n:], AA[nc:, n:] = A, -np.eye(nc), np.eye(nc)
        x, _, flag, _ = daqp.solve(HH, np.r_[f, np.zeros(nc)], AA, np.r_[b, np.full(nc, 1e30)],
                                   np.r_[np.full(nc, -1e30), np.zeros(nc)], np.zeros(2 * nc, dtype=np.int32))
        if flag < 1:
            raise np.linalg.LinAlgError(two_foot_qp.failure(flag))
        return x[:n], x[n:]

    def solve(self, data: mujoco.MjData, Jc: np.ndarray, dc: np.ndarray, J: np.ndarray, drift: np.ndarray,
              v_pd: np.ndarray, M: np.ndarray, bias: np.ndarray, normal_min: tuple, trailing_max: float):
        """The specification of the compiled split (numpy's SVD and pinv, daqp.solve): (q̈, λ, ÿ,
        active, slack (N)) for the feet's Jacobian Jc (12, nv) at their sole points with drift dc =
        J̇_c q̇, the outputs' rows J (5, nv) and drift, the PD law's v_pd, the inertia M and bias forces."""
        U, S, Vt = np.linalg.svd(Jc)
        N = Vt[12:].T  # the 5 degrees of freedom the two flat feet leave
        qacc_p = -Vt[:12].T @ ((U.T @ dc) / S)
        Ur = U[:, :STRONG]  # the contact wrench: none along the weakest constraint
        Jb = Jc[:, :6].T @ Ur
        P = Ur @ np.linalg.pinv(Jb)
        Nl = Ur @ np.linalg.svd(Jb)[2][6:].T
        Wt = self.weight
        lam0 = P @ (M[:6] @ qacc_p + bias[:6]) / Wt  # λ / W = lam0 + L [ξ; η]
        L = np.hstack([P @ M[:6] @ N / Wt, Nl])
        E, c = J @ N, J @ qacc_p + drift  # ÿ = E ξ + c
        k, ne = N.shape[1], Nl.shape[1]
        G, h = self.rows(data, normal_min, trailing_max)
        h = h / Wt
        D2 = np.diag(np.tile(two_foot_qp.WRENCH_WEIGHTS, 2))  # |F/W|² + |T/(0.1 m W)|²
        xi = np.linalg.solve(E, v_pd - c)
        lam_pd = lam0 + L[:, :k] @ xi
        eta, s = self._qp(2 * Nl.T @ D2 @ Nl, 2 * Nl.T @ D2 @ lam_pd, G @ Nl, h - G @ lam_pd)
        active = bool(np.max(s) > 1e-9)
        if active:  # the feasible v nearest v_PD, and the split with it
            Hq = np.zeros((k + ne, k + ne))
            Hq[:k, :k] = 2 * E.T @ np.diag(self.W) @ E
            fq = np.r_[2 * E.T @ (self.W * (c - v_pd)), np.zeros(ne)]
            Hq += 2 * two_foot_qp.SPLIT_WEIGHT * L.T @ D2 @ L
            fq += 2 * two_foot_qp.SPLIT_WEIGHT * L.T @ D2 @ lam0
            x, s = self._qp(Hq, fq, G @ L, h - G @ lam0)
            xi, eta = x[:k], x[k:]
        lam = (lam0 + L @ np.r_[xi, eta]) * Wt
        return qacc_p + N @ xi, lam, E @ xi + c, active, float(np.max(s)) * Wt


def feet_jacobian(wk: Work) -> tuple[np.ndarray, np.ndarray]:
    """(J_c (12, nv), J̇_c q̇ (12,)) of both feet at their sole points, [left; right], each [linear;
    angular], from the points and frames in wk (after linearize)."""
    kin = wk.kinematics
    Jc = np.vstack([kin.jacobian[Point.SOLE_L], kin.rotation_jacobian[Frame.FOOT_L],
                    kin.jacobian[Point.SOLE_R], kin.rotation_jacobian[Frame.FOOT_R]])
    dc = np.concatenate([kin.drift[Point.SOLE_L], kin.rotation_drift[Frame.FOOT_L],
                         kin.drift[Point.SOLE_R], kin.rotation_drift[Frame.FOOT_R]])
    return Jc, dc


# ---------------------------------------------------------------------- compiled
SETTINGS = np.dtype([("x_st", np.float64),  # m: the stance (left) foot's x_st of eq. (11)
                     ("t_lift", np.float64),  # s: the planned lift-off
                     ("window", np.float64),  # s: the trailing foot unloads over the last window before it
                     ("normal_min", np.float64),  # N: each loaded foot's smallest normal force
                     ("weight", np.float64)])  # N: the robot's weight


class DoubleSupportParts(NamedTuple):
    """Double support as the compiled loop reads it: settings, the hip's references (polynomial
    coefficients in t, increasing powers), the gains of ROWS, the two-foot QP and scratch."""

    settings: np.recarray
    y_ref: np.ndarray  # (k,) y_d(t), m
    z_ref: np.ndarray  # (k,) z_d(t), m
    derivative: np.ndarray  # (k,) scratch: the coefficients of a derivative
    reference: np.ndarray  # (2, 3) [y_d, ẏ_d, ÿ_d; z_d, ż_d, z̈_d] at the last call
    kp: np.ndarray  # (5,) 1/s²
    kd: np.ndarray  # (5,) 1/s
    qp: two_foot_qp.TwoFootQP
    y: np.ndarray  # (5,) the outputs of ROWS at the last call
    v_pd: np.ndarray  # (5,) the PD law's v (eq. 13)
    J: np.ndarray  # (5, nv) the rows of ROWS
    drift: np.ndarray  # (5,)
    Jc: np.ndarray  # (12, nv) both feet at their sole points, [left; right], each [linear; angular]
    dc: np.ndarray  # (12,) J̇_c q̇
    M6: np.ndarray  # (6, nv) the inertia's base rows
    unit: np.ndarray  # (nv,) scratch
    tau: np.ndarray  # (nv,) M q̈ + bias
    qacc: np.ndarray  # (nv,) the model's q̈
    lam: np.ndarray  # (12,) [λ_L; λ_R] (N, N·m; world axes, about each sole point)
    ydd: np.ndarray  # (5,) the model's ÿ of ROWS


def parts(plan: StandingPlan, kp: np.ndarray, kd: np.ndarray, qp: DoubleSupportQP, nv: int) -> DoubleSupportParts:
    """The compiled double support of ``plan`` with the gains of ROWS and the QP ``qp``."""
    k = max(len(plan.y_ref), len(plan.z_ref))
    settings = np.zeros(1, SETTINGS).view(np.recarray)
    s = settings[0]
    s.x_st, s.t_lift, s.window, s.normal_min, s.weight = plan.x_st, plan.t_lift, plan.window, qp.normal_min, qp.weight
    z = np.zeros
    return DoubleSupportParts(settings, np.ascontiguousarray(plan.y_ref, float), np.ascontiguousarray(plan.z_ref, float),
                              z(k), z((2, 3)), np.ascontiguousarray(kp, float), np.ascontiguousarray(kd, float),
                              qp.compiled, z(5), z(5), z((5, nv)), z(5), z((12, nv)), z(12), z((6, nv)), z(nv), z(nv),
                              z(nv), z(12), z(5))


def disabled(biped: Biped) -> DoubleSupportParts:
    """No double support (a run without a standing start, whose loop never runs it): the same types
    as :func:`parts`' (one compiled loop serves every run)."""
    qp = DoubleSupportQP(biped)
    plan = StandingPlan(None, 0.0, 1.0, 0.1, np.zeros(1), np.zeros(1), np.zeros(biped.model.nq))
    return parts(plan, np.zeros(5), np.zeros(5), qp, biped.nv)


@njit(cache=True)
def polynomial(c, t, T, derivative, out):
    """(x, ẋ, ẍ) of the polynomial c (increasing powers) at t clamped to [0, T], into out (3,), as
    numpy.polynomial's polyval of c and of polyder(c, 1 and 2) compute them."""
    t = min(max(t, 0.0), T)
    n = c.shape[0]
    for j in range(n):
        derivative[j] = c[j]
    for order in range(3):
        m = n - order
        if m <= 0:
            out[order] = 0.0
            continue
        x = derivative[m - 1]  # Horner
        for i in range(2, m + 1):
            x = derivative[m - i] + x * t
        out[order] = x
        for j in range(1, m):  # the next derivative's coefficients
            derivative[j - 1] = j * derivative[j]


@njit(cache=True)
def trailing_max(settings, t):
    """The trailing foot's largest normal force (N) at t (s): unbounded (1.5 × the weight) until the
    unloading window, then down to zero 20 ms before the planned lift-off."""
    s = (t - (settings.t_lift - settings.window)) / max(settings.window - UNLOADED_BEFORE, 1e-3)
    return TRAILING_SCALE * settings.weight * (1.0 - _smoothstep(s))


@njit(cache=True)
def control(data, robot, pattern, ds, s_d, t, work):
    """The double-support controller at time t (s): every row of eq. (11) at this state, ROWS' y_h and
    z_h against the standing plan's references, the PD law (eq. 13) on ROWS, the two-foot split
    (eq. 12 with both feet) and the torques into work.u; work also gets the model's q̈ and ÿ (v, on
    ROWS the split's) and the stance (left) foot's wrench.  False where the split failed."""
    settings = ds.settings[0]
    step = work.step[0]
    step.stance, step.x_st = 0, settings.x_st
    linearize(data, robot, pattern, s_d, work)
    kin, J = work.kinematics, work.A[6:]
    H = Point.HIP
    polynomial(ds.y_ref, t, settings.t_lift, ds.derivative, ds.reference[0])
    polynomial(ds.z_ref, t, settings.t_lift, ds.derivative, ds.reference[1])
    for k in range(2):  # y_h − y_d, z_h − z_d
        r, axis = (Y_ROW, 1) if k == 0 else (Z_ROW, 2)
        ref = ds.reference[k]
        work.y[r] = kin.position[H, axis] - ref[0]
        work.ydot[r], work.drift[r] = kin.velocity[H, axis] - ref[1], kin.drift[H, axis] - ref[2]
        for j in range(robot.nv):
            J[r, j] = kin.jacobian[H, axis, j]
    nv = robot.nv
    for k in range(5):
        r = ROWS[k]
        ds.y[k] = work.y[r]
        ds.v_pd[k] = -ds.kp[k] * ds.y[k] - ds.kd[k] * work.ydot[r]  # eq. (13)
        ds.drift[k] = work.drift[r]
        for j in range(nv):
            ds.J[k, j] = J[r, j]
    for side in range(2):  # J_c, J̇_c q̇
        point, frame = (Point.SOLE_L, Frame.FOOT_L) if side == 0 else (Point.SOLE_R, Frame.FOOT_R)
        for a in range(3):
            ds.dc[6 * side + a] = kin.drift[point, a]
            ds.dc[6 * side + 3 + a] = kin.rotation_drift[frame, a]
            for j in range(nv):
                ds.Jc[6 * side + a, j] = kin.jacobian[point, a, j]
                ds.Jc[6 * side + 3 + a, j] = kin.rotation_jacobian[frame, a, j]
    for a in range(6):
        ds.unit[:] = 0.0
        ds.unit[a] = 1.0
        mj_mulM(data.m, data.d, ds.M6[a].ctypes.data, ds.unit.ctypes.data)  # M e_a = M's row a (M symmetric)
    loaded = t < settings.t_lift - settings.window
    two_foot_qp.bounds(ds.qp, data.xmat[robot.feet[0]], data.xmat[robot.feet[1]], settings.normal_min,
                       settings.normal_min if loaded else 0.0, trailing_max(settings, t))
    if not two_foot_qp.split(ds.qp, ds.Jc, ds.dc, ds.J, ds.drift, ds.v_pd, ds.M6, data.qfrc_bias, ds.qacc, ds.lam,
                             ds.ydd):
        return False
    mj_mulM(data.m, data.d, ds.tau.ctypes.data, ds.qacc.ctypes.data)
    for j in range(nv):
        ds.tau[j] += data.qfrc_bias[j]
        work.qacc[j] = ds.qacc[j]
    for r in range(work.v.shape[0]):  # the model's ÿ (on ROWS: the split's v)
        s = work.drift[r]
        for j in range(nv):
            s += J[r, j] * ds.qacc[j]
        work.v[r] = s
    for a in range(6):
        work.wrench[a] = ds.lam[a]
    for i in range(work.u.shape[0]):  # u = τ[6:] − J_c[:, 6:]ᵀ λ
        s = ds.tau[6 + i]
        for a in range(12):
            s -= ds.Jc[a, 6 + i] * ds.lam[a]
        work.u[i] = s
    return True


@njit(cache=True)
def control_entry(data, robot, pattern, ds, s_d, t, work):
    """:func:`control` for Python callers."""
    return control(data, robot, pattern, ds, s_d, t, work)


class DoubleSupport:
    """The double-support domain's controller: outputs, the PD law (its own gains on the hip's position
    rows, the paper's on the rest), the two-foot QP and the torques, compiled (:func:`control`, from
    ``compiled``: the loop runs it).  It writes its numbers into the contouring controller's Work (the
    loop logs them): y, ẏ, v, drift, J for ROWS, the model's q̈, u, and the stance (left) foot's
    wrench; ``y``, ``v_pd`` and ``lam`` are views of the last call's."""

    def __init__(self, biped: Biped, plan: StandingPlan, s_d, kp: np.ndarray, kd: np.ndarray,
                 qp: DoubleSupportQP, pole: float = 8.0):
        self.biped, self.plan, self.s_d, self.qp = biped, plan, s_d, qp
        rows = list(ROWS)
        self.kp, self.kd = np.asarray(kp, float)[rows].copy(), np.asarray(kd, float)[rows].copy()
        self.kp[:2], self.kd[:2] = pole**2, 2.0 * pole  # x_h, y_h: a double pole at -pole (1/s)
        self.pole = pole
        self.robot = robot(biped)
        self.pattern = pattern(plan.gait.phis(), plan.gait.sigmas() if plan.gait.has_sway else None)
        self.compiled = parts(plan, self.kp, self.kd, qp, biped.nv)
        self.y, self.v_pd, self.lam = self.compiled.y, self.compiled.v_pd, self.compiled.lam

    def trailing_max(self, t: float) -> float:
        """The trailing foot's largest normal force (N) at t: unbounded (1.5 × the weight) until the
        unloading window, then down to zero 20 ms before the planned lift-off."""
        return float(trailing_max(self.compiled.settings[0], t))

    @property
    def unloaded_from(self) -> float:
        """When the trailing foot's planned load reaches zero (s)."""
        return self.plan.t_lift - UNLOADED_BEFORE

    def compute(self, t: float, data: mujoco.MjData, dat: Data, wk: Work) -> np.ndarray:
        """The torques u (11,) at time t; wk holds the outputs (eq. 11's rows, ROWS replaced)."""
        if not control_entry(dat, self.robot, self.pattern, self.compiled, np.array(self.s_d(t), float), t, wk):
            flag = int(self.qp.compiled.stats[0].exit_flag)
            raise np.linalg.LinAlgError(two_foot_qp.failure(flag))
        return wk.u
