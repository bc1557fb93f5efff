"""The lateral capture step (issue 16, controller.stepping.lateral, contourwalk.control.stepping.LateralCapture):
sideways the landing moves by gain (ė_y − ė*)/ω less a deadband once the contact QP gives way on the contour row,
rate-limited, inward at most ``inward``; with no push it changes nothing."""

from __future__ import annotations

import numpy as np
import pytest
from lateral_law import OMEGA, law, rows

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.control.stepping import X_H2SW, Y_H2SW


def test_it_acts_only_where_the_qp_gives_way_and_moves_at_a_bounded_speed():
    """ė_y = -0.3 m/s (the hip moving out to the right, the right foot swinging): nothing while the QP keeps the
    contour row (give_way 0); once it gives way the offset heads for -(0.3/ω - 0.01) = -6.9 cm at <= 0.5 m/s,
    and it is held there (the sagittal offset untouched: e_ξ along is 0)."""
    st, a = law(gain=1.0)
    y, yd = rows(0.0, -0.3)
    for k in range(5):
        st.update(a, 0, y, yd, 0.2, give_way=0.0, t=3.0 + 0.001 * k)
    assert not np.any(a) and st.steps == 0
    t = 3.005
    for k in range(200):
        st.update(a, 0, y, yd, 0.3, give_way=2.0 if k == 0 else 0.0, t=t + 0.001 * k)  # (latched in the step)
        if k == 9:
            np.testing.assert_allclose(st.offset[1], -0.5 * 0.010, atol=1e-12)  # 10 updates of 1 ms at 0.5 m/s
    target = -(0.3 / OMEGA - 0.01)
    np.testing.assert_allclose(st.offset, [0.0, target], atol=1e-12)
    np.testing.assert_allclose(a[0, Y_H2SW, -2:], target, atol=1e-12)
    assert not np.any(a[0, X_H2SW]) and not np.any(a[1]) and st.steps == 1
    st.new_step(a)  # a new step: the gait's target again, the law not acting until the QP gives way again
    st.update(a, 1, y, yd, 0.1, give_way=0.0, t=3.3)
    assert not st.offset.any()


def test_inward_is_bounded_and_the_catch_up_rate_is_the_reference():
    """A push towards the stance foot (the right foot swinging, ė_y > 0) moves the landing inward by at most
    ``inward``; and while the contour row closes e_y = 5 cm at its rate c = 0.1 m/s (ė* = -0.1 m/s) the hip's
    ė_y = -0.1 m/s asks for no offset."""
    st, a = law(speed=10.0, inward=0.03)
    y, yd = rows(0.0, 0.6)
    for k in range(50):
        st.update(a, 0, y, yd, 0.3, give_way=5.0, t=3.0 + 0.001 * k)
    assert st.offset[1] == pytest.approx(0.03)
    st, a = law(speed=10.0, rate=0.1)
    y, yd = rows(0.05, -0.1)
    for k in range(50):
        st.update(a, 0, y, yd, 0.3, give_way=5.0, t=3.0 + 0.001 * k)
    assert not np.any(a) and st.steps == 0


def test_a_landing_is_never_narrower_than_the_gaits_width():
    """width: the hip 5 cm towards the left stance foot (at y = 0.11 m; the gait's width 0.22 m): the hip-relative
    landing of the right foot would be 0.17 m from it, so it moves 4.5 cm outward (to 0.215 m: the width less
    narrow), with or without the capture step acting; on the gait (e_y = 0) nothing moves."""
    st, a = law(width=0.22, narrow=0.005, step_time=0.3)
    y, yd = rows(0.05, 0.0)
    st.update(a, 0, y, yd, 0.5, give_way=0.0, t=3.0, y_st=0.11)
    assert st.offset[1] == pytest.approx(-0.045) and a[0, Y_H2SW, -1] == pytest.approx(-0.045)
    y, yd = rows(0.0, 0.02)  # moving towards the stance foot at 2 cm/s: 3 mm by the touchdown, within narrow
    a = np.zeros_like(a)  # (a new step's pattern is the gait's)
    st.new_step(a)
    st.update(a, 0, y, yd, 0.5, give_way=0.0, t=3.3, y_st=0.11)
    assert not np.any(a)
    st.update(a, 1, *rows(-0.05, 0.0), 0.5, give_way=0.0, t=3.31, y_st=-0.11)  # mirrored: the left foot out
    assert st.offset[1] == pytest.approx(0.045)


def _run(stepping, push, duration):
    over = {"disturbances": {"push": push}} if push else {}
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, controller__stepping=stepping,
                        controller__disturbance_observer=True, controller__catch_up={"position": 0.1, "contour": 0.1},
                        controller__touchdown_ramp=True, **over)
    return build_simulation(scn).run()


LEFT_10 = {"magnitude": 100.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.1}  # 10 N·s to the left


def _gap(sim) -> float:
    from contourwalk.analysis.footprints import feet_gap

    n = sim.log.n
    return feet_gap(sim.plant, {"q": sim.log.qpos[:n], "time": sim.log.t[:n]})["feet_gap_min"]


def test_a_sideways_push_is_recovered_with_the_soles_kept_apart():
    """10 N·s to the left at 3.0 s (the shipped sweep's settings): with the 8 cm law the run ends within 2 mm but a
    landing, hip-relative while the hip returns to the line, puts one sole 2 cm through the other (the model's feet
    do not collide); with the lateral capture step the landings are never narrower than the gait's, the soles stay
    apart, and 4 s after the push the errors are within 2 mm."""
    plain = _run(True, LEFT_10, 7.45)
    assert plain.stop_reason == "completed" and _gap(plain) < -0.01  # m
    sim = _run({"lateral": True}, LEFT_10, 7.45)
    assert sim.stop_reason == "completed" and _gap(sim) > 0.0
    st = sim.ctrl.stepping
    assert st.steps >= 1 and st.largest[1] > 0.02  # m: landings moved sideways by centimetres
    n, t = sim.log.n, sim.log.t[:sim.log.n]
    late = t >= LEFT_10["start"] + 4.0
    assert np.max(np.abs(sim.log.y[:n][late, :2])) <= 2e-3


def test_without_a_push_it_changes_nothing():
    """No push: ė_y stays far inside the deadband, no landing moves, and the run is the run without stepping."""
    a, b = _run(False, None, 2.0), _run({"lateral": True}, None, 2.0)
    assert b.ctrl.stepping.steps == 0 and b.ctrl.stepping.lateral is not None
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    n = a.log.n
    np.testing.assert_allclose(b.log.qpos[:n], a.log.qpos[:n], rtol=0, atol=1e-9)


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.stepping.lateral.inward"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__stepping={"lateral": {"inward": 0.2}})
    with pytest.raises(ConfigError, match="controller.stepping.lateral"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__stepping={"lateral": {"width": 0.1}})
