"""All benchmarks, one command (not part of the test suite):

    python benchmarks/run_all.py [--quick] [--skip gait sweep] [--before DIR] [--json results.json]

Runs, each in its own process, and streams their output:

* ``bench_loop.py``: the closed loop against physics alone (cost per step and their ratio), the paper
  scenario's real-time factor, the peak memory of ``contourwalk run --no-video``, the video's
  rendering rate;
* ``bench_instructions.py`` (if valgrind is installed): instructions per step of the closed loop
  and of physics alone, a count the machine's load does not move (about 1 minute);
* ``bench_coldstart.py``: a fresh clone's set-up, then its first and second ``contourwalk run --no-video``
  (about 2 minutes);
* ``bench_before_after.py --before DIR`` (with ``--before``): the paper run, ground, a sweep and ``gait
  optimize`` against an older checkout, interleaved;
* ``bench_gait.py`` (if present): the gait optimizer's time from its initial guess;
* ``bench_sweep.py`` (if present): sweep throughput on 1 and 2 workers.

Then prints one Markdown table of the results against their targets (the table of BENCHMARKS.md).
``--quick`` runs fewer repetitions (about 1.5 minutes in all); about 2-3 minutes otherwise, on 2 cores.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def run(script: str, args: list[str]) -> tuple[int, list[str], float]:
    """Run benchmarks/<script> with args, echo its output; (exit code, output lines, wall s)."""
    cmd = [sys.executable, str(HERE / script), *args]
    print(f"\n$ python benchmarks/{script} {' '.join(args)}", flush=True)
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1)
    lines = []
    for line in proc.stdout:
        sys.stdout.write(line)
        lines.append(line.rstrip("\n"))
    return proc.wait(), lines, time.perf_counter() - t0


def last_matching(lines: list[str], *words: str) -> str:
    for line in reversed(lines):
        if all(w in line for w in words):
            return line.strip()
    return "(not found in its output)"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    ap.add_argument("--skip", nargs="*", default=[], choices=("loop", "coldstart", "instructions", "gait", "sweep"),
                    help="benchmarks to skip")
    ap.add_argument("--before", metavar="DIR", help="also compare with an older checkout (bench_before_after.py)")
    ap.add_argument("--json", help="write bench_loop's results (and the others' verdicts) to this file")
    a = ap.parse_args(argv)
    started = datetime.datetime.now().astimezone()
    rows, results, codes = [], {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        if "loop" not in a.skip:
            out = Path(tmp) / "loop.json"
            code, _, _ = run("bench_loop.py", ["--reps", "3" if a.quick else "5", "--json", str(out)]
                             + (["--render-seconds", "2"] if a.quick else []))
            codes["loop"] = code
            if code == 0:
                results["loop"] = r = json.loads(out.read_text())
                e, dflt = r["every_step"], r["default_rate"]
                ts, cdt = e["timestep"] * 1e3, dflt["control_dt"] * 1e3
                rows += [
                    ((f"held: the paper run's `wall_time` per step / a bare `mj_step` of the same model (physics "
                      f"alone), controller at every physics step ({ts:g} ms)"),
                     (f"{e['closed_us']:.1f} / {e['physics_us']:.1f} µs per step = **{e['ratio']:.2f}** "
                      f"(range {e['ratio_min']:.2f}-{e['ratio_max']:.2f}; CPU time {e['ratio_cpu']:.2f})"),
                     "≤ 2.0", e["ratio"] <= 2.0),
                    (f"the same at the default control rate ({cdt:g} ms)",
                     f"{dflt['ratio']:.2f}" + (" (the default is every physics step)" if cdt == ts else ""),
                     "reported", None),
                    ("paper scenario's real-time factor, no video (simulated s per wall s)",
                     f"**{e['rtf']:.1f}** (CPU time {e['rtf_cpu']:.1f})", "≥ 30", e["rtf"] >= 30.0),
                ]
                if "ground" in e:
                    g = e["ground"]
                    rows += [("ground: `scenarios/ground.yaml`'s real-time factor, no video (the contact QP compiled)",
                              f"**{g['rtf']:.1f}** (CPU time {g['rtf_cpu']:.1f})", "≥ 30", g["rtf"] >= 30.0),
                             ("ground run's `wall_time` / the paper run's, in the same benchmark run",
                              (f"**{g['ratio_to_paper']:.2f}** (range {g['ratio_to_paper_min']:.2f}-"
                               f"{g['ratio_to_paper_max']:.2f}; CPU time {g['ratio_to_paper_cpu']:.2f})"), "≤ 1.5",
                              g["ratio_to_paper"] <= 1.5)]
                if "startup" in r:
                    c, w = r["startup"]["cold"], r["startup"]["cached"]
                    rows += [("cold start: first `contourwalk run --no-video` (empty Numba cache: compiling)",
                              (f"**{c['contourwalk_run']:.1f} s** (kernel: import {c['import']:.1f} s + compile "
                              f"{c['first_run']:.1f} s)"), "≤ 15 s", c["contourwalk_run"] <= 15.0),
                             ("cached start: what the kernel costs a later start (import + cache load)",
                              f"**{w['kernel']:.2f} s** (whole run {w['contourwalk_run']:.1f} s)", "≤ 1 s",
                              w["kernel"] <= 1.0)]
                if "memory" in r:
                    m = r["memory"]
                    rows.append(("peak memory of `contourwalk run --no-video`",
                                 f"{m['peak_rss_mb']:.0f} MB (max RSS; {m['wall']:.1f} s wall)", "reported", None))
                if "render" in r:
                    v = r["render"]
                    rows.append(("video rendering", "unavailable: " + v["error"] if "error" in v else
                                 f"{v['render_fps']:.1f} frames/s ({v['width']}x{v['height']}, render + encode, "
                                 f"{v['backend']})", "reported", None))
        if "coldstart" not in a.skip:
            out = Path(tmp) / "cold.json"
            code, _, _ = run("bench_coldstart.py", ["--json", str(out)])
            codes["coldstart"] = code
            if code == 0:
                results["coldstart"] = c = json.loads(out.read_text())
                rows += [(("cold start on a fresh clone after `bash .ci/setup.sh`: the first `contourwalk run "
                           "--no-video` less the second"),
                          (f"**{c['extra']:.1f} s** ({c['first']['wall']:.1f} s against {c['second']['wall']:.1f} s; "
                           f"the first's compile_time {c['first']['compile_time']:.2f} s)"), "≤ 10 s", c["met"]),
                         ("what set-up costs (`bash .ci/setup.sh` in the fresh clone: venv, pip, the loop's compile)",
                          f"{c['setup']:.0f} s, of which compiling the loop {c['setup_compile_step'] or float('nan'):.1f} s",
                          "reported", None)]
        if a.before:
            out = Path(tmp) / "before_after.json"
            code, _, _ = run("bench_before_after.py", ["--before", a.before, "--json", str(out)]
                             + (["--reps", "1"] if a.quick else []))
            codes["before_after"] = code
            if code == 0:
                results["before_after"] = ba = json.loads(out.read_text())
                for what, r in ba["summary"].items():
                    rows.append((f"before ({ba['heads']['before']}) / after ({ba['heads']['after']}): {what}",
                                 (f"{r['before']['time']:.2f} s → {r['after']['time']:.2f} s = **{r['ratio']:.2f}** "
                                  f"(process CPU {r['ratio_cpu']:.2f})"), "≤ 1 (no run slower)", r["ratio"] <= 1.0))
        if "instructions" not in a.skip and shutil.which("valgrind"):
            out = Path(tmp) / "instr.json"
            code, _, _ = run("bench_instructions.py", ["--json", str(out)])
            codes["instructions"] = code
            if code == 0:
                results["instructions"] = r = json.loads(out.read_text())
                what = (f"instructions per step, closed loop / physics alone ({r['duration']:g} s, callgrind; "
                        "not moved by the machine's load)")
                result = (f"{r['closed_instructions_per_step'] / 1e3:.0f} k / "
                          f"{r['physics_instructions_per_step'] / 1e3:.0f} k = **{r['ratio']:.2f}**")
                rows.append((what, result, "reported", None))
        elif "instructions" not in a.skip:
            print("\n(bench_instructions.py skipped: valgrind is not installed)")
        if "gait" not in a.skip and (HERE / "bench_gait.py").exists():
            code, lines, wall = run("bench_gait.py", ["--repeat", "1" if a.quick else "3"])
            codes["gait"] = code
            verdict = last_matching(lines, "optimization:")
            results["gait"] = {"verdict": verdict, "exit": code, "wall": wall}
            rows.append(("gait optimizer from its initial guess (bench_gait.py)", verdict.replace("optimization: ", ""),
                         "≤ 60 s", code == 0))
        if "sweep" not in a.skip and (HERE / "bench_sweep.py").exists():
            code, lines, wall = run("bench_sweep.py", ["--runs", "8", "--repeat", "1"] if a.quick else [])
            codes["sweep"] = code
            verdict = "; ".join(last_matching(lines, w, "target") for w in ("projected", "speed-up"))
            results["sweep"] = {"verdict": verdict, "exit": code, "wall": wall}
            rows.append(("sweep throughput (bench_sweep.py)", verdict, "1000 × 5 s ≤ 5 min", None))
    loop = results.get("loop", {})
    vers = loop.get("versions", {})
    print(f"\n## Results ({started:%Y-%m-%d %H:%M %Z}; {os.cpu_count()} CPUs; "
          + ", ".join(f"{k} {vers[k]}" for k in ("python", "mujoco", "numpy", "scipy") if k in vers)
          + (f"; load average {loop['load_average'][0]:.2f} → {loop['load_average'][1]:.2f}" if loop else "") + ")\n")
    print("| what | result | target | met |")
    print("|---|---|---|---|")
    for what, result, target, ok in rows:
        print(f"| {what} | {result} | {target} | {'' if ok is None else ('yes' if ok else '**no**')} |")
    if loop.get("breakdown_us"):
        print("\nWhere a closed-loop step's time goes (µs per physics step, one run with timers):\n")
        print("| part | µs |")
        print("|---|---|")
        for k, v in loop["breakdown_us"].items():
            print(f"| {k} | {v:.1f} |")
    if a.json:
        Path(a.json).write_text(json.dumps({"date": started.isoformat(), **results}, indent=2) + "\n")
    return 0 if all(c == 0 for c in codes.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
