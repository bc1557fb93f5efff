"""The fault monitor: when a run must stop (fall, divergence, MuJoCo warning, singular decoupling).

One checker, :meth:`FaultMonitor.check`, with its thresholds in :class:`FaultOptions`: every test
is a margin that is >= 0 while the run is fine, and the first failing one names the fault.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import acos, inf, isfinite

import mujoco
import numpy as np

from .errors import SimulationFault
from .gather import Gather
from .model import SIDES, Biped

FAULT_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
                  mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_CNSTRFULL,
                  mujoco.mjtWarning.mjWARN_CONTACTFULL, mujoco.mjtWarning.mjWARN_BADCTRL)


@dataclass
class FaultOptions:
    fall_height: float = 0.45  # m: pelvis below this is a fall
    fall_tilt: float = 1.0  # rad: trunk tilt beyond this is a fall
    hip_height: float = 0.3  # m: a hip joint below this is a fall
    max_speed: float = 50.0  # rad/s or m/s: any |qvel| beyond this is divergence
    condition_max: float = 1e3  # cond([J_st; J_y]) beyond this stops the run (walking: 33-49; ~24/knee angle)
    condition_every: int = 50  # check the condition number every N control calls, every call above 10 % of max


class FaultMonitor:
    """Checks the state in MjData after each step.  ``check(d)`` raises :class:`SimulationFault`.

    Geometric margins (pelvis height, trunk tilt, hip heights, the lower ends of the robot's
    capsules above the floor) are one affine map of a few gathered numbers; the speed, finiteness
    and MuJoCo's warnings are tested beside them.
    """

    def __init__(self, plant: Biped, opts: FaultOptions, data: mujoco.MjData):
        m = plant.model
        self.plant, self.opts, self.m = plant, opts, m
        self._trunk = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        feet = set(plant.foot_geom.values()) | {plant.floor_geom}
        self._caps = [g for g in range(m.ngeom) if g not in feet and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
                      and m.geom_bodyid[g] != 0]  # the robot's links: any of them below the floor is a fall
        d = data
        self._gather = Gather(d, {
            "pelvis_z": (d.xpos, [3 * plant.pelvis + 2]),
            "trunk_zz": (d.xmat, [9 * self._trunk + 8]),
            "hip_z": (d.site_xpos, [3 * plant.hip_site[s] + 2 for s in SIDES]),
            "caps_z": (d.geom_xpos, [3 * g + 2 for g in self._caps]),
            "caps_zz": (d.geom_xmat, [9 * g + 8 for g in self._caps]),
        })
        c, n = self._gather.cols, self._gather.size
        rows, self._labels = [], []

        def margin(label, coefs: dict[int, float], const: float) -> None:
            r = np.zeros(n + 1)
            for col, coef in coefs.items():
                r[col] = coef
            r[n] = const
            rows.append(r)
            self._labels.append(label)

        margin("pelvis", {c["pelvis_z"].start: 1.0}, -opts.fall_height)
        # arccos(z) > fall_tilt  <=>  z < cos(fall_tilt); the 1e-12 keeps the test on the safe side
        margin("tilt", {c["trunk_zz"].start: 1.0}, -(np.cos(opts.fall_tilt) + 1e-12) if opts.fall_tilt < np.pi else 1.0)
        for k in range(2):
            margin("hip", {c["hip_z"].start + k: 1.0}, -opts.hip_height)
        for k, g in enumerate(self._caps):  # a capsule's lower end z - |cos| h, as two linear margins z -/+ h cos
            h = float(m.geom_size[g, 1])
            for sign in (-1.0, 1.0):
                margin(("capsule", g), {c["caps_z"].start + k: 1.0, c["caps_zz"].start + k: sign * h}, 0.0)
        self._W = np.array(rows)
        self._row = np.zeros(n + 1)
        self._row[n] = 1.0
        self._margins = np.zeros(len(rows))
        self._speed2 = opts.max_speed**2
        self._qpos, self._qvel, self._qacc = d.qpos, d.qvel, d.qacc
        self._warnings = d.warning.number
        self._warning_ids = [int(w) for w in FAULT_WARNINGS]
        self._data = d

    def check(self, d: mujoco.MjData | None = None) -> None:
        """Raise SimulationFault if the state in ``d`` (default: the data it was made for) is a fault."""
        if d is not None and d is not self._data:
            FaultMonitor(self.plant, self.opts, d).check()
            return
        qvel = self._qvel
        speed2 = qvel.dot(qvel)  # NaN or inf propagate, and any |q̇_i| > max_speed makes it exceed max_speed²
        finite = isfinite(speed2 + self._qacc.dot(self._qacc) + self._qpos.dot(self._qpos))
        self._gather(self._row[:-1])
        margins = np.dot(self._W, self._row, out=self._margins).tolist()
        warned = self._warnings.tolist()
        if finite and speed2 < self._speed2 and min(margins) >= 0.0 and sum(margins) < inf \
                and not any(warned[w] for w in self._warning_ids):
            return
        self._diagnose(margins, warned)

    def _diagnose(self, margins: list[float], warned: list[int]) -> None:
        d, o = self._data, self.opts
        if not (all(isfinite(x) for x in margins) and np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))
                and np.all(np.isfinite(d.qacc))):
            raise SimulationFault("diverged", "state, acceleration or positions are not finite")
        speed = float(np.max(np.abs(d.qvel)))
        if speed > o.max_speed:
            raise SimulationFault("diverged", f"|q̇| reached {speed:.1f} > {o.max_speed}")
        for w in FAULT_WARNINGS:
            if warned[int(w)] > 0:
                raise SimulationFault("mujoco_warning", f"MuJoCo warning {w.name}")
        low = None  # the lowest capsule end below the floor
        for label, value in zip(self._labels, margins):
            if value >= 0.0:
                continue
            if label == "pelvis":
                raise SimulationFault("fell", f"pelvis height {value + o.fall_height:.3f} m < {o.fall_height}")
            if label == "tilt":
                tilt = acos(max(-1.0, min(1.0, float(d.xmat[self._trunk, 8]))))
                if tilt > o.fall_tilt:
                    raise SimulationFault("fell", f"trunk tilt {np.degrees(tilt):.0f} deg")
            elif label == "hip":
                raise SimulationFault("fell", "a hip reached the ground")
            elif low is None or value < low[0]:
                low = (value, label[1])
        if low is not None:
            body = mujoco.mj_id2name(self.m, mujoco.mjtObj.mjOBJ_BODY, int(self.m.geom_bodyid[low[1]]))
            raise SimulationFault("fell", f"the {body} touched the ground (a contact other than the feet)")

    def condition_interval(self, condition: float) -> int:
        """Raise if cond([J_st; J_y]) is beyond its maximum; else how often the controller should check
        it: near a singular pose it grows within milliseconds (a knee snapping straight), so above
        10 % of the maximum at every call."""
        if condition > self.opts.condition_max:
            raise SimulationFault("singular_decoupling", f"cond([J_st; J_y]) = {condition:.3g} > {self.opts.condition_max:g}")
        return 1 if condition > 0.1 * self.opts.condition_max else self.opts.condition_every
