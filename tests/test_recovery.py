"""The recovery step (issue 16, controller.recovery, contourwalk.control.recovery): after a large push along the
line the swing foot runs on a trajectory of time to a landing from the capture point, not on the phase."""

from __future__ import annotations

import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.config.names import Output
from contourwalk.control.recovery import evaluate, quintic, smoothstep

BACKWARD_20 = {"magnitude": 200.0, "direction_deg": 180.0, "start": 3.24, "duration": 0.1}  # 20 N·s backward
SHIPPED = {"controller__disturbance_observer": True, "controller__catch_up": {"position": 0.1, "contour": 0.1},
           "controller__touchdown_ramp": True}  # scenarios/sweep_ground_push.yaml's set: (recovery aside)


def _run(recovery, push, duration):
    over = {"disturbances": {"push": push}} if push else {}
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, controller__recovery=recovery,
                        **SHIPPED, **over)
    return build_simulation(scn).run()


def test_the_quintic_meets_both_ends_and_the_smoothstep_is_c2():
    c = quintic(0.1, -0.4, 2.0, 0.35, 0.0, -1.0, 0.23)
    np.testing.assert_allclose(evaluate(c, 0.0), (0.1, -0.4, 2.0), atol=1e-12)
    np.testing.assert_allclose(evaluate(c, 0.23), (0.35, 0.0, -1.0), atol=1e-9)
    # planned again from a point on itself to the same end: the same polynomial (a target that does not move)
    p, v, a = evaluate(c, 0.1)
    np.testing.assert_allclose(evaluate(quintic(p, v, a, 0.35, 0.0, -1.0, 0.13), 0.05), evaluate(c, 0.15), atol=1e-9)
    assert smoothstep(0.0) == (0.0, 0.0, 0.0) and smoothstep(1.0) == (1.0, 0.0, 0.0)
    b, db, ddb = smoothstep(0.5)
    assert b == pytest.approx(0.5) and db == pytest.approx(1.875) and ddb == pytest.approx(0.0)
    h = 1e-6  # the derivatives are those of the value
    assert (smoothstep(0.3 + h)[0] - smoothstep(0.3 - h)[0]) / (2 * h) == pytest.approx(smoothstep(0.3)[1], rel=1e-6)
    assert (smoothstep(0.3 + h)[1] - smoothstep(0.3 - h)[1]) / (2 * h) == pytest.approx(smoothstep(0.3)[2], rel=1e-6)


def test_without_a_push_it_changes_nothing():
    """No push: the capture point's error stays far inside the threshold, no recovery swing starts, and the run
    equals the run without it (the compiled law, called from Python) to rounding."""
    a, b = _run(False, None, 2.0), _run(True, None, 2.0)
    rc = b.ctrl.recovery
    assert rc.steps == 0 and rc.fades == 0 and not rc.log
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    n = a.log.n
    np.testing.assert_allclose(b.log.qpos[:n], a.log.qpos[:n], rtol=0, atol=1e-9)


def test_a_backward_push_whose_swing_foot_hung_is_recovered_by_stepping_back():
    """20 N·s backward at 3.24 s (the shipped sweep's settings): the hip stalls over the heel, θ stops, and the
    phase-driven swing foot hangs; the run falls at 4.37 s.  With the recovery step the foot lands behind the
    hip on the clock, the next steps run on it while the hip is slow, and 4 s after the push the contour and
    position errors are within 2 mm."""
    plain = _run(False, BACKWARD_20, 4.6)
    assert plain.stop_reason != "completed"
    sim = _run(True, BACKWARD_20, 7.45)
    assert sim.stop_reason == "completed"
    rc = sim.ctrl.recovery
    assert rc.steps >= 2 and rc.fades >= 1
    first = rc.log[0]
    assert first[3] == "push" and BACKWARD_20["start"] < first[0] < BACKWARD_20["start"] + 0.1
    t, n = sim.log.t[:sim.log.n], sim.log.n
    # the first recovery swing landed behind the hip: a step back (the gait's lands 6.5 cm ahead of it)
    i = int(np.searchsorted(t, first[1])) - 2
    assert first[4][0] < sim.log.qpos[i, 0]
    late = t >= BACKWARD_20["start"] + 4.0
    assert np.max(np.abs(sim.log.y[:n][late, :2])) <= 2e-3
    # after each recovery landing the phase starts again at θ0 (as after the gait's own landings)
    theta = sim.log.arrays()["theta"][:n]
    theta0 = sim.ctrl.gait.theta0
    for t_land in [imp.t for imp in sim.impacts if any(abs(imp.t - e[1]) < 0.05 for e in rc.log)]:
        j = int(np.searchsorted(t, t_land)) + 2
        assert abs(theta[j] - theta0) < 0.01, (t_land, theta[j], theta0)
    assert np.all(np.isfinite(sim.log.y[:n, Output.Z_SW]))


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.recovery.threshold"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__recovery={"threshold": -0.1})
    with pytest.raises(ConfigError, match="controller.recovery"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__recovery={"deadband": 0.1})
