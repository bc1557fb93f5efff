"""The compiled per-step computation: the contouring controller (eq. 11-13) and the closed loop's
physics steps, in Numba's nopython mode, calling MuJoCo through its C API (contourwalk.model.mjapi).

The reference classes (``Kinematics``, ``OutputFunction``, ``StanceSolver``) are the specification;
tests hold :func:`control` equal to them.  Arrays are bundled in NamedTuples: :class:`Data` (views
of one MjData), :class:`Robot` (the model's ids), :class:`Pattern` (the walking pattern of eq. 9 and
the sway), :class:`Command` (eq. 13), :class:`Work` (the controller's results), :class:`Loop` (the
loop's settings and log).  ``NUMBA_DISABLE_JIT=1`` runs the same code as Python.
"""

from __future__ import annotations

from math import asin, atan2, sqrt
from typing import NamedTuple

import mujoco
import numpy as np
from numba import njit

from contourwalk.model.mjapi import (
    LAYOUT,
    mj_jacDot,
    mj_jacSite,
    mj_mulM,
)

NY = 11  # outputs: x_h - s_d, y_h - sigma, the 7 rows of h_c - phi (eq. 11), the swing foot's tilt (2)
# the points of the outputs (Kinematics' names), and the feet's frames
HIP, HIP_L, HIP_R, TRUNK_TOP, SOLE_L, SOLE_R = range(6)
SOLE = (SOLE_L, SOLE_R)
PELVIS = 2  # the frames: foot_L, foot_R, pelvis
HIP_SIDE = (HIP_L, HIP_R)
LOG_STATE = int(mujoco.mjtState.mjSTATE_TIME | mujoco.mjtState.mjSTATE_QPOS | mujoco.mjtState.mjSTATE_QVEL
                | mujoco.mjtState.mjSTATE_CTRL)
# what advance() returns
RUNNING, END, TOUCHDOWN, FAULT, SINGULAR = range(5)
# fault codes (faults.FaultMonitor names them)
OK, NOT_FINITE, TOO_FAST, WARNING, PELVIS_LOW, TILTED, HIP_LOW, LINK_DOWN = range(8)


class Data(NamedTuple):
    """Views of one MjData (they never move) and the two addresses."""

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
    scratch: np.ndarray  # for reading contacts
    layout: np.ndarray  # mjapi.LAYOUT (as an argument: a global array would compile the readers twice)


def bind(model: mujoco.MjModel, data: mujoco.MjData) -> Data:
    return Data(model._address, data._address, data.qpos, data.qvel, data.qacc, data.ctrl, data.qfrc_bias,
                data.xpos, data.xquat, data.xmat, data.site_xpos, data.cvel, data.subtree_com, data.cfrc_ext,
                data.xfrc_applied, data.geom_xpos, data.geom_xmat, data.warning.number,
                np.zeros(LAYOUT[5] // 8 + 2), LAYOUT.copy())


class Robot(NamedTuple):
    """The model's ids: ``sites`` [hip, hip_L, hip_R, trunk_top, sole_L, sole_R], ``bodies`` of
    those sites, ``feet`` [foot_L, foot_R] bodies, ``geoms`` [foot_L, foot_R], the trunk hinge's
    qpos and dof address, the hip width w (m), nv."""

    sites: np.ndarray
    bodies: np.ndarray
    feet: np.ndarray
    geoms: np.ndarray
    roots: np.ndarray  # the feet's root bodies (for subtree_com)
    trunk_qadr: int
    trunk_dof: int
    w: float
    nv: int


def robot(biped) -> Robot:
    from contourwalk.model.biped import PAPER

    m, b = biped.model, biped
    if not (m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE and m.jnt_bodyid[0] == b.pelvis and m.jnt_dofadr[0] == 0
            and m.site_bodyid[b.site_hip] == b.pelvis and not np.any(m.site_pos[b.site_hip])
            and all(m.site_bodyid[b.hip_site[s]] == b.pelvis for s in "LR")):
        raise ValueError("the kernel needs the pelvis as the free joint's body with the hip site at its origin")
    sites = np.array([b.site_hip, b.hip_site["L"], b.hip_site["R"], b.site_trunk_top, b.sole["L"], b.sole["R"]])
    feet = np.array([b.foot["L"], b.foot["R"]])
    return Robot(sites, m.site_bodyid[sites].astype(np.int64), feet, np.array([b.foot_geom["L"], b.foot_geom["R"]]),
                 m.body_rootid[feet].astype(np.int64), b.qadr["trunk"], b.dof["trunk"], PAPER["w"], m.nv)


class Pattern(NamedTuple):
    """The walking pattern of one gait, per stance (0 = L, 1 = R): ``a`` (2, 8, M+1) Bezier
    coefficients of [sigma, phi_1 .. phi_7] (eq. 9; sigma = 0 without a sway), theta_0, theta* (m)."""

    a: np.ndarray
    theta0: float
    theta_end: float
    basis: np.ndarray  # (3, M+1) scratch


def pattern(phi: dict, sway: dict | None = None) -> Pattern:
    """From the gait's Bezier objects per stance (``Gait.phis()``, ``Gait.sigmas()`` or None)."""
    bz = phi["L"]
    a = np.zeros((2, 8, bz.M + 1))
    for i, st in enumerate("LR"):
        a[i, 1:] = phi[st].a
        if sway is not None:
            a[i, 0] = sway[st].a[0]
    return Pattern(a, bz.theta0, bz.theta_end, np.zeros((3, bz.M + 1)))


class Command(NamedTuple):
    """eq. (13): v = -Kp (y - y_ref) - Kd ẏ + v_residual (y_ref = 0 and v_residual = 0 for the paper's law;
    v_residual: an addition of the caller's to the commanded output accelerations, e.g. a learned policy's,
    contourwalk.envs)."""

    kp: np.ndarray
    kd: np.ndarray
    y_ref: np.ndarray
    v_residual: np.ndarray


class Work(NamedTuple):
    """The controller's inputs that change per call, its results and scratch (one set per controller)."""

    step: np.ndarray  # [stance (0/1), x_st (m), calls, condition check interval]
    p: np.ndarray  # (6, 3) point positions
    Jp: np.ndarray  # (6, 3, nv) point Jacobians
    dp: np.ndarray  # (6, 3) point drifts J̇ q̇
    vp: np.ndarray  # (6, 3) point velocities
    Jr: np.ndarray  # (3, 3, nv) the rotational Jacobians of foot_L, foot_R, the pelvis
    dr: np.ndarray  # (3, 3) their drifts
    wr: np.ndarray  # (3, 3) their angular velocities
    jac_dot: np.ndarray  # (2, 3, nv) scratch for mj_jacDot
    y: np.ndarray
    ydot: np.ndarray
    v: np.ndarray
    drift: np.ndarray
    A: np.ndarray  # (6 + NY, nv): [J_st; J_y]
    b: np.ndarray
    qacc: np.ndarray
    tau: np.ndarray
    u: np.ndarray
    wrench: np.ndarray  # [F; T about the stance sole point], world axes
    out: np.ndarray  # [theta, theta_dot, condition]
    pattern: np.ndarray  # (3, 8) [sigma, phi] and their first and second derivatives at theta
    LU: np.ndarray  # (6 + NY, nv) scratch
    piv: np.ndarray


class Compiled(NamedTuple):
    """A controller as compiled parts, for the compiled loop (Controller.compiled)."""

    robot: Robot
    pattern: Pattern
    command: Command
    work: Work
    s_d: object  # the Trajectory: s_d(t) -> (s_d, ṡ_d, s̈_d)
    contact: object = None  # a contourwalk.control.wrench_qp.WrenchQP (the contact QP), or None


def work(nv: int) -> Work:
    """The controller's arrays for a robot of nv velocity coordinates and nv - 6 outputs (full actuation:
    11 for the paper's biped, 13 for the hip-yaw biped)."""
    NY = nv - 6
    z = np.zeros
    return Work(z(4), z((6, 3)), z((6, 3, nv)), z((6, 3)), z((6, 3)), z((3, 3, nv)), z((3, 3)), z((3, 3)),
                z((2, 3, nv)), z(NY), z(NY), z(NY), z(NY), z((6 + NY, nv)), z(6 + NY), z(nv), z(nv), z(nv - 6),
                z(6), z(3), z((3, 8)), z((6 + NY, nv)), np.zeros(6 + NY, dtype=np.int64))


# ---------------------------------------------------------------------- small helpers
@njit(cache=True)
def copy(dst, src):
    """dst = src for 1-D arrays of one length (a plain loop)."""
    for i in range(dst.shape[0]):
        dst[i] = src[i]


@njit(cache=True)
def zero(a):
    """a = 0 for a 2-D array."""
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            a[i, j] = 0.0


@njit(cache=True)
def _matvec(J, x, out):
    for i in range(J.shape[0]):
        s = 0.0
        for j in range(J.shape[1]):
            s += J[i, j] * x[j]
        out[i] = s


@njit(cache=True, inline="always")
def _jacobians(dat, rb, wk, k, frame):
    """Point k's Jacobian, drift J̇q̇ and velocity from MuJoCo (mj_jacSite, mj_jacDot) and, with
    frame >= 0, its body's rotational Jacobian, drift and angular velocity into wk's frame slot."""
    site, body = rb.sites[k], rb.bodies[k]
    copy(wk.p[k], dat.site_xpos[site])
    jr = wk.Jr[frame].ctypes.data if frame >= 0 else 0
    dr = wk.jac_dot[1].ctypes.data if frame >= 0 else 0
    mj_jacSite(dat.m, dat.d, wk.Jp[k].ctypes.data, jr, site)
    mj_jacDot(dat.m, dat.d, wk.jac_dot[0].ctypes.data, dr, dat.site_xpos[site].ctypes.data, body)
    _matvec(wk.jac_dot[0], dat.qvel, wk.dp[k])
    _matvec(wk.Jp[k], dat.qvel, wk.vp[k])
    if frame >= 0:
        _matvec(wk.jac_dot[1], dat.qvel, wk.dr[frame])
        _matvec(wk.Jr[frame], dat.qvel, wk.wr[frame])


@njit(cache=True, inline="always")
def kinematics(dat, rb, wk):
    """Positions, Jacobians, drifts J̇q̇ and velocities of the six points, and the feet's rotational
    Jacobians, drifts and angular velocities (as Kinematics.update)."""
    nv = rb.nv
    # the pelvis carries the free joint and H at its origin (checked by robot()): J_H = [I 0],
    # J_r = [0 R 0] (world linear, local angular velocity), and both drifts are zero (R [ω]x ω = 0)
    R = dat.xmat[rb.bodies[HIP]]
    Jh, Jr, om = wk.Jp[HIP], wk.Jr[PELVIS], wk.wr[PELVIS]
    zero(Jh)
    zero(Jr)
    for i in range(3):
        Jh[i, i] = 1.0
        for j in range(3):
            Jr[i, 3 + j] = R[3 * i + j]
        wk.p[HIP, i], wk.dp[HIP, i], wk.vp[HIP, i] = dat.site_xpos[rb.sites[HIP], i], 0.0, dat.qvel[i]
        wk.dr[PELVIS, i] = 0.0
    _matvec(Jr, dat.qvel, om)
    # the hip joints H_L, H_R are points of the pelvis, r from H: J = J_H - [r]x J_r, J̇q̇ = ω × (ω × r)
    for k in (HIP_L, HIP_R):
        copy(wk.p[k], dat.site_xpos[rb.sites[k]])
        r0, r1, r2 = wk.p[k, 0] - wk.p[HIP, 0], wk.p[k, 1] - wk.p[HIP, 1], wk.p[k, 2] - wk.p[HIP, 2]
        for j in range(nv):
            wk.Jp[k, 0, j] = Jh[0, j] - (r1 * Jr[2, j] - r2 * Jr[1, j])
            wk.Jp[k, 1, j] = Jh[1, j] - (r2 * Jr[0, j] - r0 * Jr[2, j])
            wk.Jp[k, 2, j] = Jh[2, j] - (r0 * Jr[1, j] - r1 * Jr[0, j])
        w0, w1, w2 = om[1] * r2 - om[2] * r1, om[2] * r0 - om[0] * r2, om[0] * r1 - om[1] * r0  # ω × r
        wk.dp[k, 0] = om[1] * w2 - om[2] * w1
        wk.dp[k, 1] = om[2] * w0 - om[0] * w2
        wk.dp[k, 2] = om[0] * w1 - om[1] * w0
        wk.vp[k, 0], wk.vp[k, 1], wk.vp[k, 2] = wk.vp[HIP, 0] + w0, wk.vp[HIP, 1] + w1, wk.vp[HIP, 2] + w2
    # the trunk's top and the soles (with their feet's rotation) from MuJoCo
    _jacobians(dat, rb, wk, TRUNK_TOP, -1)
    _jacobians(dat, rb, wk, SOLE_L, 0)
    _jacobians(dat, rb, wk, SOLE_R, 1)


# ---------------------------------------------------------------------- the walking pattern, eq. (9)
@njit(cache=True)
def _bernstein(n, s, out):
    """out[k] = C(n, k) s^k (1 - s)^(n - k), k = 0 .. n."""
    for k in range(n + 1):
        c = 1.0
        for i in range(k):
            c = c * (n - i) / (i + 1)
        out[k] = c * s**k * (1.0 - s) ** (n - k)


@njit(cache=True)
def bezier(a, theta0, theta_end, theta, val, d1, d2, basis):
    """phi(theta), dphi/dtheta, d2phi/dtheta2 of the rows of a (n, M+1) (eq. 9), continued along
    the end tangent outside [theta0, theta*] (Bezier.extended); basis: (3, M+1) scratch."""
    M = a.shape[1] - 1
    span = theta_end - theta0
    edge = min(max(theta, theta0), theta_end)
    s = (edge - theta0) / span
    _bernstein(M, s, basis[0])
    _bernstein(M - 1, s, basis[1])
    _bernstein(M - 2, s, basis[2])
    for r in range(a.shape[0]):
        # d/ds sum a_k B_k^M = M sum (a_{k+1} - a_k) B_k^{M-1}, and once more for the second derivative
        v, dv, ddv = 0.0, 0.0, 0.0
        for k in range(M + 1):
            v += a[r, k] * basis[0, k]
        for k in range(M):
            dv += M * (a[r, k + 1] - a[r, k]) * basis[1, k]
        for k in range(M - 1):
            ddv += M * (M - 1) * (a[r, k + 2] - 2.0 * a[r, k + 1] + a[r, k]) * basis[2, k]
        val[r], d1[r], d2[r] = v, dv / span, ddv / span**2
        if edge != theta:
            val[r] += d1[r] * (theta - edge)
            d2[r] = 0.0


# ---------------------------------------------------------------------- the outputs, eq. (11)
@njit(cache=True)
def _set(out, ca, a, cb, b):
    """out = ca a + cb b (Jacobian rows)."""
    for j in range(out.shape[0]):
        out[j] = ca * a[j] + cb * b[j]


@njit(cache=True, inline="always")
def outputs(dat, rb, pat, s_d, wk):
    """y, J (into A's last rows), drift and ẏ of eq. (11), the sway and the swing foot's tilt
    (as OutputFunction.evaluate); theta = x_h - x_st and its rate into wk.out."""
    st = int(wk.step[0])
    sw = 1 - st
    p, Jp, dp, vp, y, J, drift = wk.p, wk.Jp, wk.dp, wk.vp, wk.y, wk.A[6:], wk.drift
    Jx = Jp[HIP, 0]
    theta, thd = p[HIP, 0] - wk.step[1], vp[HIP, 0]  # the phase theta = x̄_h (m)
    wk.out[0], wk.out[1] = theta, thd
    ph, dph, ddph = wk.pattern[0], wk.pattern[1], wk.pattern[2]  # [sigma, phi_1 .. phi_7] and derivatives
    bezier(pat.a[st], pat.theta0, pat.theta_end, theta, ph, dph, ddph, pat.basis)
    # x_h - s_d(t)
    y[0] = p[HIP, 0] - s_d[0]
    _set(J[0], 1.0, Jx, 0.0, Jx)
    drift[0] = dp[HIP, 0] - s_d[2]
    # h(q) of the contour row and of h_c (eq. 8) into rows 1 .. 8, each value, Jacobian row, drift:
    # y_h
    y[1], drift[1] = p[HIP, 1], dp[HIP, 1]
    _set(J[1], 1.0, Jp[HIP, 1], 0.0, Jx)
    # q9
    y[2], drift[2] = dat.qpos[rb.trunk_qadr], 0.0
    for j in range(rb.nv):
        J[2, j] = 1.0 if j == rb.trunk_dof else 0.0
    # theta_r,h = asin(dz / w), dz = z(H_sw) - z(H_st)
    a, b = HIP_SIDE[sw], HIP_SIDE[st]
    r = (p[a, 2] - p[b, 2]) / rb.w
    c = sqrt(1.0 - r * r)
    g, h = 1.0 / (rb.w * c), r / (rb.w**2 * c**3)  # d theta / d dz, d2 theta / d dz2
    dzdot = vp[a, 2] - vp[b, 2]
    y[3] = asin(r)
    _set(J[3], g, Jp[a, 2], -g, Jp[b, 2])
    drift[3] = g * (dp[a, 2] - dp[b, 2]) + h * dzdot * dzdot
    # theta_p,h = atan2(dx, dz) of the trunk top relative to H
    dx, dz = p[TRUNK_TOP, 0] - p[HIP, 0], p[TRUNK_TOP, 2] - p[HIP, 2]
    r2 = dx * dx + dz * dz
    gx, gz = dz / r2, -dx / r2
    hxx, hzz, hxz = -2 * dx * dz / r2**2, 2 * dx * dz / r2**2, (dx * dx - dz * dz) / r2**2
    vx, vz = vp[TRUNK_TOP, 0] - vp[HIP, 0], vp[TRUNK_TOP, 2] - vp[HIP, 2]
    y[4] = atan2(dx, dz)
    for j in range(rb.nv):
        J[4, j] = gx * (Jp[TRUNK_TOP, 0, j] - Jx[j]) + gz * (Jp[TRUNK_TOP, 2, j] - Jp[HIP, 2, j])
    drift[4] = (gx * (dp[TRUNK_TOP, 0] - dp[HIP, 0]) + gz * (dp[TRUNK_TOP, 2] - dp[HIP, 2])
                + hxx * vx * vx + 2 * hxz * vx * vz + hzz * vz * vz)
    # the swing sole relative to H (x_h2sw, y_h2sw), its height z_sw, the hip height z_h
    so = SOLE[sw]
    for i in range(2):
        y[5 + i], drift[5 + i] = p[so, i] - p[HIP, i], dp[so, i] - dp[HIP, i]
        _set(J[5 + i], 1.0, Jp[so, i], -1.0, Jp[HIP, i])
    y[7], drift[7] = p[so, 2], dp[so, 2]
    _set(J[7], 1.0, Jp[so, 2], 0.0, Jx)
    y[8], drift[8] = p[HIP, 2], dp[HIP, 2]
    _set(J[8], 1.0, Jp[HIP, 2], 0.0, Jx)
    # y_h - sigma(theta) and h_c(q) - phi(theta), by the chain rule through theta = x_h - x_st
    for i in range(8):
        r_ = 1 + i
        y[r_] -= ph[i]
        _set(J[r_], 1.0, J[r_], -dph[i], Jx)
        drift[r_] -= dph[i] * dp[HIP, 0] + ddph[i] * thd * thd
    # the swing foot level: its sole normal n = R e_z, ṅ = ω × n, n̈ = α × n + ω × (ω × n)
    R = dat.xmat[rb.feet[sw]]
    n0, n1, n2 = R[2], R[5], R[8]
    Jr, al, om = wk.Jr[sw], wk.dr[sw], wk.wr[sw]
    wn = om[0] * n0 + om[1] * n1 + om[2] * n2
    ww = om[0] * om[0] + om[1] * om[1] + om[2] * om[2]
    y[9], drift[9] = n0, (al[1] * n2 - al[2] * n1) + om[0] * wn - n0 * ww
    _set(J[9], n2, Jr[1], -n1, Jr[2])
    y[10], drift[10] = n1, (al[2] * n0 - al[0] * n2) + om[1] * wn - n1 * ww
    _set(J[10], n0, Jr[2], -n2, Jr[0])
    _matvec(J, dat.qvel, wk.ydot)
    wk.ydot[0] -= s_d[1]


@njit(cache=True, inline="always")
def pd(cmd, wk):
    """eq. (13): v = -Kp (y - y_ref) - Kd ẏ, plus the caller's residual (zero for the paper's law)."""
    for i in range(wk.y.shape[0]):
        wk.v[i] = -cmd.kp[i] * (wk.y[i] - cmd.y_ref[i]) - cmd.kd[i] * wk.ydot[i] + cmd.v_residual[i]


@njit(cache=True)
def solve(A, b, x, LU, piv):
    """x = A⁻¹ b by LU decomposition with partial pivoting (LU, piv: scratch); False if A is singular."""
    n = A.shape[0]
    for i in range(n):
        x[i] = b[i]
        for j in range(n):
            LU[i, j] = A[i, j]
    for k in range(n):
        p = k
        big = abs(LU[k, k])
        for i in range(k + 1, n):
            if abs(LU[i, k]) > big:
                p, big = i, abs(LU[i, k])
        if big == 0.0:
            return False
        piv[k] = p
        if p != k:
            for j in range(n):
                LU[k, j], LU[p, j] = LU[p, j], LU[k, j]
            x[k], x[p] = x[p], x[k]
        inv = 1.0 / LU[k, k]
        for i in range(k + 1, n):
            f = LU[i, k] * inv
            if f != 0.0:
                for j in range(k + 1, n):
                    LU[i, j] -= f * LU[k, j]
                x[i] -= f * x[k]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * x[j]
        x[i] = s / LU[i, i]
    return True


@njit(cache=True, inline="always")
def stance_solve(dat, rb, wk):
    """eq. (12) with the stance foot fixed (as StanceSolver.solve): [J_st; J_y] q̈ = [-J̇_st q̇; v - drift],
    then M q̈ + bias = [0; u] + J_stᵀ λ gives λ from the 6 base rows and u from the 11 hinge rows.
    False where [J_st; J_y] is singular."""
    st = int(wk.step[0])
    so = SOLE[st]
    for i in range(3):
        copy(wk.A[i], wk.Jp[so, i])
        copy(wk.A[3 + i], wk.Jr[st, i])
        wk.b[i], wk.b[3 + i] = -wk.dp[so, i], -wk.dr[st, i]
    for i in range(wk.y.shape[0]):
        wk.b[6 + i] = wk.v[i] - wk.drift[i]
    if not solve(wk.A, wk.b, wk.qacc, wk.LU, wk.piv):
        return False
    tau = wk.tau
    mj_mulM(dat.m, dat.d, tau.ctypes.data, wk.qacc.ctypes.data)
    for j in range(rb.nv):
        tau[j] += dat.qfrc_bias[j]
    # J_st's base columns with the free joint (world linear, local angular velocity) are
    # [[I, -[r]x R], [0, R]] (r = sole - pelvis origin, R the pelvis' rotation), so J_bᵀ λ = τ_b
    # gives F = τ_b[:3], T = R τ_b[3:] - r x F
    R = dat.xmat[rb.bodies[HIP]]
    F = wk.wrench[:3]
    r0, r1, r2 = wk.p[so, 0] - wk.p[HIP, 0], wk.p[so, 1] - wk.p[HIP, 1], wk.p[so, 2] - wk.p[HIP, 2]
    F[0], F[1], F[2] = tau[0], tau[1], tau[2]
    wk.wrench[3] = R[0] * tau[3] + R[1] * tau[4] + R[2] * tau[5] - (r1 * F[2] - r2 * F[1])
    wk.wrench[4] = R[3] * tau[3] + R[4] * tau[4] + R[5] * tau[5] - (r2 * F[0] - r0 * F[2])
    wk.wrench[5] = R[6] * tau[3] + R[7] * tau[4] + R[8] * tau[5] - (r0 * F[1] - r1 * F[0])
    for j in range(6, rb.nv):  # [0; u] = τ - J_stᵀ λ
        s = tau[j]
        for i in range(6):
            s -= wk.A[i, j] * wk.wrench[i]
        wk.u[j - 6] = s
    return True


@njit(cache=True, inline="always")
def linearize(dat, rb, pat, s_d, wk):
    """The outputs of eq. (11) at the state in ``dat`` (current position and velocity stages)."""
    kinematics(dat, rb, wk)
    outputs(dat, rb, pat, s_d, wk)


@njit(cache=True, inline="always")
def solve_for(dat, rb, wk):
    """The torques for the command in wk.v (eq. 12), and cond([J_st; J_y]) when due; False where
    [J_st; J_y] is singular."""
    if not stance_solve(dat, rb, wk):
        return False
    wk.step[2] += 1
    every = int(wk.step[3])
    if every > 0 and int(wk.step[2]) % every == 0:
        wk.out[2] = condition_number(wk.A, wk.LU)
    return True


@njit(cache=True, inline="always")
def control(dat, rb, pat, cmd, s_d, wk):
    """The contouring controller: outputs (eq. 11), the PD law (eq. 13), the stance solve (eq. 12);
    the torques in wk.u.  False where [J_st; J_y] is singular."""
    linearize(dat, rb, pat, s_d, wk)
    pd(cmd, wk)
    return solve_for(dat, rb, wk)


@njit(cache=True)
def condition_number(A, U):
    """The 2-norm condition number σ_max / σ_min of A (as numpy.linalg.cond), from its singular
    values by one-sided Jacobi rotations of the columns of U (scratch, A's shape)."""
    n = A.shape[1]
    for i in range(A.shape[0]):
        copy(U[i], A[i])
    for _ in range(100):
        rotated = False
        for p in range(n - 1):
            for q in range(p + 1, n):
                a, b, g = 0.0, 0.0, 0.0
                for i in range(A.shape[0]):
                    a += U[i, p] * U[i, p]
                    b += U[i, q] * U[i, q]
                    g += U[i, p] * U[i, q]
                if abs(g) <= 1e-15 * sqrt(a * b):
                    continue
                rotated = True
                zeta = (b - a) / (2.0 * g)
                t = (1.0 if zeta >= 0.0 else -1.0) / (abs(zeta) + sqrt(1.0 + zeta * zeta))
                c = 1.0 / sqrt(1.0 + t * t)
                s = c * t
                for i in range(A.shape[0]):
                    up, uq = U[i, p], U[i, q]
                    U[i, p], U[i, q] = c * up - s * uq, s * up + c * uq
        if not rotated:
            break
    smax, smin = 0.0, np.inf
    for j in range(n):
        norm = 0.0
        for i in range(A.shape[0]):
            norm += U[i, j] * U[i, j]
        smax, smin = max(smax, sqrt(norm)), min(smin, sqrt(norm))
    return smax / smin if smin > 0.0 else np.inf


@njit(cache=True)
def condition_interval(condition, condition_max, condition_every):
    """How often to check cond([J_st; J_y]): every call above 10 % of its maximum (near a singular
    pose it grows within milliseconds), else every condition_every calls; -1 beyond the maximum."""
    if condition > condition_max:
        return -1
    return 1 if condition > 0.1 * condition_max else condition_every
