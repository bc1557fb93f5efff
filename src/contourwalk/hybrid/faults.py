"""The fault monitor: when a run must stop (fall, divergence, MuJoCo warning, singular decoupling).

One checker, :func:`fault`, compiled and run by the loop after every step (contourwalk.hybrid.flow), with
its thresholds a scenario's ``faults`` (:class:`~contourwalk.config.loop_schema.FaultsSection`);
:class:`FaultMonitor` names what it finds.
"""

from __future__ import annotations

from math import acos, isfinite
from typing import NamedTuple

import mujoco
import numpy as np
from numba import njit

from contourwalk.config.errors import SimulationFault
from contourwalk.config.loop_schema import FaultsSection
from contourwalk.control.kernel import condition_interval
from contourwalk.hybrid.events import FaultCode
from contourwalk.model.biped import Biped
from contourwalk.model.kinematics import bind

FAULT_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
                  mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_CNSTRFULL,
                  mujoco.mjtWarning.mjWARN_CONTACTFULL, mujoco.mjtWarning.mjWARN_BADCTRL)


LIMITS = np.dtype([(name, np.float64) for name in ("fall_height", "fall_tilt", "hip_height",
                                                   "max_speed")])  # the compiled check's part of FaultsSection
IDS = np.dtype([("pelvis", np.int64), ("trunk", np.int64),  # bodies
                ("hip_L", np.int64), ("hip_R", np.int64)])  # sites


class FaultChecks(NamedTuple):
    """What :func:`fault` tests: the limits and ids (one record each), the warnings' ids, the robot's
    capsule geoms (its links) and their half lengths (m)."""

    limits: np.recarray
    ids: np.recarray
    warnings: np.ndarray
    capsules: np.ndarray
    half_lengths: np.ndarray


def checks(plant: Biped, o: FaultsSection) -> FaultChecks:
    """The :class:`FaultChecks` of ``plant`` with the thresholds of ``o``."""
    m = plant.model
    feet = set(plant.foot_geom.values()) | {plant.floor_geom}
    caps = np.array([g for g in range(m.ngeom) if g not in feet and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
                     and m.geom_bodyid[g] != 0], dtype=np.int64)  # the robot's links
    limits, ids = np.zeros(1, LIMITS).view(np.recarray), np.zeros(1, IDS).view(np.recarray)
    limits[0] = tuple(getattr(o, name) for name in LIMITS.names)
    ids[0] = (plant.pelvis, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk"), plant.hip_site["L"],
              plant.hip_site["R"])
    return FaultChecks(limits, ids, np.array([int(w) for w in FAULT_WARNINGS], dtype=np.int64), caps,
                       m.geom_size[caps, 1].copy())


@njit(cache=True, inline="always")
def fault(dat, checks):
    """(code, index) of the first fault in the state of ``dat`` (FaultCode.OK: none): non-finite state,
    a speed beyond max_speed, a MuJoCo warning, the pelvis below fall_height, the trunk tilted beyond
    fall_tilt, a hip below hip_height, a link's lowest point below the floor (index: the lowest)."""
    limits, ids, caps, half = checks.limits[0], checks.ids[0], checks.capsules, checks.half_lengths
    total = 0.0
    for x in (dat.qpos, dat.qvel, dat.qacc):
        for i in range(x.shape[0]):
            total += x[i]
    for k in range(caps.shape[0]):
        total += dat.geom_xpos[caps[k], 2] + dat.geom_xmat[caps[k], 8]
    if not isfinite(total):
        return FaultCode.NOT_FINITE.value, 0
    for i in range(dat.qvel.shape[0]):
        if abs(dat.qvel[i]) > limits.max_speed:
            return FaultCode.TOO_FAST.value, i
    for w in checks.warnings:
        if dat.warnings[w] > 0:
            return FaultCode.WARNING.value, w
    if dat.xpos[ids.pelvis, 2] < limits.fall_height:
        return FaultCode.PELVIS_LOW.value, 0
    if acos(min(1.0, max(-1.0, dat.xmat[ids.trunk, 8]))) > limits.fall_tilt:
        return FaultCode.TILTED.value, 0
    for side, site in enumerate((ids.hip_L, ids.hip_R)):
        if dat.site_xpos[site, 2] < limits.hip_height:
            return FaultCode.HIP_LOW.value, side
    low, lowest = 0.0, -1
    for k in range(caps.shape[0]):  # a capsule's axis ends: centre ± half-length along its z
        z = dat.geom_xpos[caps[k], 2] - abs(dat.geom_xmat[caps[k], 8]) * half[k]
        if z < low:
            low, lowest = z, k
    if lowest >= 0:
        return FaultCode.LINK_DOWN.value, lowest
    return FaultCode.OK.value, 0


class FaultMonitor:
    """Names the faults that :func:`fault` finds; ``check(d)`` raises :class:`SimulationFault`."""

    def __init__(self, plant: Biped, settings: FaultsSection | None = None):
        self.plant, self.settings, self.m = plant, settings or FaultsSection(), plant.model
        self.checks = checks(plant, self.settings)
        self._bound: tuple | None = None

    def check(self, d: mujoco.MjData) -> None:
        if self._bound is None or self._bound[0] is not d:
            self._bound = (d, bind(self.m, d))
        code, index = fault(self._bound[1], self.checks)
        if code != FaultCode.OK:
            raise self.fault(d, int(code), int(index))

    def fault(self, d: mujoco.MjData, code: int, index: int) -> SimulationFault:
        """The SimulationFault for a code and index of :func:`fault` at the state in ``d``."""
        o = self.settings
        if code == FaultCode.NOT_FINITE:
            return SimulationFault("diverged", "state, acceleration or positions are not finite")
        if code == FaultCode.TOO_FAST:
            return SimulationFault("diverged", f"|q̇| reached {np.max(np.abs(d.qvel)):.1f} > {o.max_speed}")
        if code == FaultCode.WARNING:
            return SimulationFault("mujoco_warning", f"MuJoCo warning {mujoco.mjtWarning(index).name}")
        if code == FaultCode.PELVIS_LOW:
            return SimulationFault("fell", f"pelvis height {d.xpos[self.plant.pelvis][2]:.3f} m < {o.fall_height}")
        if code == FaultCode.TILTED:
            z = float(d.xmat[self.checks.ids[0].trunk, 8])
            return SimulationFault("fell", f"trunk tilt {np.degrees(acos(max(-1.0, min(1.0, z)))):.0f} deg")
        if code == FaultCode.HIP_LOW:
            return SimulationFault("fell", "a hip reached the ground")
        body = mujoco.mj_id2name(self.m, mujoco.mjtObj.mjOBJ_BODY, int(self.m.geom_bodyid[self.checks.capsules[index]]))
        return SimulationFault("fell", f"the {body} touched the ground (a contact other than the feet)")

    def condition_interval(self, condition: float) -> int:
        """Raise if cond([J_st; J_y]) is beyond its maximum, else how often the controller should check it."""
        o = self.settings
        every = condition_interval(condition, o.condition_max, o.condition_every)
        if every < 0:
            raise SimulationFault("singular_decoupling", f"cond([J_st; J_y]) = {condition:.3g} > {o.condition_max:g}")
        return int(every)
