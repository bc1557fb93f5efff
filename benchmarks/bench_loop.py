"""The control loop's cost against MuJoCo's physics alone, the paper scenario's real-time factor,
the peak memory of ``contourwalk run --no-video`` and the video's rendering rate.

    python benchmarks/bench_loop.py [--reps 5] [--duration 15] [--render-seconds 5] [--json FILE]

* **Closed loop vs physics alone**, side by side in this one process: the paper scenario's closed
  loop (``Simulation.run``: mj_step1, the controller, mj_step2, logging, support measures, touchdown
  detection and fault checks; no video), then the same run's recorded inputs (``ctrl`` of every step
  and the weld/anchor switches at touchdowns) replayed open loop through ``mj_step`` on the same
  model from the same initial state.  MuJoCo is deterministic, so the replay retraces the closed
  loop exactly (the final-state difference is printed; it is 0).  Repeated ``--reps`` times,
  interleaved; the median cost per step of each and the median of the per-repetition ratios are
  reported, with the controller at every physics step and at the scenario's default control rate.
* **Real-time factor**: simulated seconds per wall second of the closed loop (no video), from the
  summary's ``wall_time``: the physics steps, the controller, the log, the touchdowns' resets (the
  rigid map's prediction, the gait family's blend: Python), s_d at every row, and the log's derived
  columns; not the compilation or the cache load before the run (the summary's ``compile_time``).
* **Ground**: after each repetition, ``scenarios/ground.yaml`` (no weld; the contact QP in the
  compiled loop): its real-time factor and its wall time against the paper run's just before it.
* **Start-up**: a cold start (an empty Numba cache: the kernel compiles) and a cached one, each in
  a child process: the import of contourwalk.hybrid.flow and the first run's extra time, and a whole
  ``contourwalk run --no-video``.
* **Peak memory**: the maximum resident set size of a ``contourwalk run --no-video`` child process
  (the whole command: start-up, initial state, simulation, log.npz, summary and figures).
* **Rendering**: frames per second of ``render.render_video`` (render + encode) over the first
  ``--render-seconds`` of the logged run, at the scenario's video size and frame rate.

The paper scenario needs the optimized gait ``controllers/gaits/default.yaml``; while that file is
missing, the benchmark runs a copy of the scenario with ``gait: handmade`` and says so.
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

# rendering: MuJoCo picks its OpenGL back-end when first imported (the memory benchmark's child
# process gets the environment as it was, so that it loads no OpenGL libraries it would not load)
from contourwalk.analysis.render import configure_gl

ENV_BEFORE = dict(os.environ)
configure_gl()

import mujoco
import numpy as np

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import default_scenario_path, scenario_from_dict
from contourwalk.config.yamlio import load_yaml

TARGET_RATIO = 2.0  # closed-loop cost per step <= 2 x physics alone, controller at every step
TARGET_RTF = 30.0  # simulated s per wall s, no video
TARGET_COLD = 15.0  # s: the first `contourwalk run` (compiling the kernel)
TARGET_CACHED = 1.0  # s: what the compiled kernel costs a later start (loading it from the cache)
TARGET_GROUND_RATIO = 1.5  # the ground run's wall time <= 1.5 x the paper run's (issue 17)


def paper_scenario_data() -> tuple[dict, str]:
    """The shipped paper scenario as a dict, and a note if its gait had to be replaced."""
    from contourwalk.control.gait import resolve_gait_path

    path = default_scenario_path()
    data = load_yaml(path)
    if not resolve_gait_path(data.get("gait", "default"), path.parent).exists():
        data["gait"] = "handmade"
        return data, f"{path.name} with gait: handmade (controllers/gaits/default.yaml does not exist yet)"
    return data, path.name


def make_scenario(data: dict, duration: float | None, control_dt: float | None | str):
    d = json.loads(json.dumps(data))  # a deep copy
    if duration is not None:
        d["duration"] = duration
    if control_dt != "default":
        d.setdefault("controller", {})["control_dt"] = control_dt
    return scenario_from_dict(d, "paper.yaml")


class Recorder:
    """Records what the loop changes in MjData besides ``ctrl``: the weld switches and anchor poses
    (Support.hold / release), keyed by the step before which they take effect."""

    def __init__(self, sim):
        self.events: dict[int, list] = {}
        sup = sim.support
        for name in ("hold", "release"):
            orig = getattr(sup, name)

            def wrapped(data, side, _orig=orig):
                _orig(data, side)
                self.events.setdefault(sim.log.n, []).append(
                    (data.eq_active.copy(), data.mocap_pos.copy(), data.mocap_quat.copy()))

            setattr(sup, name, wrapped)


def closed_loop(scn, wrap=None):
    """(sim, initial MjData copy, recorded events, CPU s of the loop) of one closed-loop run."""
    sim = build_simulation(scn)
    noise = sim.scenario.disturbances.noise
    if sim.scenario.disturbances.push or noise.q or noise.qd:
        raise SystemExit("bench_loop: the replay handles no pushes or sensor noise")
    d0 = mujoco.MjData(sim.m)
    for f in ("qpos", "qvel", "eq_active", "mocap_pos", "mocap_quat", "ctrl"):
        getattr(d0, f)[:] = getattr(sim.d, f)
    d0.time = sim.d.time
    rec = Recorder(sim)
    if wrap is not None:
        wrap(sim)
    c0 = time.process_time()
    sim.run()
    return sim, d0, rec.events, time.process_time() - c0


def replay(m, d0, u: np.ndarray, events: dict) -> tuple[float, float, mujoco.MjData]:
    """Physics alone: mj_step with the recorded inputs. Returns (wall s, CPU s, final data)."""
    d = mujoco.MjData(m)
    for f in ("qpos", "qvel", "eq_active", "mocap_pos", "mocap_quat", "ctrl"):
        getattr(d, f)[:] = getattr(d0, f)
    d.time = d0.time
    ctrl = d.ctrl
    steps = sorted(events)
    c0, t0 = time.process_time(), time.perf_counter()
    k, nxt = 0, steps[0] if steps else -1
    for i in range(u.shape[0]):
        if i == nxt:
            for eq, mp, mq in events[i]:
                d.eq_active[:], d.mocap_pos[:], d.mocap_quat[:] = eq, mp, mq
            k += 1
            nxt = steps[k] if k < len(steps) else -1
        ctrl[:] = u[i]
        mujoco.mj_step(m, d)
    return time.perf_counter() - t0, time.process_time() - c0, d


def ground_run(duration: float | None) -> tuple[float, float, float, str]:
    """scenarios/ground.yaml (support: contact, the contact QP in the compiled loop): (its summary's
    wall_time, CPU s, simulated s, stop reason)."""
    from contourwalk.app.scenario import SCENARIO_DIR, load_scenario

    sim = build_simulation(load_scenario(SCENARIO_DIR / "ground.yaml"), duration=duration)
    c0 = time.process_time()
    sim.run()
    return sim.wall_time, time.process_time() - c0, sim.log.n * sim.m.opt.timestep, sim.stop_reason


def compare(data: dict, reps: int, duration: float | None, control_dt, ground: bool = False) -> dict:
    """Closed loop against physics alone, ``reps`` interleaved repetitions; with ``ground``, the
    ground scenario's run after each (its wall time against the paper run's just before)."""
    closed, physics, ratios, closed_cpu, physics_cpu, ratios_cpu = [], [], [], [], [], []
    ground_walls, ground_cpus, ground_ratios, ground_ratios_cpu = [], [], [], []
    info = {}
    for _ in range(reps):
        scn = make_scenario(data, duration, control_dt)
        sim, d0, events, cpu_c = closed_loop(scn)
        n = sim.log.n
        wall_p, cpu_p, dp = replay(sim.m, d0, sim.log.u[:n], events)
        if ground:
            wall_g, cpu_g, sim_g, stop_g = ground_run(duration)
            ground_walls.append(wall_g)
            ground_cpus.append(cpu_g)
            ground_ratios.append(wall_g / sim.wall_time)
            ground_ratios_cpu.append(cpu_g / cpu_c)
        c, p = sim.wall_time / n, wall_p / n
        closed.append(c)
        physics.append(p)
        ratios.append(c / p)
        closed_cpu.append(cpu_c / n)
        physics_cpu.append(cpu_p / n)
        ratios_cpu.append(cpu_c / cpu_p)
        info = {"steps": n, "sim_time": n * sim.m.opt.timestep, "stop_reason": sim.stop_reason,
                "replay_max_state_diff": float(max(np.max(np.abs(dp.qpos - sim.d.qpos)),
                                                   np.max(np.abs(dp.qvel - sim.d.qvel)))),
                "timestep": sim.m.opt.timestep,
                "control_dt": scn.file.controller.control_dt or sim.m.opt.timestep, "sim": sim,
                "impacts": len(sim.impacts)}
    med = statistics.median
    cl, ph = med(closed), med(physics)
    info.update(closed_us=cl * 1e6, physics_us=ph * 1e6, ratio=med(ratios), ratio_min=min(ratios),
                ratio_max=max(ratios), rtf=info["timestep"] / cl,
                closed_cpu_us=med(closed_cpu) * 1e6, physics_cpu_us=med(physics_cpu) * 1e6,
                ratio_cpu=med(ratios_cpu), rtf_cpu=info["timestep"] / med(closed_cpu),
                closed_all_us=[x * 1e6 for x in closed], physics_all_us=[x * 1e6 for x in physics])
    if ground:
        g = med(ground_walls)
        info["ground"] = {"wall": g, "rtf": sim_g / g, "rtf_cpu": sim_g / med(ground_cpus), "ratio_to_paper": med(ground_ratios),
                          "ratio_to_paper_min": min(ground_ratios), "ratio_to_paper_max": max(ground_ratios),
                          "ratio_to_paper_cpu": med(ground_ratios_cpu), "sim_time": sim_g, "stop_reason": stop_g}
    return info


def peak_memory(data: dict) -> dict:
    """Peak RSS (MB) and wall time of ``contourwalk run --no-video`` in a child process."""
    with tempfile.TemporaryDirectory() as tmp:
        cfg = Path(tmp) / "paper.yaml"
        import yaml

        cfg.write_text(yaml.safe_dump(data, sort_keys=False))
        cmd = [sys.executable, "-m", "contourwalk.app.cli", "run", "--config", str(cfg), "--no-video", "--quiet",
               "--out", str(Path(tmp) / "out")]
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV_BEFORE)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        err = proc.stderr.read().decode(errors="replace").strip()
        proc.stderr.close()
        summary = json.loads((Path(tmp) / "out" / "summary.json").read_text()) if status == 0 else {}
    return {"peak_rss_mb": usage.ru_maxrss / 1024.0, "wall": wall, "status": os.waitstatus_to_exitcode(status),
            "stderr": err, "loop_rtf": summary.get("real_time_factor")}


STARTUP = """
import sys, time
t0 = time.perf_counter()
from contourwalk.hybrid import flow  # numba, MuJoCo's C API and its layout check
t1 = time.perf_counter()
from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import scenario_from_dict
import json
sim = build_simulation(scenario_from_dict(json.loads(sys.argv[1]), "paper.yaml"), duration=0.002)
t2 = time.perf_counter()
sim.run()  # the compiled loop: compiled now, or loaded from the cache
t3 = time.perf_counter()
print(t1 - t0, t3 - t2)
"""


def startup(data: dict) -> dict:
    """What the compiled kernel costs a process's start: cold (an empty Numba cache: compiling) and
    cached (the second start), each as (import of contourwalk.hybrid.flow, the first run's extra time);
    and the wall time of a whole cold and cached ``contourwalk run --no-video``."""
    import yaml

    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        env = {**ENV_BEFORE, "NUMBA_CACHE_DIR": str(Path(tmp) / "numba")}
        for kind in ("cold", "cached"):
            res = subprocess.run([sys.executable, "-c", STARTUP, json.dumps(data)], env=env, capture_output=True,
                                 text=True, check=True)
            imp, first = map(float, res.stdout.split()[-2:])
            out[kind] = {"import": imp, "first_run": first, "kernel": imp + first}
        cfg = Path(tmp) / "paper.yaml"
        cfg.write_text(yaml.safe_dump(data, sort_keys=False))
        env["NUMBA_CACHE_DIR"] = str(Path(tmp) / "numba2")
        for kind in ("cold", "cached"):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "contourwalk.app.cli", "run", "--config", str(cfg), "--no-video", "--quiet",
                            "--out", str(Path(tmp) / "out")], env=env, capture_output=True, check=True)
            out[kind]["contourwalk_run"] = time.perf_counter() - t0
    return out


def render_rate(sim, video: dict, seconds: float) -> dict:
    from contourwalk.analysis import render

    log = sim.log.arrays()
    keep = log["t"] <= log["t"][0] + seconds
    with tempfile.TemporaryDirectory() as tmp:
        try:
            info = render.render_video(sim.m, log["qpos"][keep], log["t"][keep], Path(tmp) / "bench.mp4",
                                       s_d_values=log["s_d"][keep, 0], fps=video["fps"], width=video["width"],
                                       height=video["height"])
        except render.RenderingUnavailable as exc:
            return {"error": str(exc)}
    return info


def versions() -> dict:
    import platform

    import scipy

    return {"python": platform.python_version(), "mujoco": mujoco.__version__, "numpy": np.__version__,
            "scipy": scipy.__version__, "cpus": os.cpu_count(), "machine": platform.machine()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5, help="repetitions (default: %(default)s)")
    ap.add_argument("--duration", type=float, default=None, help="simulated s per run (default: the scenario's)")
    ap.add_argument("--render-seconds", type=float, default=5.0,
                    help="simulated s of video to render (default: %(default)s; 0: skip)")
    ap.add_argument("--no-memory", action="store_true", help="skip the peak-memory run")
    ap.add_argument("--no-startup", action="store_true", help="skip the cold and cached start-up runs")
    ap.add_argument("--no-ground", action="store_true", help="skip the ground scenario's runs")
    ap.add_argument("--json", help="also write the results to this file")
    a = ap.parse_args(argv)
    data, note = paper_scenario_data()
    load0 = os.getloadavg()[0]
    print(f"scenario: {note}; load average {load0:.2f} on {os.cpu_count()} CPUs; " +
          ", ".join(f"{k} {v}" for k, v in versions().items() if k in ("python", "mujoco", "numpy", "scipy")))
    every = compare(data, a.reps, a.duration, None, ground=not a.no_ground)
    default_dt = (data.get("controller") or {}).get("control_dt")
    dflt = every if default_dt is None else compare(data, a.reps, a.duration, "default")
    res = {"scenario": note, "versions": versions(), "reps": a.reps}
    for key, r in (("every_step", every), ("default_rate", dflt)):
        res[key] = {k: v for k, v in r.items() if k != "sim"}
    print(f"timestep {every['timestep'] * 1e3:g} ms; {every['steps']} steps ({every['sim_time']:.2f} s simulated, "
          f"{every['stop_reason']}, {every['impacts']} touchdowns); median of {a.reps} repetitions")
    print(f"  replay retraces the closed loop: max |state difference| at the end = {every['replay_max_state_diff']:.3g}")
    rows = [("controller at every physics step", every)]
    if dflt is not every:
        rows.append((f"default control rate ({dflt['control_dt'] * 1e3:g} ms)", dflt))
    else:
        print("  the scenario's default control rate is every physics step")
    for label, r in rows:
        print(f"  {label}: closed loop {r['closed_us']:.1f} µs/step, physics alone {r['physics_us']:.1f} µs/step, "
              f"ratio {r['ratio']:.2f} (min {r['ratio_min']:.2f}, max {r['ratio_max']:.2f}; target <= {TARGET_RATIO:g}); "
              f"real-time factor {r['rtf']:.1f} (target >= {TARGET_RTF:g})")
        print(f"    in CPU time: closed loop {r['closed_cpu_us']:.1f} µs/step, physics alone {r['physics_cpu_us']:.1f} "
              f"µs/step, ratio {r['ratio_cpu']:.2f}, real-time factor {r['rtf_cpu']:.1f}")
    if "ground" in every:
        g = every["ground"]
        print(f"  ground scenario (support: contact, the contact QP; {g['sim_time']:.2f} s simulated, {g['stop_reason']}): "
              f"wall_time {g['wall']:.2f} s, real-time factor {g['rtf']:.1f} (target >= {TARGET_RTF:g}; CPU time "
              f"{g['rtf_cpu']:.1f}); {g['ratio_to_paper']:.2f} x the paper run's wall_time just before it (min "
              f"{g['ratio_to_paper_min']:.2f}, max {g['ratio_to_paper_max']:.2f}; CPU time {g['ratio_to_paper_cpu']:.2f}; "
              f"target <= {TARGET_GROUND_RATIO:g})")
    if not a.no_startup:
        st = startup(data)
        res["startup"] = st
        for kind, target in (("cold", TARGET_COLD), ("cached", TARGET_CACHED)):
            r = st[kind]
            print(f"  {kind} start: import of the kernel {r['import']:.2f} s + first run {r['first_run']:.2f} s = "
                  f"{r['kernel']:.2f} s; whole `contourwalk run --no-video` {r['contourwalk_run']:.1f} s "
                  f"(target <= {target:g} s {'for the kernel' if kind == 'cached' else 'for the run'})")
    if not a.no_memory:
        mem = peak_memory(data)
        res["memory"] = mem
        print(f"  contourwalk run --no-video: peak RSS {mem['peak_rss_mb']:.0f} MB, {mem['wall']:.1f} s wall "
              f"(exit {mem['status']}; loop real-time factor {mem['loop_rtf'] or float('nan'):.1f})")
        if mem["status"] != 0:
            print(f"    stderr: {mem['stderr']}")
    if a.render_seconds > 0:
        scn = make_scenario(data, None, None)
        vid = render_rate(every["sim"], scn.file.video.model_dump(), a.render_seconds)
        res["render"] = {k: v for k, v in vid.items() if k != "path"}
        if "error" in vid:
            print(f"  video: rendering unavailable ({vid['error']})")
        else:
            print(f"  video: {vid['frames']} frames {vid['width']}x{vid['height']} at {vid['fps']:g} fps in "
                  f"{vid['seconds']:.1f} s: {vid['render_fps']:.1f} frames/s rendered and encoded ({vid['backend']})")
    res["load_average"] = [load0, os.getloadavg()[0]]
    print(f"  load average at the end {res['load_average'][1]:.2f}")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
