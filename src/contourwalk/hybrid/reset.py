"""The reset of the hybrid loop (eq. 2, 4): the rigid impact map and the coordinate swap.

MuJoCo's contacts produce the touchdown itself; :class:`ImpactReset` gives what the paper's reset
map predicts at the same pre-impact state, for the comparison, and the swap (the landing leg
becomes the stance leg).  :class:`LandingTransient` finds MuJoCo's post-impact state when the
landing foot is not held at once (contacts alone): the foot's slowest moment after touchdown.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from contourwalk.model.biped import Biped, other
from contourwalk.model.coords import paper_q, q11_dofs
from contourwalk.model.impact import double_support_impact, mass_matrix, rigid_impact
from contourwalk.model.kinematics import Kinematics


@dataclass
class Impact:
    """One touchdown: MuJoCo's impact against the analytic rigid map."""

    t: float
    landing: str
    qvel_pre: np.ndarray
    qvel_post_mujoco: np.ndarray | None = None
    qvel_post_analytic: np.ndarray | None = None
    impulse_analytic: np.ndarray | None = None
    impulse_mujoco: np.ndarray | None = None
    assumptions_hold: bool = False
    violations: list = field(default_factory=list)
    t_settled: float | None = None  # when MuJoCo's post-impact velocity was taken
    surface_time: float | None = None  # when z_sw <= 0 with ż_sw < 0 first held in this step
    # the map's assumptions with the old stance foot's corners allowed the gait's lift_tol of downward speed
    assumptions_hold_gait: bool = False
    qvel_post_double_support: np.ndarray | None = None  # the double-support map (model.impact)
    trailing_kept: bool = False  # whether the trailing foot stays on the ground in it

    @property
    def velocity_rel_error(self) -> float | None:
        """‖q̇⁺_MuJoCo − q̇⁺_map‖ / ‖q̇⁺_map − q̇⁻‖: ill-posed where the velocity jump is small."""
        if self.qvel_post_mujoco is None:
            return None
        den = np.linalg.norm(self.qvel_post_analytic - self.qvel_pre)
        return float(np.linalg.norm(self.qvel_post_mujoco - self.qvel_post_analytic) / max(den, 1e-12))

    def _abs(self, post: np.ndarray | None) -> float | None:
        if self.qvel_post_mujoco is None or post is None:
            return None
        return float(np.linalg.norm(self.qvel_post_mujoco - post) / max(np.linalg.norm(self.qvel_pre), 1e-12))

    @property
    def velocity_abs_error(self) -> float | None:
        """‖q̇⁺_MuJoCo − q̇⁺_map‖ / ‖q̇⁻‖ (the rigid map of eq. 2)."""
        return self._abs(self.qvel_post_analytic)

    @property
    def velocity_abs_error_double_support(self) -> float | None:
        """‖q̇⁺_MuJoCo − q̇⁺_DS‖ / ‖q̇⁻‖ with the double-support map (the trailing foot unilateral)."""
        return self._abs(self.qvel_post_double_support)


class ImpactReset:
    """Δ of eq. (2) at a touchdown: the rigid map's prediction and the swapped stance leg."""

    def __init__(self, plant: Biped, lift_tol: float = 0.0):
        """lift_tol (m/s per m/s of the hip's speed): how fast the gait lets the old stance foot's corners
        move down at touchdown (its optimizer's bound, gaitopt's lift_tol)."""
        self.plant, self.lift_tol = plant, lift_tol
        self._scratch = mujoco.MjData(plant.model)
        # (one forward pass, one set of points and frames and one M for both maps: made once, reused)
        self._kin = Kinematics(plant)
        self._M = np.zeros((plant.model.nv, plant.model.nv))

    def prepare(self) -> None:
        """Load the compiled functions a touchdown calls (the points and frames), at the model's qpos0."""
        d, m = self._scratch, self.plant.model
        d.qpos[:], d.qvel[:] = m.qpos0, 0.0
        self._forward(d)
        self._kin.update(d)

    def _forward(self, d: mujoco.MjData) -> None:
        """The stages the maps read (points, frames, Jacobians, M): no collision, no constraint solve."""
        m = self.plant.model
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_makeM(m, d)
        mujoco.mj_comVel(m, d)

    def __call__(self, t: float, qpos: np.ndarray, qvel_pre: np.ndarray, stance: str,
                 surface_time: float | None = None) -> Impact:
        """The touchdown of the swing leg at the pre-impact state (qpos, qvel_pre) of stance ``stance``:
        an :class:`Impact` whose ``landing`` leg is the new stance leg."""
        d = self._scratch
        d.qpos[:], d.qvel[:] = qpos, qvel_pre
        self._forward(d)
        kin, M = self._kin.update(d), mass_matrix(self.plant, d, self._M)
        new = other(stance)
        res = rigid_impact(self.plant, d, landing=new, kin=kin, M=M)
        ds = double_support_impact(self.plant, d, new, kin=kin, single=res, M=M)
        # the old stance foot's corners may move down at lift_tol per m/s of the hip's speed (the gait's bound)
        tol = max(1e-6, self.lift_tol * abs(float(qvel_pre[0])))
        gait_ok = [v for v in res.violations if not (v.startswith("old stance") and res.old_stance_vz_min >= -tol)]
        return Impact(t=t, landing=new, qvel_pre=np.array(qvel_pre), qvel_post_analytic=res.qvel_post,
                      impulse_analytic=res.impulse, assumptions_hold=res.assumptions_hold,
                      violations=list(res.violations), surface_time=surface_time, assumptions_hold_gait=not gait_ok,
                      qvel_post_double_support=ds.qvel_post, trailing_kept=ds.trailing_kept)


def paper_reset_map(biped: Biped, data: mujoco.MjData, stance: str):
    """Δ_L (or Δ_R) of eq. (2) in the paper's coordinates: (q⁻, q̇⁻) -> (q⁺, q̇⁺), all in R^11
    (q11: the paper's 9 plus the swing ankle).  ``stance`` is the pre-impact stance leg.

    The impact is computed in MuJoCo's coordinates and the swap is the relabelling
    q⁺ = q11 of the new stance leg.  Returns (q_pre, qd_pre, q_post, qd_post, ImpactResult).
    """
    new = other(stance)
    res = rigid_impact(biped, data, landing=new)
    d_pre, d_post = q11_dofs(biped, stance), q11_dofs(biped, new)
    q_pre = np.concatenate([paper_q(biped, data.qpos, stance),
                            data.qpos[[biped.qadr[f"ankle_pitch_{new}"], biped.qadr[f"ankle_roll_{new}"]]]])
    q_post = np.concatenate([paper_q(biped, data.qpos, new),
                             data.qpos[[biped.qadr[f"ankle_pitch_{stance}"], biped.qadr[f"ankle_roll_{stance}"]]]])
    return q_pre, res.qvel_pre[d_pre], q_post, res.qvel_post[d_post], res


class LandingTransient:
    """After a touchdown on contacts alone: MuJoCo's post-impact state is taken at the landing foot's
    slowest moment (its sole speed |v| + (L/2)|ω|), at most ``settle_max`` s after touchdown."""

    def __init__(self, impact: Impact, settle_max: float):
        self.impact = impact
        self.settle_max = settle_max
        self.slowest = np.inf

    def __call__(self, t: float, speed: float, qvel: np.ndarray, t_end: float) -> bool:
        """One step that began at time t with the landing foot's speed (m/s) and velocity qvel, and
        ended at t_end: whether the transient is over (the impact then holds MuJoCo's q̇⁺)."""
        if speed < self.slowest:  # slower than ever since touchdown
            self.slowest = speed
            self.impact.qvel_post_mujoco = np.array(qvel)
            self.impact.t_settled = t
            return t_end - self.impact.t >= self.settle_max
        return True
