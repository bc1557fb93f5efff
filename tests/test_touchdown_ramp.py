"""The ankle-torque ramp after a touchdown (issue 16, controller.touchdown_ramp, contourwalk.hybrid.flow.
ramp_torques): for the first control updates after the stance switch the ankles get (1 - a) u_before + a u_new,
a = max(a_before, min(1, F_n / F_needed, (k + 1) / rise)), F_n the landing foot's measured normal force; every
other actuator the new stance's torque at once."""

from __future__ import annotations

import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError

LEFT_6 = {"magnitude": 60.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.1}  # 6 N·s to the left
ANKLES = [4, 5, 9, 10]  # ankle_pitch_L, ankle_roll_L, ankle_pitch_R, ankle_roll_R (the ground biped's actuators)


def _scenario(ramp, duration, push=None, **over):
    extra = {"disturbances": {"push": push}} if push else {}
    return load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, controller__disturbance_observer=True,
                         controller__touchdown_ramp=ramp, **extra, **over)


def _record(scn):
    """Run with a probe: per row the plant's torques, the controller's own (eq. 12 for the new stance) and the
    ramp's a."""
    sim = build_simulation(scn)
    rows = {}

    def probe(s, row):
        rows[row] = (s.d.ctrl.copy(), s.ctrl.work.u.copy(), float(s._loop.state[0].ramp_alpha))

    sim.run(probe=probe)
    return sim, rows


@pytest.mark.parametrize("stepping", [False, True])  # the compiled controller, and one in Python (stepping)
def test_the_ankles_follow_the_landing_foots_load(stepping):
    """Unpushed ground_push, 1 s (3 touchdowns), the defaults (rise 4 ms, longest 10 ms): after each touchdown
    a is rebuilt from the log (the guard row's swing-foot force, then the stance foot's measured normal force,
    over the λ_z the new stance needs), the ankles' torques are the blend, every other actuator's is the
    controller's; from a = 1 on, and between touchdowns, the plant gets the controller's torques exactly.  The
    landing foot's measured load in the guard step is a fraction of what the new stance needs, so a < 1."""
    sim, rows = _record(_scenario(True, 1.0, controller__stepping=stepping))
    assert sim.stop_reason == "completed" and len(sim.impacts) >= 3
    assert sim._loop.settings[0].ramp_updates == 10 and sim._loop.settings[0].ramp_rise == 4.0
    log, others = sim.log, [j for j in range(sim.m.nu) if j not in ANKLES]
    guard_rows = [int(np.searchsorted(log.t[:log.n], imp.t - 1e-9)) for imp in sim.impacts]
    ramped = set()
    smallest = 1.0
    for g in guard_rows:
        u_switch, a_before = rows[g][0], 0.0
        for k in range(10):
            row = g + 1 + k
            ctrl, u_new, a = rows[row]
            normal = log.swing_force[g] if k == 0 else log.wrench[row - 1, 2]
            expected = 1.0 if k == 9 else max(a_before, min(1.0, normal / log.wrench_needed[row, 2], (k + 1) / 4.0))
            assert a == pytest.approx(expected, rel=1e-12, abs=1e-12)
            np.testing.assert_array_equal(ctrl[others], u_new[others])
            np.testing.assert_allclose(ctrl[ANKLES], (1 - a) * u_switch[ANKLES] + a * u_new[ANKLES], rtol=0, atol=1e-9)
            smallest = min(smallest, a)
            ramped.add(row)
            a_before = a
            if a >= 1.0:
                break
    assert smallest < 0.3  # (the guard step's touch: tens of N of the ~450 N the new stance needs)
    for row in range(log.n):
        if row not in ramped:
            np.testing.assert_array_equal(rows[row][0], rows[row][1])


def test_a_lateral_push_that_pivots_the_landing_foot_is_recovered():
    """6 N·s to the left at 3.0 s (0.45 m/s, the observer on): at the touchdown at 3.24 s the switch asks the
    landing foot, 3 corners at ~60 N, for ~444 N with its centre of pressure at the corner of the QP's bound; it
    pivots 48 mrad within 1 ms and the run diverges.  With the ramp it walks on, the landing foot's rotation
    after that touchdown stays below 20 mrad, and 4 s after the push both errors are within 2 mm."""
    plain = build_simulation(_scenario(False, 3.5, LEFT_6)).run()
    assert plain.stop_reason == "diverged" and plain.d.time < 3.25
    sim = build_simulation(_scenario(True, 7.45, LEFT_6)).run()
    assert sim.stop_reason == "completed"
    n, t = sim.log.n, sim.log.t[:sim.log.n]
    after = (t >= 3.23) & (t <= 3.3)
    assert np.nanmax(sim.log.rotation[:n][after]) < 0.02
    late = t >= LEFT_6["start"] + 4.0
    assert np.max(np.abs(sim.log.y[:n][late, :2])) <= 2e-3


def test_off_by_default_and_its_settings():
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml")
    assert scn.file.controller.ramp() is None
    assert build_simulation(scn, duration=0.01)._loop.settings[0].ramp_updates == 0
    on = _scenario({"rise": 0.002, "longest": 0.006}, 0.01)
    assert (on.file.controller.ramp().rise, on.file.controller.ramp().longest) == (0.002, 0.006)
    settings = build_simulation(on)._loop.settings[0]
    assert (settings.ramp_updates, settings.ramp_rise) == (6, 2.0)


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.touchdown_ramp.longest"):
        _scenario({"rise": 0.004, "longest": 0.002}, 0.1)
    with pytest.raises(ConfigError, match="controller.touchdown_ramp.rise"):
        _scenario({"rise": 0.0}, 0.1)
    with pytest.raises(ConfigError, match="controller.touchdown_ramp"):
        _scenario({"time": 0.004}, 0.1)
    with pytest.raises(ConfigError, match="controller.touchdown_ramp"):  # (held: the weld, not a contact, holds)
        load_scenario("paper", controller__touchdown_ramp=True)
