"""Sweeps: many runs of one scenario over a grid or a seeded random sample of its parameters.

``contourwalk sweep --config SWEEP.yaml [--workers N] [--scheduler ADDRESS] [--out DIR]``.  A sweep
file names a base scenario and the parameters to vary by their dotted key paths
(``disturbances.push.0.start``); its keys: ``schema.SweepFile``, docs/scenario.md; an example:
scenarios/sweep_push.yaml.  Each point is a picklable task; :func:`run_task` turns it into a row and
never raises (a failed run is a failed row).  Local processes or a Dask cluster run the tasks, both
as ``concurrent.futures`` executors.  Every point is validated as a scenario before the first run.
results.csv gets each finished run's row the moment it finishes (contourwalk.app.sweep_results; ``resume``
runs only the points without one) and is rewritten whole at the end; summary.json and success.png are
written atomically (docs/robustness.md).
"""

from __future__ import annotations

import copy
import itertools
import os
import signal
import time
from concurrent.futures import Executor, as_completed
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from contourwalk.analysis.sweep_plot import write_success_plot
from contourwalk.app.progress import SweepProgress
from contourwalk.app.scenario import set_path
from contourwalk.app.sweep_results import ROW_FIELDS, ResultsFile, columns, read_results, resume_rows, write_results
from contourwalk.config.atomic import write_json
from contourwalk.config.errors import ConfigError
from contourwalk.config.paths import SCENARIO_DIR, resolve_scenario_path, resolve_sweep_path
from contourwalk.config.schema import ParameterSpec, SuccessSection, SweepFile, validate
from contourwalk.config.yamlio import load_yaml

__all__ = ["ROW_FIELDS", "Sweep", "SweepResult", "load_sweep", "read_results", "run_sweep", "run_task", "set_path",
           "sweep_from_dict"]
DEFAULT_SUCCESS = SuccessSection().model_dump()


@dataclass(frozen=True)
class Sweep:
    """A sweep: its validated file and what it expands to.

    ``file`` is the :class:`~contourwalk.config.schema.SweepFile` itself (``sweep.file.duration``,
    ``sweep.file.success.window``, ...).  Beside it the base scenario's mapping (the file's ``set:`` applied)
    and the points, one mapping of key path -> value per run.
    """

    file: SweepFile
    source: str | None  # the sweep file (None: a mapping)
    name: str  # runs/sweeps/<name>/: the file's ``name``, else the file's stem
    base_path: Path  # the base scenario's file
    base: dict  # the base scenario's mapping, with the file's ``set:``
    points: list[dict]  # path -> value, one per run

    @property
    def parameters(self) -> dict[str, dict]:
        """Each swept key path and how it varies, as written (results.csv's columns, summary.json)."""
        return {p: spec.model_dump(exclude_none=True) for p, spec in self.file.parameters.items()}

    @property
    def plot(self) -> tuple[str, ...]:
        """success.png's axes: the file's ``plot``, else the first two parameters."""
        axes = tuple(a for a in (self.file.plot.x, self.file.plot.y) if a is not None)
        return axes or tuple(self.file.parameters)[:2]

    def tasks(self) -> list[dict]:
        success = self.file.success.model_dump()
        return [{"index": i, "scenario": apply_point(self.base, p), "source": str(self.base_path), "params": p,
                 "duration": self.file.duration, "success": success} for i, p in enumerate(self.points)]


# ---------------------------------------------------------------------- sweep files
def apply_point(base: dict, point: dict) -> dict:
    data = copy.deepcopy(base)
    for path, value in point.items():
        set_path(data, path, value)
    return data


def _grid_values(spec: ParameterSpec) -> list:
    if spec.values is not None:
        return spec.values
    lo, hi, n = spec.linspace
    return [float(f"{x:.12g}") for x in np.linspace(lo, hi, int(n))]  # 0.94, not 0.9400000000000001


def _random_sampler(spec: ParameterSpec):
    if spec.values is not None:
        v = spec.values
        return lambda rng: v[int(rng.integers(len(v)))]
    if spec.uniform is not None:
        lo, hi = spec.uniform
        return lambda rng: float(rng.uniform(lo, hi))
    lo, hi = spec.integers
    return lambda rng: int(rng.integers(int(lo), int(hi)))


def resolve_base(name: str, sweep_dir: Path | None) -> Path:
    """The sweep's base scenario: a file relative to the sweep file, else a shipped scenario (by name, or by
    its file name when the sweep file was copied elsewhere)."""
    p = Path(name)
    if p.suffix in (".yaml", ".yml"):
        local = p if p.is_absolute() or sweep_dir is None else sweep_dir / p
        if local.exists() or p.is_absolute():
            return local
        shipped = SCENARIO_DIR / p.name
        return shipped if len(p.parts) == 1 and shipped.exists() else local
    return resolve_scenario_path(name)


def sweep_from_dict(data: dict, source: str | None = None) -> Sweep:
    from contourwalk.app.scenario import scenario_from_dict

    f: SweepFile = validate(SweepFile, data, source)
    name = f.name or (Path(source).stem if source else "sweep")
    base_path = resolve_base(f.base, Path(source).parent if source else None)
    paths = list(f.parameters)
    if f.sample == "grid":
        axes = {path: _grid_values(spec) for path, spec in f.parameters.items()}
        points = [dict(zip(axes, combo)) for combo in itertools.product(*axes.values())]
        if len(points) > 1_000_000:
            raise ConfigError(source, "parameters", f"the grid has {len(points)} points; at most 1000000")
    else:
        samplers = {path: _random_sampler(spec) for path, spec in f.parameters.items()}
        rng = np.random.default_rng(f.seed)
        points = [{path: fn(rng) for path, fn in samplers.items()} for _ in range(f.samples)]
    base = load_yaml(base_path)
    scenario_from_dict(copy.deepcopy(base), str(base_path))  # the base must be valid on its own
    for path, value in f.set.items():
        if not path:
            raise ConfigError(source, "set", f"expected dotted key paths, got {path!r}")
        set_path(base, path, copy.deepcopy(value), source, f"set.{path}")
    try:
        scenario_from_dict(copy.deepcopy(base), str(base_path))
    except ConfigError as exc:
        raise ConfigError(source, "set", f"the base with these changes is not a valid scenario: {exc}") from None
    # a path that is not a scenario key fails the same way for every value: say so here, naming it
    for path in paths:
        first = points[0][path]
        trial = copy.deepcopy(base)
        set_path(trial, path, first, source, f"parameters.{path}")
        try:
            scenario_from_dict(trial, str(base_path))
        except ConfigError as exc:
            if exc.key and (exc.key == path or exc.key.startswith(path + ".") or path.startswith(exc.key)) and \
                    "unknown key" in exc.message:
                raise ConfigError(source, f"parameters.{path}", f"not a scenario key: {exc}") from None
    _validate_points(points, base, f.duration, source, str(base_path))
    return Sweep(file=f, source=source, name=name, base_path=base_path, base=base, points=points)


def _validate_points(points: list[dict], base: dict, duration: float | None, source: str | None,
                     base_source: str) -> None:
    """Every point's scenario, as its run will load it, before anything runs: the first invalid one is a
    ConfigError naming the point and the key (a sweep does not start with runs that cannot)."""
    from contourwalk.app.runner import check_pushes
    from contourwalk.app.scenario import scenario_from_dict

    for i, point in enumerate(points):
        data = apply_point(base, point)
        if duration is not None:
            data["duration"] = duration
        try:
            check_pushes(scenario_from_dict(data, base_source))  # (the sweep's duration is the run's)
        except ConfigError as exc:
            what = ", ".join(f"{k} = {v}" for k, v in point.items())
            key = next((k for k in point if exc.key and (exc.key == k or exc.key.startswith(k + "."))), None)
            raise ConfigError(source, f"parameters.{key}" if key else "parameters",
                              f"point {i} of {len(points)} ({what}) is not a valid scenario: "
                              f"{exc.key + ': ' if exc.key else ''}{exc.message}") from None


def load_sweep(path: str | Path) -> Sweep:
    """A sweep file, or a shipped one by its ``name:`` (``push``) or file name (``sweep_push``)."""
    p = resolve_sweep_path(path)
    return sweep_from_dict(load_yaml(p), str(p))


# ---------------------------------------------------------------------- one run
def _row_from_sim(sim, success: dict) -> dict:
    from contourwalk.app.runner import log_arrays

    log = log_arrays(sim)
    t, y = log["time"], log["y"]
    row = {"stop_reason": sim.stop_reason, "steps": len(sim.impacts), "message": sim.stop_message,
           "wall_time": sim.wall_time}
    if len(t) == 0:
        row.update(sim_time=0.0, success=False)
        return row
    row["sim_time"] = float(t[-1] + sim.m.opt.timestep)
    win = t >= t[-1] - success["window"]
    row["contour_error_final"] = float(abs(y[-1, 1]))
    row["position_error_final"] = float(abs(y[-1, 0]))
    row["contour_error_max_window"] = float(np.max(np.abs(y[win, 1])))
    row["position_error_max_window"] = float(np.max(np.abs(y[win, 0])))
    ok = (sim.stop_reason == "completed" and row["contour_error_max_window"] <= success["contour_error"]
          and row["position_error_max_window"] <= success["position_error"])
    if sim.support.mode != "held":  # on the ground: how close the feet came (they do not collide in the model)
        from contourwalk.analysis.footprints import feet_gap

        row["feet_gap_min"] = feet_gap(sim.plant, log)["feet_gap_min"]
        if success.get("feet_gap") is not None:
            ok = ok and row["feet_gap_min"] >= success["feet_gap"]
    row["success"] = bool(ok)
    return row


def run_task(task: dict) -> dict:
    """Run one sweep point; return its row.  Never raises."""
    global _IN_RUN
    t0, c0 = time.perf_counter(), time.process_time()
    row = {"index": task.get("index"), **task.get("params", {}), "success": False}
    _IN_RUN = True
    try:
        from contourwalk.app.runner import build_simulation, no_mujoco_log_file
        from contourwalk.app.scenario import scenario_from_dict

        no_mujoco_log_file()
        scn = scenario_from_dict(task["scenario"], task.get("source"))
        sim = build_simulation(scn, task.get("duration"), check_feet=False)  # (feet_gap_min has t = 0)
        sim.run()
        row.update(_row_from_sim(sim, task.get("success", DEFAULT_SUCCESS)))
    except ConfigError as exc:
        row.update(stop_reason="config_error", message=str(exc))
    except KeyboardInterrupt:
        row.update(stop_reason="interrupted", message="interrupted")
    except BaseException as exc:  # noqa: BLE001 - a sweep records every failure as a row
        row.update(stop_reason="error", message=f"{type(exc).__name__}: {exc}")
    finally:
        _IN_RUN = False
    row["wall_time"] = time.perf_counter() - t0
    row["cpu_time"] = time.process_time() - c0  # this process's CPU: what the run cost, whatever else runs
    return row


_IN_RUN = False  # a worker process: a run is in progress


def _worker_sigint(signum, frame) -> None:
    """A local worker stops its run at a Ctrl-C (the run ends as interrupted); idle, it leaves the Ctrl-C
    to the parent, which stops the sweep and keeps its rows."""
    if _IN_RUN:
        raise KeyboardInterrupt


def _init_worker() -> None:
    signal.signal(signal.SIGINT, _worker_sigint)


# ---------------------------------------------------------------------- the sweep
@dataclass
class SweepResult:
    rows: list[dict]
    summary: dict
    out_dir: Path
    files: list[Path]


def _local_executor(workers: int) -> Executor:
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")  # one core per run: the matrices are small
    return ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"), initializer=_init_worker)


def _dask_executor(address: str, workers: int):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ConfigError(None, "--scheduler", "needs Dask: pip install 'contourwalk[dask]'") from None
    cluster = None
    try:
        if address == "local":
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
        else:
            client = Client(address, timeout=10)
    except (OSError, TimeoutError, ValueError) as exc:
        if cluster is not None:
            cluster.close()
        raise ConfigError(None, "--scheduler", f"cannot connect to {address!r}: {exc}") from None

    def close():
        client.close()
        if cluster is not None:
            cluster.close()

    return client.get_executor(pure=False), close, len(client.scheduler_info().get("workers", {}))


def default_workers() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def run_sweep(sweep: Sweep, out_dir: str | Path | None = None, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True, executor: Executor | None = None,
              resume: bool = False) -> SweepResult:
    """Run every point of ``sweep``; write results.csv, summary.json and success.png into ``out_dir``.

    results.csv gets each finished run's row as it finishes (appended, flushed to the disk); ``resume``:
    keep the finished rows of ``out_dir``'s results.csv of this sweep and run only the other points (the
    results are those of an uninterrupted sweep, but for the wall and CPU times).

    ``workers``: local processes (default: one per core; 0 runs in this process); ``scheduler``: a
    Dask scheduler address (``tcp://host:port``) or ``local`` for a local Dask cluster of ``workers``;
    ``executor``: an executor of the caller's instead (``workers`` then only labels the summary; it is
    left running).  A Ctrl-C stops the sweep: what finished is written, the summary says ``interrupted``.
    """
    out = Path(out_dir) if out_dir is not None else Path("runs") / "sweeps" / sweep.name
    out.mkdir(parents=True, exist_ok=True)
    workers = default_workers() if workers is None else int(workers)
    if workers < 0 or (workers == 0 and scheduler):
        raise ConfigError(None, "--workers", f"expected a positive number of workers, got {workers}")
    cols = columns(sweep.parameters)
    kept = resume_rows(out / "results.csv", sweep.parameters, sweep.points) if resume else []
    done = {r["index"] for r in kept}
    tasks = [t for t in sweep.tasks() if t["index"] not in done]
    rows: list[dict] = list(kept)
    bar = SweepProgress(len(sweep.points), progress)
    bar(len(rows), sum(bool(r["success"]) for r in rows))
    t0 = time.perf_counter()
    interrupted = False
    close = None
    own_executor = executor is None
    n_workers = workers
    futures: dict = {}
    results = ResultsFile(out / "results.csv", cols, kept)

    def finished(row: dict) -> None:
        rows.append(row)
        if row["stop_reason"] != "interrupted":  # (an interrupted run is not finished: --resume runs it)
            results.append(row)
        bar(len(rows), sum(bool(r["success"]) for r in rows))

    try:
        if workers == 0 and executor is None:
            for task in tasks:
                finished(run_task(task))
                if rows[-1]["stop_reason"] == "interrupted":
                    raise KeyboardInterrupt
        else:
            if own_executor and scheduler:
                executor, close, n_workers = _dask_executor(scheduler, workers)
            elif own_executor:
                executor = _local_executor(workers)
            futures = {executor.submit(run_task, task): task for task in tasks}
            for fut in as_completed(futures):
                task = futures[fut]
                try:
                    row = fut.result()
                except BaseException as exc:  # noqa: BLE001 - a worker died: a failed row
                    row = {"index": task["index"], **task["params"], "success": False,
                           "stop_reason": "worker_error", "message": f"{type(exc).__name__}: {exc}"}
                finished(row)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        results.close()
        if executor is not None and own_executor:
            _shutdown(executor, futures, interrupted)
        if close is not None:
            close()
    bar(len(rows), sum(bool(r["success"]) for r in rows), final=True)
    wall = time.perf_counter() - t0
    rows.sort(key=lambda r: r["index"])
    files = [out / "results.csv", out / "summary.json"]
    write_results(files[0], cols, rows)
    summary = _summary(sweep, rows, [r for r in rows if r["index"] not in done],
                       wall, n_workers, scheduler, interrupted, len(sweep.points))
    summary["resumed"] = len(kept)  # rows kept from an earlier results.csv (--resume)
    if rows:
        try:
            write_success_plot(out / "success.png", rows, sweep.name, sweep.plot, sweep.file.success)
            files.append(out / "success.png")
        except KeyboardInterrupt:
            summary["interrupted"] = True
    summary["files"] = [f.name for f in files]
    write_json(files[1], summary)
    return SweepResult(rows, summary, out, files)


def _shutdown(executor: Executor, futures, interrupted: bool) -> None:
    """Wait for the runs; after a Ctrl-C cancel the queued ones (the local workers' runs in progress got the
    Ctrl-C too and end at once, _worker_sigint)."""
    if interrupted:
        for f in futures:
            f.cancel()
    executor.shutdown(wait=not interrupted)


def _summary(sweep: Sweep, rows: list[dict], ran: list[dict], wall: float, workers: int, scheduler,
             interrupted: bool, total: int) -> dict:
    """summary.json: counts over all ``rows``, rates over the runs of this invocation (``ran``)."""
    reasons: dict[str, int] = {}
    for r in rows:
        reasons[r["stop_reason"]] = reasons.get(r["stop_reason"], 0) + 1
    ok = sum(bool(r["success"]) for r in rows)
    sim_s = sum(r.get("sim_time") or 0.0 for r in ran)
    cpu_s = sum(r.get("cpu_time") or 0.0 for r in ran)
    f = sweep.file
    return {"sweep": sweep.name, "source": sweep.source, "base": str(sweep.base_path), "sample": f.sample,
            "seed": f.seed, "parameters": sweep.parameters, "duration": f.duration,
            "success_criteria": f.success.model_dump(), "runs": total, "runs_done": len(rows), "successes": ok,
            "failures": len(rows) - ok, "success_rate": ok / len(rows) if rows else None,
            "stop_reasons": reasons, "interrupted": interrupted, "wall_time": wall,
            "runs_per_minute": len(ran) / wall * 60 if wall > 0 else None,
            "sim_seconds_per_wall_second": sim_s / wall if wall > 0 else None,
            "sim_seconds": sim_s, "cpu_seconds": cpu_s,
            "sim_seconds_per_cpu_second": sim_s / cpu_s if cpu_s > 0 else None,
            "workers": workers, "scheduler": scheduler or "local processes"}
