"""Instructions per step of the closed loop against physics alone (valgrind's callgrind): a count
that the other jobs on the machine do not move, for comparing changes to the loop.

    python benchmarks/bench_instructions.py [--duration 1.0] [--scenario paper|ground] [--json FILE]

Wall-clock times on this shared 2-core machine vary by up to 2 x between runs (bench_loop.py), so a
change of a few per cent cannot be seen in them.  Executed instructions are deterministic.  Three
child processes run under ``valgrind --tool=callgrind`` (needs valgrind: ``apt-get install valgrind``):

  (a) build the paper scenario's simulation only (and run a 2-step one: the compiled kernel loaded);
  (b) the same, then the closed loop for ``--duration`` s (``Simulation.run``: physics, controller,
      logging, the log's derived columns);
  (c) the same as (b), then the recorded inputs replayed open loop through ``mj_step``
      (``bench_loop.replay``, the physics alone of bench_loop.py).

``--scenario ground`` measures scenarios/ground.yaml instead (no weld: the contact QP and the standing start's
double support in the compiled loop; its first ``--duration`` s).  Another checkout's code is measured by running
this file with that checkout's interpreter (``/other/.venv/bin/python benchmarks/bench_instructions.py``): the
script imports contourwalk from the interpreter's environment, so two checkouts compare count for count.

Per step: closed loop = (b - a) / n, physics alone = (c - b) / n.  Instructions are not time: MuJoCo's
tight loops retire more instructions per cycle than the interpreter, so the time ratio of bench_loop.py
is higher than the instruction ratio.  Each child takes ~1 min under valgrind; two run at once.
The compiled kernel is compiled first, outside valgrind, for a generic x86-64 CPU with fixed features
(valgrind reports a CPU of its own, for which Numba's cache would not match and the children would
compile inside valgrind): the counts are of that code.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent


def scenario_for(name: str, duration: float):
    """The benchmarked scenario: the paper's (bench_loop's) or scenarios/ground.yaml, ``duration`` s of it."""
    sys.path.insert(0, str(HERE))
    import bench_loop as bl

    if name == "ground":
        from contourwalk.app.scenario import SCENARIO_DIR, load_scenario

        return load_scenario(SCENARIO_DIR / "ground.yaml", duration=duration)
    data, _ = bl.paper_scenario_data()
    return bl.make_scenario(data, duration, None)


def child(stage: str, duration: float, scenario: str = "paper") -> None:
    sys.path.insert(0, str(HERE))
    import bench_loop as bl

    bl.build_simulation(scenario_for(scenario, 0.002)).run()  # the compiled kernel, from the cache
    scn = scenario_for(scenario, duration)
    if stage in ("build", "warm"):
        bl.build_simulation(scn)
        return
    sim, d0, events, _ = bl.closed_loop(scn)
    n = sim.log.n
    if stage == "replay":
        bl.replay(sim.m, d0, sim.log.u[:n], events)
    print(json.dumps({"steps": n, "stop_reason": sim.stop_reason}))


def child_env(tmp: Path) -> dict:
    """Deterministic counts: no hash randomization, no BLAS worker threads (their spin-waiting adds a
    varying number of instructions); the compiled kernel for one fixed CPU, in its own cache."""
    return dict(os.environ, PYTHONHASHSEED="0", OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1",
                NUMBA_CPU_NAME="generic", NUMBA_CPU_FEATURES="+sse2,+cx16", NUMBA_CACHE_DIR=str(tmp / "numba"))


def measure(stage: str, duration: float, tmp: Path, scenario: str = "paper") -> dict:
    log, out = tmp / f"{stage}.log", tmp / f"{stage}.out"
    cmd = ["valgrind", "--tool=callgrind", f"--log-file={log}", f"--callgrind-out-file={out}",
           sys.executable, str(Path(__file__).resolve()), "--child", stage, "--duration", str(duration),
           "--scenario", scenario]
    env = child_env(tmp)
    proc = subprocess.run(cmd, check=False, capture_output=True, text=True, env=env)
    text = log.read_text() if log.exists() else ""
    m = re.search(r"Collected\s*:\s*([\d,]+)", text)
    if proc.returncode != 0 or m is None:
        raise SystemExit(f"bench_instructions: the {stage} child failed (exit {proc.returncode}): "
                         f"{(proc.stderr or text).strip().splitlines()[-1:]}")
    res = {"instructions": int(m.group(1).replace(",", ""))}
    if proc.stdout.strip():
        res.update(json.loads(proc.stdout.strip().splitlines()[-1]))
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=1.0, help="simulated s (default: %(default)s)")
    ap.add_argument("--scenario", choices=("paper", "ground"), default="paper",
                    help="the paper scenario (held) or scenarios/ground.yaml (default: %(default)s)")
    ap.add_argument("--json", help="also write the results to this file")
    ap.add_argument("--child", choices=("warm", "build", "closed", "replay"), help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:
        child(a.child, a.duration, a.scenario)
        return 0
    if shutil.which("valgrind") is None:
        print("bench_instructions: valgrind is not installed (apt-get install valgrind)", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(2) as pool:
        subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", "warm", "--scenario", a.scenario],
                       check=True, env=child_env(Path(tmp)))  # compile the kernel once, outside valgrind
        jobs = {s: pool.submit(measure, s, a.duration, Path(tmp), a.scenario) for s in ("build", "closed", "replay")}
        r = {s: j.result() for s, j in jobs.items()}
    n = r["closed"]["steps"]
    assert r["replay"]["steps"] == n
    closed = (r["closed"]["instructions"] - r["build"]["instructions"]) / n
    physics = (r["replay"]["instructions"] - r["closed"]["instructions"]) / n
    res = {"scenario": a.scenario, "steps": n, "duration": a.duration, "stop_reason": r["closed"]["stop_reason"],
           "closed_instructions_per_step": closed, "physics_instructions_per_step": physics,
           "ratio": closed / physics, "python_side_per_step": closed - physics}
    print(f"{a.scenario} scenario, {n} steps ({a.duration:g} s, {res['stop_reason']}), instructions per physics step "
          f"(callgrind):")
    print(f"  closed loop {closed / 1e3:.0f} k, physics alone {physics / 1e3:.0f} k, ratio {closed / physics:.2f}; "
          f"everything but the physics {(closed - physics) / 1e3:.0f} k")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
