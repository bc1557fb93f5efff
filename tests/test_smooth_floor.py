"""The soles' floor made smooth (issue 16, controller.feet_apart {smooth, wide}, contourwalk.control.feet_apart): the
C² floor's reference acceleration is continuous where the C¹ floor's steps by h″ ẋ² = ẋ²/(2b), and a step that starts
off the line meets the floor over the ``wide`` band; with no push nothing changes."""

from __future__ import annotations

import numpy as np
import pytest
from test_feet_apart import _across, _run, _work

from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.config.names import N_OUTPUTS
from contourwalk.control.feet_apart import CONTOUR, ROW, FeetApart, smooth_floor, soft_floor
from contourwalk.model.kinematics import SOLE


def test_the_smooth_floor_is_c2_where_the_c1_floor_steps():
    """h, h′, h″ of the C² floor are continuous at both band edges (h″ 0 there), where the C¹ floor's h″ jumps by
    1/(2b); h ≥ max(x, 0) and non-decreasing; h′, h″ are its derivatives; h‴ is bounded by 3/(2b²)."""
    b, eps = 0.004, 1e-9
    for x in (-b, b):
        lo, hi = np.array(smooth_floor(x - eps, b)), np.array(smooth_floor(x + eps, b))
        np.testing.assert_allclose(lo, hi, atol=1e-3)  # (h″ ~ 1e-4 /m a nanometre inside, peak 187.5 /m)
        assert abs(lo[2]) < 1e-3 and abs(hi[2]) < 1e-3
        jump = abs(soft_floor(x + eps, b)[2] - soft_floor(x - eps, b)[2])
        assert jump == pytest.approx(1.0 / (2.0 * b))  # (the C¹ floor: 125 /m at b = 4 mm)
    xs = np.linspace(-2 * b, 2 * b, 8001)
    h = np.array([smooth_floor(x, b) for x in xs])
    assert np.all(h[:, 0] >= np.maximum(xs, 0.0) - 1e-15) and np.all(np.diff(h[:, 0]) >= 0.0)
    dx = xs[1] - xs[0]
    np.testing.assert_allclose(np.gradient(h[:, 0], dx), h[:, 1], atol=1e-3)
    np.testing.assert_allclose(np.gradient(h[:, 1], dx)[1:-1], h[1:-1, 2], atol=0.3)
    assert np.max(np.abs(np.diff(h[:, 2]))) / dx <= 1.5 / b**2 * (1 + 1e-3)
    assert h[:, 2].max() == pytest.approx(0.75 / b, rel=1e-3)  # (its peak, at x = 0)
    assert smooth_floor(b, b) == (b, 1.0, 0.0) and smooth_floor(-b, b) == (0.0, 0.0, 0.0)


def _drift_at(fa, x, seed=3):
    """The lateral swing row's drift after the floor with the reference x beyond it (m), the right foot swinging
    beside the left sole at y = 0.11 (the same random Jacobians, rates and drifts for every x); and ẋ (m/s)."""
    wk, data = _work(0, (0.0, 0.11 - 0.214 - x), (0.0, 0.11 - 0.214 - x), np.random.default_rng(seed),
                     p_st=(0.0, 0.11))
    so = SOLE[1]
    xdot = -float(wk.kinematics.velocity[so, 1] - wk.ydot[ROW])  # s n·ṙ with s = −1, ψ = 0
    fa.rows(wk, data)
    return float(wk.drift[ROW]), xdot


def test_the_rows_reference_acceleration_does_not_step_at_the_band_edge():
    """Across the band's outer edge (x = b ± 1 µm) the C¹ floor's row drift (its reference acceleration, m/s²)
    jumps by ẋ²/(2b), the C² floor's by less than a thousandth of that; at the inner edge the same."""
    b = 0.004
    for edge in (b, -b):
        old = [_drift_at(FeetApart(floor=0.214, band=b, feet=(0, 1)), edge + d) for d in (-1e-6, 1e-6)]
        new = [_drift_at(FeetApart(floor=0.214, band=b, smooth=True, feet=(0, 1)), edge + d) for d in (-1e-6, 1e-6)]
        xdot = old[0][1]
        step = xdot**2 / (2.0 * b)
        assert step > 1.0  # (m/s²: the made-up state approaches the floor fast enough to tell)
        assert abs(old[1][0] - old[0][0]) == pytest.approx(step, rel=1e-3)
        assert abs(new[1][0] - new[0][0]) < 1e-3 * step


def _wk(stance, e_y, force=0.0, x=0.006):
    """Outputs with the reference x beyond the floor (m; 6 mm: the gait's 0.2200 m), the contour error e_y (m) and
    the observer's estimate (N) along y."""
    wk, data = _work(stance, (0.0, 0.0), (0.0, 0.0), np.random.default_rng(5))
    s = -1.0 if stance == 0 else 1.0
    wk.y[ROW] = 0.0 - s * (0.214 + x)  # (the stance sole at 0: the reference at s (f + x))
    wk.y[CONTOUR] = e_y
    wk.disturbance = np.zeros(N_OUTPUTS)
    wk.disturbance[1] = force
    return wk, data


def test_a_step_that_starts_off_the_line_meets_the_floor_over_the_wide_band():
    """wide 10 mm: a step whose first update has |e_y| > engage, or begins within ``hold`` steps of a sideways force
    felt by the observer, takes the wide band for the whole step (the gait's 0.2200 m then moves out by < 0.2 mm);
    a step that starts on the line the 4 mm band, whatever e_y does later in it; a force along the line does not
    widen it; without ``wide`` the band never changes."""
    fa = FeetApart(floor=0.214, band=0.004, smooth=True, wide=0.01, hold=2, feet=(0, 1))
    wk, data = _wk(0, 0.05)
    assert fa.engaged(wk, data) and fa.b == 0.01 and fa.rows(wk, data)
    assert 0.2200 < _across(wk, 0, 0.0) < 0.2202
    wk, data = _wk(0, 0.0)  # the same step, now on the line: still wide
    assert fa.engaged(wk, data)
    wk, data = _wk(1, 0.0)  # the next step starts on the line: the 4 mm band, the gait untouched
    assert not fa.engaged(wk, data) and fa.b == 0.004
    wk, data = _wk(1, 0.05)
    assert not fa.engaged(wk, data)
    wk, data = _wk(0, 0.0, force=20.0)  # pushed sideways: wide, and for the next 2 steps on the line
    assert fa.engaged(wk, data) and fa.wide_steps == 2
    for stance, wide in ((1, True), (0, True), (1, False)):
        wk, data = _wk(stance, 0.0)
        assert fa.engaged(wk, data) == wide
    wk, data = _wk(0, 0.0)
    wk.disturbance[0] = 50.0  # (a force mostly along the line: not a sideways push)
    wk.disturbance[1] = 20.0
    assert not fa.engaged(wk, data) and fa.wide_steps == 4
    plain = FeetApart(floor=0.214, band=0.004, smooth=True, feet=(0, 1))
    wk, data = _wk(0, 0.05)
    del wk.disturbance  # (not read without ``wide``)
    assert not plain.engaged(wk, data) and "feet_apart_wide_steps" not in plain.summary()


def test_without_a_push_the_smooth_wide_floor_is_the_floor_bit_for_bit():
    """No push: the reference stays 0.2200 m from the stance foot, |e_y| < 1 mm at every step's start, the floor
    (smooth, wide 10 mm) never acts and the run is the run with the shipped floor, bit for bit."""
    a = _run(True, False, None, 2.0)
    b = _run({"smooth": True, "wide": 0.01}, False, None, 2.0)
    assert b.ctrl.feet_apart.updates == 0 and b.ctrl.feet_apart.wide_steps == 0 and b.ctrl.feet_apart.smooth
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    n = a.log.n
    np.testing.assert_array_equal(b.log.qpos[:n], a.log.qpos[:n])


def test_a_sideways_push_with_the_smooth_floor_keeps_the_soles_apart():
    """8 N·s to the left at 3.0 s, stepping off: with the smooth, wide floor the soles stay apart, the floor acted
    in wide steps, and 4 s after the push both errors are within 2 mm."""
    from test_feet_apart import LEFT_8, _gap

    sim = _run({"smooth": True, "wide": 0.01}, False, LEFT_8, 7.45)
    assert sim.stop_reason == "completed" and _gap(sim) > 0.002
    fa = sim.ctrl.feet_apart
    assert fa.steps >= 1 and fa.wide_steps >= 1 and fa.closest < 0.21
    n, t = sim.log.n, sim.log.t[:sim.log.n]
    assert np.max(np.abs(sim.log.y[:n][t >= LEFT_8["start"] + 4.0, :2])) <= 2e-3


@pytest.mark.parametrize(("value", "key"), [({"smooth": "sometimes"}, "controller.feet_apart.smooth"),
                                            ({"wide": -0.01}, "controller.feet_apart.wide"),
                                            ({"wide": 0.2}, "controller.feet_apart.wide"),
                                            ({"engage": 0.0}, "controller.feet_apart.engage"),
                                            ({"hold": -1}, "controller.feet_apart.hold")])
def test_bad_settings_name_the_key(value, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")) as err:
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__feet_apart=value)
    assert "\n" not in str(err.value)


def test_the_settings_reach_the_floor():
    from contourwalk.app.runner import build_simulation

    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=0.01,
                        controller__feet_apart={"smooth": True, "wide": 0.012, "engage": 0.03, "hold": 7})
    fa = build_simulation(scn).ctrl.feet_apart
    assert (fa.smooth, fa.wide, fa.engage, fa.hold, fa.band) == (True, 0.012, 0.03, 7, 0.004)
