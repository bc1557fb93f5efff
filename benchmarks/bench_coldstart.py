"""Cold start as a new user meets it: a fresh clone, the README's set-up, then the first and the second
``contourwalk run --no-video``.

    python benchmarks/bench_coldstart.py [--json FILE] [--keep DIR]

Clones this repository's committed HEAD (uncommitted changes are not in the clone) into a temporary
directory, runs ``bash .ci/setup.sh`` there (the venv, the project installed, and the loop compiled
into Numba's cache beside the sources), then ``.venv/bin/contourwalk run --no-video`` twice.  Prints
the set-up's wall time (and what its compile step took), each run's wall time with its summary's
``compile_time`` and ``real_time_factor``, and the first run's extra time over the second: the target
(issue 17) is at most 10 s.  About 2 minutes here (most of it pip).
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
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET_EXTRA = 10.0  # s: the first run's extra time over the second


def timed(cmd: list[str], cwd: Path) -> tuple[float, subprocess.CompletedProcess]:
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"bench_coldstart: {' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return wall, p


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="also write the results to this file")
    ap.add_argument("--keep", help="clone into this (new) directory and keep it")
    a = ap.parse_args(argv)
    tmp = Path(a.keep) if a.keep else Path(tempfile.mkdtemp(prefix="coldstart-"))
    clone = tmp / "contourwalk"
    load0 = os.getloadavg()[0]
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
        subprocess.run(["git", "clone", "--quiet", "--no-hardlinks", str(ROOT), str(clone)], check=True)
        env_note = {k: os.environ[k] for k in ("NUMBA_CACHE_DIR", "NUMBA_DISABLE_JIT") if k in os.environ}
        if env_note:
            print(f"note: {env_note} is set and applies to the clone too")
        setup, p = timed(["bash", ".ci/setup.sh"], clone)
        m = re.search(r"the loop compiled in ([0-9.]+) s", p.stdout)
        compile_step = float(m.group(1)) if m else None
        runs = []
        for k in ("first", "second"):
            wall, _ = timed([str(clone / ".venv/bin/contourwalk"), "run", "--no-video", "--quiet", "--out",
                             str(tmp / k)], clone)
            s = json.loads((tmp / k / "summary.json").read_text())
            runs.append({"wall": wall, "compile_time": s.get("compile_time"), "wall_time": s["wall_time"],
                         "real_time_factor": s["real_time_factor"]})
    finally:
        if not a.keep:
            shutil.rmtree(tmp, ignore_errors=True)
    extra = runs[0]["wall"] - runs[1]["wall"]
    res = {"commit": head, "setup": setup, "setup_compile_step": compile_step, "first": runs[0], "second": runs[1],
           "extra": extra, "target": TARGET_EXTRA, "met": extra <= TARGET_EXTRA,
           "load_average": [load0, os.getloadavg()[0]]}
    print(f"fresh clone of {head}; load average {load0:.2f} on {os.cpu_count()} CPUs")
    print(f"  set-up (bash .ci/setup.sh): {setup:.1f} s"
          + (f", of which compiling the loop {compile_step:.1f} s" if compile_step is not None else ""))
    for k, r in zip(("first", "second"), runs):
        print(f"  {k} `contourwalk run --no-video`: {r['wall']:.1f} s (summary: compile_time "
              f"{r['compile_time'] if r['compile_time'] is None else round(r['compile_time'], 2)} s, wall_time "
              f"{r['wall_time']:.2f} s, real-time factor {r['real_time_factor']:.1f})")
    print(f"cold start: the first run takes {extra:.1f} s more than the second (target <= {TARGET_EXTRA:g} s: "
          f"{'met' if res['met'] else 'NOT met'}); load average at the end {res['load_average'][1]:.2f}")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
