"""The compiled kernel against an independent specification.

* the controller (contourwalk.control.kernel) on seeded states, both stances, the contouring
  controller and the baseline: its command against eq. (13) written out, its stance solve (q̈, u,
  the predicted wrench, cond) against numpy.linalg with MuJoCo's own Jacobians (mj_jacSite,
  mj_jacBody, mj_jacDot) and mass matrix; its outputs' Jacobians and drifts are held to finite
  differences in test_outputs.py;
* the walking pattern (eq. 9) against de Casteljau's algorithm and finite differences, inside and
  beyond the step; the linear solve and the condition number against numpy.linalg;
* the contact scan against the bindings' own contacts, the C-API binding's checks, and the same
  kernel run as Python (NUMBA_DISABLE_JIT=1).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from contourwalk.controllers import make as make_controller

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import default_scenario_path, scenario_from_dict
from contourwalk.config.yamlio import load_yaml
from contourwalk.control.bezier import Bezier
from contourwalk.control.gait import GAIT_DIR, Gait
from contourwalk.control.trajectory import PaperTrajectory
from contourwalk.model.linalg import condition_number, jacobi_condition_number, solve

RTOL = 1e-9


@pytest.fixture(scope="module", params=["paper", "sway"])
def gait(request):
    """The hand-made gait, and the same with a lateral sway sigma(theta) (the contour row y_h - sigma)."""
    g = Gait.load(GAIT_DIR / "handmade.yaml")
    if request.param == "sway":
        g.sway = 0.03 * np.sin(np.linspace(0.0, np.pi, g.order + 1)) - 0.004
    return g


def close(a, b, what, rtol=RTOL):
    a, b = np.asarray(a, float), np.asarray(b, float)
    err = np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))
    assert err <= rtol, f"{what}: relative difference {err:.2e}"


def stance_jacobian(biped, d, stance):
    """The stance foot's 6 x nv Jacobian at its sole [translation; rotation] and J̇ q̇, from the bindings."""
    m, site, body = biped.model, biped.sole[stance], biped.foot[stance]
    Jp, Jr, Jpd, Jrd = (np.zeros((3, m.nv)) for _ in range(4))
    mujoco.mj_jacSite(m, d, Jp, None, site)
    mujoco.mj_jacBody(m, d, None, Jr, body)
    mujoco.mj_jacDot(m, d, Jpd, Jrd, d.site_xpos[site], body)
    return np.vstack([Jp, Jr]), np.r_[Jpd @ d.qvel, Jrd @ d.qvel]


@pytest.mark.parametrize("kind", ["contouring", "baseline"])
def test_controller_against_eq_12_13_with_numpy(biped, gait, kind, random_states):
    """v = -Kp (y - y_ref) - Kd ẏ; [J_st; J_y] q̈ = [-J̇_st q̇; v - drift]; M q̈ + bias = [0; u] + J_stᵀ λ."""
    s_d = PaperTrajectory()
    ctrl = make_controller(kind, biped, gait, s_d, check_condition_every=1)
    m = biped.model
    d = mujoco.MjData(m)
    M = np.zeros((m.nv, m.nv))
    rng = np.random.default_rng(7)
    for k, (stance, qpos, qvel) in enumerate(random_states(12, seed=11)):
        d.qpos[:], d.qvel[:] = qpos, qvel
        mujoco.mj_forward(m, d)
        # theta = x_h - x_st over and beyond the step (-0.091 .. 0.159 m): phi continued past its ends
        x_st = float(d.site_xpos[biped.site_hip][0]) - rng.uniform(-0.15, 0.25)
        y_st = float(d.site_xpos[biped.sole[stance]][1])
        t = rng.uniform(0.0, 10.0)
        ctrl.set_stance(stance, x_st, y_st, t)
        u = ctrl.compute(t, d).copy()
        dg = ctrl.diagnostics
        c = ctrl.terms
        v = -c.kp * (dg.y - c.y_ref) - c.kd * dg.ydot  # eq. (13)
        close(dg.v, v, f"state {k}: v")
        Jst, dst = stance_jacobian(biped, d, stance)
        A = np.vstack([Jst, dg.J])
        qacc = np.linalg.solve(A, np.r_[-dst, v - dg.drift])  # eq. (12)
        mujoco.mj_fullM(m, d, M)
        tau = M @ qacc + d.qfrc_bias
        lam = np.linalg.solve(Jst[:, :6].T, tau[:6])
        close(dg.qacc, qacc, f"state {k}: qacc")
        close(dg.wrench, lam, f"state {k}: wrench")
        close(u, tau[6:] - Jst[:, 6:].T @ lam, f"state {k}: u")
        assert dg.condition == pytest.approx(np.linalg.cond(A), rel=1e-9)
        assert dg.theta == pytest.approx(d.site_xpos[biped.site_hip][0] - x_st, abs=1e-15)
        assert dg.theta_dot == pytest.approx(d.qvel[0], abs=1e-15)


def de_casteljau(a: np.ndarray, s: float) -> np.ndarray:
    """The Bezier curve with control points a (n, M+1) at s by repeated linear interpolation."""
    b = np.array(a, dtype=float)
    while b.shape[1] > 1:
        b = (1.0 - s) * b[:, :-1] + s * b[:, 1:]
    return b[:, 0]


def test_bezier_against_de_casteljau_inside_and_beyond_the_step(gait):
    """phi, phi', phi'' (eq. 9) against de Casteljau's algorithm and its finite differences; beyond
    [theta0, theta*] the pattern continues along its end tangent (phi'' = 0)."""
    bz = gait.phi("R")
    curve = lambda th: de_casteljau(bz.a, (th - bz.theta0) / bz.span)
    h1, h2 = 1e-5, 1e-4  # (central differences: truncation ~h², rounding ~1e-16 / h^order)
    for theta in np.linspace(bz.theta0 + 0.01, bz.theta_end - 0.01, 9):
        val, d1, d2 = bz.all(theta)
        close(val, curve(theta), "phi", 1e-13)
        close(d1, (curve(theta + h1) - curve(theta - h1)) / (2 * h1), "phi'", 1e-8)
        close(d2, (curve(theta + h2) - 2 * curve(theta) + curve(theta - h2)) / h2**2, "phi''", 1e-6)
        for got, want in zip(bz.extended(theta), (val, d1, d2)):
            assert np.array_equal(got, want)
    for edge, past in ((bz.theta0, -0.05), (bz.theta_end, 0.05)):
        val, d1, d2 = bz.extended(edge + past)
        e_val, e_d1, _ = bz.all(edge)
        close(val, e_val + e_d1 * past, "phi beyond the step", 1e-13)
        close(d1, e_d1, "phi' beyond the step", 1e-13)
        assert not np.any(d2)
    sway = Bezier(gait.sway[None, :], gait.theta0, gait.theta_end)
    close(sway(0.01), de_casteljau(sway.a, (0.01 - gait.theta0) / sway.span), "sigma", 1e-13)


def test_linear_solve_and_condition_number_equal_numpy():
    rng = np.random.default_rng(4)
    for n in (6, 17):
        A, b = rng.normal(size=(n, n)), rng.normal(size=n)
        x, LU, piv, v = np.zeros(n), np.zeros((n, n)), np.zeros(n, dtype=np.int64), np.zeros((3, n))
        assert solve(A, b, x, LU, piv)
        assert np.allclose(x, np.linalg.solve(A, b), rtol=1e-12, atol=1e-12)
        assert condition_number(A, LU, v) == pytest.approx(np.linalg.cond(A), rel=1e-10)
    A[3] = 0.0
    assert not solve(A, b, x, LU, piv)
    assert condition_number(A, LU, v) > 1e15  # (singular: inf, or about 1/eps from rounding)


def test_condition_number_at_known_singular_values():
    """A = Q1 diag(s) Q2 with orthogonal Q1, Q2: cond = s_max / s_min exactly.  The documented
    accuracy: 2e-10 relative at every size, from AᵀA's eigenvalues up to 1e3 (eps·cond²) and from the
    Jacobi SVD beyond (eps·cond), which equals numpy's there."""
    rng = np.random.default_rng(5)
    n = 17
    Q1, Q2 = np.linalg.qr(rng.normal(size=(n, n)))[0], np.linalg.qr(rng.normal(size=(n, n)))[0]
    LU, U, v = np.zeros((n, n)), np.zeros((n, n)), np.zeros((3, n))
    for cond in (1.0, 30.0, 999.0, 1.001e3, 1e4, 1e5):
        s = np.logspace(0.0, np.log10(cond), n)
        rng.shuffle(s)
        A = Q1 @ np.diag(s) @ Q2
        assert condition_number(A, LU, v) == pytest.approx(cond, rel=2e-10), cond
        assert jacobi_condition_number(A, U) == pytest.approx(np.linalg.cond(A), rel=1e-10), cond


def paper_data(**changes):
    data = load_yaml(default_scenario_path())
    data["gait"] = "handmade"
    data.update(changes)
    return data


def test_contacts_read_through_the_c_api_equal_the_bindings():
    """The compiled loop's contact scan (d->ncon, d->contact at the offsets found at import) gives
    the bindings' own contacts and mj_contactForce sums, step by step through touchdowns."""
    from contourwalk.hybrid import flow
    from contourwalk.model.kinematics import bind, robot

    sim = build_simulation(scenario_from_dict(paper_data(duration=2.0), "c.yaml"))
    m, d, b = sim.m, sim.d, sim.plant
    dat, rb, f = bind(m, d), robot(b), np.zeros(6)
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


def test_the_loop_is_compiled_without_reference_counting():
    """flow.advance and the controller's pieces are compiled with Numba's runtime off (docs/kernel.md, "No
    reference counting in the loop"), and the flag does what the loop relies on in this Numba: a view costs no
    reference count, an allocation does not compile."""
    from typing import NamedTuple

    import numba
    from numba import njit

    from contourwalk.config.jitopts import nrt_option_known
    from contourwalk.control.dynamics import stance_solve
    from contourwalk.control.outputs import outputs
    from contourwalk.hybrid import flow
    from contourwalk.model.kinematics import kinematics

    if not nrt_option_known():  # contourwalk.config.jitopts: the loop then runs reference-counted
        pytest.skip(f"Numba {numba.__version__} has no _nrt option: the loop compiles with reference counting")
    for f in (flow.advance, kinematics, outputs, stance_solve):
        assert f.targetoptions.get("_nrt") is False, f.__name__

    class Pair(NamedTuple):
        a: np.ndarray
        b: np.ndarray

    @njit
    def copy_row(dst, src):
        for i in range(dst.shape[0]):
            dst[i] = src[i]

    def rows(p, i):
        copy_row(p.a[i], p.b[i])  # two views, passed to a function that is not inlined

    counted, uncounted = njit(rows), njit(_nrt=False)(rows)
    for f in (counted, uncounted):
        p = Pair(np.zeros((3, 4)), np.arange(12.0).reshape(3, 4))
        f(p, 1)
        assert p.a[1].tolist() == [4.0, 5.0, 6.0, 7.0] and not p.a[[0, 2]].any()
    assert "NRT_incref" in counted.inspect_asm(counted.signatures[0])  # (what the runtime costs a view)
    assert "NRT_incref" not in uncounted.inspect_asm(uncounted.signatures[0])

    @njit(_nrt=False)
    def allocates(n):
        return np.zeros(n).sum()

    with pytest.raises(numba.core.errors.NumbaError):
        allocates(3)


def test_the_loop_options_fall_back_where_numba_lacks_the_private_flag():
    """contourwalk.config.jitopts: ``_nrt`` is a private Numba option; without it the loop still compiles
    (reference-counted), the same code with the cache on."""
    from numba import njit

    from contourwalk.config.jitopts import LOOP, loop_options, nrt_option_known

    assert loop_options(known=False) == {"cache": True}
    assert loop_options(known=True) == {"cache": True, "_nrt": False}
    assert LOOP == loop_options(nrt_option_known())

    def twice(a):
        for i in range(a.shape[0]):
            a[i] *= 2.0

    opts = {k: v for k, v in loop_options(known=False).items() if k != "cache"}
    a = np.arange(3.0)
    njit(**opts)(twice)(a)
    assert a.tolist() == [0.0, 2.0, 4.0]
