"""The plant's parameters that a scenario's ``model`` section (or the optimizer's) may set: :class:`ModelParams`,
the object the model is built from (contourwalk.model.biped.build_spec).  Lengths in m, masses in kg, times in s.

The defaults are the MJCF's (:func:`contourwalk.config.mjcf.mjcf_defaults`), so that ``Biped()`` is the raw
``scene.xml``; mjcf/README.md says where each value comes from.  A new parameter is one field here: it is a
scenario key (typed, with its default, limits and description in docs/scenario.md) without another edit.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BeforeValidator, ConfigDict, Field, field_validator, model_validator

from contourwalk.config.mjcf import PAPER, mjcf_defaults
from contourwalk.config.validation import Section, fail, validate

MIN_TIMESTEP = 5e-5  # s: below this a run of seconds takes hours
MAX_TIMESTEP = 0.005  # s: above this the contacts and the impacts are not resolved (docs/impact.md)
_MJCF = mjcf_defaults()


def _as_tuple(v):
    """A list of numbers (YAML) as the tuple the parameters hold."""
    if isinstance(v, (list, tuple)):
        return tuple(v)
    fail(f"expected a list, got {v!r}")


Numbers = Annotated[tuple[float, ...], BeforeValidator(_as_tuple)]


def solref_rule(solref: tuple[float, ...], timestep: float) -> str:
    """Which of MuJoCo's rules a solref breaks with this timestep ('' none): 'timeconst < 2 timestep' (the
    standard form (timeconst, dampratio)), or 'damping x timestep >= 2' (the direct form (-k, -b): one step
    scales the constraint velocity by (1 - b dt); at b dt >= 2 the contact is elastic or unstable,
    docs/impact.md)."""
    if 0 < solref[0] < 2 * timestep:
        return "timeconst < 2 timestep"
    if solref[0] < 0 and -solref[1] * timestep >= 2.0:
        return "damping x timestep >= 2"
    return ""


class ModelParams(Section):
    """ModelParams: the plant (contourwalk.model.biped).

    Validated when made: from a file through :func:`contourwalk.config.validation.validate` (ConfigError
    ``file: model.<key>: ...``) and by :meth:`replace` (ConfigError ``model.<key>: ...``), in Python as
    ``ModelParams(foot_mass=0.4)`` (pydantic's ValidationError).
    """

    model_config = ConfigDict(frozen=True)

    foot_length: float = Field(_MJCF["foot_length"], gt=0, description="sole length along the foot's x axis (m)")
    foot_width: float = Field(_MJCF["foot_width"], gt=0, description="sole width along the foot's y axis (m)")
    foot_thickness: float = Field(_MJCF["foot_thickness"], gt=0, description="ankle joint height above the sole (m)")
    foot_inset: float = Field(_MJCF["foot_inset"], ge=0, description="lateral shift of the sole's centre towards "
                                                                    "the midline (m)")
    foot_forward: float = Field(_MJCF["foot_forward"], ge=0, le=0.05, description="the sole's centre forward of the "
                                                                                  "ankle along the foot's x axis (m)")
    foot_mass: float = Field(_MJCF["foot_mass"], gt=0, description="each foot's mass (solid-box inertia) (kg)")
    timestep: float = Field(_MJCF["timestep"], ge=MIN_TIMESTEP, description="physics step (docs/impact.md) (s)")
    contact_solref: Numbers = Field(_MJCF["contact_solref"], min_length=2, max_length=2,
                                    description="(timeconst s, dampratio) or (-k, -b) of feet and floor")
    contact_solimp: Numbers = Field(_MJCF["contact_solimp"], min_length=3, max_length=5,
                                    description="(dmin, dmax, width[, midpoint, power]) of feet and floor")
    friction: float = Field(_MJCF["friction"], gt=0, description="sliding friction coefficient mu of feet and floor")
    weld_solref: Numbers = Field(_MJCF["weld_solref"], min_length=2, max_length=2,
                                 description="the stance weld of support: held")
    weld_solimp: Numbers = Field(_MJCF["weld_solimp"], min_length=3, max_length=5,
                                 description="the stance weld of support: held")
    mass_scale: float = Field(1.0, gt=0, description="scales the paper's link masses (plant/model mismatch studies)")
    gravity: float = Field(_MJCF["gravity"], gt=0, description="magnitude, along -Z (m/s²)")
    robot: Literal["paper", "yaw"] = Field("paper", description="paper: the 9-joint biped (mjcf/biped.xml); yaw: with "
                                           "a hip-yaw hinge per leg (biped_yaw.xml); none named in a scenario: yaw for "
                                           "a curved contour, else paper")

    @field_validator("timestep", mode="after")
    @classmethod
    def _timestep(cls, v):
        if v > MAX_TIMESTEP:
            fail(f"expected at most {MAX_TIMESTEP:g} s, got {v}")
        return v

    @field_validator("contact_solimp", "weld_solimp", mode="after")
    @classmethod
    def _solimp(cls, v):
        if len(v) not in (3, 5) or not (0 < v[0] < 1 and 0 < v[1] < 1 and v[2] > 0):
            fail("expected (dmin, dmax, width[, midpoint, power]) with 0 < d < 1")
        return v

    @model_validator(mode="after")
    def _consistent(self):
        if not self.foot_inset < 0.5 * PAPER["w"] + 0.5 * self.foot_width:
            fail("expected 0 <= inset < w/2 + foot_width/2", "foot_inset")
        for name in ("contact_solref", "weld_solref"):
            v = getattr(self, name)
            rule = solref_rule(v, self.timestep)
            if rule.startswith("timeconst"):
                fail(f"timeconst {v[0]} must be at least twice the timestep {self.timestep}", name)
            if rule.startswith("damping"):
                fail(f"damping {-v[1]} x timestep {self.timestep} must be below 2", name)
        return self

    def replace(self, **values) -> ModelParams:
        """A copy with ``values`` changed, validated like a file's ``model`` section (ConfigError
        ``model.<key>: ...``, as a timestep that the contact or weld parameters do not allow)."""
        return validate(type(self), {**self.model_dump(), **values}, None, "model.")

    def as_dict(self) -> dict:
        """The parameters as YAML/JSON values (lists for the tuples); ``robot`` only when it is not the paper's
        (a gait file's ``robot``, as before the hip-yaw biped)."""
        return self.model_dump(mode="json", exclude={"robot"} if self.robot == "paper" else None)
