"""The standing start (issue 16): double support's two-foot QP, the lift-off guard, the domain graph."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.control.double_support import ROWS, feet_jacobian
from contourwalk.hybrid.domains import DOUBLE_SUPPORT, SINGLE_SUPPORT, LiftOffGuard, domain_graph


def _compute(sim, t: float):
    """Double support's control at the simulation's current state as if at time t: (ds, u, J_c)."""
    ctrl = sim.ctrl
    mujoco.mj_forward(sim.m, sim.d)
    u = ctrl.compute(t, sim.d).copy()
    Jc, _ = feet_jacobian(ctrl.work)
    return ctrl.double_support, u, Jc


def _check_split(sim, ds, u, Jc, t):
    """Each foot's wrench within its bounds, and [u; λ] the model's eq. (12) with both feet."""
    qp = ds.qp
    loaded = t < ds.plan.t_lift - ds.plan.window
    G, h = qp.rows(sim.d, (qp.normal_min, qp.normal_min if loaded else 0.0), ds.trailing_max(t))
    assert np.max(G @ ds.lam - h) <= 1e-6 * qp.weight  # N: every bound of both feet
    M = np.zeros((sim.m.nv, sim.m.nv))
    mujoco.mj_fullM(sim.m, sim.d, M)
    tau = M @ sim.ctrl.work.qacc + sim.d.qfrc_bias
    np.testing.assert_allclose(tau, np.r_[np.zeros(6), u] + Jc.T @ ds.lam, atol=1e-7 * qp.weight)
    np.testing.assert_allclose(Jc @ sim.ctrl.work.qacc, -feet_jacobian(sim.ctrl.work)[1],
                               atol=1e-8)  # both feet stay put (eq. 12's stance rows, twice)


def test_at_rest_the_split_keeps_the_pd_law_and_both_feet_within_their_bounds():
    """From zero errors standing still, v = v_PD (the QP only splits the wrench) and each foot's wrench
    (CoP, friction, torsion, normal force) is within its own bounds."""
    scn = load_scenario(SCENARIO_DIR / "ground.yaml", initial__errors={})
    sim = build_simulation(scn, duration=0.1)
    ds, u, Jc = _compute(sim, 0.0)
    assert not ds.qp.active and ds.qp.slack == 0.0
    np.testing.assert_allclose(sim.ctrl.work.v[list(ROWS)], ds.v_pd, atol=1e-9)
    _check_split(sim, ds, u, Jc, 0.0)
    assert min(ds.lam[2], ds.lam[8]) > 0.3 * ds.qp.weight  # both feet carry the robot


def test_the_paper_errors_saturate_the_qp_and_it_keeps_both_feet_within_their_bounds():
    """The paper's 2 cm errors from rest ask for more than the two soles give: the QP changes v (the hip's
    rows first) and the split still holds every bound."""
    scn = load_scenario(SCENARIO_DIR / "ground.yaml")
    sim = build_simulation(scn, duration=0.1)
    ds, u, Jc = _compute(sim, 0.0)
    assert ds.qp.active and ds.qp.slack <= 1e-6
    dv = np.abs(sim.ctrl.work.v[list(ROWS)] - ds.v_pd)
    assert dv[0] > 1.0 and np.max(dv[2:]) < dv[0]  # m/s², rad/s²: the hip's position row gives way most
    _check_split(sim, ds, u, Jc, 0.0)


def test_unloading_puts_the_whole_robot_on_the_stance_foot():
    """From 20 ms before the planned lift-off the trailing foot's wrench is zero and the stance foot
    carries the robot within its bounds."""
    scn = load_scenario(SCENARIO_DIR / "ground.yaml")
    sim = build_simulation(scn, duration=0.1)
    ds = sim.ctrl.double_support
    t = ds.unloaded_from + 0.005
    assert ds.trailing_max(t) == 0.0 and ds.trailing_max(0.0) > ds.qp.weight
    _, u, Jc = _compute(sim, t)
    assert ds.lam[8] <= 1e-6 * ds.qp.weight
    _check_split(sim, ds, u, Jc, t)


def test_the_lift_off_guard_fires_when_the_trailing_foot_unloads():
    g = LiftOffGuard(0.5, 0.6, force_max=1.0)
    assert not g(0.4, 0.0)  # before the planned unloading has begun
    assert not g(0.55, 5.0)  # still loaded
    assert g(0.55, 0.5) and not g.forced  # unloaded
    g2 = LiftOffGuard(0.5, 0.6, force_max=1.0)
    assert g2(0.6, 50.0) and g2.forced  # not unloaded by force_by: lifted anyway, and said so


def test_a_standing_run_lifts_off_when_the_trailing_foot_unloads_and_then_walks():
    """In the loop: double support until the trailing foot's measured normal force is 20 N or less (not forced),
    near the planned lift-off; then single support of the left leg and its touchdown."""
    scn = load_scenario(SCENARIO_DIR / "ground.yaml")
    sim = build_simulation(scn, duration=1.25)
    assert sim.domain is DOUBLE_SUPPORT and domain_graph(True) == [DOUBLE_SUPPORT, SINGLE_SUPPORT]
    sim.run()
    assert sim.stop_reason == "completed" and sim.domain is SINGLE_SUPPORT
    t_plan = sim.ctrl.gait is not None and scn.file.initial.standing.lift_off
    assert not sim.lift_off.forced and t_plan - 0.05 <= sim.lift_off_time <= t_plan + 0.02
    row = round(sim.lift_off_time / sim.m.opt.timestep) - 1
    assert sim.log.swing_force[row] <= 20.0  # N: the trailing foot unloaded at lift-off
    assert sim.log.swing_force[row - 100] > 100.0  # N: and loaded 0.1 s before
    assert len(sim.impacts) >= 1 and sim.impacts[0].landing == "R"
    y = sim.log.y[row]
    assert abs(y[0]) < 1e-3 and abs(y[1]) < 1e-3  # m: the paper's 2 cm errors absorbed in double support


@pytest.mark.parametrize("extra, key", [
    ("support: held\n", "initial.standing"),
    ("initial: {standing: {}, phase: 0.2}\n", "initial.phase"),
    ("initial: {standing: {}, errors: {q9: 0.01}}\n", "initial.errors.q9"),
])
def test_a_standing_start_it_cannot_make_is_refused(tmp_path, capsys, extra, key):
    from contourwalk.app.cli import main

    base = "name: s\ngait: ground\n" + ("" if "support" in extra else "support: contact\n")
    if "initial" not in extra:
        base += "initial: {standing: {}}\n"
    path = tmp_path / "s.yaml"
    path.write_text(base + extra)
    rc = main(["run", "--config", str(path), "--out", str(tmp_path / "o"), "--no-video", "--duration", "0.01"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and err.startswith(f"contourwalk: {path}: {key}:"), err
