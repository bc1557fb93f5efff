"""The flow of the hybrid loop (eq. 4), compiled: physics steps with the controller, each logged,
tested for a fault and against the guard.

:func:`advance` runs steps until an event (touchdown, fault, the end, or ``n`` steps); it is
:func:`step_begin`, the controller (:func:`kernel.control`, at the control rate), and
:func:`step_end`.  A controller that is not compiled runs between ``step_begin`` and ``step_end``
from Python (contourwalk.hybrid.simulation).  The loop's settings and the log's arrays are one :class:`Loop`.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np
from numba import njit

from contourwalk.control import kernel, wrench_qp
from contourwalk.control.dynamics import stance_solve
from contourwalk.hybrid.events import Event, FaultCode
from contourwalk.hybrid.faults import fault
from contourwalk.hybrid.guard import sole_zdot, touchdown
from contourwalk.model.kinematics import SOLE
from contourwalk.model.linalg import copy
from contourwalk.model.mjapi import (
    contact_base,
    contact_count,
    contact_record,
    mj_contactForce,
    mj_fwdPosition,
    mj_fwdVelocity,
    mj_getState,
    mj_rnePostConstraint,
    mj_step1,
    mj_step2,
)

# the codes as plain ints in compiled code (a boxed IntEnum member returned to Python runs Python code,
# which a Ctrl-C could interrupt half-way)
END, FAULT, RUNNING, SINGULAR, SINGULAR_MATRIX, TOUCHDOWN, CONTACT_QP_FAILED = (int(e) for e in (
    Event.END, Event.FAULT, Event.RUNNING, Event.SINGULAR, Event.SINGULAR_MATRIX, Event.TOUCHDOWN,
    Event.CONTACT_QP_FAILED))
OK = int(FaultCode.OK)
LOG_STATE = int(mujoco.mjtState.mjSTATE_TIME | mujoco.mjtState.mjSTATE_QPOS | mujoco.mjtState.mjSTATE_QVEL
                | mujoco.mjtState.mjSTATE_CTRL)
STATE_TIME = int(mujoco.mjtState.mjSTATE_TIME)
# per foot, the log's raw columns (log.FOOT_FIELDS, in this order): sole point (3), position (3),
# quaternion (4), rotation (9), cfrc_ext (6), its root's subtree com (3), cvel (6)
FOOT_COLUMNS = 34


class Loop(NamedTuple):
    """The loop's settings, state and the log's arrays (views of contourwalk.hybrid.log.Log's blocks)."""

    n_steps: int  # rows of the log
    ctrl_every: int  # physics steps per control update (zero-order hold between)
    pushes: np.ndarray  # (k, 5): [start s, end s, force N (3)] on the trunk
    trunk: int
    s_d: np.ndarray  # (n_steps, 3) s_d, ṡ_d, s̈_d at each row's time, for the controller
    noise: np.ndarray  # (k, nq - 7 + nv - 6) standard normal draws, used in order
    noise_std: np.ndarray  # [q (rad, m), q̇]
    guard_settings: np.ndarray
    guard_state: np.ndarray
    counters: np.ndarray  # [rows logged, control now (0/1), noise rows used]
    condition: np.ndarray  # [the last cond([J_st; J_y]) seen, its maximum, the normal check interval]
    time: np.ndarray  # scratch (1,)
    # the log
    state: np.ndarray
    y: np.ndarray
    ydot: np.ndarray
    v: np.ndarray
    qacc: np.ndarray
    wrench_needed: np.ndarray
    ydd: np.ndarray
    wrench: np.ndarray
    theta: np.ndarray
    swing_force: np.ndarray
    raw: np.ndarray


# ---------------------------------------------------------------------- contacts
@njit(cache=True, inline="always")
def foot_contacts(dat, rb, stance, wrench):
    """The ground contacts' wrench on the stance foot [F (N); τ (N·m) about its sole point], world
    axes, into ``wrench``; returns the swing foot's total normal contact force (N)."""
    base = contact_base(dat.d, dat.layout, dat.scratch)
    ncon = contact_count(dat.d, dat.layout, dat.scratch)
    g_st, g_sw = rb.geoms[stance], rb.geoms[1 - stance]
    sole = dat.site_xpos[rb.sites[SOLE[stance]]]
    for k in range(6):
        wrench[k] = 0.0
    normal = 0.0
    f = np.zeros(6)
    for i in range(ncon):
        rec = contact_record(base, i, dat.layout, dat.scratch)
        g = rec.view(np.int32)[dat.layout[4] // 4:dat.layout[4] // 4 + 2]
        if g[0] != g_st and g[1] != g_st and g[0] != g_sw and g[1] != g_sw:
            continue
        frame = rec[dat.layout[2] // 8:dat.layout[2] // 8 + 9]  # rows: normal, t1, t2 (world)
        pos = rec[dat.layout[3] // 8:dat.layout[3] // 8 + 3]
        on_stance = g[0] == g_st or g[1] == g_st
        s = 1.0 if g[1] == g_st or g[1] == g_sw else -1.0  # the force acts on geom2, its opposite on geom1
        mj_contactForce(dat.m, dat.d, i, f.ctypes.data)  # [normal, t1, t2; torques], contact frame
        if not on_stance:
            normal += f[0]
            continue
        F = np.zeros(3)
        for k in range(3):  # to world axes: F = Rᵀ f, the contact frame's rows being R's
            F[k] = s * (frame[k] * f[0] + frame[3 + k] * f[1] + frame[6 + k] * f[2])
            wrench[k] += F[k]
            wrench[3 + k] += s * (frame[k] * f[3] + frame[3 + k] * f[4] + frame[6 + k] * f[5])
        r0, r1, r2 = pos[0] - sole[0], pos[1] - sole[1], pos[2] - sole[2]  # τ about the sole: + r × F
        wrench[3] += r1 * F[2] - r2 * F[1]
        wrench[4] += r2 * F[0] - r0 * F[2]
        wrench[5] += r0 * F[1] - r1 * F[0]
    return normal


# ---------------------------------------------------------------------- one step
@njit(cache=True, inline="always")
def _copy_feet(dat, rb, row):
    """The feet's numbers the log's derived columns need, into one raw row (FOOT_COLUMNS per foot)."""
    c = 0
    for side in range(2):
        fb, site, root = rb.feet[side], rb.sites[SOLE[side]], rb.roots[side]
        for src in (dat.site_xpos[site], dat.xpos[fb], dat.xquat[fb], dat.xmat[fb], dat.cfrc_ext[fb],
                    dat.subtree_com[root], dat.cvel[fb]):
            for k in range(src.shape[0]):
                row[c] = src[k]
                c += 1


@njit(cache=True, inline="always")
def step_begin(dat, lp):
    """mj_step1 (position and velocity stages); the step's start time (s)."""
    mj_getState(dat.m, dat.d, lp.time.ctypes.data, STATE_TIME)
    mj_step1(dat.m, dat.d)
    return lp.time[0]


@njit(cache=True, inline="always")
def control_due(lp):
    i = lp.counters[0]
    return lp.counters[1] != 0 or i % lp.ctrl_every == 0


@njit(cache=True, inline="always")
def sense(dat, cdat, lp):
    """The controller's own data (sensor noise, or its own model): the plant's state, with the next
    row of noise, through the controller's model's position and velocity stages."""
    copy(cdat.qpos, dat.qpos)
    copy(cdat.qvel, dat.qvel)
    nq, nv = cdat.qpos.shape[0] - 7, cdat.qvel.shape[0] - 6
    sq, sqd = lp.noise_std[0], lp.noise_std[1]
    if sq > 0.0 or sqd > 0.0:
        k = lp.counters[2]
        lp.counters[2] = k + 1
        col = 0
        if sq > 0.0:  # (columns: q's draws, then q̇'s, each only where its noise is on)
            for j in range(nq):
                cdat.qpos[7 + j] += sq * lp.noise[k, j]
            col = nq
        if sqd > 0.0:
            for j in range(nv):
                cdat.qvel[6 + j] += sqd * lp.noise[k, col + j]
    mj_fwdPosition(cdat.m, cdat.d)
    mj_fwdVelocity(cdat.m, cdat.d)


@njit(cache=True, inline="always")
def step_control(dat, cdat, sensor, rb, pat, cmd, wk, wq, lp):
    """The controller's update at this step; RUNNING, or SINGULAR_MATRIX, or SINGULAR (cond([J_st; J_y])
    beyond its maximum), or CONTACT_QP_FAILED.  With the contact QP on (wq.enabled), v is the feasible
    command nearest the PD law's (contourwalk.control.wrench_qp) and the torques are solved for it."""
    lp.counters[1] = 0
    if sensor:
        sense(dat, cdat, lp)
    if not kernel.control(cdat, rb, pat, cmd, lp.s_d[lp.counters[0]], wk):
        return SINGULAR_MATRIX
    if wq.enabled[0] != 0.0:
        st = wk.step[0].stance
        status = wrench_qp.project(cdat.m, cdat.d, st, cdat.xmat[rb.feet[st]], wk.wrench, wk.v, wk.A, wq)
        if status == wrench_qp.FAILED:
            return CONTACT_QP_FAILED
        if status == wrench_qp.REPLACED and not stance_solve(cdat, rb, wk):  # (A and its condition: unchanged)
            return SINGULAR_MATRIX
    copy(dat.ctrl, wk.u)
    return watch_condition(wk, lp)


@njit(cache=True, inline="always")
def watch_condition(wk, lp):
    """The fault monitor's look at cond([J_st; J_y]) after a control update: SINGULAR beyond its
    maximum, else the controller's check interval renewed when it changed (work.step.condition_every)."""
    cond = wk.step[0].condition
    if cond != lp.condition[0]:
        every = kernel.condition_interval(cond, lp.condition[1], int(lp.condition[2]))
        if every < 0:
            return SINGULAR
        wk.step[0].condition_every = every
        lp.condition[0] = cond
    return RUNNING


@njit(cache=True, inline="always")
def step_end(dat, rb, wk, checks, lp, t, fraction, stance):
    """The rest of the step that began at time t: the pushes, the log's state row, mj_step2, the
    row's other columns, the fault test and the guard.  Returns (event, fault code, index)."""
    i = lp.counters[0]
    if lp.pushes.shape[0]:
        for k in range(3):
            dat.xfrc_applied[lp.trunk, k] = 0.0
        for p in range(lp.pushes.shape[0]):
            if lp.pushes[p, 0] <= t < lp.pushes[p, 1]:
                for k in range(3):
                    dat.xfrc_applied[lp.trunk, k] += lp.pushes[p, 2 + k]
    mj_getState(dat.m, dat.d, lp.state[i].ctypes.data, LOG_STATE)  # [t, qpos, qvel, ctrl] at the step's start
    mj_step2(dat.m, dat.d)
    # MjData still holds the step's starting kinematics and velocities, and this step's forces
    mj_rnePostConstraint(dat.m, dat.d)  # cfrc_ext: contacts + weld on the stance foot
    for dst, src in ((lp.y, wk.y), (lp.ydot, wk.ydot), (lp.v, wk.v), (lp.wrench_needed, wk.wrench)):
        copy(dst[i], src)
    copy(lp.qacc[i], dat.qacc)
    J = wk.A[6:]
    for r in range(wk.y.shape[0]):  # ÿ from MuJoCo's q̈: J q̈ + drift
        s = wk.drift[r]
        for j in range(dat.qacc.shape[0]):
            s += J[r, j] * dat.qacc[j]
        lp.ydd[i, r] = s
    lp.theta[i] = wk.step[0].theta
    _copy_feet(dat, rb, lp.raw[i])
    force = foot_contacts(dat, rb, stance, lp.wrench[i])
    lp.swing_force[i] = force
    lp.counters[0] = i + 1
    code, index = fault(dat, checks)
    if code != OK:
        return FAULT, code, index
    sw = 1 - stance
    sole, foot = rb.sites[SOLE[sw]], rb.feet[sw]
    zdot = sole_zdot(dat.cvel[foot], dat.site_xpos[sole], dat.subtree_com[rb.roots[sw]])
    if touchdown(lp.guard_state, lp.guard_settings, t, dat.site_xpos[sole, 2], zdot, force, fraction):
        return TOUCHDOWN, OK, 0
    return RUNNING, OK, 0


@njit(cache=True)
def advance(dat, cdat, sensor, rb, pat, cmd, wk, wq, checks, lp, n):
    """Up to n steps with the compiled controller; (event, fault code, index) of the last."""
    for _ in range(n):
        if lp.counters[0] >= lp.n_steps - 1:
            return END, OK, 0
        t = step_begin(dat, lp)
        if control_due(lp):
            status = step_control(dat, cdat, sensor, rb, pat, cmd, wk, wq, lp)
            if status != RUNNING:
                return status, OK, 0
        event, code, index = step_end(dat, rb, wk, checks, lp, t, wk.step[0].phase_fraction, wk.step[0].stance)
        if event != RUNNING:
            return event, code, index
    return RUNNING, OK, 0
