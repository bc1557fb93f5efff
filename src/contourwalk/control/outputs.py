"""The outputs of eq. (11) with the sway and the swing foot's tilt: value, Jacobian, drift, rate.

    y = [x_h - s_d(t), y_h - sigma(theta), h_c(q) - phi(theta), n_x,sw, n_y,sw]      (:class:`Output`)

h_c(q) of eq. (8) is [q9, theta_r,h, theta_p,h, x_h2sw, y_h2sw, z_sw, z_h]; theta = x̄_h = x_h - x_st
is the phase (m), sigma(theta) the gait's lateral sway (0: the paper's contour error y_h), phi(theta)
the walking pattern (eq. 9); the two tilt rows are MuJoCo's addition (the paper's swing foot is
massless).  Every row is a function of the points and frames of contourwalk.model.kinematics; its
drift is the part of ÿ that does not depend on q̈ (ÿ = J q̈ + drift, the terms of eq. 12).

:func:`outputs` is the one implementation (compiled; the loop runs it).  :class:`OutputFunction` is
a named view of it for Python callers, and :func:`raw_rows` the same rows with a zero pattern and
s_d = 0 (x_h, y_h, h_c(q), the tilt: what the gait optimizer constrains).
"""

from __future__ import annotations

from math import asin, atan2, sqrt
from typing import NamedTuple

import numpy as np
from numba import njit

from contourwalk.config.jitopts import LOOP
from contourwalk.config.names import (  # noqa: F401 (the rows' names, re-exported)
    N_OUTPUTS,
    OUTPUT_NAMES,
    PATTERN_FIRST,
    PATTERN_NAMES,
    PATTERN_ROWS,
    TILT_ROWS,
    Output,
)
from contourwalk.control.bezier import Bezier, bezier
from contourwalk.model.biped import SIDES, Biped
from contourwalk.model.kinematics import HIP_SIDE, SOLE, Frame, Kinematics, Point, kinematics, points_and_frames
from contourwalk.model.linalg import combine, matvec


class Pattern(NamedTuple):
    """The walking pattern of one gait, per stance (0 = L, 1 = R): ``a`` (2, 8, M+1) Bezier
    coefficients of [sigma, phi_1 .. phi_7] (eq. 9; sigma = 0 without a sway), theta_0, theta* (m)."""

    a: np.ndarray
    theta0: float
    theta_end: float
    basis: np.ndarray  # (3, M+1) scratch


def pattern(phi: dict[str, Bezier], sway: dict[str, Bezier] | None = None) -> Pattern:
    """From the gait's Bezier objects per stance (``Gait.phis()``, ``Gait.sigmas()`` or None)."""
    bz = phi["L"]
    a = np.zeros((2, 1 + len(PATTERN_ROWS), bz.M + 1))
    for i, st in enumerate(SIDES):
        a[i, 1:] = phi[st].a
        if sway is not None:
            a[i, 0] = sway[st].a[0]
    return Pattern(a, bz.theta0, bz.theta_end, np.zeros((3, bz.M + 1)))


def zero_pattern() -> Pattern:
    """phi = sigma = 0: the outputs are then the raw rows [x_h - s_d, y_h, h_c(q), the tilt]."""
    return Pattern(np.zeros((2, 1 + len(PATTERN_ROWS), 3)), -1.0, 1.0, np.zeros((3, 3)))


STEP = np.dtype([("stance", np.int64),  # 0 = L, 1 = R
                 ("x_st", np.float64),  # the stance foot's x at the step's start (m), eq. (11)
                 ("theta", np.float64),  # the phase x_h - x_st at the last evaluation (m)
                 ("theta_dot", np.float64),  # m/s
                 ("phase_fraction", np.float64),  # (theta - theta_0) / step length (1 at theta*)
                 ("condition", np.float64),  # cond([J_st; J_y]) when last checked
                 ("calls", np.int64),  # stance solves so far
                 ("condition_every", np.int64)])  # check the condition every this many solves (0: never)


def step_record() -> np.recarray:
    return np.zeros(1, STEP).view(np.recarray)


class Work(NamedTuple):
    """The controller's per-call inputs (``step``), results and scratch (one set per controller)."""

    step: np.recarray  # one STEP record
    kinematics: object  # contourwalk.model.kinematics.PointsAndFrames
    y: np.ndarray  # (ny,)
    ydot: np.ndarray
    v: np.ndarray  # the command, eq. (13)
    drift: np.ndarray
    A: np.ndarray  # (6 + ny, nv): [J_st; J_y] (J_y: the output Jacobian)
    b: np.ndarray  # (6 + ny,)
    qacc: np.ndarray  # (nv,) predicted q̈
    tau: np.ndarray  # (nv,) M q̈ + bias
    u: np.ndarray  # (nu,) hinge torques (N·m)
    wrench: np.ndarray  # (6,) [F; T about the stance sole point], world axes: the λ of eq. (12)
    pattern: np.ndarray  # (3, 8) [sigma, phi] and their first and second derivatives at theta
    LU: np.ndarray  # (6 + ny, nv) scratch (the solve's LU factors; the condition number's AᵀA)
    piv: np.ndarray
    # (nv,) the external generalized force the stance solve assumes (N, N·m; eq. 12 with it), zero unless a
    # disturbance observer (contourwalk.control.disturbance) writes its estimate here
    disturbance: np.ndarray
    eigen: np.ndarray  # (3, nv) scratch of the condition number


def work(nv: int, nu: int | None = None, ny: int = N_OUTPUTS) -> Work:
    z = np.zeros
    nu = nv - 6 if nu is None else nu
    return Work(step_record(), points_and_frames(nv), z(ny), z(ny), z(ny), z(ny), z((6 + ny, nv)), z(6 + ny), z(nv),
                z(nv), z(nu), z(6), z((3, 1 + len(PATTERN_ROWS))), z((6 + ny, nv)), np.zeros(6 + ny, dtype=np.int64), z(nv),
                z((3, nv)))


# ---------------------------------------------------------------------- rows shared by every contour
# (the straight line's outputs below and the curved ones, contourwalk.control.contour_outputs)
@njit(cache=True, inline="always")
def trunk_joint_row(data, robot, y, J, drift, r):
    """q9 (the trunk hinge, rad): value, Jacobian row r, drift (zero)."""
    y[r], drift[r] = data.qpos[robot.trunk_qadr], 0.0
    for j in range(robot.nv):
        J[r, j] = 1.0 if j == robot.trunk_dof else 0.0


@njit(cache=True, inline="always")
def hip_roll_row(p, Jp, dp, vp, stance, w, y, J, drift, r):
    """theta_r,h = asin(dz / w), dz = z(H_sw) - z(H_st) (rad; w the hip width, m) into row r."""
    a, b = HIP_SIDE[1 - stance], HIP_SIDE[stance]
    ratio = (p[a, 2] - p[b, 2]) / w
    c = sqrt(1.0 - ratio * ratio)
    g, h = 1.0 / (w * c), ratio / (w**2 * c**3)  # d theta / d dz, d2 theta / d dz2
    dzdot = vp[a, 2] - vp[b, 2]
    y[r] = asin(ratio)
    combine(J[r], g, Jp[a, 2], -g, Jp[b, 2])
    drift[r] = g * (dp[a, 2] - dp[b, 2]) + h * dzdot * dzdot


@njit(cache=True, inline="always")
def height_rows(p, Jp, dp, sole, theta_jacobian, y, J, drift, r_sole, r_hip):
    """z_sw (the swing sole's height) and z_h (the hip's), m, into rows r_sole and r_hip."""
    HIP = Point.HIP
    y[r_sole], drift[r_sole] = p[sole, 2], dp[sole, 2]
    combine(J[r_sole], 1.0, Jp[sole, 2], 0.0, theta_jacobian)
    y[r_hip], drift[r_hip] = p[HIP, 2], dp[HIP, 2]
    combine(J[r_hip], 1.0, Jp[HIP, 2], 0.0, theta_jacobian)


@njit(cache=True, inline="always")
def swing_tilt_rows(R, Jr, al, om, y, J, drift, r_nx):
    """The swing foot level: its sole normal n = R e_z (R: the foot's rotation, row-major), with
    ṅ = ω × n, n̈ = α × n + ω × (ω × n); n_x into row r_nx, n_y into r_nx + 1."""
    n0, n1, n2 = R[2], R[5], R[8]
    wn = om[0] * n0 + om[1] * n1 + om[2] * n2
    ww = om[0] * om[0] + om[1] * om[1] + om[2] * om[2]
    y[r_nx], drift[r_nx] = n0, (al[1] * n2 - al[2] * n1) + om[0] * wn - n0 * ww
    combine(J[r_nx], n2, Jr[1], -n1, Jr[2])
    r = r_nx + 1
    y[r], drift[r] = n1, (al[2] * n0 - al[0] * n2) + om[1] * wn - n1 * ww
    combine(J[r], n0, Jr[2], -n2, Jr[0])


@njit(cache=True, inline="always")
def subtract_pattern(y, J, drift, ph, dph, ddph, theta_jacobian, theta_drift, theta_dot, first):
    """Rows first .. first + len(ph) - 1 minus the pattern: h(q) - phi(theta) (eq. 11), by the chain
    rule through the phase theta (its Jacobian row, drift and rate)."""
    for i in range(ph.shape[0]):
        r = first + i
        y[r] -= ph[i]
        combine(J[r], 1.0, J[r], -dph[i], theta_jacobian)
        drift[r] -= dph[i] * theta_drift + ddph[i] * theta_dot * theta_dot


@njit(**LOOP)
def outputs(data, robot, pattern, s_d, work):
    """y, J (into A's last rows), drift and ẏ of eq. (11), with the sway and the swing foot's tilt, at
    the points and frames in work.kinematics, for the stance and x_st in work.step; the phase theta
    and its rate into work.step.  s_d = (s_d, ṡ_d, s̈_d) (m, m/s, m/s²)."""
    step = work.step[0]
    st = step.stance
    sw = 1 - st
    kin = work.kinematics
    HIP = Point.HIP
    p, Jp, dp, vp = kin.position, kin.jacobian, kin.drift, kin.velocity
    y, J, drift = work.y, work.A[6:], work.drift
    Jx = Jp[HIP, 0]
    theta, thd = p[HIP, 0] - step.x_st, vp[HIP, 0]  # the phase theta = x̄_h (m)
    step.theta, step.theta_dot = theta, thd
    step.phase_fraction = (theta - pattern.theta0) / (pattern.theta_end - pattern.theta0)
    ph, dph, ddph = work.pattern[0], work.pattern[1], work.pattern[2]  # [sigma, phi_1 .. phi_7], derivatives
    bezier(pattern.a[st], pattern.theta0, pattern.theta_end, theta, ph, dph, ddph, pattern.basis)
    # x_h - s_d(t)
    X = Output.X_H
    y[X] = p[HIP, 0] - s_d[0]
    combine(J[X], 1.0, Jx, 0.0, Jx)
    drift[X] = dp[HIP, 0] - s_d[2]
    # h(q) of the contour row and of h_c (eq. 8), each value, Jacobian row, drift:
    # y_h
    r = Output.Y_H
    y[r], drift[r] = p[HIP, 1], dp[HIP, 1]
    combine(J[r], 1.0, Jp[HIP, 1], 0.0, Jx)
    # q9
    trunk_joint_row(data, robot, y, J, drift, Output.Q9.value)
    # theta_r,h = asin(dz / w), dz = z(H_sw) - z(H_st)
    hip_roll_row(p, Jp, dp, vp, st, robot.w, y, J, drift, Output.THETA_RH.value)
    # theta_p,h = atan2(dx, dz) of the trunk top relative to H
    r, T = Output.THETA_PH, Point.TRUNK_TOP
    dx, dz = p[T, 0] - p[HIP, 0], p[T, 2] - p[HIP, 2]
    r2 = dx * dx + dz * dz
    gx, gz = dz / r2, -dx / r2
    hxx, hzz, hxz = -2 * dx * dz / r2**2, 2 * dx * dz / r2**2, (dx * dx - dz * dz) / r2**2
    vx, vz = vp[T, 0] - vp[HIP, 0], vp[T, 2] - vp[HIP, 2]
    y[r] = atan2(dx, dz)
    for j in range(robot.nv):
        J[r, j] = gx * (Jp[T, 0, j] - Jx[j]) + gz * (Jp[T, 2, j] - Jp[HIP, 2, j])
    drift[r] = (gx * (dp[T, 0] - dp[HIP, 0]) + gz * (dp[T, 2] - dp[HIP, 2])
                + hxx * vx * vx + 2 * hxz * vx * vz + hzz * vz * vz)
    # the swing sole relative to H (x_h2sw, y_h2sw), its height z_sw, the hip height z_h
    so = SOLE[sw]
    for i in range(2):
        r = Output.X_H2SW.value + i
        y[r], drift[r] = p[so, i] - p[HIP, i], dp[so, i] - dp[HIP, i]
        combine(J[r], 1.0, Jp[so, i], -1.0, Jp[HIP, i])
    height_rows(p, Jp, dp, so, Jx, y, J, drift, Output.Z_SW.value, Output.Z_H.value)
    # y_h - sigma(theta) and h_c(q) - phi(theta), by the chain rule through theta = x_h - x_st
    subtract_pattern(y, J, drift, ph, dph, ddph, Jx, dp[HIP, 0], thd, PATTERN_FIRST.value)
    # the swing foot level
    frame = Frame.FOOT_L.value + sw
    swing_tilt_rows(data.xmat[robot.feet[sw]], kin.rotation_jacobian[frame], kin.rotation_drift[frame],
                    kin.angular_velocity[frame], y, J, drift, Output.SWING_NX.value)
    matvec(J, data.qvel, work.ydot)
    work.ydot[X] -= s_d[1]


@njit(cache=True, inline="always")
def linearize(data, robot, pattern, s_d, work):
    """The points and frames, then the outputs of eq. (11), at the state in ``data`` (current
    position and velocity stages)."""
    kinematics(data, robot, work.kinematics)
    outputs(data, robot, pattern, s_d, work)


# (compiled once, not inlined: the loop and Python callers share one compiled function and its cache)
evaluate = outputs


def _on(work: Work, kin: Kinematics) -> Work:
    """``work`` reading the points and frames of ``kin``'s record."""
    return work if work.kinematics is kin.record else work._replace(kinematics=kin.record)


# ---------------------------------------------------------------------- the named views
class OutputFunction:
    """y = h(t, q) of eq. (11), plus the swing foot's two tilt outputs (a view of :func:`outputs`).

    y   = [x_h - s_d(t), y_h - sigma(theta), h_c(q) - phi(theta), n_x,sw, n_y,sw]
    theta = x̄_h = x_h - x_st (phase, m), with (x_st, y_st) the stance foot position of the step.
    ``evaluate(kin, stance, x_st, t, s_d)`` returns (y, ẏ, J, drift) with ÿ = J q̈ + drift at the
    state ``kin`` was last updated on (its MjData).
    """

    n = N_OUTPUTS

    def __init__(self, biped: Biped, gait_phi: dict[str, Bezier], sway: dict[str, Bezier] | None = None):
        """gait_phi: {'L': Bezier, 'R': Bezier}, the 7 walking-pattern rows for each stance;
        sway: the same for the hip's lateral sway sigma(theta) (one row), None for sigma = 0."""
        self.biped = biped
        self.work = work(biped.nv, biped.model.nu)
        self.y, self.ydot, self.drift, self.J = self.work.y, self.work.ydot, self.work.drift, self.work.A[6:]
        self.set_pattern(gait_phi, sway)

    def set_pattern(self, gait_phi: dict[str, Bezier], sway: dict[str, Bezier] | None = None) -> None:
        """Track another walking pattern (a gait family's blend for the coming step)."""
        self.phi, self.sway = gait_phi, sway
        self.pattern = pattern(gait_phi, sway)

    @property
    def theta(self) -> float:
        return float(self.work.step[0].theta)

    @property
    def theta_dot(self) -> float:
        return float(self.work.step[0].theta_dot)

    def bind(self, data) -> None:
        """(Kept for callers of the former per-quantity classes: the state is the one ``kin`` holds.)"""

    def evaluate(self, kin: Kinematics, stance: str, x_st: float, t: float, s_d: tuple[float, float, float]):
        """Outputs at time t (s) with s_d = (s_d(t), ṡ_d(t), s̈_d(t)) in m, m/s, m/s²."""
        data = kin._bound[0]
        if data is None:
            raise ValueError("OutputFunction.evaluate needs a Kinematics updated on an MjData")
        self.work = _on(self.work, kin)
        step = self.work.step[0]
        step.stance, step.x_st = SIDES.index(stance), x_st
        evaluate(kin.bound(data), kin.robot, self.pattern, np.asarray(s_d, dtype=float), self.work)
        return self.y, self.ydot, self.J, self.drift


def raw_rows(kin: Kinematics, stance: str, out: Work | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The outputs with a zero pattern and s_d = 0 at the state ``kin`` was last updated on:
    values [x_h, y_h, h_c(q), n_x,sw, n_y,sw] (11,), their Jacobian (11, nv) and drift (11,)."""
    out = RawRows(kin.biped) if out is None else out
    return out(kin, stance)


class RawRows:
    """:func:`raw_rows` with its own buffers (reused)."""

    ZERO = zero_pattern()
    S_D = np.zeros(3)

    def __init__(self, biped: Biped):
        self.work = work(biped.nv, biped.model.nu)

    def __call__(self, kin: Kinematics, stance: str):
        data = kin._bound[0]
        self.work = _on(self.work, kin)
        step = self.work.step[0]
        step.stance, step.x_st = SIDES.index(stance), 0.0
        evaluate(kin.bound(data), kin.robot, self.ZERO, self.S_D, self.work)
        return self.work.y, self.work.A[6:], self.work.drift
