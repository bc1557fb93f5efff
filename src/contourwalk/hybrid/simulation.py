"""The closed loop: MuJoCo's physics with a controller as its brain, as the hybrid system of eq. (4).

Flow: MuJoCo integrates the robot with the controller's torques (``mj_step1``, the controller at
the control rate with zero-order hold, ``mj_step2``), compiled (contourwalk.hybrid.flow).  Guard: :class:`~contourwalk.hybrid.guard.TouchdownGuard`
on MuJoCo's contact force on the swing foot.  Reset: MuJoCo's contacts produce the impact; the
stance legs swap, and :class:`~contourwalk.hybrid.reset.ImpactReset` gives the rigid map's prediction
beside it.  :class:`~contourwalk.hybrid.faults.FaultMonitor` ends a run that fails; :class:`~contourwalk.hybrid.log.Log`
keeps every step.
"""

from __future__ import annotations

import time

import mujoco
import numpy as np

from contourwalk.config.errors import SimulationFault
from contourwalk.config.scenario_schema import ScenarioFile
from contourwalk.control import disturbance, double_support, two_foot_qp, wrench_qp
from contourwalk.control.kernel import Command
from contourwalk.control.outputs import work, zero_pattern
from contourwalk.hybrid import flow
from contourwalk.hybrid.domains import DOUBLE_SUPPORT, SINGLE_SUPPORT, LiftOffGuard, TrailingFoot, no_lift_off
from contourwalk.hybrid.events import Event
from contourwalk.hybrid.faults import FaultMonitor
from contourwalk.hybrid.guard import TouchdownGuard
from contourwalk.hybrid.log import RAW_COLUMNS, STANCE_CODE, Log
from contourwalk.hybrid.reset import Impact, ImpactReset, LandingTransient
from contourwalk.hybrid.support import Support
from contourwalk.model.biped import SIDES, Biped, other
from contourwalk.model.kinematics import bind, robot

__all__ = ["Impact", "Simulation", "SimulationFault"]


def s_d_table(s_d, times: np.ndarray) -> np.ndarray:
    """(n, 3) [s_d, ṡ_d, s̈_d] at ``times``: a Trajectory's table (vectorized), or any callable's values."""
    table = getattr(s_d, "table", None)
    return table(times) if table is not None else np.array([s_d(t) for t in times.tolist()])


def _structure(value, known=None, seen=None):
    """What Numba's type of ``value`` depends on, for the loop's arguments (NamedTuples of arrays and
    scalars): each array's class, dtype, dimensions, layout, writeability and alignment, each scalar's
    class.  Far cheaper than ``numba.typeof`` of the nested records (~15 ms for the loop's arguments).
    ``known``: {id: (tuple, its structure)} of an earlier call, reused for a tuple that is the same object (a
    tuple's members cannot change); ``seen`` gets this call's tuples the same way."""
    if isinstance(value, np.ndarray):
        flags = value.flags
        layout = "C" if flags.c_contiguous else ("F" if flags.f_contiguous else "A")
        return type(value), value.dtype, value.ndim, layout, flags.writeable, flags.aligned
    if isinstance(value, tuple):
        hit = known.get(id(value)) if known is not None else None
        if hit is None or hit[0] is not value:
            hit = value, (type(value), tuple(_structure(v, known, seen) for v in value))
        if seen is not None:
            seen[id(value)] = hit
        return hit[1]
    return type(value)


_VERSIONS: dict = {}  # (function, the arguments' structure) -> its compiled version


def _compiled_version(function, args, known: dict | None = None):
    """The compiled version of the Numba function ``function`` for these arguments' types, to call directly:
    the dispatcher's type resolution of the loop's nested records costs ~20 µs a call, a tenth of a 10-step
    chunk (contourwalk.envs steps in such chunks).  Found once per structure of the arguments (a new gait's
    pattern at each touchdown of a gait family has the same).  The function itself without JIT, or when
    not found.  ``known``: the caller's record of the arguments' tuples and their structures (see
    :func:`_structure`), renewed here: at a gait family's touchdown only the new pattern is walked, not the
    ~270 arrays of the other arguments (0.7 ms a touchdown, 34 ms of a 15 s ground run's wall time)."""
    overloads = getattr(function, "overloads", None)
    if overloads is None:  # NUMBA_DISABLE_JIT=1
        return function
    seen: dict = {}
    key = (function, _structure(args[:-1], known, seen))
    if known is not None:
        known.clear()
        known.update(seen)
    found = _VERSIONS.get(key)
    if found is not None:
        return found
    import numba

    sig = tuple(numba.typeof(a) for a in args)
    if sig not in overloads:
        function(*args[:-1], 0)  # compile (or load from the cache) for these types: zero steps change nothing
    found = overloads.get(sig)
    if found is None:
        return function
    _VERSIONS[key] = found.entry_point
    return found.entry_point


class Simulation:
    """Runs a controller against MuJoCo from an initial state.

    ``plant`` is the biped that MuJoCo integrates; the controller may hold a different model.
    ``scenario``: the validated scenario file whose run this is: its ``duration``, ``support``,
    ``controller.control_dt``, ``disturbances`` (pushes, sensor noise and its seed), ``guard`` and ``faults``.
    ``lift_tol``: the gait's allowance for the old stance foot's downward corners at touchdown (m/s per m/s;
    contourwalk.hybrid.reset).
    ``lift_off``: a standing start (contourwalk.hybrid.domains): the run begins in double support, which
    this guard ends (the controller's ``lift_off(t)`` starts single support).
    """

    CHUNK = 500  # compiled steps between returns to Python (progress, Ctrl-C)

    def __init__(self, plant: Biped, controller, qpos0: np.ndarray, qvel0: np.ndarray,
                 stance: str, s_d, scenario: ScenarioFile | None = None, lift_tol: float = 0.0,
                 controller_model: mujoco.MjModel | None = None, lift_off: LiftOffGuard | None = None):
        self.scenario = scenario = scenario if scenario is not None else ScenarioFile()
        self.plant, self.m, self.ctrl, self.s_d, self.stance = plant, plant.model, controller, s_d, stance
        self.d = d = mujoco.MjData(self.m)
        d.qpos[:], d.qvel[:] = qpos0, qvel0
        mujoco.mj_forward(self.m, d)
        self.support = Support(plant, scenario.support)
        self.guard = TouchdownGuard(scenario.guard)
        self.reset = ImpactReset(plant, lift_tol)
        self.faults = FaultMonitor(plant, scenario.faults)
        self.n_steps = round(scenario.duration / self.m.opt.timestep) + 1
        self.log = Log(plant, self.n_steps, plant.nv - 6)
        self.impacts: list[Impact] = []
        self.stop_reason, self.stop_message, self.wall_time = "completed", "", 0.0
        self.compile_time = 0.0  # s: compiling the loop (or loading it from the cache) before the run, not in wall_time
        noise = scenario.disturbances.noise
        self.rng = np.random.default_rng(scenario.noise_seed())
        self._landing: LandingTransient | None = None
        self._s_d: np.ndarray | None = None  # s_d at each row's time (advance() fills it)
        self.stop_traceback: str | None = None  # an exception that ended the run: its traceback, and where
        self.stop_location: str | None = None  # it was raised (outside contourwalk: "file:line, in function")
        self._ended = False
        # the controller sees the plant's data, or its own copy: with sensor noise, or when its model
        # differs from the plant's (model mismatch: its inertia and bias forces come from its model)
        own = controller_model is not None and controller_model is not self.m
        ctrl_model = controller_model if own else self.m
        self._sensor = mujoco.MjData(ctrl_model) if (own or noise.q or noise.qd) else None
        self._plant_data = bind(self.m, d)
        self._sensor_data = bind(ctrl_model, self._sensor) if self._sensor is not None else self._plant_data
        self._robot = robot(plant)
        self._work = work(self.m.nv, self.m.nu, self.m.nu)  # the diagnostics of a controller that runs in Python
        # (full actuation: as many outputs as hinges, 11, or 13 for the hip-yaw biped)
        self._no_contact_qp = wrench_qp.disabled(self.m.nv)  # (the compiled loop's arguments without one)
        self._no_double_support = double_support.disabled(plant)
        # a controller in Python: the compiled step's parts of the same types, its results copied in
        self._python_parts = flow.ControllerParts(self._robot, zero_pattern(), Command(*(np.zeros(self._work.y.shape[0])
                                                                                      for _ in range(6))),
                                                  self._work, self._no_contact_qp, self._no_double_support)
        self._condition_every_sent = 0
        self._structures: dict = {}  # the loop's argument tuples and their structures (_compiled_version)
        self._loop = self._make_loop(lift_off)
        sole = d.site_xpos[plant.sole[stance]]
        self.x_st, self.y_st = float(sole[0]), float(sole[1])
        self.support.hold(d, stance)
        # the domain (eq. 4 and its standing start): double support until the lift-off guard fires
        self.domain, self.lift_off, self.lift_off_time = (DOUBLE_SUPPORT if lift_off else SINGLE_SUPPORT), lift_off, None
        self.trailing = TrailingFoot() if lift_off else None
        self._trailing_rows = None  # the rows of double support that count for the trailing foot's measures
        if lift_off:
            self.support.mark_landing(d, other(stance))  # (the trailing foot's slip and rotation from here)
            self._trailing_side = trailing = other(stance)
            self._trailing_pose = (self.support.landing_pos[trailing].copy(), self.support.landing_quat[trailing].copy())
        controller.reset(d, stance, self.x_st, self.y_st, 0.0)
        controller.set_condition_check(scenario.faults.condition_every)
        self._new_segment(0)

    def _make_loop(self, lift_off: LiftOffGuard | None) -> flow.Loop:
        scenario, m, log = self.scenario, self.m, self.log
        sensor_noise, control_dt = scenario.disturbances.noise, scenario.controller.control_dt
        push = np.array([[p.start, p.start + p.duration, *p.vector()] for p in scenario.disturbances.push],
                        float).reshape(-1, 5)  # rows [start, end (s), force (N, world axes)]
        self.times = np.zeros(self.n_steps)  # each row's time, as MuJoCo advances it (time += timestep)
        for i in range(1, self.n_steps):
            self.times[i] = self.times[i - 1] + m.opt.timestep
        width = (m.nq - 7) * (sensor_noise.q > 0) + (m.nv - 6) * (sensor_noise.qd > 0)  # a row per control update
        noise = self.rng.standard_normal((self.n_steps + 2000, width)) if width else np.zeros((0, 0))
        settings = flow.record(
            flow.SETTINGS, n_steps=self.n_steps,
            control_every=1 if not control_dt else max(1, round(control_dt / m.opt.timestep)),
            trunk=mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk"), noise_q=sensor_noise.q,
            noise_qd=sensor_noise.qd,
            condition_max=scenario.faults.condition_max, condition_every=scenario.faults.condition_every,
            has_sensor=int(self._sensor is not None), **self._ramp_updates(control_dt), **self._slew(control_dt))
        state = flow.record(flow.STATE, control_now=1, condition=np.nan, ramp_step=np.iinfo(np.int64).max)
        log_arrays = flow.LogArrays(log.state, log.y, log.ydot, log.v, log.qacc, log.wrench_needed, log.ydd, log.wrench,
                                    log.theta, log.swing_force, log.raw)
        side = self._ankle_side()  # (the ankles' actuators: ramp_mask 1 where side >= 0)
        return flow.Loop(settings, state, push, np.zeros((self.n_steps, 3)), noise, log_arrays, np.zeros(1),
                         self._observer(), lift_off.record if lift_off is not None else no_lift_off(),
                         np.zeros((self.n_steps if lift_off is not None else 0, 6)), np.zeros(m.nu),
                         (side >= 0.0).astype(float), side, np.zeros(m.nu))

    def _slew(self, control_dt: float | None) -> dict:
        """controller.ankle_slew in control updates (flow.slew_torques): slew N·m per update, slew_after updates
        after each touchdown, slew_hold s after the last external force felt; slew 0: no limit."""
        law = self.scenario.controller.slew()
        if law is None:
            return {"slew": 0.0, "slew_after": 0, "slew_hold": 0.0}
        dt = control_dt or self.m.opt.timestep
        return {"slew": law.rate * dt, "slew_after": max(1, round(law.after / dt)), "slew_hold": law.hold}

    def _ankle_side(self) -> np.ndarray:
        """(nu,) STANCE_CODE of the foot whose ankle an actuator drives, -1 for the others (flow.slew_torques)."""
        m = self.m
        names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in range(m.nu)]
        return np.array([float(STANCE_CODE[n[-1]]) if n.startswith("ankle") else -1.0 for n in names])

    def _ramp_updates(self, control_dt: float | None) -> dict:
        """controller.touchdown_ramp in control updates (flow.ramp_torques): the ankles' torques are the new
        stance's from the ramp_updates-th update after a touchdown on, rising at most 1/ramp_rise per
        update; ramp_updates 0: no ramp."""
        ramp = self.scenario.controller.ramp()
        if ramp is None:
            return {"ramp_updates": 0, "ramp_rise": 1.0}
        dt = control_dt or self.m.opt.timestep
        return {"ramp_updates": max(1, round(ramp.longest / dt)), "ramp_rise": max(1.0, ramp.rise / dt)}

    @property
    def observer(self) -> disturbance.Observer:
        """The loop's disturbance observer (``enabled[0]`` 0 without controller.disturbance_observer): its
        estimate (N, N·m), what the controller was given, and ``totals`` (the largest force, N; the
        estimate's impulse, N·s)."""
        return self._loop.observer

    def _observer(self) -> disturbance.Observer:
        """The scenario's disturbance observer (controller.disturbance_observer: time_constant s, deadband N),
        writing into the controller's Work.disturbance (the contouring controller's); else a disabled one."""
        settings = self.scenario.controller.observer()
        if settings is None:
            return disturbance.disabled(self.m, self.d)
        if not hasattr(self.ctrl, "work"):
            raise ValueError("controller.disturbance_observer needs the contouring controller (its work record)")
        return disturbance.make(self.m, self.d, self.ctrl.work.disturbance, settings.time_constant, settings.deadband)

    # ------------------------------------------------------------------ the hybrid loop, eq. (4)
    def run(self, progress=None, probe=None) -> Simulation:
        """Run to the end (or a fault).  ``probe(sim, row)``, if given, is called after each step's row
        is written (tests compare the log with reference measures)."""
        self.advance(self.n_steps, progress, probe)
        self.finish(progress)
        return self

    @property
    def running(self) -> bool:
        """Whether the run goes on: not at its end, not stopped by a fault or an interrupt."""
        return not self._ended

    def advance(self, n: int, progress=None, probe=None) -> bool:
        """Run the hybrid loop for up to ``n`` more physics steps (log rows), touchdowns included; stop
        early at the run's end or a fault (``stop_reason``).  True while the run goes on.  A run stepped
        this way and :meth:`finish`-ed gives the same log as :meth:`run` (the compiled steps are the same
        whatever the chunks)."""
        if self._ended:
            return False
        if self._s_d is None:  # (before the clock starts: wall_time is the run's, compile_time the compiler's)
            self.compile_time = self._compile()
        t0 = time.perf_counter()
        if self._s_d is None:  # s_d at each row's time: the log's, and the controller's (the same, unless
            self._s_d = s_d_table(self.s_d, self.times)  # it has its own)
            self._compiled_s_d()
        until = min(self.log.n + int(n), self.n_steps - 1)
        try:
            while self.log.n < until:
                if self._flow(progress, probe, until):  # the continuous phase, until x reaches the guard
                    self._jump()  # x⁺ = Δ(x⁻)
            if self.log.n >= self.n_steps - 1:
                self._ended = True
        except SimulationFault as f:
            self._stop(f.reason, str(f))
        except KeyboardInterrupt:
            self._stop("interrupted", "interrupted by the user")
        except (np.linalg.LinAlgError, FloatingPointError, ValueError) as exc:
            self._stop("controller_error", f"{type(exc).__name__}: {exc}")
            self._note_exception(exc)
        except Exception as exc:  # noqa: BLE001 - any other fault inside the loop: end the run, keep the log
            self._stop("error", f"{type(exc).__name__}: {exc}")
            self._note_exception(exc)
        self.wall_time += time.perf_counter() - t0
        return not self._ended

    def _compile(self) -> float:
        """Compile the compiled step for this run's arguments (or load it from Numba's cache) without
        stepping, and the compiled functions that the touchdowns' reset and the log's derived columns
        call from Python (a first call loads each from the cache: 10-20 ms); the seconds it took.  (A
        controller in Python compiles what it calls when it calls it.)"""
        t0 = time.perf_counter()
        self._steps(0)  # (zero steps: nothing changes)
        self.reset.prepare()
        self.log.prepare()
        return time.perf_counter() - t0

    def _note_exception(self, exc: BaseException) -> None:
        """An exception that ended the run: its traceback (``stop_traceback``) and where it was raised, the
        innermost line outside the contourwalk package, e.g. in a controller of the user's
        (``stop_location``: "file:line, in function")."""
        import traceback
        from pathlib import Path

        package = Path(__file__).resolve().parents[1]  # src/contourwalk
        frames = traceback.extract_tb(exc.__traceback__)
        self.stop_traceback = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
        own = [f for f in frames if not Path(f.filename).resolve().is_relative_to(package)]
        where = own[-1] if own else (frames[-1] if frames else None)
        self.stop_location = f"{where.filename}:{where.lineno}, in {where.name}" if where else None

    def _stop(self, reason: str, message: str) -> None:
        self.stop_reason, self.stop_message, self._ended = reason, message, True

    def finish(self, progress=None) -> Simulation:
        """The log's derived columns (after the last :meth:`advance`); the wall time includes them."""
        t0 = time.perf_counter()
        s_d = self._s_d if self._s_d is not None else self.s_d
        try:
            self._derive(s_d)
        except KeyboardInterrupt:  # (an interrupt in these few ms: finish them, the run ends as interrupted)
            self._stop("interrupted", "interrupted by the user")
            self._derive(s_d)
        self.wall_time += time.perf_counter() - t0  # (the derived columns included)
        if progress is not None:
            progress(self.d.time, self.scenario.duration, len(self.impacts), done=True)
        return self

    def _derive(self, s_d) -> None:
        """The log's derived columns, and the trailing foot's measures while both feet stood."""
        self.log.derive(self.support, s_d)
        if self.trailing is not None:
            n = self._trailing_rows if self._trailing_rows is not None else self.log.n
            side = self._trailing_side
            raw = self.log.raw[:n]
            foot = {name: raw[:, RAW_COLUMNS[f"{name}_{side}"]] for name in ("cfrc", "com", "sole", "pos", "quat", "mat")}
            self.trailing.measure(self.support, SIDES.index(side), self._loop.trailing[:n], foot, *self._trailing_pose)

    def _flow(self, progress, probe, until: int) -> bool:
        """Physics steps with the controller until the guard fires (True), or the run ends or the log
        has ``until`` rows (False)."""
        while True:
            # Python looks at every step (each call then ends at most one step, and a controller in Python
            # is called at the next step's begin, after these looks: the order of the former Python step)
            one = probe is not None or self._landing is not None
            before = self.log.n
            event, code, index = self._steps(1 if one else min(self.CHUNK, until - before))
            i = self.log.n = int(self._loop.state[0].rows)
            if probe is not None and i > before:
                probe(self, i - 1)
            if event == Event.CONTROL:  # a controller in Python: compute, then the next call ends the step
                self._control_from_python()
                continue
            if event == Event.FAULT:
                if self.domain is DOUBLE_SUPPORT:  # (the trailing foot's measures end before the fault's row)
                    self._trailing_rows = i - 1
                raise self.faults.fault(self.d, code, index)
            if event == Event.SINGULAR:
                raise SimulationFault("singular_decoupling", f"cond([J_st; J_y]) = {self.ctrl.diagnostics.condition:.3g}"
                                                             f" > {self.scenario.faults.condition_max:g}")
            if event == Event.SINGULAR_MATRIX:
                raise np.linalg.LinAlgError("singular decoupling matrix [J_st; J_y]")
            if event == Event.CONTACT_QP_FAILED:  # (as WrenchConstraint.project)
                flag = int(self.ctrl.compiled().contact.stats[wrench_qp.EXIT_FLAG])
                raise np.linalg.LinAlgError(f"contact QP failed (DAQP exit flag {flag})")
            if event == Event.DOUBLE_SUPPORT_FAILED:  # (as DoubleSupport.compute)
                flag = int(self.ctrl.compiled().double_support.qp.stats[0].exit_flag)
                raise np.linalg.LinAlgError(two_foot_qp.failure(flag))
            if self._landing is not None and i > before:
                self._settle(i - 1)
            if event in (Event.LIFT_OFF, Event.TOUCHDOWN):
                return True
            if event == Event.END:
                return False
            if i >= until:
                return False
            if progress is not None:
                progress(self.d.time, self.scenario.duration, len(self.impacts))

    def _steps(self, n: int):
        """Up to n physics steps through the compiled step, flow.advance, with the controller's compiled
        parts, or (a controller that runs in Python) the simulation's own parts of the same types and
        Event.CONTROL at each control update."""
        c = self.ctrl.compiled()
        self._loop.settings[0].python_control = int(c is None)
        if c is not None:
            parts = flow.ControllerParts(c.robot, c.pattern, c.command, c.work,
                                         c.contact if c.contact is not None else self._no_contact_qp,
                                         c.double_support if c.double_support is not None else self._no_double_support)
        else:
            parts = self._python_parts
        args = (self._plant_data, self._sensor_data, parts, self.guard.record, self.faults.checks, self._loop, n)
        key = tuple(id(part) for part in parts)
        if self._advance_key != key:  # (a new gait's pattern at a touchdown: look the compiled version up again)
            self._advance_key, self._advance = key, _compiled_version(flow.advance, args, self._structures)
        return self._advance(*args)

    _advance_key: tuple | None = None
    _advance = None

    def _control_from_python(self) -> None:
        """The callback point of the compiled step (Event.CONTROL): the controller's compute() at the
        step's start, its torques into the plant's ctrl, its diagnostics into the work record that the
        step logs and watches."""
        ctrl, step = self.ctrl, self._work.step[0]
        if step.condition_every != self._condition_every_sent:  # the fault monitor renewed the interval
            ctrl.set_condition_check(int(step.condition_every))
        self.d.ctrl[:] = ctrl.compute(float(self._loop.state[0].step_time),
                                      self._sensor if self._sensor is not None else self.d)
        dg, wk = ctrl.diagnostics, self._work
        wk.y[:], wk.ydot[:], wk.v[:], wk.drift[:], wk.wrench[:] = dg.y, dg.ydot, dg.v, dg.drift, dg.wrench
        wk.A[6:] = dg.J if dg.J is not None else 0.0
        step.theta, step.theta_dot, step.condition = dg.theta, dg.theta_dot, dg.condition
        step.phase_fraction = ctrl.phase_fraction()
        step.condition_every = self._condition_every_sent = ctrl.check_condition_every

    def _compiled_s_d(self) -> None:
        """The compiled controller's s_d at each row's time into the loop (when the controller is compiled)."""
        compiled = self.ctrl.compiled()
        if compiled is not None:
            self._loop.s_d[:] = self._s_d if compiled.s_d is self.s_d else \
                s_d_table(compiled.s_d, self.times)

    def _jump(self) -> None:
        """The guard that fired in the step just logged: lift-off (double support -> single support,
        the identity reset) or the touchdown: the swap of eq. (2) (the landing leg becomes the
        stance leg), the rigid map's prediction beside MuJoCo's impact, the weld moved."""
        i, d, sup = self.log.n - 1, self.d, self.support
        if self.domain is DOUBLE_SUPPORT:
            self.domain, self.lift_off_time = SINGLE_SUPPORT, d.time
            self._trailing_rows = i  # (the row the guard fired in is single support's)
            self._loop.lift_off[0].active = 0
            self.ctrl.lift_off(d.time)
            self._loop.state[0].control_now = 1  # single support's control now
            self.guard.new_step()
            return
        imp = self.reset(self.log.t[i], self.log.qpos[i], self.log.qvel[i], self.stance, self.guard.surface_time)
        self.impacts.append(imp)
        sup.release(d, self.stance)
        self.stance = new = imp.landing
        sole = d.site_xpos[self.plant.sole[new]]
        self.x_st, self.y_st = float(sole[0]), float(sole[1])
        sup.mark_landing(d, new)
        self.ctrl.set_stance(new, self.x_st, self.y_st, d.time)
        if self._loop.settings[0].ramp_updates > 1:  # the ankles' torques may ramp from these (flow.ramp_torques)
            self._loop.u_switch[:] = d.ctrl
            self._loop.state[0].ramp_step, self._loop.state[0].ramp_alpha = 0, 0.0
        self._loop.state[0].slew_step = 0  # (flow.slew_torques: from slew_after updates after the touchdown)
        if self.scenario.support == "held":  # MuJoCo's contact arrested the foot within the step: hold it now
            imp.qvel_post_mujoco, imp.t_settled = d.qvel.copy(), d.time
            sup.hold(d, new)
        else:
            self._landing = LandingTransient(imp, self.scenario.guard.settle_max)
        self._loop.state[0].control_now = 1  # recompute the control now (event-triggered)
        self.guard.new_step()
        self._new_segment(i + 1)

    def _settle(self, i: int) -> None:
        """Contacts alone: the landing transient's step (row i)."""
        vel = np.zeros(6)  # (mj_objectVelocity reads cvel of mj_step1: the speed at the step's start)
        mujoco.mj_objectVelocity(self.m, self.d, mujoco.mjtObj.mjOBJ_BODY, self.plant.foot[self.stance], vel, 0)
        speed = float(np.linalg.norm(vel[3:]) + 0.5 * self.plant.params.foot_length * np.linalg.norm(vel[:3]))
        if self._landing(self.log.t[i], speed, self.log.qvel[i], self.d.time):
            self.support.hold(self.d, self.stance)  # (contacts alone: the landing pose is noted)
            self._landing = None
            self._loop.state[0].control_now = 1
            self._new_segment(i + 1)

    # ------------------------------------------------------------------ helpers
    def _new_segment(self, row: int) -> None:
        sup, st = self.support, self.stance
        self._work.step[0].stance = STANCE_CODE[st]  # (the step logs a controller in Python's stance)
        self.log.segment(row, st, sup.landing_pos[st], sup.landing_quat[st], self.x_st, self.y_st)

    def push_at(self, t: float) -> np.ndarray:
        """The sum of the pushes active at time t (N, world axes)."""
        f = np.zeros(3)
        for t0, t1, *force in self._loop.pushes.tolist():
            if t0 <= t < t1:
                f += force
        return f
