"""The codes the compiled loop returns: what ended a call of ``flow.advance`` (:class:`Event`) and
which fault the fault monitor found (:class:`FaultCode`).  Numba compiles the members as constants."""

from __future__ import annotations

from enum import IntEnum


class Event(IntEnum):
    RUNNING = 0  # n steps done, nothing happened
    END = 1  # the log is full: the run's duration is reached
    TOUCHDOWN = 2  # the guard fired in the step just logged
    FAULT = 3  # the fault monitor found a fault (FaultCode, index)
    SINGULAR = 4  # cond([J_st; J_y]) beyond its maximum
    SINGULAR_MATRIX = 5  # [J_st; J_y] is singular (the stance solve failed)
    CONTACT_QP_FAILED = 6  # the contact QP failed (DAQP's exit flag in its stats)
    CONTROL = 7  # a controller in Python is due: compute, then call advance again to finish the step
    LIFT_OFF = 8  # double support: the lift-off guard fired in the step just logged
    DOUBLE_SUPPORT_FAILED = 9  # the double-support split failed (DAQP's exit flag in its stats)


class FaultCode(IntEnum):
    OK = 0
    NOT_FINITE = 1  # state, acceleration or positions not finite
    TOO_FAST = 2  # a |q̇| beyond max_speed (index: the dof)
    WARNING = 3  # a MuJoCo warning (index: its mjtWarning)
    PELVIS_LOW = 4
    TILTED = 5  # the trunk tilted beyond fall_tilt
    HIP_LOW = 6  # a hip joint below hip_height (index: 0 = L, 1 = R)
    LINK_DOWN = 7  # a link (not a foot) below the floor (index: the lowest capsule)
