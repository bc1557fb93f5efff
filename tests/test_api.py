"""The public API (contourwalk.load/run/simulation/Stepper): one set of log names in memory and on disk,
figures on demand, your own controller by object or by `module:Class`."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from scenario_files import scenario, write

import contourwalk as cw
from contourwalk.app import cli

NO_PUSH = {"disturbances.push": None}

OWN = '''
import numpy as np
from contourwalk.controllers.contouring import ContouringController


class Damped(ContouringController):
    name = "damped"

    def command(self, t, y, yd):
        return -self.kp * y - 2 * self.kd * yd


class NotAController:
    pass
'''


def test_import_does_not_import_mujoco():
    code = "import sys, contourwalk; assert 'mujoco' not in sys.modules; contourwalk.load; print('ok')"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=60)
    assert p.stdout.strip() == "ok", p.stderr


def test_load_from_file_name_mapping_and_overrides(tmp_path):
    path = write(tmp_path / "s.yaml", scenario(**NO_PUSH))
    a = cw.load(path)
    b = cw.load(scenario(**NO_PUSH))
    c = cw.load(a, duration=0.3, controller__kp=400.0)
    assert a.name == b.name == "robust" and a.file.duration == 1.0 and c.file.duration == 0.3
    assert c.file.controller.kp == 400.0 and c.file.controller.gains()[0][3] == 400 and a.file.duration == 1.0
    assert cw.load("compare").file.controller.gains()[0][1] == 36.0 and cw.load().name == "paper"
    with pytest.raises(cw.ConfigError, match="initial.errors.contuor: unknown key"):
        cw.load(a, initial__errors__contuor=0.1)


def test_a_scenario_is_its_validated_file_and_what_a_run_builds():
    """README: ``scn.file`` is the validated ScenarioFile (defaults filled in); beside it the built objects only;
    ``scn.replace`` validates a changed copy and leaves the scenario as it was."""
    from contourwalk.config.schema import ScenarioFile
    from contourwalk.control.contour import Contour
    from contourwalk.control.trajectory import Trajectory

    scn = cw.load("circle")
    assert type(scn.file) is ScenarioFile and scn.file.controller.control_dt is None and scn.file.duration > 0
    assert scn.name == "circle" and scn.file.contour.type == "circle" and isinstance(scn.contour, Contour)
    assert isinstance(scn.s_d, Trajectory) and scn.s_d(0.0) == scn.replace().s_d(0.0)
    assert scn.model.robot == "yaw" and "robot" not in scn.file.model.model_fields_set  # (resolved for the curve)
    short = scn.replace(duration=0.5, controller__control_dt=0.002)
    assert short.file.duration == 0.5 and short.file.controller.control_dt == 0.002
    assert scn.file.duration != 0.5 and scn.file.controller.control_dt is None
    with pytest.raises(cw.ConfigError, match="circle.yaml: controller.control_dt: expected a positive number, got -1.0"):
        scn.replace(controller__control_dt=-1.0)


def test_run_result_log_names_are_log_npz_names(tmp_path):
    res = cw.run(scenario(**NO_PUSH), duration=0.2, out_dir=tmp_path / "r")
    on_disk = np.load(tmp_path / "r" / "log.npz")
    assert sorted(res.log) == sorted(on_disk.files)
    for k in ("time", "q", "qdot", "contact_wrench", "y", "u"):
        assert np.array_equal(res.log[k], on_disk[k]), k
    assert not (tmp_path / "r" / "contour.png").exists()
    paths = res.figures()  # on demand
    assert [p.name for p in paths] == ["contour.png", "position.png", "pattern.png"] and all(p.exists() for p in paths)


def test_run_writes_nothing_without_out_dir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = cw.run(scenario(**NO_PUSH), duration=0.1)
    assert res.out_dir is None and res.files == [] and list(tmp_path.iterdir()) == []
    assert res.summary["stop_reason"] == "completed" and res.log["y"].shape == (100, 11)


def test_own_controller_by_object_and_by_name(tmp_path, monkeypatch, capsys):
    (tmp_path / "mine.py").write_text(OWN)
    monkeypatch.syspath_prepend(str(tmp_path))
    import mine

    scn = cw.load(scenario(**NO_PUSH), duration=0.3)
    sim = cw.simulation(scn)
    kp, kd = scn.file.controller.gains()
    obj = mine.Damped(sim.plant, sim.ctrl.gait, scn.s_d, kp=kp, kd=kd)
    by_obj = cw.run(scn, controller=obj)
    by_class = cw.run(scn, controller=mine.Damped)
    by_name = cw.run(scn, controller__type="mine:Damped")
    assert by_obj.summary["controller"] == by_class.summary["controller"] == by_name.summary["controller"] == "damped"
    assert np.array_equal(by_obj.log["u"], by_name.log["u"]) and np.array_equal(by_class.log["u"], by_name.log["u"])
    default = cw.run(scn)
    assert not np.allclose(default.log["u"], by_obj.log["u"])  # twice the damping: other torques
    # a class without the contact QP's keyword still runs with support: contact (the QP is the built-ins')
    contact = cw.load(scn, support="contact", controller__type="mine:Damped")
    assert type(cw.simulation(contact).ctrl).__name__ == "Damped"
    # bad names: one line, exit 2
    for kind, expected in (("mine:NotAController", "to be a subclass of contourwalk.controllers.base.Controller"),
                           ("nosuchmodule:X", "cannot import 'nosuchmodule'"),
                           ("mine", "expected one of contouring, baseline or module:Class")):
        path = write(tmp_path / "s.yaml", scenario(**NO_PUSH, **{"controller.type": kind}))
        rc = cli.main(["run", "--config", str(path), "--no-video", "--quiet", "--out", str(tmp_path / "o")])
        err = capsys.readouterr().err
        assert rc == 2 and err.startswith(f"contourwalk: {path}: controller.type: ") and expected in err, err


def test_stepper(tmp_path):
    st = cw.Stepper(scenario(**NO_PUSH))
    q0 = st.data.qpos.copy()
    u = st.step(50)
    assert st.time == pytest.approx(0.05) and u.shape == (11,) and np.all(np.isfinite(u))
    assert not np.array_equal(q0, st.data.qpos)
    assert abs(st.controller.diagnostics.y[1]) < 0.02  # the contour error decays from its 2 cm


def test_stepper_on_a_gait_family_starts_on_the_ground():
    """A scenario whose gait is a family (ground_push: the ground family, mid-step on the ground) steps: its
    initial state is the controller's first blend's (it raised AttributeError: 'GaitFamily' ... 'phis')."""
    st = cw.Stepper("ground_push")
    u = st.step(100)
    assert st.time == pytest.approx(0.1) and np.all(np.isfinite(u))
    assert abs(st.controller.diagnostics.y[1]) < 0.02 and st.data.ncon > 0  # the stance foot on the floor


def test_stepper_refuses_a_standing_start():
    """A standing start (ground.yaml's initial.standing) is a double-support domain of the hybrid loop: the
    Stepper, which runs the single-support controller alone, names the key instead of starting mid-step."""
    with pytest.raises(cw.ConfigError, match="initial.standing"):
        cw.Stepper("ground")


def test_an_interrupted_run_keeps_log_and_summary_and_draws_nothing(tmp_path):
    """Ctrl-C during the simulation (here: raised inside the controller at 0.1 s): the run stops at once,
    log.npz and summary.json are whole, no figure or video follows, the exit status is 130."""
    import json

    scn = cw.load(scenario(**NO_PUSH), duration=1.0)
    sim = cw.simulation(scn)
    ctrl = sim.ctrl
    real = ctrl.compute

    def compute(t, data):
        if t >= 0.1:
            raise KeyboardInterrupt
        return real(t, data)

    ctrl.compute = compute
    ctrl.compiled = lambda: None  # (the loop calls compute from Python, not the compiled parts)
    res = cw.run(scn, controller=ctrl, out_dir=tmp_path / "r", figures=True, video=tmp_path / "v.mp4")
    assert res.exit_status() == 130 and res.summary["stop_reason"] == "interrupted"
    assert sorted(p.name for p in (tmp_path / "r").iterdir()) == ["log.npz", "summary.json"]
    assert not (tmp_path / "v.mp4").exists()
    assert json.loads((tmp_path / "r" / "summary.json").read_text())["sim_time"] == pytest.approx(0.1, abs=2e-3)
    assert np.load(tmp_path / "r" / "log.npz")["time"][-1] == pytest.approx(0.099, abs=2e-3)


def test_the_loop_calls_a_probe_every_step():
    scn = cw.load(scenario(**NO_PUSH), duration=0.05)
    seen = []
    sim = cw.simulation(scn)
    sim.run(probe=lambda s, row: seen.append((row, float(s.d.time))))
    assert [r for r, _ in seen] == list(range(50)) and seen[-1][1] == pytest.approx(0.05)
