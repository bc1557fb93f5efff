"""A scenario from file to results: build the plant, gait, s_d and controller, run, and write
summary.json, log.npz, the three figures and the video.  Used by ``contourwalk run``."""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from .analysis import summarize
from .errors import ConfigError
from .gait import Gait, resolve_gait_path
from .manifold import ManifoldEvaluator
from .model import Biped
from .scenario import Scenario
from .sim import SimOptions, Simulation
from .yamlio import atomic_write_text


def make_controller(scn: Scenario, plant: Biped, gait: Gait):
    """The scenario's controller, with its own model when the scenario asks for a mismatch."""
    from contourwalk.controllers import make as make_ctrl

    scale = scn.controller.get("model_mass_scale", 1.0)
    cbiped = plant if scale == 1.0 else Biped(plant.params.replace(mass_scale=plant.params.mass_scale * scale))
    ctrl = make_ctrl(scn.controller["type"], cbiped, gait, scn.s_d, kp=scn.controller["kp"],
                     kd=scn.controller["kd"], check_condition_every=50)
    return ctrl, cbiped


def load_gait_for(scn: Scenario, plant: Biped) -> Gait:
    path = resolve_gait_path(scn.gait, scn.base_dir)
    if not path.exists():
        raise ConfigError(scn.source, "gait", f"gait file not found: {path}")
    if scn.gait_model_check == "strict":
        return Gait.load(path, expect_hash=plant.hash())
    gait = Gait.load(path)
    if gait.model_hash and gait.model_hash != plant.hash():
        print(f"contourwalk: warning: {path} was made for model {gait.model_hash}, this one is {plant.hash()}; "
              "its hybrid invariance does not carry over", file=sys.stderr)
    return gait


def initial_state(scn: Scenario, plant: Biped, gait: Gait):
    """Left stance at the scenario's phase, with the outputs y(0) = scenario errors and ẏ(0) = 0.

    The hip starts at x_h(0) = s_d(0) + position error; the stance foot is placed accordingly.
    """
    ev = ManifoldEvaluator(plant, gait)
    theta = gait.theta0 + scn.phase * gait.step_length
    s0, v0, a0 = scn.s_d(0.0)
    x_st = s0 - theta
    q0 = ev.configuration("L", theta, x_st)
    try:
        q0 = ev.solve_outputs(q0, "L", x_st, 0.0, scn.s_d, scn.errors)
    except (ValueError, np.linalg.LinAlgError):
        raise ConfigError(scn.source, "initial.errors", "no configuration has these initial output errors") from None
    st = ev.state("L", theta, v0, a0, x_st=x_st, qpos=q0)
    return st.qpos, st.qvel


@dataclass
class RunResult:
    sim: Simulation
    summary: dict
    out_dir: Path
    video: Path | None
    files: list[Path]


class Progress:
    """A one-line progress bar on stderr."""

    def __init__(self, enabled: bool = True, stream=None):
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self._last = 0.0
        self._t0 = time.perf_counter()

    def __call__(self, t, total, steps, done=False):
        if not self.enabled:
            return
        now = time.perf_counter()
        if not done and now - self._last < 0.2:
            return
        self._last = now
        frac = min(1.0, t / total) if total > 0 else 1.0
        n = int(30 * frac)
        bar = "#" * n + "-" * (30 - n)
        self.stream.write(f"\r  sim [{bar}] {t:6.2f}/{total:.2f} s  steps {steps:3d}  wall {now - self._t0:6.1f} s")
        if done:
            self.stream.write("\n")
        self.stream.flush()


def no_mujoco_log_file() -> None:
    """MuJoCo's default log handler appends every warning to MUJOCO_LOG.TXT in the working directory.
    The command-line tool and the sweep's workers report MuJoCo's warnings themselves (stop_reason,
    summary.json) and MuJoCo still prints them: they leave no such file in the user's directory.
    (MjLogConfig is MuJoCo 4's; an older MuJoCo keeps its default.)"""
    cfg = getattr(mujoco, "MjLogConfig", None)
    if cfg is not None:
        c = cfg.get()
        c.logto_file = False
        c.set()


def save_log(path: Path, sim: Simulation) -> None:
    """log.npz: per-step arrays + impacts, written atomically (contourwalk.log)."""
    sim.log.save(path, sim.impacts)


def build_simulation(scn: Scenario, duration: float | None = None) -> Simulation:
    """The plant, gait, controller and initial state of ``scn``, ready to ``run()``.

    ``duration`` overrides the scenario's (s_d is checked over the new length).  The controller is
    ``sim.ctrl``, the gait ``sim.ctrl.gait``.  Raises ConfigError for what the files cannot give.
    """
    if duration is not None:
        if not duration > 0:
            raise ConfigError(None, "--duration", f"expected a positive number of seconds, got {duration}")
        scn.duration = float(duration)
        scn.s_d.check(scn.duration, scn.source, "s_d")
    plant = Biped(scn.model)
    gait = load_gait_for(scn, plant)
    ctrl, cbiped = make_controller(scn, plant, gait)
    qpos0, qvel0 = initial_state(scn, plant, gait)
    opts = SimOptions(duration=scn.duration, support=scn.support, control_dt=scn.controller["control_dt"],
                      push=scn.pushes or None, noise_q=scn.noise_q, noise_qd=scn.noise_qd, seed=scn.noise_seed)
    return Simulation(plant, ctrl, qpos0, qvel0, "L", scn.s_d, opts, controller_model=cbiped.model)


def run_scenario(scn: Scenario, out_dir: Path | None = None, video: Path | None | bool = None,
                 duration: float | None = None, progress: bool = True, figures: bool = True,
                 log: bool = True) -> RunResult:
    """Run ``scn`` and write its results.  ``video``: a path, None (default videos/<name>.mp4) or False;
    ``log=False`` skips log.npz.

    Every file is written atomically; log.npz and summary.json are written before the figures and
    the video, so an interrupt while those render still leaves both whole.
    """
    sim = build_simulation(scn, duration)
    plant, ctrl = sim.plant, sim.ctrl
    sim.run(progress=Progress(progress))
    out_dir = Path(out_dir) if out_dir is not None else Path("runs") / scn.name
    out_dir.mkdir(parents=True, exist_ok=True)
    arrays = sim.log.arrays()
    summary = summarize(arrays, sim.impacts, scenario=scn.name, support=scn.support, stop_reason=sim.stop_reason,
                        stop_message=sim.stop_message, wall_time=sim.wall_time, kp=ctrl.kp, kd=ctrl.kd,
                        timestep=plant.model.opt.timestep)
    summary["gait"] = ctrl.gait.name
    summary["controller"] = ctrl.name
    summary["timestep"] = plant.model.opt.timestep
    summary["control_dt"] = scn.controller["control_dt"] or plant.model.opt.timestep
    files = []
    if log:
        save_log(out_dir / "log.npz", sim)
        files.append(out_dir / "log.npz")

    def write_summary():
        atomic_write_text(out_dir / "summary.json", json.dumps(_jsonable(summary), indent=2) + "\n")

    write_summary()
    files.append(out_dir / "summary.json")
    if figures and len(arrays["t"]) > 1:
        from .figures import write_figures

        files += write_figures(arrays, [i.t for i in sim.impacts], out_dir, scn.name)
    video_path = None
    if video is not False and len(arrays["t"]) > 1:
        video_path = Path(video) if video else Path("videos") / f"{scn.name}.mp4"
        summary["video"] = _render(plant, arrays, scn, video_path)
        if summary["video"].get("error"):
            video_path = None
        write_summary()
    return RunResult(sim, summary, out_dir, video_path, files)


def _render(plant: Biped, log: dict, scn: Scenario, path: Path) -> dict:
    from . import render

    try:
        info = render.render_video(plant.model, log["qpos"], log["t"], path, s_d_values=log["s_d"][:, 0],
                                   fps=scn.video["fps"], width=scn.video["width"], height=scn.video["height"])
        return {"path": str(path), **{k: v for k, v in info.items() if isinstance(v, (int, float, str))}}
    except render.RenderingUnavailable as exc:
        print(f"contourwalk: video skipped: {exc}", file=sys.stderr)
        return {"error": str(exc)}


def _jsonable(x):
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return None if not np.isfinite(x) else float(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    return x
