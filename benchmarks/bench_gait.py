"""Gait optimization time: the default gait from its initial guess (target: <= 60 s on this 2-core
machine), and the time of one `gait check`.

    python benchmarks/bench_gait.py [--repeat 3] [--config controllers/gaits/optimize.yaml]

Each repeat runs the whole `contourwalk gait optimize` computation (SLSQP from the documented
initial guess, deterministic) without writing a file, and prints its wall time, iterations,
evaluations and the time per evaluation (cost and all constraints).  Prints a closing verdict.
"""

from __future__ import annotations

import argparse
import os
import time

TARGET_SECONDS = 60.0


def main(argv=None) -> int:
    from contourwalk.gaitopt.check import check
    from contourwalk.gaitopt.settings import DEFAULT_CONFIG, load_settings
    from contourwalk.gaitopt.solve import optimize

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="optimizations to time (default: %(default)s)")
    ap.add_argument("--config", default=str(DEFAULT_CONFIG), help="optimizer settings (default: the shipped ones)")
    a = ap.parse_args(argv)
    cfg = load_settings(a.config)
    print(f"gait optimize, {a.config}: order {cfg.order}, grid {cfg.grid}, {os.cpu_count()} CPUs, "
          f"load average {os.getloadavg()[0]:.2f}")
    times, gaits = [], []
    for k in range(a.repeat):
        res = optimize(cfg, progress=None)
        times.append(res.seconds)
        gaits.append(res.gait.a.copy())
        print(f"  run {k + 1}: {res.seconds:6.2f} s, {res.iterations} iterations, {res.evaluations} evaluations "
              f"({1e3 * res.seconds / res.evaluations:.1f} ms each), cost {res.cost:.6g}, "
              f"worst violation {res.max_violation:.2g}, {'passes' if all(r.ok for r in res.residuals) else 'FAILS'}"
              f" gait check")
    t0 = time.perf_counter()
    check(res.gait, cfg)
    t_check = time.perf_counter() - t0
    same = all((g == gaits[0]).all() for g in gaits)
    print(f"gait check: {t_check:.3f} s;  deterministic: {'yes' if same else 'NO'} (identical coefficients "
          f"over {a.repeat} runs)")
    worst = max(times)
    print(f"optimization: median {sorted(times)[len(times) // 2]:.2f} s, worst {worst:.2f} s; target <= "
          f"{TARGET_SECONDS:.0f} s: {'met' if worst <= TARGET_SECONDS else 'MISSED'}")
    return 0 if worst <= TARGET_SECONDS and same else 1


if __name__ == "__main__":
    raise SystemExit(main())
