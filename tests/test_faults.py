"""Faults during a run end it cleanly: a stop_reason in summary.json and the log kept up to that
point; output files are written atomically (Ctrl-C included); the same scenario and seed give
bit-identical logs."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import mujoco
import numpy as np
import pytest
from scenario_files import gait_file, scenario, sigint_default, write

from contourwalk.app.runner import build_simulation, run_scenario
from contourwalk.app.scenario import load_scenario
from contourwalk.config import atomic
from contourwalk.hybrid.simulation import SimulationFault

NO_PUSH = {"disturbances.push": None}


def run(tmp_path, name="s", duration=None, **overrides):
    path = write(tmp_path / f"{name}.yaml", scenario(**{**NO_PUSH, **overrides}))
    res = run_scenario(load_scenario(path), out_dir=tmp_path / name, video=False, figures=False, progress=False,
                       duration=duration)
    return res


def check_kept(res):
    """summary.json names the stop; log.npz holds every step up to it; no temporary files."""
    out = res.out_dir
    summary = json.loads((out / "summary.json").read_text())
    log = np.load(out / "log.npz")
    dt = res.sim.m.opt.timestep
    assert log["time"].shape[0] == res.sim.log.n > 0
    assert summary["sim_time"] == pytest.approx(log["time"][-1] + dt)
    assert np.all(np.isfinite(log["q"]))
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]
    return summary, log


def test_fall_when_the_controller_model_is_far_too_light(tmp_path):
    """Mass mismatch: the controller's model weighs 2 % of the plant, so it cannot hold it up."""
    res = run(tmp_path, duration=1.0, **{"controller.model_mass_scale": 0.02})
    summary, log = check_kept(res)
    assert summary["stop_reason"] == "fell" and summary["fell"]
    assert "pelvis height" in summary["stop_message"]
    assert summary["sim_time"] < 0.9
    assert log["q"][-1, 2] < 0.47  # the pelvis came down


def test_divergence_with_absurd_gains(tmp_path):
    """Kp = 1e6 with a 1 ms control step is unstable in discrete time: from a 0.1 mm contour
    error the state grows step by step until it blows up."""
    res = run(tmp_path, duration=0.5, **{"controller.kp": 1e6, "controller.kd": 2000.0,
                                         "initial.errors": {"contour": 1e-4}})
    summary, log = check_kept(res)
    assert summary["stop_reason"] == "diverged"
    assert "|q̇|" in summary["stop_message"]
    speed = np.max(np.abs(log["qdot"]), axis=1)
    assert len(speed) >= 3 and speed[-1] > 10 * speed[1]  # it grew before the run stopped


def test_singular_decoupling_when_the_gait_straightens_the_knee(tmp_path):
    """A gait that asks for the pelvis higher than the straight stance leg reaches: the knee snaps
    straight, cond([J_st; J_y]) grows as ~1/knee angle and the run stops before it diverges."""
    gait_file(tmp_path / "tiptoe.yaml", name="tiptoe", z_h=[0.76, 0.78, 0.82, 0.84, 0.84, 0.84])
    res = run(tmp_path, duration=1.5, gait="tiptoe.yaml")
    summary, log = check_kept(res)
    assert summary["stop_reason"] == "singular_decoupling", summary["stop_message"]
    assert "cond([J_st; J_y])" in summary["stop_message"]
    knee = res.sim.plant.qadr["knee_L"]
    assert log["q"][-1, knee] < 0.05  # nearly straight


def fail_after(monkeypatch, t_fail: float, fail) -> None:
    """From t_fail on, the contouring controller's torques u become ``fail(u)`` (which may raise):
    its ``compute`` wrapped, and run from Python (not as compiled parts inside the loop)."""
    from contourwalk.controllers.contouring import ContouringController

    orig = ContouringController.compute

    def compute(self, t, data):
        u = orig(self, t, data)
        return fail(u) if t > t_fail else u

    monkeypatch.setattr(ContouringController, "compute", compute)
    monkeypatch.setattr(ContouringController, "compiled", lambda self: None)


def test_an_exception_in_the_controller_keeps_the_log(tmp_path, monkeypatch):
    scn = load_scenario(write(tmp_path / "s.yaml", scenario(**NO_PUSH)))

    def unplugged(u):
        raise RuntimeError("sensor unplugged")

    fail_after(monkeypatch, 0.1, unplugged)
    res = run_scenario(scn, out_dir=tmp_path / "o", video=False, figures=False, progress=False, duration=0.5)
    summary, log = check_kept(res)
    assert summary["stop_reason"] == "error" and "sensor unplugged" in summary["stop_message"]
    assert log["time"][-1] == pytest.approx(0.1, abs=2e-3)


def test_a_nan_torque_ends_the_run_at_that_step(tmp_path, monkeypatch):
    """MuJoCo zeroes a non-finite ctrl and warns (mjWARN_BADCTRL); the run ends there instead of
    walking on with zero torques until the robot falls."""
    monkeypatch.chdir(tmp_path)  # (MuJoCo's warning handler appends to MUJOCO_LOG.TXT in the cwd)
    scn = load_scenario(write(tmp_path / "s.yaml", scenario(**NO_PUSH)))
    fail_after(monkeypatch, 0.1, lambda u: u * np.nan)
    res = run_scenario(scn, out_dir=tmp_path / "o", video=False, figures=False, progress=False, duration=0.5)
    summary, log = check_kept(res)
    assert summary["stop_reason"] == "mujoco_warning" and "BADCTRL" in summary["stop_message"]
    assert log["time"][-1] == pytest.approx(0.1, abs=2e-3)


def test_contourwalk_run_leaves_no_mujoco_log_in_the_working_directory(tmp_path, monkeypatch):
    """MuJoCo's warning (here: a NaN torque) is in summary.json and on the console, not in a
    MUJOCO_LOG.TXT that MuJoCo's default handler would append to in the user's directory."""
    from contourwalk.app import cli

    monkeypatch.chdir(tmp_path)
    path = write(tmp_path / "s.yaml", scenario(**NO_PUSH))
    fail_after(monkeypatch, 0.05, lambda u: u * np.nan)
    code = cli.main(["run", "--config", str(path), "--out", str(tmp_path / "o"), "--duration", "0.2",
                     "--no-video", "--no-figures", "--quiet"])
    assert code == 1
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["stop_reason"] == "mujoco_warning"
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


# ---------------------------------------------------------------------- the detectors, state by state
@pytest.fixture(scope="module")
def sim(tmp_path_factory):
    path = write(tmp_path_factory.mktemp("det") / "s.yaml", scenario(**NO_PUSH))
    return build_simulation(load_scenario(path), duration=0.1)


def _fault(sim, edit):
    """The fault that the monitor raises for the initial state edited by ``edit(m, d)``."""
    d = sim.d
    saved = d.qpos.copy(), d.qvel.copy()
    try:
        edit(sim.m, d)
        mujoco.mj_forward(sim.m, d)
        with pytest.raises(SimulationFault) as exc:
            sim.faults.check(d)
        return exc.value
    finally:
        d.qpos[:], d.qvel[:] = saved
        d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number = 0
        mujoco.mj_forward(sim.m, d)


def test_the_initial_state_has_no_fault(sim):
    sim.faults.check(sim.d)


def test_detects_nan(sim):
    def edit(m, d):
        d.qvel[8] = np.nan

    assert _fault(sim, edit).reason == "diverged"


def test_detects_mujoco_warning(sim):
    def edit(m, d):
        d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number = 1

    f = _fault(sim, edit)
    assert f.reason == "mujoco_warning" and "BADQACC" in str(f)


def test_detects_low_pelvis(sim):
    def edit(m, d):
        d.qpos[2] = 0.4

    f = _fault(sim, edit)
    assert f.reason == "fell" and "pelvis height" in str(f)


def test_detects_trunk_tilt(sim):
    def edit(m, d):
        d.qpos[sim.plant.qadr["trunk"]] = 1.15

    f = _fault(sim, edit)
    assert f.reason == "fell" and "trunk tilt" in str(f)


def test_detects_a_contact_other_than_the_feet(sim):
    """The swing leg swung down through the floor (its knee straight, its hip pitched back)."""
    def edit(m, d):
        d.qpos[sim.plant.qadr["hip_pitch_R"]] = 0.0
        d.qpos[sim.plant.qadr["knee_R"]] = 0.0
        d.qpos[2] -= 0.03  # pelvis 0.8 m above the ankle would need 0.82 m: the shin is in the floor

    f = _fault(sim, edit)
    assert f.reason == "fell" and "touched the ground" in str(f), str(f)


def test_every_fault_is_caught_at_its_threshold(tmp_path):
    """Each of the monitor's tests raises just past its threshold (an edit of MjData's arrays, as
    the loop would find them after a step), and a normal walking state passes."""
    sim = build_simulation(load_scenario(write(tmp_path / "s.yaml", scenario(**NO_PUSH))), duration=0.3).run()
    d, m, o = sim.d, sim.m, sim.scenario.faults
    assert sim.stop_reason == "completed"
    sim.faults.check(d)
    saved = {f: getattr(d, f).copy() for f in ("qpos", "qvel", "qacc")}

    def restore():
        for f, val in saved.items():
            getattr(d, f)[:] = val
        d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number = 0
        mujoco.mj_kinematics(m, d)

    trunk = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk")
    caps = [g for g in range(m.ngeom) if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE and m.geom_bodyid[g] != 0]
    faults = {
        "qpos NaN": (lambda: d.qpos.__setitem__(9, np.nan), "diverged"),
        "qvel inf": (lambda: d.qvel.__setitem__(3, np.inf), "diverged"),
        "qacc NaN": (lambda: d.qacc.__setitem__(12, np.nan), "diverged"),
        "speed": (lambda: d.qvel.__setitem__(8, 1.0001 * o.max_speed), "diverged"),
        "warning": (lambda: setattr(d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)], "number", 1), "mujoco_warning"),
        "pelvis low": (lambda: d.xpos.__setitem__((sim.plant.pelvis, 2), o.fall_height - 1e-9), "fell"),
        "trunk tilt": (lambda: d.xmat.__setitem__((trunk, 8), np.cos(o.fall_tilt + 1e-6)), "fell"),
        "hip low": (lambda: d.site_xpos.__setitem__((sim.plant.hip_site["R"], 2), o.hip_height - 1e-9), "fell"),
        "capsule low": (lambda: d.geom_xpos.__setitem__((caps[-1], 2), -1e-9), "fell"),
        # a NaN among the margins (not the first one: Python's min would skip it)
        "capsule NaN": (lambda: d.geom_xpos.__setitem__((caps[len(caps) // 2], 2), np.nan), "diverged"),
    }
    for name, (make_fault, reason) in faults.items():
        restore()
        make_fault()
        with pytest.raises(SimulationFault) as exc:
            sim.faults.check(d)
        assert exc.value.reason == reason, name
    restore()
    sim.faults.check(d)
    # just inside the thresholds: no fault
    d.qvel[8] = 0.9999 * o.max_speed
    d.xpos[sim.plant.pelvis, 2] = o.fall_height + 1e-9
    sim.faults.check(d)
    restore()


def test_condition_number_threshold_and_check_interval(sim):
    f, o = sim.faults, sim.scenario.faults
    assert f.condition_interval(40.0) == o.condition_every
    assert f.condition_interval(0.2 * o.condition_max) == 1  # near a singular pose: every call
    with pytest.raises(SimulationFault) as exc:
        f.condition_interval(1.01 * o.condition_max)
    assert exc.value.reason == "singular_decoupling"


@pytest.mark.parametrize("key, value, reason, message", [
    ("fall_height", 0.9, "fell", "pelvis height"),
    ("fall_tilt", 0.01, "fell", "trunk tilt"),
    ("hip_height", 0.95, "fell", "a hip reached the ground"),
    ("max_speed", 0.05, "diverged", "> 0.05"),
    ("condition_max", 5.0, "singular_decoupling", "> 5"),
])
def test_each_faults_key_of_a_scenario_sets_its_threshold(key, value, reason, message):
    """``faults.<key>`` in a scenario is the threshold the loop stops at (docs/scenario.md): the paper's start,
    which passes the defaults, stops at once with the key's stop_reason."""
    import contourwalk as cw

    res = cw.run("paper", duration=0.2, **{f"faults__{key}": value})
    assert getattr(res.sim.faults.settings, key) == value and res.scenario.file.faults == res.sim.scenario.faults
    assert res.summary["stop_reason"] == reason and message in res.summary["stop_message"], res.summary
    assert res.summary["sim_time"] < 0.06  # (the condition number: at the 50th control update)
    assert cw.run("paper", duration=0.01).summary["stop_reason"] == "completed"  # (the defaults: no fault)


def test_faults_condition_every_is_the_controllers_check_interval():
    import contourwalk as cw

    assert cw.simulation(cw.load("paper", duration=0.1)).ctrl.check_condition_every == 50
    sim = cw.simulation(cw.load("paper", duration=0.1, faults__condition_every=7))
    assert sim.ctrl.check_condition_every == 7 and sim.faults.condition_interval(40.0) == 7


# ---------------------------------------------------------------------- determinism and atomic files
def test_same_scenario_and_seed_give_bit_identical_logs(tmp_path):
    over = {"disturbances.noise.q": 0.001, "disturbances.noise.qd": 0.01, "seed": 7,
            "disturbances.push": {"magnitude": 80.0, "direction_deg": 45.0, "start": 0.2, "duration": 0.1}}
    a = run(tmp_path, "a", duration=0.6, **over)
    b = run(tmp_path, "b", duration=0.6, **over)
    la, lb = np.load(a.out_dir / "log.npz"), np.load(b.out_dir / "log.npz")
    assert sorted(la.files) == sorted(lb.files)
    for k in la.files:
        assert la[k].dtype == lb[k].dtype and la[k].shape == lb[k].shape, k
        assert la[k].tobytes() == lb[k].tobytes(), k  # bit for bit
    c = run(tmp_path, "c", duration=0.6, **{**over, "disturbances.noise.seed": 8})
    assert not np.array_equal(np.load(c.out_dir / "log.npz")["u"], la["u"])  # the seed matters


def test_the_push_forms_agree(tmp_path):
    """magnitude + direction_deg is the same push as the force vector."""
    f = 80.0 * np.array([np.cos(np.radians(30)), np.sin(np.radians(30)), 0.0])
    a = load_scenario(write(tmp_path / "a.yaml", scenario(**{"disturbances.push": {
        "magnitude": 80.0, "direction_deg": 30.0, "start": 0.2, "duration": 0.1}})))
    b = load_scenario(write(tmp_path / "b.yaml", scenario(**{"disturbances.push": {
        "force": f.tolist(), "start": 0.2, "duration": 0.1}})))
    assert np.allclose(a.file.disturbances.push[0].vector(), b.file.disturbances.push[0].vector())
    # and the push acts: the trunk's applied force during it, nothing before or after
    sim = build_simulation(a, duration=0.4)
    assert np.allclose(sim.push_at(0.25), f) and not sim.push_at(0.1).any() and not sim.push_at(0.31).any()


def test_atomic_write_leaves_nothing_half_written(tmp_path, monkeypatch):
    target = tmp_path / "summary.json"
    target.write_text('{"old": true}\n')

    def interrupted(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        atomic.atomic_write(target, '{"new": ')
    assert target.read_text() == '{"old": true}\n'
    assert [p.name for p in tmp_path.iterdir()] == ["summary.json"]


def _on_a_terminal(cmd, env):
    """Start ``cmd`` with its stderr on a pseudo-terminal (so that it shows its progress bars, as in a shell);
    (the process, the terminal's reading end)."""
    import fcntl
    import pty
    import struct
    import termios

    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # (a new pty is 0 columns wide)
    with sigint_default():  # (SIGINT handled even in a suite started with `pytest &`)
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=slave, env=env)
    os.close(slave)
    return p, master


class _Terminal:
    """Reads a pseudo-terminal's output continuously in a thread, so that the process never blocks on a
    full terminal buffer (its progress bar writes while the test waits on stdout)."""

    def __init__(self, fd: int):
        import threading

        self.fd, self.data = fd, b""
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self) -> None:
        while True:
            try:
                chunk = os.read(self.fd, 4096)
            except OSError:  # the other end closed
                break
            if not chunk:
                break
            self.data += chunk

    def wait_for(self, ready, timeout: float, p) -> bool:
        t0 = time.time()
        while time.time() - t0 < timeout and p.poll() is None:
            if ready(self.data):
                return True
            time.sleep(0.05)
        return ready(self.data)

    def rest(self) -> bytes:
        """Everything the process wrote, once it has ended."""
        self.thread.join(timeout=30)
        os.close(self.fd)
        return self.data.replace(b"\r\n", b"\n")


def test_ctrl_c_keeps_a_whole_summary_and_log(tmp_path):
    """SIGINT in the middle of `contourwalk run`: the run stops with stop_reason "interrupted",
    summary.json parses, log.npz loads, and no temporary file is left."""
    # long enough that the run is still going when the signal comes (60 s ran out in 1.9 s wall)
    path = write(tmp_path / "s.yaml", scenario(**NO_PUSH, duration=600.0))
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    p, tty = _on_a_terminal([sys.executable, "-m", "contourwalk.app.cli", "run", "--config", str(path), "--out",
                             str(out), "--no-video", "--no-figures"], env)
    # wait until the simulation runs (the progress bar shows simulated time), then interrupt
    # (a cold Numba cache compiles for minutes under load before the first step: wait for it, and fail
    # plainly if the simulation never starts, rather than interrupt the compiler)
    term = _Terminal(tty)
    started = term.wait_for(lambda b: b"  sim |" in b and b"steps" in b and b" 0.00/" not in b.split(b"\r")[-1],
                            600, p)
    assert started, term.data[-2000:]
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    stdout, _ = p.communicate(timeout=120)
    stderr = term.rest()
    assert p.returncode == 130, (stdout, stderr)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["stop_reason"] == "interrupted"
    assert 0.0 < summary["sim_time"] < 600.0
    log = np.load(out / "log.npz")
    assert log["time"].shape[0] > 100 and summary["sim_time"] == pytest.approx(log["time"][-1] + 0.001, abs=2e-3)
    assert not [q for q in out.iterdir() if q.name.endswith(".tmp")]
    assert b"interrupted" in stdout


def test_ctrl_c_while_the_video_renders(tmp_path):
    """SIGINT while `contourwalk run` renders its video: exit 130 with one line, summary.json and log.npz
    whole, no video and no temporary file left."""
    from contourwalk.analysis.render import probe_gl

    if probe_gl() is None and not os.environ.get("CI"):
        pytest.skip("no OpenGL back-end here")
    path = write(tmp_path / "s.yaml", scenario(**NO_PUSH, duration=3.0))
    out, video = tmp_path / "out", tmp_path / "v.mp4"
    p, tty = _on_a_terminal([sys.executable, "-m", "contourwalk.app.cli", "run", "--config", str(path), "--out",
                             str(out), "--video", str(video), "--no-figures"], {**os.environ, "PYTHONUNBUFFERED": "1"})
    term = _Terminal(tty)
    assert term.wait_for(lambda b: b"frame" in b.split(b"video:")[-1], 600, p), term.data[-2000:]
    time.sleep(0.3)
    p.send_signal(signal.SIGINT)
    stdout, _ = p.communicate(timeout=120)
    stderr = term.rest()
    assert p.returncode == 130, (stdout, stderr)
    assert stderr.decode().strip().splitlines()[-1] == "contourwalk: interrupted"
    assert b"Error writing" not in stderr and b"Traceback" not in stderr
    assert json.loads((out / "summary.json").read_text())["stop_reason"] == "completed"
    assert np.load(out / "log.npz")["time"].shape[0] == 3000
    assert not video.exists() and not [q for q in tmp_path.iterdir() if q.name.endswith((".tmp", ".tmp.mp4"))]
