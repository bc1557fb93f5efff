"""One step for every controller: the compiled step (contourwalk.hybrid.flow.advance) runs the
compiled controller, a subclass's own ``compute()`` / ``command()`` / ``phase_fraction()`` and a
controller class of the user's own (at its callback point, Event.CONTROL), held and on the ground.

Each member of the README's controller table that a controller overrides is honoured: its torques
drive the robot (the log's u are the ones it returned), its v is the one logged, its phase decides
the touchdowns, and the loop calls reset, set_stance and set_condition_check as documented.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from contourwalk.controllers.base import Controller, Diagnostics
from contourwalk.controllers.contouring import ContouringController

import contourwalk as cw
from contourwalk.app.runner import build_simulation
from contourwalk.control import wrench_qp
from contourwalk.hybrid import flow


def paper(duration: float, **changes):
    return cw.load("paper", duration=duration, gait="handmade", **changes)


class Recording:
    """What a controller returned at each compute (t, u, v)."""

    def __init__(self):
        self.t, self.u, self.v = [], [], []

    def add(self, t, u, v=None):
        self.t.append(t)
        self.u.append(np.array(u, dtype=float))
        if v is not None:
            self.v.append(np.array(v, dtype=float))


def rows_at(sim, times):
    """The log's rows whose step began at the given times."""
    idx = np.searchsorted(sim.log.t[:sim.log.n], times)
    assert np.allclose(sim.log.t[idx], times, rtol=0, atol=1e-12)
    return idx


def test_a_subclass_compute_drives_the_robot():
    """compute() overridden: called at every control update, and the log's torques are its own (here
    the paper's plus 2 N·m on the trunk hinge), not the compiled controller's."""
    rec = Recording()

    class Offset(ContouringController):
        def compute(self, t, data):
            u = super().compute(t, data).copy()
            u[0] += 2.0
            rec.add(t, u)
            return u

    sim = build_simulation(paper(0.3), controller=Offset)
    assert sim.ctrl.compiled() is None
    sim.run()
    assert sim.stop_reason == "completed", sim.stop_message
    assert len(rec.t) == sim.log.n  # control every step
    assert np.array_equal(sim.log.u[rows_at(sim, rec.t)], np.array(rec.u))
    ref = build_simulation(paper(0.3)).run()
    assert np.abs(sim.log.u[1:sim.log.n, 0] - ref.log.u[1:ref.log.n, 0]).max() > 1.0  # it changed the run


def test_a_subclass_compute_that_calls_super_gives_the_compiled_run():
    """The callback point is the same step: compute() = super's gives the compiled run's log."""
    class Same(ContouringController):
        def compute(self, t, data):
            return super().compute(t, data)

    scn = paper(0.6)
    a, b = build_simulation(scn, controller=Same).run(), build_simulation(scn).run()
    assert a.ctrl.compiled() is None and b.ctrl.compiled() is not None
    assert a.log.n == b.log.n and len(a.impacts) == len(b.impacts)
    la, lb = a.log.arrays(), b.log.arrays()
    for name in ("qpos", "qvel", "u", "y", "ydot", "v", "ydd", "theta", "wrench_needed", "swing_force", "stance"):
        assert np.allclose(la[name], lb[name], rtol=1e-12, atol=1e-12), name


def test_a_subclass_command_drives_the_robot():
    """command() overridden: the logged v is its command (clipped to ±5), and the torques follow it."""
    rec = Recording()

    class Clipped(ContouringController):
        def command(self, t, y, yd):
            v = np.clip(super().command(t, y, yd), -5.0, 5.0)
            rec.add(t, np.zeros(1), v)
            return v

    sim = build_simulation(paper(0.3), controller=Clipped).run()
    assert sim.stop_reason == "completed", sim.stop_message
    v = sim.log.v[rows_at(sim, rec.t)]
    assert np.array_equal(v, np.array(rec.v)) and np.abs(v).max() <= 5.0
    assert np.abs(build_simulation(paper(0.3)).run().log.v[:sim.log.n]).max() > 5.0  # the paper's law exceeds it


class HoldPose(Controller):
    """A controller of one's own (not a ContouringController): PD on the hinges towards the initial pose."""

    name = "hold"

    def __init__(self, biped, gait, s_d, kp=None, kd=None):
        self.biped, self.rec, self.calls = biped, Recording(), {"reset": 0, "set_stance": 0, "condition": []}
        self.diagnostics = Diagnostics()
        self.q0 = None

    def reset(self, data, stance, x_st, y_st, t):
        self.calls["reset"] += 1
        self.q0 = data.qpos[7:].copy()
        super().reset(data, stance, x_st, y_st, t)

    def set_stance(self, stance, x_st, y_st, t):
        self.calls["set_stance"] += 1
        super().set_stance(stance, x_st, y_st, t)

    def set_condition_check(self, every):
        self.calls["condition"].append(every)
        super().set_condition_check(every)

    def compute(self, t, data):
        u = 300.0 * (self.q0 - data.qpos[7:]) - 20.0 * data.qvel[6:]
        self.diagnostics.y = np.full(11, t)  # logged as the controller's y
        self.rec.add(t, u)
        return u


def test_an_own_controller_drives_the_robot():
    sim = build_simulation(paper(0.2), controller=HoldPose).run()
    c = sim.ctrl
    assert c.calls["reset"] == 1 and c.calls["condition"][0] == sim.scenario.faults.condition_every
    assert len(c.rec.t) == sim.log.n
    rows = rows_at(sim, c.rec.t)
    assert np.array_equal(sim.log.u[rows], np.array(c.rec.u))
    assert np.array_equal(sim.log.y[rows, 0], np.array(c.rec.t))  # its diagnostics are the log's
    assert c.calls["set_stance"] == 1 + len(sim.impacts)  # (Controller.reset calls set_stance once)


def test_an_own_controller_at_a_slower_control_rate_holds_its_torques():
    """controller.control_dt = 5 ms: compute every 5th step (and at touchdowns), zero-order hold between."""
    sim = build_simulation(paper(0.2, controller__control_dt=0.005), controller=HoldPose).run()
    c = sim.ctrl
    assert len(c.rec.t) == pytest.approx(sim.log.n / 5, abs=2 + len(sim.impacts))
    rows = rows_at(sim, c.rec.t)
    for k, r in enumerate(rows):  # the held torques up to the next update
        end = rows[k + 1] if k + 1 < len(rows) else sim.log.n
        assert np.array_equal(sim.log.u[r:end], np.broadcast_to(c.rec.u[k], (end - r, len(c.rec.u[k]))))


def test_phase_fraction_and_set_stance_are_honoured():
    """phase_fraction() overridden to 0: the guard never counts a touch (it needs half the step), so
    the run has no touchdown where the paper's controller has several; set_stance is called at each."""
    class NoPhase(ContouringController):
        def phase_fraction(self):
            return 0.0

    class CountStance(ContouringController):
        stances = 0

        def set_stance(self, stance, x_st, y_st, t):
            type(self).stances += 1
            super().set_stance(stance, x_st, y_st, t)

    scn = cw.load("paper", duration=3.0)  # (the shipped gait: touchdowns at 1.68 s and 2.56 s)
    ref = build_simulation(scn, controller=CountStance).run()
    assert len(ref.impacts) >= 2 and CountStance.stances == len(ref.impacts)
    sim = build_simulation(scn, controller=NoPhase).run()
    assert sim.ctrl.compiled() is None and not sim.impacts


@pytest.mark.parametrize("support", ["held", "contact"])
def test_held_and_ground_runs_go_through_the_one_step(monkeypatch, support):
    """Every row of a held and of a ground (contact QP) run is written by flow.advance: Python steps no
    physics of its own (mj_step, mj_step1/2 and the step's pieces from Python would raise)."""
    def forbidden(*args, **kwargs):
        raise AssertionError("a physics step outside flow.advance")

    rows = {"advanced": 0, "calls": 0}
    advance = flow.advance

    def counting(plant, sensor, controller, guard, faults, loop, n):
        before = int(loop.state[0].rows)
        out = advance(plant, sensor, controller, guard, faults, loop, n)
        rows["advanced"] += int(loop.state[0].rows) - before
        rows["calls"] += 1
        return out

    # (the ground scenario starts standing: double support compiled, lift-off at ≈ 0.77 s, then the
    # compiled contact QP; neither calls the controller from Python)
    scn = cw.load("ground", duration=1.6) if support == "contact" else cw.load("paper", duration=0.4)
    sim = build_simulation(scn)
    assert sim.scenario.support == support
    if support == "contact":
        assert sim.ctrl.wrench_constraint is not None
    for name in ("mj_step", "mj_step1", "mj_step2"):
        monkeypatch.setattr(mujoco, name, forbidden)
    for name in ("step_begin", "step_end", "step_control"):
        monkeypatch.setattr(flow, name, forbidden)
    monkeypatch.setattr(flow, "advance", counting)
    monkeypatch.setattr(type(sim.ctrl), "compute", forbidden)  # (a controller called from Python would raise)
    if support == "contact":
        monkeypatch.setattr(type(sim.ctrl.double_support), "compute", forbidden)
        ds = sim.ctrl.double_support.qp
    sim.run()
    assert sim.stop_reason == "completed", sim.stop_message
    assert rows["advanced"] == sim.log.n == sim.n_steps - 1 and 1 <= rows["calls"] <= 20  # (in chunks, not per step)
    if support == "contact":  # both domains ran compiled: double support's split, then the contact QP
        lift_row = round(sim.lift_off_time / sim.m.opt.timestep) - 1
        assert ds.calls == lift_row + 1  # (a control update per step of double support, the lift-off step's too)
        assert sim.ctrl.compiled() is not None
        assert sim.ctrl.wrench_constraint.compiled.stats[wrench_qp.CALLS] > 0


def test_the_arguments_structure_is_reused_for_the_same_tuples_only():
    """Simulation._steps finds the compiled loop by the arguments' structure; at a gait family's touchdown only
    the new pattern is walked (simulation._structure with the last call's tuples), and a tuple that is not the
    same object is walked again, so a changed member type changes the key."""
    from typing import NamedTuple

    from contourwalk.hybrid.simulation import _structure

    class Inner(NamedTuple):
        a: np.ndarray
        b: np.ndarray

    class Outer(NamedTuple):
        big: Inner
        pattern: Inner
        n: int

    args = Outer(Inner(np.zeros(3), np.zeros((2, 2))), Inner(np.zeros(4), np.zeros(1)), 5)
    known, seen = {}, {}
    first = _structure(args, known, seen)
    assert first == _structure(args) and id(args.big) in seen and id(args.pattern) in seen
    walked = []

    class Spy(dict):
        def get(self, key, default=None):
            hit = super().get(key, default)
            walked.append(hit is None)
            return hit

    again = args._replace(pattern=Inner(np.ones(4), np.ones(1)))  # a new pattern of the same types
    known, seen = Spy(seen), {}
    assert _structure(again, known, seen) == first
    assert walked == [True, False, True]  # the new Outer and pattern walked; big reused without walking it
    assert set(seen) == {id(again), id(again.big), id(again.pattern)}
    changed = again._replace(pattern=Inner(np.ones(4, np.int32), np.ones(1)))  # a member of another dtype
    assert _structure(changed, seen, {}) != first
