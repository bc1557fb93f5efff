"""Per-step kinematic cache: site positions, Jacobians and Jacobian drifts J̇q̇.

All outputs of the controller are functions of a handful of points and one frame:
the pelvis centre H, the two hip joints H_L/H_R, the trunk's top, both soles, and both feet's
orientations.  :class:`Kinematics` evaluates each of those once per state with
``mj_jacSite``/``mj_jacBody`` and ``mj_jacDot`` into preallocated buffers; the output classes in
:mod:`contourwalk.control.outputs` only combine them.

Units: positions in m, Jacobians in m/(generalized unit), drifts in m/s².
"""

from __future__ import annotations

import mujoco
import numpy as np

from contourwalk.model.biped import SIDES, Biped


class Point:
    """A site's world position p (3,), Jacobian J (3, nv) and drift J̇q̇ (3,)."""

    __slots__ = ("J", "Jdot", "body", "drift", "p", "site", "v")

    def __init__(self, site: int, body: int, nv: int):
        self.site, self.body = site, body
        self.p = np.zeros(3)
        self.J = np.zeros((3, nv))
        self.Jdot = np.zeros((3, nv))
        self.drift = np.zeros(3)
        self.v = np.zeros(3)


class Frame:
    """A body's rotation R (3, 3), rotational Jacobian Jr (3, nv), drift J̇r q̇ and ω."""

    __slots__ = ("Jr", "Jrdot", "R", "body", "drift", "point_site", "w")

    def __init__(self, body: int, point_site: int, nv: int):
        self.body, self.point_site = body, point_site
        self.R = np.eye(3)
        self.Jr = np.zeros((3, nv))
        self.Jrdot = np.zeros((3, nv))
        self.drift = np.zeros(3)
        self.w = np.zeros(3)


class Kinematics:
    """Evaluate every point and frame the outputs need, at the state in ``data``.

    ``update(data)`` requires that ``data`` holds current kinematics (after ``mj_forward`` or
    ``mj_step1``).  Points: ``hip``, ``hip_L``, ``hip_R``, ``trunk_top``, ``sole_L``, ``sole_R``;
    frames: ``foot_L``, ``foot_R``.
    """

    def __init__(self, biped: Biped):
        self.biped = biped
        m = biped.model
        nv = m.nv
        b = biped
        self.points: dict[str, Point] = {
            "hip": Point(b.site_hip, b.pelvis, nv),
            "hip_L": Point(b.hip_site["L"], b.pelvis, nv),
            "hip_R": Point(b.hip_site["R"], b.pelvis, nv),
            "trunk_top": Point(b.site_trunk_top, int(m.site_bodyid[b.site_trunk_top]), nv),
        }
        for s in SIDES:
            self.points[f"sole_{s}"] = Point(b.sole[s], b.foot[s], nv)
        self.frames: dict[str, Frame] = {f"foot_{s}": Frame(b.foot[s], b.sole[s], nv) for s in SIDES}
        self.qvel = np.zeros(nv)

    def update(self, data: mujoco.MjData) -> Kinematics:
        m = self.biped.model
        qvel = self.qvel
        qvel[:] = data.qvel
        for pt in self.points.values():
            pt.p[:] = data.site_xpos[pt.site]
            mujoco.mj_jacSite(m, data, pt.J, None, pt.site)
            mujoco.mj_jacDot(m, data, pt.Jdot, None, pt.p, pt.body)
            np.dot(pt.Jdot, qvel, out=pt.drift)
            np.dot(pt.J, qvel, out=pt.v)
        for fr in self.frames.values():
            fr.R[:] = data.xmat[fr.body].reshape(3, 3)
            mujoco.mj_jacBody(m, data, None, fr.Jr, fr.body)
            mujoco.mj_jacDot(m, data, None, fr.Jrdot, data.site_xpos[fr.point_site], fr.body)
            np.dot(fr.Jrdot, qvel, out=fr.drift)
            np.dot(fr.Jr, qvel, out=fr.w)
        return self

    def foot_jacobian(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """The 6 x nv Jacobian of foot ``side`` at its sole point [translation; rotation] and its drift."""
        pt, fr = self.points[f"sole_{side}"], self.frames[f"foot_{side}"]
        return np.vstack([pt.J, fr.Jr]), np.concatenate([pt.drift, fr.drift])
