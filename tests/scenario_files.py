"""Scenario files for the robustness tests (validation, fuzz, faults, sweeps, compare).

The tests use the shipped hand-made gait (controllers/gaits/handmade.yaml), which walks, so that
they do not depend on the optimized default gait.
"""

from __future__ import annotations

import contextlib
import copy
import signal
from pathlib import Path

import yaml

from contourwalk.control.gait import GAIT_DIR

GAIT = "handmade"

BASE = {
    "name": "robust",
    "description": "robustness tests",
    "duration": 1.0,
    "support": "held",
    "seed": 0,
    "gait": GAIT,
    "model": {"foot_length": 0.22, "foot_width": 0.12, "friction": 0.8},
    "controller": {"type": "contouring", "kp": 841.0, "kd": 58.0, "model_mass_scale": 1.0},
    "s_d": {"type": "paper"},
    "initial": {"phase": 0.1, "errors": {"position": 0.02, "contour": 0.02, "z_h": 0.005}},
    "disturbances": {"push": {"magnitude": 60.0, "direction_deg": 90.0, "start": 0.3, "duration": 0.1},
                     "noise": {"q": 0.0, "qd": 0.0}},
    "video": {"fps": 30, "width": 320, "height": 240},
}


def scenario(**overrides) -> dict:
    """BASE with dotted-path overrides: scenario(**{"controller.kp": 5}); value None deletes."""
    data = copy.deepcopy(BASE)
    for path, value in overrides.items():
        node = data
        parts = path.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        if value is None:
            node.pop(parts[-1], None)
        else:
            node[parts[-1]] = value
    return data


def write(path: Path, data) -> Path:
    path = Path(path)
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False))
    return path


def gait_file(path: Path, **changes) -> Path:
    """A copy of the hand-made gait with top-level or coefficient rows replaced."""
    g = yaml.safe_load((GAIT_DIR / f"{GAIT}.yaml").read_text())
    for k, v in changes.items():
        if k in g["coefficients"]:
            g["coefficients"][k] = v
        else:
            g[k] = v
    return write(path, g)


@contextlib.contextmanager
def sigint_default():
    """Start child processes inside this with SIGINT handled, as a shell's foreground job has it: a suite
    started in the background (``pytest &``) ignores SIGINT, a child inherits an ignored signal (not a
    handler), and Python then installs no KeyboardInterrupt handler, so Ctrl-C tests would see it ignored."""
    old = signal.getsignal(signal.SIGINT)
    if old is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        if old is signal.SIG_IGN:
            signal.signal(signal.SIGINT, old)
