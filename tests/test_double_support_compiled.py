"""The double-support controller compiled (contourwalk.control.double_support.control,
contourwalk.control.two_foot_qp) against its specification: the split of DoubleSupportQP.solve (numpy's
SVD and pinv, the daqp bindings' own solve) on seeded states, the Jacobi SVD against numpy.linalg.svd,
the standing plan's polynomials against numpy.polynomial, and the trailing foot's measures (derived
after the run from the compiled loop's rows) against Support.measure at each step."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.control import two_foot_qp
from contourwalk.control.double_support import ROWS, feet_jacobian, polynomial
from contourwalk.hybrid.domains import DOUBLE_SUPPORT
from contourwalk.model.linalg import svd_columns

POLY = np.polynomial.polynomial


@pytest.mark.parametrize("shape, rank", [((12, 17), 12), ((6, 11), 6), ((5, 5), 5), ((12, 17), 11)])
def test_the_jacobi_svd_gives_numpys_singular_values_and_an_orthonormal_null_space(shape, rank):
    rng = np.random.default_rng(rank + shape[0])
    m, n = shape
    A = rng.normal(size=(m, rank)) @ rng.normal(size=(rank, n))
    A[-1] *= 0.02  # (a weak direction, as the pelvis' pitch between two flat feet)
    B, V, sigma, order = np.zeros((m, n)), np.zeros((n, n)), np.zeros(n), np.zeros(n, np.int64)
    for warm in (False, True, True):
        assert svd_columns(A, B, V, sigma, order, warm)
        np.testing.assert_allclose(sigma[order][:m], np.linalg.svd(A, compute_uv=False), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(V.T @ V, np.eye(n), atol=1e-13)
        np.testing.assert_allclose(A @ V, B, atol=1e-12)
        null = V[:, order[rank:]]
        assert null.shape[1] == 0 or np.max(np.abs(A @ null)) <= 1e-12 * np.linalg.norm(A)
        U = B[:, order[:rank]] / sigma[order[:rank]]
        np.testing.assert_allclose(U.T @ U, np.eye(rank), atol=1e-12)
        A = A + 1e-4 * rng.normal(size=A.shape) * (rank == min(m, n))  # (a nearby matrix for the warm start)


def test_the_plan_polynomials_are_numpys_to_the_bit():
    """polynomial() evaluates as standing.evaluate does (numpy's polyval of c and its derivatives)."""
    rng = np.random.default_rng(3)
    T = 0.77
    for k in (1, 2, 6, 16):
        c, out, scratch = rng.normal(size=k), np.zeros(3), np.zeros(k)
        for t in (-0.1, 0.0, 0.37, T, 0.9):
            polynomial(c, t, T, scratch, out)
            tc = min(max(t, 0.0), T)
            expected = [POLY.polyval(tc, c), POLY.polyval(tc, POLY.polyder(c)), POLY.polyval(tc, POLY.polyder(c, 2))]
            np.testing.assert_array_equal(out, expected)


def _spec(sim, ds, t):
    """DoubleSupportQP.solve's split at the simulation's state and time t (the outputs from the last compute)."""
    wk, qp = sim.ctrl.work, ds.qp
    Jc, dc = feet_jacobian(wk)
    M = np.zeros((sim.m.nv, sim.m.nv))
    mujoco.mj_fullM(sim.m, sim.d, M)
    loaded = t < ds.plan.t_lift - ds.plan.window
    rows = list(ROWS)
    return qp.solve(sim.d, Jc, dc, wk.A[6:][rows], wk.drift[rows], ds.v_pd.copy(), M, np.array(sim.d.qfrc_bias),
                    (qp.normal_min, qp.normal_min if loaded else 0.0), ds.trailing_max(t))


@pytest.mark.parametrize("seed", range(4))
def test_the_compiled_split_equals_its_specification_on_seeded_states(seed):
    """At seeded states near the standing pose (both feet flat) and times across double support (loaded,
    unloading, unloaded), the compiled controller's q̈, λ, the model's ÿ, whether the QP changed v and
    its slack equal DoubleSupportQP.solve's; with both stages (v kept and v changed) among them."""
    rng = np.random.default_rng(seed)
    scn = load_scenario(SCENARIO_DIR / "ground.yaml")
    sim = build_simulation(scn, duration=0.1)
    ds, q0 = sim.ctrl.double_support, sim.d.qpos.copy()
    for t in (0.0, 0.3, ds.plan.t_lift - 0.06, ds.unloaded_from + 0.005):
        sim.d.qpos[:] = q0
        sim.d.qpos[7:] += rng.normal(scale=2e-3, size=sim.m.nq - 7)  # (the hinges: the feet move a little)
        sim.d.qvel[:] = rng.normal(scale=0.02, size=sim.m.nv)
        mujoco.mj_forward(sim.m, sim.d)
        sim.ctrl.compute(t, sim.d)
        qacc, lam, ydd, active, slack = _spec(sim, ds, t)
        W = ds.qp.weight
        assert ds.qp.active == active
        assert ds.qp.slack == pytest.approx(slack, abs=1e-6 * W)
        np.testing.assert_allclose(ds.lam, lam, atol=1e-8 * W)
        np.testing.assert_allclose(sim.ctrl.work.qacc, qacc, atol=1e-7 * (1.0 + np.max(np.abs(qacc))))
        np.testing.assert_allclose(ds.compiled.ydd, ydd, atol=1e-7 * (1.0 + np.max(np.abs(ydd))))
        np.testing.assert_allclose(sim.ctrl.work.v[list(ROWS)], ydd, atol=1e-7 * (1.0 + np.max(np.abs(ydd))))
    assert ds.qp.calls == 4


def test_both_stages_of_the_split_are_held_to_the_specification():
    """From zero errors at rest v = v_PD (stage 1 alone); with the paper's errors the QP changes v (stage 2)."""
    for overrides, active in (({"initial__errors": {}}, False), ({}, True)):
        scn = load_scenario(SCENARIO_DIR / "ground.yaml", **overrides)
        sim = build_simulation(scn, duration=0.1)
        ds = sim.ctrl.double_support
        mujoco.mj_forward(sim.m, sim.d)
        sim.ctrl.compute(0.0, sim.d)
        qacc, lam, _, spec_active, _ = _spec(sim, ds, 0.0)
        assert ds.qp.active == spec_active == active
        np.testing.assert_allclose(ds.lam, lam, atol=1e-8 * ds.qp.weight)
        np.testing.assert_allclose(sim.ctrl.work.qacc, qacc, atol=1e-7 * (1.0 + np.max(np.abs(qacc))))


def test_the_trailing_foots_measures_from_the_loops_rows_equal_support_measure_at_each_step():
    """The trailing foot's slip, rotation, CoP margin, friction ratio and normal force while both feet
    stand, derived after the run from the compiled loop's rows, equal Support.measure of the data after
    each step (and the rows end at the lift-off)."""
    scn = load_scenario(SCENARIO_DIR / "ground.yaml")
    sim = build_simulation(scn, duration=0.9)
    measured = []

    def probe(s, row):
        if s.domain is DOUBLE_SUPPORT:
            measured.append(s.support.measure(s.d, "R"))

    sim.run(probe=probe)
    assert sim.stop_reason == "completed" and sim.lift_off_time is not None
    tr = sim.trailing
    n = len(tr.slip)
    assert n == round(sim.lift_off_time / sim.m.opt.timestep) - 1 == len(measured) - 1  # (not the lift-off row)
    for name in ("slip", "rotation", "cop_margin", "friction_ratio", "normal_force"):
        expected = np.array([m[name] for m in measured[:n]], float)
        np.testing.assert_allclose(getattr(tr, name), expected, rtol=1e-9, atol=1e-12, equal_nan=True)
    assert np.isfinite(tr.cop_margin).sum() > 0.9 * n  # (loaded most of the time: real numbers compared)


def test_a_split_whose_feet_constraints_lost_rank_fails_cleanly():
    """J_c of rank < 12 (the feet's constraints dependent): the split returns False with exit flag 0 and
    the controller raises LinAlgError naming it (the run then ends as a controller error), no division by zero."""
    scn = load_scenario(SCENARIO_DIR / "ground.yaml")
    sim = build_simulation(scn, duration=0.1)
    ds = sim.ctrl.double_support
    c = ds.compiled
    rng = np.random.default_rng(1)
    c.Jc[:] = 0.0
    c.Jc[:6] = rng.normal(size=(6, c.Jc.shape[1]))  # (one foot's rows only)
    assert not two_foot_qp.split(c.qp, c.Jc, c.dc, c.J, c.drift, c.v_pd, c.M6, sim.d.qfrc_bias, c.qacc, c.lam, c.ydd)
    assert c.qp.stats[0].exit_flag == 0 and "lost rank" in two_foot_qp.failure(0)
