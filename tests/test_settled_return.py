"""The return to the line, faster once settled (issue 16, controller.settled_return, contourwalk.control.settled_return):
the contour row's catch-up rate rises from c₀ towards ``rate`` once the hip has followed its return for ``hold``, falls
back at the first update it does not, and near the line is at most √(2 brake |e_y|); with no push it never acts and the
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
from contourwalk.control.settled_return import SettledReturn

Y = Output.Y_H


def _scenario(schedule, duration, push=None, **over):
    """ground_push with the shipped push sweep's set: and the lateral capture step."""
    keys = {**SET_WITH_CAPTURE_STEP, "controller__settled_return": schedule,  # tests/push_set.py
            **({"disturbances": {"push": push}} if push else {}), **over}
    return load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, **keys)


def _schedule(**kw):
    catch_up = np.zeros(N_OUTPUTS)
    catch_up[Y] = 0.1
    lateral = SimpleNamespace(rate=0.1)
    sr = SettledReturn(omega=4.0, **kw)
    sr.bind(SimpleNamespace(kp=np.full(N_OUTPUTS, 841.0), kd=np.full(N_OUTPUTS, 58.0), catch_up=catch_up), lateral)
    return sr, catch_up, lateral


def _outputs(e: float, edot: float):
    y, yd = np.zeros(N_OUTPUTS), np.zeros(N_OUTPUTS)
    y[Y], yd[Y] = e, edot
    return y, yd


def test_the_rate_rises_after_hold_slews_and_falls_back():
    """e_y = 0.2 m returning at ė = −0.1 m/s (= ė*, the catch-up's rate target): settled; after hold (0.3 s) the rate
    rises at slew (0.5 m/s²) to rate (0.25 m/s) and is written into the command and the lateral capture step's ė*.
    A hip that runs from its rate target by more than ``capture`` of capture point, a force the observer feels, or
    the contact QP giving way on the contour row close it: the rate falls back at slew, not at once."""
    sr, catch_up, lateral = _schedule(rate=0.25, capture=0.02, hold=0.3, slew=0.5, brake=0.3)
    none = np.zeros(3)
    dt = 0.001
    t = 0.0
    for _ in range(300):  # 0.3 s settled: the rate not yet raised, nothing written
        assert sr.update(t, *_outputs(0.2, -0.1), none) == 0.1 and catch_up[Y] == 0.1
        t += dt
    for k in range(1, 101):  # rising at 0.5 m/s² (ė following its target −c)
        c = sr.update(t, *_outputs(0.2, -float(catch_up[Y])), none)
        assert c == pytest.approx(0.1 + 0.5 * dt * k) and catch_up[Y] == c and lateral.rate == c
        t += dt
    for _ in range(400):
        c = sr.update(t, *_outputs(0.2, -float(catch_up[Y])), none)
        t += dt
    assert c == pytest.approx(0.25) and sr.peak == pytest.approx(0.25)
    # the hip 0.1 m/s off its rate target at ω = 4: 2.5 cm of capture point, beyond capture: falling at slew
    c1 = sr.update(t, *_outputs(0.2, -0.15), none)
    assert c1 == pytest.approx(0.25 - 0.5 * dt)
    for y, force, gw in ((_outputs(0.2, -c1), np.array([0.0, 30.0, 0.0]), 0.0), (_outputs(0.2, -c1), none, 2.0)):
        t += dt
        assert sr.update(t, *y, force, gw) < c1  # a push felt, the QP giving way: falling too
        c1 = float(catch_up[Y])
    for _ in range(400):  # back at c₀ (not below)
        t += dt
        c = sr.update(t, *_outputs(0.2, -0.3), none)
    assert c == 0.1 and catch_up[Y] == 0.1


def test_near_the_line_the_rate_brakes():
    """At the raised rate, |e_y| = 50 mm gives √(2 · 0.3 · 0.05) = 0.173 m/s, 10 mm c₀ (not below)."""
    sr, catch_up, _ = _schedule(rate=0.3, hold=0.0, slew=100.0, brake=0.3)
    none = np.zeros(3)
    assert sr.update(0.0, *_outputs(0.2, -0.1), none) == 0.1  # (the first update: no time to slew in)
    assert sr.update(0.01, *_outputs(0.2, -0.1), none) == pytest.approx(0.3)
    assert sr.update(0.02, *_outputs(0.05, -0.3), none) == pytest.approx(np.sqrt(0.03))
    assert sr.update(0.03, *_outputs(-0.05, 0.17), none) == pytest.approx(np.sqrt(0.03))  # (either side)
    assert sr.update(0.04, *_outputs(0.01, -0.17), none) == 0.1  # within engage: closing, and c₀ near the line
    assert catch_up[Y] == 0.1


def test_it_never_acts_near_the_line():
    """|e_y| within engage (2 cm; the gait's |y_h − σ| < 1 mm): never settled, nothing written, whatever the rates."""
    sr, catch_up, lateral = _schedule(hold=0.0)
    for k in range(1000):
        assert sr.update(0.001 * k, *_outputs(0.0199 * np.sin(0.01 * k), 0.0), np.zeros(3)) == 0.1
    assert catch_up[Y] == 0.1 and lateral.rate == 0.1 and sr.updates == 0 and sr.opened is None


def test_without_a_push_the_run_is_the_run_without_it():
    """Unpushed ground_push, 1.2 s (4 touchdowns): with the key on, the log equals the log without it, bit for bit,
    and the rate never left c₀."""
    logs = []
    for schedule in (False, True):
        sim = build_simulation(_scenario(schedule, 1.2)).run()
        assert sim.stop_reason == "completed" and len(sim.impacts) >= 4
        logs.append(sim.log)
    assert sim.ctrl.settled_return.updates == 0 and sim.ctrl.terms.catch_up[Y] == 0.1
    n = logs[0].n
    assert logs[1].n == n
    for name in ("qpos", "qvel", "y", "v"):
        np.testing.assert_array_equal(getattr(logs[0], name)[:n], getattr(logs[1], name)[:n])


def test_it_needs_the_contour_rate():
    with pytest.raises(ConfigError, match="controller.settled_return.*catch_up.contour"):
        build_simulation(_scenario(True, 0.1, controller__catch_up={"position": 0.1}))
    with pytest.raises(ConfigError, match="controller.settled_return.*exceed"):
        build_simulation(_scenario({"rate": 0.1}, 0.1))
    with pytest.raises(ConfigError, match="settled_return"):
        _scenario({"rate": 0.0}, 0.1)
