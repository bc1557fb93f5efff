"""The command line: one parser, each subcommand's own --help, one-line errors before any simulation,
shipped scenarios by name, the viewer's headless error and its replay scene, the printed figures."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from scenario_files import scenario, write

from contourwalk import __version__
from contourwalk.app import cli
from contourwalk.config.paths import shipped_scenarios

NO_PUSH = {"disturbances.push": None, "initial.errors": {"contour": 0.0}}


def run_cli(capsys, *args):
    rc = cli.main([str(a) for a in args])
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def test_version(capsys):
    rc, out, _ = run_cli(capsys, "--version")
    assert rc == 0 and out.strip() == f"contourwalk {__version__}"


@pytest.mark.parametrize("cmd, own", [(["run"], "--no-figures"), (["sweep"], "--scheduler"),
                                      (["compare"], "baseline"), (["view"], "--log"),
                                      (["impact-check"], "--defaults-only"), (["gait", "optimize"], "--quiet"),
                                      (["gait", "check"], "GAIT")])
def test_every_subcommand_has_its_own_help(capsys, cmd, own):
    rc, out, _ = run_cli(capsys, *cmd, "--help")
    assert rc == 0 and f"usage: contourwalk {' '.join(cmd)}" in out and own in out


def test_run_help_lists_the_shipped_scenarios(capsys):
    _, out, _ = run_cli(capsys, "run", "--help")
    names = shipped_scenarios()
    assert {"paper", "compare"} <= set(names) and "sweep_push" not in names
    assert all(n in " ".join(out.split()) for n in names)


def test_shipped_scenarios_by_name_from_any_directory(tmp_path, monkeypatch):
    from contourwalk.app.scenario import load_scenario

    monkeypatch.chdir(tmp_path)
    assert load_scenario("compare").name == "compare"
    assert load_scenario("scenarios/compare.yaml").name == "compare"
    with pytest.raises(Exception, match="no shipped scenario of that name"):
        load_scenario("nonesuch")


@pytest.mark.parametrize("args, expected", [
    (["--duration", "1e9"], "contourwalk: --duration: expected at most 3600 s, got 1000000000.0"),
    (["--duration", "0"], "contourwalk: --duration: expected a positive number of seconds, got 0.0"),
    (["--video", "x.gif"], "contourwalk: --video: expected a .mp4 file, got 'x.gif'"),
    (["--out", "/proc/foo"], "contourwalk: --out: cannot write to /proc/foo: "),
])
def test_bad_options_fail_before_simulating(tmp_path, capsys, args, expected):
    path = write(tmp_path / "s.yaml", scenario(**NO_PUSH))
    base = ["run", "--config", path, "--quiet", "--no-figures"]
    if "--out" not in args:
        base += ["--out", tmp_path / "o"]
    if "--video" not in args:
        base += ["--no-video"]
    rc, out, err = run_cli(capsys, *base, *args)
    assert rc == 2 and err.startswith(expected) and len(err.splitlines()) == 1, err
    assert out == "" and not (tmp_path / "o").exists()  # nothing simulated, no folder left behind


def test_a_bad_scenario_leaves_no_output_folder(tmp_path, capsys):
    path = write(tmp_path / "s.yaml", scenario(**{"controller.kpp": 1}))
    rc, _, _ = run_cli(capsys, "run", "--config", path, "--out", tmp_path / "a" / "b", "--no-video", "--quiet")
    assert rc == 2 and not (tmp_path / "a").exists()


def test_gait_check_errors_and_names(capsys):
    rc, _, err = run_cli(capsys, "gait", "check")
    assert rc == 2 and err.startswith("contourwalk: gait check: the following arguments are required: GAIT")
    assert "contourwalk: contourwalk" not in err
    rc, out, _ = run_cli(capsys, "gait", "check", "default")  # the name a scenario's `gait:` accepts
    assert rc == 0 and "gait check: all residuals and margins hold" in out


def test_printed_figures_hold(tmp_path, capsys):
    """Zero initial errors: no decay rate to fit (n/a, not the fit's bound); a 0.3 s run says 'last 0.3 s';
    the designed pole is the scenario's, not a constant."""
    path = write(tmp_path / "s.yaml", scenario(**NO_PUSH, **{"controller.kp": 400.0, "controller.kd": 40.0}))
    rc, out, _ = run_cli(capsys, "run", "--config", path, "--out", tmp_path / "o", "--no-video", "--no-figures",
                         "--quiet", "--duration", "0.3")
    assert rc == 0, out
    figures = next(line for line in out.splitlines() if "decay rate" in line)  # (not the paths: pytest-29x)
    assert "last 0.3 s:" in figures and "decay rate n/a (designed 20)" in figures and "29" not in figures


def test_view_without_a_display(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    rc, _, err = run_cli(capsys, "view", "--config", "paper")
    assert rc == 2 and err == ("contourwalk: view: no display (DISPLAY is not set); the viewer needs one "
                               "(for a video: contourwalk run)\n")
    rc, _, err = run_cli(capsys, "view", "--log", tmp_path / "nope.npz")
    assert rc == 2 and err == f"contourwalk: {tmp_path / 'nope.npz'}: file not found\n"


def test_view_replay_scene(tmp_path):
    """The replay's scene: the logged configuration, the contour and the s_d marker."""
    import mujoco

    from contourwalk.app.runner import run_scenario
    from contourwalk.app.scenario import load_scenario
    from contourwalk.app.viewer import load_replay

    scn = load_scenario(write(tmp_path / "s.yaml", scenario(**NO_PUSH, duration=0.2, gait_model_check="warn",
                                                            **{"model.foot_length": 0.26})))
    res = run_scenario(scn, out_dir=tmp_path / "r", video=False, figures=False, progress=False)
    rp = load_replay(tmp_path / "r" / "log.npz")  # on the run's model (its scenario file, from summary.json)
    assert rp.model.geom_size[mujoco.mj_name2id(rp.model, mujoco.mjtObj.mjOBJ_GEOM, "foot_L")][0] == pytest.approx(0.13)
    scene = mujoco.MjvScene(rp.model, maxgeom=50)
    k = len(rp.time) // 2
    rp.show(k, scene)
    assert np.array_equal(rp.data.qpos, res.log["q"][k])
    assert scene.ngeom == 4  # the contour strip; the s_d tick, pole and ball
    poles = [scene.geoms[i] for i in range(scene.ngeom) if scene.geoms[i].type == mujoco.mjtGeom.mjGEOM_CYLINDER]
    assert len(poles) == 1 and poles[0].pos[0] == pytest.approx(res.log["s_d"][k, 0])


def test_the_installed_command_runs_from_another_directory(tmp_path):
    p = subprocess.run([sys.executable, "-m", "contourwalk.app.cli", "run", "--config", "compare", "--duration", "0.05",
                        "--no-video", "--no-figures", "--quiet", "--out", str(tmp_path / "o")],
                       cwd=tmp_path, capture_output=True, text=True, timeout=120, check=False,
                       env={**os.environ, "PYTHONUNBUFFERED": "1"})
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "o" / "summary.json").exists()


def test_ci_setup_waits_for_the_dpkg_lock():
    """Every apt-get of .ci/setup.sh waits up to 2 minutes for another apt-get's dpkg lock."""
    import re
    from pathlib import Path

    setup = Path(__file__).resolve().parents[1] / ".ci" / "setup.sh"
    text = setup.read_text()
    calls = [ln for ln in text.splitlines() if not ln.lstrip().startswith("#") and re.search(r"apt-get|APT\[@\]", ln)]
    assert any("apt-get -o DPkg::Lock::Timeout=120" in ln for ln in calls)
    direct = [ln for ln in calls if re.search(r"\bapt-get (update|install)", ln)]
    assert direct == [] and sum('"${APT[@]}"' in ln for ln in calls) == 2, calls
    assert subprocess.run(["bash", "-n", str(setup)], check=False).returncode == 0


def test_progress_while_figures_and_video_render(tmp_path, capsys):
    """Off a terminal (here: captured), one line each: the simulation's, the figures', the video's; no bar's
    carriage-return updates (rough edge 9)."""
    from contourwalk.analysis.render import probe_gl

    path = write(tmp_path / "s.yaml", scenario(**NO_PUSH, duration=0.3, video={"fps": 10, "width": 160,
                                                                               "height": 120}))
    video = tmp_path / "v.mp4"
    rc, out, err = run_cli(capsys, "run", "--config", path, "--out", tmp_path / "o", "--video", video)
    assert rc == 0, err
    assert "\r" not in err
    assert "  sim: 0.30/0.30 s simulated, steps " in err
    assert "  figures: contour.png, position.png, pattern.png ..." in err
    if probe_gl() is not None or os.environ.get("CI"):
        assert "  video: 3/3 frames, " in err and video.exists() and f"video {video}" in out


def test_progress_bars_on_a_terminal(tmp_path):
    """On a terminal the simulation's progress is a bar (tqdm's updates), in a pipe one line at the end."""
    import pty

    path = write(tmp_path / "s.yaml", scenario(**NO_PUSH, duration=0.5))
    cmd = [sys.executable, "-m", "contourwalk.app.cli", "run", "--config", str(path), "--out", str(tmp_path / "o"),
           "--no-video", "--no-figures"]
    import fcntl
    import struct
    import termios

    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # (a new pty is 0 columns wide)
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    tty = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:
            break
        if not chunk:
            break
        tty += chunk
    os.close(master)
    assert p.wait(timeout=120) == 0
    assert b"  sim |" in tty and b"\r" in tty.replace(b"\r\n", b"")  # the bar, redrawn in place
    piped = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)
    assert piped.returncode == 0 and "\r" not in piped.stderr
    assert [ln for ln in piped.stderr.splitlines() if ln.startswith("  sim")] == [
        ln for ln in piped.stderr.splitlines() if ln.startswith("  sim: 0.50/0.50 s simulated, steps ")]


class FakeViewer:
    """mujoco.viewer.launch_passive's handle, headless: counts syncs, closes after ``frames`` of them."""

    def __init__(self, frames):
        self.frames, self.syncs, self.user_scn, self.scenes = frames, 0, None, []

    def launch_passive(self, model, data):
        import mujoco

        self.model, self.data = model, data
        self.user_scn = mujoco.MjvScene(model, maxgeom=50)
        return self

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def is_running(self):
        return self.syncs < self.frames

    def lock(self):
        import contextlib

        return contextlib.nullcontext()

    def sync(self):
        self.syncs += 1
        self.scenes.append((float(self.data.time), float(self.data.qpos[0]), self.user_scn.ngeom))


def test_view_live_runs_the_loop_at_real_time(monkeypatch):
    """Live: the scenario's loop drives the viewer (synced at 60 Hz, not faster than real time)."""
    import time

    import mujoco.viewer

    from contourwalk.app import viewer

    fake = FakeViewer(frames=10**6)
    monkeypatch.setattr(viewer, "display_problem", lambda: None)
    monkeypatch.setattr(mujoco.viewer, "launch_passive", fake.launch_passive)
    t0 = time.perf_counter()
    res = viewer.view(config="paper", duration=0.25)
    assert res.exit_status() == 0 and res.how == "completed" and res.seconds == pytest.approx(0.25, abs=2e-3)
    wall = time.perf_counter() - t0
    assert 13 <= fake.syncs <= 17  # 0.25 s at 60 Hz
    assert wall >= 0.2  # real time, not as fast as it can
    times = [s[0] for s in fake.scenes]
    assert times == sorted(times) and times[-1] == pytest.approx(0.25, abs=0.02)


def test_view_replay_shows_the_log_until_closed(tmp_path, monkeypatch):
    import mujoco.viewer

    from contourwalk.app import viewer
    from contourwalk.app.runner import run_scenario
    from contourwalk.app.scenario import load_scenario

    run_scenario(load_scenario(write(tmp_path / "s.yaml", scenario(**NO_PUSH, duration=0.3))),
                 out_dir=tmp_path / "r", video=False, figures=False, progress=False)
    fake = FakeViewer(frames=8)
    monkeypatch.setattr(viewer, "display_problem", lambda: None)
    monkeypatch.setattr(mujoco.viewer, "launch_passive", fake.launch_passive)
    res = viewer.view(log=str(tmp_path / "r" / "log.npz"))
    assert res.exit_status() == 0 and res.how == "closed"
    assert fake.syncs == 8 and all(n == 4 for _, _, n in fake.scenes)  # contour + s_d marker every frame
    xs = [x for _, x, _ in fake.scenes]
    assert xs[-1] > xs[0]  # the pelvis moves forward as the replay plays
