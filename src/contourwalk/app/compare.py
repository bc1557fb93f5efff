"""The paper's contouring controller beside the velocity-tracking baseline (controllers/baseline.py) on one
scenario, with the same pushes, noise and initial state (``contourwalk compare``).

Writes ``contouring/`` and ``baseline/`` (each run's summary.json, log.npz), ``compare.png`` (hip paths,
y_h(t), x_h - s_d(t), the pushes marked), ``compare.json`` (errors over the last ``window`` s and after
each push) and, if asked, one video of both runs.  Both log the same outputs y_0 = x_h - s_d, y_1 = y_h.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

from contourwalk.app.scenario import default_compare_path, resolve_scenario_path, scenario_from_dict
from contourwalk.config.atomic import write_json
from contourwalk.config.yamlio import load_yaml

CONTROLLERS = ("contouring", "baseline")
COLORS = {"contouring": "C0", "baseline": "C3"}


def error_metrics(t: np.ndarray, y: np.ndarray, pushes: list[dict], window: float = 1.0) -> dict:
    """Contour error y_h = y[:, 1] and position error x_h - s_d = y[:, 0] (m): over the last
    ``window`` s of the run, and just before each push begins / the next one (or the end)."""
    out: dict = {}
    if len(t) == 0:
        return out
    last = t >= t[-1] - window
    for name, col in (("contour", 1), ("position", 0)):
        e = y[:, col]
        out[f"{name}_error_max_last"] = float(np.max(np.abs(e[last])))
        out[f"{name}_error_mean_last"] = float(np.mean(e[last]))
    starts = sorted(p["start"] for p in pushes)
    ends = [min(t[-1], s) for s in starts[1:]] + [t[-1]]
    per_push = []
    for s, e_end in zip(starts, ends):
        seg = (t >= e_end - window) & (t <= e_end)
        before = (t >= s - window) & (t < s)
        item = {"start": s}
        for name, col in (("contour", 1), ("position", 0)):
            if before.any():
                item[f"{name}_error_mean_before"] = float(np.mean(y[before, col]))
            if seg.any():
                item[f"{name}_error_mean_settled"] = float(np.mean(y[seg, col]))
                item[f"{name}_error_max_settled"] = float(np.max(np.abs(y[seg, col])))
        per_push.append(item)
    out["pushes"] = per_push
    return out


def run_compare(config: str | Path | None = None, out_dir: str | Path | None = None,
                duration: float | None = None, progress: bool = True, window: float = 1.0,
                video: str | Path | None = None, camera: str | None = None) -> dict:
    """Run the scenario with both controllers; write the figure, compare.json and (``video``) one mp4 of the
    two runs, contouring then baseline; return compare.json's content."""
    from contourwalk.app.runner import run_scenario, status

    path = resolve_scenario_path(config) if config else default_compare_path()
    data = load_yaml(path)
    base = scenario_from_dict(copy.deepcopy(data), str(path))  # validated once, as written
    out = Path(out_dir) if out_dir is not None else Path("runs") / "compare" / base.name
    results, logs, runs = {}, {}, {}
    for ctype in CONTROLLERS:
        d = copy.deepcopy(data)
        d.setdefault("controller", {})
        if d["controller"] is None:
            d["controller"] = {}
        d["controller"]["type"] = ctype
        scn = scenario_from_dict(d, str(path))
        if progress:
            print(f"  {ctype}:", flush=True)
        res = run_scenario(scn, out_dir=out / ctype, video=False, figures=False, progress=progress,
                           duration=duration)
        runs[ctype] = res
        lg = res.log
        logs[ctype] = {"t": lg["time"], "y": lg["y"], "hip": lg["q"][:, :2], "s_d": lg["s_d"][:, 0],
                       "impacts": [i.t for i in res.sim.impacts]}
        s = res.summary
        results[ctype] = {"stop_reason": s["stop_reason"], "stop_message": s["stop_message"],
                          "sim_time": s["sim_time"], "steps": s["steps"],
                          **error_metrics(lg["time"], lg["y"], scn.file.disturbances.applied_pushes(), window)}
        if res.interrupted:
            break
    pushes = base.file.disturbances.applied_pushes()
    report = {"scenario": base.name, "source": str(path), "window": window,
              "pushes": pushes, "controllers": results, "out_dir": str(out)}
    write_json(out / "compare.json", report)
    if any(r.interrupted for r in runs.values()):
        return report
    status("figure: compare.png ...", progress)
    write_compare_figure(out / "compare.png", logs, pushes, base.name)
    if video is not None:
        report["video"] = compare_video(runs, Path(video), camera or base.file.video.camera, progress)
        write_json(out / "compare.json", report)
    return report


def compare_video(runs: dict, path: Path, camera: str, progress: bool = True) -> str | None:
    """One mp4: the contouring run, then the baseline's (each with its contour and s_d marker)."""
    import sys

    from contourwalk.analysis import render
    from contourwalk.app.runner import video_progress_bar

    parts = []
    try:
        for ctype, res in runs.items():
            part = path.with_name(f".{path.stem}.{ctype}{path.suffix}")
            video = res.scenario.file.video
            render.render_video(res.sim.plant.model, res.log["q"], res.log["time"], part,
                                s_d_values=res.log["s_d"][:, 0], fps=video.fps, width=video.width,
                                height=video.height, camera=camera,
                                progress=video_progress_bar if progress else None)
            parts.append(part)
        render.concatenate_videos(parts, path)
        return str(path)
    except render.RenderingUnavailable as exc:
        print(f"contourwalk: video skipped: {exc}", file=sys.stderr)
        return None
    finally:
        for p in parts:
            p.unlink(missing_ok=True)


def write_compare_figure(path: Path, logs: dict, pushes: list[dict], title: str = "") -> None:
    import matplotlib.pyplot as plt

    from contourwalk.analysis.figures import save_figure

    fig, ax = plt.subplots(3, 1, figsize=(8.5, 9.5))
    ax[0].axhline(0.0, color="k", lw=1.2, label=r"desired contour $\Gamma_d$ ($X_w$ axis)")
    for name, lg in logs.items():
        ax[0].plot(lg["hip"][:, 0], lg["hip"][:, 1] * 1e3, color=COLORS[name], lw=1.3, label=f"{name}: hip path")
        ax[1].plot(lg["t"], lg["y"][:, 1] * 1e3, color=COLORS[name], lw=1.2, label=name)
        ax[2].plot(lg["t"], lg["y"][:, 0] * 1e3, color=COLORS[name], lw=1.2, label=name)
    # where and when the pushes act (on the contouring run's path)
    ref = logs.get("contouring") or next(iter(logs.values()))
    for p in pushes:
        f = np.asarray(p["force"], float)
        label = f"push {np.linalg.norm(f):.0f} N at {p['start']:g} s"
        for a in ax[1:]:
            a.axvspan(p["start"], p["start"] + max(p["duration"], 0.02), color="orange", alpha=0.3)
        if len(ref["t"]):
            i = min(int(np.searchsorted(ref["t"], p["start"])), len(ref["t"]) - 1)
            ax[0].annotate(label, xy=(ref["hip"][i, 0], ref["hip"][i, 1] * 1e3), fontsize=8,
                           xytext=(5, 12), textcoords="offset points", arrowprops={"arrowstyle": "->", "lw": 0.8})
    ax[0].set_xlabel(r"$x_h$ (m)")
    ax[0].set_ylabel(r"$y_h$ (mm)")
    ax[0].set_title(f"{title}: hip paths against the X_w axis" if title else "hip paths")
    ax[1].axhline(0.0, color="k", lw=0.8)
    ax[1].set_ylabel(r"contour error $y_h$ (mm)")
    ax[2].axhline(0.0, color="k", lw=0.8)
    ax[2].set_ylabel(r"position error $x_h - s_d(t)$ (mm)")
    ax[2].set_xlabel("t (s)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8, loc="best")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
