"""The compiled kernel against its specification, the reference classes.

* the controller (contourwalk.control.kernel) against Kinematics + OutputFunction + StanceSolver:
  u, y, ẏ, v, J, drift, q̈, the predicted wrench, the phase and cond([J_st; J_y]) on seeded states,
  for both stances, the contouring controller and the baseline;
* its walking pattern and linear solve against Bezier and numpy;
* a closed-loop run with the compiled controller against the same run with the reference one
  (which runs in Python between the compiled loop's steps);
* the C-API binding's checks, and the same kernel run as Python (NUMBA_DISABLE_JIT=1).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from contourwalk.controllers import make as make_controller

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import default_scenario_path, scenario_from_dict
from contourwalk.config.yamlio import load_yaml
from contourwalk.control.gait import GAIT_DIR, Gait
from contourwalk.control.trajectory import PaperTrajectory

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


def test_bezier_equals_the_reference_inside_and_beyond_the_step(gait):
    from contourwalk.control import kernel

    pat = kernel.pattern(gait.phis(), gait.sigmas() if gait.has_sway else None)
    val, d1, d2 = np.zeros(8), np.zeros(8), np.zeros(8)
    for k, stance in enumerate("LR"):
        bz, sg = gait.phi(stance), gait.sigma(stance)
        for theta in np.linspace(bz.theta0 - 0.05, bz.theta_end + 0.05, 11):
            kernel.bezier(pat.a[k], pat.theta0, pat.theta_end, theta, val, d1, d2, pat.basis)
            for got, want, sway in zip((val, d1, d2), bz.extended(theta), sg.extended(theta)):
                close(got[1:], want, f"phi at theta {theta:.3f}")
                close(got[:1], sway, f"sigma at theta {theta:.3f}")
        assert gait.has_sway == bool(np.any(pat.a[k, 0]))


def test_linear_solve_equals_numpy():
    from contourwalk.control import kernel

    rng = np.random.default_rng(4)
    for n in (6, 17):
        A, b = rng.normal(size=(n, n)), rng.normal(size=n)
        x, LU, piv = np.zeros(n), np.zeros((n, n)), np.zeros(n, dtype=np.int64)
        assert kernel.solve(A, b, x, LU, piv)
        assert np.allclose(x, np.linalg.solve(A, b), rtol=1e-12, atol=1e-12)
    A[3] = 0.0
    assert not kernel.solve(A, b, x, LU, piv)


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


def test_contacts_read_through_the_c_api_equal_the_bindings():
    """The compiled loop's contact scan (d->ncon, d->contact at the offsets found at import) gives
    the bindings' own contacts and mj_contactForce sums, step by step through touchdowns."""
    from contourwalk.control import kernel
    from contourwalk.hybrid import flow

    sim = build_simulation(scenario_from_dict(paper_data(duration=2.0), "c.yaml"))
    m, d, b = sim.m, sim.d, sim.plant
    dat, rb, f = kernel.bind(m, d), kernel.robot(b), np.zeros(6)
    checked = 0

    def probe(sim, i):
        nonlocal checked
        st = sim.stance
        sw = "R" if st == "L" else "L"
        wrench = np.zeros(6)
        swing = flow.foot_contacts(dat, rb, "LR".index(st), wrench)
        want_sw, want = 0.0, np.zeros(6)
        p = d.site_xpos[b.sole[st]]
        for k in range(d.ncon):
            g1, g2 = d.contact.geom[k]
            mujoco.mj_contactForce(m, d, k, f)
            R = d.contact.frame[k].reshape(3, 3)
            sgn = 1.0 if g2 in (b.foot_geom[st], b.foot_geom[sw]) else -1.0
            if b.foot_geom[sw] in (g1, g2):
                want_sw += f[0]
            elif b.foot_geom[st] in (g1, g2):
                F = sgn * R.T @ f[:3]
                want += np.r_[F, sgn * R.T @ f[3:] + np.cross(d.contact.pos[k] - p, F)]
        assert swing == pytest.approx(want_sw, rel=1e-12, abs=1e-12)
        assert np.allclose(wrench, want, rtol=1e-12, atol=1e-9)
        checked += d.ncon > 0

    sim.run(probe=probe)
    assert sim.stop_reason == "completed", sim.stop_message
    assert checked > 1000 and len(sim.impacts) >= 1


def test_a_layout_that_does_not_fit_fails_loudly_naming_the_version():
    import mujoco as mj

    from contourwalk.model import mjapi

    mjapi.check_layout(mjapi.LAYOUT)
    for k, shift in ((0, 4), (1, 8), (2, 8), (4, 4)):
        wrong = mjapi.LAYOUT.copy()
        wrong[k] += shift
        with pytest.raises(mjapi.BindingError, match=f"MuJoCo {mj.__version__}"):
            mjapi.check_layout(wrong)


def test_the_kernel_runs_as_python_with_numba_disabled(tmp_path):
    """NUMBA_DISABLE_JIT=1 (for debugging): the same code as Python gives the same run."""
    import json
    import os
    import subprocess
    import sys

    script = (
        "import json, sys, numpy as np\n"
        "from contourwalk.app.runner import build_simulation\n"
        "from contourwalk.app.scenario import scenario_from_dict\n"
        f"data = {json.dumps(paper_data(duration=0.05))!r}\n"
        "sim = build_simulation(scenario_from_dict(json.loads(data), 'j.yaml')).run()\n"
        "np.save(sys.argv[1], sim.log.state[:sim.log.n])\n"
        "import numba; print(numba.config.DISABLE_JIT, sim.stop_reason)\n")
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    path = tmp_path / "state.npy"
    res = subprocess.run([sys.executable, "-c", script, str(path)], env=env, capture_output=True, text=True,
                         timeout=600, check=False)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == ["1", "completed"]
    sim = build_simulation(scenario_from_dict(paper_data(duration=0.05), "j.yaml")).run()  # compiled, here
    out = {"0": sim.log.state[:sim.log.n], "1": np.load(path)}
    assert out["0"].shape == out["1"].shape == (50, out["0"].shape[1])
    scale = np.maximum(np.abs(out["1"]).max(axis=0), 1.0)  # (compiled and interpreted arithmetic round apart)
    assert np.all(np.abs(out["0"] - out["1"]).max(axis=0) <= 1e-9 * scale)
