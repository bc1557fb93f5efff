"""How the stance foot is held (the paper assumes full static contact), and what the ground must
supply to hold it.

``held``: MuJoCo's contacts arrest the landing foot; at the end of the contact transient (the
landing foot's slowest moment) a weld to a mocap anchor placed at the foot's landing pose is
switched on through ``d.eq_active``; it is released at the next touchdown.
``contact``: contacts alone.

In both, :meth:`Support.measure` gives the stance foot's slip (m) and rotation (rad) since landing,
the ground's contact wrench on it (the foot-floor contacts alone, :meth:`Support.contact_wrench`) and
the weld's (the rest of ``cfrc_ext`` after mj_rnePostConstraint: zero without a weld), and the
contact wrench's centre of pressure relative to the sole rectangle (``cop_margin``, m, negative
outside) and friction ratio |F_xy| / F_z; :meth:`Support.measure_rows` computes the same for every
step of a run at once (the log's columns).
"""

from __future__ import annotations

import mujoco
import numpy as np

from contourwalk.hybrid import flow
from contourwalk.model.biped import SIDES, Biped, other
from contourwalk.model.foot import cop_from_wrench, cop_margin
from contourwalk.model.kinematics import bind, robot

SUPPORT_MODES = ("held", "contact")
NAN = float("nan")


def _quat_angle(q1: np.ndarray, q2: np.ndarray) -> float:
    """Rotation angle (rad) between two unit quaternions: 4 asin(|q1 - ±q2| / 2), the chord form
    (2 arccos|q1·q2| loses half the digits at small angles)."""
    s = 1.0 if float(np.dot(q1, q2)) >= 0.0 else -1.0
    return 4.0 * float(np.arcsin(min(1.0, 0.5 * float(np.linalg.norm(q1 - s * q2)))))


class Support:
    def __init__(self, biped: Biped, mode: str = "held"):
        if mode not in SUPPORT_MODES:
            raise ValueError(f"support must be one of {SUPPORT_MODES}")
        self.biped = biped
        self.mode = mode
        self.landing_pos = {s: np.zeros(3) for s in SIDES}
        self.landing_quat = {s: np.array([1.0, 0, 0, 0]) for s in SIDES}
        self._robot = robot(biped)
        self._bound = (None, None)
        # below this normal force (N) the centre of pressure and friction ratio are undefined
        # (reported as NaN); the normal force itself is logged, a negative one means lift-off
        self.min_normal = 0.02 * biped.total_mass * biped.params.gravity

    # -------------------------------------------------------------- held foot
    def hold(self, data: mujoco.MjData, side: str) -> None:
        """Place side's anchor at the foot's current pose and switch its weld on (held mode)."""
        b = self.biped
        self.landing_pos[side][:] = data.xpos[b.foot[side]]
        self.landing_quat[side][:] = data.xquat[b.foot[side]]
        if self.mode != "held":
            return
        mid = b.anchor_mocap[side]
        data.mocap_pos[mid] = data.xpos[b.foot[side]]
        data.mocap_quat[mid] = data.xquat[b.foot[side]]
        data.eq_active[b.weld[side]] = 1

    def release(self, data: mujoco.MjData, side: str) -> None:
        if self.mode == "held":
            data.eq_active[self.biped.weld[side]] = 0

    def mark_landing(self, data: mujoco.MjData, side: str) -> None:
        """Record the foot's pose as its landing pose (slip and rotation are measured from it)."""
        b = self.biped
        self.landing_pos[side][:] = data.xpos[b.foot[side]]
        self.landing_quat[side][:] = data.xquat[b.foot[side]]

    # -------------------------------------------------------------- measures
    def _contacts(self, data: mujoco.MjData, side: str) -> tuple[np.ndarray, float]:
        if self._bound[0] is not data:
            self._bound = (data, bind(self.biped.model, data))
        wrench = np.zeros(6)
        other_normal = flow.foot_contacts(self._bound[1], self._robot, SIDES.index(side), wrench)
        return wrench, other_normal

    def foot_contact_normal(self, data: mujoco.MjData, side: str) -> float:
        """Total normal contact force (N) on foot ``side`` (valid after mj_step / mj_forward)."""
        return float(self._contacts(data, other(side))[1])

    def contact_wrench(self, data: mujoco.MjData, side: str) -> np.ndarray:
        """The ground contacts' wrench on foot ``side``: [F (N); τ (N·m) about its sole point], world
        axes, the sum of mj_contactForce over the foot's contacts (valid after mj_step / mj_forward)."""
        return self._contacts(data, side)[0]

    def total_wrench(self, data: mujoco.MjData, side: str) -> np.ndarray:
        """Every external wrench on foot ``side`` (contacts + weld, from ``cfrc_ext``; calls
        mj_rnePostConstraint): [F; τ about its sole point], world axes."""
        b, m = self.biped, self.biped.model
        mujoco.mj_rnePostConstraint(m, data)
        fb = b.foot[side]
        cf = data.cfrc_ext[fb]  # [torque about subtree com of the root; force]
        c = data.subtree_com[m.body_rootid[fb]]
        p = data.site_xpos[b.sole[side]]
        return np.concatenate([cf[3:], cf[:3] + np.cross(c - p, cf[3:])])

    def measure(self, data: mujoco.MjData, side: str) -> dict:
        """Slip, rotation, the contact and weld wrenches, and the contact wrench's centre-of-pressure
        margin and friction ratio, of the stance foot (after mj_step the constraint forces are current)."""
        b = self.biped
        total = self.total_wrench(data, side)
        wrench = self.contact_wrench(data, side)
        fb = b.foot[side]
        slip = float(np.linalg.norm((data.xpos[fb] - self.landing_pos[side])[:2]))
        rot = _quat_angle(data.xquat[fb], self.landing_quat[side])
        R = data.xmat[fb].reshape(3, 3)
        Fl, Tl = R.T @ wrench[:3], R.T @ wrench[3:]
        if Fl[2] > self.min_normal:
            cop = cop_from_wrench(Fl, Tl)
            margin = cop_margin(b.params, side, cop)
            fr = float(np.hypot(Fl[0], Fl[1]) / Fl[2])
        else:
            cop, margin, fr = np.array([np.nan, np.nan]), np.nan, np.nan
        return {"slip": slip, "rotation": rot, "cop": cop, "cop_margin": margin, "friction_ratio": fr,
                "normal_force": float(Fl[2]), "wrench": wrench, "weld_wrench": total - wrench}

    # -------------------------------------------------------------- the log's measures, per row
    def measure_rows(self, side: np.ndarray, wrench: np.ndarray, cfrc: np.ndarray, com: np.ndarray,
                     sole: np.ndarray, pos: np.ndarray, quat: np.ndarray, mat: np.ndarray,
                     landing_pos: np.ndarray, landing_quat: np.ndarray) -> dict[str, np.ndarray]:
        """:meth:`measure` for many steps at once (the loop's log, derived after the run): each
        argument holds one row per step, of the stance foot ``side`` (0 = L, 1 = R): its contact
        wrench (:meth:`contact_wrench`), its ``cfrc_ext`` after mj_rnePostConstraint, the subtree com
        of its root, the sole point, the foot's position, quaternion and rotation (row-major 9), and
        the landing pose.  Returns slip (m), rotation (rad), cop_margin (m) and friction_ratio of the
        contact wrench, and the weld's wrench (n, 6; total minus contact), the same numbers as
        :meth:`measure` to rounding."""
        F = cfrc[:, 3:]
        T = cfrc[:, :3] + np.cross(com - sole, F)  # torque about the root's subtree com moved to the sole
        weld = np.concatenate([F, T], axis=1) - wrench
        slip = np.hypot(pos[:, 0] - landing_pos[:, 0], pos[:, 1] - landing_pos[:, 1])
        sign = np.where(np.einsum("ij,ij->i", quat, landing_quat) >= 0.0, 1.0, -1.0)[:, None]
        rotation = 4.0 * np.arcsin(np.minimum(1.0, 0.5 * np.linalg.norm(quat - sign * landing_quat, axis=1)))
        margin, friction = self.cop_friction_rows(side, mat, wrench)
        return {"slip": slip, "rotation": rotation, "cop_margin": margin, "friction_ratio": friction,
                "weld_wrench": weld}

    def cop_friction_rows(self, side: np.ndarray, mat: np.ndarray, wrench: np.ndarray):
        """(cop_margin, friction_ratio) of ground wrenches [F; T about the sole point] (world axes,
        one row per step) on the foot ``side`` (0 = L, 1 = R) with rotation ``mat`` (row-major 9):
        as foot.cop_margin of foot.cop_from_wrench in the foot's frame, NaN where the normal
        force is at most ``min_normal``."""
        R = mat.reshape(-1, 3, 3)
        Fl = np.einsum("nji,nj->ni", R, wrench[:, :3])  # Rᵀ F
        Tl = np.einsum("nji,nj->ni", R, wrench[:, 3:])
        ok = Fl[:, 2] > self.min_normal
        with np.errstate(divide="ignore", invalid="ignore"):
            margin = cop_margin(self.biped.params, side, cop_from_wrench(Fl, Tl))
            friction = np.hypot(Fl[:, 0], Fl[:, 1]) / Fl[:, 2]
        return np.where(ok, margin, NAN), np.where(ok, friction, NAN)
