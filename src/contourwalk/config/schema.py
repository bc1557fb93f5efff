"""The user files' schemas: scenario, sweep, gait-optimizer and gait files, declared once.

Each file is a tree of :class:`Section` models (pydantic v2, ``extra="forbid"``, strict types).
Validation, the defaults and the key reference ``docs/scenario.md`` (``python -m contourwalk.config.schema``)
all come from these classes.  :func:`validate` turns pydantic's errors into the one-line
:class:`~contourwalk.config.errors.ConfigError` ``file: key: what was expected``.

A new key is one field in the section that holds it, e.g. in :class:`ControllerSection`::

    my_gain: float = Field(1.0, gt=0, description="what it does (unit)")

The ``model`` section is made from :class:`contourwalk.model.biped.ModelParams`: a field added there
appears here (typed, with its default and its comment as description) without an edit.
"""

from __future__ import annotations

import dataclasses
import inspect
import itertools
import re
import typing
from typing import Annotated, Any, Literal

import annotated_types as at
import numpy as np
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    create_model,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from contourwalk.config.errors import ConfigError
from contourwalk.control.outputs import OUTPUT_NAMES
from contourwalk.model.biped import PAPER, ModelParams

# the 11 outputs y (eq. 11 + the swing foot's tilt) as scenario keys: the first two by their meaning
ERROR_KEYS = ("position", "contour") + OUTPUT_NAMES[2:]
MIN_TIMESTEP = 5e-5  # s: below this a run of seconds takes hours
MAX_DURATION = 3600.0  # s
MAX_PUSH = 1e4  # N: a push beyond this is a typo, not an experiment
CONTROLLER_TYPES = ("contouring", "baseline")


def fail(message: str, key: str | None = None):
    """Raise a validation error with our own message; ``key`` (dotted) is appended to the location."""
    raise PydanticCustomError("contourwalk", "{message}", {"message": message, "key": key})


class Section(BaseModel):
    """A mapping of a user file: unknown keys are refused, listing the keys this section has."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=False)

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data):
        if isinstance(data, dict):
            known = list(cls.model_fields)
            for k in data:
                if k not in known:
                    raise PydanticCustomError("unknown_key", "unknown key (expected one of: {expected})",
                                              {"key": str(k), "expected": ", ".join(known)})
        return data


def _plain_name(v):
    if v is not None and (not v or any(c in v for c in "/\\") or v.startswith(".")):
        fail(f"expected a plain name usable as a folder name, got {v!r}")
    return v


PlainName = Annotated[str | None, AfterValidator(_plain_name)]  # a folder name (runs/<name>/)


# ---------------------------------------------------------------------- the model section
def _param_comments() -> dict[str, str]:
    """The comment after each field of ModelParams (its description here)."""
    try:
        src = inspect.getsource(ModelParams)
    except (OSError, TypeError):
        return {}
    return {m.group(1): m.group(2).strip() for m in re.finditer(r"^\s+(\w+): [^=\n]+=[^#\n]*#\s*(.*)$", src, re.MULTILINE)}


# constraints of ModelParams fields beyond "a finite number"; ModelParams.validate checks the rest
_MODEL_LIMITS = {
    "foot_inset": {"ge": 0.0},
    "foot_forward": {"ge": 0.0, "le": 0.05},
    "timestep": {"ge": MIN_TIMESTEP},
}
_MODEL_UNITS = {"foot_length": "m", "foot_width": "m", "foot_thickness": "m", "foot_inset": "m",
                "foot_forward": "m", "foot_mass": "kg", "timestep": "s", "gravity": "m/s²"}


def _model_section() -> type[Section]:
    hints = typing.get_type_hints(ModelParams)
    defaults = ModelParams()
    comments = _param_comments()
    fields: dict[str, Any] = {}
    for f in dataclasses.fields(ModelParams):
        hint = hints[f.name]
        default = getattr(defaults, f.name)
        desc = comments.get(f.name, "")
        unit = _MODEL_UNITS.get(f.name)
        if unit:
            desc = f"{desc} ({unit})" if desc else unit
        if typing.get_origin(hint) is tuple:
            args = typing.get_args(hint)
            n = None if Ellipsis in args else len(args)
            lo, hi = (n, n) if n else (3, 5)
            ann = Annotated[list[float], Field(min_length=lo, max_length=hi)]
            fields[f.name] = (ann, Field(list(default), description=desc))
        elif hint in (float, int):
            lim = _MODEL_LIMITS.get(f.name, {"gt": 0.0})
            fields[f.name] = (float, Field(float(default), description=desc, **lim))
        else:
            fields[f.name] = (hint, Field(default, description=desc))
    return create_model("ModelSection", __base__=Section, __doc__="ModelParams: the plant (contourwalk.model.biped).",
                        **fields)


ModelSection = _model_section()


# ---------------------------------------------------------------------- controller
def _gains(v, name: str, positive: bool):
    if isinstance(v, list):
        if len(v) != 11 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            fail("expected a number or a list of 11 numbers (one per output)")
        arr = np.array(v, float)
    elif isinstance(v, (int, float)) and not isinstance(v, bool):
        arr = np.full(11, float(v))
    else:
        fail(f"expected a number or a list of 11 numbers, got {v!r}")
    if not np.all(np.isfinite(arr)):
        fail(f"expected finite gains, got {v!r}")
    if positive and np.any(arr <= 0):
        fail(f"expected positive gains (Kp positive definite), got {v!r}")
    return [float(x) for x in arr] if isinstance(v, list) else float(v)


class WrenchConstraintSection(Section):
    """Bounds on the stance foot's ground wrench that the contact QP keeps (docs/ground.md)."""

    cop_margin: float = Field(0.01, ge=0, le=0.05, description="m: the CoP stays this far inside the sole")
    mu_margin: float = Field(0.2, ge=0, description="friction ratio <= mu - mu_margin (8-face pyramid)")
    normal_min: float = Field(0.2, ge=0, le=1.0, description="the smallest normal force, fraction of the weight")
    torsion: float = Field(0.05, ge=0, description="m: |T_z| <= torsion F_z")


class ControllerSection(Section):
    """The controller: the paper's contouring controller, the baseline, or your own class."""

    type: str = Field("contouring", description="contouring | baseline | module:Class (a class implementing "
                                                "contourwalk.controllers.base.Controller, see the README)")
    kp: float | list[float] = Field(841.0, description="Kp of eq. (13) (1/s²): one number, or 11, one per output "
                                                      "in the order of the outputs y (README)")
    kd: float | list[float] = Field(58.0, description="Kd of eq. (13) (1/s): one number or 11; "
                                                     "A = [[0, I], [-Kp, -Kd]] must be Hurwitz")
    control_dt: float | None = Field(None, gt=0, description="control period (s; zero-order hold); "
                                                             "null: every physics step")
    model_mass_scale: float = Field(1.0, gt=0, le=10.0, description="the controller's link masses / the plant's "
                                                                    "(model mismatch)")
    wrench_constraint: bool | WrenchConstraintSection | None = Field(
        None, description="the contact-respecting QP (contourwalk.control.contact_qp): true, false or its settings; "
                          "default: on with support: contact, off with support: held (the paper's law)")

    @field_validator("type", mode="after")
    @classmethod
    def _type(cls, v):
        if v not in CONTROLLER_TYPES and not re.fullmatch(r"[A-Za-z_][\w.]*:[A-Za-z_]\w*", v):
            fail(f"expected one of {', '.join(CONTROLLER_TYPES)} or module:Class, got {v!r}")
        return v

    @field_validator("kp", mode="before")
    @classmethod
    def _kp(cls, v):
        return _gains(v, "kp", positive=True)

    @field_validator("kd", mode="before")
    @classmethod
    def _kd(cls, v):
        return _gains(v, "kd", positive=False)

    def gains(self) -> tuple[np.ndarray, np.ndarray]:
        """(Kp, Kd) as 11-vectors."""
        return (np.broadcast_to(np.asarray(self.kp, float), (11,)).copy(),
                np.broadcast_to(np.asarray(self.kd, float), (11,)).copy())

    @model_validator(mode="after")
    def _hurwitz(self):
        kp, kd = self.gains()
        # eq. (13): A = [[0, I], [-Kp, -Kd]] must be Hurwitz (with Kp > 0: every Kd entry > 0)
        from contourwalk.analysis.metrics import hurwitz_margin

        re_max = hurwitz_margin(kp, kd)
        if re_max >= -1e-9 or np.any(kd <= 0):
            i = int(np.argmin(kd))
            fail(f"A of eq. (13) is not Hurwitz (max Re(eig) = {max(re_max, 0.0):.3g} >= 0): expected positive "
                 f"gains, got kd = {kd[i]:g} on output {ERROR_KEYS[i]}", "kd")
        return self


# ---------------------------------------------------------------------- s_d(t)
class PaperSd(Section):
    """s_d(t) = A e^(-b (t + c)) + v t + d (Sec. VI.B)."""

    type: Literal["paper"] = "paper"
    A: float = Field(2.3, description="m")
    b: float = Field(0.3, ge=0, description="1/s")
    c: float = Field(0.5, description="s")
    v: float = Field(0.6, description="final speed (m/s)")
    d: float = Field(-2.2, description="m")


class ConstantSd(Section):
    """s_d(t) = s0 + v t."""

    type: Literal["constant"] = "constant"
    v: float = Field(0.4, description="m/s")
    s0: float = Field(0.0, description="m")


class PeriodicSd(Section):
    """ṡ_d(t) = v + amplitude sin(2π t / period), s_d(0) = s0."""

    type: Literal["periodic"] = "periodic"
    v: float = Field(0.4, description="mean speed (m/s)")
    amplitude: float = Field(0.1, description="m/s")
    period: float = Field(4.0, gt=0, description="s")
    s0: float = Field(0.0, description="m")


class PiecewiseSd(Section):
    """ṡ_d = v_i from t_i on, each change a linear ramp of ``blend`` s; s_d(0) = s0."""

    type: Literal["piecewise"] = "piecewise"
    speeds: list[Annotated[list[float], Field(min_length=2, max_length=2)]] = Field(
        ..., min_length=1, description="[[t_0, v_0], [t_1, v_1], ...] (s, m/s); t_0 = 0, increasing")
    blend: float = Field(0.5, ge=0, description="ramp length (s); at most the shortest segment")
    s0: float = Field(0.0, description="m")

    @field_validator("speeds", mode="before")
    @classmethod
    def _table(cls, v):
        ok = isinstance(v, list) and v and all(isinstance(p, list) and len(p) == 2 and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and np.isfinite(x) for x in p) for p in v)
        if not ok:
            fail(f"expected a list of [t, v] pairs (s, m/s), got {v!r}")
        ts = [p[0] for p in v]
        if ts[0] != 0:
            fail(f"expected the first pair to start at t = 0, got {ts[0]!r}")
        if any(b <= a for a, b in itertools.pairwise(ts)):
            fail(f"expected increasing times, got {ts}")
        return [[float(x) for x in p] for p in v]

    @model_validator(mode="after")
    def _blend(self):
        gaps = [b[0] - a[0] for a, b in itertools.pairwise(self.speeds)]
        if gaps and self.blend > min(gaps):
            fail(f"expected at most the shortest segment ({min(gaps):g} s), got {self.blend:g}", "blend")
        return self


SD_FORMS = {"paper": PaperSd, "constant": ConstantSd, "periodic": PeriodicSd, "piecewise": PiecewiseSd}


def _sd_tag(v):
    if isinstance(v, dict):
        t = v.get("type", "paper")
        return t if isinstance(t, str) else repr(t)
    return getattr(v, "type", None)


SdSection = Annotated[Annotated[PaperSd, Tag("paper")] | Annotated[ConstantSd, Tag("constant")]
                      | Annotated[PeriodicSd, Tag("periodic")] | Annotated[PiecewiseSd, Tag("piecewise")],
                      Discriminator(_sd_tag)]


# ---------------------------------------------------------------------- initial state
OUTPUT_UNITS = ("m", "m", "rad", "rad", "rad", "m", "m", "m", "m", "-", "-")  # of the 11 outputs y
ErrorsSection = create_model(
    "ErrorsSection", __base__=Section, __doc__="y(0): the outputs' initial errors (m, rad, -); ẏ(0) = 0.",
    **{k: (float, Field(0.0, ge=-0.2, le=0.2, description=f"output {i}, {OUTPUT_NAMES[i]} ({OUTPUT_UNITS[i]})"))
       for i, k in enumerate(ERROR_KEYS)})


class InitialSection(Section):
    """Where and how the run starts: left stance, on the walking pattern up to ``errors``."""

    phase: float = Field(0.1, ge=0.0, le=0.95, description="where in the first step the run starts "
                                                           "(fraction of theta0 -> theta*)")
    errors: ErrorsSection = Field(default_factory=ErrorsSection)


# ---------------------------------------------------------------------- disturbances
class PushSection(Section):
    """A push on the trunk: ``force`` or ``magnitude`` with ``direction_deg``."""

    force: Annotated[list[float], Field(min_length=3, max_length=3)] | None = Field(
        None, description="[Fx, Fy, Fz] (N, world axes); or give magnitude")
    magnitude: float | None = Field(None, ge=0, le=MAX_PUSH, description="N; with direction_deg, elevation_deg")
    direction_deg: float = Field(0.0, ge=-360.0, le=360.0, description="deg: in the ground plane from +X_w towards "
                                                                       "+Y_w (0 forward, 90 to the left)")
    elevation_deg: float = Field(0.0, ge=-90.0, le=90.0, description="deg: upwards")
    start: float = Field(..., ge=0, description="s")
    duration: float = Field(..., ge=0, le=MAX_DURATION, description="s")

    @model_validator(mode="after")
    def _form(self):
        if self.force is not None and self.magnitude is not None:
            fail("expected either force or magnitude (+ direction_deg), not both", "force")
        if self.force is None and self.magnitude is None:
            fail("expected force: [Fx, Fy, Fz] or magnitude: N with direction_deg")
        if self.force is not None and max(abs(f) for f in self.force) > MAX_PUSH:
            fail(f"expected components of at most {MAX_PUSH:g} N, got {self.force}", "force")
        return self

    def vector(self) -> list[float]:
        """The force (N, world axes)."""
        if self.force is not None:
            return list(self.force)
        az, el = np.radians(self.direction_deg), np.radians(self.elevation_deg)
        m = self.magnitude
        return [float(m * np.cos(el) * np.cos(az)), float(m * np.cos(el) * np.sin(az)), float(m * np.sin(el))]


def _as_list(v):
    return [v] if isinstance(v, dict) else v


class NoiseSection(Section):
    """Sensor noise on what the controller sees."""

    q: float = Field(0.0, ge=0, le=1.0, description="std on q (rad, m)")
    qd: float = Field(0.0, ge=0, le=100.0, description="std on q̇ (rad/s, m/s)")
    seed: int | None = Field(None, ge=0, description="null: the scenario's seed")


class DisturbancesSection(Section):
    """Pushes and noise."""

    push: Annotated[list[PushSection], Field(json_schema_extra={"doc_type": "mapping or list of mappings"})] = Field(
        default_factory=list, description="one push or a list of pushes")
    noise: NoiseSection = Field(default_factory=NoiseSection)

    @field_validator("push", mode="before")
    @classmethod
    def _one_or_many(cls, v):
        return _as_list(v)


class VideoSection(Section):
    """The video of a run."""

    fps: int = Field(30, ge=1, le=120)
    width: int = Field(640, ge=64, le=1920, description="pixels, even")
    height: int = Field(480, ge=64, le=1080, description="pixels, even")
    camera: Literal["follow", "side"] = Field("follow", description="follow: three-quarter view from the robot's "
                                                                    "right; side: from the side, the legs apart")

    @model_validator(mode="after")
    def _even(self):
        for k in ("width", "height"):
            if getattr(self, k) % 2:
                fail(f"expected an even number (H.264), got {getattr(self, k)}", k)
        return self


class ScenarioFile(Section):
    """A scenario: what ``contourwalk run`` simulates.  Every key is optional."""

    name: PlainName = Field(None, description="runs/<name>/, videos/<name>.mp4 (default: the file's name)")
    description: str = ""
    duration: float = Field(15.0, gt=0, le=MAX_DURATION, description="simulated time (s)")
    support: Literal["held", "contact"] = Field("held", description="held: the stance foot welded at touchdown; "
                                                                    "contact: contacts alone")
    seed: int = Field(0, ge=0, description="seed of the noise (-)")
    gait: str = Field("default", description="a gait in controllers/gaits by name, or a gait file "
                                             "(relative to the scenario)")
    gait_model_check: Literal["strict", "warn"] = Field("strict", description="strict: refuse a gait made for "
                                                                              "another model; warn: run it anyway")
    model: ModelSection = Field(default_factory=ModelSection)
    controller: ControllerSection = Field(default_factory=ControllerSection)
    s_d: SdSection = Field(default_factory=PaperSd, description="the desired position along the contour s_d(t)")
    initial: InitialSection = Field(default_factory=InitialSection)
    disturbances: DisturbancesSection = Field(default_factory=DisturbancesSection)
    video: VideoSection = Field(default_factory=VideoSection)

    @model_validator(mode="after")
    def _control_dt(self):
        dt = self.controller.control_dt
        if dt is not None and dt < self.model.timestep * 0.999:
            fail(f"expected at least the timestep {self.model.timestep} s, got {dt}", "controller.control_dt")
        return self


# ---------------------------------------------------------------------- sweep files
class SuccessSection(Section):
    """A run succeeds when it completes and, over its last ``window`` s, stays within both bounds."""

    contour_error: float = Field(0.02, gt=0, description="max |y_h| (m)")
    position_error: float = Field(0.05, gt=0, description="max |x_h - s_d| (m)")
    window: float = Field(1.0, gt=0, description="s")


class PlotSection(Section):
    """The axes of success.png (default: the first two parameters)."""

    x: str | None = None
    y: str | None = None


class ParameterSpec(Section):
    """How one parameter varies: one of values, linspace (grid) or values, uniform, integers (random)."""

    values: list[Any] | None = Field(None, min_length=1, description="grid or random (a random choice)")
    linspace: Annotated[list[float], Field(min_length=3, max_length=3)] | None = Field(
        None, description="grid: [lo, hi, n]")
    uniform: Annotated[list[float], Field(min_length=2, max_length=2)] | None = Field(
        None, description="random: [lo, hi]")
    integers: Annotated[list[float], Field(min_length=2, max_length=2)] | None = Field(
        None, description="random: lo <= k < hi")


class SweepFile(Section):
    """A sweep: many runs of a base scenario over a grid or a seeded random sample of its keys."""

    name: PlainName = Field(None, description="runs/sweeps/<name>/ (default: the file's name)")
    base: str = Field(..., description="the base scenario: a shipped scenario's name or a file "
                                       "(relative to the sweep file)")
    duration: float | None = Field(None, gt=0, le=MAX_DURATION, description="overrides the scenario's (s)")
    set: dict[str, Any] = Field(default_factory=dict, description="fixed changes to the base, by dotted key path")
    sample: Literal["grid", "random"] = Field("grid", description="grid: every combination; random: `samples` draws")
    samples: int | None = Field(None, ge=1, le=1_000_000, description="random only")
    seed: int = Field(0, ge=0, description="random only")
    parameters: dict[str, ParameterSpec] = Field(..., description="dotted key path into the scenario -> how it "
                                                                  "varies")
    success: SuccessSection = Field(default_factory=SuccessSection)
    plot: PlotSection = Field(default_factory=PlotSection)

    @model_validator(mode="after")
    def _consistent(self):
        if self.sample == "random" and self.samples is None:
            fail("missing (required for sample: random)", "samples")
        if self.sample == "grid" and self.samples is not None:
            fail("only for sample: random (a grid runs every combination)", "samples")
        if not self.parameters:
            fail("expected at least one parameter (a dotted key path into the scenario)", "parameters")
        for path, spec in self.parameters.items():
            if not path or any(not part for part in path.split(".")):
                fail("expected a dotted key path such as disturbances.push.magnitude", f"parameters.{path}")
            given = [k for k in ("values", "linspace", "uniform", "integers") if getattr(spec, k) is not None]
            allowed = ("values", "linspace") if self.sample == "grid" else ("values", "uniform", "integers")
            if len(given) != 1 or given[0] not in allowed:
                fail("expected values: [...] or linspace: [lo, hi, n] for a grid" if self.sample == "grid" else
                     "expected one of uniform: [lo, hi], integers: [lo, hi], values: [...] for a random sample",
                     f"parameters.{path}")
            if spec.linspace is not None:
                n = spec.linspace[2]
                if n < 1 or int(n) != n:
                    fail(f"expected [lo, hi, n] with n a positive integer, got n = {n:g}",
                         f"parameters.{path}.linspace")
            for kind in ("uniform", "integers"):
                r = getattr(spec, kind)
                if r is not None:
                    lo, hi = r
                    if hi < lo or (kind == "integers" and (hi <= lo or int(lo) != lo or int(hi) != hi)):
                        fail(f"expected lo < hi{' (integers)' if kind == 'integers' else ''}, got [{lo:g}, {hi:g}]",
                             f"parameters.{path}.{kind}")
        for a in (self.plot.x, self.plot.y):
            if a is not None and a not in self.parameters:
                fail(f"expected one of the parameters ({', '.join(self.parameters)}), got {a!r}", "plot")
        return self


# ---------------------------------------------------------------------- gait optimizer settings
def _ordered(v):
    if v[0] > v[1]:
        fail(f"expected [low, high] with low <= high, got {v}")
    return v


Pair = Annotated[list[float], Field(min_length=2, max_length=2), AfterValidator(_ordered)]  # [low, high]


class BoundsSection(Section):
    """[low, high] of the decision variables."""

    theta_end: Pair = Field([0.08, 0.25], description="theta* (m)")
    theta0: Pair = Field([-0.25, -0.08], description="theta_0 = -x_h2sw(theta*) (m)")
    z_h: Pair = Field([0.60, 0.78], description="hip height at touchdown (m)")
    touchdown_slope: Pair = Field([-0.5, -0.05], description="dz_sw/dtheta(theta*) (m/m); the upper bound "
                                                             "negative (eq. 3)")
    hip_slope: Pair = Field([-1.0, 1.0], description="dz_h/dtheta(theta*) (m/m)")
    step_length: Pair = Field([0.25, 0.40], description="theta* - theta_0 (m); a constraint")

    @field_validator("touchdown_slope", mode="after")
    @classmethod
    def _down(cls, v):
        if v[1] >= 0:
            fail("the upper bound must be negative (touchdown with a downward velocity, eq. 3)")
        return v


class ConstraintsSection(Section):
    """Constraints of the gait optimizer (and the margins gait check holds a gait to)."""

    clearance: float = Field(0.04, gt=0, description="m: z_sw >= clearance (4 s (1 - s))^2 over the step")
    knee_min: float = Field(0.2, gt=0, description="rad: knee flexion at least this")
    joint_margin: float = Field(0.05, ge=0, description="rad: from the MJCF joint ranges")
    normal_force_min: float = Field(0.2, ge=0, description="fraction of the robot's weight")
    mu_margin: float = Field(0.2, ge=0, description="friction ratio <= mu - mu_margin")
    cop_min: float = Field(0.0, description="m: CoP margin inside the sole (support: contact only)")
    bounded_max: float = Field(5e-3, gt=0, description="rad/m: |A3[theta_rh]| per unit pre-impact thetadot")
    equality_tol: float = Field(1e-8, gt=0, description="A1, A2, the exact A3 rows, eq. (16), z_sw(theta*)")
    condition_max: float = Field(1e6, gt=0, description="cond([J_st; J_y]) along the step")


class SmoothnessSection(Section):
    """1/m²: weights of sum_r w_r int_0^1 (d²phi_r/ds²)² ds added to the cost."""

    x_h2sw: float = Field(0.0, ge=0)
    y_h2sw: float = Field(10.0, ge=0)
    z_sw: float = Field(0.0, ge=0)
    z_h: float = Field(10.0, ge=0)


class GuessSection(Section):
    """The optimizer's initial guess."""

    theta_end: float = Field(0.15, description="m")
    theta0: float = Field(-0.15, description="m")
    z_h: float = Field(0.74, description="m")
    clearance: float = Field(0.06, description="m")
    touchdown_slope: float = Field(-0.1, description="m/m")


class SolverSection(Section):
    """scipy.optimize.minimize(method="SLSQP")."""

    maxiter: int = Field(100, ge=1)
    ftol: float = Field(1e-7, gt=0)
    fd_step: float = Field(1e-7, gt=0, description="forward-difference step of the gradients")


class OptimizerFile(Section):
    """Settings of ``contourwalk gait optimize`` (controllers/gaits/optimize.yaml)."""

    name: str = "default"
    order: int = Field(6, ge=4, le=12, description="Bezier order M (eq. 9)")
    y_std: float = Field(-PAPER["w"] / 2, ge=-0.4, le=0.0, description="phi_5(theta*) (m)")
    grid: int = Field(13, ge=5, le=200, description="phase samples per step for torques, wrench and limits")
    nominal_speed: float = Field(0.6, gt=0, description="m/s: the speed of the cost")
    speeds: Pair = Field([0.0, 0.7], description="m/s: the s_d' range the contact constraints hold over")
    accelerations: Pair = Field([0.0, 0.18], description="m/s²: the s_d'' range")
    support: Literal["held", "contact"] = Field("held", description="contact: the CoP inside the sole is a "
                                                                    "constraint")
    sway: bool = Field(False, description="optimize a lateral sway sigma(theta) of the hip (the contour output "
                                          "becomes y_h - sigma; docs/ground.md)")
    y_land: float = Field(-PAPER["w"] / 2, ge=-0.4, le=0.0, description="with a sway: the landing foot's lateral "
                                                                        "position from the line (m)")
    sway_max: float = Field(0.08, gt=0, description="m: bound of |sigma|'s coefficients")
    sway_end: Pair = Field([-0.08, 0.08], description="m: bounds of sigma(theta*)")
    sway_smoothness: float = Field(10.0, ge=0, description="1/m²: weight of ∫(d²sigma/ds²)² ds in the cost")
    feet_gap_min: float = Field(-1.0, description="m: lateral gap between the soles' edges while the swing foot "
                                                  "passes (a constraint above -1)")
    lift_tol: float = Field(0.0, ge=0, description="m/s per m/s: how fast an old-stance sole corner may move down "
                                                   "at the impact")
    family: list[Annotated[float, Field(gt=0)]] = Field(
        default_factory=list, description="m/s: make a gait family instead of one gait: one member per speed, "
                                          "each from the last (the first from nominal_speed's result), with the "
                                          "step length step_time x speed (at least step_min) and the bounds "
                                          "scaled with it (docs/ground.md)")
    step_time: float = Field(0.3, gt=0, description="s: a family member's step length / its speed")
    step_min: float = Field(0.02, gt=0, description="m: the shortest step of a family member")
    continuation: list[Annotated[float, Field(gt=0)]] = Field(
        default_factory=list, description="m/s: nominal speeds to optimize at first, each from the last result, "
                                          "before the final nominal_speed (a continuation from the initial guess)")
    bounds: BoundsSection = Field(default_factory=BoundsSection)
    constraints: ConstraintsSection = Field(default_factory=ConstraintsSection)
    smoothness: SmoothnessSection = Field(default_factory=SmoothnessSection)
    initial: GuessSection = Field(default_factory=GuessSection)
    solver: SolverSection = Field(default_factory=SolverSection)
    model: ModelSection | None = Field(None, description="ModelParams overrides (the scenario's `model` keys)")

    @field_validator("speeds", mode="after")
    @classmethod
    def _nonneg(cls, v):
        if v[0] < 0:
            fail(f"expected numbers >= 0, got {v}")
        return v

    @model_validator(mode="after")
    def _guess_in_bounds(self):
        for name in ("theta_end", "theta0", "z_h", "touchdown_slope"):
            lo, hi = getattr(self.bounds, name)
            v = getattr(self.initial, name)
            if not lo <= v <= hi:
                fail(f"{v} is outside bounds.{name} = [{lo}, {hi}]", f"initial.{name}")
        return self


# ---------------------------------------------------------------------- gait files
GaitCoefficients = create_model(
    "GaitCoefficients", __base__=Section, __doc__="a_k of phi (eq. 9), left stance, one row per h_c row (eq. 8).",
    **{k: (list[float], Field(..., description="order + 1 numbers" + (", all 0 (Sec. V)" if i < 3 else "")))
       for i, k in enumerate(OUTPUT_NAMES[2:9])})


class GaitFile(Section):
    """A gait: the Bezier walking pattern phi(theta) of eq. (9) (written by ``contourwalk gait optimize``)."""

    name: str = "gait"
    order: int = Field(..., ge=2, le=20, description="Bezier order M")
    theta0: float = Field(..., description="phase at the start of a step (m)")
    theta_end: float = Field(..., description="theta*, the phase at the planned touchdown (m), > theta0")
    coefficients: GaitCoefficients
    robot: dict[str, Any] = Field(default_factory=dict, description="the robot parameters it was made for")
    model_hash: str = Field("", description="the model it was made for (gait_model_check)")
    margins: dict[str, Any] = Field(default_factory=dict, description="the constraint margins it achieved")
    notes: str = ""
    sway: list[float] | None = Field(None, description="Bezier coefficients of the hip's lateral sway sigma(theta) "
                                                       "(m, left stance; the contour output is y_h - sigma); "
                                                       "absent: sigma = 0, the paper's y_h")
    support: Literal["held", "contact"] = Field("held", description="the support the gait was made for")
    speed: float | None = Field(None, gt=0, description="the hip speed (m/s) it was made for (a gait family member)")

    @model_validator(mode="after")
    def _shape(self):
        if self.theta_end <= self.theta0:
            fail(f"expected theta_end > theta0 ({self.theta0}), got {self.theta_end}", "theta_end")
        if self.sway is not None and len(self.sway) != self.order + 1:
            fail(f"expected {self.order + 1} numbers, got {len(self.sway)}", "sway")
        for i, k in enumerate(OUTPUT_NAMES[2:9]):
            row = getattr(self.coefficients, k)
            if len(row) != self.order + 1:
                fail(f"expected {self.order + 1} numbers, got {len(row)}", f"coefficients.{k}")
            if i < 3 and any(abs(x) > 1e-12 for x in row):
                fail("expected all zeros (phi_1 = phi_2 = phi_3 = 0, Sec. V)", f"coefficients.{k}")
        return self


# ---------------------------------------------------------------------- units
_UNIT = re.compile(r"^(m/s²|m/s|1/s²|1/s|rad/m|N·m|N|kg|rad|deg|s|m|-)(?:$|[:;, ])|\((m/s²|m/s|1/s²|1/s|N|kg|rad|deg|s|m|-)"
                   r"(?:[;,)][^)]*)?\)")


def key_unit(path: str, schema: type[BaseModel] | None = None) -> str | None:
    """The unit of a dotted scenario key (``disturbances.push.magnitude`` -> ``N``), from its description;
    None when it has none (or the key is not in the schema)."""
    field = _field_at(path.split("."), schema or ScenarioFile)
    m = _UNIT.search(field.description or "") if field is not None else None
    if m is None:
        return None
    unit = m.group(1) or m.group(2)
    return None if unit == "-" else unit


class GaitFamilyFile(Section):
    """A gait family: gaits made for several hip speeds, blended by the speed (contourwalk.control.gait.GaitFamily)."""

    name: str = ""
    members: list[str] = Field(..., min_length=1, description="gait files (relative to the family file), "
                                                              "each with its `speed`")


# ---------------------------------------------------------------------- errors
def _choices(expected: str) -> str:
    return ", ".join(re.findall(r"'([^']*)'", expected)) or expected


# pydantic's error types as our messages ({input} is the value given; the rest is pydantic's ctx)
_MESSAGES = {
    "unknown_key": "unknown key (expected one of: {expected})",
    "missing": "missing (required)",
    "finite_number": "expected a finite number, got {input!r}",
    "greater_than_equal": "expected a number >= {ge:g}, got {input!r}",
    "less_than_equal": "expected a number <= {le:g}, got {input!r}",
    "less_than": "expected a number < {lt:g}, got {input!r}",
    "string_type": "expected a string, got {input!r}",
    "list_type": "expected a list, got {input!r}",
    "too_short": "expected at least {min_length} items, got {actual_length}",
    "too_long": "expected at most {max_length} items, got {actual_length}",
}


def _message(err: dict) -> str:
    t, v, ctx = err["type"], err.get("input"), err.get("ctx") or {}
    if t == "contourwalk":
        return ctx["message"]
    if t in _MESSAGES:
        return _MESSAGES[t].format(input=v, **ctx)
    if t == "union_tag_invalid":
        return f"expected one of {_choices(ctx['expected_tags'])}, got {ctx['tag']!r}"
    if t.startswith(("float", "int")):
        return f"expected an integer, got {v!r}" if t.startswith("int") and isinstance(v, float) else \
            f"expected a number, got {v!r}"
    if t == "greater_than":
        return f"expected a positive number, got {v!r}" if ctx["gt"] == 0 else \
            f"expected a number > {ctx['gt']:g}, got {v!r}"
    if t == "literal_error":
        kind = "" if isinstance(v, str) else "a string, "
        return f"expected {kind}one of {_choices(ctx['expected'])}, got {v!r}"
    if t in ("model_type", "dict_type", "model_attributes_type"):
        return f"expected a mapping, got {type(v).__name__}"
    return err["msg"]


def _key(loc: tuple, data, err_type: str = "") -> tuple[list[str], int | None]:
    """pydantic's location as the user's dotted key, and where in ``loc`` the first union tag was (None: none).
    Dropped: union members' tags (``bool``, ``PaperSd``, ``paper``...) and the index of a single mapping given
    where a list is allowed."""
    out, node, cut = [], data, None
    for i, part in enumerate(loc):
        if isinstance(part, int):
            if isinstance(node, list):
                out.append(str(part))
                node = node[part] if part < len(node) else None
            continue  # a single mapping for a list (push:)
        if isinstance(node, dict) and part in node:
            out.append(str(part))
            node = node[part]
        elif i == len(loc) - 1 and err_type == "missing":
            out.append(str(part))
        elif cut is None:
            cut = i  # a union member's tag
    return out, cut


def _field_at(parts: list[str], schema: type[BaseModel]):
    node: Any = schema
    field = None
    for part in parts:
        if part.isdigit():
            continue
        models = [node] if isinstance(node, type) and issubclass(node, BaseModel) else _submodels(node)
        field = next((m.model_fields[part] for m in models if part in m.model_fields), None)
        if field is None:
            return None
        node = field.annotation
    return field


def config_error(exc: ValidationError, data, source: str | None, prefix: str = "",
                 schema: type[BaseModel] | None = None) -> ConfigError:
    """The first of pydantic's errors as our one-line ConfigError.  A value that several types are allowed
    for (a union) gets the error of the member it came closest to, or "expected <the types>"."""
    errors = exc.errors(include_url=False)
    err = errors[0]
    parts, cut = _key(err["loc"], data, err["type"])
    message = None
    if cut is not None:
        group = [e for e in errors if tuple(e["loc"][:cut]) == tuple(err["loc"][:cut])]
        # a member that took the value's type and refused something in it, rather than a wrong type
        inside = [e for e in group if len(e["loc"]) > cut + 1 or not e["type"].endswith(("_type", "_required"))]
        if inside or len(group) == 1:
            err = max(inside or group, key=lambda e: len(e["loc"]))
            parts, _ = _key(err["loc"], data, err["type"])
        else:  # every member refused the value itself
            field = _field_at(parts, schema) if schema is not None else None
            kinds = _field_type(field) if field is not None else "another value"
            message = f"expected {kinds}, got {err.get('input')!r}"
    extra = (err.get("ctx") or {}).get("key") or ("type" if err["type"] == "union_tag_invalid" else None)
    if extra:
        parts.append(str(extra))
    key = ".".join(p for p in [prefix.rstrip(".")] + parts if p) or None
    return ConfigError(source, key, message or _message(err))


def validate(schema: type[BaseModel], data, source: str | None, prefix: str = ""):
    """``schema`` from a mapping read from a user file; ConfigError naming the file and key."""
    if not isinstance(data, dict):
        raise ConfigError(source, prefix.rstrip(".") or None, f"expected a mapping, got {type(data).__name__}")
    try:
        return schema.model_validate(data)
    except ValidationError as exc:
        raise config_error(exc, data, source, prefix, schema) from None


# ---------------------------------------------------------------------- the key reference
def _type_name(ann) -> str:
    origin, args = typing.get_origin(ann), typing.get_args(ann)
    if origin is Annotated:
        extra = [m for m in args[1:] if hasattr(m, "json_schema_extra") and m.json_schema_extra]
        if extra:
            return extra[0].json_schema_extra["doc_type"]
        inner = _type_name(args[0])
        lens = [m for m in args[1:] if hasattr(m, "metadata")]
        n = [x for f in lens for x in f.metadata if isinstance(x, (at.MinLen, at.MaxLen))]
        lo = next((x.min_length for x in n if isinstance(x, at.MinLen)), None)
        hi = next((x.max_length for x in n if isinstance(x, at.MaxLen)), None)
        if lo is not None and lo == hi and inner.startswith("list of"):
            return f"{lo} numbers" if "number" in inner else f"list of {lo}"
        if lo is not None and hi is not None and inner.startswith("list of"):
            return f"{lo}-{hi} numbers"
        return inner
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        names = [_type_name(a) for a in args if a is not type(None)]
        s = " or ".join(names)
        return f"{s} or null" if type(None) in args else s
    if origin is Literal:
        return " \\| ".join(str(a) for a in args)
    if origin is list:
        inner = _type_name(args[0]) if args else "any"
        return f"list of [{inner}]" if inner.endswith("s") else f"list of {inner}s"
    if origin is dict:
        return "mapping"
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return "mapping"
    return {float: "number", int: "integer", str: "string", bool: "true/false"}.get(ann, "value")


def _field_type(field) -> str:
    extra = field.json_schema_extra
    if isinstance(extra, dict) and "doc_type" in extra:
        return str(extra["doc_type"])
    sub = _submodels(field.annotation)
    if len(sub) > 1 and all(m in SD_FORMS.values() for m in sub):
        return "mapping (type: " + " \\| ".join(SD_FORMS) + ")"
    name = _type_name(field.annotation)
    lo = next((m.min_length for m in field.metadata if isinstance(m, at.MinLen)), None)
    hi = next((m.max_length for m in field.metadata if isinstance(m, at.MaxLen)), None)
    if name == "list of numbers" and lo is not None and hi is not None:
        return f"{lo} numbers" if lo == hi else f"{lo}-{hi} numbers"
    return name


def _limits(field) -> str:
    parts = []
    for m in field.metadata:
        for attr, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
            v = getattr(m, attr, None)
            if v is not None:
                parts.append(f"{sym} {v:g}")
    return ", ".join(parts)


def _default(field) -> str:
    if field.is_required():
        return "**required**"
    v = field.get_default(call_default_factory=True)
    if isinstance(v, BaseModel):
        return ""
    if v is None:
        return "null"
    if v == [] or v == {}:
        return "none"
    if isinstance(v, float):
        return f"{v:g}"
    return f"{v}"


def _sections(schema: type[BaseModel], prefix: str = "") -> list[tuple[str, type[BaseModel]]]:
    """(dotted prefix, section) for ``schema`` and every section below it."""
    out = [(prefix, schema)]
    for name, f in schema.model_fields.items():
        for sub in _submodels(f.annotation):
            label = f"{prefix}{name}" + (".<path>" if typing.get_origin(f.annotation) is dict else "") + (f" (type: {sub.model_fields['type'].default})" if sub in SD_FORMS.values()
                                         else "")
            out += _sections(sub, f"{label}.")
    return out


def _submodels(ann) -> list[type[BaseModel]]:
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return [ann]
    return [m for a in typing.get_args(ann) for m in _submodels(a)]


def reference_table(schema: type[BaseModel], title: str) -> str:
    lines = [f"## {title}", "", (schema.__doc__ or "").strip().splitlines()[0], ""]
    for prefix, sec in _sections(schema):
        key_prefix = re.sub(r" \(type: \w+\)", "", prefix)
        head = prefix.rstrip(".") or "(top level)"
        doc = (sec.__doc__ or "").strip().splitlines()[0] if sec is not schema and sec.__doc__ else ""
        lines += [f"### `{head}`" + (f": {doc}" if doc else ""), "",
                  "| key | type | default | limits | what |", "|---|---|---|---|---|"]
        for name, f in sec.model_fields.items():
            desc = (f.description or "").replace("|", "\\|")
            sub = _submodels(f.annotation)
            if sub and not desc:
                desc = "see below"
            lines.append(f"| `{key_prefix}{name}` | {_field_type(f)} | {_default(f)} | {_limits(f)} "
                         f"| {desc} |")
        lines.append("")
    return "\n".join(lines)


FILES = (("Scenario files (`contourwalk run --config`)", ScenarioFile),
         ("Sweep files (`contourwalk sweep --config`)", SweepFile),
         ("Gait optimizer settings (`contourwalk gait optimize --config`)", OptimizerFile),
         ("Gait files (`gait:` of a scenario, `contourwalk gait check`)", GaitFile),
         ("Gait family files (`gait:` of a scenario)", GaitFamilyFile))


def reference() -> str:
    """docs/scenario.md: every key of every user file."""
    head = ("# Keys of the user files\n\n"
            "Generated from `src/contourwalk/config/schema.py` by `python -m contourwalk.config.schema > docs/scenario.md`; "
            "do not edit (a test checks that it is up to date).  Every key is optional unless marked "
            "**required**; an unknown key, a wrong type or a value outside its limits is an error "
            "(`contourwalk: <file>: <key>: <what was expected>`, exit status 2).  Units in the last column.\n")
    return head + "\n" + "\n".join(reference_table(s, t) for t, s in FILES)


if __name__ == "__main__":
    import sys

    sys.stdout.write(reference())
