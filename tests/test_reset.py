"""The reset of the hybrid loop: the rigid map's prediction at a touchdown, the swap of the legs,
and MuJoCo's post-impact state with contacts alone (the landing foot's slowest moment)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import default_scenario_path, scenario_from_dict
from contourwalk.config.errors import ContourwalkWarning
from contourwalk.config.yamlio import load_yaml
from contourwalk.hybrid.reset import Impact, ImpactReset, LandingTransient
from contourwalk.model.impact import rigid_impact


def test_impact_reset_is_the_rigid_map_with_the_legs_swapped(biped):
    m = biped.model
    d = mujoco.MjData(m)
    data = load_yaml(default_scenario_path())
    data.update(gait="handmade", duration=0.6)
    sim = build_simulation(scenario_from_dict(data, "r.yaml")).run()
    i = sim.log.n - 1
    qpos, qvel = sim.log.qpos[i].copy(), sim.log.qvel[i].copy()
    imp = ImpactReset(biped)(0.6, qpos, qvel, "L", surface_time=0.55)
    assert imp.landing == "R" and imp.t == 0.6 and imp.surface_time == 0.55
    d.qpos[:], d.qvel[:] = qpos, qvel
    mujoco.mj_forward(m, d)
    res = rigid_impact(biped, d, landing="R")
    assert np.array_equal(imp.qvel_post_analytic, res.qvel_post) and np.array_equal(imp.impulse_analytic, res.impulse)
    assert np.array_equal(imp.qvel_pre, qvel) and imp.qvel_pre is not qvel
    assert ImpactReset(biped)(0.6, qpos, qvel, "R").landing == "L"


def test_landing_transient_takes_the_slowest_moment():
    imp = Impact(t=1.0, landing="R", qvel_pre=np.zeros(3))
    tr = LandingTransient(imp, settle_max=0.03)
    assert not tr(1.001, 0.5, np.full(3, 1.0), 1.002)
    assert not tr(1.002, 0.2, np.full(3, 2.0), 1.003)
    assert tr(1.003, 0.3, np.full(3, 3.0), 1.004)  # faster again: the slowest moment has passed
    assert imp.t_settled == 1.002 and imp.qvel_post_mujoco.tolist() == [2.0] * 3
    imp2 = Impact(t=1.0, landing="R", qvel_pre=np.zeros(3))
    tr2 = LandingTransient(imp2, settle_max=0.03)
    speeds = np.linspace(1.0, 0.1, 40)  # slower and slower: taken at settle_max
    k = 0
    while not tr2(1.0 + k * 1e-3, speeds[k], np.full(3, k), 1.0 + (k + 1) * 1e-3):
        k += 1
    assert k == 29 and imp2.t_settled == 1.0 + 29e-3


def test_contacts_alone_take_mujocos_post_impact_state_after_the_transient():
    """A run on contacts alone (feet that reach under the midline, the optimized gait): each
    touchdown's q̇⁺ is the logged velocity at the landing foot's slowest moment, within settle_max,
    and the step's landing pose is taken there."""
    data = load_yaml(default_scenario_path())
    data.update(support="contact", duration=3.4, gait_model_check="warn", initial={"phase": 0.1, "errors": {}},
                model={"foot_length": 0.45, "foot_width": 0.36, "foot_inset": 0.15})
    with pytest.warns(ContourwalkWarning, match="through each other"):  # (feet that reach under the midline
        sim = build_simulation(scenario_from_dict(data, "c.yaml")).run()  # overlap: the model lets them)
    assert sim.stop_reason == "completed" and len(sim.impacts) >= 2
    log, dt = sim.log, sim.m.opt.timestep
    starts = [seg[0] for seg in log.segments]
    for imp in sim.impacts:
        assert imp.t < imp.t_settled <= imp.t + sim.scenario.guard.settle_max + dt / 2
        row = round(imp.t_settled / dt)
        assert np.array_equal(imp.qvel_post_mujoco, log.qvel[row])
        assert row + 1 in starts or row + 2 in starts  # the landing pose noted when the transient ended
    assert not sim.d.eq_active.any()
