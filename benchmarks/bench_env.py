"""The Gymnasium environment's speed (contourwalk.envs, the ``gym`` extra): environment steps per second at
``frame_skip`` 10, and its overhead over the same physics in the compiled loop.

    python benchmarks/bench_env.py [--reps 5] [--duration 5] [--frame-skip 10] [--json FILE]

Side by side in this one process, interleaved ``--reps`` times, on the paper scenario (``support: held``,
the controller compiled, every physics step):

* **loop**: ``Simulation.advance`` over the whole run in the loop's own chunks (what ``contourwalk run``
  does, without the log's derived columns, which the environment does not compute either);
* **env**: ``gymnasium.make("contourwalk/Paper-v0")`` (with Gymnasium's default wrappers, as a user gets
  it) stepped with a zero action until ``truncated``: the same physics steps and the same log (a zero
  action is the paper's closed loop), plus the per-step Python: the action into eq. (13)'s residual, the
  observation, the reward, ``info``.

Reported: the median cost per physics step of each (wall and this process's CPU time), the environment's
steps per second, and the median of the per-repetition overheads env / loop - 1 (target <= 30 %).  The
environment's ``reset`` (building the run: about 0.1 s) is not in the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

import mujoco
import numpy as np

TARGET_OVERHEAD = 0.30


def _loop(scn) -> tuple[float, float, int]:
    from contourwalk.app.runner import build_simulation

    sim = build_simulation(scn)
    w0, c0 = time.perf_counter(), time.process_time()
    sim.advance(sim.n_steps)
    return time.perf_counter() - w0, time.process_time() - c0, sim.log.n


def _env(env) -> tuple[float, float, int, int]:
    action = np.zeros(env.action_space.shape, np.float32)
    env.reset(seed=0)
    n_env = 0
    first = env.unwrapped.sim.log.n
    w0, c0 = time.perf_counter(), time.process_time()
    while True:
        _, _, terminated, truncated, _ = env.step(action)
        n_env += 1
        if terminated or truncated:
            break
    w, c = time.perf_counter() - w0, time.process_time() - c0
    return w, c, env.unwrapped.sim.log.n - first, n_env


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--duration", type=float, default=5.0, help="simulated seconds per run")
    ap.add_argument("--frame-skip", type=int, default=10)
    ap.add_argument("--json", metavar="FILE")
    a = ap.parse_args(argv)
    import gymnasium as gym

    import contourwalk as cw
    import contourwalk.envs

    scn = cw.load("paper", duration=a.duration)
    env = gym.make("contourwalk/Paper-v0", duration=a.duration, frame_skip=a.frame_skip)
    _loop(cw.load("paper", duration=0.2))  # compile / load the kernel, warm the caches
    _env(gym.make("contourwalk/Paper-v0", duration=0.2, frame_skip=a.frame_skip))
    rows = []
    for _ in range(a.reps):
        lw, lc, ln = _loop(scn)
        ew, ec, en, n_env = _env(env)
        rows.append({"loop_wall_us": lw / ln * 1e6, "loop_cpu_us": lc / ln * 1e6, "env_wall_us": ew / en * 1e6,
                     "env_cpu_us": ec / en * 1e6, "env_steps_per_s": n_env / ew, "physics_steps": en,
                     "overhead_wall": (ew / en) / (lw / ln) - 1, "overhead_cpu": (ec / en) / (lc / ln) - 1})
    env.close()
    med = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
    load = os.getloadavg()
    print(f"MuJoCo {mujoco.__version__}, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on "
          f"{os.cpu_count()} cores; paper scenario, {a.duration:g} s, frame_skip {a.frame_skip}, {a.reps} reps")
    print(f"  loop (Simulation.advance):   {med['loop_wall_us']:6.1f} us per physics step wall, "
          f"{med['loop_cpu_us']:6.1f} CPU")
    print(f"  env (gymnasium.make + step): {med['env_wall_us']:6.1f} us per physics step wall, "
          f"{med['env_cpu_us']:6.1f} CPU; {med['env_steps_per_s']:.0f} env steps/s")
    print(f"  env overhead over the loop: {med['overhead_wall']:+.1%} wall, {med['overhead_cpu']:+.1%} CPU "
          f"(median of {a.reps}; per rep wall: " + ", ".join(f"{r['overhead_wall']:+.0%}" for r in rows)
          + f"); target <= {TARGET_OVERHEAD:.0%}: " + ("met" if med["overhead_cpu"] <= TARGET_OVERHEAD else "NOT met"))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"median": med, "reps": rows, "load": load, "mujoco": mujoco.__version__}, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
