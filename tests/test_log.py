"""The run's log: the columns derived after the run (stance measures, the wrench the controller
needed, the switching surface, stance, x_st, s_d) against reference measures made at each step,
and log.npz's names."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import default_scenario_path, scenario_from_dict
from contourwalk.config.yamlio import load_yaml
from contourwalk.hybrid.log import STANCE_CODE
from contourwalk.model.foot import cop_from_wrench, cop_margin


def paper_data(**changes):
    data = load_yaml(default_scenario_path())
    data["gait"] = "handmade"
    data.update(changes)
    return data


@pytest.mark.parametrize("support", ["held", "contact"])
def test_derived_log_equals_reference_measures(support):
    """Along a real run (touchdowns included): the log's columns computed after the run from the
    gathered rows and the loop's swing-foot contact force equal the reference computations made
    at each step."""
    sim = build_simulation(scenario_from_dict(paper_data(support=support, duration=2.0), "m.yaml"))
    sup, m, d = sim.support, sim.m, sim.d
    ref = []
    jac = np.zeros((3, m.nv))

    def probe(sim, i):
        st = sim.stance
        sw = "R" if st == "L" else "L"
        r = sup.measure(d, st)
        mujoco.mj_jacSite(m, d, jac, None, sim.plant.sole[sw])  # the step's start kinematics
        R = d.xmat[sim.plant.foot[st]].reshape(3, 3)
        w = sim.ctrl.diagnostics.wrench
        Fl, Tl = R.T @ w[:3], R.T @ w[3:]
        need = (cop_margin(sim.plant.params, st, cop_from_wrench(Fl, Tl)), np.hypot(Fl[0], Fl[1]) / Fl[2]) \
            if Fl[2] > sup.min_normal else (np.nan, np.nan)
        ref.append({"slip": r["slip"], "rotation": r["rotation"], "cop_margin": r["cop_margin"],
                    "friction_ratio": r["friction_ratio"], "wrench": r["wrench"], "weld_wrench": r["weld_wrench"],
                    "cop_margin_needed": need[0], "friction_ratio_needed": need[1],
                    "z_sw": d.site_xpos[sim.plant.sole[sw]][2], "zdot_sw": (jac @ sim.log.qvel[i])[2],
                    "swing_force": sup.foot_contact_normal(d, sw), "stance": STANCE_CODE[st],
                    "x_st": (sim.x_st, sim.y_st), "s_d": sim.s_d(sim.log.t[i])})

    sim.run(probe=probe)
    assert sim.stop_reason != "error", sim.stop_message  # an assertion above ends the run
    n = sim.log.n
    assert len(ref) == n
    log = sim.log.arrays()
    defined = 0
    for name in ref[0]:
        want = np.array([r[name] for r in ref], dtype=float)
        got = np.asarray(log[name], dtype=float)
        assert got.shape[0] == n
        nan = np.isnan(want)
        assert np.array_equal(np.isnan(got), nan), name
        assert np.allclose(got[~nan], want[~nan], rtol=1e-9, atol=1e-12), name
        defined += name == "cop_margin" and int(np.sum(~nan))
    if support == "held":  # (with contacts alone the robot may fall at once: what ran is compared)
        assert sim.stop_reason == "completed" and len(sim.impacts) >= 1
        assert np.any(log["swing_force"] > 0)  # touchdowns were scanned
        assert defined > 0.9 * n


def test_log_npz_names_and_impacts(tmp_path):
    sim = build_simulation(scenario_from_dict(paper_data(duration=2.0), "m.yaml")).run()
    assert sim.stop_reason == "completed" and len(sim.impacts) >= 1
    sim.log.save(tmp_path / "log.npz", sim.impacts)
    saved = np.load(tmp_path / "log.npz")
    arrays = sim.log.arrays()
    for attr, name in (("t", "time"), ("qpos", "q"), ("qvel", "qdot"), ("wrench", "contact_wrench"),
                       ("weld_wrench", "weld_wrench"), ("u", "u"), ("stance", "stance")):
        assert np.array_equal(saved[name], arrays[attr]), name
    assert "t" not in saved.files and "state" not in saved.files and "raw" not in saved.files
    assert saved["time"].shape[0] == sim.log.n
    assert saved["impact_t"].tolist() == [i.t for i in sim.impacts]
    assert saved["impact_landing"].tolist() == [i.landing for i in sim.impacts]
    assert np.array_equal(saved["impact_qvel_post_mujoco"][0], sim.impacts[0].qvel_post_mujoco)
