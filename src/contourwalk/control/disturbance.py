"""A disturbance observer: the external generalized force on the robot, estimated from what a robot
measures, for the stance solve (eq. 12) and the contact QP that the controller runs.

The equations of motion with an external generalized force tau_ext (a push on the trunk: J_trunkᵀ F):

    M(q) q̈ + h(q, q̇) = Bᵀ u + Σ_feet J_footᵀ w_foot + tau_ext            (eq. 1 with the push)

Everything but tau_ext is measured or known: q, q̇ (the joint encoders and the pelvis' state), q̈ by
differencing q̇ over one physics step, u (the commanded torques), and w_foot, each foot's contact wrench
(a force/torque sensor in each foot: the sum of the ground's contact forces on it).  The residual

    r = M (q̇⁺ - q̇) / dt + h - Bᵀ u - passive - Σ_feet J_footᵀ w_foot        (N on the base's translation,
                                                                            N·m on its rotation and the hinges)

is tau_ext, and the estimate is r through a first-order low-pass filter of time constant T (s):
tau_hat += dt / (T + dt) (r - tau_hat) at each physics step.  With M constant over T this is the
generalized-momentum observer of gain 1/T (De Luca's residual; its integrand needs no q̈, the
difference of q̇ here is exact for MuJoCo's step, so the two agree).  The controller uses the estimate
beyond a deadband on the net external force (the base rows' force, N: a push on any body gives
τ_ext[:3] = F): tau_used = tau_hat max(0, 1 - deadband / |tau_hat[:3]|).  With no push the estimate is
the residual's rounding (≈ 1e-9 N) and tau_used is exactly zero, so the controller is unchanged.

:func:`update` runs in the compiled loop after each mj_step2 (contourwalk.hybrid.flow.step_end), when
MjData still holds the step's starting kinematics, M, h, the actuator forces and this step's contact
forces; it writes tau_used into the controller's ``Work.disturbance``, which the stance solve subtracts
(contourwalk.control.dynamics.stance_solve) and so the contact QP's affine wrench model λ(v) = λ0 + Λ v
contains it (contourwalk.control.wrench_qp: λ0 from the wrench at v_PD).
"""

from __future__ import annotations

from math import sqrt
from typing import NamedTuple

import mujoco
import numpy as np
from numba import njit

from contourwalk.model.mjapi import contact_base, contact_count, contact_record, mj_applyFT, mj_contactForce, mj_mulM

# settings: [time constant T (s), deadband (N), physics timestep dt (s)]
TIME_CONSTANT, DEADBAND, TIMESTEP = range(3)


class Observer(NamedTuple):
    """The observer's settings, state and scratch; ``used`` is the controller's Work.disturbance."""

    enabled: np.ndarray  # (1,) 0: no observer (nothing else is read)
    settings: np.ndarray  # (3,) TIME_CONSTANT, DEADBAND, TIMESTEP
    estimate: np.ndarray  # (nv,) tau_hat: the filtered residual (N on the base's translation, N·m else)
    used: np.ndarray  # (nv,) what the controller assumes: tau_hat beyond the deadband
    residual: np.ndarray  # (nv,) the last step's r
    contact: np.ndarray  # (nv,) Σ_feet J_footᵀ w_foot: the feet's measured contact wrenches, generalized
    qvel_before: np.ndarray  # (nv,) q̇ at the step's start
    scratch: np.ndarray  # (nv,)
    wrench: np.ndarray  # (2, 6) each foot's measured contact wrench [F (N); T (N·m) about the foot's origin], world
    qfrc_actuator: np.ndarray  # (nv,) view of the plant's MjData.qfrc_actuator (Bᵀ u)
    qfrc_passive: np.ndarray  # (nv,) view of its qfrc_passive (the model's own springs and dampers)
    totals: np.ndarray  # (4,) over the run: the largest |tau_hat[:3]| (N), the estimate's impulse ∫ tau_hat[:3] dt (N·s)


def make(model: mujoco.MjModel, data: mujoco.MjData, used: np.ndarray, time_constant: float = 0.002,
         deadband: float = 5.0) -> Observer:
    """An observer of the plant (``model``, ``data``) that writes its estimate beyond ``deadband`` (N) into
    ``used`` (the controller's Work.disturbance, nv); ``time_constant`` (s): the low-pass filter's."""
    if not time_constant > 0.0 or not deadband >= 0.0:
        raise ValueError(f"expected time_constant > 0 and deadband >= 0, got {time_constant}, {deadband}")
    nv, z = model.nv, np.zeros
    return Observer(np.ones(1), np.array([time_constant, deadband, model.opt.timestep]), z(nv), used, z(nv), z(nv),
                    z(nv), z(nv), z((2, 6)), data.qfrc_actuator, data.qfrc_passive, z(4))


def disabled(model: mujoco.MjModel, data: mujoco.MjData) -> Observer:
    """No observer: the same types as :func:`make`'s (one compiled loop serves both)."""
    obs = make(model, data, np.zeros(model.nv))
    obs.enabled[0] = 0.0
    return obs


@njit(cache=True, inline="always")
def before_step(plant, obs):
    """q̇ at the step's start (before mj_step2 integrates)."""
    for j in range(obs.qvel_before.shape[0]):
        obs.qvel_before[j] = plant.qvel[j]


@njit(cache=True, inline="always")
def feet_wrenches(plant, robot, obs):
    """Each foot's contact wrench (the ground's contact forces on it, world axes, the torque about the
    foot body's origin) into obs.wrench, and Σ J_footᵀ w_foot into obs.contact."""
    base = contact_base(plant.d, plant.layout, plant.scratch)
    ncon = contact_count(plant.d, plant.layout, plant.scratch)
    w = obs.wrench
    for s in range(2):
        for k in range(6):
            w[s, k] = 0.0
    f = obs.scratch  # (its first 6: the contact force, contact frame)
    for i in range(ncon):
        rec = contact_record(base, i, plant.layout, plant.scratch)
        g = rec.view(np.int32)[plant.layout[4] // 4:plant.layout[4] // 4 + 2]
        for side in range(2):
            gf = robot.geoms[side]
            if g[0] != gf and g[1] != gf:
                continue
            frame = rec[plant.layout[2] // 8:plant.layout[2] // 8 + 9]  # rows: normal, t1, t2 (world)
            pos = rec[plant.layout[3] // 8:plant.layout[3] // 8 + 3]
            sign = 1.0 if g[1] == gf else -1.0  # the force acts on geom2, its opposite on geom1
            mj_contactForce(plant.m, plant.d, i, f.ctypes.data)  # [normal, t1, t2; torques], contact frame
            o = plant.xpos[robot.feet[side]]
            F0 = sign * (frame[0] * f[0] + frame[3] * f[1] + frame[6] * f[2])
            F1 = sign * (frame[1] * f[0] + frame[4] * f[1] + frame[7] * f[2])
            F2 = sign * (frame[2] * f[0] + frame[5] * f[1] + frame[8] * f[2])
            r0, r1, r2 = pos[0] - o[0], pos[1] - o[1], pos[2] - o[2]
            w[side, 0] += F0
            w[side, 1] += F1
            w[side, 2] += F2
            w[side, 3] += sign * (frame[0] * f[3] + frame[3] * f[4] + frame[6] * f[5]) + r1 * F2 - r2 * F1
            w[side, 4] += sign * (frame[1] * f[3] + frame[4] * f[4] + frame[7] * f[5]) + r2 * F0 - r0 * F2
            w[side, 5] += sign * (frame[2] * f[3] + frame[5] * f[4] + frame[8] * f[5]) + r0 * F1 - r1 * F0
    for j in range(obs.contact.shape[0]):
        obs.contact[j] = 0.0
    for side in range(2):
        foot = robot.feet[side]
        mj_applyFT(plant.m, plant.d, w[side, :3].ctypes.data, w[side, 3:].ctypes.data,
                   plant.xpos[foot].ctypes.data, foot, obs.contact.ctypes.data)


@njit(cache=True, inline="always")
def update(plant, robot, obs):
    """After mj_step2 (MjData: the step's starting kinematics, M, h and forces, q̇ integrated): the
    residual r, the filtered estimate and what the controller uses (obs.used)."""
    settings = obs.settings
    dt, nv = settings[TIMESTEP], obs.estimate.shape[0]
    for j in range(nv):  # q̈ = (q̇⁺ - q̇) / dt
        obs.scratch[j] = (plant.qvel[j] - obs.qvel_before[j]) / dt
    mj_mulM(plant.m, plant.d, obs.residual.ctypes.data, obs.scratch.ctypes.data)
    feet_wrenches(plant, robot, obs)
    alpha = dt / (settings[TIME_CONSTANT] + dt)
    for j in range(nv):  # r = M q̈ + h - Bᵀu - passive - Σ J_footᵀ w_foot, then the low-pass filter
        r = obs.residual[j] + plant.qfrc_bias[j] - obs.qfrc_actuator[j] - obs.qfrc_passive[j] - obs.contact[j]
        obs.residual[j] = r
        obs.estimate[j] += alpha * (r - obs.estimate[j])
    e = obs.estimate
    force = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])  # N: the net external force
    obs.totals[0] = max(obs.totals[0], force)
    for k in range(3):
        obs.totals[1 + k] += e[k] * dt
    scale = 1.0 - settings[DEADBAND] / force if force > settings[DEADBAND] else 0.0
    for j in range(nv):
        obs.used[j] = scale * e[j]
