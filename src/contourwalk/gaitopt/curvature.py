"""Theorem 2's conditions A1-A3 for a gait walked along a circle of curvature kappa by the hip-yaw biped
(issue 18, docs/contours.md): the touchdown state on the zero-error manifold of the 13 curved outputs,
the rigid impact (eq. 2), the swap, the outputs and their rates after it.

On the line (kappa = 0) these are ``gait check``'s rows of the paper's model (with two more rows, the
headings, which vanish there); on a circle they say which rows curvature breaks and by how much.
"""

from __future__ import annotations

import mujoco
import numpy as np

from contourwalk.control import contour as cg
from contourwalk.control.contour_outputs import NY_YAW, OUTPUT_NAMES_YAW, S_STANCE, curved_linearize
from contourwalk.control.gait import Gait
from contourwalk.control.manifold import ManifoldEvaluator
from contourwalk.control.outputs import pattern, work
from contourwalk.model.biped import Biped, ModelParams, yaw_state
from contourwalk.model.impact import rigid_impact
from contourwalk.model.kinematics import bind, robot


class CurvedManifold:
    """The 13 curved outputs of the hip-yaw biped at (qpos, qvel) for one contour, stance and step."""

    def __init__(self, yaw: Biped, gait: Gait, contour: cg.Contour):
        self.yaw, self.gait, self.contour = yaw, gait, contour
        self.m, self.d = yaw.model, mujoco.MjData(yaw.model)
        self.rb, self.wk = robot(yaw), work(yaw.nv, yaw.nu, NY_YAW)
        self.pat = pattern(gait.phis(), gait.sigmas() if gait.has_sway else None)
        self.dat = bind(self.m, self.d)
        self.track = np.zeros(3)
        self._loc = np.zeros((3, cg.LOCATE))

    def stance(self, side: str, qpos: np.ndarray) -> None:
        """A step of stance leg ``side``: theta's origin at that sole's closest point."""
        self.side = side
        self.wk.step[0].stance = 0 if side == "L" else 1
        self.d.qpos[:] = qpos
        mujoco.mj_forward(self.m, self.d)
        p = self.d.site_xpos[self.yaw.sole[side]]
        cg.locate(self.contour.segments, p[0], p[1], 0.0, self._loc[2])
        self.track[:] = self._loc[2, cg.S]
        self.sole_pos = p.copy()
        self.foot_mat = self.d.xmat[self.yaw.foot[side]].copy()

    def outputs(self, qpos, qvel, s_d=(0.0, 0.0, 0.0)):
        """(y, ẏ, J) at (qpos, qvel) with s_d = (s_d, ṡ_d, s̈_d)."""
        d = self.d
        d.qpos[:], d.qvel[:] = qpos, qvel
        mujoco.mj_forward(self.m, d)
        hint = self.track[S_STANCE]
        tr = np.array([hint, hint, self.track[S_STANCE]])
        curved_linearize(self.dat, self.rb, self.pat, np.asarray(s_d, float), self.wk, self.contour.segments, tr,
                         self._loc[0], self._loc[1], np.zeros(self.yaw.nv))
        return self.wk.y.copy(), self.wk.ydot.copy(), self.wk.A[6:].copy()

    def stance_residual(self, qpos) -> tuple[np.ndarray, np.ndarray]:
        """The stance sole's position and its foot's rotation from this step's (6,), and J_st (6, nv)."""
        d, side = self.d, self.side
        d.qpos[:] = qpos
        mujoco.mj_forward(self.m, d)
        J = np.zeros((6, self.yaw.nv))
        mujoco.mj_jacSite(self.m, d, J[:3], J[3:], self.yaw.sole[side])
        R = d.xmat[self.yaw.foot[side]].reshape(3, 3)
        E = self.foot_mat.reshape(3, 3).T @ R
        rot = 0.5 * np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
        return np.r_[d.site_xpos[self.yaw.sole[side]] - self.sole_pos, rot], J

    def solve(self, qpos, s_d: float, iters: int = 40, tol: float = 1e-12) -> np.ndarray:
        """qpos near ``qpos`` with every output zero at r_m(H) = s_d and the stance foot where it is (Newton)."""
        q = qpos.copy()
        for _ in range(iters):
            y, _, J = self.outputs(q, np.zeros(self.yaw.nv), (s_d, 0.0, 0.0))
            r_st, J_st = self.stance_residual(q)
            res = np.r_[r_st, y]
            if np.abs(res).max() < tol:
                return q
            dq = np.linalg.solve(np.vstack([J_st, J]), -res)
            mujoco.mj_integratePos(self.m, q, dq, 1.0)
        raise np.linalg.LinAlgError("no configuration on the curved manifold near the straight gait's")


def impact_rows(gait: Gait, kappa: float, params: ModelParams | None = None) -> dict:
    """A1-A3 of the gait on a circle of curvature ``kappa`` (1/m; > 0 turning left), left stance landing
    the right foot: ``{"A1": y⁺ (13,), "A3": ẏ⁺ per unit θ̇⁻ (13,), "A2": θ̇⁺/θ̇⁻ - 1, "names": ...}``
    (row 0's rate in A3 is ṙ_m⁺ - ṡ_d with ṡ_d = θ̇⁻: A2 in metres per second per m/s)."""
    params = (params or ModelParams()).replace(robot="yaw")
    yaw = Biped(params)
    twin = Biped(params.replace(robot="paper"))
    contour = cg.line() if kappa == 0 else cg.circle(1.0 / abs(kappa), "left" if kappa > 0 else "right")
    ev = ManifoldEvaluator(twin, gait)
    q9 = ev.configuration("L", gait.theta_end, 0.0)
    q0, _ = yaw_state(twin, yaw, q9, np.zeros(twin.nv))
    man = CurvedManifold(yaw, gait, contour)
    man.stance("L", q0)
    # the left sole's closest point is theta's origin; the hip at theta* along the path
    s_h = man.track[S_STANCE] + gait.theta_end
    q = man.solve(q0, s_h)
    man.stance("L", q)  # (the foot's pose is the solved one's: unchanged to 1e-12)
    # q̇⁻ on the manifold with θ̇ = 1: [J_st; J_y] q̇ = [0; ṡ_d = 1 (row 0); 0]
    _, J_st = man.stance_residual(q)
    _, _, J = man.outputs(q, np.zeros(yaw.nv), (s_h, 1.0, 0.0))
    rhs = np.zeros(6 + NY_YAW)
    rhs[6] = 1.0
    qd = np.linalg.solve(np.vstack([J_st, J]), rhs)
    d = man.d
    d.qpos[:], d.qvel[:] = q, qd
    mujoco.mj_forward(yaw.model, d)
    imp = rigid_impact(yaw, d, landing="R")
    # after the swap: right stance, theta from the landed foot's closest point
    man.stance("R", q)
    y_post, yd_post, _ = man.outputs(q, imp.qvel_post, (s_h, 1.0, 0.0))
    theta_dot_post = yd_post[0] + 1.0
    return {"names": OUTPUT_NAMES_YAW, "A1": y_post, "A3": yd_post, "A2": theta_dot_post - 1.0,
            "assumptions_hold": imp.assumptions_hold, "violations": list(imp.violations)}


def curvature_table(gait: Gait, kappas, params: ModelParams | None = None) -> tuple[str, list[str]]:
    """``gait check --curvature``'s table: A1 (the largest |y⁺|), A2 and each row's A3 per unit θ̇⁻ at every
    curvature, and the rigid map's assumptions; (text, the curvatures whose A1 or assumptions fail)."""
    cols = [impact_rows(gait, float(k), params) for k in kappas]
    head = "| curvature (1/m) | " + " | ".join(f"{k:g}" for k in kappas) + " |"
    lines = [head, "|---|" + "---|" * len(cols)]
    lines.append("| A1: max \\|y⁺\\| (≤ 1e-8) | " + " | ".join(f"{np.abs(c['A1']).max():.1e}" for c in cols) + " |")
    lines.append("| A2: θ̇⁺/θ̇⁻ − 1 | " + " | ".join(f"{c['A2']:+.1e}" for c in cols) + " |")
    for i, name in enumerate(OUTPUT_NAMES_YAW[1:], start=1):
        lines.append(f"| A3[{name}] per unit θ̇⁻ | " + " | ".join(f"{c['A3'][i]:+.1e}" for c in cols) + " |")
    lines.append("| impact assumptions | " + " | ".join("hold" if c["assumptions_hold"] else "; ".join(c["violations"])
                                                       for c in cols) + " |")
    bad = [f"{k:g}" for k, c in zip(kappas, cols, strict=True)
           if np.abs(c["A1"]).max() > 1e-8 or not c["assumptions_hold"]]
    return "\n".join(lines), bad
