"""A scenario from file to results: build the plant, gait, s_d and controller, run, and write
summary.json, log.npz, the three figures and the video.  Used by ``contourwalk run`` and the API.  The pieces
(controller, gait, initial state, standing start) come from contourwalk.app.assemble."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from contourwalk.analysis.metrics import summarize
from contourwalk.app.assemble import (
    check_initial_feet,
    controller_gains,
    gait_lift_tol,
    initial_state,
    load_gait_for,
    make_controller,
    scenario_warning,
    standing_start,
    standing_summary,
    start_edge,
    start_feet_apart,
    start_hip_strategy,
    start_quick_step,
    start_rebase,
    start_recovery,
    start_settled_return,
    start_speed_gait,
    start_stepping,
)
from contourwalk.app.progress import Progress, status, video_progress_bar  # (where they always were)
from contourwalk.app.scenario import Scenario
from contourwalk.config.atomic import write_json
from contourwalk.config.errors import ConfigError
from contourwalk.config.scenario_schema import check_duration
from contourwalk.hybrid.simulation import Simulation
from contourwalk.model.biped import Biped


@dataclass
class RunResult:
    """A finished run: ``summary`` (summary.json's keys), ``log`` (log.npz's arrays, by the same names),
    where the files went, and figures on demand."""

    sim: Simulation
    summary: dict
    out_dir: Path | None
    video: Path | None
    files: list[Path]
    scenario: Scenario | None = None
    _log: dict | None = field(default=None, repr=False)

    @property
    def log(self) -> dict[str, np.ndarray]:
        """log.npz's arrays: ``time``, ``q``, ``qdot``, ``u``, ``y``, ... (README, "What a run gives")."""
        if self._log is None:
            self._log = log_arrays(self.sim)
        return self._log

    @property
    def interrupted(self) -> bool:
        return self.summary.get("stop_reason") == "interrupted"

    def figures(self, out_dir: str | Path | None = None) -> list[Path]:
        """Draw contour.png, position.png, pattern.png (into ``out_dir``, default the run's folder)."""
        from contourwalk.analysis.figures import write_figures

        out = Path(out_dir) if out_dir is not None else (self.out_dir or Path("."))
        name = self.summary.get("scenario", "run")
        return write_figures(self.log, [i.t for i in self.sim.impacts], out, name,
                             sway=bool(self.summary.get("gait_sway")))

    def report_lines(self) -> list[str]:
        """What ``contourwalk run`` prints: only figures that hold for this run, else n/a."""
        lines = report_lines(self.summary, self.out_dir, self.files, self.video)
        if self.sim.stop_traceback is not None:  # an exception ended the run: what and where (e.g. in your code)
            where = f" (at {self.sim.stop_location})" if self.sim.stop_location else ""
            lines.insert(1, f"  {self.summary['stop_reason']}: {self.sim.stop_message}{where}")
        return lines

    def exit_status(self) -> int:
        """0 completed, 130 interrupted, 1 any other stop."""
        r = self.summary.get("stop_reason")
        return 0 if r == "completed" else (130 if r == "interrupted" else 1)


def _fmt(x, scale: float = 1.0, unit: str = "", spec: str = ".2f") -> str:
    return "n/a" if x is None else f"{x * scale:{spec}}{unit}"


def report_lines(s: dict, out_dir, files, video) -> list[str]:
    lines = [(f"{s['scenario']}: {s['stop_reason']} after {s['sim_time']:.2f} s simulated, {s['steps']} steps, "
              f"{s['wall_time']:.1f} s wall")]
    if s.get("contour_error_max_last_5s") is not None:
        w = min(5.0, s["sim_time"])
        rate = s.get("output_decay_rate")
        pole = s.get("designed_pole")
        designed = f" (designed {-pole:.3g})" if pole is not None else (
            " (designed: n/a, the controller's own law)" if s.get("designed_pole_note")
            else " (designed: n/a, gains not one double pole)")
        curved = s.get("contour", "line") != "line"  # a curved contour's errors: r_c, r_m - s_d (docs/contours.md)
        contour = ("|r_c" if curved else "|y_h") + (" - sigma|" if s.get("gait_sway") else "|")
        position = "|r_m - s_d|" if curved else "|x_h - s_d|"
        lines.append(f"  last {w:g} s: {contour} <= {_fmt(s['contour_error_max_last_5s'], 1e3, ' mm')}, "
                     f"{position} <= {_fmt(s['position_error_max_last_5s'], 1e3, ' mm')}; "
                     f"decay rate {_fmt(rate, 1.0, ' 1/s', '.1f')}{designed}")
    names = ", ".join(Path(f).name for f in files)
    lines.append(f"  wrote {out_dir}/: {names}" + (f"; video {video}" if video else ""))
    return lines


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


def log_arrays(sim: Simulation) -> dict[str, np.ndarray]:
    """The run's log by log.npz's names: per-step arrays (``time``, ``q``, ``qdot``, ``contact_wrench``, ...)
    and per impact ``impact_*`` (contourwalk.hybrid.log)."""
    return sim.log.saved(sim.impacts)


def save_log(path: Path, sim: Simulation, arrays: dict | None = None) -> None:
    """log.npz: :func:`log_arrays`, written atomically."""
    sim.log.save(path, sim.impacts, arrays)


def late_pushes(scn: Scenario) -> list[tuple[str, float]]:
    """The pushes that start at or after the run's end (key path, start in s): they would never act (a push
    of zero force is no push, and is left alone)."""
    raw = (scn.raw.get("disturbances") or {}).get("push")
    one = isinstance(raw, dict)  # (one push written as a mapping: its key has no index)
    return [(f"disturbances.push{'' if one else f'.{k}'}.start", p.start)
            for k, p in enumerate(scn.file.disturbances.push) if p.start >= scn.file.duration and np.any(p.vector())]


def check_pushes(scn: Scenario, overridden: bool = False) -> None:
    """A push that starts after the run's end is a ConfigError naming its key when the scenario's own
    duration says so; when a shorter ``duration`` of the caller's (``--duration``, a sweep's) cuts it off,
    a ContourwalkWarning."""
    for key, start in late_pushes(scn):
        msg = f"starts at {start:g} s, at or after the run's end ({scn.file.duration:g} s): it would never act"
        if not overridden:
            raise ConfigError(scn.source, key, f"expected a start before the run's end; {msg}")
        scenario_warning(scn, key, msg, stacklevel=4)


def build_simulation(scn: Scenario, duration: float | None = None, controller=None,
                     check_feet: bool = True) -> Simulation:
    """The plant, gait, controller and initial state of ``scn``, ready to ``run()``.

    ``duration`` overrides the scenario's (s_d is checked over the new length; ``scn`` is not changed).
    ``controller``: a controller class (built like the scenario's: ``cls(biped, gait, s_d, kp=, kd=)``) or
    an object of the caller's, instead of the scenario's.  ``check_feet``: warn when the feet start through each
    other (a sweep records it in feet_gap_min instead).
    The controller is ``sim.ctrl``.  Raises ConfigError for what the files cannot give.
    """
    if check_duration(duration) is not None:  # (s_d checked over the new length)
        scn = scn.replace(duration=float(duration))
    plant = Biped(scn.model, support=scn.support)
    gait = load_gait_for(scn, plant)
    if controller is None or isinstance(controller, type):  # the scenario's, or a class built as it would be
        ctrl, cbiped = make_controller(scn, plant, gait, controller)
    else:  # an object of the caller's
        ctrl, cbiped = controller, plant
    if scn.file.controller.recovery_law():  # the recovery step (contourwalk.control.recovery)
        start_recovery(scn, ctrl)
    catch_up = scn.file.controller.catch_up_law()
    if catch_up is not None:  # the PD law's catch-up rates (contourwalk.control.kernel.pd)
        if not hasattr(ctrl, "set_catch_up"):
            raise ConfigError(scn.source, "controller.catch_up", "catch_up needs the contouring controller")
        ctrl.set_catch_up(catch_up.position, catch_up.contour, catch_up.ahead)
    if scn.file.controller.stepping_law():  # stepping to recover (contourwalk.control.stepping; after catch_up)
        start_stepping(scn, ctrl)
    if scn.file.controller.settled_return_law():  # the contour row's rate once settled (control.settled_return)
        start_settled_return(scn, ctrl)
    if scn.file.controller.speed_gait_law():  # a fast hip's step for its speed (ContouringController.set_stance)
        start_speed_gait(scn, ctrl)
    if scn.file.controller.quick_step_law():  # a quick step while ξ is off the stance sole (control.quick_step)
        start_quick_step(scn, ctrl)
    if scn.file.controller.feet_apart_law():  # the swing sole off the stance sole (contourwalk.control.feet_apart)
        start_feet_apart(scn, plant, ctrl)
    if scn.file.controller.edge_law():  # the pushed edge's CoP bound (contourwalk.control.edge)
        start_edge(scn, ctrl)
    if scn.file.controller.rebase:  # a wide step's new swing row re-based (contourwalk.control.rebase)
        start_rebase(scn, ctrl)
    if scn.file.controller.hip_strategy_law():  # θ_rh's, z_h's QP weights after a sideways push (control.hip_strategy)
        start_hip_strategy(scn, ctrl)
    if scn.file.controller.observer() is not None and not hasattr(ctrl, "work"):  # (contourwalk.control.disturbance)
        raise ConfigError(scn.source, "controller.disturbance_observer", "the observer needs the contouring controller")
    lift_off = None
    if scn.file.initial.standing is not None:  # both feet on the ground, double support first
        qpos0, lift_off = standing_start(scn, plant, ctrl, gait)
        qvel0 = np.zeros(plant.nv)
    else:
        qpos0, qvel0 = initial_state(scn, plant, getattr(ctrl, "gait", gait))  # (a gait family: the first blend)
    check_pushes(scn, overridden=duration is not None)  # (after what the files cannot give: that first)
    if check_feet:
        check_initial_feet(scn, plant, qpos0)
    return Simulation(plant, ctrl, qpos0, qvel0, "L", scn.s_d, scn.file, lift_tol=gait_lift_tol(gait),
                      controller_model=cbiped.model, lift_off=lift_off)


def run_scenario(scn: Scenario, out_dir: Path | None = None, video: Path | None | bool = None,
                 duration: float | None = None, progress: bool = True, figures: bool = True,
                 log: bool = True, camera: str | None = None, write: bool = True, controller=None) -> RunResult:
    """Run ``scn`` and write its results.  ``video``: a path, None (default videos/<name>.mp4) or False;
    ``log=False`` skips log.npz; ``write=False`` writes nothing (the result holds it all).

    Every file is written atomically; log.npz and summary.json are written before the figures and
    the video.  A run interrupted (Ctrl-C) keeps both and draws nothing more.  A Ctrl-C while the
    figures or the video render propagates (KeyboardInterrupt) after summary.json is whole.
    """
    sim = build_simulation(scn, duration, controller)
    plant, ctrl = sim.plant, sim.ctrl
    sim.run(progress=Progress(progress))
    arrays = log_arrays(sim)
    gains = controller_gains(ctrl)  # eq. (13)'s gains as the controller applies them, if it says
    if gains is None:
        kp, kd = scn.file.controller.gains()
        kp, kd = getattr(ctrl, "kp", kp), getattr(ctrl, "kd", kd)
    else:
        kp, kd = gains
    summary = summarize(arrays, sim.impacts, scenario=scn.name, support=scn.support, stop_reason=sim.stop_reason,
                        stop_message=sim.stop_message, wall_time=sim.wall_time, kp=kp, kd=kd,
                        timestep=plant.model.opt.timestep)
    summary["compile_time"] = sim.compile_time  # (s) the compiled loop's compilation or cache load: not in wall_time
    if gains is None:  # a law of the controller's own: the scenario's gains say nothing of its poles
        summary["designed_pole"] = None
        summary["designed_pole_note"] = "the controller's own law: its gains are not known"
    gait = getattr(ctrl, "gait", None)
    summary["source"] = str(Path(scn.source).resolve()) if scn.source else None  # the scenario file
    summary["gait"] = getattr(gait, "name", None)
    summary["gait_sway"] = bool(getattr(gait, "has_sway", False))  # contour_error_* is of y_h - sigma(theta)
    summary["contour"] = scn.file.contour.type  # curved: of r_c, r_m - s_d
    summary["robot"] = plant.robot
    if scn.support == "contact" and len(arrays["time"]) > 1:  # the stance foot once it lies flat
        from contourwalk.analysis.footprints import feet_gap, settled_motion

        summary.update(settled_motion(plant, arrays))
        summary.update(feet_gap(plant, arrays))  # the feet do not collide with each other: how close they came
    summary.update(standing_summary(sim))
    stepping = getattr(ctrl, "stepping", None)
    if stepping is not None:  # how often and how far the landing moved
        summary["stepping_steps"] = stepping.steps
        summary["stepping_offset_max"] = [float(x) for x in stepping.largest]
    recovery = getattr(ctrl, "recovery", None)
    if recovery is not None:  # how many recovery swings, and fades after them
        summary["recovery_steps"], summary["recovery_fades"] = recovery.steps, recovery.fades
    for part in ("feet_apart", "settled_return", "hip_strategy", "rebase"):  # how often each acted
        if getattr(ctrl, part, None) is not None:
            summary.update(getattr(ctrl, part).summary())
    lateral = getattr(getattr(ctrl, "stepping", None), "lateral", None)
    if lateral is not None and lateral.two_step is not None:  # landings planned two steps ahead (control.two_step)
        summary.update(lateral.two_step.summary())
    if sim.observer.enabled[0]:  # the disturbance observer: the largest force it saw and its impulse
        summary["disturbance_force_max"] = float(sim.observer.totals[0])
        summary["disturbance_impulse"] = [float(x) for x in sim.observer.totals[1:]]
    wc = getattr(ctrl, "wrench_constraint", None)
    if wc is not None:  # the contact QP: how often v_PD needed more than the foot can give
        summary["contact_constraint_active_fraction"] = wc.active_calls / wc.calls if wc.calls else 0.0
        summary["contact_constraint_slack_max"] = wc.slack_max
    summary["controller"] = getattr(ctrl, "name", type(ctrl).__name__)
    summary["timestep"] = plant.model.opt.timestep
    summary["control_dt"] = scn.file.controller.control_dt or plant.model.opt.timestep
    res = RunResult(sim, summary, None, None, [], scn, arrays)
    if not write:
        return res
    out_dir = Path(out_dir) if out_dir is not None else Path("runs") / scn.name
    out_dir.mkdir(parents=True, exist_ok=True)
    res.out_dir = out_dir
    files = res.files
    if log:
        save_log(out_dir / "log.npz", sim, arrays)
        files.append(out_dir / "log.npz")
    write_json(out_dir / "summary.json", summary)
    files.append(out_dir / "summary.json")
    if sim.stop_reason == "interrupted" or len(arrays["time"]) < 2:
        return res
    if figures:
        status("figures: contour.png, position.png, pattern.png" + (", footprints.png" if scn.support == "contact"
                                                                   else "") + " ...", progress)
        files += write_figures_for(arrays, sim, out_dir, scn.name, scn)
        if scn.support == "contact":  # walking on the ground: where the feet stood and the CoP in them
            from contourwalk.analysis.footprints import plot_footprints

            desired = None
            if not scn.contour.straight:
                from contourwalk.control.contour import points

                desired = points(scn.contour, min(float(arrays["s_d"][:, 0].min()), 0.0) - 0.3,
                                 float(arrays["s_d"][:, 0].max()) + 0.3)
            files.append(plot_footprints(plant, arrays, out_dir / "footprints.png",
                                         f"{scn.name}: stance footprints and centre of pressure", desired,
                                         double_support=summary.get("double_support_time") or 0.0))
    if video is not False:
        video_path = Path(video) if video else Path("videos") / f"{scn.name}.mp4"
        summary["video"] = _render(plant, arrays, scn, video_path, camera or scn.file.video.camera,
                                   progress)
        if not summary["video"].get("error"):
            res.video = video_path
        write_json(out_dir / "summary.json", summary)
    return res


def write_figures_for(arrays: dict, sim: Simulation, out_dir: Path, name: str, scn: Scenario | None = None) -> list[Path]:
    from contourwalk.analysis.figures import write_figures

    desired = None
    if scn is not None and not scn.contour.straight:  # the desired path over the run's span of s_d
        from contourwalk.control.contour import points

        s = arrays["s_d"][:, 0]
        desired = points(scn.contour, min(float(s.min()), 0.0) - 0.3, float(s.max()) + 0.3)
    sway = bool(getattr(getattr(sim.ctrl, "gait", None), "has_sway", False))  # the contour error is y_h - sigma
    return write_figures(arrays, [i.t for i in sim.impacts], out_dir, name, desired, sway=sway)


def _render(plant: Biped, log: dict, scn: Scenario, path: Path, camera: str = "follow", progress: bool = True) -> dict:
    from contourwalk.analysis import render

    try:
        info = render.render_video(plant.model, log["q"], log["time"], path, s_d_values=log["s_d"][:, 0],
                                   fps=scn.file.video.fps, width=scn.file.video.width, height=scn.file.video.height,
                                   camera=camera, progress=video_progress_bar if progress else None,
                                   contour=scn.contour, overlay=log["y"][:, [1, 0]])
        return {"path": str(path), **{k: v for k, v in info.items() if isinstance(v, (int, float, str))}}
    except render.RenderingUnavailable as exc:
        print(f"contourwalk: video skipped: {exc}", file=sys.stderr)
        return {"error": str(exc)}
