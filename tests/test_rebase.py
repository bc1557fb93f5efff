"""The lateral swing row re-based after a wide step's touchdown (issue 16, controller.rebase,
contourwalk.control.rebase.Rebase): the coefficient shift (eq. 9), the gate (the landing moved outward with a sideways
push, or the capture point beyond the old stance sole's pushed edge), and no change without a push or along the line."""

from __future__ import annotations

import numpy as np
import pytest
from push_set import SET_WITH_CAPTURE_STEP

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.config.names import Output
from contourwalk.control.bezier import bezier
from contourwalk.control.rebase import ROW, shapes, shift

SET = dict(SET_WITH_CAPTURE_STEP, controller__edge=True)  # the push sweep's set: with the capture step


def _sim(duration, push=None, **kw):
    over = {"disturbances": {"push": push}} if push else {}
    return build_simulation(load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, **kw, **over))


def _row(a, theta0, theta_end, theta):
    """φ(θ), φ'(θ) of one Bezier row a (eq. 9)."""
    M = a.shape[0] - 1
    val, d1, d2 = np.zeros(1), np.zeros(1), np.zeros(1)
    bezier(a[None], theta0, theta_end, theta, val, d1, d2, np.zeros((3, M + 1)))
    return float(val[0]), float(d1[0])


@pytest.mark.parametrize("theta", [-0.065, -0.06, -0.02])
def test_the_shift_moves_the_row_by_e_at_theta_with_its_slope_and_landing_kept(theta):
    a = np.array([0.11, 0.09, 0.05, 0.0, -0.05, -0.09, -0.11])
    theta0, theta_end = -0.066, 0.067
    d = shift(a, theta0, theta_end, theta, 0.2)
    v0, s0 = _row(a, theta0, theta_end, theta)
    v1, s1 = _row(a + d, theta0, theta_end, theta)
    assert v1 - v0 == pytest.approx(0.2, abs=1e-12) and s1 == pytest.approx(s0, abs=1e-9)
    assert np.all(d[-2:] == 0.0)  # the landing's a_5, a_6 untouched (faded, carry 0)
    assert np.allclose(shapes(6)[1], [0.0, 1.0, 0.75, 0.5, 0.25, 0.0, 0.0])
    d1 = shift(a, theta0, theta_end, theta, 0.2, carry=1.0)  # carried whole: every coefficient by e
    assert np.allclose(d1, 0.2, atol=1e-12)
    dh = shift(a, theta0, theta_end, theta, 0.2, carry=0.5)
    assert np.allclose(dh[-2:], 0.1) and _row(a + dh, theta0, theta_end, theta)[0] - v0 == pytest.approx(0.2)


def test_without_a_push_the_run_is_the_run_without_it():
    """No push: the capture step never moves a landing, the observer feels nothing: the gate stays closed at every
    touchdown and the outputs are not touched, bit for bit."""
    a = _sim(2.5, **SET).run()
    b = _sim(2.5, **SET, controller__rebase=True).run()
    assert a.stop_reason == b.stop_reason == "completed" and len(b.impacts) >= 6
    assert b.ctrl.rebase.fires == [] and len(b.ctrl.rebase.switches) >= 6
    assert not any(s[5] for s in b.ctrl.rebase.switches)
    n = a.log.n
    assert b.log.n == n
    np.testing.assert_array_equal(b.log.qpos[:n], a.log.qpos[:n])
    np.testing.assert_array_equal(b.log.u[:n], a.log.u[:n])


def test_without_the_capture_step_or_after_a_forward_push_it_never_acts():
    """Stepping off: the gate is closed (it needs the lateral capture step).  A forward 15 N·s push at 3.03 s (where an
    |error| gate re-based 7 touchdowns and the run fell at 6.58 s): the observer's force is along the line, no fire."""
    push = {"magnitude": 150.0, "direction_deg": 0.0, "start": 3.03, "duration": 0.1}
    kw = {k: v for k, v in SET.items() if k != "controller__stepping"}
    off = _sim(3.6, push, **kw, controller__rebase=True).run()
    assert off.ctrl.rebase.switches == [] and off.ctrl.rebase.fires == []
    fwd = _sim(3.8, push, **SET, controller__rebase=True).run()
    assert len(fwd.ctrl.rebase.switches) >= 2 and fwd.ctrl.rebase.fires == []
    assert all(s[3] == 0.0 for s in fwd.ctrl.rebase.switches)  # no sideways force felt


def test_after_a_right_push_the_wide_step_re_bases_the_swing_row_where_the_foot_is():
    """Right 15 N·s at 3.24 s (the shipped set + the capture step; without the key it falls at 3.905 s): the right
    foot lands at ~3.8 s moved outward by the capture step with the push; at that touchdown the new (left) swing row's
    error is > 0.2 m, and after the re-base its reference starts where the foot is (|y_h2sw - φ₅| < 1 cm at the next
    updates, the gait's landing coefficients as before); the run does not fall by 4.2 s."""
    push = {"magnitude": 150.0, "direction_deg": 270.0, "start": 3.24, "duration": 0.1}
    sim = _sim(3.85, push, **SET, controller__rebase=True)
    fired = []
    orig = sim.ctrl.rebase.update

    def spy(ctrl, dat, data, t):  # the pattern's landing coefficients before the first fire in the right stance
        before = ctrl.pattern.a[int(ctrl.work.step[0].stance), ROW, -2:].copy()
        done = orig(ctrl, dat, data, t)
        if done:
            fired.append((t, before, ctrl.pattern.a[int(ctrl.work.step[0].stance), ROW, -2:].copy()))
        return done

    sim.ctrl.rebase.update = spy
    sim.run()
    rb = sim.ctrl.rebase
    wide = [f for f in rb.fires if f[1] == 1 and f[6]]  # the right foot's landing, moved outward with the push
    assert wide and 3.7 < wide[0][0] < 3.85 and abs(wide[0][2]) > 0.2 and wide[0][4] > 0.05
    t_fire = wide[0][0]
    b = next(f for f in fired if f[0] == t_fire)
    np.testing.assert_array_equal(b[1], b[2])  # the landing's a_5, a_6 untouched
    n = sim.log.n
    after = (sim.log.t[:n] > t_fire) & (sim.log.t[:n] < t_fire + 0.003)
    assert after.any() and np.abs(sim.log.y[:n][after, Output.Y_H2SW]).max() < 0.01
    cont = _sim(4.2, push, **SET, controller__rebase=True).run()
    assert cont.stop_reason == "completed"


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.rebase.threshold"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__rebase={"threshold": -0.1})
    with pytest.raises(ConfigError, match="controller.rebase.carry"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__rebase={"carry": 1.5})
    with pytest.raises(ConfigError, match="controller.rebase.*disturbance_observer"):  # (it would never act)
        _sim(0.5, controller__rebase=True)
    with pytest.raises(ConfigError, match="controller.rebase.outward"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__rebase={"outward": 0.5})
