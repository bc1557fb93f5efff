"""The walking pattern (eq. 9-10) and the gait optimizer (Sec. VI.A, Theorem 2).

The shipped gait (controllers/gaits/default.yaml) is checked as shipped; only one test runs the
optimizer, for a few iterations.  docs/gait.md explains the residuals and why theta_rh's row of
A3 is bounded rather than zero.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.app import cli
from contourwalk.config.errors import ConfigError
from contourwalk.config.gait_schema import OptimizerFile
from contourwalk.config.model_params import ModelParams
from contourwalk.config.names import OUTPUT_NAMES, TILT_ROWS
from contourwalk.control.bezier import Bezier
from contourwalk.control.gait import GAIT_DIR, MIRROR_ROW, Gait
from contourwalk.control.manifold import ManifoldEvaluator
from contourwalk.control.outputs import OutputFunction
from contourwalk.gaitopt.check import check
from contourwalk.gaitopt.constraints import Evaluator
from contourwalk.gaitopt.parametrization import Parametrization
from contourwalk.gaitopt.settings import (
    ABSORBED_ROWS,
    BOUNDED_ROWS,
    EXACT_ROWS,
    SAGITTAL_ROWS,
    load_settings,
    settings_biped,
)
from contourwalk.model.biped import other
from contourwalk.model.coords import MIRROR_SIGNS, q11_qadr
from contourwalk.model.impact import rigid_impact
from contourwalk.model.kinematics import Kinematics

DEFAULT = GAIT_DIR / "default.yaml"
CONFIG = GAIT_DIR / "optimize.yaml"


def optimize_main(argv) -> int:
    """``contourwalk gait optimize ARGV`` (a ConfigError propagates)."""
    return cli.cmd_gait_optimize(cli.parse_args(["gait", "optimize", *argv]))


def check_main(argv) -> int:
    """``contourwalk gait check ARGV`` (a ConfigError propagates)."""
    return cli.cmd_gait_check(cli.parse_args(["gait", "check", *argv]))


@pytest.fixture(scope="module")
def gait():
    return Gait.load(DEFAULT)


@pytest.fixture(scope="module")
def cfg():
    return load_settings(CONFIG)


@pytest.fixture(scope="module")
def rows(gait, cfg, biped):
    return {r.name: r for r in check(gait, cfg, biped)}


# ------------------------------------------------------------------ the shipped gait


def test_shipped_gait_passes_gait_check(capsys):
    assert check_main([str(DEFAULT)]) == 0
    out = capsys.readouterr().out
    assert "all residuals and margins hold" in out
    for name in ("A1[q9]", "A2[thetadot+/thetadot- - 1]", "A3[theta_rh]", "eq16.residual",
                 "contact.cop_margin_min", "impact.assumptions_hold"):
        assert name in out


def test_shipped_gait_is_for_this_model(gait, biped):
    assert gait.model_hash == biped.hash()
    assert gait.robot == biped.params.as_dict()
    assert gait.margins["A2[thetadot+/thetadot- - 1]"] <= 1e-8


def test_shipped_gait_a1_a3_residuals(rows, cfg):
    """A1, A2 and every A3 row of the paper's 9 outputs <= 1e-6, except theta_rh, which the impact
    cannot zero with a downward touchdown velocity (bounded, docs/gait.md)."""
    names = OUTPUT_NAMES
    for i, nm in enumerate(names):
        assert rows[f"A1[{nm}]"].value <= 1e-6, nm
    assert rows["A1[theta+ - theta0]"].value <= 1e-6
    assert rows["A2[thetadot+/thetadot- - 1]"].value <= 1e-6
    for i in EXACT_ROWS + ABSORBED_ROWS + SAGITTAL_ROWS:
        assert rows[f"A3[{names[i]}]"].value <= 1e-6, names[i]
    for i in BOUNDED_ROWS:
        assert rows[f"A3[{names[i]}]"].value <= cfg.constraints.bounded_max * (1 + 1e-6)
    for i in TILT_ROWS:  # MuJoCo's swing-foot tilt outputs, reported separately
        assert rows[f"A3[{names[i]}]"].value < 0.05
    assert rows["eq16.residual"].value <= 1e-8
    assert rows["touchdown.dz_sw/dtheta(theta*)"].value < 0


def test_shipped_gait_contact_and_limits(rows, cfg):
    assert rows["contact.normal_force_min"].ok and rows["contact.normal_force_min"].value > 0
    assert rows["contact.friction_ratio_max"].value <= 0.8
    assert rows["clearance.mid_step"].value >= 0.03
    assert rows["knee.min_flexion"].value >= cfg.constraints.knee_min
    assert rows["joint_limits.min_margin"].value >= cfg.constraints.joint_margin
    # support: held -> the centre of pressure is reported; with y_h = 0 it sits near the midline,
    # outside the 0.12 m wide foot centred 0.15 m to the side (docs/gait.md)
    assert rows["contact.cop_margin_min"].value < -0.05


# ------------------------------------------------------------------ hybrid invariance on the model


@pytest.mark.parametrize("stance, speed", [("L", 0.6), ("R", 0.3)])
def test_hybrid_invariance_through_the_impact_map(biped, gait, cfg, stance, speed):
    """A state on the zero-error manifold at theta* (ManifoldEvaluator), through the analytic rigid
    impact and the swap, lands on the next step's zero-error manifold (OutputFunction of the
    controller): every output and rate within 1e-6 relative, theta_rh's rate within its bound."""
    ev = ManifoldEvaluator(biped, gait)
    x_st = 1.234
    st = ev.state(stance, gait.theta_end, speed, 0.0, x_st=x_st)
    m = biped.model
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = st.qpos, st.qvel
    mujoco.mj_forward(m, d)
    kin = Kinematics(biped).update(d)
    out = OutputFunction(biped, gait.phis())
    out.bind(d)
    sd = (float(kin.points["hip"].p[0]), speed, 0.0)  # s_d(t) = x_h: y_0 = 0 before the impact
    y, yd, _, _ = out.evaluate(kin, stance, x_st, 0.0, sd)
    assert np.max(np.abs(y)) < 1e-9 and np.max(np.abs(yd)) < 1e-9 * speed + 1e-12
    new = other(stance)
    res = rigid_impact(biped, d, landing=new, kin=kin)
    assert res.normal_impulse > 0, res.violations
    assert res.old_stance_vz_min >= 0, res.violations  # the old stance foot lifts off
    assert res.assumptions_hold, res.violations
    sole = d.site_xpos[biped.sole[new]].copy()
    d.qvel[:] = res.qvel_post
    mujoco.mj_forward(m, d)
    kin.update(d)
    y, yd, _, _ = out.evaluate(kin, new, float(sole[0]), 0.0, sd)
    assert abs(out.theta - gait.theta0) < 1e-9
    bound = np.full(11, 1e-6 * speed)
    for i in BOUNDED_ROWS:
        bound[i] = cfg.constraints.bounded_max * speed * (1 + 1e-6)
    for i in TILT_ROWS:
        bound[i] = 0.05 * speed
    assert np.all(np.abs(y) <= 1e-9), y
    assert np.all(np.abs(yd) <= bound), (yd, bound)
    assert abs(out.theta_dot / speed - 1.0) < 1e-6  # A2


def test_parametrization_makes_the_exact_rows_exact_from_any_point(cfg):
    """The eliminations hold at the initial guess and at a perturbed one, before any optimization."""
    ev = Evaluator(cfg)
    par = Parametrization(cfg, ev.gait_model)
    x0 = par.initial()
    rng = np.random.default_rng(0)
    for x in (x0, x0 + rng.normal(0.0, 0.005, x0.shape)):
        g = par.gait(x)
        imp = ev.impact(g)
        assert np.max(np.abs(imp["A1"])) < 1e-10
        assert abs(imp["A2"]) < 1e-10
        assert np.max(np.abs(imp["A3"][list(EXACT_ROWS + ABSORBED_ROWS + SAGITTAL_ROWS)])) < 1e-10
        assert np.max(imp["eq16"]) < 1e-10


# ------------------------------------------------------------------ Bezier, eq. (9)-(10)


def test_bezier_derivatives_against_finite_differences():
    rng = np.random.default_rng(3)
    for M in (2, 5, 6, 7):
        bz = Bezier(rng.normal(size=(3, M + 1)), -0.12, 0.17)
        for th in np.linspace(-0.12, 0.17, 9):
            h = 1e-6  # central differences, error ~ h² (third derivative) / 6
            fd1 = (bz(th + h) - bz(th - h)) / (2 * h)
            fd2 = (bz.d(th + h) - bz.d(th - h)) / (2 * h)
            scale1 = np.max(np.abs(bz.d(th))) + 1.0
            scale2 = np.max(np.abs(bz.dd(th))) + 1.0
            assert np.allclose(bz.d(th), fd1, rtol=0, atol=1e-6 * scale1)
            assert np.allclose(bz.dd(th), fd2, rtol=0, atol=1e-6 * scale2)
            fd2b = (bz(th + 1e-4) - 2 * bz(th) + bz(th - 1e-4)) / 1e-8  # from phi itself
            assert np.allclose(bz.dd(th), fd2b, rtol=0, atol=1e-3 * scale2)
            assert np.allclose(bz.all(th)[1], bz.d(th))
        # end points: phi(theta_0) = a_0, phi(theta*) = a_M, phi' = M (a_1 - a_0) / span
        assert np.allclose(bz(-0.12), bz.a[:, 0]) and np.allclose(bz(0.17), bz.a[:, -1])
        assert np.allclose(bz.d(-0.12), M * (bz.a[:, 1] - bz.a[:, 0]) / 0.29)


def test_phi5_is_mirrored_between_stances(gait, biped):
    phL, phR = gait.phi("L"), gait.phi("R")
    for th in np.linspace(gait.theta0, gait.theta_end, 7):
        pl, pr = phL(th), phR(th)
        assert pr[MIRROR_ROW] == pytest.approx(-pl[MIRROR_ROW])
        keep = [i for i in range(7) if i != MIRROR_ROW]
        assert np.allclose(pr[keep], pl[keep])
        assert np.allclose(phR.d(th)[MIRROR_ROW], -phL.d(th)[MIRROR_ROW])
    # and the right-stance manifold configuration is the mirror image of the left one
    ev = ManifoldEvaluator(biped, gait)
    th = 0.3 * gait.theta0 + 0.7 * gait.theta_end
    qL = ev.configuration("L", th)[q11_qadr(biped, "L")]
    qR = ev.configuration("R", th)[q11_qadr(biped, "R")]
    assert np.allclose(qR, MIRROR_SIGNS * qL, atol=1e-12)


# ------------------------------------------------------------------ optimizer and command line


def test_config_file_holds_the_defaults(cfg):
    assert cfg.model_dump(exclude={"model"}) == OptimizerFile().model_dump(exclude={"model"})
    assert cfg.model in (None, ModelParams())  # (``model: {}``: the default model)


def test_short_optimization_run_shows_progress(tmp_path, capsys):
    yml = tmp_path / "opt.yaml"
    yml.write_text("name: quick\ngrid: 7\nsolver: {maxiter: 3}\n")
    out = tmp_path / "g.yaml"
    rc = optimize_main(["--config", str(yml), "--out", str(out)])
    text = capsys.readouterr().out
    assert "iter" in text and "worst viol." in text and "   3 " in text
    g = Gait.load(out)  # written atomically, loads back
    assert g.name == "quick" and g.order == 6
    cfg = load_settings(yml)  # the exit status is the verdict of `gait check` on the file written
    assert rc == (0 if all(r.ok for r in check(g, cfg, settings_biped(cfg))) else 1)
    assert g.margins["A1-A3 paper rows, exact (max)"] < 1e-8
    assert not list(tmp_path.glob(".g.yaml.*"))  # no temporary file left behind


def test_check_names_the_violated_residuals(capsys):
    rc = check_main([str(GAIT_DIR / "handmade.yaml")])
    assert rc == 1
    err = capsys.readouterr().err
    assert "violated" in err and "A2[thetadot+/thetadot- - 1]" in err


@pytest.mark.parametrize("text, msg", [
    (None, "file not found"),
    ("order: [6\n", "malformed YAML"),
    ("name: x\norder: 6\ntheta0: -0.1\ntheta_end: 0.1\nspeed: 3\n", "coefficients"),
])
def test_bad_gait_files_raise_config_error(tmp_path, text, msg):
    p = tmp_path / "bad.yaml"
    if text is not None:
        p.write_text(text)
    with pytest.raises(ConfigError, match=msg):
        check_main([str(p)])


@pytest.mark.parametrize("text, key", [
    ("orderr: 6\n", "orderr"),
    ("bounds: {theta0: [0.1, -0.1]}\n", "bounds.theta0"),
    ("bounds: {touchdown_slope: [-0.5, 0.1]}\n", "touchdown_slope"),
    ("model: {foot_size: 1}\n", "model.foot_size"),
    ("constraints: {clearance: -1}\n", "constraints.clearance"),
])
def test_bad_optimizer_config_raises_config_error(tmp_path, text, key):
    p = tmp_path / "opt.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        optimize_main(["--config", str(p), "--out", str(tmp_path / "g.yaml")])
    assert not (tmp_path / "g.yaml").exists()


@pytest.mark.parametrize("name", ["default", "ground"])
def test_the_optimizer_model_is_the_library(name):
    """The optimizer's model (GaitModel) computes what the library computes: its configurations are the
    manifold's (coords.inverse_map), its torques and ground wrench (written as u_g + θ̈ u_a + θ̇² u_b)
    equal ManifoldEvaluator.state's (StanceSolver and OutputFunction, sway included), and its affine
    impact map (used to eliminate A2/A3) predicts the rates of impact.rigid_impact."""
    cfg = load_settings(GAIT_DIR / ("optimize.yaml" if name == "default" else "optimize_ground.yaml"))
    b = settings_biped(cfg)
    g = Gait.load(GAIT_DIR / ("default.yaml" if name == "default" else "ground_0.40.yaml"))
    ev = Evaluator(cfg, b)
    man = ManifoldEvaluator(b, g)
    thd, thdd = 0.4, 0.03
    for s in (0.1, 0.5, 0.9):
        th = g.theta0 + s * g.step_length
        p, dp, ddp = g.phi("L").all(th)
        sg, dsg, ddsg = (float(x[0]) for x in g.sigma("L").all(th))
        q = ev.gait_model.configuration(th, -g.y_land, p, "L", sigma=sg)
        np.testing.assert_allclose(q, man.configuration("L", th, 0.0), atol=1e-12)
        pt = ev.gait_model.step_point(q, dp, ddp, "L", dsig=dsg, ddsig=ddsg)
        ref = man.state("L", th, thd, thdd, x_st=0.0)
        u = pt["u"][0] + thdd * pt["u"][1] + thd**2 * pt["u"][2]
        w = pt["wrench"][0] + thdd * pt["wrench"][1] + thd**2 * pt["wrench"][2]
        np.testing.assert_allclose(u, ref.u, rtol=1e-8, atol=1e-8)
        np.testing.assert_allclose(w, ref.wrench, rtol=1e-8, atol=1e-8)
    core = ev._impact_core(g)
    p, dp, _ = g.phi("L").all(g.theta_end)
    imp = ev.gait_model.impact_map(core["qstar"], "L")
    dpe = np.r_[dp[3:7], float(g.sigma("L").d(g.theta_end)[0])]
    np.testing.assert_allclose(imp["r0"] + imp["R"] @ dpe, core["rates"], rtol=1e-9, atol=1e-10)
