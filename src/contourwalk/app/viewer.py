"""``contourwalk view``: MuJoCo's interactive viewer (``mujoco.viewer``) on a live run or a log's replay.

Live (``--config``): the scenario runs in the loop of contourwalk.hybrid.simulation and the viewer is synced at real
time from its per-step ``probe``.  Replay (``--log runs/X/log.npz``): the logged configurations at real
time, looping, with the desired contour (red) and the s_d(t) marker (blue) drawn as in the videos, on the
model of the run's scenario (summary.json's ``source`` beside the log, else its shipped scenario by name,
else the default model).  Without a display it says so in one line (exit status 2).
"""

from __future__ import annotations

import contextlib
import json
import os
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from contourwalk.config.errors import ConfigError

VIEW_RATE = 60.0  # Hz: how often the viewer is synced


def display_problem() -> str | None:
    """Why no interactive window can open here (None: it can)."""
    gl = (os.environ.get("MUJOCO_GL") or "").lower()
    if gl in ("egl", "osmesa"):
        return f"MUJOCO_GL={gl} renders offscreen only; unset it to open the viewer"
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "no display (DISPLAY is not set); the viewer needs one (for a video: contourwalk run)"
    return None


@dataclass
class Replay:
    """A log's configurations on a model, with the decorations of the videos."""

    model: object  # mujoco.MjModel
    data: object  # mujoco.MjData
    time: np.ndarray  # (N,) s
    q: np.ndarray  # (N, nq)
    s_d: np.ndarray  # (N,) m
    x_range: tuple[float, float]

    def show(self, i: int, scene) -> None:
        """Frame ``i``: the configuration into ``data`` (kinematics done) and the contour and the s_d marker
        into ``scene`` (an MjvScene, e.g. the viewer's ``user_scn``; its geoms are replaced)."""
        import mujoco

        from contourwalk.analysis.render import _add_decorations

        self.data.qpos[:] = self.q[i]
        mujoco.mj_forward(self.model, self.data)
        scene.ngeom = 0
        _add_decorations(scene, self.x_range, float(self.s_d[i]))


def load_replay(log_path: str | Path) -> Replay:
    """A Replay of ``log_path`` (log.npz of ``contourwalk run``); ConfigError when it cannot be read."""
    import mujoco

    from contourwalk.analysis.render import LINE_MARGIN
    from contourwalk.model.biped import Biped

    p = Path(log_path)
    if not p.is_file():
        raise ConfigError(str(p), None, "file not found")
    try:
        with np.load(p) as z:
            t, q, s_d = z["time"], z["q"], z["s_d"]
    except (OSError, ValueError, KeyError) as exc:
        raise ConfigError(str(p), None, f"expected a log.npz of contourwalk run (time, q, s_d): {exc}") from None
    plant = Biped(_model_params(p))
    if q.ndim != 2 or q.shape[1] != plant.model.nq or len(t) == 0:
        raise ConfigError(str(p), "q", f"expected (N, {plant.model.nq}) configurations, got {q.shape}")
    s = s_d[:, 0] if s_d.ndim == 2 else s_d
    xs = np.concatenate([q[:, 0], s[np.isfinite(s)]])
    return Replay(plant.model, mujoco.MjData(plant.model), t, q, s,
                  (float(xs.min()) - LINE_MARGIN, float(xs.max()) + LINE_MARGIN))


def _model_params(log_path: Path):
    """The model of the run: that of the scenario file summary.json beside the log names (``source``), else
    of the shipped scenario of its name, else the default model."""
    from contourwalk.app.scenario import load_scenario
    from contourwalk.model.biped import ModelParams

    try:
        summary = json.loads(log_path.with_name("summary.json").read_text())
    except (OSError, ValueError):
        return ModelParams()
    for ref in (summary.get("source"), summary.get("scenario")):
        try:
            if ref:
                return load_scenario(ref).model
        except (ConfigError, TypeError):
            continue
    return ModelParams()


@contextlib.contextmanager
def _window(viewer, model, data):
    """``viewer.launch_passive(model, data)``'s handle; closed on the way out, and its window's thread waited
    for: the passive viewer runs in a daemon thread, and a process that exits while it still closes its
    window hung or crashed in glfw.terminate (seen under Xvfb: 1 run in 3)."""
    before = set(threading.enumerate())
    handle = viewer.launch_passive(model, data)
    window_threads = [t for t in threading.enumerate() if t not in before]
    try:
        with handle as v:
            yield v
    finally:
        for t in window_threads:
            t.join(timeout=10.0)


@dataclass
class ViewResult:
    """How a view ended: ``how`` is "completed" (the live run reached its end, or the replay its
    ``duration``), "closed" (the window was closed) or "interrupted" (Ctrl-C); ``seconds``: simulated or
    replayed seconds shown."""

    what: str
    how: str
    seconds: float

    def exit_status(self) -> int:
        return 130 if self.how == "interrupted" else 0


def view(config: str | None = None, log: str | None = None, duration: float | None = None,
         on_open=None) -> ViewResult:
    """``contourwalk view``: a live run of a scenario at real time (``duration`` overrides its own), or the
    replay of a log (looping until the window is closed, or ``duration`` s of it).  Closing the window ends
    it (exit status 0), and so does Ctrl-C (130; a live run's log is not written).  ``on_open()`` is called
    once the window is open."""
    if log is None:
        from contourwalk.app.scenario import default_scenario_path, load_scenario

        scn = load_scenario(config or default_scenario_path())  # bad input first, then the display
    else:
        replay = load_replay(log)
    why = display_problem()
    if why:
        raise ConfigError(None, "view", why)
    import mujoco.viewer

    if log is not None:
        return _replay(replay, mujoco.viewer, duration, on_open, str(log))
    from contourwalk.app.runner import build_simulation

    sim = build_simulation(scn, duration)
    closed = False
    with _window(mujoco.viewer, sim.m, sim.d) as v:
        if on_open is not None:
            on_open()
        start, every = time.perf_counter(), max(1, round(1.0 / (VIEW_RATE * sim.m.opt.timestep)))

        def probe(s, row):
            nonlocal closed
            if round(s.d.time / s.m.opt.timestep) % every == 0:
                if not v.is_running():
                    closed = True
                    raise KeyboardInterrupt  # (ends the run as interrupted; told apart by ``closed``)
                ahead = s.d.time - (time.perf_counter() - start)
                if ahead > 0:
                    time.sleep(ahead)
                v.sync()

        sim.run(probe=probe)
    how = "closed" if closed else ("interrupted" if sim.stop_reason == "interrupted" else "completed")
    what = f"{scn.name} live" + ("" if sim.stop_reason in ("completed", "interrupted") else f" ({sim.stop_reason})")
    return ViewResult(what, how, float(sim.d.time))


def _replay(replay: Replay, viewer, duration: float | None, on_open, name: str) -> ViewResult:
    shown = 0.0
    with _window(viewer, replay.model, replay.data) as v:
        if on_open is not None:
            on_open()
        i, start, begin = 0, time.perf_counter(), time.perf_counter()
        while v.is_running():
            t = time.perf_counter() - start
            shown = time.perf_counter() - begin
            if duration is not None and shown >= duration:
                return ViewResult(f"replay of {name}", "completed", shown)
            i = int(np.searchsorted(replay.time, replay.time[0] + t))
            if i >= len(replay.time):  # loop
                i, start = 0, time.perf_counter()
            with v.lock():
                replay.show(i, v.user_scn)
            v.sync()
            time.sleep(1.0 / VIEW_RATE)
    return ViewResult(f"replay of {name}", "closed", shown)
