"""The hip's roll and height after a sideways push (issue 16, controller.hip_strategy, contourwalk.control.hip_strategy):
while the hip moves sideways faster than the contour row's catch-up asks (|ė_y − ė*|/ω beyond ``trigger``) and
``hold`` after, the contact QP's weights of θ_rh and z_h are lowered, then go back over ``ramp``; with no push the
run is the run without it."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from push_set import SET_WITH_CAPTURE_STEP

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.config.names import N_OUTPUTS, Output
from contourwalk.control.hip_strategy import HipStrategy

LEFT_15 = {"magnitude": 150.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.1}  # 15 N·s towards the stance foot


def _scenario(strategy, duration, push=None, **over):
    """ground_push with the shipped push sweep's set: and the lateral capture step."""
    keys = {**SET_WITH_CAPTURE_STEP, "controller__hip_strategy": strategy,  # tests/push_set.py
            **({"disturbances": {"push": push}} if push else {}), **over}
    return load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, **keys)


def _strategy(**kw):
    kp, kd = np.full(N_OUTPUTS, 841.0), np.full(N_OUTPUTS, 58.0)
    catch_up = np.zeros(N_OUTPUTS + 1)
    catch_up[Output.Y_H] = 0.1
    W = np.array([1.0, 1.0, 30.0, 30.0, 30.0, 100.0, 100.0, 100.0, 30.0, 100.0, 100.0])
    hs = HipStrategy(omega=4.0, **kw)
    hs.bind(SimpleNamespace(kp=kp, kd=kd, catch_up=catch_up), W)
    return hs, W


def test_the_weights_are_lowered_beyond_the_trigger_held_and_ramped_back():
    """ė_y − ė* of 0.1 m/s at ω = 4: 2.5 cm of capture point, below the 3 cm trigger; 0.2 m/s (5 cm) beyond it.
    The hip off the line by 0.2 m returning at the catch-up rate (ė* = −0.1 m/s) is not a push; nor is a hip running
    sideways after a push along the line (the observer's force along x)."""
    fw, W = _strategy(roll=0.3, height=3.0, trigger=0.03, hold=1.0, ramp=0.5)
    R, Z = Output.THETA_RH, Output.Z_H
    y, yd = np.zeros(N_OUTPUTS), np.zeros(N_OUTPUTS)
    none, along, across = np.zeros(3), np.array([120.0, 30.0, 0.0]), np.array([10.0, 140.0, 0.0])
    yd[Output.Y_H] = 0.2
    assert not fw.update(0.0, y, yd, none) and (W[R], W[Z]) == (30.0, 30.0)  # no push felt
    assert not fw.update(0.01, y, yd, along) and (W[R], W[Z]) == (30.0, 30.0)  # a push along the line
    yd[Output.Y_H] = 0.1
    assert not fw.update(0.02, y, yd, across) and (W[R], W[Z]) == (30.0, 30.0)  # below the trigger
    y[Output.Y_H], yd[Output.Y_H] = 0.2, -0.1  # on the catch-up's rate: nothing
    assert not fw.update(0.1, y, yd, across) and (W[R], W[Z]) == (30.0, 30.0)
    y[Output.Y_H], yd[Output.Y_H] = 0.0, 0.2
    assert fw.update(1.0, y, yd, none) and (W[R], W[Z]) == (0.3, 3.0) and fw.onsets == 1  # (1 s after it)
    yd[Output.Y_H] = 0.0
    assert fw.update(1.9, y, yd, none) and (W[R], W[Z]) == (0.3, 3.0)  # held
    assert not fw.update(2.25, y, yd, none)
    assert (W[R], W[Z]) == (pytest.approx(0.3 * 100.0 ** 0.5), pytest.approx(3.0 * 10.0 ** 0.5))  # half-way back
    assert not fw.update(2.5, y, yd, none) and (W[R], W[Z]) == (30.0, 30.0)
    assert fw.updates == 2 and fw.onsets == 1
    assert np.all(W[[0, 1, 2, 4, 5, 6, 7, 9, 10]] == [1.0, 1.0, 30.0, 30.0, 100.0, 100.0, 100.0, 100.0, 100.0])
    yd[Output.Y_H] = 0.2
    assert not fw.update(5.0, y, yd, none)  # the sideways push's hold is over


def test_without_a_push_the_run_is_the_run_without_it():
    """Unpushed ground_push, 1.2 s (4 touchdowns): with the key on, the log equals the log without it, bit for bit,
    and the weight was never lowered."""
    logs = []
    for strategy in (False, True):
        sim = build_simulation(_scenario(strategy, 1.2)).run()
        assert sim.stop_reason == "completed" and len(sim.impacts) >= 4
        logs.append(sim.log)
    W = sim.ctrl.wrench_constraint.W
    assert sim.ctrl.hip_strategy.updates == 0 and (W[Output.THETA_RH], W[Output.Z_H]) == (30.0, 30.0)
    n = logs[0].n
    assert logs[1].n == n
    for name in ("qpos", "qvel", "y", "v"):
        np.testing.assert_array_equal(getattr(logs[0], name)[:n], getattr(logs[1], name)[:n])


def test_a_push_towards_the_stance_foot_is_recovered():
    """15 N·s to the left at 3.0 s, the left foot standing, the lateral capture step: without it the right stance
    foot rolls on its inner edge, the hip side-steps away and the run diverges (at 5.09 s); with it (the defaults:
    θ_rh's and z_h's weights 1) the QP gives way on them from the push on (one onset) and the run recovers: both
    errors within 2 mm 4.0-4.45 s after the push, the soles apart."""
    plain = build_simulation(_scenario(False, 5.2, LEFT_15)).run()
    assert plain.stop_reason == "diverged" and plain.d.time < 5.15
    sim = build_simulation(_scenario(True, 7.45, LEFT_15)).run()
    assert sim.stop_reason == "completed"
    hs = sim.ctrl.hip_strategy
    assert (hs.roll, hs.height) == (1.0, 1.0) and hs.onsets == 1 and hs.updates > 1000
    log, n = sim.log, sim.log.n
    late = log.t[:n] >= 7.25
    assert np.max(np.abs(log.y[:n][late, Output.Y_H])) < 0.002
    assert np.max(np.abs(log.y[:n][late, Output.X_H])) < 0.002


def test_it_needs_the_contact_qp_and_the_observer():
    with pytest.raises(ConfigError, match="controller.hip_strategy"):
        build_simulation(_scenario(True, 0.1, controller__wrench_constraint=False))
    with pytest.raises(ConfigError, match="controller.hip_strategy.*disturbance_observer"):
        build_simulation(_scenario(True, 0.1, controller__disturbance_observer=False, controller__ankle_slew=False))
    with pytest.raises(ConfigError, match="hip_strategy"):
        _scenario({"roll": 0.0}, 0.1)
