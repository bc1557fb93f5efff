"""Scenario files (YAML): what a run simulates.  Validated on load; every error names the file and key.

The keys, their types, defaults and limits are declared once in :mod:`contourwalk.config.schema`
(``ScenarioFile``); ``docs/scenario.md`` lists them.  :class:`Scenario` is a validated file in the
form the runner uses.  Shipped scenarios (``scenarios/*.yaml``) can be named: ``paper``, ``compare``...
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from contourwalk.config.errors import ConfigError
from contourwalk.config.paths import SCENARIO_DIR, resolve_scenario_path, shipped_scenarios
from contourwalk.config.scenario_schema import SteppingSection
from contourwalk.config.schema import ERROR_KEYS, MIN_TIMESTEP, ScenarioFile, WrenchConstraintSection, validate
from contourwalk.config.yamlio import load_yaml
from contourwalk.control.contour import Contour, from_spec, line
from contourwalk.control.trajectory import Trajectory, trajectory_from_section
from contourwalk.model.biped import ModelParams

__all__ = ["ERROR_KEYS", "MIN_TIMESTEP", "SCENARIO_DIR", "Scenario", "load_scenario", "resolve_scenario_path",
           "scenario_from_dict", "shipped_scenarios"]


@dataclass
class Scenario:
    """A validated scenario (defaults: :class:`contourwalk.config.schema.ScenarioFile`)."""

    name: str
    source: str | None
    duration: float
    support: str
    seed: int
    gait: str
    gait_model_check: str
    model: ModelParams
    controller: dict  # type, kp, kd (11-vectors), control_dt, model_mass_scale
    s_d: Trajectory
    phase: float
    standing: dict | None  # initial.standing: lift_off, window, pole (s, s, 1/s), or None
    errors: np.ndarray  # (11,) y(0)
    pushes: list[dict]  # each {"force": [Fx, Fy, Fz] N, "start": s, "duration": s}
    noise_q: float
    noise_qd: float
    noise_seed: int
    video: dict  # fps, width, height, camera
    description: str = ""
    contour: Contour = field(default_factory=line)  # the desired contour Γ_d (contourwalk.control.contour)
    raw: dict = field(default_factory=dict)
    file: ScenarioFile | None = None  # the validated file

    @property
    def base_dir(self) -> Path | None:
        return Path(self.source).parent if self.source else None


def set_path(data: dict, path: str, value, source: str | None = None, key: str | None = None) -> None:
    """Set ``data[a][b][c] = value`` for ``path = "a.b.c"`` (an integer part indexes a list);
    missing mappings on the way are created."""
    parts = path.split(".")
    node = data
    where = key or path
    for i, p in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not p.isdigit() or int(p) >= len(node):
                raise ConfigError(source, where, f"{'.'.join(parts[:i]) or 'the scenario'} is a list of "
                                                 f"{len(node)}: expected an index below {len(node)}, got {p!r}")
            p = int(p)
        elif not isinstance(node, dict):
            raise ConfigError(source, where, f"{'.'.join(parts[:i])} is {node!r}, not a mapping")
        if last:
            node[p] = value
        else:
            if isinstance(node, dict) and node.get(p) is None:
                node[p] = {}
            node = node[p]


def scenario_from_dict(data: dict, source: str | None = None, **overrides) -> Scenario:
    """A Scenario from a mapping (as read from a file); ``overrides`` by dotted key path with ``__`` or
    ``.``: ``scenario_from_dict(d, duration=2, controller__kp=400)``."""
    if overrides:
        data = copy.deepcopy(data)
        for k, v in overrides.items():
            set_path(data, k.replace("__", "."), v, source)
    f: ScenarioFile = validate(ScenarioFile, data, source)
    name = f.name or (Path(source).stem if source else "scenario")
    model = f.model
    spec = f.contour.model_dump()
    if "robot" not in model.model_fields_set:  # none named: a curved contour needs the hip-yaw biped (mjcf/README.md)
        model = model.replace(robot="paper" if spec["type"] == "line" else "yaw")
    try:
        contour = from_spec(spec)
    except ValueError as exc:  # fillets that overlap, a path that turns back
        raise ConfigError(source, "contour.fillet" if spec["type"] == "waypoints" else "contour", str(exc)) from None
    kp, kd = f.controller.gains()
    controller = {"type": f.controller.type, "kp": kp, "kd": kd, "control_dt": f.controller.control_dt,
                  "model_mass_scale": f.controller.model_mass_scale}
    wc = f.controller.wrench_constraint
    if wc is None:
        wc = f.support == "contact"  # the contact QP: on by default with contacts alone only
    if wc is True:
        wc = WrenchConstraintSection()
    controller["wrench_constraint"] = wc.model_dump() if wc else None
    st = f.controller.stepping
    controller["stepping"] = (SteppingSection() if st is True else st).model_dump() if st else None
    s_d = trajectory_from_section(f.s_d, f.duration, source)
    errors = np.array([getattr(f.initial.errors, k) for k in ERROR_KEYS], float)
    pushes = [{"force": p.vector(), "start": p.start, "duration": p.duration} for p in f.disturbances.push]
    noise = f.disturbances.noise
    return Scenario(name=name, source=source, duration=f.duration, support=f.support, seed=f.seed, gait=f.gait,
                    gait_model_check=f.gait_model_check, model=model, controller=controller, s_d=s_d,
                    phase=f.initial.phase, standing=f.initial.standing.model_dump() if f.initial.standing else None,
                    errors=errors, pushes=pushes, noise_q=noise.q, noise_qd=noise.qd,
                    noise_seed=f.seed if noise.seed is None else noise.seed, video=f.video.model_dump(),
                    description=f.description, raw=data, file=f, contour=contour)


def load_scenario(path: str | Path, **overrides) -> Scenario:
    """A scenario file (or a shipped scenario's name), validated; ``overrides`` as in scenario_from_dict."""
    p = resolve_scenario_path(path)
    return scenario_from_dict(load_yaml(p), str(p), **overrides)


def default_scenario_path() -> Path:
    return SCENARIO_DIR / "paper.yaml"


def default_compare_path() -> Path:
    return SCENARIO_DIR / "compare.yaml"
