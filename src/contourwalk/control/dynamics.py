"""Stance-phase dynamics with the stance foot in full static contact (eq. 1), in MuJoCo's
floating-base coordinates, and the input-output linearization that the controllers use (eq. 12).

With the stance foot's 6 x nv Jacobian J_st (at its sole) and the output Jacobian J_y (ny x nv),
the stance constraint and the commanded output accelerations fix q̈ (full actuation: the
17 x 17 matrix [J_st; J_y] is square and invertible away from singular poses):

    J_st q̈ + J̇_st q̇ = 0                (stance foot fixed)
    J_y q̈ + drift    = v                (ÿ = v, eq. 12-13)

and the equations of motion M q̈ + qfrc_bias = Bᵀ u + J_stᵀ λ (B = [0 I]: u drives the hinges)
then give the ground wrench λ from their 6 base rows and u from the hinge rows.  This is the
constrained floating-base form of the paper's pinned model; it is exact for a welded stance foot
and needs neither the pinned model's coordinates nor its Christoffel terms.

:func:`stance_solve` is the one implementation (compiled; the loop runs it); :class:`StanceSolver`
is a named view of it for Python callers.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numba import njit

from contourwalk.config.jitopts import LOOP
from contourwalk.control.outputs import work
from contourwalk.model.biped import SIDES, Biped
from contourwalk.model.kinematics import SOLE, Frame, Kinematics, Point
from contourwalk.model.linalg import condition_number, copy, solve
from contourwalk.model.mjapi import mj_mulM


@njit(cache=True, inline="always")
def stance_rows(work):
    """The stance foot's rows of [J_st; J_y] q̈ = b: J_st (its sole point's Jacobian and its
    frame's rotational Jacobian) into A[:6], -J̇_st q̇ into b[:6]."""
    st = work.step[0].stance
    so, frame = SOLE[st], Frame.FOOT_L.value + st
    kin = work.kinematics
    for i in range(3):
        copy(work.A[i], kin.jacobian[so, i])
        copy(work.A[3 + i], kin.rotation_jacobian[frame, i])
        work.b[i], work.b[3 + i] = -kin.drift[so, i], -kin.rotation_drift[frame, i]


@njit(cache=True, inline="always")
def stance_forces(data, robot, work, tau, wrench, u):
    """M q̈ + bias = [0; u] + J_stᵀ λ for a generalized force ``tau`` (nv,): λ = ``wrench`` [F; T
    about the stance sole point] (world axes) from the 6 base rows, u from the hinge rows.
    J_st (in A[:6]) with the free joint (world linear, local angular velocity) has the base columns
    [[I, -[r]x R], [0, R]] (r = sole - pelvis origin, R the pelvis' rotation), so J_bᵀ λ = τ_b
    gives F = τ_b[:3], T = R τ_b[3:] - r x F."""
    st = work.step[0].stance
    so, HIP = SOLE[st], Point.HIP
    p = work.kinematics.position
    R = data.xmat[robot.bodies[HIP]]
    r0, r1, r2 = p[so, 0] - p[HIP, 0], p[so, 1] - p[HIP, 1], p[so, 2] - p[HIP, 2]
    F0, F1, F2 = tau[0], tau[1], tau[2]
    wrench[0], wrench[1], wrench[2] = F0, F1, F2
    wrench[3] = R[0] * tau[3] + R[1] * tau[4] + R[2] * tau[5] - (r1 * F2 - r2 * F1)
    wrench[4] = R[3] * tau[3] + R[4] * tau[4] + R[5] * tau[5] - (r2 * F0 - r0 * F2)
    wrench[5] = R[6] * tau[3] + R[7] * tau[4] + R[8] * tau[5] - (r0 * F1 - r1 * F0)
    for j in range(6, robot.nv):  # [0; u] = τ - J_stᵀ λ
        s = tau[j]
        for i in range(6):
            s -= work.A[i, j] * wrench[i]
        u[j - 6] = s


@njit(**LOOP)
def stance_solve(data, robot, work):
    """eq. (12) with the stance foot fixed: [J_st; J_y] q̈ = [-J̇_st q̇; v - drift] (J_y and drift
    from the outputs, v in work.v), then M q̈ + bias = [0; u] + J_stᵀ λ + τ_ext (:func:`stance_forces`;
    τ_ext = work.disturbance, a disturbance observer's estimate of the external generalized force, zero
    without one): work.qacc, work.u, work.wrench.  False where [J_st; J_y] is singular."""
    stance_rows(work)
    for i in range(work.v.shape[0]):
        work.b[6 + i] = work.v[i] - work.drift[i]
    if not solve(work.A, work.b, work.qacc, work.LU, work.piv):
        return False
    tau = work.tau
    mj_mulM(data.m, data.d, tau.ctypes.data, work.qacc.ctypes.data)
    for j in range(robot.nv):  # (minus the estimated external force: M q̈ + bias = [0; u] + J_stᵀ λ + τ_ext)
        tau[j] += data.qfrc_bias[j] - work.disturbance[j]
    stance_forces(data, robot, work, tau, work.wrench, work.u)
    return True


@njit(cache=True, inline="always")
def solve_for(data, robot, work):
    """The torques for the command in work.v (eq. 12), and cond([J_st; J_y]) when due (every
    work.step.condition_every solves); False where [J_st; J_y] is singular."""
    if not stance_solve(data, robot, work):
        return False
    step = work.step[0]
    step.calls += 1
    every = step.condition_every
    if every > 0 and step.calls % every == 0:
        step.condition = condition_number(work.A, work.LU, work.eigen)
    return True


# (compiled once, not inlined: the loop and Python callers share one compiled function and its cache)
solve_entry = stance_solve


@njit(cache=True)
def rows_entry(work):
    """:func:`stance_rows` as an entry point for Python callers."""
    stance_rows(work)


@njit(cache=True)
def forces_entry(data, robot, work, tau, wrench, u):
    """:func:`stance_forces` of each row of ``tau`` (k, nv) into the rows of wrench (k, 6), u (k, nu)."""
    for k in range(tau.shape[0]):
        stance_forces(data, robot, work, tau[k], wrench[k], u[k])


class StanceSolver:
    """A named view of :func:`stance_solve`.

    ``solve(data, kin, stance, J_y, rhs)`` with ``rhs = v - drift`` returns
    ``(qacc (nv,), u (nu,), wrench (6,))``: ``wrench`` = [F (N); τ (N·m) about the stance sole point],
    the ground's wrench on the stance foot in world axes.  Requires ``data`` with current
    position/velocity stages (after mj_forward or mj_step1) and ``kin`` updated on it.
    """

    def __init__(self, biped: Biped):
        self.biped = biped
        self.work = work(biped.nv, biped.model.nu)
        self.A, self.qacc, self.u, self.wrench = self.work.A, self.work.qacc, self.work.u, self.work.wrench

    def solve(self, data: mujoco.MjData, kin: Kinematics, stance: str, J_y: np.ndarray, rhs: np.ndarray):
        if self.work.kinematics is not kin.record:
            self.work = self.work._replace(kinematics=kin.record)
        wk = self.work
        wk.step[0].stance = SIDES.index(stance)
        wk.A[6:] = J_y
        wk.v[:] = rhs
        wk.drift[:] = 0.0
        if not solve_entry(kin.bound(data), kin.robot, wk):
            raise np.linalg.LinAlgError("singular decoupling matrix [J_st; J_y]")
        return self.qacc, self.u, self.wrench

    def decoupling_condition(self) -> float:
        """Condition number of the last [J_st; J_y] (a near-singular decoupling matrix)."""
        return float(np.linalg.cond(self.A))
