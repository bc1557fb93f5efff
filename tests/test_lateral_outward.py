"""The lateral capture step's outward rate and late window (issue 16, controller.stepping.lateral.outward_speed /
outward_freeze, contourwalk.control.stepping): the landing may move away from the stance foot faster and until later
in the swing than towards it; unset, the law is main's."""

from __future__ import annotations

import numpy as np
import pytest
from lateral_law import law, rows

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.control.stepping import Y_H2SW


def _updates(st, a, stance, edot, fraction, t0, n):
    y, yd = rows(0.0, edot)
    for k in range(n):
        st.update(a, stance, y, yd, fraction, give_way=5.0, t=t0 + 0.001 * k)


@pytest.mark.parametrize("stance", [0, 1])
def test_outward_moves_at_outward_speed_inward_at_speed(stance):
    """The hip moving away from the stance foot at 0.3 m/s: the offset heads outward at outward_speed (1 m/s: 10 mm
    in 10 updates of 1 ms, where speed alone gives 5 mm); the push reversed, it comes back at speed (0.5 m/s)."""
    side = -1.0 if stance == 0 else 1.0  # the swing foot's outward direction
    st, a = law(gain=1.0, outward_speed=1.0)
    _updates(st, a, stance, 0.3 * side, 0.3, 3.0, 11)  # (the first update of a step does not move)
    assert st.offset[1] == pytest.approx(0.010 * side, abs=1e-12)
    plain, b = law(gain=1.0)
    _updates(plain, b, stance, 0.3 * side, 0.3, 3.0, 11)
    assert plain.offset[1] == pytest.approx(0.005 * side, abs=1e-12)
    _updates(st, a, stance, -0.6 * side, 0.3, 3.011, 10)  # towards the stance foot now: back at 0.5 m/s
    assert st.offset[1] == pytest.approx(0.005 * side, abs=1e-12)


def test_past_freeze_it_only_grows_outward_until_outward_freeze():
    """freeze 0.75, outward_freeze 0.9 (the right foot swinging): at 0.8 of the step the offset still grows outward,
    an inward ask holds it, and from 0.9 on it is held; without outward_freeze it is held from 0.75."""
    st, a = law(gain=1.0, outward_speed=1.0, outward_freeze=0.9)
    _updates(st, a, 0, -0.3, 0.5, 3.0, 11)
    held = st.offset[1]
    assert held == pytest.approx(-0.010, abs=1e-12)
    _updates(st, a, 0, -0.3, 0.8, 3.011, 10)
    assert st.offset[1] == pytest.approx(held - 0.010, abs=1e-12) and a[0, Y_H2SW, -1] == st.offset[1]
    grown = st.offset[1]
    _updates(st, a, 0, +0.6, 0.85, 3.021, 10)  # inward asked past freeze: held
    assert st.offset[1] == grown
    _updates(st, a, 0, -0.6, 0.9, 3.031, 10)  # from outward_freeze on: held
    assert st.offset[1] == grown
    plain, b = law(gain=1.0, outward_speed=1.0)
    _updates(plain, b, 0, -0.3, 0.5, 3.0, 11)
    _updates(plain, b, 0, -0.3, 0.8, 3.011, 10)
    assert plain.offset[1] == pytest.approx(-0.010, abs=1e-12)


RIGHT_15 = {"magnitude": 150.0, "direction_deg": 270.0, "start": 3.12, "duration": 0.1}  # 15 N·s to the right


def _run(lateral):
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=7.45, controller__stepping={"lateral": lateral},
                        controller__disturbance_observer=True,
                        controller__catch_up={"position": 0.1, "contour": 0.1, "ahead": 0.05},
                        controller__touchdown_ramp=True, controller__recovery=True, controller__feet_apart=True,
                        controller__ankle_slew=True, disturbances={"push": RIGHT_15})
    return build_simulation(scn).run()


def test_a_late_push_away_from_the_stance_foot_is_recovered():
    """15 N·s to the right at 3.12 s, 0.1 s before the right foot lands (the shipped sweep's set:): the capture step
    at 0.5 m/s until 0.75 of the step moves that landing 3.6 cm out and the hip drifts 0.67 m off the line (0.44 m
    left at 7.25 s); outward at 1 m/s until 0.9 it lands 5.2 cm out, the drift stays within 0.25 m and 4 s after
    the push both errors are within 2 mm."""
    from contourwalk.analysis.footprints import feet_gap

    errors = {}
    for key, lateral in (("main", True), ("outward", {"outward_speed": 1.0, "outward_freeze": 0.9})):
        sim = _run(lateral)
        n, t = sim.log.n, sim.log.t[:sim.log.n]
        assert sim.stop_reason == "completed"
        late = t >= RIGHT_15["start"] + 4.13
        errors[key] = (np.max(np.abs(sim.log.y[:n][late, :2])), np.max(np.abs(sim.log.y[:n, 1])))
        if key == "outward":
            assert feet_gap(sim.plant, {"q": sim.log.qpos[:n], "time": t})["feet_gap_min"] > 0.0
    assert errors["main"][0] > 0.1 and errors["main"][1] > 0.5  # m
    assert errors["outward"][0] <= 2e-3 and errors["outward"][1] < 0.3


def test_bad_settings_name_the_key():
    for key, value in (("outward_freeze", 1.5), ("outward_speed", 0.0)):
        with pytest.raises(ConfigError, match=f"controller.stepping.lateral.{key}"):
            load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__stepping={"lateral": {key: value}})
