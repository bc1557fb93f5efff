"""The fast paths of the control loop against their reference implementations.

* the controller (contourwalk.fastpath) against Kinematics + OutputFunction + StanceSolver:
  u, y, ẏ, v, J, drift, q̈, the predicted wrench, the phase and cond([J_st; J_y]) on seeded states,
  for both stances, the contouring controller and the baseline (its own command);
* a closed-loop run with the fast controller against the same run with the reference one.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from contourwalk.controllers import make as make_controller

from contourwalk.gait import GAIT_DIR, Gait
from contourwalk.runner import build_simulation
from contourwalk.scenario import default_scenario_path, scenario_from_dict
from contourwalk.trajectory import PaperTrajectory
from contourwalk.yamlio import load_yaml

RTOL = 1e-9


@pytest.fixture(scope="module", params=["paper", "sway"])
def gait(request):
    """The hand-made gait, and the same with a lateral sway sigma(theta) (the contour row y_h - sigma)."""
    g = Gait.load(GAIT_DIR / "handmade.yaml")
    if request.param == "sway":
        g.sway = 0.03 * np.sin(np.linspace(0.0, np.pi, g.order + 1)) - 0.004
    return g


def close(a, b, what):
    a, b = np.asarray(a, float), np.asarray(b, float)
    err = np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))
    assert err <= RTOL, f"{what}: relative difference {err:.2e}"


@pytest.mark.parametrize("kind", ["contouring", "baseline"])
def test_fast_controller_equals_reference_on_seeded_states(biped, gait, kind, random_states):
    s_d = PaperTrajectory()
    fast = make_controller(kind, biped, gait, s_d, check_condition_every=1)
    ref = make_controller(kind, biped, gait, s_d, check_condition_every=1, reference=True)
    d = mujoco.MjData(biped.model)
    rng = np.random.default_rng(7)
    bitwise = 0  # states where the two give bit-identical u
    for k, (stance, qpos, qvel) in enumerate(random_states(12, seed=11)):
        d.qpos[:], d.qvel[:] = qpos, qvel
        mujoco.mj_forward(biped.model, d)
        # theta = x_h - x_st over and beyond the step (-0.091 .. 0.159 m): phi continued past its ends
        x_st = float(d.site_xpos[biped.site_hip][0]) - rng.uniform(-0.15, 0.25)
        y_st = float(d.site_xpos[biped.sole[stance]][1])
        t = rng.uniform(0.0, 10.0)
        for c in (fast, ref):
            c.set_stance(stance, x_st, y_st, t)
        u_ref = ref.compute(t, d).copy()
        dr = ref.diagnostics
        r = {n: np.copy(getattr(dr, n)) for n in ("y", "ydot", "v", "J", "drift", "qacc", "wrench")}
        u_fast = fast.compute(t, d)
        df = fast.diagnostics
        close(u_fast, u_ref, f"state {k}: u")
        bitwise += np.array_equal(u_fast, u_ref)
        for n, val in r.items():
            close(getattr(df, n), val, f"state {k}: {n}")
        assert df.theta == pytest.approx(dr.theta, abs=1e-12)
        assert df.theta_dot == pytest.approx(dr.theta_dot, abs=1e-12)
        assert df.condition == pytest.approx(dr.condition, rel=1e-9)
    assert bitwise < 12  # two computations, not one path twice: equal to RTOL, not bit for bit


def test_power_basis_equals_bernstein(gait):
    from contourwalk.fastpath import power_basis

    for stance in ("L", "R"):
        bz = gait.phi(stance)
        P = power_basis(bz)
        for theta in np.linspace(bz.theta0 - 0.05, bz.theta_end + 0.05, 7):
            s = bz.s(theta)
            ph = P @ s ** np.arange(bz.M + 1)
            close(ph, np.concatenate(bz.all(theta)), f"phi at theta {theta:.3f}")


def paper_data(**changes):
    data = load_yaml(default_scenario_path())
    data["gait"] = "handmade"
    data.update(changes)
    return data


def test_closed_loop_fast_equals_reference():
    """The same run with the fast and the reference controller: the same log (to rounding)."""
    logs = []
    for reference in (False, True):
        sim = build_simulation(scenario_from_dict(paper_data(duration=0.8), "c.yaml"))
        sim.ctrl.reference = reference
        sim.run()
        assert sim.stop_reason == "completed"
        logs.append(sim.log.arrays())
    fast, ref = logs
    assert fast.keys() == ref.keys()
    for name in ("qpos", "qvel", "u", "y", "ydot", "v", "theta", "z_sw", "swing_force"):
        assert np.allclose(fast[name], ref[name], rtol=1e-7, atol=1e-9), name
    # the stance foot's total wrench as tightly; its split between the contacts and the weld is
    # MuJoCo's solver's, to its tolerance: 1e-9 of the wrench's scale (2 kN)
    total = {k: log["wrench"] + log["weld_wrench"] for k, log in (("fast", fast), ("ref", ref))}
    assert np.allclose(total["fast"], total["ref"], rtol=1e-7, atol=1e-9)
    scale = np.max(np.abs(ref["wrench"]))
    assert np.allclose(fast["wrench"], ref["wrench"], rtol=1e-7, atol=1e-9 * scale)
    assert np.array_equal(fast["stance"], ref["stance"])


def test_gather_equals_direct_reads_and_falls_back(biped):
    """Gather's one fancy index over MjData's buffer copies exactly the requested elements, in
    request order, after the state changes too; other arrays take the slow path."""
    from contourwalk.gather import Gather

    m = biped.model
    d = mujoco.MjData(m)
    fields = {"q": (d.qpos, [3, 0, 7]), "x": (d.site_xpos, [5, 1]), "f": (d.cfrc_ext, [6 * 4 + 2]),
              "R": (d.xmat, list(range(9, 18)))}
    g = Gather(d, fields)
    assert g.fast and g.size == 15
    rng = np.random.default_rng(3)
    for _ in range(3):
        d.qpos[7:] = rng.uniform(-0.3, 0.3, m.nq - 7)
        mujoco.mj_forward(m, d)
        mujoco.mj_rnePostConstraint(m, d)
        out = np.empty(g.size)
        g(out)
        for name, (arr, idx) in fields.items():
            assert np.array_equal(out[g.cols[name]], arr.reshape(-1)[idx]), name
    other = np.arange(5)  # not a float64 array of MjData: copied field by field
    g2 = Gather(d, {"q": (d.qpos, [1]), "o": (other, [4, 2])})
    assert not g2.fast
    out = np.empty(3)
    g2(out)
    assert out.tolist() == [d.qpos[1], 4.0, 2.0]
