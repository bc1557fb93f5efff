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
"""

from __future__ import annotations

from dataclasses import dataclass, field

import daqp
import mujoco
import numpy as np

from contourwalk.control import kernel
from contourwalk.control.outputs import Work, pattern
from contourwalk.control.standing import StandingPlan
from contourwalk.model import foot
from contourwalk.model.biped import Biped
from contourwalk.model.kinematics import Data, Frame, Point, robot

ROWS = (0, 1, 3, 4, 8)  # the rows of the single-support outputs that double support tracks
NAMES = ("x_h - s_d", "y_h - y_d", "theta_rh", "theta_ph", "z_h - z_d")
WEIGHTS = (1.0, 1.0, 30.0, 30.0, 30.0)  # (as contact_qp.DEFAULT_WEIGHTS: the hip's rows give way first)
STRONG = 11  # the contact wrench lies in the range of the 11 strongest constraint directions


def _smoothstep(x: float) -> float:
    x = min(max(x, 0.0), 1.0)
    return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)


@dataclass
class DoubleSupportQP:
    """Bounds on both feet's ground wrenches, and the two-stage QP (DAQP) that enforces them.

    cop_margin (m), mu (−, the pyramid's), torsion (m) as contact_qp.WrenchConstraint; normal_min (N):
    each foot's smallest normal force while it is loaded; weights: w_i of ROWS."""

    biped: Biped
    cop_margin: float = 0.01
    mu: float = 0.6
    torsion: float = 0.05
    normal_min: float = 38.0
    weights: tuple[float, ...] = WEIGHTS
    slack_weight: float = 1e7  # (wrenches in units of the weight)
    # per-call diagnostics
    active: bool = False  # the last call changed v from v_PD
    slack: float = 0.0  # the largest bound violation of the last call (N)
    slack_max: float = 0.0
    calls: int = 0
    active_calls: int = 0
    _G: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        m = self.mu * np.cos(np.pi / 8)  # the inscribed 8-face pyramid
        G = [[0, 0, -1, 0, 0, 0]] + [[np.cos(a), np.sin(a), -m, 0, 0, 0] for a in np.arange(8) * np.pi / 4]
        G += [[0, 0, -self.torsion, 0, 0, 1], [0, 0, -self.torsion, 0, 0, -1]]
        for side in "LR":
            self._G[side] = np.vstack([np.array(G, float), foot.cop_rows(self.biped.params, side, self.cop_margin)])
        self.W = np.asarray(self.weights, float)
        self.weight = self.biped.total_mass * self.biped.params.gravity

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
        H = H + 1e-10 * np.eye(n)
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
            raise np.linalg.LinAlgError(f"double-support QP failed (DAQP exit flag {flag})")
        return x[:n], x[n:]

    def solve(self, data: mujoco.MjData, Jc: np.ndarray, dc: np.ndarray, J: np.ndarray, drift: np.ndarray,
              v_pd: np.ndarray, M: np.ndarray, bias: np.ndarray, normal_min: tuple, trailing_max: float):
        """(q̈, λ, v) for the feet's Jacobian Jc (12, nv) at their sole points with drift dc = J̇_c q̇, the
        outputs' rows J (5, nv) and drift, the PD law's v_pd, the inertia M and bias forces."""
        self.calls += 1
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
        D2 = np.diag(np.tile([1.0, 1.0, 1.0, 100.0, 100.0, 100.0], 2))  # |F/W|² + |T/(0.1 m W)|²
        xi = np.linalg.solve(E, v_pd - c)
        lam_pd = lam0 + L[:, :k] @ xi
        eta, s = self._qp(2 * Nl.T @ D2 @ Nl, 2 * Nl.T @ D2 @ lam_pd, G @ Nl, h - G @ lam_pd)
        self.active = bool(np.max(s) > 1e-9)
        if self.active:  # the feasible v nearest v_PD, and the split with it
            self.active_calls += 1
            Hq = np.zeros((k + ne, k + ne))
            Hq[:k, :k] = 2 * E.T @ np.diag(self.W) @ E
            fq = np.r_[2 * E.T @ (self.W * (c - v_pd)), np.zeros(ne)]
            Hq += 2e-3 * L.T @ D2 @ L
            fq += 2e-3 * L.T @ D2 @ lam0
            x, s = self._qp(Hq, fq, G @ L, h - G @ lam0)
            xi, eta = x[:k], x[k:]
        self.slack = float(np.max(s)) * Wt
        self.slack_max = max(self.slack_max, self.slack)
        lam = (lam0 + L @ np.r_[xi, eta]) * Wt
        return qacc_p + N @ xi, lam, E @ xi + c


def feet_jacobian(wk: Work) -> tuple[np.ndarray, np.ndarray]:
    """(J_c (12, nv), J̇_c q̇ (12,)) of both feet at their sole points, [left; right], each [linear;
    angular], from the points and frames in wk (after linearize)."""
    kin = wk.kinematics
    Jc = np.vstack([kin.jacobian[Point.SOLE_L], kin.rotation_jacobian[Frame.FOOT_L],
                    kin.jacobian[Point.SOLE_R], kin.rotation_jacobian[Frame.FOOT_R]])
    dc = np.concatenate([kin.drift[Point.SOLE_L], kin.rotation_drift[Frame.FOOT_L],
                         kin.drift[Point.SOLE_R], kin.rotation_drift[Frame.FOOT_R]])
    return Jc, dc


class DoubleSupport:
    """The double-support domain's controller: outputs, the PD law (its own gains on the hip's position
    rows, the paper's on the rest), the two-foot QP and the torques.  It writes its numbers into the
    contouring controller's Work (the loop logs them): y, ẏ, v, drift, J for ROWS, the
    model's q̈, u, and the stance (left) foot's wrench."""

    def __init__(self, biped: Biped, plan: StandingPlan, s_d, kp: np.ndarray, kd: np.ndarray,
                 qp: DoubleSupportQP, pole: float = 8.0):
        self.biped, self.plan, self.s_d, self.qp = biped, plan, s_d, qp
        rows = list(ROWS)
        self.kp, self.kd = np.asarray(kp, float)[rows].copy(), np.asarray(kd, float)[rows].copy()
        self.kp[:2], self.kd[:2] = pole**2, 2.0 * pole  # x_h, y_h: a double pole at -pole (1/s)
        self.pole = pole
        self.robot = robot(biped)
        self.pattern = pattern(plan.gait.phis(), plan.gait.sigmas() if plan.gait.has_sway else None)
        self.M = np.zeros((biped.nv, biped.nv))
        self.lam = np.zeros(12)
        self.y = np.zeros(len(ROWS))
        self.v_pd = np.zeros(len(ROWS))

    def trailing_max(self, t: float) -> float:
        """The trailing foot's largest normal force (N) at t: unbounded (1.5 × the weight) until the
        unloading window, then down to zero 20 ms before the planned lift-off."""
        p = self.plan
        s = (t - (p.t_lift - p.window)) / max(p.window - 0.02, 1e-3)
        return 1.5 * self.qp.weight * (1.0 - _smoothstep(s))

    @property
    def unloaded_from(self) -> float:
        """When the trailing foot's planned load reaches zero (s)."""
        return self.plan.t_lift - 0.02

    def compute(self, t: float, data: mujoco.MjData, dat: Data, wk: Work) -> np.ndarray:
        """The torques u (11,) at time t; wk holds the outputs (eq. 11's rows, ROWS replaced)."""
        sd = np.array(self.s_d(t))
        step = wk.step[0]
        step.stance, step.x_st = 0, self.plan.x_st
        kernel.linearize_entry(dat, self.robot, self.pattern, sd, wk)  # every row of eq. (11) at this state
        kin = wk.kinematics
        (yr, ydr, yddr), (zr, zdr, zddr) = self.plan.hip_reference(t)
        J, H = wk.A[6:], Point.HIP
        for r, axis, ref in ((1, 1, (yr, ydr, yddr)), (8, 2, (zr, zdr, zddr))):  # y_h − y_d, z_h − z_d
            wk.y[r] = kin.position[H, axis] - ref[0]
            wk.ydot[r], wk.drift[r] = kin.velocity[H, axis] - ref[1], kin.drift[H, axis] - ref[2]
            J[r] = kin.jacobian[H, axis]
        rows = list(ROWS)
        self.y = wk.y[rows].copy()
        self.v_pd = -self.kp * self.y - self.kd * wk.ydot[rows]  # eq. (13)
        Jc, dc = feet_jacobian(wk)
        mujoco.mj_fullM(self.biped.model, data, self.M)
        bias = np.array(data.qfrc_bias)
        loaded = t < self.plan.t_lift - self.plan.window
        normal_min = (self.qp.normal_min, self.qp.normal_min if loaded else 0.0)
        qacc, lam, _ = self.qp.solve(data, Jc, dc, J[rows], wk.drift[rows], self.v_pd, self.M, bias,
                                     normal_min, self.trailing_max(t))
        self.lam = lam
        tau = self.M @ qacc + bias
        wk.qacc[:] = qacc
        wk.v[:] = J @ qacc + wk.drift  # the model's ÿ (on ROWS: the QP's v)
        wk.wrench[:] = lam[:6]
        wk.u[:] = tau[6:] - Jc[:, 6:].T @ lam
        return wk.u
