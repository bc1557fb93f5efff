"""The examples/ scripts run as a user runs them (from another directory) and say what they should."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run_example(name, tmp_path):
    p = subprocess.run([sys.executable, str(EXAMPLES / name)], cwd=tmp_path, capture_output=True, text=True,
                       timeout=300, check=False, env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})
    assert p.returncode == 0, p.stderr
    assert list(tmp_path.iterdir()) == []  # the API writes nothing unless asked
    return p.stdout.splitlines()


def test_every_example_is_tested():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == ["gain_study.py", "gym_residual.py", "own_controller.py",
                                                             "own_s_d.py"]


def test_gain_study(tmp_path):
    lines = run_example("gain_study.py", tmp_path)
    assert len(lines) == 3
    for line, pole in zip(lines, (20.0, 29.0, 40.0)):
        rate = float(line.split("fitted decay rate")[1].split()[0])
        assert f"designed pole {-pole:6.1f}" in line and rate == pytest.approx(pole, rel=0.05), line
        assert line.endswith("completed")


def test_own_s_d(tmp_path):
    piecewise, constant = run_example("own_s_d.py", tmp_path)
    assert piecewise.startswith("s_d piecewise") and constant.startswith("s_d  constant")
    assert piecewise.endswith("completed") and constant.endswith("completed")
    # 4 s at 0.4 m/s is 1.6 m; the profile (0.3 -> 0.6 -> 0.4 m/s) walks further
    assert "walked 1.60 m" in constant and float(piecewise.split("walked ")[1].split()[0]) > 1.7


def test_own_controller(tmp_path):
    by_class, by_name, by_hand = run_example("own_controller.py", tmp_path)
    assert by_class.startswith("class:    clipped, completed") and by_name.startswith("by name:  clipped, completed")
    assert by_hand.startswith("by hand:  t = 0.200 s")


def test_gym_residual(tmp_path):
    from conftest import need

    need("gymnasium")  # the gym extra: .ci/setup.sh installs it (skipped without it, but not in CI)
    *_, last = run_example("gym_residual.py", tmp_path)
    assert last.startswith("1000 steps, 10.00 s simulated, ") and "touchdowns" in last
    ret = float(last.split("return ")[1])
    assert -2000.0 < ret < 0.0  # minus the errors and the torque cost: negative, and no fall (it would end early)
