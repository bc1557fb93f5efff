"""Scenario files (YAML): what a run simulates.  Validated on load; every error names the file and key.

Keys (all but ``name`` optional; defaults are the paper scenario's):

    name: paper                 # used for runs/<name>/ and videos/<name>.mp4
    description: ...
    duration: 15.0              # s
    support: held               # held | contact (see contourwalk.support)
    seed: 0
    gait: default               # a gait in controllers/gaits, or a path to a gait file
    gait_model_check: strict    # strict: refuse a gait made for another model; warn: run it anyway
    model: {foot_length: 0.22, foot_width: 0.12, foot_inset: 0.0, foot_mass: 0.3, timestep: 0.0005,
            friction: 0.8, contact_solref: [..], contact_solimp: [..], ...}   # ModelParams
    controller: {type: contouring, kp: 841, kd: 58, control_dt: null, model_mass_scale: 1.0}
    s_d: {type: paper}          # paper | constant | periodic, see contourwalk.trajectory
    initial:
      phase: 0.1                # where in the first step (fraction of theta0 -> theta*) the run starts
      errors: {position: 0.02, contour: 0.02, z_h: 0.005}    # initial output errors (m, rad)
    disturbances:
      push: {force: [0, 60, 0], start: 5.0, duration: 0.1}   # N on the trunk (world axes), s
      # or {magnitude: 60, direction_deg: 90, start: 5.0, duration: 0.1}; or a list of pushes
      noise: {q: 0.0, qd: 0.0, seed: null}   # std of sensor noise on q, q̇; seed: default the scenario's
    video: {fps: 30, width: 640, height: 480}
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import ConfigError
from .model import ModelParams
from .trajectory import Trajectory, trajectory_from_config
from .yamlio import Keys, load_yaml

SCENARIO_DIR = Path(__file__).resolve().parent / "scenarios"
if not SCENARIO_DIR.exists():
    SCENARIO_DIR = Path(__file__).resolve().parents[2] / "scenarios"

ERROR_KEYS = ("position", "contour", "q9", "theta_rh", "theta_ph", "x_h2sw", "y_h2sw", "z_sw", "z_h",
              "swing_nx", "swing_ny")
_MODEL_NUMBERS = ("foot_length", "foot_width", "foot_thickness", "foot_inset", "foot_forward", "foot_mass",
                  "timestep", "friction", "mass_scale", "gravity")
MIN_TIMESTEP = 5e-5  # s: below this a run of seconds takes hours
MAX_PUSH = 1e4  # N: a push beyond this is a typo, not an experiment
_MODEL_LISTS = {"contact_solref": 2, "contact_solimp": None, "weld_solref": 2, "weld_solimp": None}


@dataclass
class Scenario:
    name: str
    source: str | None
    duration: float = 15.0
    support: str = "held"
    seed: int = 0
    gait: str = "default"
    gait_model_check: str = "strict"
    model: ModelParams = field(default_factory=ModelParams)
    controller: dict = field(default_factory=dict)
    s_d: Trajectory | None = None
    phase: float = 0.1
    errors: np.ndarray = field(default_factory=lambda: np.zeros(11))
    pushes: list[dict] = field(default_factory=list)  # each {"force": [Fx, Fy, Fz] N, "start": s, "duration": s}
    noise_q: float = 0.0
    noise_qd: float = 0.0
    noise_seed: int = 0
    video: dict = field(default_factory=lambda: {"fps": 30, "width": 640, "height": 480})
    description: str = ""
    raw: dict = field(default_factory=dict)

    @property
    def base_dir(self) -> Path | None:
        return Path(self.source).parent if self.source else None


def parse_push(pk: Keys) -> dict:
    """A push on the trunk: ``force: [Fx, Fy, Fz]`` (N, world axes) or ``magnitude`` (N) with
    ``direction_deg`` (in the ground plane, from +X_w towards +Y_w: 0 forward, 90 to the left) and
    ``elevation_deg`` (upwards); ``start`` and ``duration`` in s."""
    if pk.has("force") and pk.has("magnitude"):
        pk.fail("force", "expected either force or magnitude (+ direction_deg), not both")
    if pk.has("force"):
        force = pk.numbers("force", 3)
        if max(abs(f) for f in force) > MAX_PUSH:
            pk.fail("force", f"expected components of at most {MAX_PUSH:g} N, got {force}")
    elif pk.has("magnitude"):
        mag = pk.number("magnitude", nonneg=True, hi=MAX_PUSH)
        az = np.radians(pk.number("direction_deg", 0.0, lo=-360.0, hi=360.0))
        el = np.radians(pk.number("elevation_deg", 0.0, lo=-90.0, hi=90.0))
        force = [float(mag * np.cos(el) * np.cos(az)), float(mag * np.cos(el) * np.sin(az)),
                 float(mag * np.sin(el))]
    else:
        pk.fail(None, "expected force: [Fx, Fy, Fz] or magnitude: N with direction_deg")
    push = {"force": force, "start": pk.number("start", nonneg=True),
            "duration": pk.number("duration", nonneg=True, hi=3600.0)}
    pk.done()
    return push


def parse_model(k: Keys, base: ModelParams | None = None) -> ModelParams:
    base = base or ModelParams()
    kw = {}
    for name in _MODEL_NUMBERS:
        if k.has(name):
            offset = name in ("foot_inset", "foot_forward")
            kw[name] = k.number(name, positive=not offset, nonneg=offset,
                                lo=MIN_TIMESTEP if name == "timestep" else None)
    for name, n in _MODEL_LISTS.items():
        if k.has(name):
            kw[name] = tuple(k.numbers(name, n))
    k.done()
    params = base.replace(**kw)
    params.validate(k.source)
    return params


def scenario_from_dict(data: dict, source: str | None = None) -> Scenario:
    k = Keys(data, source)
    name = k.string("name", Path(source).stem if source else "scenario")
    if not name or any(c in name for c in "/\\") or name.startswith("."):
        k.fail("name", f"expected a plain name usable as a folder name, got {name!r}")
    duration = k.number("duration", 15.0, positive=True, hi=3600.0)
    support = k.string("support", "held", choices=("held", "contact"))
    seed = k.number("seed", 0, integer=True, nonneg=True)
    gait = k.string("gait", "default")
    gait_model_check = k.string("gait_model_check", "strict", choices=("strict", "warn"))
    description = k.string("description", "")
    model = parse_model(k.sub("model", {}))
    ck = k.sub("controller", {})
    ctype = ck.string("type", "contouring", choices=("contouring", "baseline"))
    controller = {"type": ctype}
    for g, default in (("kp", 841.0), ("kd", 58.0)):
        v = ck.raw(g, default)
        if isinstance(v, list):
            if len(v) != 11 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
                ck.fail(g, "expected a number or a list of 11 numbers (one per output)")
            arr = np.array(v, float)
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            arr = np.full(11, float(v))
        else:
            ck.fail(g, f"expected a number or a list of 11 numbers, got {v!r}")
        if not np.all(np.isfinite(arr)):
            ck.fail(g, f"expected finite gains, got {v!r}")
        if g == "kp" and np.any(arr <= 0):
            ck.fail(g, f"expected positive gains (Kp positive definite), got {v!r}")
        controller[g] = arr
    # eq. (13): A = [[0, I], [-Kp, -Kd]] must be Hurwitz (with Kp > 0: every Kd entry > 0)
    A = np.block([[np.zeros((11, 11)), np.eye(11)], [-np.diag(controller["kp"]), -np.diag(controller["kd"])]])
    re = np.max(np.linalg.eigvals(A).real)
    if re >= -1e-9 or np.any(controller["kd"] <= 0):
        i = int(np.argmin(controller["kd"]))
        ck.fail("kd", f"A of eq. (13) is not Hurwitz (max Re(eig) = {max(re, 0.0):.3g} >= 0): expected positive gains, "
                      f"got kd = {controller['kd'][i]:g} on output {ERROR_KEYS[i]}")
    controller["control_dt"] = ck.number("control_dt", None, positive=True, allow_none=True)
    controller["model_mass_scale"] = ck.number("model_mass_scale", 1.0, positive=True, hi=10.0)
    ck.done()
    if controller["control_dt"] is not None and controller["control_dt"] < model.timestep * 0.999:
        raise ConfigError(source, "controller.control_dt",
                          f"expected at least the timestep {model.timestep} s, got {controller['control_dt']}")
    s_d = trajectory_from_config(k.raw("s_d", None), source, duration)
    ik = k.sub("initial", {})
    phase = ik.number("phase", 0.1, lo=0.0, hi=0.95)
    ek = ik.sub("errors", {})
    errors = np.zeros(11)
    for i, key in enumerate(ERROR_KEYS):
        if ek.has(key):
            errors[i] = ek.number(key, lo=-0.2, hi=0.2)
    ek.done()
    ik.done()
    dk = k.sub("disturbances", {})
    pushes = []
    if dk.has("push"):
        raw = dk.raw("push")
        items = raw if isinstance(raw, list) else [raw]
        for i, item in enumerate(items):
            prefix = f"disturbances.push.{i}." if isinstance(raw, list) else "disturbances.push."
            pushes.append(parse_push(Keys(item, source, prefix)))
    nk = dk.sub("noise", {})
    noise_q = nk.number("q", 0.0, nonneg=True, hi=1.0)
    noise_qd = nk.number("qd", 0.0, nonneg=True, hi=100.0)
    noise_seed = nk.number("seed", None, integer=True, nonneg=True, allow_none=True)
    nk.done()
    dk.done()
    vk = k.sub("video", {})
    video = {"fps": vk.number("fps", 30, integer=True, lo=1, hi=120),
             "width": vk.number("width", 640, integer=True, lo=64, hi=1920),
             "height": vk.number("height", 480, integer=True, lo=64, hi=1080)}
    vk.done()
    k.done()
    return Scenario(name=name, source=source, duration=duration, support=support, seed=seed, gait=gait,
                    gait_model_check=gait_model_check,
                    model=model, controller=controller, s_d=s_d, phase=phase, errors=errors, pushes=pushes,
                    noise_q=noise_q, noise_qd=noise_qd, noise_seed=seed if noise_seed is None else noise_seed,
                    video=video, description=description, raw=data)


def load_scenario(path: str | Path) -> Scenario:
    return scenario_from_dict(load_yaml(path), str(path))


def default_scenario_path() -> Path:
    return SCENARIO_DIR / "paper.yaml"


def default_compare_path() -> Path:
    return SCENARIO_DIR / "compare.yaml"
