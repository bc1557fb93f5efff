"""The contact QP compiled (contourwalk.control.wrench_qp, daqp_solver) against its specification:
WrenchConstraint.project (numpy + the daqp bindings' own solve).

* the binding: daqp_solver.solve equals daqp.solve on seeded dense QPs; a struct layout that does not
  fit fails at the check, naming daqp's version; the same binding through ctypes (NUMBA_DISABLE_JIT=1);
* the builder: the compiled project() gives WrenchConstraint.project's v, violation and slack on seeded
  states of the ground gait, and its v's wrench honours every bound;
* the loop: a ground run with the compiled QP (the compiled loop) equals the same run with the
  Python QP (the controller in Python between the compiled loop's parts), to rounding.
"""

from __future__ import annotations

import os
import subprocess
import sys

import daqp
import numpy as np
import pytest
from contourwalk.controllers.contouring import ContouringController
from test_ground import controller_at

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.control import daqp_solver, wrench_qp
from contourwalk.control.gait import GAIT_DIR, Gait
from contourwalk.gaitopt.settings import load_settings, settings_biped


def random_qp(rng, n, m_rows, ms):
    """An SPD H, f, m_rows constraint rows of A, ms simple bounds; some bounds absent, some equalities."""
    B = rng.normal(size=(n, n))
    H = B @ B.T + 0.5 * np.eye(n)
    f = rng.normal(size=n)
    A = rng.normal(size=(m_rows, n))
    m = ms + m_rows
    bu = rng.uniform(0.1, 1.0, m)
    bl = -rng.uniform(0.1, 1.0, m)
    bl[rng.random(m) < 0.3] = -daqp_solver.INF
    sense = np.zeros(m, dtype=np.int32)
    if m_rows:
        sense[ms] = 5  # one equality row
        bl[ms] = bu[ms]
    return H, f, A, bu, bl, sense


@pytest.mark.parametrize("seed", range(6))
def test_the_binding_solves_as_the_daqp_bindings_do(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 30))
    H, f, A, bu, bl, sense = random_qp(rng, n, int(rng.integers(1, 2 * n)), int(rng.integers(0, n)))
    x_ref, fval_ref, flag_ref, info = daqp.solve(H, f, A, bu, bl, sense)
    qp = daqp_solver.problem(n, bu.shape[0], bu.shape[0] - A.shape[0])
    for name, value in (("H", H), ("f", f), ("A", A), ("bupper", bu), ("blower", bl), ("sense", sense)):
        getattr(qp, name)[...] = value
    flag = daqp_solver.solve(qp)
    assert flag == flag_ref
    assert np.allclose(qp.x, x_ref, rtol=1e-12, atol=1e-12) and np.allclose(qp.lam, info["lam"], rtol=1e-12, atol=1e-12)
    assert daqp_solver.objective(qp) == pytest.approx(fval_ref, rel=1e-12, abs=1e-12)
    if flag == 1:  # the constraints hold at the solution
        Ax = np.r_[qp.x[:bu.shape[0] - A.shape[0]], A @ qp.x]
        assert np.all(Ax <= bu + 1e-6) and np.all(Ax >= bl - 1e-6)


def test_a_struct_layout_that_does_not_fit_fails_naming_the_version(monkeypatch):
    monkeypatch.setattr(daqp_solver, "RESULT_ITERATIONS", daqp_solver.RESULT_ITERATIONS + 1)  # a wrong offset
    with pytest.raises(ImportError) as exc:
        daqp_solver.check_layout()
    msg = str(exc.value)
    assert "\n" not in msg and f"daqp {daqp_solver.VERSION}" in msg and msg.startswith("contourwalk: ")


def test_the_binding_runs_through_ctypes_with_numba_disabled():
    code = ("import numba, numpy as np\n"
            "from contourwalk.control import daqp_solver\n"  # (the layout check runs at import)
            "qp = daqp_solver.problem(2, 1)\n"
            "qp.H[:] = np.eye(2); qp.f[:] = -1.0; qp.A[:] = 1.0; qp.bupper[:] = 1.0\n"
            "print(numba.config.DISABLE_JIT, daqp_solver.solve(qp), qp.x.tolist())\n")
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    p = subprocess.run([sys.executable, "-c", code], check=False, env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["1", "1", "[0.5,", "0.5]"]


@pytest.fixture(scope="module")
def ground():
    cfg = load_settings(GAIT_DIR / "optimize_ground.yaml")
    return settings_biped(cfg), Gait.load(GAIT_DIR / "ground_0.40.yaml")


def test_the_compiled_qp_equals_the_python_qp_on_seeded_states(ground):
    """Seeded output errors at 30 % of a ground step: the compiled project() keeps v where the Python
    one does, and otherwise gives its v (1e-9), violation and slack; the torques for that v need a
    wrench inside every bound."""
    plant, gait = ground
    rng = np.random.default_rng(17)
    active = 0
    for _ in range(8):
        ctrl, wc, d = controller_at(plant, gait, rng.normal(0.0, 0.01, 11))
        ctrl.compute(0.0, d)  # the Python QP (WrenchConstraint.project)
        v_py, v_pd, was_active = ctrl.diagnostics.v.copy(), ctrl.v_pd.copy(), wc.active
        violation, slack = wc.violation, wc.slack
        _, _, w_pd = ctrl.solve(d, v_pd)  # the stance solve's state at the PD law's v
        v = v_pd.copy()
        wq = wrench_qp.make(np.stack([wc._G["L"][0], wc._G["R"][0]]), wc._G["L"][1], wc.W, wc.slack_weight, plant.nv)
        status = wrench_qp.project(plant.model._address, d._address, 0, d.xmat[plant.foot["L"]], w_pd, v, ctrl.work.A, wq)
        assert status == (wrench_qp.REPLACED if was_active else wrench_qp.KEPT)
        assert np.array_equal(wq.v_pd, v_pd)
        assert wq.stats[wrench_qp.VIOLATION] == pytest.approx(violation, rel=1e-9)
        if not was_active:
            assert np.array_equal(v, v_pd)
            continue
        active += 1
        assert np.allclose(v, v_py, rtol=1e-9, atol=1e-9) and not np.allclose(v, v_pd)
        assert wq.stats[wrench_qp.SLACK] == pytest.approx(slack, rel=1e-6, abs=1e-9)
        assert wq.stats[wrench_qp.EXIT_FLAG] == 1
        _, _, w = ctrl.solve(d, v)
        if wq.stats[wrench_qp.SLACK] < 1e-6:  # (no slack: every bound holds)
            assert np.min(wc.margins(d, "L", w)) > -1e-6
    assert active >= 4  # (the seeds make most states need the QP)


class PythonQP(ContouringController):
    """The same controller with its contact QP in Python (no compiled parts: the loop calls compute())."""

    def compiled(self):
        return None


def test_a_ground_run_with_the_compiled_qp_equals_the_python_qp_run():
    """scenarios/ground.yaml started mid-step on one foot from zero errors (as before its standing start),
    the first 1.2 s (the QP active in about 2 % of its control updates): the compiled loop with the
    compiled QP, and the same controller in Python with WrenchConstraint.project, give the same log to
    rounding."""
    scn = load_scenario(SCENARIO_DIR / "ground.yaml", initial={"phase": 0.5, "errors": {}})
    runs = []
    for cls in (ContouringController, PythonQP):
        sim = build_simulation(scn, duration=1.2, controller=cls)
        assert (sim.ctrl.compiled() is None) == (cls is PythonQP)
        sim.run()
        assert sim.stop_reason == "completed"
        runs.append(sim)
    (a, b), wc = runs, runs[0].ctrl.wrench_constraint
    assert wc.active_calls > 0 and wc.active_calls == b.ctrl.wrench_constraint.active_calls
    assert wc.calls == b.ctrl.wrench_constraint.calls == a.log.n
    for name in ("qpos", "qvel", "v", "u", "wrench_needed"):
        x, y = getattr(a.log, name)[:a.log.n], getattr(b.log, name)[:b.log.n]
        assert np.allclose(x, y, rtol=1e-8, atol=1e-8 * np.max(np.abs(y))), name
    assert len(a.impacts) == len(b.impacts) > 0


def test_the_summary_keeps_compiling_out_of_wall_time_and_reports_it(tmp_path, monkeypatch):
    """compile_time (README: the loop's compilation or cache load before the run) is measured apart:
    a compile step made 1 s slower shows in compile_time, not in wall_time or real_time_factor."""
    import json
    import time

    from contourwalk.app.runner import run_scenario
    from contourwalk.hybrid.simulation import Simulation

    slow = Simulation._compile

    def _compile(self):
        time.sleep(1.0)
        return slow(self) + 1.0

    monkeypatch.setattr(Simulation, "_compile", _compile)
    scn = load_scenario(SCENARIO_DIR / "paper.yaml")
    run_scenario(scn, out_dir=tmp_path, video=False, progress=False, duration=0.01)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["compile_time"] >= 1.0
    assert s["wall_time"] < 1.0 and s["real_time_factor"] == pytest.approx(s["sim_time"] / s["wall_time"])


def test_a_trajectory_table_equals_its_values():
    """Trajectory.table (the loop's s_d at every row, vectorized) gives traj(t) at each time."""
    from contourwalk.control.trajectory import ConstantSpeed, PaperTrajectory, PeriodicSpeed, PiecewiseSpeed

    times = np.arange(3001) * 1e-3 + 0.0005
    for traj in (PaperTrajectory(), ConstantSpeed(v=0.3, s0=0.1), PeriodicSpeed(),
                 PiecewiseSpeed([[0.0, 0.2], [1.0, 0.5]], blend=0.4)):
        table = traj.table(times)
        assert table.shape == (len(times), 3)
        assert np.allclose(table, [traj(t) for t in times.tolist()], rtol=1e-15, atol=1e-15), type(traj).__name__
