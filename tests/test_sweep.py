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
    """Four short runs: one succeeds, one completes with its contour error above the bound (15 cm initially:
    2.5e-5 m in the last 0.1 s against 1e-5), two fall (the controller's model 2 % of the plant's mass)."""
    base = write(tmp_path / "base.yaml", scenario(**NO_PUSH_BASE, **{"initial.errors": {"contour": 1e-4}}))
    data = {"name": "tiny", "base": base.name, "duration": 0.5, "sample": "grid",
            "parameters": {"controller.model_mass_scale": {"values": [1.0, 0.02]},
                           "initial.errors.contour": {"values": [1e-4, 0.15]}},
            "success": {"contour_error": 1e-5, "position_error": 0.01, "window": 0.1}}
    data.update(kw)
    return write(tmp_path / "sweep.yaml", data)


def check_rows(rows):
    by = {(float(r["controller.model_mass_scale"]), float(r["initial.errors.contour"])): r for r in rows}
    assert len(rows) == 4 and [int(r["index"]) for r in rows] == [0, 1, 2, 3]
    ok = by[(1.0, 1e-4)]
    assert ok["success"] == "True" and ok["stop_reason"] == "completed"
    assert float(ok["sim_time"]) == pytest.approx(0.5)
    assert float(ok["contour_error_final"]) < 1e-3
    late = by[(1.0, 0.15)]
    assert late["stop_reason"] == "completed" and late["success"] == "False"
    assert 1e-5 < float(late["contour_error_max_window"]) < 1e-3
    for key in ((0.02, 1e-4), (0.02, 0.15)):
        assert by[key]["stop_reason"] == "fell" and by[key]["success"] == "False"


def test_grid_sweep_on_two_local_workers(tmp_path, capsys):
    path = tiny_sweep(tmp_path)
    out = tmp_path / "out"
    rc = cli.main(["sweep", "--config", str(path), "--out", str(out), "--workers", "2"])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    assert "  sweep: 4/4 runs, ok 1, failed 3, " in cap.err and "\r" not in cap.err  # off a terminal: one line
    assert "tiny: 1/4 runs succeeded" in cap.out
    rows = read_results(out / "results.csv")
    check_rows(rows)
    assert list(rows[0]) == ["index", "controller.model_mass_scale", "initial.errors.contour", *ROW_FIELDS]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"] == summary["runs_done"] == 4 and summary["successes"] == 1
    assert summary["stop_reasons"] == {"completed": 2, "fell": 2}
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
    write(tmp_path / "base.yaml", scenario(duration=3.0, **{"disturbances.push": [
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
    from contourwalk.analysis.sweep_plot import axis_label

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


# ---------------------------------------------------------------------- sweeps that lose nothing
def _seed_sweep(tmp_path, n=8, duration=1.0):
    write(tmp_path / "base.yaml", scenario(**NO_PUSH_BASE))
    return write(tmp_path / "seeds.yaml", {"name": "seeds", "base": "base.yaml", "duration": duration,
                                           "parameters": {"seed": {"values": list(range(1, n + 1))},
                                                          "initial.errors.contour": {"values": [0.001]}}})


def _stable(rows):
    """results.csv's rows but for what depends on the machine (wall and CPU times)."""
    return [{k: v for k, v in r.items() if k not in ("wall_time", "cpu_time")} for r in rows]


def test_a_sweep_killed_with_kill_9_keeps_every_finished_run_and_resume_completes_it(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    path = _seed_sweep(tmp_path)
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "contourwalk.app.cli", "sweep", "--config", str(path), "--out", str(out),
           "--workers", "0", "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    results = out / "results.csv"
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and proc.poll() is None:
        if results.exists() and len(results.read_text().splitlines()) >= 3:  # the header and two finished runs
            break
        time.sleep(0.005)
    assert proc.poll() is None, "the sweep ended before it could be killed"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    rows = read_results(results)
    assert 2 <= len(rows) < 8
    assert all(r["stop_reason"] == "completed" and r["success"] == "True" and float(r["sim_time"]) > 0.99
               for r in rows)  # every row written is a whole, finished run
    assert not (out / "summary.json").exists()  # (it was killed: nothing else was written)
    # --resume runs only the others and ends as an uninterrupted sweep would
    assert cli.main(["sweep", "--config", str(path), "--out", str(out), "--workers", "0", "--quiet",
                     "--resume"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["resumed"] == len(rows) and summary["runs_done"] == 8 and summary["successes"] == 8
    whole = run_sweep(load_sweep(path), out_dir=tmp_path / "whole", workers=0, progress=False)
    assert whole.summary["resumed"] == 0
    assert _stable(read_results(results)) == _stable(read_results(tmp_path / "whole" / "results.csv"))
    for key in ("runs", "runs_done", "successes", "failures", "stop_reasons", "success_rate"):
        assert summary[key] == whole.summary[key]


def test_resume_reruns_a_torn_line_and_unfinished_runs_and_refuses_another_sweeps_results(tmp_path, capsys):
    path = _seed_sweep(tmp_path, n=4, duration=0.2)
    out = tmp_path / "o"
    run_sweep(load_sweep(path), out_dir=out, workers=0, progress=False)
    ref = read_results(out / "results.csv")
    text = (out / "results.csv").read_text().splitlines(keepends=True)
    # row 1 interrupted, row 3 torn in the middle of its line (the header is line 0)
    interrupted = text[2].replace(",completed,", ",interrupted,")
    (out / "results.csv").write_text(text[0] + text[1] + interrupted + text[3] + text[4][:25])
    res = run_sweep(load_sweep(path), out_dir=out, workers=0, progress=False, resume=True)
    assert res.summary["resumed"] == 2 and res.summary["runs_done"] == 4  # rows 0 and 2 kept; 1 and 3 run again
    assert _stable(read_results(out / "results.csv")) == _stable(ref)
    assert [r["stop_reason"] for r in read_results(out / "results.csv")] == ["completed"] * 4
    # another sweep's results.csv: one line, exit 2, nothing run
    other = write(tmp_path / "other.yaml", {"name": "other", "base": "base.yaml", "duration": 0.2,
                                            "parameters": {"seed": {"values": [7, 8]}}})
    before = (out / "results.csv").read_text()
    assert cli.main(["sweep", "--config", str(other), "--out", str(out), "--resume", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--resume: expected the columns of this sweep" in err
    assert (out / "results.csv").read_text() == before


def test_every_grid_point_is_checked_before_the_first_run(tmp_path, capsys):
    """`kd: [58, -5]` used to run, give a config_error row and exit 0: now one line, exit 2, nothing run."""
    write(tmp_path / "base.yaml", scenario(**NO_PUSH_BASE))
    path = write(tmp_path / "bad.yaml", {"name": "bad", "base": "base.yaml", "duration": 0.2,
                                         "parameters": {"controller.kd": {"values": [58, -5]}}})
    out = tmp_path / "out"
    assert cli.main(["sweep", "--config", str(path), "--out", str(out), "--workers", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith(f"contourwalk: {path}: parameters.controller.kd: point 1 "
                                                         "of 2 (controller.kd = -5) is not a valid scenario")
    assert not (out / "results.csv").exists()


def test_shipped_sweeps_answer_by_name(capsys):
    from contourwalk.config.paths import SCENARIO_DIR

    assert load_sweep("push").source == str(SCENARIO_DIR / "sweep_push.yaml")  # its name: push
    assert load_sweep("ground").source == str(SCENARIO_DIR / "sweep_ground.yaml")
    assert load_sweep("sweep_push").name == "push"  # (and by file name, as before)
    assert cli.main(["sweep", "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert ("Shipped sweeps: ground (sweep_ground.yaml), ground_push (sweep_ground_push.yaml), push "
            "(sweep_push.yaml)") in out
    assert cli.main(["sweep", "--config", "nope"]) == 2
    assert ("no shipped sweep of that name (shipped: ground (sweep_ground.yaml), ground_push "
            "(sweep_ground_push.yaml), push (sweep_push.yaml))") in \
        capsys.readouterr().err


def test_the_push_sweep_turns_on_the_right_push_levers():
    """scenarios/sweep_ground_push.yaml's set: has the re-based swing row, the two-step landing and the settled return
    with its gates (docs/ground.md, "Push recovery: where it stands"), for both halves (not swept parameters)."""
    from contourwalk.app.sweep import load_sweep

    sweep = load_sweep("sweep_ground_push")
    assert sweep.file.set["controller.rebase"] is True
    assert sweep.file.set["controller.two_step"] is True
    assert sweep.file.set["controller.settled_return"] == {"give_way": 10, "capture": 0.05}
    assert "controller.rebase" not in sweep.file.parameters and "controller.two_step" not in sweep.file.parameters
