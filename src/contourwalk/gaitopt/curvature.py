"""Theorem 2's conditions A1-A3 for a gait walked along a circle of curvature kappa by the hip-yaw biped
(issue 18, docs/contours.md): the touchdown state on the zero-error manifold of the 13 curved outputs,
the rigid impact (eq. 2), the swap, the outputs and their rates after it.

On the line (kappa = 0) these are ``gait check``'s rows of the paper's model (with two more rows, the
headings, which vanish there); on a circle they say which rows curvature breaks and by how much.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from contourwalk.control import contour as cg
from contourwalk.control.contour_outputs import NY_YAW, OUTPUT_NAMES_YAW, S_STANCE, curved_linearize
from contourwalk.control.gait import Gait
from contourwalk.control.manifold import ManifoldEvaluator
from contourwalk.control.outputs import pattern, work
from contourwalk.model.biped import Biped, ModelParams, other, yaw_state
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


def impact_rows(gait: Gait, kappa: float, params: ModelParams | None = None, stance: str = "L") -> dict:
    """A1-A3 of the gait on a circle of curvature ``kappa`` (1/m; > 0 turning left), the ``stance`` leg's
    touchdown: ``{"A1": y⁺ (13,), "A3": ẏ⁺ per unit θ̇⁻ (13,), "A2": θ̇⁺/θ̇⁻ - 1, "names": ...}``
    (row 0's rate in A3 is ṙ_m⁺ - ṡ_d with ṡ_d = θ̇⁻: A2 in metres per second per m/s)."""
    params = (params or ModelParams()).replace(robot="yaw")
    y, yd, imp = impact_state(gait, kappa, stance, Biped(params), Biped(params.replace(robot="paper")))
    return {"names": OUTPUT_NAMES_YAW, "A1": y, "A3": yd, "A2": float(yd[0]),
            "assumptions_hold": imp.assumptions_hold, "violations": list(imp.violations)}


def curvature_table(gait: Gait, kappas, params: ModelParams | None = None) -> tuple[str, list[str]]:
    """``gait check --curvature``'s table: A1 (the largest |y⁺|), A2 and each row's A3 per unit θ̇⁻ at every
    curvature, for both touchdowns (L: the left stance's, landing the right foot), and the rigid map's
    assumptions; (text, the curvatures whose A1 or assumptions fail)."""
    cases = [(float(k), st) for k in kappas for st in "LR"]
    cols = [impact_rows(gait, k, params, st) for k, st in cases]
    kappas = [k for k, _ in cases]
    head = "| curvature (1/m), stance | " + " | ".join(f"{k:g}, {st}" for k, st in cases) + " |"
    lines = [head, "|---|" + "---|" * len(cols)]
    lines.append("| A1: max \\|y⁺\\| (≤ 1e-8) | " + " | ".join(f"{np.abs(c['A1']).max():.1e}" for c in cols) + " |")
    lines.append("| A2: θ̇⁺/θ̇⁻ − 1 | " + " | ".join(f"{c['A2']:+.1e}" for c in cols) + " |")
    for i, name in enumerate(OUTPUT_NAMES_YAW[1:], start=1):
        lines.append(f"| A3[{name}] per unit θ̇⁻ | " + " | ".join(f"{c['A3'][i]:+.1e}" for c in cols) + " |")
    lines.append("| impact assumptions | " + " | ".join("hold" if c["assumptions_hold"] else "; ".join(c["violations"])
                                                       for c in cols) + " |")
    bad = sorted({f"{k:g}" for k, c in zip(kappas, cols, strict=True)
                  if np.abs(c["A1"]).max() > 1e-8 or not c["assumptions_hold"]})
    return "\n".join(lines), bad


# ---------------------------------------------------------------------- a gait family over curvature
def impact_state(gait: Gait, kappa: float, stance: str, yaw: Biped, twin: Biped):
    """The touchdown of stance ``stance`` on the circle of curvature kappa: (the manifold evaluator after the
    swap, qpos, q̇⁺, the rigid impact)."""
    contour = cg.line() if kappa == 0 else cg.circle(1.0 / abs(kappa), "left" if kappa > 0 else "right")
    ev = ManifoldEvaluator(twin, gait)
    q9 = ev.configuration(stance, gait.theta_end, 0.0)
    q0, _ = yaw_state(twin, yaw, q9, np.zeros(twin.nv))
    man = CurvedManifold(yaw, gait, contour)
    man.stance(stance, q0)
    s_h = man.track[S_STANCE] + gait.theta_end  # the hip at theta* along the path
    q = man.solve(q0, s_h)
    man.stance(stance, q)
    _, J_st = man.stance_residual(q)
    _, _, J = man.outputs(q, np.zeros(yaw.nv), (s_h, 1.0, 0.0))
    rhs = np.zeros(6 + NY_YAW)
    rhs[6] = 1.0  # q̇⁻ on the manifold with θ̇ = 1: [J_st; J_y] q̇ = [0; ṡ_d = 1 (row 0); 0]
    qd = np.linalg.solve(np.vstack([J_st, J]), rhs)
    d = man.d
    d.qpos[:], d.qvel[:] = q, qd
    mujoco.mj_forward(yaw.model, d)
    imp = rigid_impact(yaw, d, landing=other(stance))
    man.stance(other(stance), q)  # after the swap: theta from the landed foot's closest point
    y, yd, _ = man.outputs(q, imp.qvel_post, (s_h, 1.0, 0.0))
    return y, yd, imp


# the coefficients a curvature member re-solves (rows of h_c: 3 x_h2sw, 4 y_h2sw, 5 z_sw, 6 z_h) and the
# conditions they meet at each touchdown (rows of the 13 outputs: 0 A2, 1 r_c, 5-8 the absorbed pattern rows)
END_SLOPE_ROWS = (3, 4)  # a_{M-1}: the landing foot's horizontal velocity (the line's optimizer: A2 and y_h)
START_ROWS = (3, 4, 5, 6)  # a_1 of the next step: the rows whose post-impact rates the pattern absorbs
CONDITION_ROWS = (0, 1, 5, 6, 7, 8)


def _member(gait: Gait, kappa: float, x: np.ndarray) -> Gait:
    M = gait.order
    aL, aR = gait.a_for("L"), gait.a_for("R")
    for side, a, k in (("L", aL, 0), ("R", aR, 2)):
        for j, r in enumerate(END_SLOPE_ROWS):
            a[r, M - 1] += x[k + j]
    for j, r in enumerate(START_ROWS):
        aR[r, 1] += x[4 + j]  # the right stance begins at the left stance's touchdown
        aL[r, 1] += x[8 + j]
    g = copy.copy(gait)
    g.a, g.a_right, g.curvature = aL, aR, float(kappa)
    return g


def _conditions(gait: Gait, kappa: float, yaw: Biped, twin: Biped) -> np.ndarray:
    r = []
    for stance in "LR":
        _, yd, _ = impact_state(gait, kappa, stance, yaw, twin)
        r += [yd[i] for i in CONDITION_ROWS]
    return np.array(r)


def curved_member(gait: Gait, kappa: float, params: ModelParams | None = None, tol: float = 1e-11,
                  iters: int = 8, progress=None) -> Gait:
    """The member of a family over curvature for kappa (1/m): ``gait`` with, for each stance, the end slopes of
    x_h2sw and y_h2sw (the landing foot's horizontal velocity) and the next step's start slopes of x_h2sw,
    y_h2sw, z_sw, z_h re-solved (Newton, 12 unknowns) so that on the circle of curvature kappa A2, A3[r_c] and
    the absorbed rows' A3 vanish at both touchdowns, as the line's optimizer makes them on the line; A1 holds
    on any circle by itself.  The left and right patterns then differ (the inner and the outer foot)."""
    params = (params or ModelParams()).replace(robot="yaw")
    yaw, twin = Biped(params), Biped(params.replace(robot="paper"))
    x = np.zeros(12)
    for it in range(iters):
        r = _conditions(_member(gait, kappa, x), kappa, yaw, twin)
        if progress is not None:
            progress(f"curvature {kappa:g}: iteration {it}, largest condition {np.abs(r).max():.3g}")
        if np.abs(r).max() < tol:
            break
        J = np.zeros((12, 12))
        for j in range(12):
            e = np.zeros(12)
            e[j] = 1e-6
            J[:, j] = (_conditions(_member(gait, kappa, x + e), kappa, yaw, twin) - r) / 1e-6
        x = x - np.linalg.solve(J, r)
    else:
        raise np.linalg.LinAlgError(f"the curvature member for {kappa:g} 1/m did not converge ({np.abs(r).max():.3g})")
    g = _member(gait, kappa, x)
    g.name = f"{gait.name}_k{kappa:g}"
    g.notes = (f"{gait.name} re-solved for a circle of curvature {kappa:g} 1/m (contourwalk gait optimize "
               "--curvature, docs/contours.md): the end slopes of x_h2sw, y_h2sw and the start slopes of x_h2sw, "
               "y_h2sw, z_sw, z_h per stance, so that A2, A3[r_c] and the absorbed rows' A3 vanish there")
    return g


def write_curvature_family(members: list[Gait], out, name: str) -> list[str]:
    """Each member to ``<out stem>_k<curvature>.yaml`` beside the family file ``out``, then ``out`` listing them
    (every file atomically); the members' file names."""
    from pathlib import Path

    from contourwalk.config.atomic import atomic_write

    out = Path(out)
    names = []
    for g in members:
        path = out.with_name(f"{out.stem}_k{g.curvature:+.2f}{out.suffix}")
        g.save(path)
        names.append(path.name)
    atomic_write(out, "# contourwalk gait family over curvature (docs/contours.md): members made by "
                      "`contourwalk gait optimize --curvature`\n"
                      f"name: {name}\nmembers: [{', '.join(names)}]\n")
    return names
