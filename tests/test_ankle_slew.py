"""The stance ankles' slew limit (issue 16, controller.ankle_slew, contourwalk.hybrid.flow.slew_torques): from a
push's onset (the disturbance observer's estimate beyond its deadband) until ``hold`` after it, in single support
from ``after`` a touchdown on and while the swing foot carries no load, each stance ankle torque moves by at most
``rate`` dt per control update; with no push the run is the run without it."""

from __future__ import annotations

import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError

LEFT_15 = {"magnitude": 150.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.1}  # 15 N·s to the left
STANCE_ANKLES = {0: [4, 5], 1: [9, 10]}  # ankle_pitch, ankle_roll of the left (0) and right (1) stance foot


def _scenario(slew, duration, push=None, **over):
    extra = {"disturbances": {"push": push}} if push else {}
    return load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, controller__disturbance_observer=True,
                         controller__catch_up={"position": 0.1, "contour": 0.1}, controller__touchdown_ramp=True,
                         controller__ankle_slew=slew, **extra, **over)


def _record(scn):
    """Run with a probe: per row the plant's torques and the controller's own."""
    sim = build_simulation(scn)
    rows = {}

    def probe(s, row):
        rows[row] = (s.d.ctrl.copy(), s.ctrl.work.u.copy())

    sim.run(probe=probe)
    return sim, rows


@pytest.mark.parametrize("stepping", [False, {"lateral": True}])  # the compiled controller, and one in Python
def test_without_a_push_the_run_is_the_run_without_it(stepping):
    """Unpushed ground_push, 1.2 s (4 touchdowns, whose last updates before the guard step the ankles by 10-19
    N·m): with the limit on, the log equals the log without it, bit for bit."""
    logs = []
    for slew in (False, True):
        sim = build_simulation(_scenario(slew, 1.2, controller__stepping=stepping)).run()
        assert sim.stop_reason == "completed" and len(sim.impacts) >= 4
        logs.append(sim.log)
    n = logs[0].n
    assert logs[1].n == n
    for name in ("qpos", "qvel", "y", "v"):
        np.testing.assert_array_equal(getattr(logs[0], name)[:n], getattr(logs[1], name)[:n])


def test_a_push_towards_the_stance_foot_no_longer_tips_it_at_the_onset():
    """15 N·s to the left at 3.0 s, the left foot standing (the shipped sweep's settings, stepping off): the
    push's onset asks the stance ankle's roll torque to step by ~37 N·m in one update and the foot rocks onto
    its edge; without the limit the run diverges within 25 ms of the onset.  With it the stance ankles move by
    at most 5 N·m per update from the onset on (the controller asked for more: the limit acted), the stance
    foot's rotation stays below 20 mrad through the push, and the run walks on to the end, both errors within
    2 mm 4 s after the push."""
    plain = build_simulation(_scenario(False, 3.3, LEFT_15)).run()
    assert plain.stop_reason == "diverged" and plain.d.time < 3.025
    sim, rows = _record(_scenario(True, 7.45, LEFT_15))
    assert sim.stop_reason == "completed"
    settings = sim._loop.settings[0]
    assert (settings.slew, settings.slew_after, settings.slew_hold) == (5.0, 10, 2.0)
    log, n = sim.log, sim.log.n
    t = log.t[:n]
    guard_rows = [int(np.searchsorted(t, imp.t - 1e-9)) for imp in sim.impacts]
    acted = 0
    for row in range(int(np.searchsorted(t, 3.0)) + 1, int(np.searchsorted(t, 3.1))):
        if any(0 <= row - g <= 10 for g in guard_rows) or log.swing_force[row - 1] > 0.0:
            continue  # (a touchdown's own switch, not limited)
        js = STANCE_ANKLES[int(log.stance[row])]
        ctrl, u = rows[row]
        assert np.all(np.abs(ctrl[js] - rows[row - 1][0][js]) <= 5.0 + 1e-9)
        acted += bool(np.any(np.abs(u[js] - rows[row - 1][0][js]) > 5.0 + 1e-9))
    assert acted >= 3
    push = (t >= 3.0) & (t <= 3.1)
    assert np.nanmax(log.rotation[:n][push]) < 0.02
    late = t >= LEFT_15["start"] + 4.0
    assert np.max(np.abs(log.y[:n][late, :2])) <= 2e-3


def test_off_by_default_and_its_settings():
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml")
    assert scn.file.controller.slew() is None
    assert build_simulation(scn, duration=0.01)._loop.settings[0].slew == 0.0
    on = _scenario({"rate": 2000.0, "after": 0.005, "hold": 0.5}, 0.01)
    law = on.file.controller.slew()
    assert (law.rate, law.after, law.hold) == (2000.0, 0.005, 0.5)
    settings = build_simulation(on)._loop.settings[0]
    assert (settings.slew, settings.slew_after, settings.slew_hold) == (2.0, 5, 0.5)


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.ankle_slew.rate"):
        _scenario({"rate": 0.0}, 0.1)
    with pytest.raises(ConfigError, match="controller.ankle_slew.hold"):
        _scenario({"hold": -1.0}, 0.1)
    with pytest.raises(ConfigError, match="controller.ankle_slew"):
        _scenario({"speed": 5.0}, 0.1)
    with pytest.raises(ConfigError, match="controller.ankle_slew.*disturbance_observer"):  # (it would never act)
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__ankle_slew=True)


def test_the_shipped_push_sweep_runs_with_it():
    """scenarios/sweep_ground_push.yaml turns the limit on for both halves (stepping off and the capture step)."""
    from contourwalk.app.sweep import load_sweep

    sweep = load_sweep("sweep_ground_push")
    assert sweep.file.set["controller.ankle_slew"] is True
    assert sweep.file.success.feet_gap == 0.0
