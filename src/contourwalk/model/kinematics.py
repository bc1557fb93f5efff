"""The points and frames the outputs use, at one state: positions, Jacobians, drifts J̇q̇, velocities.

All outputs of the controller are functions of six points and three frames: the pelvis centre H,
the hip joints H_L, H_R, the trunk's top, both soles (:class:`Point`), and the feet's and the
pelvis' rotations (:class:`Frame`).  :func:`kinematics` evaluates them once per state into a
:class:`PointsAndFrames` record; it is compiled (Numba, MuJoCo's C API through
contourwalk.model.mjapi) and is the one implementation: the compiled loop calls it, and
:class:`Kinematics` is a named view of its record for Python callers.

Units: positions in m, Jacobians in m/(generalized unit), drifts in m/s².
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import mujoco
import numpy as np
from numba import njit

from contourwalk.config.jitopts import LOOP
from contourwalk.model.biped import PAPER, SIDES, Biped
from contourwalk.model.linalg import copy, matvec, zero
from contourwalk.model.mjapi import LAYOUT, mj_jacDot, mj_jacSite


class Point(IntEnum):
    """The points of the outputs (rows of PointsAndFrames.position)."""

    HIP = 0
    HIP_L = 1
    HIP_R = 2
    TRUNK_TOP = 3
    SOLE_L = 4
    SOLE_R = 5


class Frame(IntEnum):
    """The frames of the outputs (rows of PointsAndFrames.rotation_jacobian)."""

    FOOT_L = 0
    FOOT_R = 1
    PELVIS = 2


SOLE = (Point.SOLE_L, Point.SOLE_R)  # by stance code 0 = L, 1 = R
HIP_SIDE = (Point.HIP_L, Point.HIP_R)
POINT_NAMES = {Point.HIP: "hip", Point.HIP_L: "hip_L", Point.HIP_R: "hip_R", Point.TRUNK_TOP: "trunk_top",
               Point.SOLE_L: "sole_L", Point.SOLE_R: "sole_R"}
FRAME_NAMES = {Frame.FOOT_L: "foot_L", Frame.FOOT_R: "foot_R", Frame.PELVIS: "pelvis"}


class Data(NamedTuple):
    """Views of one MjData (its buffers never move) and the two addresses, for compiled code."""

    m: int
    d: int
    qpos: np.ndarray
    qvel: np.ndarray
    qacc: np.ndarray
    ctrl: np.ndarray
    qfrc_bias: np.ndarray
    xpos: np.ndarray
    xquat: np.ndarray
    xmat: np.ndarray
    site_xpos: np.ndarray
    cvel: np.ndarray
    subtree_com: np.ndarray
    cfrc_ext: np.ndarray
    xfrc_applied: np.ndarray
    geom_xpos: np.ndarray
    geom_xmat: np.ndarray
    warnings: np.ndarray  # d.warning[:].number
    scratch: np.ndarray  # for reading contacts: a contact record (mjapi.contact_record), then 6 for mj_contactForce
    layout: np.ndarray  # mjapi.LAYOUT (as an argument: a global array would compile the readers twice)


def bind(model: mujoco.MjModel, data: mujoco.MjData) -> Data:
    """The views of ``data`` (of ``model``) that compiled code reads and writes."""
    return Data(model._address, data._address, data.qpos, data.qvel, data.qacc, data.ctrl, data.qfrc_bias,
                data.xpos, data.xquat, data.xmat, data.site_xpos, data.cvel, data.subtree_com, data.cfrc_ext,
                data.xfrc_applied, data.geom_xpos, data.geom_xmat, data.warning.number,
                np.zeros(LAYOUT[5] // 8 + 8), LAYOUT.copy())


class Robot(NamedTuple):
    """The model's ids for compiled code: ``sites`` of the points (in :class:`Point`'s order),
    ``bodies`` of those sites, ``feet`` [foot_L, foot_R] bodies, ``geoms`` [foot_L, foot_R], ``roots``
    (the feet's root bodies, for subtree_com), the trunk hinge's qpos and dof address, the hip width
    w (m), nv and nu (the hinges)."""

    sites: np.ndarray
    bodies: np.ndarray
    feet: np.ndarray
    geoms: np.ndarray
    roots: np.ndarray
    trunk_qadr: int
    trunk_dof: int
    w: float
    nv: int
    nu: int


def robot(biped: Biped) -> Robot:
    """The ids of ``biped``; raises ValueError for a model without the structure :func:`kinematics`
    uses (the pelvis as the free joint's body with the hip site at its origin, the hip joints'
    sites on the pelvis)."""
    m, b = biped.model, biped
    if not (m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE and m.jnt_bodyid[0] == b.pelvis and m.jnt_dofadr[0] == 0
            and m.site_bodyid[b.site_hip] == b.pelvis and not np.any(m.site_pos[b.site_hip])
            and all(m.site_bodyid[b.hip_site[s]] == b.pelvis for s in "LR")):
        raise ValueError("the kernel needs the pelvis as the free joint's body with the hip site at its origin")
    sites = np.array([b.site_hip, b.hip_site["L"], b.hip_site["R"], b.site_trunk_top, b.sole["L"], b.sole["R"]])
    feet = np.array([b.foot["L"], b.foot["R"]])
    return Robot(sites, m.site_bodyid[sites].astype(np.int64), feet, np.array([b.foot_geom["L"], b.foot_geom["R"]]),
                 m.body_rootid[feet].astype(np.int64), b.qadr["trunk"], b.dof["trunk"], PAPER["w"], m.nv, m.nu)


class PointsAndFrames(NamedTuple):
    """What :func:`kinematics` computes: per point (:class:`Point`) its position (m), Jacobian,
    drift J̇q̇ and velocity; per frame (:class:`Frame`) its rotational Jacobian (world axes), drift
    and angular velocity; scratch for mj_jacDot."""

    position: np.ndarray  # (6, 3)
    jacobian: np.ndarray  # (6, 3, nv)
    drift: np.ndarray  # (6, 3)
    velocity: np.ndarray  # (6, 3)
    rotation_jacobian: np.ndarray  # (3, 3, nv)
    rotation_drift: np.ndarray  # (3, 3)
    angular_velocity: np.ndarray  # (3, 3)
    jac_dot: np.ndarray  # (2, 3, nv) scratch


def points_and_frames(nv: int) -> PointsAndFrames:
    z = np.zeros
    n, f = len(Point), len(Frame)
    return PointsAndFrames(z((n, 3)), z((n, 3, nv)), z((n, 3)), z((n, 3)), z((f, 3, nv)), z((f, 3)), z((f, 3)),
                           z((2, 3, nv)))


@njit(cache=True, inline="always")
def _from_mujoco(data, robot, kin, k, frame):
    """Point k's Jacobian, drift and velocity from MuJoCo (mj_jacSite, mj_jacDot) and, with
    frame >= 0, its body's rotational Jacobian, drift and angular velocity into that frame's slot."""
    site, body = robot.sites[k], robot.bodies[k]
    copy(kin.position[k], data.site_xpos[site])
    jr = kin.rotation_jacobian[frame].ctypes.data if frame >= 0 else 0
    dr = kin.jac_dot[1].ctypes.data if frame >= 0 else 0
    mj_jacSite(data.m, data.d, kin.jacobian[k].ctypes.data, jr, site)
    mj_jacDot(data.m, data.d, kin.jac_dot[0].ctypes.data, dr, data.site_xpos[site].ctypes.data, body)
    matvec(kin.jac_dot[0], data.qvel, kin.drift[k])
    matvec(kin.jacobian[k], data.qvel, kin.velocity[k])
    if frame >= 0:
        matvec(kin.jac_dot[1], data.qvel, kin.rotation_drift[frame])
        matvec(kin.rotation_jacobian[frame], data.qvel, kin.angular_velocity[frame])


@njit(**LOOP)
def kinematics(data, robot, kin):
    """The points and frames at the state in ``data`` (current position and velocity stages, after
    mj_forward or mj_step1) into ``kin`` (a PointsAndFrames)."""
    nv = robot.nv
    HIP, PELVIS = Point.HIP, Frame.PELVIS
    # the pelvis carries the free joint and H at its origin (checked by robot()): J_H = [I 0],
    # J_r = [0 R 0] (world linear, local angular velocity), and both drifts are zero (R [ω]x ω = 0)
    R = data.xmat[robot.bodies[HIP]]
    Jh, Jr, om = kin.jacobian[HIP], kin.rotation_jacobian[PELVIS], kin.angular_velocity[PELVIS]
    zero(Jh)
    zero(Jr)
    for i in range(3):
        Jh[i, i] = 1.0
        for j in range(3):
            Jr[i, 3 + j] = R[3 * i + j]
        kin.position[HIP, i], kin.drift[HIP, i] = data.site_xpos[robot.sites[HIP], i], 0.0
        kin.velocity[HIP, i] = data.qvel[i]
        kin.rotation_drift[PELVIS, i] = 0.0
    matvec(Jr, data.qvel, om)
    # the hip joints H_L, H_R are points of the pelvis, r from H: J = J_H - [r]x J_r, J̇q̇ = ω × (ω × r)
    p, Jp, dp, vp = kin.position, kin.jacobian, kin.drift, kin.velocity
    for k in HIP_SIDE:
        copy(p[k], data.site_xpos[robot.sites[k]])
        r0, r1, r2 = p[k, 0] - p[HIP, 0], p[k, 1] - p[HIP, 1], p[k, 2] - p[HIP, 2]
        for j in range(nv):
            Jp[k, 0, j] = Jh[0, j] - (r1 * Jr[2, j] - r2 * Jr[1, j])
            Jp[k, 1, j] = Jh[1, j] - (r2 * Jr[0, j] - r0 * Jr[2, j])
            Jp[k, 2, j] = Jh[2, j] - (r0 * Jr[1, j] - r1 * Jr[0, j])
        w0, w1, w2 = om[1] * r2 - om[2] * r1, om[2] * r0 - om[0] * r2, om[0] * r1 - om[1] * r0  # ω × r
        dp[k, 0] = om[1] * w2 - om[2] * w1
        dp[k, 1] = om[2] * w0 - om[0] * w2
        dp[k, 2] = om[0] * w1 - om[1] * w0
        vp[k, 0], vp[k, 1], vp[k, 2] = vp[HIP, 0] + w0, vp[HIP, 1] + w1, vp[HIP, 2] + w2
    # the trunk's top and the soles (with their feet's rotation) from MuJoCo
    _from_mujoco(data, robot, kin, Point.TRUNK_TOP, -1)
    _from_mujoco(data, robot, kin, Point.SOLE_L, Frame.FOOT_L)
    _from_mujoco(data, robot, kin, Point.SOLE_R, Frame.FOOT_R)


# (compiled once, not inlined: the loop and Python callers share one compiled function and its cache)
evaluate = kinematics


# ---------------------------------------------------------------------- the named view
class PointView:
    """A point's world position p (3,), Jacobian J (3, nv), drift J̇q̇ (3,) and velocity v (3,):
    views of the row of a PointsAndFrames record."""

    __slots__ = ("J", "body", "drift", "p", "site", "v")

    def __init__(self, kin: PointsAndFrames, k: int, site: int, body: int):
        self.site, self.body = site, body
        self.p, self.J, self.drift, self.v = kin.position[k], kin.jacobian[k], kin.drift[k], kin.velocity[k]


class FrameView:
    """A body's rotation R (3, 3), rotational Jacobian Jr (3, nv, world axes), drift J̇r q̇ and ω."""

    __slots__ = ("Jr", "R", "body", "drift", "w")

    def __init__(self, kin: PointsAndFrames, k: int, body: int):
        self.body = body
        self.R = np.eye(3)
        self.Jr, self.drift, self.w = kin.rotation_jacobian[k], kin.rotation_drift[k], kin.angular_velocity[k]


class Kinematics:
    """The points and frames of :func:`kinematics` at the state in ``data``, by name.

    ``update(data)`` requires that ``data`` holds current kinematics (after ``mj_forward`` or
    ``mj_step1``).  Points: ``hip``, ``hip_L``, ``hip_R``, ``trunk_top``, ``sole_L``, ``sole_R``;
    frames: ``foot_L``, ``foot_R``, ``pelvis``.
    """

    def __init__(self, biped: Biped):
        self.biped = biped
        self.robot = robot(biped)
        self.record = kin = points_and_frames(biped.nv)
        self.points = {POINT_NAMES[k]: PointView(kin, k, int(self.robot.sites[k]), int(self.robot.bodies[k]))
                       for k in Point}
        bodies = {Frame.FOOT_L: biped.foot["L"], Frame.FOOT_R: biped.foot["R"], Frame.PELVIS: biped.pelvis}
        self.frames = {FRAME_NAMES[k]: FrameView(kin, k, bodies[k]) for k in Frame}
        self.qvel = np.zeros(biped.nv)
        self._bound: tuple = (None, None)

    def bound(self, data: mujoco.MjData) -> Data:
        """The compiled views of ``data`` (made once per MjData)."""
        if self._bound[0] is not data:
            self._bound = (data, bind(self.biped.model, data))
        return self._bound[1]

    def update(self, data: mujoco.MjData) -> Kinematics:
        evaluate(self.bound(data), self.robot, self.record)
        self.read(data)
        return self

    def read(self, data: mujoco.MjData) -> None:
        """Refresh what the record does not hold (q̇, the frames' rotations) after a compiled
        function computed the record at the state in ``data``."""
        self.qvel[:] = data.qvel
        for fr in self.frames.values():
            fr.R[:] = data.xmat[fr.body].reshape(3, 3)

    def foot_jacobian(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """The 6 x nv Jacobian of foot ``side`` at its sole point [translation; rotation] and its drift."""
        pt, fr = self.points[f"sole_{side}"], self.frames[f"foot_{side}"]
        return np.vstack([pt.J, fr.Jr]), np.concatenate([pt.drift, fr.drift])


__all__ = ["SIDES", "Data", "Frame", "Kinematics", "Point", "PointsAndFrames", "Robot", "bind", "kinematics", "robot"]
