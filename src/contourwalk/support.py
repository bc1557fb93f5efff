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

from math import acos, hypot

import mujoco
import numpy as np

from .impact import cop_margin
from .model import SIDES, Biped

SUPPORT_MODES = ("held", "contact")
NAN = float("nan")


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
        m = biped.model
        # per side: (foot body, its root body, sole site) for measure_fast
        self._ids = {s: (biped.foot[s], int(m.body_rootid[biped.foot[s]]), biped.sole[s]) for s in SIDES}
        self._bound = None
        p = biped.params  # the sole rectangle of impact.cop_margin: half sizes and the cop's lateral shift
        self._sole_box = {s: (p.foot_length / 2, p.foot_width / 2, (1.0 if s == "L" else -1.0) * p.foot_inset)
                          for s in SIDES}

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
        if data.ncon == 0:
            return 0.0
        g = self.biped.foot_geom[side]
        total = 0.0
        f = self._contact_force
        for i, (g1, g2) in enumerate(data.contact.geom.tolist()):
            if g1 == g or g2 == g:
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

    def _bind(self, data: mujoco.MjData) -> None:
        """Per side, views of the rows measure_fast and needed read (MjData buffers never move)."""
        self._rows = {s: (data.cfrc_ext[fb], data.subtree_com[root], data.site_xpos[sole], data.xpos[fb],
                          data.xquat[fb], data.xmat[fb]) for s, (fb, root, sole) in self._ids.items()}
        self._bound = data

    def measure_fast(self, data: mujoco.MjData, side: str) -> tuple[float, float, float, float, float]:
        """:meth:`measure` in float arithmetic, for the per-step log: ``(slip, rotation, cop_margin,
        friction_ratio, normal_force)``, the wrench in ``self.wrench``.  The same numbers (to rounding)."""
        if data is not self._bound:
            self._bind(data)
        cfrc, com, sole, pos, quat, mat = self._rows[side]
        mujoco.mj_rnePostConstraint(self.biped.model, data)
        t0, t1, t2, F0, F1, F2 = cfrc.tolist()  # [torque about the root's subtree com; force]
        c, p = com.tolist(), sole.tolist()
        rx, ry, rz = c[0] - p[0], c[1] - p[1], c[2] - p[2]
        T0, T1, T2 = t0 + ry * F2 - rz * F1, t1 + rz * F0 - rx * F2, t2 + rx * F1 - ry * F0  # + (c - p) x F
        self.wrench[:] = (F0, F1, F2, T0, T1, T2)
        x, lp = pos.tolist(), self.landing_pos[side].tolist()
        slip = hypot(x[0] - lp[0], x[1] - lp[1])
        q, lq = quat.tolist(), self.landing_quat[side].tolist()
        rot = 2.0 * acos(min(1.0, abs(q[0] * lq[0] + q[1] * lq[1] + q[2] * lq[2] + q[3] * lq[3])))
        R = mat.tolist()  # row-major; F_local = Rᵀ F
        Fl2 = R[2] * F0 + R[5] * F1 + R[8] * F2  # the normal force in the foot's frame
        margin, friction = self._cop_friction(R, side, F0, F1, F2, T0, T1, T2)
        return slip, rot, margin, friction, Fl2

    def _cop_friction(self, R, side, F0, F1, F2, T0, T1, T2) -> tuple[float, float]:
        """(cop_margin, friction_ratio) of a ground wrench [F; T about the sole point] (world axes) on
        foot ``side`` with rotation R (row-major list); NaN, NaN below ``min_normal``."""
        Fl0, Fl1, Fl2 = (R[0] * F0 + R[3] * F1 + R[6] * F2, R[1] * F0 + R[4] * F1 + R[7] * F2,
                         R[2] * F0 + R[5] * F1 + R[8] * F2)
        if not Fl2 > self.min_normal:
            return NAN, NAN
        Tl0, Tl1 = R[0] * T0 + R[3] * T1 + R[6] * T2, R[1] * T0 + R[4] * T1 + R[7] * T2
        # impact.cop_margin of cop = (-Tl1 / Fl2, Tl0 / Fl2): distance to the sole rectangle's boundary
        hx, hy, shift = self._sole_box[side]
        dx, dy = hx - abs(-Tl1 / Fl2), hy - abs(Tl0 / Fl2 + shift)
        margin = min(dx, dy) if dx >= 0 and dy >= 0 else -hypot(min(dx, 0.0), min(dy, 0.0))
        return margin, hypot(Fl0, Fl1) / Fl2

    def needed(self, data: mujoco.MjData, side: str, wrench) -> tuple[float, float]:
        """(cop_margin, friction_ratio) of the wrench the controller needs from the ground (its
        model's λ): with ``support: contact`` this, not what the contacts gave, tells whether a real
        foot of this size could have held."""
        if data is not self._bound:
            self._bind(data)
        R = self._rows[side][5].tolist()  # the foot's xmat row (a view, see _bind)
        w = wrench.tolist() if isinstance(wrench, np.ndarray) else [float(x) for x in wrench]
        return self._cop_friction(R, side, *w)
