"""Walking on the ground alone (support: contact): the contact QP, the sway gait, a short ground run."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from contourwalk.controllers.contouring import ContouringController

from contourwalk.app.runner import build_simulation, run_scenario
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.control.contact_qp import WrenchConstraint
from contourwalk.control.gait import GAIT_DIR, Gait, GaitFamily
from contourwalk.control.manifold import ManifoldEvaluator
from contourwalk.control.trajectory import ConstantSpeed
from contourwalk.gaitopt.check import check
from contourwalk.gaitopt.constraints import Evaluator
from contourwalk.gaitopt.settings import load_settings, settings_biped
from contourwalk.model import foot

GROUND_OPT = GAIT_DIR / "optimize_ground.yaml"


@pytest.fixture(scope="module")
def ground():
    """(plant, gait, optimizer settings) of the shipped ground gait, on the contact model."""
    cfg = load_settings(GROUND_OPT)
    return settings_biped(cfg), Gait.load(GAIT_DIR / "ground_0.40.yaml"), cfg


def controller_at(plant, gait, errors, speed=0.4):
    """A contouring controller with the contact QP, and MjData at the gait's manifold state at 30 % of
    the step moving at ``speed`` (m/s), with the output errors ``errors`` (11,) and ẏ = 0."""
    s_d = ConstantSpeed(v=speed, s0=0.0)
    weight = plant.total_mass * plant.params.gravity
    wc = WrenchConstraint(plant, cop_margin=0.01, mu=0.6, torsion=0.05, normal_min=0.2 * weight)
    ctrl = ContouringController(plant, gait, s_d, wrench_constraint=wc)
    ev = ManifoldEvaluator(plant, gait)
    theta = gait.theta0 + 0.3 * gait.step_length
    x_st = -theta
    q = ev.configuration("L", theta, x_st)
    q = ev.solve_outputs(q, "L", x_st, 0.0, s_d, np.asarray(errors, float))
    st = ev.state("L", theta, speed, 0.0, x_st=x_st, qpos=q)
    d = mujoco.MjData(plant.model)
    d.qpos[:], d.qvel[:] = st.qpos, st.qvel
    mujoco.mj_forward(plant.model, d)
    ctrl.reset(d, "L", x_st, float(d.site_xpos[plant.sole["L"]][1]), 0.0)
    return ctrl, wc, d


def test_qp_keeps_the_pd_law_when_the_contact_can_supply_it(ground):
    """On the gait's manifold the needed wrench is inside every bound: v is the PD law's v, bit for bit."""
    plant, gait, _ = ground
    ctrl, wc, d = controller_at(plant, gait, np.zeros(11))
    ctrl.compute(0.0, d)
    assert not wc.active and wc.violation == 0.0
    assert np.array_equal(ctrl.diagnostics.v, ctrl.v_pd)
    assert np.min(wc.margins(d, "L", ctrl.diagnostics.wrench)) > 0.0


def test_qp_when_active_makes_the_needed_wrench_feasible(ground):
    """With the paper's 2 cm contour and position errors the PD law's v needs a wrench the foot cannot
    give; the QP's v needs one that satisfies every bound (no slack), and differs from v_PD."""
    plant, gait, _ = ground
    e = np.zeros(11)
    e[0] = e[1] = 0.02
    ctrl, wc, d = controller_at(plant, gait, e)
    ctrl.compute(0.0, d)
    assert wc.active and wc.violation > 1.0  # N or N·m beyond a bound with v_PD
    assert wc.slack < 1e-6
    assert np.min(wc.margins(d, "L", ctrl.diagnostics.wrench)) > -1e-6
    assert not np.allclose(ctrl.diagnostics.v, ctrl.v_pd)
    # lambda(v) is affine: the map taken at the QP's v predicts the stance solve's wrench at v_PD
    v_qp, w_qp = ctrl.diagnostics.v.copy(), ctrl.diagnostics.wrench.copy()
    lam0, Lam = wc.wrench_map(d, ctrl.work.A, ctrl.work.A[:6], w_qp, v_qp)
    _, _, w_pd = ctrl.solve(d, ctrl.v_pd.copy())
    assert np.allclose(lam0 + Lam @ ctrl.v_pd, w_pd, rtol=1e-9, atol=1e-6)
    assert np.max(wc.margins(d, "L", w_pd)) >= 0 > np.min(wc.margins(d, "L", w_pd))  # v_PD violates


def test_the_ground_gait_holds_its_constraints(ground):
    """gait check of the shipped ground gait: A1-A3's exact rows, the CoP 1 cm inside the sole, the
    friction and normal-force bounds over its speeds, the feet's lateral gap."""
    plant, gait, cfg = ground
    rows = {r.name: r for r in check(gait, cfg, plant)}
    assert rows["A1-A3 paper rows, exact (max)"].value <= 1e-8
    assert rows["A1[y_h]"].value <= 1e-8 and rows["A3[y_h]"].value <= 1e-8  # the contour row y_h - sigma
    assert rows["contact.cop_margin_min"].value >= 0.01 - 1e-5
    assert rows["contact.friction_ratio_max"].value <= plant.params.friction - 0.2
    assert rows["feet.lateral_gap_min"].value >= 0.005 - 1e-6
    assert gait.support == "contact" and gait.has_sway and gait.speed == pytest.approx(0.4)


def test_the_shipped_family_blends_linearly_and_keeps_A1(ground):
    """The family `ground`: members made for 0.07-0.4 m/s with one step time; GaitFamily.at gives a
    member at its speed and interpolates linearly in speed between; A1 is linear in the coefficients
    and the phase ends, so a blend of two A1-exact members is A1-exact (A2/A3 are not: reported)."""
    plant, _, cfg = ground
    fam = GaitFamily.load(GAIT_DIR / "ground.yaml", expect_hash=plant.hash())
    speeds = fam.speeds
    assert speeds[0] <= 0.07 and speeds[-1] >= 0.4 and len(speeds) >= 4
    times = [g.step_length / g.speed for g in fam.members]
    assert max(times) / min(times) < 1.5  # the step time kept (the slowest step: step_min)
    ev = Evaluator(cfg, plant)
    for a, b in zip(fam.members[:-1], fam.members[1:]):
        assert np.array_equal(fam.at(a.speed).a, a.a)
        mid = fam.at(0.5 * (a.speed + b.speed))
        assert np.allclose(mid.sway, 0.5 * (a.sway + b.sway)) and np.isclose(mid.theta_end, 0.5 * (a.theta_end + b.theta_end))
        assert np.max(np.abs(ev.impact(mid)["A1"][:9])) <= 1e-8


@pytest.fixture(scope="module")
def ground_run(tmp_path_factory):
    """scenarios/ground.yaml (a standing start from the paper's initial errors) for 2.6 s, with figures."""
    out = tmp_path_factory.mktemp("ground")
    scn = load_scenario(SCENARIO_DIR / "ground.yaml")
    run_scenario(scn, out_dir=out, video=False, progress=False, duration=2.6)
    return out, json.loads((out / "summary.json").read_text())


def test_contact_run_has_no_weld_and_none_acts(tmp_path):
    """A contact run's model has no equality constraint and no mocap body; MuJoCo's eq_active stays
    empty at every step of the run."""
    scn = load_scenario(SCENARIO_DIR / "ground.yaml")
    sim = build_simulation(scn, duration=0.6)
    assert sim.m.neq == 0 and sim.m.nmocap == 0
    seen = []
    sim.run(probe=lambda s, i: seen.append(s.d.eq_active.copy()))
    assert len(seen) > 500 and all(len(e) == 0 for e in seen)
    assert sim.stop_reason == "completed"


def test_a_short_ground_run_keeps_the_feet_put(ground_run):
    """A standing start from the paper's 2 cm errors on contacts alone: no fall, the stance feet within the
    issue's bounds (slip <= 2 mm, raw rotation <= 10 mrad, measured CoP inside the sole outside 20 ms after
    each touchdown, friction <= mu), and the trailing foot within them while both feet stand."""
    out, s = ground_run
    assert s["stop_reason"] == "completed" and s["steps"] >= 5
    assert s["stance_slip_max"] <= 2e-3
    assert s["stance_rotation_max"] <= 10e-3
    assert s["cop_margin_min_settled"] >= 0.0
    assert s["friction_ratio_max"] <= 0.8
    assert 0.7 <= s["double_support_time"] <= 0.8 and not s["lift_off_forced"]
    assert s["double_support_trailing_slip_max"] <= 2e-3 and s["double_support_trailing_rotation_max"] <= 10e-3
    assert s["double_support_trailing_cop_margin_min_settled"] >= 0.0
    assert s["double_support_trailing_friction_ratio_max"] <= 0.8
    assert s["contour_error_time_to_1pct"] <= 1.0 and s["position_error_time_to_1pct"] <= 1.0  # s
    assert (out / "footprints.png").stat().st_size > 20_000


def test_footprints_draw_the_trailing_foot_in_double_support(ground_run):
    """footprints.png of a standing start: the trailing foot, which stands beside the stance foot until lift-off
    and is no stance foot of the log, gets its own outline, where MuJoCo puts its sole in the first row; a run
    without double support gets none."""
    from contourwalk.analysis.footprints import stance_geometry
    from contourwalk.model.biped import Biped

    out, s = ground_run
    log = dict(np.load(out / "log.npz"))
    scn = load_scenario(SCENARIO_DIR / "ground.yaml")
    plant = Biped(scn.model, support=scn.support)
    assert s["double_support_time"] > 0.5 and int(log["stance"][0]) == 0  # L stands, R trails
    g = stance_geometry(plant, log, s["double_support_time"])
    d = mujoco.MjData(plant.model)
    d.qpos[:] = log["q"][0]
    mujoco.mj_kinematics(plant.model, d)
    sole, R = d.site_xpos[plant.sole["R"]], d.xmat[plant.foot["R"]].reshape(3, 3)
    L, W = plant.params.foot_length, plant.params.foot_width
    assert g["trailing"].shape == (4, 2)
    assert np.isclose(np.ptp(g["trailing"][:, 0]), L, atol=1e-3) and np.isclose(np.ptp(g["trailing"][:, 1]), W, atol=1e-3)
    assert np.all(g["trailing"][:, 1] < 0.0)  # the right foot, beside the left stance foot
    centre = g["trailing"].mean(axis=0)
    assert np.linalg.norm(centre - (sole + R @ np.r_[foot.sole_center(plant.params, "R"), 0.0])[:2]) < 1e-9
    first = g["outlines"][0]
    assert np.all(first[:, 1] > 0.0)  # the first stance outline is the left foot's, not the trailing one
    assert stance_geometry(plant, log)["trailing"] is None


def test_a_friction_the_qp_cannot_bound_is_refused(tmp_path, capsys):
    """mu - mu_margin <= 0 leaves the QP no friction cone: a one-line error naming the key, exit 2."""
    from contourwalk.app.cli import main

    path = tmp_path / "slippery.yaml"
    path.write_text("name: slippery\nsupport: contact\ngait: ground\ngait_model_check: warn\n"
                    "model: {foot_length: 0.26, foot_width: 0.15, foot_inset: 0.03, foot_forward: 0.05, "
                    "foot_mass: 0.4, friction: 0.2}\n")
    rc = main(["run", "--config", str(path), "--out", str(tmp_path / "o"), "--no-video", "--duration", "0.01"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and err.startswith(f"contourwalk: {path}: controller.wrench_constraint.mu_margin: expected less")
    import contourwalk as cw

    with pytest.raises(cw.ConfigError, match="mu_margin: expected less than the friction mu = 0.2"):
        cw.load(str(path))  # (the schema's rule: on load, before any model is built)
    assert cw.load(str(path), controller__wrench_constraint=False).file.contact_qp() is None  # (no QP: no cone)


def test_from_zero_errors_the_unconstrained_law_walks_the_ground_gaits(tmp_path):
    """At speed and from zero initial errors the paper's law without the QP walks the same gaits on the
    ground alone: the wrench it needs stays (almost) inside the foot's bounds."""
    scn = load_scenario(SCENARIO_DIR / "ground_errors.yaml", initial__errors={},
                        controller__wrench_constraint=False)
    run_scenario(scn, out_dir=tmp_path, video=False, figures=False, progress=False, duration=4.0)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["stop_reason"] == "completed" and s["steps"] >= 12
    assert "contact_constraint_active_fraction" not in s  # no QP in this run
    assert s["stance_rotation_max"] <= 2e-3 and s["cop_margin_min_settled"] >= 0.01


def test_gait_check_of_the_family_checks_every_member(capsys):
    """`gait check` of a family file checks each member against its own settings; the shipped family holds
    every row, the 1 cm CoP bound where the optimizer imposes it (its 13 phase points); on the check's finer
    grid its 0.5 and 0.6 m/s members come to 9.2, 9.4 mm (reported: docs/ground.md, docs/gait.md)."""
    from contourwalk.app.cli import main

    rc = main(["gait", "check", "ground", "--config", str(GROUND_OPT)])
    out, err = capsys.readouterr()
    assert out.count("made for ") == 7
    assert rc == 0 and err.strip() == ""
    fine = [float(ln.split()[1]) for ln in out.splitlines() if ln.startswith("contact.cop_margin_min_fine")]
    assert len(fine) == 7 and sorted(fine)[:2] == pytest.approx([0.0092, 0.0094], abs=1e-4)


def test_the_small_foot_stands_and_steps_within_the_foot_bounds(tmp_path):
    """Issue 16's aim: the paper's scenario on a 0.22 x 0.12 m foot (scenarios/ground_small_foot.yaml, the
    family re-made for it). Its double support (lift-off near 1.0 s) and first two steps keep every foot
    bound of the issue: the measured CoP inside the sole (settled), rotation <= 10 mrad, slip <= 2 mm,
    friction <= mu."""
    scn = load_scenario(SCENARIO_DIR / "ground_small_foot.yaml")
    assert (scn.model.foot_length, scn.model.foot_width) == (0.22, 0.12)
    run_scenario(scn, out_dir=tmp_path, video=False, figures=False, progress=False, duration=1.9)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["stop_reason"] == "completed" and s["steps"] >= 2
    assert 0.9 <= s["double_support_time"] <= 1.0 and not s["lift_off_forced"]
    assert s["cop_margin_min_settled"] >= 0.0  # (the trailing foot's, docs/ground.md: 0.05 mm outside at 22 ms)
    assert s["stance_rotation_max"] <= 10e-3 and s["stance_slip_max"] <= 2e-3
    assert s["friction_ratio_max"] <= scn.model.friction


def test_gait_check_of_the_small_foot_family_holds(capsys):
    """`gait check ground_small`: each of its 7 members holds every residual and margin of the settings it
    was made with (controllers/gaits/optimize_ground_small.yaml, found beside the family)."""
    from contourwalk.app.cli import main

    rc = main(["gait", "check", "ground_small"])
    out, err = capsys.readouterr()
    assert out.count("made for ") == 7
    assert rc == 0 and err.strip() == "", out[-2000:]
