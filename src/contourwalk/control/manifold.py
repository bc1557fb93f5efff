"""States on the zero-error manifold of the outputs (y = ẏ = 0): what the gait prescribes.

On the manifold of eq. (11) the configuration is q = D(theta, -y_st, phi(theta)) (the inverse map
of the paper's remark, since phi_1..3 = 0), the velocity is the one with ẏ = 0 and
θ̇ = ṡ_d, and the acceleration is the one with ÿ = 0 (with θ̈ = s̈_d).  Used for initial states,
by the gait optimizer (torques and ground wrench along a step) and by the hybrid-invariance tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from contourwalk.control.dynamics import StanceSolver
from contourwalk.control.gait import Gait
from contourwalk.control.outputs import OutputFunction
from contourwalk.model.biped import Biped
from contourwalk.model.coords import inverse_map, pinned_basis, place_on_stance_foot, q11_qadr, qpos_from_paper
from contourwalk.model.kinematics import Kinematics


@dataclass
class ManifoldState:
    qpos: np.ndarray
    qvel: np.ndarray
    qacc: np.ndarray
    u: np.ndarray  # hinge torques, N·m
    wrench: np.ndarray  # ground wrench on the stance foot [F N; τ N·m about the sole point]
    x_st: float
    y_st: float


class ManifoldEvaluator:
    """Evaluates manifold states of a gait for one biped; reuses one MjData."""

    def __init__(self, biped: Biped, gait: Gait):
        self.biped = biped
        self.gait = gait
        self.data = mujoco.MjData(biped.model)
        self.kin = Kinematics(biped)
        self.out = OutputFunction(biped, gait.phis(), gait.sigmas() if gait.has_sway else None)
        self.out.bind(self.data)
        self.solver = StanceSolver(biped)

    def y_st(self, stance: str) -> float:
        """The stance foot's lateral position on the periodic gait: y_st = -y_land for the left
        stance (its foot landed at sigma_R(theta*) + phi_5R(theta*) = -y_land), +y_land mirrored
        (y_land = y_std without a sway)."""
        yl = self.gait.y_land
        return -yl if stance == "L" else yl

    def configuration(self, stance: str, theta: float, x_st: float = 0.0,
                      y_st: float | None = None) -> np.ndarray:
        """qpos on the manifold at phase theta (m): D(theta, sigma(theta) - y_st, phi(theta)), stance sole
        at (x_st, y_st)."""
        y_st = self.y_st(stance) if y_st is None else y_st
        hc = self.gait.phi(stance)(theta)
        hc[:3] = 0.0
        sigma = float(self.gait.sigma(stance)(theta)[0])
        q = inverse_map(self.biped, theta, sigma - y_st, hc, stance)
        return qpos_from_paper(self.biped, q, stance, (x_st, y_st), self.data)

    def solve_outputs(self, qpos: np.ndarray, stance: str, x_st: float, t: float, s_d,
                      y_target: np.ndarray, iters: int = 30, tol: float = 1e-12) -> np.ndarray:
        """qpos near ``qpos`` whose outputs y(t, q) (eq. 11) equal ``y_target`` (11,), by Newton
        steps on the hinge angles with the stance foot kept flat at its place."""
        b, d = self.biped, self.data
        d.qpos[:] = qpos
        d.qvel[:] = 0.0
        sd = s_d(t)
        for _ in range(iters):
            mujoco.mj_forward(b.model, d)
            kin = self.kin.update(d)
            y, _, J, _ = self.out.evaluate(kin, stance, x_st, t, sd)
            r = y_target - y
            if np.max(np.abs(r)) < tol:
                break
            T, _ = pinned_basis(b, kin, stance)
            dq11 = np.linalg.solve(J @ T, r)
            d.qpos[q11_qadr(b, stance)] += dq11
            place_on_stance_foot(b, d, stance, (x_st, float(d.site_xpos[b.sole[stance]][1])))
        else:
            raise ValueError("initial output errors: Newton iteration did not converge")
        return d.qpos.copy()

    def state(self, stance: str, theta: float, theta_dot: float, theta_ddot: float = 0.0,
              x_st: float = 0.0, y_st: float | None = None, qpos: np.ndarray | None = None,
              ydot: np.ndarray | None = None) -> ManifoldState:
        """The manifold state at phase theta moving at θ̇ (m/s) with θ̈ (m/s²).

        With ``qpos`` given (e.g. off the manifold), the velocity still makes ẏ = ``ydot`` (default 0)
        and the acceleration makes ÿ = 0.
        """
        b, d = self.biped, self.data
        y_st = self.y_st(stance) if y_st is None else y_st
        d.qpos[:] = self.configuration(stance, theta, x_st, y_st) if qpos is None else qpos
        d.qvel[:] = 0.0
        mujoco.mj_forward(b.model, d)
        kin = self.kin.update(d)
        x_h = kin.points["hip"].p[0]
        sd = (x_h, theta_dot, theta_ddot)
        _, _, J, _ = self.out.evaluate(kin, stance, x_st, 0.0, sd)
        Jst, _ = kin.foot_jacobian(stance)
        rhs = np.zeros(b.nv)
        rhs[6] = theta_dot  # row 0 of J_y q̇ = ṡ_d (ẏ_0 = J_x q̇ - ṡ_d = 0)
        if ydot is not None:
            rhs[6:] += ydot
        d.qvel[:] = np.linalg.solve(np.vstack([Jst, J]), rhs)
        mujoco.mj_forward(b.model, d)
        kin = self.kin.update(d)
        _, _, J, drift = self.out.evaluate(kin, stance, x_st, 0.0, sd)
        qacc, u, wrench = self.solver.solve(d, kin, stance, J, -drift)
        return ManifoldState(d.qpos.copy(), d.qvel.copy(), qacc.copy(), u.copy(), wrench.copy(), x_st, y_st)
