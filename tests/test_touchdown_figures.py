"""The touchdowns reported as they are (issue 16): an absolute figure beside the relative one, the
assumption check with the gait's lift_tol, and the double-support impact map."""

from __future__ import annotations

import numpy as np

from contourwalk.app.assemble import gait_lift_tol
from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.control.gait import GAIT_DIR, GaitFamily


def test_on_a_held_run_the_new_figures_are_todays_to_rounding():
    """The paper run (held): with the default gait's lift_tol the check is today's at every touchdown;
    the absolute figure is today's relative one rescaled by the jump; where the trailing foot lifts in the
    double-support map, that map is today's rigid map."""
    sim = build_simulation(load_scenario("paper"), duration=4.0).run()
    assert sim.stop_reason == "completed" and len(sim.impacts) >= 3
    assert sim.reset.lift_tol == 0.0
    lifted = 0
    for im in sim.impacts:
        assert im.assumptions_hold_gait == im.assumptions_hold
        jump, pre = np.linalg.norm(im.qvel_post_analytic - im.qvel_pre), np.linalg.norm(im.qvel_pre)
        assert abs(im.velocity_abs_error * pre - im.velocity_rel_error * jump) <= 1e-12 * pre
        assert im.velocity_abs_error < 0.02  # (today: 0.5-0.7 % of |q̇⁻|)
        if not im.trailing_kept:
            lifted += 1
            np.testing.assert_array_equal(im.qvel_post_double_support, im.qvel_post_analytic)
            assert im.velocity_abs_error_double_support == im.velocity_abs_error
    assert lifted >= 2


def test_the_ground_gaits_lift_tol_and_the_double_support_map():
    """The ground family allows the old stance foot's corners down to what its members held (its optimizer's
    lift_tol, scaled with the step: 1 mm/s per m/s at 0.4 m/s, 5.7 at 0.07 m/s; the largest applies); on
    the ground the check with it passes where the strict one fails, and the double-support map keeps the
    trailing foot down where its normal impulse is positive."""
    fam = GaitFamily.load(GAIT_DIR / "ground.yaml")
    held = [-g.margins["impact.old_stance_vz_min"] for g in fam.members]
    assert min(held) > 0.9e-3 and abs(gait_lift_tol(fam) - max(held)) < 1e-8
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml")
    sim = build_simulation(scn, duration=2.0).run()
    ims = sim.impacts
    assert len(ims) >= 5 and not any(im.assumptions_hold for im in ims)
    assert any(im.assumptions_hold_gait for im in ims)
    for im in ims:
        assert 0.0 < im.velocity_abs_error < 0.3 and im.velocity_abs_error_double_support is not None
        if im.trailing_kept:
            assert not np.array_equal(im.qvel_post_double_support, im.qvel_post_analytic)
