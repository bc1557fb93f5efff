"""Offscreen video of a recorded run: the robot, the desired contour and the s_d marker.

Rendering is headless, through EGL or OSMesa.  MuJoCo picks its OpenGL back-end once, when
``mujoco`` is first imported, from the ``MUJOCO_GL`` environment variable; it cannot switch later
in the same process.  So a program that renders calls :func:`configure_gl` *before* it imports
``mujoco`` or any module that does (this module imports ``mujoco`` only inside its functions).
:func:`probe_gl` finds a working back-end by trying each one in a short subprocess.

Frames: :func:`render_video` takes a whole log (``qpos`` and ``times`` at any rate, e.g. every
simulation step) and picks the frames itself: one frame every ``1/fps`` s of simulated time, the
logged sample nearest to it (see :func:`frame_indices`).  The video plays in real time.
"""

from __future__ import annotations

import itertools
import math
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from contourwalk.config.atomic import atomic_path
from contourwalk.config.errors import ContourwalkError

if TYPE_CHECKING:
    import mujoco

BACKENDS = ("egl", "osmesa")
HOW_TO_GET_RENDERING = (
    "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri (EGL) or libosmesa6 (OSMesa), "
    "or set MUJOCO_GL=egl|osmesa before starting"
)

# Colours (RGBA) and sizes of the decorations, in m.
CONTOUR_RGBA = (0.85, 0.12, 0.10, 1.0)  # the desired contour: the X_w axis, y = 0
CONTOUR_HALF_WIDTH = 0.01
MARKER_RGBA = (0.10, 0.45, 0.95, 1.0)  # s_d(t) on the contour
MARKER_TICK_HALF_LENGTH = 0.4  # a bar across the contour on the floor, longer than the stance width
MARKER_TICK_HALF_WIDTH = 0.012
MARKER_POLE_RADIUS = 0.01
MARKER_POLE_HEIGHT = 1.9  # a vertical pole with a ball on top, above the trunk (1.64 m) so always seen
MARKER_POLE_OFFSET = 0.45  # m: the pole stands beside the line (on the far side from the cameras, +Y_w), not
# in the robot, so that it never hides the trunk; the tick on the floor reaches across to it
MARKER_BALL_RADIUS = 0.035
LINE_MARGIN = 20.0  # the contour is drawn this far beyond the run's extent in x

# The "follow" camera: a free camera looking at (x_com, 0, FOLLOW_LOOKAT_Z) from the robot's right,
# slightly ahead and above; it moves along X_w only, so the robot's sway off the contour shows.
FOLLOW_CAMERA = {"distance": 3.4, "azimuth": 105.0, "elevation": -12.0}
FOLLOW_LOOKAT_Z = 0.8
# The "side" camera: the same, from the robot's right at right angles to the contour and 20° above, so
# that the stride shows and the far leg appears above the near one (the legs' images stay apart: twice
# as far apart at the knees as with "follow" at their closest, tests/test_render.py).
SIDE_CAMERA = {"distance": 3.6, "azimuth": 90.0, "elevation": -20.0}
# The "ground" camera: from the robot's right, nearly level (4° above) and looking at 0.35 m, low enough to
# see the soles on the floor (contacts, the foot rolling) under the legs.
GROUND_CAMERA = {"distance": 2.8, "azimuth": 90.0, "elevation": -4.0}
FREE_CAMERAS = {"follow": FOLLOW_CAMERA, "side": SIDE_CAMERA, "ground": GROUND_CAMERA}
LOOKAT_Z = {"ground": 0.35}  # m: the cameras' look-at height (default FOLLOW_LOOKAT_Z)


class RenderingUnavailable(ContourwalkError):
    """No OpenGL back-end works in this process.  ``str()`` is one line with the fix."""


def configure_gl(backend: str | None = None, *, probe: bool = False) -> str:
    """Choose MuJoCo's OpenGL back-end; call before ``mujoco`` is first imported.

    A ``MUJOCO_GL`` that the user has set is kept.  Otherwise it is set to ``backend``, or to
    the first working back-end found by :func:`probe_gl` if ``probe`` (about 1 s), or to ``egl``.
    ``PYOPENGL_PLATFORM`` is set to match if unset.  Returns the back-end in effect; if ``mujoco``
    was already imported, that is the one it chose, whatever the environment now says.
    """
    if not os.environ.get("MUJOCO_GL"):
        chosen = backend or (probe_gl() if probe else None) or "egl"
        os.environ["MUJOCO_GL"] = chosen
    gl = os.environ["MUJOCO_GL"].strip().lower()
    if gl in BACKENDS:
        os.environ.setdefault("PYOPENGL_PLATFORM", gl)
    if "mujoco" in sys.modules:
        return backend_in_use()
    return gl


def backend_in_use() -> str:
    """The OpenGL back-end of the imported ``mujoco``: 'egl', 'osmesa', 'glfw', ... or 'none'."""
    import mujoco

    cls = getattr(mujoco, "GLContext", None)
    module = getattr(cls, "__module__", "") or ""
    return module.rsplit(".", 1)[-1] if module.startswith("mujoco.") else "none"


_PROBE = """
import mujoco
m = mujoco.MjModel.from_xml_string(
    '<mujoco><worldbody><light pos="0 0 2"/><geom type="sphere" size="0.5"/></worldbody></mujoco>')
d = mujoco.MjData(m)
mujoco.mj_forward(m, d)
with mujoco.Renderer(m, 32, 32) as r:
    r.update_scene(d)
    px = r.render()
assert px.std() > 1.0, "blank image"
"""


def probe_gl(backends: tuple[str, ...] = BACKENDS, timeout: float = 60.0) -> str | None:
    """The first of ``backends`` that renders a test image in a subprocess, or None."""
    for gl in backends:
        env = dict(os.environ, MUJOCO_GL=gl, PYOPENGL_PLATFORM=gl)
        try:
            res = subprocess.run([sys.executable, "-c", _PROBE], env=env, timeout=timeout,
                                 capture_output=True, check=False)
        except (OSError, subprocess.TimeoutExpired):
            continue
        if res.returncode == 0:
            return gl
    return None


def frame_indices(times: np.ndarray, fps: float) -> np.ndarray:
    """Indices into a log with sample times ``times`` (s, nondecreasing) of the video frames.

    Frame k shows the sample nearest to ``times[0] + k / fps``, for every such time up to
    ``times[-1]``: a 1 s log gives ``fps + 1`` frames, whatever its sampling rate.  A log that is
    already at ``fps`` is kept as it is.
    """
    t = np.asarray(times, dtype=float)
    if t.ndim != 1 or t.size == 0:
        raise ValueError("times must be a non-empty 1-D array")
    if np.any(np.diff(t) < 0) or not np.all(np.isfinite(t)):
        raise ValueError("times must be finite and nondecreasing")
    n = math.floor((t[-1] - t[0]) * fps + 1e-6) + 1
    if t.size == 1:
        return np.zeros(n, dtype=int)
    target = t[0] + np.arange(n) / fps
    hi = np.clip(np.searchsorted(t, target), 1, t.size - 1)
    lo = hi - 1
    return np.where(np.abs(t[lo] - target) <= np.abs(t[hi] - target), lo, hi)


class _sigint_noted:
    """Within the block a Ctrl-C is noted (``interrupted()``) before it raises KeyboardInterrupt as usual."""

    def __enter__(self):
        self.hit = False
        self.old = None
        if threading.current_thread() is threading.main_thread():
            self.old = signal.getsignal(signal.SIGINT)

            def note(signum, frame):
                self.hit = True
                if self.old is not signal.SIG_IGN:
                    raise KeyboardInterrupt

            signal.signal(signal.SIGINT, note)
        return lambda: self.hit

    def __exit__(self, *exc):
        if self.old is not None:
            signal.signal(signal.SIGINT, self.old)
        return False


def _ensure_ffmpeg() -> None:
    """mediapy needs an ffmpeg binary: the system's if on PATH, else the imageio-ffmpeg wheel's."""
    import mediapy

    if shutil.which("ffmpeg") is None:
        import imageio_ffmpeg

        mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())


def _add_geom(scene: mujoco.MjvScene, gtype, size, pos, rgba, mat=None) -> None:
    import mujoco

    if scene.ngeom >= scene.maxgeom:
        return
    mat = np.eye(3).ravel() if mat is None else np.asarray(mat, dtype=float).ravel()
    mujoco.mjv_initGeom(scene.geoms[scene.ngeom], gtype, np.asarray(size, dtype=float),
                        np.asarray(pos, dtype=float), mat, np.asarray(rgba, dtype=np.float32))
    scene.ngeom += 1


def _add_decorations(scene: mujoco.MjvScene, x_range: tuple[float, float], s_d: float | None) -> None:
    """The desired contour (a thin red strip along y = 0 on the floor) and the s_d marker."""
    import mujoco

    box, cyl = mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CYLINDER
    x0, x1 = x_range
    _add_geom(scene, box, [0.5 * (x1 - x0), CONTOUR_HALF_WIDTH, 0.002], [0.5 * (x0 + x1), 0.0, 0.002],
              CONTOUR_RGBA)
    if s_d is not None and np.isfinite(s_d):
        half = 0.5 * (MARKER_TICK_HALF_LENGTH + MARKER_POLE_OFFSET)
        _add_geom(scene, box, [MARKER_TICK_HALF_WIDTH, half, 0.003],
                  [s_d, 0.5 * (MARKER_POLE_OFFSET - MARKER_TICK_HALF_LENGTH), 0.003], MARKER_RGBA)
        _add_geom(scene, cyl, [MARKER_POLE_RADIUS, 0.5 * MARKER_POLE_HEIGHT, 0.0],
                  [s_d, MARKER_POLE_OFFSET, 0.5 * MARKER_POLE_HEIGHT], MARKER_RGBA)
        _add_geom(scene, mujoco.mjtGeom.mjGEOM_SPHERE, [MARKER_BALL_RADIUS] * 3,
                  [s_d, MARKER_POLE_OFFSET, MARKER_POLE_HEIGHT], MARKER_RGBA)


def _add_path_decorations(scene: mujoco.MjvScene, path_xy: np.ndarray, marker) -> None:
    """A curved contour (a thin red strip on the floor through ``path_xy``, (n, 2) m) and the s_d marker
    at ``marker`` = (x, y, heading) or None."""
    import mujoco

    box, cyl = mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CYLINDER
    for a, b in itertools.pairwise(path_xy):
        d = b - a
        half = 0.5 * float(np.hypot(*d))
        c, s = d / (2 * half) if half > 0 else (1.0, 0.0)
        mat = [c, -s, 0, s, c, 0, 0, 0, 1]
        _add_geom(scene, box, [half + 0.002, CONTOUR_HALF_WIDTH, 0.002], [*(0.5 * (a + b)), 0.002], CONTOUR_RGBA, mat)
    if marker is not None and np.all(np.isfinite(marker)):
        x, y, psi = marker
        c, s = np.cos(psi), np.sin(psi)
        _add_geom(scene, box, [MARKER_TICK_HALF_WIDTH, MARKER_TICK_HALF_LENGTH, 0.003], [x, y, 0.003], MARKER_RGBA,
                  [c, -s, 0, s, c, 0, 0, 0, 1])
        _add_geom(scene, cyl, [MARKER_POLE_RADIUS, 0.5 * MARKER_POLE_HEIGHT, 0.0], [x, y, 0.5 * MARKER_POLE_HEIGHT],
                  MARKER_RGBA)
        _add_geom(scene, mujoco.mjtGeom.mjGEOM_SPHERE, [MARKER_BALL_RADIUS] * 3, [x, y, MARKER_POLE_HEIGHT],
                  MARKER_RGBA)


def make_camera(m, camera: str):
    """``camera``'s MjvCamera ("follow", "side": free cameras, see :func:`aim`), or a model camera's name."""
    import mujoco

    if camera in FREE_CAMERAS:
        cam = mujoco.MjvCamera()
        mujoco.mjv_defaultFreeCamera(m, cam)
        for k, v in FREE_CAMERAS[camera].items():
            setattr(cam, k, v)
        return cam
    if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
        raise ValueError(f"the model has no camera named {camera!r} (and it is not one of {', '.join(FREE_CAMERAS)})")
    return camera


def aim(cam, d, z: float = FOLLOW_LOOKAT_Z) -> None:
    """A free camera looks at (x of the centre of mass, 0, z): it moves along X_w only."""
    cam.lookat[:] = (d.subtree_com[0][0], 0.0, z)


def overlay_text(t: float, s_d: float | None, errors) -> str:
    """The video's overlay line: time (s), s_d (m) and the two tracking errors (m, shown in mm)."""
    parts = [f"t {t:5.2f} s"]
    if s_d is not None and np.isfinite(s_d):
        parts.append(f"s_d {s_d:5.2f} m")
    if errors is not None:
        parts += [f"y_h {errors[0] * 1e3:+7.2f} mm", f"x_h - s_d {errors[1] * 1e3:+7.2f} mm"]
    return "   ".join(parts)


def draw_overlay(image: np.ndarray, text: str) -> np.ndarray:
    """``text`` in the image's top-left corner, white on a dark band (Pillow, matplotlib's dependency)."""
    from PIL import Image, ImageDraw

    img = Image.fromarray(image)
    draw = ImageDraw.Draw(img)
    box = draw.textbbox((6, 4), text)
    draw.rectangle((0, 0, box[2] + 6, box[3] + 4), fill=(20, 20, 20))
    draw.text((6, 4), text, fill=(255, 255, 255))
    return np.asarray(img)


def _open_renderer(model: mujoco.MjModel, width: int, height: int):
    import mujoco

    try:
        return mujoco.Renderer(model, height=height, width=width)
    except ValueError:  # image larger than the model's offscreen buffer: the caller's mistake
        raise
    except Exception as exc:  # any GL failure means: no rendering here
        gl = os.environ.get("MUJOCO_GL") or "unset"
        raise RenderingUnavailable(
            f"offscreen rendering failed (MUJOCO_GL={gl}, {type(exc).__name__}: "
            f"{str(exc).splitlines()[0] if str(exc) else ''}); {HOW_TO_GET_RENDERING}") from exc


def render_video(model, qpos_frames: np.ndarray, times: np.ndarray, path: str | os.PathLike, *,
                 s_d_values: np.ndarray | None = None, fps: float = 30, width: int = 640,
                 height: int = 480, camera: str = "follow", progress=None, contour=None,
                 overlay: np.ndarray | None = None) -> dict:
    """Render a recorded run to an mp4 at ``path`` and return what was done.

    ``model``: a ``mujoco.MjModel`` (or anything with a ``.model``, e.g. a ``Biped``).
    ``qpos_frames``: (N, nq) logged configurations at ``times`` (N,) s; frames are picked from
    them at ``fps`` by :func:`frame_indices`.  ``s_d_values``: (N,) desired position along X_w
    in m, drawn as a blue marker at (s_d, 0, 0); None draws no marker.  The desired contour
    (y = 0 on the floor) is always drawn, as a red strip.  ``camera``: "follow" (default) is a
    free camera beside the contour that moves along X_w with the centre of mass, at a fixed
    height and distance from the contour; any other name is a camera of the model, e.g. the
    scene's "track" (mode trackcom).  Shadows and floor reflections are off (Mesa's software
    shadow maps are speckled and reflections cost a second pass).  ``overlay``: (N, 2) the contour and
    position errors (m) at ``times``: each frame then shows t, s_d and both errors in its top-left corner
    (:func:`overlay_text`).  The file appears only when
    complete (written to a temporary file first, then renamed).  ``progress``: None, or a callable that
    takes the number of frames and returns a bar with ``update(n)`` and ``close()`` (e.g. tqdm's).

    ``contour``: a curved contour (contourwalk.control.contour.Contour): the strip follows it, the marker
    stands on it at arc length s_d, and "follow" turns with the path's tangent at the hip's closest point
    (its view of the robot stays the line's).

    Returns ``{"path", "frames", "backend", "seconds", "fps", "render_fps", "width", "height"}``:
    ``seconds`` is the wall time taken, ``render_fps`` frames rendered and encoded per second.
    Raises :class:`RenderingUnavailable` if no OpenGL back-end works in this process.
    """
    import mediapy
    import mujoco

    m = getattr(model, "model", model)
    qpos = np.asarray(qpos_frames, dtype=float)
    t = np.asarray(times, dtype=float)
    if qpos.ndim != 2 or qpos.shape[1] != m.nq:
        raise ValueError(f"qpos_frames must have shape (N, {m.nq}), got {qpos.shape}")
    if t.shape != (qpos.shape[0],):
        raise ValueError(f"times must have shape ({qpos.shape[0]},), got {t.shape}")
    s_d = None if s_d_values is None else np.asarray(s_d_values, dtype=float)
    if s_d is not None and s_d.shape != t.shape:
        raise ValueError(f"s_d_values must have shape {t.shape}, got {s_d.shape}")
    if width % 2 or height % 2:
        raise ValueError("width and height must be even (H.264 with yuv420p)")
    idx = frame_indices(t, fps)

    # extent of the contour strip: the run's x range (free-joint x, and s_d) plus a margin
    xs = [0.0]
    if m.njnt and m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE:
        xs += [float(qpos[idx, m.jnt_qposadr[0]].min()), float(qpos[idx, m.jnt_qposadr[0]].max())]
    if s_d is not None and np.isfinite(s_d[idx]).any():
        xs += [float(np.nanmin(s_d[idx])), float(np.nanmax(s_d[idx]))]
    x_range = (min(xs) - LINE_MARGIN, max(xs) + LINE_MARGIN)

    curved = contour is not None and not contour.straight
    if curved:  # the path over the run's span, the marker's pose per frame, the camera's heading per frame
        from contourwalk.control.contour import pose

        s_all = s_d[idx] if s_d is not None else np.zeros(idx.size)
        path_xy = pose(contour, np.arange(min(float(np.nanmin(s_all)), 0.0) - 1.0, float(np.nanmax(s_all)) + 3.0,
                                          0.05))[0]
        marker_xy, marker_psi = pose(contour, np.nan_to_num(s_all))
        hip_psi = _hip_headings(contour, qpos[idx, :2])
    cam = make_camera(m, camera)
    follow = not isinstance(cam, str)
    opt = mujoco.MjvOption()
    opt.sitegroup[:] = 0  # the sites sit inside the links; hide them

    _ensure_ffmpeg()
    start = time.perf_counter()
    bar = progress(int(idx.size)) if progress is not None else None
    with _sigint_noted() as interrupted:
        try:
            with atomic_path(path) as tmp:
                d = mujoco.MjData(m)
                with _open_renderer(m, width, height) as renderer:
                    backend = backend_in_use()
                    with mediapy.VideoWriter(tmp, shape=(height, width), fps=fps) as writer:
                        for f, i in enumerate(idx):
                            d.qpos[:] = qpos[i]
                            mujoco.mj_forward(m, d)
                            if follow and curved:  # beside the path, turning with its tangent at the hip
                                cam.lookat[:] = (d.subtree_com[0][0], d.subtree_com[0][1], FOLLOW_LOOKAT_Z)
                                cam.azimuth = FREE_CAMERAS[camera]["azimuth"] + np.degrees(hip_psi[f])
                            elif follow:
                                aim(cam, d, LOOKAT_Z.get(camera, FOLLOW_LOOKAT_Z))
                            renderer.update_scene(d, camera=cam, scene_option=opt)
                            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
                            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
                            if curved:
                                mk = None if s_d is None else (*marker_xy[f], marker_psi[f])
                                _add_path_decorations(renderer.scene, path_xy, mk)
                            else:
                                _add_decorations(renderer.scene, x_range, None if s_d is None else float(s_d[i]))
                            frame = renderer.render()
                            if overlay is not None:
                                frame = draw_overlay(frame, overlay_text(
                                    float(t[i]), None if s_d is None else float(s_d[i]), overlay[i]))
                            writer.add_image(frame)
                            if bar is not None:
                                bar.update(1)
        except Exception:
            if interrupted():  # Ctrl-C also stopped ffmpeg: its broken pipe is the interrupt
                raise KeyboardInterrupt from None
            raise
        finally:
            if bar is not None:
                bar.close()
    out = Path(path)
    seconds = time.perf_counter() - start
    return {"path": str(out), "frames": int(idx.size), "backend": backend, "seconds": seconds,
            "fps": fps, "render_fps": idx.size / seconds if seconds > 0 else float("inf"),
            "width": width, "height": height}


def _hip_headings(contour, hip_xy: np.ndarray) -> np.ndarray:
    """The path's tangent heading (rad) at each hip position's closest point, unwrapped."""
    from contourwalk.control.contour import LOCATE, PSI, S, locate

    out, hint, psi = np.zeros(LOCATE), 0.0, np.zeros(len(hip_xy))
    for k, (x, y) in enumerate(hip_xy):
        locate(contour.segments, float(x), float(y), hint, out)
        hint, psi[k] = out[S], out[PSI]
    return psi


def _ffmpeg_exe() -> str:
    exe = shutil.which("ffmpeg")
    if exe is None:
        import imageio_ffmpeg

        exe = imageio_ffmpeg.get_ffmpeg_exe()
    return exe


def concatenate_videos(parts: list[Path], path: str | os.PathLike) -> Path:
    """The mp4 files ``parts`` (same size and rate) one after the other in ``path`` (no re-encoding)."""
    with atomic_path(path) as tmp:
        listing = tmp.with_suffix(".txt")
        try:
            listing.write_text("".join(f"file '{Path(p).resolve()}'\n" for p in parts))
            res = subprocess.run([_ffmpeg_exe(), "-y", "-loglevel", "error", "-f", "concat", "-safe", "0",
                                  "-i", str(listing), "-c", "copy", "-f", "mp4", str(tmp)],
                                 capture_output=True, text=True, check=False)
        finally:
            listing.unlink(missing_ok=True)
        if res.returncode != 0:
            raise RuntimeError(f"ffmpeg could not join the videos: {res.stderr.strip()[:200]}")
    return Path(path)
