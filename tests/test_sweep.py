"""Sweeps: a grid and a seeded random sample over scenario parameters, on local processes and on a
(local) Dask cluster through the same executor code path; failed runs are rows, the sweep goes on."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from scenario_files import scenario, write

from contourwalk.app import cli
from contourwalk.app.sweep import ROW_FIELDS, load_sweep, read_results, run_sweep, run_task, set_path

NO_PUSH_BASE = {"disturbances.push": {"magnitude": 0.0, "direction_deg": 90.0, "start": 0.1, "duration": 0.1}}


def tiny_sweep(tmp_path, **kw):
    """Four short runs: one succeeds, one falls (the controller's model 2 % of the plant's mass), two
    are refused (an initial error out of range)."""
    base = write(tmp_path / "base.yaml", scenario(**NO_PUSH_BASE, **{"initial.errors": {"contour": 1e-4}}))
    data = {"name": "tiny", "base": base.name, "duration": 0.5, "sample": "grid",
            "parameters": {"controller.model_mass_scale": {"values": [1.0, 0.02]},
                           "initial.errors.contour": {"values": [1e-4, 0.5]}},
            "success": {"contour_error": 0.01, "position_error": 0.01, "window": 0.1}}
    data.update(kw)
    return write(tmp_path / "sweep.yaml", data)


def check_rows(rows):
    by = {(float(r["controller.model_mass_scale"]), float(r["initial.errors.contour"])): r for r in rows}
    assert len(rows) == 4 and [int(r["index"]) for r in rows] == [0, 1, 2, 3]
    ok = by[(1.0, 1e-4)]
    assert ok["success"] == "True" and ok["stop_reason"] == "completed"
    assert float(ok["sim_time"]) == pytest.approx(0.5)
    assert float(ok["contour_error_final"]) < 1e-3
    assert by[(0.02, 1e-4)]["stop_reason"] == "fell" and by[(0.02, 1e-4)]["success"] == "False"
    for key in ((1.0, 0.5), (0.02, 0.5)):
        r = by[key]
        assert r["stop_reason"] == "config_error" and r["success"] == "False"
        assert "initial.errors.contour: expected a number <= 0.2" in r["message"]


def test_grid_sweep_on_two_local_workers(tmp_path, capsys):
    path = tiny_sweep(tmp_path)
    out = tmp_path / "out"
    rc = cli.main(["sweep", "--config", str(path), "--out", str(out), "--workers", "2"])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    assert "  sweep: " in cap.err and "4/4 [" in cap.err and "ok 1, failed 3" in cap.err  # the progress bar
    assert "tiny: 1/4 runs succeeded" in cap.out
    rows = read_results(out / "results.csv")
    check_rows(rows)
    assert list(rows[0]) == ["index", "controller.model_mass_scale", "initial.errors.contour", *ROW_FIELDS]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"] == summary["runs_done"] == 4 and summary["successes"] == 1
    assert summary["stop_reasons"] == {"completed": 1, "fell": 1, "config_error": 2}
    assert summary["workers"] == 2 and not summary["interrupted"]
    assert (out / "success.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]


def test_the_same_sweep_on_a_local_dask_cluster(tmp_path):
    """--scheduler ADDRESS: the same code through Client.get_executor(), on a 2-worker LocalCluster."""
    distributed = pytest.importorskip("distributed")
    path = tiny_sweep(tmp_path)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        res = run_sweep(load_sweep(path), out_dir=tmp_path / "dask", scheduler=cluster.scheduler_address,
                        progress=False)
    assert res.summary["workers"] == 2 and res.summary["scheduler"] == cluster.scheduler_address
    rows = read_results(tmp_path / "dask" / "results.csv")
    check_rows(rows)
    # the same rows as in this process, but for wall times
    local = run_sweep(load_sweep(path), out_dir=tmp_path / "serial", workers=0, progress=False)
    for a, b in zip(rows, read_results(local.out_dir / "results.csv")):
        assert {k: v for k, v in a.items() if k not in ("wall_time", "cpu_time")} == \
            {k: v for k, v in b.items() if k not in ("wall_time", "cpu_time")}


def test_random_sample_is_seeded(tmp_path):
    write(tmp_path / "base.yaml", scenario(**NO_PUSH_BASE))
    spec = {"name": "r", "base": "base.yaml", "sample": "random", "samples": 6, "seed": 3,
            "parameters": {"disturbances.push.magnitude": {"uniform": [0.0, 100.0]},
                           "disturbances.push.start": {"values": [0.1, 0.2]},
                           "seed": {"integers": [0, 1000]}}}
    a = load_sweep(write(tmp_path / "a.yaml", spec)).points
    b = load_sweep(write(tmp_path / "b.yaml", spec)).points
    c = load_sweep(write(tmp_path / "c.yaml", {**spec, "seed": 4})).points
    assert a == b and a != c and len(a) == 6
    assert all(0.0 <= p["disturbances.push.magnitude"] <= 100.0 and p["disturbances.push.start"] in (0.1, 0.2)
               and isinstance(p["seed"], int) for p in a)


def test_grid_points_and_paths(tmp_path):
    write(tmp_path / "base.yaml", scenario(**{"disturbances.push": [
        {"magnitude": 60.0, "direction_deg": 90.0, "start": 1.0, "duration": 0.1},
        {"force": [60.0, 0.0, 0.0], "start": 2.0, "duration": 0.1}]}))
    sw = load_sweep(write(tmp_path / "g.yaml", {
        "name": "g", "base": "base.yaml",
        "parameters": {"disturbances.push.1.force.0": {"linspace": [0, 100, 3]},
                       "initial.errors.contour": {"values": [0.0, 0.01]}}}))
    assert len(sw.points) == 6 and sw.points[1] == {"disturbances.push.1.force.0": 0.0, "initial.errors.contour": 0.01}
    task = sw.tasks()[5]
    assert task["scenario"]["disturbances"]["push"][1]["force"] == [100.0, 0.0, 0.0]
    assert task["scenario"]["initial"]["errors"]["contour"] == 0.01
    d = {"a": {"b": [1, 2]}}
    set_path(d, "a.b.1", 5)
    set_path(d, "a.c.d", 6)
    assert d == {"a": {"b": [1, 5], "c": {"d": 6}}}


def test_run_task_never_raises():
    for task in ({}, {"index": 3, "scenario": "not a mapping"}, {"index": 4, "scenario": {"gait": 5}},
                 {"index": 5, "scenario": {"name": "x", "gait": "handmade", "duration": 0.01}, "duration": -1}):
        row = run_task(task)
        assert row["success"] is False and row["stop_reason"] in ("error", "config_error"), row
        assert row["message"]


def test_success_plot_for_one_and_categorical_parameters(tmp_path):
    write(tmp_path / "base.yaml", scenario(**NO_PUSH_BASE))
    sw = load_sweep(write(tmp_path / "s.yaml", {
        "name": "cat", "base": "base.yaml", "duration": 0.05,
        "parameters": {"controller.type": {"values": ["contouring", "baseline"]}}}))
    res = run_sweep(sw, out_dir=tmp_path / "o", workers=0, progress=False)
    assert [r["stop_reason"] for r in res.rows] == ["completed", "completed"]
    assert (tmp_path / "o" / "success.png").stat().st_size > 1000
    assert np.isfinite(res.summary["runs_per_minute"])


def test_an_interrupted_sweep_keeps_its_rows(tmp_path, monkeypatch):
    """Ctrl-C after the first finished run: that row is written, the summary says interrupted."""
    import contourwalk.app.sweep as sweep_mod

    write(tmp_path / "base.yaml", scenario(**NO_PUSH_BASE))
    sw = load_sweep(write(tmp_path / "s.yaml", {
        "name": "int", "base": "base.yaml", "duration": 0.05,
        "parameters": {"seed": {"values": [1, 2, 3, 4, 5, 6]}}}))
    real = sweep_mod.as_completed

    def first_then_interrupt(fs, **kw):
        yield next(real(fs, **kw))
        raise KeyboardInterrupt

    monkeypatch.setattr(sweep_mod, "as_completed", first_then_interrupt)
    res = run_sweep(sw, out_dir=tmp_path / "o", workers=1, progress=False)
    assert res.summary["interrupted"] and res.summary["runs"] == 6
    rows = read_results(tmp_path / "o" / "results.csv")
    assert 1 <= len(rows) < 6 and all(r["stop_reason"] == "completed" for r in rows)
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["runs_done"] == len(rows)
    assert not [p for p in (tmp_path / "o").iterdir() if p.name.endswith(".tmp")]


def test_success_plot_axes_have_units():
    from contourwalk.app.sweep import axis_label

    assert axis_label("disturbances.push.magnitude") == "disturbances.push.magnitude (N)"
    assert axis_label("disturbances.push.0.start") == "disturbances.push.0.start (s)"
    assert axis_label("controller.kp") == "controller.kp (1/s²)"
    assert axis_label("initial.errors.theta_rh") == "initial.errors.theta_rh (rad)"
    assert axis_label("controller.model_mass_scale") == "controller.model_mass_scale"  # a ratio


def test_a_copied_sweep_file_finds_its_shipped_base(tmp_path):
    """`base: compare.yaml` next to the shipped sweep file; a copy elsewhere resolves it to the shipped one."""
    from contourwalk.config.paths import SCENARIO_DIR

    copy = write(tmp_path / "mine.yaml", (SCENARIO_DIR / "sweep_push.yaml").read_text())
    sw = load_sweep(copy)
    assert sw.base_path == SCENARIO_DIR / "compare.yaml" and len(sw.points) == 54
    sw = load_sweep(write(tmp_path / "named.yaml", {"base": "paper", "parameters": {"seed": {"values": [1]}}}))
    assert sw.base_path == SCENARIO_DIR / "paper.yaml"
    assert load_sweep("sweep_push").source == str(SCENARIO_DIR / "sweep_push.yaml")  # a shipped sweep by name


def test_the_hardest_pushes_of_the_shipped_sweep_are_walked_off(tmp_path):
    """docs/robustness.md: every point of scenarios/sweep_push.yaml succeeds, the 400 N pushes in the 0.4 s
    before the touchdown at about 2.8 s included (the corner of the grid that used to fail)."""
    from contourwalk.config.paths import SCENARIO_DIR

    data = yaml.safe_load((SCENARIO_DIR / "sweep_push.yaml").read_text())
    data["base"] = str(SCENARIO_DIR / data["base"])
    data["parameters"] = {"disturbances.push.magnitude": {"values": [400.0]},
                          "disturbances.push.start": {"values": [2.4, 2.6, 2.8]}}
    res = run_sweep(load_sweep(write(tmp_path / "s.yaml", data)), out_dir=tmp_path / "o", workers=2, progress=False)
    assert [r["success"] for r in res.rows] == [True, True, True], [r["message"] for r in res.rows]
