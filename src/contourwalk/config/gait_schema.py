"""Gait files, gait family files and the gait optimizer's settings (docs/gait.md)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field, create_model, field_validator, model_validator

from contourwalk.config.mjcf import PAPER
from contourwalk.config.model_params import ModelParams
from contourwalk.config.names import OUTPUT_NAMES
from contourwalk.config.validation import Section, fail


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

    def weights(self) -> tuple[float, float, float, float]:
        """The weights in the order of the rows x_h2sw, y_h2sw, z_sw, z_h."""
        return (self.x_h2sw, self.y_h2sw, self.z_sw, self.z_h)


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
    model: ModelParams | None = Field(None, description="ModelParams overrides (the scenario's `model` keys)")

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
    curvature: float | None = Field(None, description="the curvature (1/m, > 0 turning left) of the circle it was made "
                                                      "for (a member of a family over curvature, docs/contours.md)")
    coefficients_right: GaitCoefficients | None = Field(None, description="the right stance's own coefficients "
                                                                          "(absent: the left's mirrored, eq. 10)")

    @model_validator(mode="after")
    def _shape(self):
        if self.theta_end <= self.theta0:
            fail(f"expected theta_end > theta0 ({self.theta0}), got {self.theta_end}", "theta_end")
        if self.sway is not None and len(self.sway) != self.order + 1:
            fail(f"expected {self.order + 1} numbers, got {len(self.sway)}", "sway")
        for key in ("coefficients", "coefficients_right"):
            rows = getattr(self, key)
            for i, k in enumerate(OUTPUT_NAMES[2:9]):
                if rows is None:
                    break
                row = getattr(rows, k)
                if len(row) != self.order + 1:
                    fail(f"expected {self.order + 1} numbers, got {len(row)}", f"{key}.{k}")
                if i < 3 and any(abs(x) > 1e-12 for x in row):
                    fail("expected all zeros (phi_1 = phi_2 = phi_3 = 0, Sec. V)", f"{key}.{k}")
        return self


class GaitFamilyFile(Section):
    """A gait family: gaits made for several hip speeds, blended by the speed (contourwalk.control.gait.GaitFamily)."""

    name: str = ""
    members: list[str] = Field(..., min_length=1, description="gait files (relative to the family file), "
                                                              "each with its `speed`")
