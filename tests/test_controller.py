"""The controller against MuJoCo's physics (issue: the contouring controller as MuJoCo's brain).

One full run of the shipped paper scenario (15 s, support: held, no video) is shared by the
tests of this module; each test reads what MuJoCo did from its log and summary.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from contourwalk.app.runner import run_scenario
from contourwalk.app.scenario import default_scenario_path, load_scenario, scenario_from_dict
from contourwalk.config.errors import ConfigError
from contourwalk.config.yamlio import load_yaml


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    scn = load_scenario(default_scenario_path())
    res = run_scenario(scn, out_dir=out, video=False, progress=False)
    log = dict(np.load(out / "log.npz"))
    summary = json.loads((out / "summary.json").read_text())
    return res, log, summary


def test_paper_scenario_walks(paper):
    res, _, s = paper
    assert s["stop_reason"] == "completed", s["stop_message"]
    assert not s["fell"]
    assert s["sim_time"] >= 15.0 - 1e-6
    assert s["steps"] >= 20
    for key in ("scenario", "support", "sim_time", "wall_time", "steps", "fell", "stop_reason",
                "contour_error_initial", "contour_error_max_last_5s", "position_error_initial",
                "position_error_max_last_5s", "pattern_error_max_last_5s", "output_decay_rate",
                "lyapunov_post_impact", "linearization_residual_median", "impact_velocity_rel_error",
                "stance_slip_max", "stance_rotation_max", "cop_margin_min", "friction_ratio_max"):
        assert key in s, key
    for name in ("contour.png", "position.png", "pattern.png"):
        assert (res.out_dir / name).stat().st_size > 10_000


def test_linearization_residual(paper):
    """In held stance, away from impacts, ÿ from MuJoCo's qacc equals v (median ≤ 1 %)."""
    _, log, s = paper
    t = log["time"]
    near = np.zeros(len(t), bool)
    for ti in log["impact_t"]:
        near |= (t >= ti) & (t < ti + 0.1)
    r = np.linalg.norm(log["ydd"] - log["v"], axis=1) / np.maximum(np.linalg.norm(log["v"], axis=1), 1.0)
    assert np.median(r[~near]) <= 0.01
    assert s["linearization_residual_median"] == pytest.approx(np.median(r[~near]), rel=1e-9)


def test_exponential_convergence(paper):
    _, log, s = paper
    t, y = log["time"], log["y"]
    within_1s = t <= 1.0
    for col, name in ((1, "contour"), (0, "position")):
        e0 = abs(y[0, col])
        assert e0 > 0.005, f"{name} error must start non-zero"
        # below 1 % of the initial value within 1 s ...
        assert np.any(np.abs(y[within_1s, col]) < 0.01 * e0), name
        # ... and below 2 mm over the last 5 s
        assert np.max(np.abs(y[t >= t[-1] - 5.0, col])) < 2e-3, name
    assert s["contour_error_max_last_5s"] < 2e-3
    assert s["position_error_max_last_5s"] < 2e-3


def test_pattern_error_small_between_impacts(paper):
    _, log, s = paper
    t, y = log["time"], log["y"]
    near = np.zeros(len(t), bool)
    for ti in log["impact_t"]:
        near |= (t >= ti) & (t < ti + 0.1)
    settled = (t > 1.0) & ~near
    assert np.max(np.abs(y[settled, 2:9])) < 0.01
    assert s["pattern_error_max_last_5s"] < 0.01


def test_decay_rate_matches_designed_poles(paper):
    """The first step's ‖y‖ decays like the double pole at -29 rad/s (within 30 %)."""
    _, _, s = paper
    assert s["output_decay_rate"] == pytest.approx(29.0, rel=0.30)


def test_lyapunov_decreases_to_a_floor(paper):
    """V = xᵀWx at each step's start decreases until it reaches a floor (eq. 26-29)."""
    _, _, s = paper
    V = np.array(s["lyapunov_post_impact"])
    floor = np.median(V[-5:])
    assert V[0] > 10 * floor, (V[0], floor)
    above = np.nonzero(V > 2 * floor)[0]
    # while above twice the floor, every step lowers V
    for k in above:
        if k + 1 < len(V):
            assert V[k + 1] < V[k], (k, V[k], V[k + 1])
    assert np.all(V[len(above):] < 20 * floor)


def test_contact_support_reports_where_the_foot_fails(tmp_path):
    """With contacts alone, the unconstrained paper law and the default feet (centred under the ankle), the needed centre of
    pressure lies at the midline, 0.15 m inside the stance ankle, outside a 0.12 m wide foot:
    the summary must say so (negative cop_margin_min) and the run must not claim a clean walk."""
    data = load_yaml(default_scenario_path())
    data["support"] = "contact"
    data["duration"] = 2.0
    data["controller"]["wrench_constraint"] = False  # the paper's unconstrained law on the paper's gait
    scn = scenario_from_dict(data, "paper-contact.yaml")
    run_scenario(scn, out_dir=tmp_path, video=False, progress=False, figures=False)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["support"] == "contact"
    # the wrench the controller needs puts the CoP > 5 cm outside the sole, at every step ...
    assert s["cop_margin_needed_min"] < -0.05
    assert s["cop_needed_outside_fraction"] == 1.0
    # ... so contacts alone cannot hold the foot: the run ends (the foot rolls) within the 2 s
    assert s["stop_reason"] in ("diverged", "fell", "singular_decoupling")
    assert s["sim_time"] < 2.0


def test_zero_order_hold_control_rate(tmp_path):
    data = load_yaml(default_scenario_path())
    data["duration"] = 2.5
    data["controller"]["control_dt"] = 0.002  # every second physics step (timestep 1 ms)
    scn = scenario_from_dict(data, "zoh.yaml")
    res = run_scenario(scn, out_dir=tmp_path, video=False, progress=False, figures=False)
    assert res.summary["stop_reason"] == "completed"
    assert res.summary["control_dt"] == pytest.approx(0.002)
    u = np.load(tmp_path / "log.npz")["u"]
    # the torque is held over pairs of steps
    assert np.array_equal(u[0], u[1]) and not np.array_equal(u[1], u[2])


@pytest.mark.parametrize("sd, msg", [
    ({"type": "constant", "v": -0.1}, "monotonically increasing"),
    ({"type": "periodic", "v": 0.1, "amplitude": 0.3, "period": 2.0}, "monotonically increasing"),
    ({"type": "paper", "v": 0.1}, "monotonically increasing"),
    ({"type": "spline"}, "expected one of"),
    ({"type": "constant", "v": 0.4, "code": "import os"}, "unknown key"),
])
def test_bad_s_d_is_refused(sd, msg):
    data = load_yaml(default_scenario_path())
    data["s_d"] = sd
    with pytest.raises(ConfigError, match=msg):
        scenario_from_dict(data, "bad.yaml")


def test_pattern_continues_linearly_beyond_the_step():
    """Outside [theta0, theta*] the tracked pattern is phi continued along its end tangents (C¹)."""
    from contourwalk.control.gait import Gait, resolve_gait_path

    g = Gait.load(resolve_gait_path("default"))
    bz = g.phi("L")
    for edge, sgn in ((g.theta_end, 1.0), (g.theta0, -1.0)):
        p, dp, _ = bz.all(edge)
        for h in (1e-6, 0.02):
            pe, dpe, ddpe = bz.extended(edge + sgn * h)
            assert np.allclose(pe, p + dp * sgn * h, atol=1e-12)
            assert np.allclose(dpe, dp) and np.all(ddpe == 0)
    inside = 0.5 * (g.theta0 + g.theta_end)
    assert all(np.array_equal(a, b) for a, b in zip(bz.extended(inside), bz.all(inside)))
    # z_sw keeps descending past theta*, where the polynomial itself turns back up
    assert bz.extended(g.theta_end + 0.03)[0][5] < 0 < bz(g.theta_end + 0.03)[5]


@pytest.mark.parametrize("scale", [0.8, 1.15])
def test_walks_with_a_model_mismatch(tmp_path, scale):
    """The controller's model with all link masses off by -20 % / +15 %: it still walks (the
    steady output errors the mismatch leaves are then a few mm, not zero)."""
    data = load_yaml(default_scenario_path())
    data["duration"] = 6.0
    data["controller"]["model_mass_scale"] = scale
    res = run_scenario(scenario_from_dict(data, "mismatch.yaml"), out_dir=tmp_path, video=False,
                       progress=False, figures=False, log=False)
    s = res.summary
    assert s["stop_reason"] == "completed", s["stop_message"]
    assert s["steps"] >= 6
    assert s["contour_error_max_last_5s"] < 0.005
