"""Every user file (scenario, gait, sweep) is validated on load: a bad one gives one line on stderr
naming the file, the key and what was expected, exit status 2, and no traceback."""

from __future__ import annotations

import subprocess
import sys

import pytest
import yaml
from scenario_files import gait_file, scenario, write

from contourwalk.app import cli


def run_cli(capsys, *args):
    rc = cli.main([str(a) for a in args])
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def assert_config_error(capsys, path, key, expected, *args):
    """`contourwalk run` on ``path`` fails with one line naming the file, the key and ``expected``."""
    out_dir = path.parent / "out"
    rc, out, err = run_cli(capsys, *(args or ("run", "--config", path, "--out", out_dir, "--no-video",
                                              "--duration", "0.01", "--quiet")))
    assert rc == 2, (rc, out, err)
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    line = lines[0]
    assert line.startswith(f"contourwalk: {path}"), line
    if key:
        assert f": {key}: " in line, line
    assert expected in line, line
    assert not (out_dir / "summary.json").exists()
    return line


# (overrides, key named in the message, what the message says was expected)
SCENARIO_CASES = {
    "unknown top-level key": ({"colour": "red"}, "colour", "unknown key"),
    "unknown nested key": ({"controller.kpp": 841}, "controller.kpp", "unknown key"),
    "unknown push key": ({"disturbances.push.strength": 3}, "disturbances.push.strength", "unknown key"),
    "wrong type: number": ({"duration": "ten"}, "duration", "expected a number"),
    "wrong type: mapping": ({"controller": 5}, "controller", "expected a mapping"),
    "wrong type: string": ({"support": 3}, "support", "expected a string"),
    "wrong type: list of gains": ({"controller.kp": [1, 2, 3]}, "controller.kp", "11 numbers"),
    "bad choice": ({"support": "glued"}, "support", "expected one of held, contact"),
    "zero gain": ({"controller.kp": 0}, "controller.kp", "expected positive gains"),
    "negative gain in a list": ({"controller.kp": [841] * 10 + [-1]}, "controller.kp", "expected positive gains"),
    "A not Hurwitz": ({"controller.kd": [58] * 5 + [0] + [58] * 5}, "controller.kd", "not Hurwitz"),
    "A not Hurwitz (negative damping)": ({"controller.kd": -58}, "controller.kd", "not Hurwitz"),
    "negative duration": ({"duration": -1}, "duration", "expected a positive number"),
    "phase out of range": ({"initial.phase": 2.0}, "initial.phase", "expected a number <= 0.95"),
    "initial error out of range": ({"initial.errors.contour": 0.5}, "initial.errors.contour", "<= 0.2"),
    "unknown initial error": ({"initial.errors.y_h": 0.01}, "initial.errors.y_h", "unknown key"),
    "timestep too large": ({"model.timestep": 0.1}, "model.timestep", "at most 0.005"),
    "timestep too small": ({"model.timestep": 1e-7}, "model.timestep", "expected a number >= 5e-05"),
    "zero friction": ({"model.friction": 0}, "model.friction", "expected a positive number"),
    "mass mismatch out of range": ({"controller.model_mass_scale": 0}, "controller.model_mass_scale",
                                   "expected a positive number"),
    "s_d not monotonic": ({"s_d": {"type": "paper", "v": -0.1}}, "s_d", "monotonically increasing"),
    "s_d not C1": ({"s_d": {"type": "piecewise", "speeds": [[0, 0.3], [0.5, 0.6]], "blend": 0}}, "s_d",
                   "continuously differentiable"),
    "s_d bad table": ({"s_d": {"type": "piecewise", "speeds": [[0, 0.3], [0, 0.6]]}}, "s_d.speeds",
                      "increasing times"),
    "push: both forms": ({"disturbances.push.force": [0, 60, 0]}, "disturbances.push.force", "not both"),
    "push: neither form": ({"disturbances.push": {"start": 1.0, "duration": 0.1}}, "disturbances.push",
                           "expected force"),
    "push: missing start": ({"disturbances.push": {"magnitude": 60, "duration": 0.1}}, "disturbances.push.start",
                            "missing (required)"),
    "push list item": ({"disturbances.push": [{"magnitude": 60, "start": 1, "duration": 0.1}, 7]},
                       "disturbances.push.1", "expected a mapping"),
    "negative noise": ({"disturbances.noise.q": -0.01}, "disturbances.noise.q", "expected a number >= 0"),
    "gait file missing": ({"gait": "no_such_gait"}, "gait", "gait file not found"),
    "name with a slash": ({"name": "a/b"}, "name", "plain name"),
    "boolean as number": ({"seed": True}, "seed", "expected a number"),
}


@pytest.mark.parametrize("case", list(SCENARIO_CASES), ids=list(SCENARIO_CASES))
def test_bad_scenario(tmp_path, capsys, case):
    overrides, key, expected = SCENARIO_CASES[case]
    path = write(tmp_path / "bad.yaml", scenario(**overrides))
    assert_config_error(capsys, path, key, expected)


def test_missing_scenario_file(tmp_path, capsys):
    path = tmp_path / "nope.yaml"
    assert_config_error(capsys, path, None, "file not found")


@pytest.mark.parametrize("text,expected", [("name: x\nduration: [1, 2\n", "malformed YAML"),
                                           ("- just\n- a list\n", "expected a mapping at the top level"),
                                           ("name: x\n\tduration: 1\n", "malformed YAML")])
def test_malformed_yaml(tmp_path, capsys, text, expected):
    path = write(tmp_path / "bad.yaml", text)
    assert_config_error(capsys, path, None, expected)


def test_gait_for_another_model(tmp_path, capsys):
    """A gait records the model it was made for; a scenario that changes the robot refuses it."""
    from contourwalk.control.gait import GAIT_DIR

    path = write(tmp_path / "bigfoot.yaml", scenario(**{"model.foot_length": 0.26}))
    rc, _, err = run_cli(capsys, "run", "--config", path, "--out", tmp_path / "o", "--no-video", "--duration", "0.01")
    assert rc == 2 and len(err.strip().splitlines()) == 1
    # names the gait file, its key and what was expected
    assert err.startswith(f"contourwalk: {GAIT_DIR / 'handmade.yaml'}: model_hash: gait was made for model ")


def test_bad_gait_file(tmp_path, capsys):
    """The gait file is validated like the scenario: the message names the gait file."""
    g = gait_file(tmp_path / "g.yaml", order="five")
    path = write(tmp_path / "s.yaml", scenario(gait="g.yaml"))
    rc, _, err = run_cli(capsys, "run", "--config", path, "--out", tmp_path / "o", "--no-video", "--duration", "0.01")
    assert rc == 2 and err.strip() == f"contourwalk: {g}: order: expected a number, got 'five'"
    g = gait_file(tmp_path / "g.yaml", q9=[0.1] * 6)
    rc, _, err = run_cli(capsys, "run", "--config", path, "--out", tmp_path / "o", "--no-video", "--duration", "0.01")
    assert rc == 2 and err.startswith(f"contourwalk: {g}: coefficients.q9: expected all zeros")
    g = gait_file(tmp_path / "g.yaml", pace=3)
    rc, _, err = run_cli(capsys, "run", "--config", path, "--out", tmp_path / "o", "--no-video", "--duration", "0.01")
    assert rc == 2 and err.startswith(f"contourwalk: {g}: pace: unknown key")


def test_malformed_mjcf(tmp_path, capsys, monkeypatch):
    from contourwalk.model import biped as model

    bad = write(tmp_path / "scene.xml", "<mujoco><worldbody><body name='a'></worldbody></mujoco>")
    monkeypatch.setattr(model, "SCENE_XML", bad)
    path = write(tmp_path / "s.yaml", scenario())
    rc, _, err = run_cli(capsys, "run", "--config", path, "--out", tmp_path / "o", "--no-video", "--duration", "0.01")
    assert rc == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert err.startswith(f"contourwalk: {bad}: MJCF does not compile")


def test_bad_command_line(tmp_path, capsys):
    path = write(tmp_path / "s.yaml", scenario())
    rc, _, err = run_cli(capsys, "run", "--config", path, "--duration", "-1", "--no-video")
    assert rc == 2 and err.strip() == "contourwalk: --duration: expected a positive number of seconds, got -1.0"
    rc, _, err = run_cli(capsys, "sweep")
    assert rc == 2 and err.startswith("contourwalk: sweep: ") and "--config" in err and len(err.splitlines()) == 1
    rc, _, err = run_cli(capsys, "fly")
    assert rc == 2 and err.startswith("contourwalk: argument COMMAND: invalid choice: 'fly' (choose from 'run', ")
    assert len(err.splitlines()) == 1


def test_the_installed_command(tmp_path):
    """The same through a real process: status 2, one line on stderr, nothing on stdout."""
    path = write(tmp_path / "s.yaml", scenario(**{"controller.kp": -3}))
    p = subprocess.run([sys.executable, "-m", "contourwalk.app.cli", "run", "--config", str(path), "--no-video"],
                       capture_output=True, text=True, timeout=120, check=False)
    assert p.returncode == 2
    assert p.stdout == ""
    expected = f"contourwalk: {path}: controller.kp: expected positive gains (Kp positive definite), got -3"
    assert p.stderr.splitlines() == [expected]


# ---------------------------------------------------------------------- sweep files
def sweep(base_path, **kw):
    data = {"name": "sw", "base": str(base_path), "duration": 0.2, "sample": "grid",
            "parameters": {"disturbances.push.magnitude": {"values": [0, 50]}}}
    data.update(kw)
    return data


SWEEP_CASES = {
    "unknown key": ({"colour": 1}, "colour", "unknown key"),
    "random without samples": ({"sample": "random"}, "samples", "missing (required for sample: random)"),
    "grid with uniform": ({"parameters": {"controller.kp": {"uniform": [1, 2]}}}, "parameters.controller.kp",
                          "expected values: [...] or linspace"),
    "random with linspace": ({"sample": "random", "samples": 3,
                              "parameters": {"controller.kp": {"linspace": [1, 2, 3]}}},
                             "parameters.controller.kp", "expected one of uniform"),
    "not a scenario key": ({"parameters": {"disturbances.push.magnitud": {"values": [1]}}},
                           "parameters.disturbances.push.magnitud", "not a scenario key"),
    "no parameters": ({"parameters": {}}, "parameters", "at least one parameter"),
    "bad linspace": ({"parameters": {"controller.kp": {"linspace": [1, 2, 2.5]}}},
                     "parameters.controller.kp.linspace", "n a positive integer"),
    "bad plot axis": ({"plot": {"x": "seed"}}, "plot", "expected one of the parameters"),
    "bad success bound": ({"success": {"contour_error": -1}}, "success.contour_error", "positive"),
    "missing base": ({"base": "nowhere.yaml"}, None, "file not found"),
}


@pytest.mark.parametrize("case", list(SWEEP_CASES), ids=list(SWEEP_CASES))
def test_bad_sweep(tmp_path, capsys, case):
    kw, key, expected = SWEEP_CASES[case]
    base = write(tmp_path / "base.yaml", scenario())
    path = write(tmp_path / "sweep.yaml", sweep(base, **kw))
    rc, out, err = run_cli(capsys, "sweep", "--config", path, "--out", tmp_path / "o", "--workers", "1")
    assert rc == 2, (out, err)
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    if case == "missing base":
        assert err.startswith(f"contourwalk: {tmp_path / 'nowhere.yaml'}: file not found")
    else:
        assert err.startswith(f"contourwalk: {path}: {key}: "), err
    assert expected in err, err
    assert not (tmp_path / "o" / "results.csv").exists()


def test_sweep_base_must_be_valid(tmp_path, capsys):
    base = write(tmp_path / "base.yaml", scenario(**{"controller.kd": 0}))
    path = write(tmp_path / "sweep.yaml", sweep(base))
    rc, _, err = run_cli(capsys, "sweep", "--config", path, "--workers", "1")
    assert rc == 2 and err.startswith(f"contourwalk: {base}: controller.kd: A of eq. (13) is not Hurwitz")


def test_sweep_file_round_trips_as_yaml(tmp_path):
    """The shipped sweep file is valid."""
    from contourwalk.app.scenario import SCENARIO_DIR
    from contourwalk.app.sweep import load_sweep

    shipped = sorted(SCENARIO_DIR.glob("sweep_*.yaml"))
    assert shipped  # scenarios/sweep_push.yaml at least
    for p in shipped:
        sw = load_sweep(p)
        assert sw.points and yaml.safe_load(p.read_text())["parameters"]
