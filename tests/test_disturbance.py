"""The disturbance observer (issue 16, contourwalk.control.disturbance): the external generalized force
estimated from the measured state, the torques and the feet's contact wrenches, put into the stance solve
(eq. 12) and the contact QP; switched by controller.disturbance_observer."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError

PUSH = {"force": [120.0, 0.0, 0.0], "start": 0.3, "duration": 0.1}  # N, s: 12 N·s forward, mid-step


def _sim(observer, push=None, duration=0.6, **over):
    if push:
        over["disturbances"] = {"push": push}
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration,
                        controller__disturbance_observer=observer, **over)
    return build_simulation(scn)


def test_the_estimate_is_the_applied_push():
    """A 120 N push on the trunk: the estimate's base force rows converge to it within a few filter time
    constants (to 1 mN: the residual is exact for MuJoCo's step), its hinge rows to J_trunkᵀ F, the
    feet's measured wrenches give MuJoCo's own constraint force, and before the push the controller is
    given exactly zero (the deadband)."""
    sim = _sim({"time_constant": 0.002, "deadband": 5.0}, PUSH)
    obs = sim._loop.observer
    m = sim.m
    trunk = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk")
    seen = {"before": 0, "during": 0}

    def probe(s, i):
        t = s.times[i]
        np.testing.assert_allclose(obs.contact, s.d.qfrc_constraint, atol=1e-6 * max(1.0, np.abs(obs.contact).max()))
        if t < PUSH["start"]:
            assert not np.any(obs.used) and np.abs(obs.estimate[:3]).max() < 1e-6
            seen["before"] += 1
        elif PUSH["start"] + 0.04 <= t < PUSH["start"] + PUSH["duration"]:  # (20 time constants on)
            np.testing.assert_allclose(obs.estimate[:3], PUSH["force"], atol=1e-3)
            # J_trunkᵀ F at the step's state (the probe's data is one step on: O(dt) apart)
            d = mujoco.MjData(m)
            d.qpos[:], d.qvel[:] = s.log.qpos[i], s.log.qvel[i]
            mujoco.mj_forward(m, d)
            expected = np.zeros(m.nv)
            mujoco.mj_applyFT(m, d, np.array(PUSH["force"]), np.zeros(3), d.xipos[trunk], trunk, expected)
            # (the filter's lag on a J that moves: ~ q̇ T, a fraction of a per cent)
            np.testing.assert_allclose(obs.estimate, expected, atol=1e-2 * np.abs(expected).max())
            np.testing.assert_allclose(obs.used, obs.estimate * (1 - 5.0 / np.linalg.norm(obs.estimate[:3])), atol=1e-9)
            np.testing.assert_array_equal(sim.ctrl.work.disturbance, obs.used)  # what eq. 12 subtracts
            seen["during"] += 1

    sim.run(probe=probe)
    assert sim.stop_reason == "completed" and seen["before"] > 200 and seen["during"] > 50
    pushed = sum(bool(np.any(sim.push_at(t))) for t in sim.times[:sim.log.n])  # steps the push acted
    impulse = np.array(PUSH["force"]) * pushed * m.opt.timestep  # N·s (the estimate's filter keeps the integral)
    np.testing.assert_allclose(sim.observer.totals[1:], impulse, atol=1e-3)
    assert abs(sim.observer.totals[0] - 120.0) < 1e-3 and pushed in (99, 100, 101)


def test_without_a_push_the_observer_changes_nothing():
    """No push: the estimate stays below the deadband (it is the residual's rounding), the controller is
    given zero, and the ground run equals the run without the observer."""
    a, b = _sim(False, duration=1.5).run(), _sim(True, duration=1.5).run()
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 4
    assert np.abs(b._loop.observer.estimate[:3]).max() < 1e-3 and not np.any(b.ctrl.work.disturbance)
    n = a.log.n
    np.testing.assert_allclose(b.log.qpos[:n], a.log.qpos[:n], rtol=0, atol=1e-6)
    assert not np.any(a._loop.observer.enabled)  # (off: the loop's observer is a disabled one)


def test_the_standing_start_run_is_unchanged_by_the_observer():
    """The ground scenario (a standing start in double support, then walking): the same run with the
    observer on, to 1e-6."""
    scn = [load_scenario(SCENARIO_DIR / "ground.yaml", duration=1.2, controller__disturbance_observer=o)
           for o in (False, True)]
    a, b = (build_simulation(s).run() for s in scn)
    assert a.stop_reason == b.stop_reason == "completed"
    n = a.log.n
    np.testing.assert_allclose(b.log.qpos[:n], a.log.qpos[:n], rtol=0, atol=1e-6)


def test_the_observer_recovers_a_push_that_falls_without_it():
    """10 N·s forward at 3.06 s (mid-step): without the observer the robot falls at the next touchdown;
    with it (the push in eq. 12 and the contact QP's wrench model) it walks on."""
    push = {"magnitude": 100.0, "direction_deg": 0.0, "start": 3.06, "duration": 0.1}
    plain = _sim(False, push, duration=4.0).run()
    assert plain.stop_reason != "completed" and plain.d.time < 3.5
    sim = _sim(True, push, duration=4.0).run()
    assert sim.stop_reason == "completed"


def test_the_key_is_checked():
    with pytest.raises(ConfigError, match="controller.disturbance_observer.time_constant"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__disturbance_observer={"time_constant": -1})
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__disturbance_observer=True)
    assert scn.file.controller.observer().model_dump() == {"time_constant": 0.002, "deadband": 5.0}
    assert load_scenario(SCENARIO_DIR / "ground_push.yaml").file.controller.observer() is None
    sim = build_simulation(load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=0.1,
                                         controller__disturbance_observer={"deadband": 2.0}))
    assert sim._loop.observer.settings.tolist() == [0.002, 2.0, 0.001]  # T (s), deadband (N), dt (s)


def test_a_controller_in_python_gets_the_estimate_too():
    """With stepping the controller runs in Python (the loop's callback point): the observer, in the compiled
    step, writes into that controller's own work record, which its stance solve reads, and the torques hold
    the outputs against the push: 12 N·s forward drives the trunk row q9 to 14.7 mrad without the observer
    and 1.6 mrad with it (the compiled controller: 14.5 and 1.6)."""
    peaks = {}
    for observer in (False, True):
        sim = _sim(observer, PUSH, duration=0.5, controller__stepping=True)
        seen = []

        def probe(s, i, observer=observer, seen=seen):
            if PUSH["start"] + 0.02 <= s.times[i] < PUSH["start"] + PUSH["duration"]:
                assert s.ctrl.work.disturbance is s.observer.used or not observer
                seen.append(s.observer.used[0])

        sim.run(probe=probe)
        assert sim.ctrl.compiled() is None and sim.stop_reason == "completed"
        n, t = sim.log.n, sim.log.t[:sim.log.n]
        during = (t >= PUSH["start"]) & (t < PUSH["start"] + PUSH["duration"])
        peaks[observer] = np.abs(sim.log.y[:n][during, 2]).max()
        assert len(seen) > 50 and (min(seen) > 100.0 if observer else max(seen) == 0.0)  # N: 120 less the deadband
    assert peaks[False] > 10e-3 and peaks[True] < 3e-3, peaks  # rad


def test_the_push_boundary_counts_runs_with_and_without_the_observer_apart(tmp_path):
    """A sweep that varies controller.disturbance_observer: the boundary per direction for each setting (runs
    with and without the observer are not counted together), and a panel for each."""
    from contourwalk.analysis.push_boundary import boundary, figures, table

    rows = []
    for observer, ok in (("False", (True, False)), ("True", (True, True))):
        for mag in (20, 40):
            for start, s in zip((3.0, 3.1), (True, ok[mag == 40])):
                rows.append({"controller.stepping": "False", "controller.disturbance_observer": observer,
                             "disturbances.push.direction_deg": "0", "disturbances.push.start": str(start),
                             "disturbances.push.magnitude": str(mag), "success": str(s)})
    assert boundary(rows) == {("False, observer false", 0.0): 2.0, ("False, observer true", 0.0): 4.0}  # N·s
    assert table(rows)[0] == "| push direction | stepping false, observer false | stepping false, observer true |"
    assert [p.name for p in figures(rows, tmp_path)] == ["success_0.png"]
