"""The flow of the hybrid loop (eq. 4), compiled: physics steps with the controller, each logged,
tested for a fault and against the guard.  One step function for every controller.

:func:`advance` runs steps until an event (:class:`contourwalk.hybrid.events.Event`: a touchdown, a
fault, the end, or ``n`` steps): :func:`step_begin` (mj_step1), the controller at the control rate
(:func:`step_control`: the compiled controller, contourwalk.control.kernel, and the contact QP), and
:func:`step_end` (the pushes, the log's row, mj_step2, the contacts, the fault monitor's test and the
guard).  A controller that runs in Python (a subclass's own ``compute`` or ``command``, a controller
class of the user's own) is called at the callback point: with ``settings.python_control`` set,
``advance`` returns ``Event.CONTROL`` where the compiled controller would run; Python computes the
torques into the plant's ``ctrl`` and the controller's results into the work record, and the next call
of ``advance`` finishes that step (the condition watch, then :func:`step_end`).  The loop's settings,
state and the log's arrays are one :class:`Loop` of named records; the controller's compiled parts one
:class:`ControllerParts`.

For the contact QP compiled into the step: :func:`step_control` calls the controller's command stage
(``kernel.control``), then ``wrench_qp.project`` where ``contact.enabled``.  While both feet stand (a
standing start: ``loop.lift_off.active``) :func:`advance` runs :func:`step_double_support` instead
(contourwalk.control.double_support.control: its outputs, the two-foot split, the torques), and
:func:`step_end` tests the lift-off guard (contourwalk.hybrid.domains.lifts_off, on ``loop.lift_off``)
and logs the trailing foot's contact wrench (``loop.trailing``): the whole standing start, lift-off,
single support and the touchdowns run in the compiled loop.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np
from numba import njit

from contourwalk.config.jitopts import LOOP
from contourwalk.control import disturbance, double_support, kernel, wrench_qp
from contourwalk.control.dynamics import stance_solve
from contourwalk.control.wrench_qp import Projection
from contourwalk.hybrid.domains import lifts_off
from contourwalk.hybrid.events import Event, FaultCode
from contourwalk.hybrid.faults import fault
from contourwalk.hybrid.guard import sole_zdot, touchdown
from contourwalk.hybrid.log import FOOT_FIELDS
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
END, FAULT, RUNNING, SINGULAR, SINGULAR_MATRIX, TOUCHDOWN, CONTACT_QP_FAILED, CONTROL, LIFT_OFF, \
    DOUBLE_SUPPORT_FAILED = (int(e) for e in (
        Event.END, Event.FAULT, Event.RUNNING, Event.SINGULAR, Event.SINGULAR_MATRIX, Event.TOUCHDOWN,
        Event.CONTACT_QP_FAILED, Event.CONTROL, Event.LIFT_OFF, Event.DOUBLE_SUPPORT_FAILED))
PROJECTION_FAILED, PROJECTION_REPLACED = int(Projection.FAILED), int(Projection.REPLACED)
OK = int(FaultCode.OK)
LOG_STATE = int(mujoco.mjtState.mjSTATE_TIME | mujoco.mjtState.mjSTATE_QPOS | mujoco.mjtState.mjSTATE_QVEL
                | mujoco.mjtState.mjSTATE_CTRL)
STATE_TIME = int(mujoco.mjtState.mjSTATE_TIME)
# the feet's numbers _copy_feet writes into the log's raw row, in log.FOOT_FIELDS' order
FOOT_SOURCES = ("sole", "pos", "quat", "mat", "cfrc", "com", "cvel")
if tuple(name for name, _ in FOOT_FIELDS) != FOOT_SOURCES:
    raise ImportError(f"contourwalk.hybrid.flow copies the feet's {FOOT_SOURCES}, log.FOOT_FIELDS names "
                      f"{tuple(name for name, _ in FOOT_FIELDS)}")
FOOT_COLUMNS = sum(width for _, width in FOOT_FIELDS)  # per foot

SETTINGS = np.dtype([("n_steps", np.int64),  # rows of the log
                     ("control_every", np.int64),  # physics steps per control update (zero-order hold)
                     ("trunk", np.int64),  # the pushes' body
                     ("noise_q", np.float64),  # std of the sensor noise on q (rad, m)
                     ("noise_qd", np.float64),  # and on q̇
                     ("condition_max", np.float64),  # cond([J_st; J_y]) beyond this: Event.SINGULAR
                     ("condition_every", np.int64),  # the normal check interval (control updates)
                     ("has_sensor", np.int64),  # 1: the controller reads its own MjData (noise, its own model)
                     ("python_control", np.int64),  # 1: the controller runs in Python (Event.CONTROL)
                     ("ramp_updates", np.int64),  # the touchdown's ankle ramp: its longest, in control updates
                     ("ramp_rise", np.float64),  # and its fastest rise, in control updates (ramp_torques)
                     ("slew", np.float64),  # N·m per control update: the stance ankles' slew limit (0: off)
                     ("slew_after", np.int64),  # control updates after a touchdown before it holds (slew_torques)
                     ("slew_hold", np.float64)])  # s: it holds until this long after the last external force felt
STATE = np.dtype([("rows", np.int64),  # rows logged
                  ("control_now", np.int64),  # 1: the next step updates the control (event-triggered)
                  ("noise_rows", np.int64),  # rows of noise used
                  ("condition", np.float64),  # the last cond([J_st; J_y]) seen
                  ("step_time", np.float64),  # s: when the current step began
                  ("awaiting_control", np.int64),  # 1: advance returned CONTROL; the next call ends that step
                  ("ramp_step", np.int64),  # control updates since the last touchdown (ramp_torques)
                  ("ramp_alpha", np.float64),  # the ramp's last a (ramp_torques)
                  ("slew_step", np.int64),  # control updates since the last touchdown or the start (slew_torques)
                  ("slew_until", np.float64)])  # s: the limit holds until then (slew_torques)


def record(dtype: np.dtype, **values) -> np.recarray:
    """One record of ``dtype`` (a numpy record array of length 1) with the given fields set."""
    rec = np.zeros(1, dtype).view(np.recarray)
    for name, value in values.items():
        rec[0][name] = value
    return rec


class LogArrays(NamedTuple):
    """The log's arrays that the loop writes (views of contourwalk.hybrid.log.Log's blocks)."""

    state: np.ndarray  # [t, qpos, qvel, ctrl] at each step's start
    y: np.ndarray
    ydot: np.ndarray
    v: np.ndarray
    qacc: np.ndarray
    wrench_needed: np.ndarray
    ydd: np.ndarray
    wrench: np.ndarray
    theta: np.ndarray
    swing_force: np.ndarray
    raw: np.ndarray  # the feet's numbers (FOOT_COLUMNS per foot)


class Loop(NamedTuple):
    """The loop's settings and state (one record each), its inputs and the log's arrays."""

    settings: np.recarray
    state: np.recarray
    pushes: np.ndarray  # (k, 5): [start s, end s, force N (3)] on the trunk
    s_d: np.ndarray  # (n_steps, 3) s_d, ṡ_d, s̈_d at each row's time, for the controller
    noise: np.ndarray  # (k, nq - 7 + nv - 6) standard normal draws, used in order
    log: LogArrays
    time: np.ndarray  # scratch (1,)
    observer: object  # contourwalk.control.disturbance.Observer (a disabled one without controller.disturbance_observer)
    lift_off: np.recarray  # the lift-off guard's record (contourwalk.hybrid.domains.LIFT_OFF; active while both feet stand)
    trailing: np.ndarray  # (n_steps, 6) while both feet stand: the trailing foot's contact wrench per row
    u_switch: np.ndarray  # (nu,) the torques applied when the last touchdown's guard fired (ramp_torques)
    ramp_mask: np.ndarray  # (nu,) 1 on the actuators that ramp_torques ramps (the ankles'), else 0
    ankle_side: np.ndarray  # (nu,) 0 / 1 on the left / right ankles' actuators (STANCE_CODE), else -1 (slew_torques)
    u_last: np.ndarray  # (nu,) the torques applied before this control update (slew_torques)


class ControllerParts(NamedTuple):
    """The controller as the compiled step reads it (kernel.Compiled without s_d): the model's ids,
    the walking pattern, eq. (13)'s command, the work record (its results), the contact QP (or a
    disabled one), the double-support controller (or a disabled one).  A controller in Python gets the
    simulation's own parts of the same types."""

    robot: object
    pattern: object
    command: object
    work: object
    contact: object
    double_support: object


# ---------------------------------------------------------------------- contacts
@njit(cache=True, inline="always")
def foot_contacts(data, robot, stance, wrench):
    """The ground contacts' wrench on the stance foot [F (N); τ (N·m) about its sole point], world
    axes, into ``wrench``; returns the swing foot's total normal contact force (N)."""
    base = contact_base(data.d, data.layout, data.scratch)
    ncon = contact_count(data.d, data.layout, data.scratch)
    g_st, g_sw = robot.geoms[stance], robot.geoms[1 - stance]
    sole = data.site_xpos[robot.sites[SOLE[stance]]]
    for k in range(6):
        wrench[k] = 0.0
    normal = 0.0
    f = data.scratch[data.scratch.shape[0] - 6:]  # (past the contact record's bytes: contact_record)
    for i in range(ncon):
        rec = contact_record(base, i, data.layout, data.scratch)
        g = rec.view(np.int32)[data.layout[4] // 4:data.layout[4] // 4 + 2]
        if g[0] != g_st and g[1] != g_st and g[0] != g_sw and g[1] != g_sw:
            continue
        frame = rec[data.layout[2] // 8:data.layout[2] // 8 + 9]  # rows: normal, t1, t2 (world)
        pos = rec[data.layout[3] // 8:data.layout[3] // 8 + 3]
        on_stance = g[0] == g_st or g[1] == g_st
        s = 1.0 if g[1] == g_st or g[1] == g_sw else -1.0  # the force acts on geom2, its opposite on geom1
        mj_contactForce(data.m, data.d, i, f.ctypes.data)  # [normal, t1, t2; torques], contact frame
        if not on_stance:
            normal += f[0]
            continue
        # to world axes: F = Rᵀ f, the contact frame's rows being R's (scalars: no allocation per contact)
        F0 = s * (frame[0] * f[0] + frame[3] * f[1] + frame[6] * f[2])
        F1 = s * (frame[1] * f[0] + frame[4] * f[1] + frame[7] * f[2])
        F2 = s * (frame[2] * f[0] + frame[5] * f[1] + frame[8] * f[2])
        wrench[0] += F0
        wrench[1] += F1
        wrench[2] += F2
        for k in range(3):
            wrench[3 + k] += s * (frame[k] * f[3] + frame[3 + k] * f[4] + frame[6 + k] * f[5])
        r0, r1, r2 = pos[0] - sole[0], pos[1] - sole[1], pos[2] - sole[2]  # τ about the sole: + r × F
        wrench[3] += r1 * F2 - r2 * F1
        wrench[4] += r2 * F0 - r0 * F2
        wrench[5] += r0 * F1 - r1 * F0
    return normal


# ---------------------------------------------------------------------- one step
@njit(cache=True, inline="always")
def _copy_feet(data, robot, row):
    """The feet's numbers the log's derived columns need, into one raw row (FOOT_SOURCES per foot)."""
    c = 0
    for side in range(2):
        foot, site, root = robot.feet[side], robot.sites[SOLE[side]], robot.roots[side]
        for src in (data.site_xpos[site], data.xpos[foot], data.xquat[foot], data.xmat[foot], data.cfrc_ext[foot],
                    data.subtree_com[root], data.cvel[foot]):
            for k in range(src.shape[0]):
                row[c] = src[k]
                c += 1


@njit(cache=True, inline="always")
def step_begin(plant, loop):
    """mj_step1 (position and velocity stages); the step's start time (s) into loop.state.step_time."""
    mj_getState(plant.m, plant.d, loop.time.ctypes.data, STATE_TIME)
    mj_step1(plant.m, plant.d)
    loop.state[0].step_time = loop.time[0]


@njit(cache=True, inline="always")
def control_due(loop):
    state = loop.state[0]
    return state.control_now != 0 or state.rows % loop.settings[0].control_every == 0


@njit(cache=True, inline="always")
def sense(plant, sensor, loop):
    """The controller's own data (sensor noise, or its own model): the plant's state, with the next
    row of noise, through the controller's model's position and velocity stages."""
    copy(sensor.qpos, plant.qpos)
    copy(sensor.qvel, plant.qvel)
    nq, nv = sensor.qpos.shape[0] - 7, sensor.qvel.shape[0] - 6
    settings, state = loop.settings[0], loop.state[0]
    sq, sqd = settings.noise_q, settings.noise_qd
    if sq > 0.0 or sqd > 0.0:
        k = state.noise_rows
        state.noise_rows = k + 1
        col = 0
        if sq > 0.0:  # (columns: q's draws, then q̇'s, each only where its noise is on)
            for j in range(nq):
                sensor.qpos[7 + j] += sq * loop.noise[k, j]
            col = nq
        if sqd > 0.0:
            for j in range(nv):
                sensor.qvel[6 + j] += sqd * loop.noise[k, col + j]
    mj_fwdPosition(sensor.m, sensor.d)
    mj_fwdVelocity(sensor.m, sensor.d)


@njit(cache=True, inline="always")
def step_control(plant, sensor, robot, pattern, command, work, contact, loop):
    """The compiled controller's update at this step in single support (the controller reads
    ``sensor``: the plant's data, or its own); RUNNING, or SINGULAR_MATRIX, or SINGULAR (cond([J_st;
    J_y]) beyond its maximum), or CONTACT_QP_FAILED.  With the contact QP on (contact.enabled), v is
    the feasible command nearest the PD law's (contourwalk.control.wrench_qp) and the torques are
    solved for it.  (The controller's parts come one by one: binding the whole ControllerParts in an
    inlined call counts a reference to each of its arrays, double support's too, every step.)"""
    if not kernel.control(sensor, robot, pattern, command, loop.s_d[loop.state[0].rows], work):
        return SINGULAR_MATRIX
    if contact.enabled[0] != 0.0:
        stance = work.step[0].stance
        status = wrench_qp.project(sensor.m, sensor.d, stance, sensor.xmat[robot.feet[stance]], work.wrench, work.v,
                                   work.A, contact)
        if status == PROJECTION_FAILED:
            return CONTACT_QP_FAILED
        if status == PROJECTION_REPLACED and not stance_solve(sensor, robot, work):  # (A, its condition: unchanged)
            return SINGULAR_MATRIX
    copy(plant.ctrl, work.u)
    return watch_condition(work, loop)


@njit(cache=True, inline="always")
def step_double_support(plant, sensor, robot, pattern, ds, work, loop):
    """The double-support controller's update at this step (contourwalk.control.double_support.control:
    both feet stand); RUNNING, DOUBLE_SUPPORT_FAILED or SINGULAR."""
    state = loop.state[0]
    if not double_support.control(sensor, robot, pattern, ds, loop.s_d[state.rows], state.step_time, work):
        return DOUBLE_SUPPORT_FAILED
    copy(plant.ctrl, work.u)
    return watch_condition(work, loop)


@njit(cache=True, inline="always")
def ramp_torques(plant, loop, normal_needed):
    """The touchdown's ankle-torque ramp (controller.touchdown_ramp, docs/ground.md).  The stance switch
    asks the landing foot for the whole ground wrench at once (eq. 12 with the new stance foot fixed),
    while MuJoCo's contact under it has built a fraction of that normal force, often on one or two
    corners.  For the first settings.ramp_updates control updates after the switch each ankle actuator
    (loop.ramp_mask) gets u = (1 - a) u_switch + a u_new, between its torque of the last update before
    the switch (loop.u_switch) and the new stance's, with

        a_k = max(a_(k-1), min(1, F_n / F_needed, (k + 1) / settings.ramp_rise))     (k = 0, 1, ...)

    F_n (N): the landing foot's measured normal force in the last physics step; F_needed (N): the normal
    force the new stance needs (``normal_needed``, λ_z of eq. 12).  The ankles' torques place each
    foot's centre of pressure: the new foot's moves from under its ankle to where the new stance needs
    it as its load builds, at most 1/ramp_rise per update; the old foot's from where it was to its
    ankle.  a = 1 at the last update of the ramp.  The other actuators get the new stance's at once."""
    state, settings = loop.state[0], loop.settings[0]
    n = settings.ramp_updates
    k = state.ramp_step
    if k >= n:
        return
    state.ramp_step = k + 1
    i = state.rows - 1  # the last step's row: the guard's at k = 0 (the landing foot was the swing foot)
    normal = loop.log.swing_force[i] if k == 0 else loop.log.wrench[i, 2]
    a = min(1.0, normal / max(normal_needed, 1.0), (k + 1) / settings.ramp_rise)
    a = 1.0 if k == n - 1 else max(a, state.ramp_alpha)
    state.ramp_alpha = a
    if a >= 1.0:
        state.ramp_step = n
        return
    for j in range(plant.ctrl.shape[0]):
        if loop.ramp_mask[j] != 0.0:
            plant.ctrl[j] = (1.0 - a) * loop.u_switch[j] + a * plant.ctrl[j]


@njit(cache=True, inline="always")
def slew_torques(plant, loop, stance):
    """The stance ankles' slew limit (controller.ankle_slew, docs/ground.md).  From the first control update
    at which the disturbance observer feels an external force (its estimate beyond the deadband: a push) until
    settings.slew_hold after the last such update, in single support from settings.slew_after updates after a
    touchdown on, and while the swing foot carries no load, each of the stance foot's ankle actuators gets its
    new torque clipped to within settings.slew (N·m) of the one applied before this update (loop.u_last).

    The 0.4 kg foot on MuJoCo's contact pivots when its ankle torque steps: at a push's onset (the observer's
    estimate arriving, the contact QP moving the CoP to its bound) the model asks a 37 N·m step in one update
    and the sole rocks onto its edge within 1 ms.  The unpushed gait's ankle torques change by at most 0.4 N·m
    per 1 ms update from 5 ms after a touchdown on, but by 10-19 N·m in the update before the next guard fires
    (the swing foot touching): the limit waits for a push, so without one the run is the run without it."""
    settings, state = loop.settings[0], loop.state[0]
    used, t = loop.observer.used, state.step_time
    if used[0] != 0.0 or used[1] != 0.0 or used[2] != 0.0:  # an external force felt
        state.slew_until = t + settings.slew_hold
    k = state.slew_step
    if k < settings.slew_after:
        state.slew_step = k + 1
        return
    if t >= state.slew_until or loop.lift_off[0].active != 0 or loop.log.swing_force[state.rows - 1] > 0.0:
        return
    lim = settings.slew
    for j in range(plant.ctrl.shape[0]):
        if loop.ankle_side[j] == stance:
            lo, hi = loop.u_last[j] - lim, loop.u_last[j] + lim
            if plant.ctrl[j] < lo:
                plant.ctrl[j] = lo
            elif plant.ctrl[j] > hi:
                plant.ctrl[j] = hi


@njit(cache=True, inline="always")
def watch_condition(work, loop):
    """The fault monitor's look at cond([J_st; J_y]) after a control update: SINGULAR beyond its
    maximum, else the controller's check interval renewed when it changed (work.step.condition_every)."""
    step, settings, state = work.step[0], loop.settings[0], loop.state[0]
    condition = step.condition
    if condition != state.condition:
        every = kernel.condition_interval(condition, settings.condition_max, settings.condition_every)
        if every < 0:
            return SINGULAR
        step.condition_every = every
        state.condition = condition
    return RUNNING


@njit(cache=True, inline="always")
def step_end(plant, robot, work, faults, guard, loop):
    """The rest of the step that began at loop.state.step_time: the pushes, the log's state row,
    mj_step2, the row's other columns, the fault test and the guard.  Returns (event, fault code,
    index)."""
    state, log = loop.state[0], loop.log
    i, t, trunk = state.rows, state.step_time, loop.settings[0].trunk
    if loop.pushes.shape[0]:
        for k in range(3):
            plant.xfrc_applied[trunk, k] = 0.0
        for p in range(loop.pushes.shape[0]):
            if loop.pushes[p, 0] <= t < loop.pushes[p, 1]:
                for k in range(3):
                    plant.xfrc_applied[trunk, k] += loop.pushes[p, 2 + k]
    mj_getState(plant.m, plant.d, log.state[i].ctypes.data, LOG_STATE)  # [t, qpos, qvel, ctrl] at the step's start
    observing = loop.observer.enabled[0] != 0.0
    if observing:
        disturbance.before_step(plant, loop.observer)
    mj_step2(plant.m, plant.d)
    # MjData still holds the step's starting kinematics and velocities, and this step's forces
    if observing:  # the external force's estimate for the next control update (eq. 12 with it)
        disturbance.update(plant, robot, loop.observer)
    mj_rnePostConstraint(plant.m, plant.d)  # cfrc_ext: contacts + weld on the stance foot
    for dst, src in ((log.y, work.y), (log.ydot, work.ydot), (log.v, work.v), (log.wrench_needed, work.wrench)):
        copy(dst[i], src)
    copy(log.qacc[i], plant.qacc)
    J = work.A[6:]
    for r in range(work.y.shape[0]):  # ÿ from MuJoCo's q̈: J q̈ + drift
        s = work.drift[r]
        for j in range(plant.qacc.shape[0]):
            s += J[r, j] * plant.qacc[j]
        log.ydd[i, r] = s
    step = work.step[0]
    log.theta[i] = step.theta
    _copy_feet(plant, robot, log.raw[i])
    stance = step.stance
    force = foot_contacts(plant, robot, stance, log.wrench[i])
    log.swing_force[i] = force
    state.rows = i + 1
    code, index = fault(plant, faults)
    if code != OK:
        return FAULT, code, index
    swing = 1 - stance
    if loop.lift_off[0].active != 0:  # both feet stand: the lift-off guard at the step's end time
        mj_getState(plant.m, plant.d, loop.time.ctypes.data, STATE_TIME)
        if lifts_off(loop.lift_off, loop.time[0], force):
            return LIFT_OFF, OK, 0
        foot_contacts(plant, robot, swing, loop.trailing[i])  # (the trailing foot's measures, derived after the run)
    sole, foot = robot.sites[SOLE[swing]], robot.feet[swing]
    zdot = sole_zdot(plant.cvel[foot], plant.site_xpos[sole], plant.subtree_com[robot.roots[swing]])
    if touchdown(guard, t, plant.site_xpos[sole, 2], zdot, force, step.phase_fraction):
        return TOUCHDOWN, OK, 0
    return RUNNING, OK, 0


@njit(**LOOP)
def advance(plant, sensor, controller, guard, faults, loop, n):
    """Up to n steps (the plant's data, the controller's, its ControllerParts, the guard's record, the
    fault monitor's checks, the Loop); (event, fault code, index) of the last.  Returns CONTROL where a
    controller in Python is due (the step begun, sensed); the next call ends that step."""
    settings, state = loop.settings[0], loop.state[0]
    for _ in range(n):
        if state.awaiting_control != 0:  # Python has computed this step's control
            state.awaiting_control = 0
            ramp_torques(plant, loop, controller.work.wrench[2])
            if settings.slew > 0.0:
                slew_torques(plant, loop, controller.work.step[0].stance)
            status = watch_condition(controller.work, loop)
            if status != RUNNING:
                return status, OK, 0
        else:
            if state.rows >= settings.n_steps - 1:
                return END, OK, 0
            step_begin(plant, loop)
            if control_due(loop):
                state.control_now = 0
                if settings.slew > 0.0:
                    copy(loop.u_last, plant.ctrl)
                if settings.has_sensor != 0:
                    sense(plant, sensor, loop)
                if settings.python_control != 0:
                    state.awaiting_control = 1
                    return CONTROL, OK, 0
                if loop.lift_off[0].active != 0:  # both feet stand (a standing start's double support)
                    status = step_double_support(plant, sensor, controller.robot, controller.pattern,
                                                 controller.double_support, controller.work, loop)
                else:
                    status = step_control(plant, sensor, controller.robot, controller.pattern, controller.command,
                                          controller.work, controller.contact, loop)
                if status != RUNNING:
                    return status, OK, 0
                ramp_torques(plant, loop, controller.work.wrench[2])
                if settings.slew > 0.0:
                    slew_torques(plant, loop, controller.work.step[0].stance)
        event, code, index = step_end(plant, controller.robot, controller.work, faults, guard, loop)
        if event != RUNNING:
            return event, code, index
    return RUNNING, OK, 0
