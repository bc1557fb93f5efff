"""Sweep throughput: runs per minute on 1 and 2 local workers, the speed-up, and the projected
wall time of the issue's target, 1000 runs of 5 s each (target: <= 5 minutes on this 2-core
machine, and two workers >= 1.7 x the throughput of one).

    python benchmarks/bench_sweep.py [--runs 16] [--duration 5] [--workers 1 2] [--repeat 2] [--scheduler ADDR]

The runs are a seeded random sample of lateral pushes (magnitude 0-200 N, time 1-3 s) on
scenarios/compare.yaml, so they are real walking runs of the given length (a run that falls
stops early and is counted as a run all the same: the projection uses simulated seconds).
Prints one line per worker count and a closing verdict; writes nothing but a temporary folder.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import yaml

TARGET_RUNS, TARGET_DURATION, TARGET_MINUTES, TARGET_SPEEDUP = 1000, 5.0, 5.0, 1.7


def _executor(n: int, scheduler: str | None):
    from contourwalk.app.sweep import _dask_executor, _local_executor

    if scheduler:
        ex, close, _ = _dask_executor(scheduler, n)
        return ex, close
    ex = _local_executor(n)
    return ex, ex.shutdown


def main(argv=None) -> int:
    from contourwalk.app.scenario import SCENARIO_DIR
    from contourwalk.app.sweep import default_workers, load_sweep, run_sweep, run_task

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=16, help="runs per worker count (default: %(default)s)")
    ap.add_argument("--duration", type=float, default=TARGET_DURATION, help="simulated s per run (default: %(default)s)")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="worker counts (default: 1 2)")
    ap.add_argument("--scheduler", help="a Dask scheduler address instead of local processes")
    ap.add_argument("--repeat", type=int, default=2, help="measurements per worker count; the best counts "
                                                           "(default: %(default)s)")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        spec = {"name": "bench", "base": str(SCENARIO_DIR / "compare.yaml"), "duration": a.duration,
                "set": {"disturbances.push": {"magnitude": 0.0, "direction_deg": 90.0, "start": 1.0,
                                              "duration": 0.2}},
                "sample": "random", "samples": a.runs, "seed": 1,
                "parameters": {"disturbances.push.magnitude": {"uniform": [0.0, 200.0]},
                               "disturbances.push.start": {"uniform": [1.0, min(3.0, a.duration)]}}}
        path = Path(tmp) / "bench.yaml"
        path.write_text(yaml.safe_dump(spec))
        sweep = load_sweep(path)
        print(f"{a.runs} runs of {a.duration:g} s each (scenarios/compare.yaml, random lateral pushes), "
              f"best of {a.repeat}")
        rates, cpu_rates, shares = {}, [], {}
        for n in a.workers:
            # the pool is started and every worker has imported everything before the clock starts:
            # the throughput of a long sweep, where that one-off second does not count
            executor, close = _executor(n, a.scheduler)
            list(executor.map(run_task, [{"index": -1, "scenario": sweep.tasks()[0]["scenario"],
                                          "source": str(sweep.base_path), "duration": 0.01}] * n))
            try:  # the best of --repeat measurements: other load only ever slows a run down
                res = max((run_sweep(sweep, out_dir=Path(tmp) / f"w{n}", workers=n, progress=False, executor=executor)
                           for _ in range(a.repeat)), key=lambda r: r.summary["sim_seconds_per_wall_second"])
            finally:
                close()
            s = res.summary
            sim_rate = s["sim_seconds_per_wall_second"]  # simulated s per wall s, all workers together
            rates[n] = sim_rate
            cpu_rates.append(s["sim_seconds_per_cpu_second"])
            share = [r["cpu_time"] / r["wall_time"] for r in res.rows if r.get("wall_time")]
            shares[n] = sum(share) / len(share)
            projected = TARGET_RUNS * TARGET_DURATION / sim_rate / 60
            print(f"  {n} worker{'s' if n > 1 else ' '}: {s['runs_per_minute']:6.1f} runs/min, "
                  f"{sim_rate:5.2f} simulated s per wall s ({s['wall_time']:.1f} s wall, "
                  f"{s['sim_seconds_per_cpu_second']:.2f} simulated s per CPU s; "
                  f"{s['successes']}/{s['runs_done']} succeeded; each run had {shares[n]:.0%} of a core); "
                  f"{TARGET_RUNS} x {TARGET_DURATION:g} s would take {projected:.1f} min")
        cores = default_workers()
        ideal = TARGET_RUNS * TARGET_DURATION / (max(cpu_rates) * cores) / 60
        print(f"  CPU-bound bound: {max(cpu_rates):.2f} simulated s per CPU s on {cores} cores -> "
              f"{TARGET_RUNS} x {TARGET_DURATION:g} s in {ideal:.1f} min at best (no other load, perfect scaling)")
        if min(shares.values()) < 0.9:
            print("  note: the runs got less than a whole core each (other processes were using the cores): "
                  "the wall-clock numbers and the speed-up are pessimistic")
        best = max(rates, key=rates.get)
        projected = TARGET_RUNS * TARGET_DURATION / rates[best] / 60
        met = projected <= TARGET_MINUTES
        verdict = [(f"projected {TARGET_RUNS} x {TARGET_DURATION:g} s on {best} workers: {projected:.1f} min "
                    f"(target <= {TARGET_MINUTES:g} min: {'met' if met else 'NOT met'}"
                    f"{'' if met else f', needs {projected / TARGET_MINUTES:.1f}x faster runs'})")]
        if 1 in rates and 2 in rates:
            sp = rates[2] / rates[1]
            verdict.append(f"speed-up of 2 workers over 1: {sp:.2f}x (target >= {TARGET_SPEEDUP}x: "
                           f"{'met' if sp >= TARGET_SPEEDUP else 'NOT met'})")
        print("\n".join(verdict))
    return 0


if __name__ == "__main__":
    sys.exit(main())
