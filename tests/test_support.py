"""The stance foot's wrench, split: the ground contacts' part (mj_contactForce over the foot's
contacts) and the weld's part, which add up to MuJoCo's cfrc_ext on the foot."""

from __future__ import annotations

import numpy as np

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import default_scenario_path, scenario_from_dict
from contourwalk.config.yamlio import load_yaml


def run_with_totals(support: str, duration: float, **changes):
    """A run of the paper scenario (hand-made gait) and, per logged step, the foot's total external
    wrench from cfrc_ext (Support.total_wrench) at that step."""
    data = load_yaml(default_scenario_path())
    data.update(gait="handmade", support=support, duration=duration, **changes)
    sim = build_simulation(scenario_from_dict(data, "w.yaml"))
    totals = []
    sim.run(probe=lambda sim, i: totals.append(sim.support.total_wrench(sim.d, sim.stance)))
    assert sim.stop_reason != "error", sim.stop_message
    return sim, np.array(totals)


def test_held_contact_and_weld_parts_add_up_to_cfrc_ext():
    sim, total = run_with_totals("held", 1.2)
    log = sim.log.arrays()
    contact, weld = log["wrench"], log["weld_wrench"]
    assert np.allclose(contact + weld, total, rtol=1e-9, atol=1e-8)
    # both parts act: the floor pushes on the foot, and the weld adds moments the contacts cannot
    assert np.median(contact[:, 2]) > 10.0
    assert np.median(np.linalg.norm(weld[:, 3:], axis=1)) > 1.0
    # the CoP and friction figures are the contacts' own: the contact CoP is never outside the
    # contact points' hull by more than rounding (a sole of 0.22 x 0.12 m)
    cm = log["cop_margin"][np.isfinite(log["cop_margin"])]
    assert len(cm) > 0.9 * sim.log.n and cm.min() > -1e-3


def test_contact_run_has_no_weld_part():
    # feet that reach under the midline stand on contacts alone (README, "Findings")
    sim, total = run_with_totals("contact", 0.3, gait_model_check="warn", initial={"phase": 0.1, "errors": {}},
                                 model={"foot_length": 0.45, "foot_width": 0.36, "foot_inset": 0.15})
    log = sim.log.arrays()
    assert sim.stop_reason == "completed" and not sim.d.eq_active.any()
    assert np.median(log["wrench"][:, 2]) > 100.0  # the foot stands on the floor
    assert np.allclose(log["wrench"], total, rtol=1e-9, atol=1e-8)
    assert np.max(np.abs(log["weld_wrench"])) < 1e-8
