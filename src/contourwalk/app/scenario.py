"""Scenario files (YAML): what a run simulates.  Validated on load; every error names the file and key.

The keys, their types, defaults and limits are declared once in :mod:`contourwalk.config.schema`
(``ScenarioFile``); ``docs/scenario.md`` lists them.  :class:`Scenario` holds the validated file and
what a run builds from it (the contour, s_d).  Shipped scenarios (``scenarios/*.yaml``) can be named: ``paper``, ``compare``...
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path

from contourwalk.config.errors import ConfigError
from contourwalk.config.paths import SCENARIO_DIR, resolve_scenario_path, shipped_scenarios
from contourwalk.config.schema import ERROR_KEYS, MIN_TIMESTEP, ScenarioFile, validate
from contourwalk.config.yamlio import load_yaml
from contourwalk.control.contour import Contour, from_spec
from contourwalk.control.trajectory import Trajectory, trajectory_from_section
from contourwalk.model.biped import ModelParams

__all__ = ["ERROR_KEYS", "MIN_TIMESTEP", "SCENARIO_DIR", "Scenario", "load_scenario", "resolve_scenario_path",
           "scenario_from_dict", "shipped_scenarios"]


@dataclass(frozen=True)
class Scenario:
    """A scenario: its validated file and the objects a run builds from it.

    ``file`` is the :class:`~contourwalk.config.schema.ScenarioFile` itself (every key, with the schema's
    defaults where the file is silent): read the keys there, ``scn.file.duration``,
    ``scn.file.controller.control_dt``.  Beside it only what the keys do not say directly.
    """

    file: ScenarioFile
    source: str | None  # the file it was read from (None: a mapping)
    name: str  # runs/<name>/: the file's ``name``, else the file's stem
    model: ModelParams  # file.model, with the robot a curved contour needs when none is named (mjcf/README.md)
    contour: Contour  # the desired contour Γ_d (contourwalk.control.contour)
    s_d: Trajectory  # s_d(t), checked over the run
    raw: dict = field(default_factory=dict, repr=False)  # the mapping as read, overrides applied

    @property
    def support(self) -> str:
        """``file.support``: held or contact (the README's example builds the plant with it)."""
        return self.file.support

    @property
    def base_dir(self) -> Path | None:
        return Path(self.source).parent if self.source else None

    def replace(self, **overrides) -> Scenario:
        """This scenario with ``overrides`` (as in :func:`scenario_from_dict`), validated again."""
        return scenario_from_dict(copy.deepcopy(self.raw), self.source, **overrides)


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
    model = f.model
    spec = f.contour.model_dump()
    if "robot" not in model.model_fields_set:  # none named: a curved contour needs the hip-yaw biped (mjcf/README.md)
        model = model.replace(robot="paper" if spec["type"] == "line" else "yaw")
    try:
        contour = from_spec(spec)
    except ValueError as exc:  # fillets that overlap, a path that turns back
        raise ConfigError(source, "contour.fillet" if spec["type"] == "waypoints" else "contour", str(exc)) from None
    return Scenario(file=f, source=source, name=f.name or (Path(source).stem if source else "scenario"), model=model,
                    contour=contour, s_d=trajectory_from_section(f.s_d, f.duration, source), raw=data)


def load_scenario(path: str | Path, **overrides) -> Scenario:
    """A scenario file (or a shipped scenario's name), validated; ``overrides`` as in scenario_from_dict."""
    p = resolve_scenario_path(path)
    return scenario_from_dict(load_yaml(p), str(p), **overrides)


def default_scenario_path() -> Path:
    return SCENARIO_DIR / "paper.yaml"


def default_compare_path() -> Path:
    return SCENARIO_DIR / "compare.yaml"
