"""A step for the hip's speed (issue 16, controller.speed_gait, ContouringController.set_stance): after a touchdown
with the hip faster than ṡ_d by more than ``threshold``, the step is the gait family's member for the hip's speed
(longer, its patterns spread over a longer step), from its θ0; with no push it changes nothing."""

from __future__ import annotations

import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError

FORWARD_15 = {"magnitude": 150.0, "direction_deg": 0.0, "start": 3.12, "duration": 0.1}  # 15 N·s forward
SHIPPED = {"controller__disturbance_observer": True, "controller__touchdown_ramp": True, "controller__recovery": True,
           "controller__feet_apart": True, "controller__ankle_slew": True,
           "controller__catch_up": {"position": 0.1, "contour": 0.1, "ahead": 0.05},
           "controller__stepping": {"lateral": True}}  # sweep_ground_push.yaml's set: and its capture-step half


def _sim(duration, push=None, **kw):
    over = {"disturbances": {"push": push}} if push else {}
    return build_simulation(load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, **kw, **over))


def _spy(sim):
    """(t, hip speed, the new step's length, θ0 and the phase θ just after) at each stance switch."""
    ctrl, seen = sim.ctrl, []
    real = ctrl.set_stance

    def spy(stance, x_st, y_st, t):
        v = float(ctrl.work.step[0].theta_dot)
        x_h = float(ctrl.work.step[0].theta + ctrl.work.step[0].x_st)
        real(stance, x_st, y_st, t)
        seen.append((t, v, ctrl.gait.step_length, ctrl.gait.theta0, x_h - ctrl.work.step[0].x_st))

    ctrl.set_stance = spy
    return seen


def test_without_a_push_it_changes_nothing():
    """No push: the hip stays within 0.1 m/s of ṡ_d at every touchdown and the run is the run without the key,
    bit for bit (the compiled loop: the key is read at the stance switches, in Python)."""
    a = _sim(2.0).run()
    b = _sim(2.0, controller__speed_gait=True)
    assert b.ctrl.speed_gait == 0.1
    b.run()
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    n = a.log.n
    np.testing.assert_array_equal(b.log.qpos[:n], a.log.qpos[:n])


def test_a_fast_hip_takes_its_speeds_member_and_the_push_is_recovered():
    """15 N·s forward at 3.12 s with the capture step: the first touchdown after the push (3.2 s) comes with the
    hip at ~0.9 m/s; without the key that step is the 0.45 m/s blend (0.133 m) and the run falls at ~3.35 s; with
    it the step is the family's 0.6 m/s member (0.175 m, its phase from its θ0), and 4 s after the push both
    errors are within 2 mm with the soles apart."""
    plain = _sim(3.6, FORWARD_15, **SHIPPED)
    seen0 = _spy(plain)
    plain.run()
    assert plain.stop_reason != "completed" and plain.d.time < 3.5
    t0, v0, length0, _, _ = next(s for s in seen0 if s[0] > 3.15)
    assert v0 > 0.8 and length0 == pytest.approx(0.133, abs=0.003)

    sim = _sim(7.45, FORWARD_15, **SHIPPED, controller__speed_gait=True)
    seen = _spy(sim)
    sim.run()
    assert sim.stop_reason == "completed"
    fast = [s for s in seen if s[1] - 0.45 > 0.1]
    assert fast and fast[0][0] == pytest.approx(t0, abs=0.005)
    member = sim.ctrl.family.members[-1]  # the 0.6 m/s member: the family holds its end members beyond
    for t, v, length, theta0, theta in fast:
        assert length == pytest.approx(member.step_length, abs=1e-12) and theta == pytest.approx(theta0, abs=1e-12)
    slow = [s for s in seen if s[1] - 0.45 <= 0.1 and s[0] > fast[-1][0]]
    assert slow and all(s[2] < 0.14 for s in slow)  # the gait's own steps again once the hip has slowed
    from contourwalk.analysis.footprints import feet_gap

    n, t = sim.log.n, sim.log.t[:sim.log.n]
    late = t >= FORWARD_15["start"] + 4.0
    assert np.max(np.abs(sim.log.y[:n][late, :2])) <= 2e-3
    assert feet_gap(sim.plant, {"q": sim.log.qpos[:n], "time": t})["feet_gap_min"] > 0.0


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.speed_gait.threshold"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__speed_gait={"threshold": 0.0})
    with pytest.raises(ConfigError, match="controller.speed_gait.*gait family"):
        _sim(1.0, gait="ground_0.40", controller__speed_gait=True)


def test_the_shipped_push_sweep_runs_with_it():
    """scenarios/sweep_ground_push.yaml turns it on for both halves (stepping off and the capture step)."""
    from contourwalk.app.sweep import load_sweep

    sweep = load_sweep("sweep_ground_push")
    assert sweep.file.set["controller.speed_gait"] is True
    assert sweep.file.success.feet_gap == 0.0
