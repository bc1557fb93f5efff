"""How the stance foot is held (the paper assumes full static contact), and what the ground must
supply to hold it.

``held``: MuJoCo's contacts arrest the landing foot; at the end of the contact transient (the
landing foot's slowest moment) a weld to a mocap anchor placed at the foot's landing pose is
switched on through ``d.eq_active``; it is released at the next touchdown.
``contact``: contacts alone.

In both, :meth:`Support.measure` gives the stance foot's slip (m) and rotation (rad) since landing
and the ground wrench on it (contacts + weld, from ``cfrc_ext`` after mj_rnePostConstraint),
its centre of pressure relative to the sole rectangle (``cop_margin``, m, negative outside) and
its friction ratio |F_xy| / F_z.
"""

from __future__ import annotations

import mujoco
import numpy as np

from .impact import cop_margin
from .model import SIDES, Biped

SUPPORT_MODES = ("held", "contact")


def _quat_angle(q1: np.ndarray, q2: np.ndarray) -> float:
    d = abs(float(np.dot(q1, q2)))
    return 2.0 * float(np.arccos(min(1.0, d)))


class Support:
    def __init__(self, biped: Biped, mode: str = "held"):
        if mode not in SUPPORT_MODES:
            raise ValueError(f"support must be one of {SUPPORT_MODES}")
        self.biped = biped
        self.mode = mode
        self.landing_pos = {s: np.zeros(3) for s in SIDES}
        self.landing_quat = {s: np.array([1.0, 0, 0, 0]) for s in SIDES}
        self.wrench = np.zeros(6)  # [F; τ about the sole point], world axes
        self._contact_force = np.zeros(6)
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
        data.eq_active[self.biped.weld[side]] = 0

    def mark_landing(self, data: mujoco.MjData, side: str) -> None:
        """Record the foot's pose as its landing pose (slip and rotation are measured from it)."""
        b = self.biped
        self.landing_pos[side][:] = data.xpos[b.foot[side]]
        self.landing_quat[side][:] = data.xquat[b.foot[side]]

    # -------------------------------------------------------------- measures
    def foot_contact_normal(self, data: mujoco.MjData, side: str) -> float:
        """Total normal contact force (N) on foot ``side`` (valid after mj_step / mj_forward)."""
        g = self.biped.foot_geom[side]
        total = 0.0
        f = self._contact_force
        for i in range(data.ncon):
            c = data.contact[i]
            if c.geom1 == g or c.geom2 == g:
                mujoco.mj_contactForce(self.biped.model, data, i, f)
                total += f[0]
        return total

    def measure(self, data: mujoco.MjData, side: str) -> dict:
        """Slip, rotation, ground wrench, centre-of-pressure margin and friction ratio of the stance
        foot.  Calls mj_rnePostConstraint (after mj_step the state's constraint forces are current)."""
        b, m = self.biped, self.biped.model
        mujoco.mj_rnePostConstraint(m, data)
        fb = b.foot[side]
        cf = data.cfrc_ext[fb]  # [torque about subtree com of the root; force]
        c = data.subtree_com[m.body_rootid[fb]]
        p = data.site_xpos[b.sole[side]]
        F = cf[3:]
        tau = cf[:3] + np.cross(c - p, F)
        self.wrench[:3], self.wrench[3:] = F, tau
        slip = float(np.linalg.norm((data.xpos[fb] - self.landing_pos[side])[:2]))
        rot = _quat_angle(data.xquat[fb], self.landing_quat[side])
        R = data.xmat[fb].reshape(3, 3)
        Fl, Tl = R.T @ F, R.T @ tau
        if Fl[2] > self.min_normal:
            cop = np.array([-Tl[1] / Fl[2], Tl[0] / Fl[2]])
            margin = cop_margin(b, side, cop)
            fr = float(np.hypot(Fl[0], Fl[1]) / Fl[2])
        else:
            cop, margin, fr = np.array([np.nan, np.nan]), np.nan, np.nan
        return {"slip": slip, "rotation": rot, "cop": cop, "cop_margin": margin, "friction_ratio": fr,
                "normal_force": float(Fl[2])}
