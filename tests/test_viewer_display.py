"""`contourwalk view` on a display: MuJoCo's interactive viewer (mujoco.viewer) under a virtual X server
(Debian's xvfb, installed by .ci/setup.sh), as a user runs it: a live run and a log's replay each open
the window, advance and exit 0; closing the window exits 0, Ctrl-C exits 130 (README, Other commands)."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from scenario_files import sigint_default

CLI = [sys.executable, "-m", "contourwalk.app.cli"]


@pytest.fixture(scope="module")
def display():
    """A virtual X server (Xvfb) on a free display number; its DISPLAY.  (1280 x 1024, as xvfb-run: on a
    1024 x 768 screen the viewer, whose window is larger, crashed at exit with SIGSEGV.)"""
    if shutil.which("Xvfb") is None:
        if os.environ.get("CI"):
            pytest.fail("Xvfb is missing: .ci/setup.sh installs Debian's xvfb")
        pytest.skip("Xvfb is not installed (apt-get install xvfb)")
    r, w = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                            pass_fds=[w], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(w)
    try:
        text = b""
        while not text.endswith(b"\n"):  # "N\n" once it is ready (closing the pipe before the newline kills it)
            chunk = os.read(r, 16)
            if not chunk:
                break
            text += chunk
        number = text.decode().strip()
        assert number.isdigit(), "Xvfb did not start"
        yield f":{number}"
    finally:
        os.close(r)
        proc.terminate()
        proc.wait(timeout=10)


def _env(display):
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "WAYLAND_DISPLAY")}
    return {**env, "DISPLAY": display}


def _view(args, display, tmp_path, timeout=180):
    t0 = time.perf_counter()
    p = subprocess.run([*CLI, "view", *args], cwd=tmp_path, env=_env(display), capture_output=True, text=True,
                       timeout=timeout, check=False)
    return p, time.perf_counter() - t0


def test_view_live_opens_advances_and_exits_0(display, tmp_path):
    p, wall = _view(["--config", "paper", "--duration", "2"], display, tmp_path)
    assert p.returncode == 0, p.stderr
    assert "viewer open" in p.stderr
    assert p.stdout.strip().splitlines()[-1] == "view: paper live: ended after 2.00 s"  # it advanced 2 s
    assert wall >= 2.0  # at real time


def test_view_replay_of_a_log_opens_advances_and_exits_0(display, tmp_path):
    from contourwalk.app.cli import main

    assert main(["run", "--config", "paper", "--duration", "1", "--no-video", "--no-figures", "--quiet",
                 "--out", str(tmp_path / "runs" / "paper")]) == 0
    p, wall = _view(["--log", "runs/paper/log.npz", "--duration", "1.5"], display, tmp_path)
    assert p.returncode == 0, p.stderr
    last = p.stdout.strip().splitlines()[-1]
    assert last.startswith("view: replay of runs/paper/log.npz: ended after 1.5"), last
    assert wall >= 1.5


def _start(args, display, tmp_path):
    with sigint_default():  # (SIGINT handled even in a suite started with `pytest &`)
        proc = subprocess.Popen([*CLI, "view", *args], cwd=tmp_path, env=_env(display), stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
    line = ""
    deadline = time.monotonic() + 120
    while "viewer open" not in line and time.monotonic() < deadline and proc.poll() is None:
        line = proc.stderr.readline()
    assert "viewer open" in line, "the viewer did not open"
    return proc


def test_ctrl_c_ends_the_view_with_130(display, tmp_path):
    for args in (["--config", "paper", "--duration", "30"], ["--log", str(_a_log(tmp_path))]):
        proc = _start(args, display, tmp_path)
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
        assert proc.returncode == 130, (args, err)
        assert "Traceback" not in err and out.strip().splitlines()[-1].startswith("view: ")
        assert "interrupted" in out


def test_closing_the_window_ends_the_view_with_0(display, tmp_path):
    """The window closed (the viewer's exit request, as its close button sets it) after a few frames."""
    script = tmp_path / "close_after.py"
    script.write_text(
        "import sys, mujoco.viewer\n"
        "real = mujoco.viewer.launch_passive\n"
        "def launch(m, d, **kw):\n"
        "    h = real(m, d, **kw)\n"
        "    sync, n = h.sync, [0]\n"
        "    def counted(*a, **k):\n"
        "        sync(*a, **k)\n"
        "        n[0] += 1\n"
        "        if n[0] == 20:\n"
        "            h.close()\n"
        "    h.sync = counted\n"
        "    return h\n"
        "mujoco.viewer.launch_passive = launch\n"
        "from contourwalk.app.cli import main\n"
        "sys.exit(main(sys.argv[1:]))\n")
    for args, what in ((["--config", "paper", "--duration", "30"], "view: paper live: window closed after 0.3"),
                       (["--log", str(_a_log(tmp_path))], "view: replay of ")):
        p = subprocess.run([sys.executable, str(script), "view", *args], cwd=tmp_path, env=_env(display),
                           capture_output=True, text=True, timeout=120, check=False)
        assert p.returncode == 0, p.stderr
        last = p.stdout.strip().splitlines()[-1]
        assert last.startswith(what) and "window closed" in last, last


def _a_log(tmp_path) -> Path:
    log = tmp_path / "short" / "log.npz"
    if not log.exists():
        from contourwalk.app.cli import main

        assert main(["run", "--config", "paper", "--duration", "0.5", "--no-video", "--no-figures", "--quiet",
                     "--out", str(log.parent)]) == 0
    return log
