"""The closed loop: MuJoCo's physics with a controller as its brain, as the hybrid system of eq. (4).

Flow: MuJoCo integrates the robot with the controller's torques (``mj_step1``, the controller at
the control rate with zero-order hold, ``mj_step2``).  Guard: :class:`~contourwalk.guard.TouchdownGuard`
on MuJoCo's contact force on the swing foot.  Reset: MuJoCo's contacts produce the impact; the
stance legs swap, and :class:`~contourwalk.reset.ImpactReset` gives the rigid map's prediction
beside it.  :class:`~contourwalk.faults.FaultMonitor` ends a run that fails; :class:`~contourwalk.log.Log`
keeps every step.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import partial

import mujoco
import numpy as np

from .errors import SimulationFault
from .faults import FaultMonitor, FaultOptions
from .guard import TouchdownGuard, sole_zdot
from .log import Log
from .model import Biped, other
from .reset import Impact, ImpactReset, LandingTransient
from .support import Support

__all__ = ["Impact", "SimOptions", "Simulation", "SimulationFault"]


@dataclass
class SimOptions:
    duration: float = 15.0  # s
    support: str = "held"
    control_dt: float | None = None  # s; None: every physics step
    touchdown_force: float = 20.0  # N (≈ 5 % of the weight) of normal contact force on the swing foot that,
    # with the sole moving down (ż_sw < 0, eq. 3), counts as touchdown; lighter touches are scuffs
    contact_force_min: float = 1.0  # N: past theta* any contact this firm counts as touchdown
    min_step_fraction: float = 0.5  # touchdown counts only past this fraction of the step's phase
    lift_height: float = 0.002  # m: the swing sole this high without contact force has lifted off
    settle_max: float = 0.03  # s: contacts alone: MuJoCo's q̇⁺ at the landing foot's slowest moment, at most this late
    faults: FaultOptions = field(default_factory=FaultOptions)
    push: dict | list | None = None  # {"force": [Fx, Fy, Fz] N, "start": s, "duration": s} on the trunk, or a list
    noise_q: float = 0.0  # std of sensor noise on q (rad, m)
    noise_qd: float = 0.0  # std of sensor noise on q̇
    seed: int = 0


class Simulation:
    """Runs a controller against MuJoCo from an initial state.

    ``plant`` is the biped that MuJoCo integrates; the controller may hold a different model.
    """

    def __init__(self, plant: Biped, controller, qpos0: np.ndarray, qvel0: np.ndarray,
                 stance: str, s_d, opts: SimOptions, controller_model: mujoco.MjModel | None = None):
        self.plant, self.m, self.ctrl, self.s_d, self.opts, self.stance = plant, plant.model, controller, s_d, opts, stance
        self.d = d = mujoco.MjData(self.m)
        d.qpos[:], d.qvel[:] = qpos0, qvel0
        mujoco.mj_forward(self.m, d)
        self.support = Support(plant, opts.support)
        self.guard = TouchdownGuard(opts.touchdown_force, opts.contact_force_min, opts.min_step_fraction,
                                    opts.lift_height)
        self.reset = ImpactReset(plant)
        self.faults = FaultMonitor(plant, opts.faults, d)
        self.n_steps = round(opts.duration / self.m.opt.timestep) + 1
        self.log = Log(plant, d, self.n_steps)
        self.impacts: list[Impact] = []
        self.stop_reason, self.stop_message, self.wall_time = "completed", "", 0.0
        self.rng = np.random.default_rng(opts.seed)
        self._ctrl_every = 1 if not opts.control_dt else max(1, round(opts.control_dt / self.m.opt.timestep))
        self._control_now = True  # at the start and after a touchdown or a weld switch (event-triggered)
        self._landing: LandingTransient | None = None
        self._trunk = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        pushes = [opts.push] if isinstance(opts.push, dict) else list(opts.push or [])
        self._pushes = [(float(p.get("start", 0.0)), float(p.get("start", 0.0)) + float(p.get("duration", 0.0)),
                         np.asarray(p.get("force", [0, 0, 0]), float)) for p in pushes]
        # the controller sees the plant's data, or its own copy: with sensor noise, or when its model
        # differs from the plant's (model mismatch: its inertia and bias forces come from its model)
        own = controller_model is not None and controller_model is not self.m
        self._ctrl_model = controller_model if own else self.m
        self._sensor = mujoco.MjData(self._ctrl_model) if (own or opts.noise_q or opts.noise_qd) else None
        sole = d.site_xpos[plant.sole[stance]]
        self.x_st, self.y_st = float(sole[0]), float(sole[1])
        self.support.hold(d, stance)
        controller.reset(d, stance, self.x_st, self.y_st, 0.0)
        controller.set_condition_check(opts.faults.condition_every)
        self._new_segment(0)

    # ------------------------------------------------------------------ the hybrid loop, eq. (4)
    def run(self, progress=None, probe=None) -> Simulation:
        """Run to the end (or a fault).  ``probe(sim, row)``, if given, is called after each step's row
        is written, before the fault test and the guard (tests compare the log with reference measures)."""
        t0 = time.perf_counter()
        try:
            while self.log.n < self.n_steps - 1:
                if self._flow(progress, probe):  # the continuous phase, until x reaches the guard
                    self._jump()  # x⁺ = Δ(x⁻)
        except SimulationFault as f:
            self.stop_reason, self.stop_message = f.reason, str(f)
        except KeyboardInterrupt:
            self.stop_reason, self.stop_message = "interrupted", "interrupted by the user"
        except (np.linalg.LinAlgError, FloatingPointError, ValueError) as exc:
            self.stop_reason, self.stop_message = "controller_error", f"{type(exc).__name__}: {exc}"
        except Exception as exc:  # noqa: BLE001 - any other fault inside the loop: end the run, keep the log
            self.stop_reason, self.stop_message = "error", f"{type(exc).__name__}: {exc}"
        try:
            self.log.derive(self.support, self.s_d)
        except KeyboardInterrupt:  # (an interrupt in these few ms: finish them, the run ends as interrupted)
            self.stop_reason, self.stop_message = "interrupted", "interrupted by the user"
            self.log.derive(self.support, self.s_d)
        self.wall_time = time.perf_counter() - t0  # (the derived columns included)
        if progress is not None:
            progress(self.d.time, self.opts.duration, len(self.impacts), done=True)
        return self

    def _flow(self, progress, probe) -> bool:
        """Physics steps with the controller until the guard fires (True) or the run ends (False)."""
        d, log, plant = self.d, self.log, self.plant
        while log.n < self.n_steps - 1:
            t = d.time
            i = self._step()
            if probe is not None:
                probe(self, i)
            self.faults.check()
            if self._landing is not None:
                self._settle(t, i)
            swing = other(self.stance)
            z_sw = float(d.site_xpos[plant.sole[swing], 2])
            if self.guard(t, z_sw, float(log.swing_force[i]), self.ctrl.phase_fraction(), partial(self._zdot, swing)):
                return True
            if progress is not None and i % 200 == 0:
                progress(d.time, self.opts.duration, len(self.impacts))
        return False

    def _step(self) -> int:
        """One physics step with the controller, logged as row i (returned)."""
        m, d, log, i = self.m, self.d, self.log, self.log.n
        t = d.time
        mujoco.mj_step1(m, d)
        if self._control_now or i % self._ctrl_every == 0:
            self._control_now = False
            d.ctrl[:] = self.ctrl.compute(t, self._controller_data())
            cond = self.ctrl.diagnostics.condition
            if cond != self._last_condition:
                self.ctrl.set_condition_check(self.faults.condition_interval(cond))
                self._last_condition = cond
        if self._pushes:
            d.xfrc_applied[self._trunk, :3] = self._push_at(t)
        log.state_row(i)
        mujoco.mj_step2(m, d)
        # MjData still holds the step's starting kinematics and velocities, and this step's forces
        mujoco.mj_rnePostConstraint(m, d)  # cfrc_ext: contacts + weld on the stance foot
        log.step_row(i, self.ctrl.diagnostics)
        self.support.contact_wrench(d, self.stance, log.wrench[i])
        log.swing_force[i] = self.support.foot_contact_normal(d, other(self.stance))
        return i

    _last_condition = None

    def _jump(self) -> None:
        """The touchdown in the step just logged: the swap of eq. (2) (the landing leg becomes the
        stance leg), the rigid map's prediction beside MuJoCo's impact, the weld moved."""
        i, d, sup = self.log.n - 1, self.d, self.support
        imp = self.reset(self.log.t[i], self.log.qpos[i], self.log.qvel[i], self.stance, self.guard.surface_time)
        self.impacts.append(imp)
        sup.release(d, self.stance)
        self.stance = new = imp.landing
        sole = d.site_xpos[self.plant.sole[new]]
        self.x_st, self.y_st = float(sole[0]), float(sole[1])
        sup.mark_landing(d, new)
        self.ctrl.set_stance(new, self.x_st, self.y_st, d.time)
        if self.opts.support == "held":  # MuJoCo's contact arrested the foot within the step: hold it now
            imp.qvel_post_mujoco, imp.t_settled = d.qvel.copy(), d.time
            sup.hold(d, new)
        else:
            self._landing = LandingTransient(imp, self.opts.settle_max)
        self._control_now = True
        self.guard.new_step()
        self._new_segment(i + 1)

    def _settle(self, t: float, i: int) -> None:
        """Contacts alone: the landing transient's step (row i began at time t)."""
        vel = np.zeros(6)  # (mj_objectVelocity reads cvel of mj_step1: the speed at the step's start)
        mujoco.mj_objectVelocity(self.m, self.d, mujoco.mjtObj.mjOBJ_BODY, self.plant.foot[self.stance], vel, 0)
        speed = float(np.linalg.norm(vel[3:]) + 0.5 * self.plant.params.foot_length * np.linalg.norm(vel[:3]))
        if self._landing(t, speed, self.log.qvel[i], self.d.time):
            self.support.hold(self.d, self.stance)  # (contacts alone: the landing pose is noted)
            self._landing, self._control_now = None, True
            self._new_segment(i + 1)

    # ------------------------------------------------------------------ helpers
    def _zdot(self, side: str) -> float:
        """ż of foot ``side``'s sole (m/s) at the logged step's start (eq. 3)."""
        d, foot = self.d, self.plant.foot[side]
        return float(sole_zdot(d.cvel[foot], d.site_xpos[self.plant.sole[side]], d.subtree_com[self.m.body_rootid[foot]]))

    def _new_segment(self, row: int) -> None:
        sup, st = self.support, self.stance
        self.log.segment(row, st, sup.landing_pos[st], sup.landing_quat[st], self.x_st, self.y_st)

    def _controller_data(self):
        """The state the controller sees: the plant's, or a noisy copy (sensor noise)."""
        if self._sensor is None:
            return self.d
        s, o = self._sensor, self.opts
        s.qpos[:] = self.d.qpos
        s.qvel[:] = self.d.qvel
        if o.noise_q:
            s.qpos[7:] += self.rng.normal(0.0, o.noise_q, self.m.nq - 7)
        if o.noise_qd:
            s.qvel[6:] += self.rng.normal(0.0, o.noise_qd, self.m.nv - 6)
        s.time = self.d.time
        mujoco.mj_fwdPosition(self._ctrl_model, s)
        mujoco.mj_fwdVelocity(self._ctrl_model, s)
        return s

    def push_at(self, t: float) -> np.ndarray:
        """The sum of the pushes active at time t (N, world axes)."""
        f = np.zeros(3)
        for t0, t1, force in self._pushes:
            if t0 <= t < t1:
                f += force
        return f

    _push_at = push_at
