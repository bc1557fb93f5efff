"""An experiment for issue 5, not part of contourwalk: what the closed loop's per-step work costs
when it is compiled, against physics alone.

    python benchmarks/experiments/compiled_floor.py [--reps 5]

Runs the paper scenario's closed loop in Python once, records its inputs (as bench_loop.py does),
compiles compiled_floor.c with gcc against the MuJoCo wheel's headers and library, and replays the
run twice in C: physics alone, and physics with the controller's and the loop's work of the same
sizes done in C between mj_step1 and mj_step2 (see the C file's header).  Prints the cost per step of
both and their ratio: the ratio a compiled controller could reach, for the decision the issue's
2 x target needs (the project itself is pure Python).  Needs gcc.
"""

from __future__ import annotations

import argparse
import shutil
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import bench_loop as bl


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5, help="repetitions of each replay (best of)")
    a = ap.parse_args(argv)
    if shutil.which("gcc") is None:
        print("compiled_floor: needs gcc", file=sys.stderr)
        return 2
    data, note = bl.paper_scenario_data()
    sim, d0, events, _ = bl.closed_loop(bl.make_scenario(data, None, None))
    n, m, b = sim.log.n, sim.m, sim.plant
    mj = Path(mujoco.__file__).parent
    lib = next(mj.glob("libmujoco.so*"))
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        exe = tmp / "compiled_floor"
        subprocess.run(["gcc", "-O2", "-march=native", str(HERE / "compiled_floor.c"), "-I", str(mj / "include"),
                        str(lib), f"-Wl,-rpath,{mj}", "-lm", "-o", str(exe)], check=True)
        mujoco.mj_saveModel(m, str(tmp / "model.mjb"), None)
        sites = [b.site_trunk_top, b.sole["L"], b.sole["R"], 0, 0, 0]
        bodies = [int(m.site_bodyid[b.site_trunk_top]), b.foot["L"], b.foot["R"]]
        steps = sorted(events)
        evs = [(s, eq, mp, mq) for s in steps for eq, mp, mq in events[s]]
        with open(tmp / "run.bin", "wb") as f:
            f.write(struct.pack("ii", n, len(evs)))
            f.write(struct.pack("6i", *sites))
            f.write(struct.pack("3i", *bodies))
            f.write(np.concatenate([d0.qpos, d0.qvel, d0.eq_active.astype(float), d0.mocap_pos.ravel(),
                                    d0.mocap_quat.ravel()]).tobytes())
            f.write(np.ascontiguousarray(sim.log.u[:n]).tobytes())
            for s, eq, mp, mq in evs:
                f.write(struct.pack("i", s))
                f.write(np.concatenate([eq.astype(float), mp.ravel(), mq.ravel()]).tobytes())
        res = {0: [], 1: []}
        final = {}
        for _ in range(3):  # interleaved
            for mode in (0, 1):
                out = subprocess.run([str(exe), str(tmp / "model.mjb"), str(tmp / "run.bin"), str(mode), str(a.reps)],
                                     check=True, capture_output=True, text=True).stdout.split()
                res[mode].append(float(out[0]))
                final[mode] = float(out[2])
    phys, ctl = min(res[0]), min(res[1])
    print(f"{note}: {n} steps of {m.opt.timestep * 1e3:g} ms, best of {3 * a.reps} replays each")
    print(f"  final x of the pelvis: Python closed loop {sim.d.qpos[0]:.9g}, C replays {final[0]:.9g} / {final[1]:.9g}")
    print(f"  physics alone {phys:.2f} µs/step; with the controller's and the loop's work in C {ctl:.2f} µs/step; "
          f"ratio {ctl / phys:.2f} (target <= 2); real-time factor {m.opt.timestep / (ctl * 1e-6):.0f}")
    print(f"  Python closed loop of the same run: {sim.wall_time / n * 1e6:.1f} µs/step")
    return 0


if __name__ == "__main__":
    sys.exit(main())
