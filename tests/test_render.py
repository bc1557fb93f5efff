"""Offscreen video rendering: a scripted 1 s motion of the biped becomes an mp4 that decodes,
has one frame per 1/30 s, shows something, changes over time and shows the contour and s_d."""

import os
import shutil
import subprocess
import sys

import mediapy
import numpy as np
import pytest

from contourwalk.analysis.render import RenderingUnavailable, frame_indices, probe_gl, render_video
from contourwalk.model.biped import Biped

DURATION = 1.0  # s
LOG_RATE = 500  # Hz, like a simulation log
FPS = 30


def scripted_run(b: Biped):
    """(qpos (N, nq), times (N,), s_d (N,)): the pelvis slides 0.5 m along x, a knee bends."""
    t = np.arange(int(DURATION * LOG_RATE) + 1) / LOG_RATE
    q = np.tile(b.model.qpos0, (t.size, 1))
    q[:, 0] = 0.5 * t
    q[:, b.qadr["hip_pitch_L"]] = -0.6 * t
    q[:, b.qadr["knee_L"]] = 1.0 * t
    return q, t, 0.5 * t + 0.1


def decode(path) -> np.ndarray:
    """(frames, H, W, 3) uint8.  mediapy 1.2.7 reads with ffmpeg's -vsync option, which the
    ffmpeg 9 of the imageio-ffmpeg wheel no longer has; without Debian's ffmpeg, read with that."""
    if shutil.which("ffmpeg"):
        return np.asarray(mediapy.read_video(path))
    import imageio_ffmpeg

    frames = imageio_ffmpeg.read_frames(str(path))
    w, h = next(frames)["size"]
    return np.stack([np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in frames])


def render_or_skip(*args, **kw):
    try:
        return render_video(*args, **kw)
    except RenderingUnavailable as exc:
        if os.environ.get("CI"):  # .ci/run installs EGL and OSMesa: rendering must work there
            raise
        pytest.skip(str(exc))


def test_frame_indices_one_frame_per_period():
    t = np.arange(1001) / 1000.0
    idx = frame_indices(t, 30)
    assert idx.size == 31
    np.testing.assert_allclose(t[idx], np.arange(31) / 30, atol=0.5e-3)
    t30 = np.arange(91) / 30.0  # a log already at 30 fps is kept as it is
    np.testing.assert_array_equal(frame_indices(t30, 30), np.arange(91))
    assert frame_indices(np.array([2.0]), 30).tolist() == [0]
    with pytest.raises(ValueError):
        frame_indices(np.array([0.0, 1.0, 0.5]), 30)


def test_render_video_writes_a_moving_nonblank_mp4(biped, tmp_path):
    b = biped
    q, t, s_d = scripted_run(b)
    path = tmp_path / "videos" / "run.mp4"
    info = render_or_skip(b.model, q, t, path, s_d_values=s_d, fps=FPS)  # 640 x 480

    assert info["frames"] == int(DURATION * FPS) + 1
    assert info["backend"] in ("egl", "osmesa")
    assert [p.name for p in path.parent.iterdir()] == ["run.mp4"]  # no temporary file left
    video = decode(path).astype(float)
    assert video.shape == (info["frames"], 480, 640, 3)

    assert video.std(axis=(1, 2, 3)).min() > 10, "a blank frame"
    step = np.abs(np.diff(video, axis=0)).mean(axis=(1, 2, 3))
    assert step.min() > 0.1, "consecutive frames are identical"
    assert np.abs(video[-1] - video[0]).mean() > 3, "the video hardly changes"

    r, g, bl = video[..., 0], video[..., 1], video[..., 2]
    red = ((r > 150) & (g < 90) & (bl < 90)).sum(axis=(1, 2))
    blue = ((bl > 150) & (r < 90)).sum(axis=(1, 2))
    assert red.min() > 300, "the desired contour (red strip) is not visible"
    assert blue.min() > 400, "the s_d marker (blue) is not visible"


def test_render_video_rejects_bad_shapes(biped, tmp_path):
    b = biped
    q, t, _ = scripted_run(b)
    with pytest.raises(ValueError):
        render_video(b.model, q[:, :-1], t, tmp_path / "x.mp4")
    with pytest.raises(ValueError):
        render_video(b.model, q, t[:-1], tmp_path / "x.mp4")
    assert not list(tmp_path.iterdir())


def test_probe_finds_a_backend():
    gl = probe_gl()
    if gl is None and not os.environ.get("CI"):
        pytest.skip("no OpenGL back-end on this machine")
    assert gl in ("egl", "osmesa")


def test_no_backend_gives_a_one_line_hint():
    # glfw needs a display; without one, rendering must fail with RenderingUnavailable
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env.update(MUJOCO_GL="glfw")
    env.pop("PYOPENGL_PLATFORM", None)
    code = (
        "import numpy as np\n"
        "from contourwalk.model.biped import Biped\n"
        "from contourwalk.analysis.render import RenderingUnavailable, render_video\n"
        "b = Biped()\n"
        "try:\n"
        "    render_video(b.model, b.model.qpos0[None], np.zeros(1), 'never.mp4')\n"
        "except RenderingUnavailable as exc:\n"
        "    print(exc)\n"
    )
    res = subprocess.run([sys.executable, "-c", code], env=env, cwd=os.fspath(os.getcwd()),
                         capture_output=True, text=True, timeout=120, check=False)
    lines = res.stdout.strip().splitlines()
    assert len(lines) == 1, res.stdout + res.stderr
    assert "apt-get install" in lines[0] and "MUJOCO_GL" in lines[0]


@pytest.mark.parametrize("camera", ["follow", "track"])
def test_the_camera_frames_the_whole_robot(biped, tmp_path, camera):
    """The trunk (orange) is in every frame and touches no border (a camera that cut the trunk off
    at the top, as the scene's "track" camera once did, fails)."""
    b = biped
    q, t, s_d = scripted_run(b)
    path = tmp_path / f"{camera}.mp4"
    render_or_skip(b.model, q, t, path, s_d_values=s_d, fps=10, width=320, height=240, camera=camera)
    video = decode(path).astype(float)
    r, g, bl = video[..., 0], video[..., 1], video[..., 2]
    orange = (r > 170) & (g > 95) & (g < 180) & (bl < 70)  # (not the red contour strip: g, b ~ 75-90)
    assert orange.sum(axis=(1, 2)).min() > 150, "the trunk is not in the frame"
    edge = 3
    border = np.concatenate([orange[:, :edge].reshape(len(video), -1), orange[:, -edge:].reshape(len(video), -1),
                             orange[:, :, :edge].reshape(len(video), -1), orange[:, :, -edge:].reshape(len(video), -1)],
                            axis=1)
    assert border.sum() == 0, "the trunk reaches the edge of the frame: it is cut off"


def _leg_separation(m, q, camera):
    """The smallest image distance (tan of the angle) over a walk between the two knees and the two feet."""
    import mujoco

    from contourwalk.analysis.render import aim, make_camera

    d = mujoco.MjData(m)
    cam = make_camera(m, camera)
    scn, opt, pert = mujoco.MjvScene(m, 1000), mujoco.MjvOption(), mujoco.MjvPerturb()
    ids = {n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n) for n in ("shin_L", "shin_R", "foot_L", "foot_R")}
    knees, feet = [], []
    for row in q[::20]:
        d.qpos[:] = row
        mujoco.mj_forward(m, d)
        aim(cam, d)
        mujoco.mjv_updateScene(m, d, opt, pert, cam, mujoco.mjtCatBit.mjCAT_ALL, scn)
        gc = scn.camera[0]
        pos, fwd, up = np.array(gc.pos), np.array(gc.forward), np.array(gc.up)
        right = np.cross(fwd, up)

        def img(p, pos=pos, right=right, up=up, fwd=fwd):
            v = p - pos
            return np.array([v @ right, v @ up]) / (v @ fwd)

        knees.append(np.linalg.norm(img(d.xpos[ids["shin_L"]]) - img(d.xpos[ids["shin_R"]])))
        feet.append(np.linalg.norm(img(d.xpos[ids["foot_L"]]) - img(d.xpos[ids["foot_R"]])))
    return min(knees), min(feet)


def test_the_side_view_shows_the_legs_apart():
    """Over two seconds of walking the side camera never brings the knees or the feet as close in the picture
    as the follow camera does (knees: at least 1.5 times as far apart at their closest)."""
    import contourwalk as cw

    res = cw.run("paper", duration=2.0)
    knees_f, feet_f = _leg_separation(res.sim.m, res.log["q"], "follow")
    knees_s, feet_s = _leg_separation(res.sim.m, res.log["q"], "side")
    assert knees_s > 1.5 * knees_f and feet_s > feet_f, (knees_s, knees_f, feet_s, feet_f)


def test_ctrl_c_while_the_video_renders_is_an_interruption(biped, tmp_path, monkeypatch):
    """A SIGINT also stops ffmpeg, so the encoder fails with a broken pipe: that is reported as the interrupt
    (KeyboardInterrupt, exit 130 in the CLI), and no file is left behind."""
    import signal

    import mediapy

    q, t, s_d = scripted_run(biped)
    real_add, real_exit = mediapy.VideoWriter.add_image, mediapy.VideoWriter.__exit__
    calls = []

    def add_image(self, image):
        calls.append(1)
        if len(calls) == 3:
            signal.raise_signal(signal.SIGINT)  # what the terminal sends to the whole process group
        return real_add(self, image)

    def exit_(self, *exc):
        real_exit(self, *exc)
        raise RuntimeError("Error writing '...': [Errno 32] Broken pipe")  # ffmpeg got the SIGINT too

    monkeypatch.setattr(mediapy.VideoWriter, "add_image", add_image)
    monkeypatch.setattr(mediapy.VideoWriter, "__exit__", exit_)
    with pytest.raises(KeyboardInterrupt):
        render_or_skip(biped.model, q, t, tmp_path / "v.mp4", s_d_values=s_d, fps=10, width=160, height=120)
    assert list(tmp_path.iterdir()) == []
