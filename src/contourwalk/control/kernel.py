"""The contouring controller compiled: the outputs (eq. 11), the command (eq. 13) and the stance
solve (eq. 12) as one function, :func:`control`, that the compiled loop (contourwalk.hybrid.flow)
runs at each control update.

Its parts live by concept: the points and frames in contourwalk.model.kinematics, the walking
pattern in contourwalk.control.bezier, the outputs in contourwalk.control.outputs, the stance solve
in contourwalk.control.dynamics; each is the one implementation, and the classes there
(``Kinematics``, ``Bezier``, ``OutputFunction``, ``StanceSolver``) are named views of them.

The command stage, :func:`command_stage`, is the one place where a command law enters the
compiled step: v from the outputs, then the torques for it.  A compiled contact QP (v the feasible
command nearest the PD law's) replaces this function (or branches inside it on a field of its
:class:`Command`); nothing else in the step changes.  ``NUMBA_DISABLE_JIT=1`` runs the same code as
Python.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from contourwalk.control.dynamics import solve_for
from contourwalk.control.outputs import Pattern, Work, linearize
from contourwalk.model.kinematics import Robot


class Command(NamedTuple):
    """eq. (13): v = -Kp (y - y_ref) - Kd ẏ + v_residual (y_ref = 0 and v_residual = 0 for the paper's law;
    v_residual: an addition of the caller's to the commanded output accelerations, e.g. a learned policy's,
    contourwalk.envs); one entry per output.  ``catch_up``: the largest rate (the row's unit per s) at which
    a row is asked to close a large error, 0: none (the paper's law; :func:`pd`).  ``catch_up_ahead``: the rate
    while the row's error is positive (for x_h - s_d: the hip ahead of s_d), 0: ``catch_up``'s on both signs."""

    kp: np.ndarray
    kd: np.ndarray
    y_ref: np.ndarray
    v_residual: np.ndarray
    catch_up: np.ndarray
    catch_up_ahead: np.ndarray


class Compiled(NamedTuple):
    """A controller as compiled parts, for the compiled loop (Controller.compiled)."""

    robot: Robot
    pattern: Pattern
    command: Command
    work: Work
    s_d: object  # the Trajectory: s_d(t) -> (s_d, ṡ_d, s̈_d)
    contact: object = None  # a contourwalk.control.wrench_qp.WrenchQP (the contact QP), or None
    double_support: object = None  # contourwalk.control.double_support.DoubleSupportParts while both feet stand, or None


@njit(cache=True, inline="always")
def pd(command, work):
    """eq. (13): v = -Kp (y - y_ref) - Kd ẏ (+ the caller's residual).  A row with a catch-up rate c > 0 whose
    error e = y - y_ref is beyond c Kd / Kp is given v = -Kd (ẏ + c sign e) instead: the paper's law written as
    v = -Kd (ẏ - ẏ*) with ẏ* = -(Kp/Kd) e, the rate ẏ* limited to ±c (the two agree at |e| = c Kd / Kp).  After a
    push that the contact cannot absorb at once (the CoP at its bound), the row then closes its error at the rate c
    instead of overshooting in rate: the position row x_h - s_d would otherwise run the hip at twice the gait's
    speed to make up 9 cm (docs/ground.md)."""
    ny = work.v.shape[0]
    for i in range(ny):
        e, c = work.y[i] - command.y_ref[i], command.catch_up[i]
        if e > 0.0 and command.catch_up_ahead[i] > 0.0:
            c = command.catch_up_ahead[i]  # (the row's rate while its error is positive: the hip ahead of s_d)
        if c > 0.0 and command.kp[i] * abs(e) > command.kd[i] * c:
            work.v[i] = -command.kd[i] * (work.ydot[i] + (c if e > 0.0 else -c)) + command.v_residual[i]
        else:
            work.v[i] = -command.kp[i] * e - command.kd[i] * work.ydot[i] + command.v_residual[i]


@njit(cache=True, inline="always")
def command_stage(data, robot, command, work):
    """The command v (eq. 13) from the outputs in ``work``, then the torques for it (eq. 12) into
    work.u.  False where [J_st; J_y] is singular.  (The contact QP's compiled version replaces this.)"""
    pd(command, work)
    return solve_for(data, robot, work)


@njit(cache=True, inline="always")
def control(data, robot, pattern, command, s_d, work):
    """The contouring controller: outputs (eq. 11), the command stage (eq. 13, 12); the torques in
    work.u.  False where [J_st; J_y] is singular."""
    linearize(data, robot, pattern, s_d, work)
    return command_stage(data, robot, command, work)


@njit(cache=True)
def control_entry(data, robot, pattern, command, s_d, work):
    """:func:`control` as an entry point for Python callers."""
    return control(data, robot, pattern, command, s_d, work)


@njit(cache=True)
def linearize_entry(data, robot, pattern, s_d, work):
    """The outputs at the state in ``data`` (kinematics included), for Python callers."""
    linearize(data, robot, pattern, s_d, work)


@njit(cache=True)
def solve_for_entry(data, robot, work):
    """The torques for the command in work.v, for Python callers (a subclass's own ``command``)."""
    return solve_for(data, robot, work)


@njit(cache=True)
def condition_interval(condition, condition_max, condition_every):
    """How often to check cond([J_st; J_y]): every call above 10 % of its maximum (near a singular
    pose it grows within milliseconds), else every condition_every calls; -1 beyond the maximum."""
    if condition > condition_max:
        return -1
    return 1 if condition > 0.1 * condition_max else condition_every
