"""This checkout against an older one, run for run, interleaved: is any run slower than before?

    python benchmarks/bench_before_after.py --before DIR [--reps 2] [--json FILE]

``DIR`` is another checkout of contourwalk with its own set-up (``bash .ci/setup.sh`` there, so that
its ``.venv`` exists and its compiled loop is cached), e.g. the commit before a change:

    git worktree add /tmp/before fbacaef && (cd /tmp/before && bash .ci/setup.sh)

Each measurement is a child process of one checkout's ``.venv/bin/contourwalk``, the two checkouts
alternating, ``--reps`` times:

* the paper run: ``contourwalk run --no-video --no-figures`` (the summary's ``wall_time``);
* ground: the same with the older checkout's ``scenarios/ground.yaml`` for both (one scenario);
* a sweep: 8 runs of 5 s of ``scenarios/compare.yaml`` with random pushes on one worker (the sweep's
  wall time, workers started);
* ``contourwalk gait optimize`` with the default settings (the command's wall time).

The child's CPU time (user + system, from ``wait4``) is printed beside its wall time: on this shared
machine the wall clock moves with the other jobs, the CPU time much less.  Medians are reported, and
the ratio after / before of each.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent


def child(cmd: list[str], cwd: Path) -> tuple[float, float]:
    """(wall s, CPU s of the child) of a command that must succeed."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    err = proc.stderr.read().decode(errors="replace")
    proc.stderr.close()
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"bench_before_after: {' '.join(cmd)} (in {cwd}) failed:\n{err}")
    return wall, usage.ru_utime + usage.ru_stime


def measure(tree: Path, what: str, tmp: Path, ground_yaml: Path, sweep_yaml: Path) -> dict:
    exe = str(tree / ".venv" / "bin" / "contourwalk")
    out = tmp / f"{tree.name}-{what}"
    if what in ("paper", "ground"):
        cmd = [exe, "run", "--no-video", "--no-figures", "--quiet", "--out", str(out)]
        if what == "ground":
            cmd[2:2] = ["--config", str(ground_yaml)]
        wall, cpu = child(cmd, tree)
        s = json.loads((out / "summary.json").read_text())
        return {"time": s["wall_time"], "process_wall": wall, "cpu": cpu, "rtf": s["real_time_factor"]}
    if what == "sweep":
        wall, cpu = child([exe, "sweep", "--config", str(sweep_yaml), "--workers", "1", "--quiet", "--out", str(out)],
                          tree)
        s = json.loads((out / "summary.json").read_text())
        return {"time": s["wall_time"], "process_wall": wall, "cpu": cpu}
    wall, cpu = child([exe, "gait", "optimize", "--quiet", "--out", str(out) + ".yaml"], tree)
    return {"time": wall, "process_wall": wall, "cpu": cpu}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True, help="the older checkout (with its .venv)")
    ap.add_argument("--reps", type=int, default=2, help="measurements of each (default: %(default)s)")
    ap.add_argument("--only", nargs="*", default=["paper", "ground", "sweep", "gait"],
                    choices=("paper", "ground", "sweep", "gait"))
    ap.add_argument("--json", help="also write the results to this file")
    a = ap.parse_args(argv)
    trees = {"before": Path(a.before).resolve(), "after": ROOT}
    for k, t in trees.items():
        if not (t / ".venv" / "bin" / "contourwalk").exists():
            raise SystemExit(f"bench_before_after: {t} has no .venv/bin/contourwalk (run bash .ci/setup.sh there)")
    heads = {k: subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=t, capture_output=True, text=True,
                               check=False).stdout.strip() for k, t in trees.items()}
    load0 = os.getloadavg()[0]
    print(f"before: {trees['before']} ({heads['before']}), after: {trees['after']} ({heads['after']}); "
          f"load average {load0:.2f} on {os.cpu_count()} CPUs")
    res: dict = {k: {w: [] for w in a.only} for k in trees}
    with tempfile.TemporaryDirectory() as tmp_:
        tmp = Path(tmp_)
        sweep_yaml = tmp / "sweep.yaml"
        sweep_yaml.write_text(yaml.safe_dump({
            "name": "bench", "base": str(trees["before"] / "scenarios" / "compare.yaml"), "duration": 5.0,
            "set": {"disturbances.push": {"magnitude": 0.0, "direction_deg": 90.0, "start": 1.0, "duration": 0.2}},
            "sample": "random", "samples": 8, "seed": 1,
            "parameters": {"disturbances.push.magnitude": {"uniform": [0.0, 200.0]},
                           "disturbances.push.start": {"uniform": [1.0, 3.0]}}}))
        ground_yaml = trees["before"] / "scenarios" / "ground.yaml"
        for rep in range(a.reps):
            for what in a.only:
                for k in (("before", "after") if rep % 2 == 0 else ("after", "before")):
                    r = measure(trees[k], what, tmp, ground_yaml, sweep_yaml)
                    res[k][what].append(r)
                    print(f"  {what:6s} {k:6s}: {r['time']:6.2f} s (CPU of the process {r['cpu']:6.2f} s"
                          + (f", real-time factor {r['rtf']:.1f}" if "rtf" in r else "") + ")", flush=True)
    med = statistics.median
    summary = {}
    print(f"\nmedians of {a.reps} (load average {load0:.2f} -> {os.getloadavg()[0]:.2f}):")
    for what in a.only:
        b = {x: med(r[x] for r in res["before"][what]) for x in ("time", "cpu")}
        f = {x: med(r[x] for r in res["after"][what]) for x in ("time", "cpu")}
        summary[what] = {"before": b, "after": f, "ratio": f["time"] / b["time"], "ratio_cpu": f["cpu"] / b["cpu"]}
        label = {"paper": "paper run (summary wall_time)", "ground": "ground run (summary wall_time)",
                 "sweep": "sweep, 8 x 5 s on 1 worker (its wall time)", "gait": "gait optimize (command wall time)"}[what]
        print(f"  {label}: before {b['time']:.2f} s, after {f['time']:.2f} s, after/before {summary[what]['ratio']:.2f}"
              f" (process CPU {b['cpu']:.2f} -> {f['cpu']:.2f} s, {summary[what]['ratio_cpu']:.2f})")
    if a.json:
        Path(a.json).write_text(json.dumps({"heads": heads, "load_average": [load0, os.getloadavg()[0]],
                                            "runs": res, "summary": summary}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
