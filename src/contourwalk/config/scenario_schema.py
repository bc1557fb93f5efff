"""Scenario files: what ``contourwalk run`` simulates (docs/scenario.md).

The sections with forms, s_d and the contour, are in :mod:`contourwalk.config.motion_schema`; the pushes and
the noise in :mod:`contourwalk.config.disturbance_schema`; the loop's guard and fault monitor in
:mod:`contourwalk.config.loop_schema`.

A new key is one field in the section that holds it, e.g. in :class:`ControllerSection`::

    my_gain: float = Field(1.0, gt=0, description="what it does (unit)")
"""

from __future__ import annotations

import re
from typing import Literal

import numpy as np
from pydantic import BaseModel, Field, create_model, field_validator, model_validator

from contourwalk.config.disturbance_schema import MAX_PUSH, DisturbancesSection, NoiseSection, PushSection
from contourwalk.config.edge_schema import EdgeSection
from contourwalk.config.errors import ConfigError
from contourwalk.config.feet_schema import FeetApartSection
from contourwalk.config.gains import gain_vectors, hurwitz_margin, parse_gains
from contourwalk.config.loop_schema import FaultsSection, GuardSection
from contourwalk.config.model_params import ModelParams
from contourwalk.config.motion_schema import (
    CONTOUR_FORMS,
    MIN_RADIUS,
    SD_FORMS,
    ConstantSd,
    ContourSection,
    LineContour,
    PaperSd,
    PeriodicSd,
    PiecewiseSd,
    SdSection,
)
from contourwalk.config.names import ERROR_KEYS, OUTPUT_NAMES, OUTPUT_UNITS
from contourwalk.config.quick_schema import QuickStepSection, TwoStepSection
from contourwalk.config.rebase_schema import RebaseSection
from contourwalk.config.return_schema import HipStrategySection, SettledReturnSection
from contourwalk.config.validation import MAX_DURATION, PlainName, Section, fail, field_at, settings_of

__all__ = ["CONTOUR_FORMS", "CONTROLLER_TYPES", "MAX_DURATION", "MAX_PUSH", "MIN_RADIUS", "SD_FORMS", "ConstantSd",
           "ContourSection", "ControllerSection", "DisturbancesSection", "ErrorsSection", "FaultsSection", "GuardSection",
           "HipStrategySection", "InitialSection",
           "NoiseSection", "PaperSd", "PeriodicSd", "PiecewiseSd", "PushSection", "RecoverySection", "ScenarioFile",
           "SdSection", "StandingSection", "SteppingSection", "VideoSection", "WrenchConstraintSection", "check_duration",
           "key_unit"]

CONTROLLER_TYPES = ("contouring", "baseline")


def check_duration(value: float | None, key: str = "--duration") -> float | None:
    """A duration given beside a scenario (``--duration``, ``run(duration=)``), in s: positive and capped like a
    file's ``duration``; ConfigError ``--duration: expected ...``."""
    if value is not None and not 0 < value <= MAX_DURATION:
        what = "a positive number of seconds" if not value > 0 else f"at most {MAX_DURATION:g} s"
        raise ConfigError(None, key, f"expected {what}, got {value}")
    return value


class WrenchConstraintSection(Section):
    """Bounds on the stance foot's ground wrench that the contact QP keeps (docs/ground.md)."""

    cop_margin: float = Field(0.01, ge=0, le=0.05, description="m: the CoP stays this far inside the sole")
    mu_margin: float = Field(0.2, ge=0, description="friction ratio <= mu - mu_margin (8-face pyramid)")
    normal_min: float = Field(0.2, ge=0, le=1.0, description="the smallest normal force, fraction of the weight")
    torsion: float = Field(0.05, ge=0, description="m: |T_z| <= torsion F_z")


class LateralStepSection(Section):
    """The lateral capture step (contourwalk.control.stepping.LateralCapture): sideways, once the contact QP gives
    way on the contour row, the landing moves by gain (ė_y − ė*)/ω, the hip's velocity error's capture offset."""

    gain: float = Field(0.7, gt=0.0, le=3.0, description="landing offset per metre of capture offset (-)")
    give_way: float = Field(0.0, ge=0.0, le=100.0, description="m/s²: the contact QP's |v - v_PD| on y_h beyond "
                                                              "which it acts in a step")
    deadband: float = Field(0.01, ge=0.0, le=0.2, description="m: the capture offset ignored")
    max_step: float = Field(0.15, gt=0.0, le=0.25, description="m: the largest offset outward")
    inward: float = Field(0.06, ge=0.0, le=0.1, description="m: the largest offset towards the stance foot")
    speed: float = Field(0.5, gt=0.0, le=10.0, description="m/s: the largest rate of change of the offset")
    width: bool = Field(True, description="never land narrower, from the stance foot, than the gait's step width "
                                           "less `narrow` (the feet do not collide in the model)")
    narrow: float = Field(0.005, ge=0.0, le=0.1, description="m: how much narrower than the gait's a landing may be")
    outward_speed: float | None = Field(None, gt=0.0, le=10.0, description="m/s: the largest rate of change of the "
                                        "offset outward (away from the stance foot); null: `speed`")
    outward_freeze: float | None = Field(None, gt=0.0, le=1.0, description="the phase fraction up to which the offset "
                                         "may still grow outward, past stepping.freeze; null: freeze")


class SteppingSection(Section):
    """Stepping to recover (contourwalk.control.stepping): the swing foot's landing point moves with the
    capture point's error beyond a deadband."""

    gain: float = Field(1.0, gt=0.0, le=3.0, description="landing offset per metre of capture-point error (-)")
    deadband: float = Field(0.08, ge=0.0, le=0.2, description="capture-point error ignored on each axis (m): what the "
                                                             "ankle (the CoP in the sole) recovers without stepping")
    max_step: float = Field(0.08, gt=0.0, le=0.2, description="the largest landing offset on each axis (m)")
    freeze: float = Field(0.75, gt=0.0, le=1.0, description="the phase fraction from which the offset is held")
    lateral: bool | LateralStepSection = Field(False, description="the lateral capture step instead of the "
                                                                  "deadband law sideways: true, false or its settings")

    def lateral_law(self) -> LateralStepSection | None:
        """``lateral``'s settings (true: the defaults), None when off."""
        return settings_of(self.lateral, LateralStepSection)


class SpeedGaitSection(Section):
    """A step for the hip's speed (ContouringController.set_stance): with a gait family, after a touchdown with the
    hip faster than ṡ_d by more than ``threshold`` the step takes the family's member for the hip's speed."""

    threshold: float = Field(0.1, gt=0.0, le=1.0, description="m/s: the hip's speed beyond ṡ_d at a touchdown from "
                                                             "which the step is its speed's member")


class RecoverySection(Section):
    """The recovery step (contourwalk.control.recovery): beyond a capture-point error along the line, the rest of
    the swing (and the next step while the error stays) on a trajectory of time to the capture point's landing."""

    threshold: float = Field(0.06, gt=0.0, le=0.5, description="m: |e_ξ| along the line that starts a recovery swing")
    heel_margin: float = Field(0.05, ge=-0.1, le=0.2, description="m: behind, a recovery swing starts only where the "
                                                                  "capture point is behind the stance heel less this")
    forward: bool = Field(False, description="recovery swings after forward pushes as well (measured worse: "
                                             "docs/ground.md)")
    exit: float = Field(0.03, ge=0.0, le=0.5, description="m: after a recovery landing, the next step is one too "
                                                          "while |e_ξ| exceeds this")
    shortest: float = Field(0.12, gt=0.02, le=1.0, description="s: the shortest rest of a recovery swing")
    clearance: float = Field(0.03, ge=0.0, le=0.2, description="m: the swing sole's least height at mid-swing")
    land_speed: float = Field(0.05, gt=0.0, le=1.0, description="m/s: the swing sole's downward speed at the landing")
    gain: float = Field(0.5, ge=0.0, le=3.0, description="landing offset along per metre of the speed's capture-point "
                                                        "error (ẋ_h - v_des)/ω (-)")
    max_forward: float = Field(0.22, ge=0.0, le=0.5, description="m: the landing at most this far ahead of the hip "
                                                                "(where it will be at the landing)")
    max_backward: float = Field(0.12, ge=0.0, le=0.5, description="m: and at most this far behind it")
    sway_clock: bool = Field(True, description="the hip's sway σ on the recovery swing's clock too (else in θ)")
    max_step: float = Field(0.08, ge=0.0, le=0.2, description="m: the largest outward lateral move of the landing")
    freeze: float = Field(0.8, gt=0.0, le=1.0, description="the recovery swing's time fraction from which the "
                                                          "landing target is held")
    fade: float = Field(0.5, gt=0.0, le=1.0, description="the phase fraction over which the step after a recovery "
                                                        "step fades its swing rows' initial error out")
    weight: float | None = Field(None, gt=0.0, le=1e4, description="the contact QP's weight of the swing rows during "
                                                                 "a recovery swing (null: the gait's, 100)")


class CatchUpSection(Section):
    """The rates at which the PD law (eq. 13) closes a large error (contourwalk.control.kernel.pd): beyond
    |e| = rate Kd / Kp the row is asked for v = -Kd (ė + rate sign e), so that after a push the hip makes up
    the lost distance at this speed instead of overshooting (docs/ground.md)."""

    position: float = Field(0.1, ge=0.0, le=2.0, description="m/s: the largest rate of x_h - s_d's correction "
                                                             "(0: the paper's law)")
    contour: float = Field(0.0, ge=0.0, le=2.0, description="m/s: the largest rate of y_h - σ(θ)'s correction "
                                                            "(0: the paper's law)")
    ahead: float | None = Field(None, gt=0.0, le=2.0, description="m/s: x_h - s_d's rate while the hip is ahead "
                                                                  "(x_h > s_d); null: position's")


class DisturbanceObserverSection(Section):
    """The disturbance observer (contourwalk.control.disturbance): the external generalized force estimated
    from the measured state, torques and the feet's contact wrenches, put into the stance solve (eq. 12) and
    the contact QP."""

    time_constant: float = Field(0.002, gt=0.0, le=1.0, description="s: the estimate's first-order low-pass filter")
    deadband: float = Field(5.0, ge=0.0, le=1000.0, description="N: the net external force estimated below this "
                                                              "is ignored (beyond it, the excess is used)")


class TouchdownRampSection(Section):
    """The ankle-torque ramp after a touchdown (contourwalk.hybrid.flow.ramp_torques, docs/ground.md).

    The new stance's share a of the ankles' torques follows the landing foot's measured normal force over the
    one eq. (12) needs, rises from 0 to 1 in no less than ``rise``, and is 1 from ``longest`` after the
    touchdown on."""

    rise: float = Field(0.004, gt=0.0, le=0.05, description="s: the fastest rise of a from 0 to 1")
    longest: float = Field(0.01, gt=0.0, le=0.1, description="s: a = 1 (the new stance's torques) from this time "
                                                             "after the touchdown on")

    @model_validator(mode="after")
    def _order(self):
        if self.longest < self.rise:
            fail(f"expected longest >= rise, got longest = {self.longest:g} < rise = {self.rise:g}", "longest")
        return self


class AnkleSlewSection(Section):
    """The stance ankles' slew limit (contourwalk.hybrid.flow.slew_torques, docs/ground.md): from a push's onset
    (the disturbance observer's estimate beyond its deadband) until ``hold`` after it, in single support from
    ``after`` a touchdown on, each stance ankle torque changes by at most ``rate`` per second."""

    rate: float = Field(5000.0, gt=0.0, le=1e6, description="N·m/s: the largest rate of change of a stance ankle's "
                                                            "torque (the gait's mid-step: <= 400)")
    after: float = Field(0.01, ge=0.0, le=0.1, description="s: the limit holds from this time after a touchdown on")
    hold: float = Field(2.0, ge=0.0, le=100.0, description="s: and until this long after the observer last felt an "
                                                           "external force")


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
    stepping: bool | SteppingSection = Field(False, description="stepping to recover: true, false or its settings "
                                                                "(the contouring controller; docs/ground.md)")
    recovery: bool | RecoverySection = Field(False, description="a recovery step after a large push along the line: "
                                                                "true, false or its settings (the contouring "
                                                                "controller; docs/ground.md)")
    feet_apart: bool | FeetApartSection = Field(False, description="the swing sole's lateral reference never closer "
                                                                   "to the stance sole than a floor, in the world: "
                                                                   "true, false or its settings (the contouring "
                                                                   "controller on the straight line; docs/ground.md)")
    speed_gait: bool | SpeedGaitSection = Field(False, description="after a touchdown with the hip well ahead of ṡ_d, "
                                                                   "the gait family's member for the hip's speed: "
                                                                   "true, false or its settings (docs/ground.md)")
    quick_step: bool | QuickStepSection = Field(False, description="while the capture point is beyond the stance "
                                                                   "sole's edge, the step goes on as a shorter "
                                                                   "family member's: true, false or its settings "
                                                                   "(docs/ground.md)")
    two_step: bool | TwoStepSection = Field(False, description="the landing after a floor step, planned two steps ahead")
    settled_return: bool | SettledReturnSection = Field(False, description="the contour row's catch-up rate raised "
                                                        "once the hip follows its return: true, false or its settings")
    catch_up: bool | CatchUpSection = Field(False, description="the position (and contour) row closes a large error "
                                                               "at a bounded rate: true, false or its settings (the "
                                                               "contouring controller; docs/ground.md)")
    disturbance_observer: bool | DisturbanceObserverSection = Field(
        False, description="the external force (a push) estimated and put into the controller's model: true, false "
                           "or its settings (the contouring controller; docs/ground.md)")
    touchdown_ramp: bool | TouchdownRampSection = Field(
        False, description="after each touchdown the ankles' torques go from the last ones before it to the new "
                           "stance's as the landing foot's load builds: true, false or its settings (support: "
                           "contact; docs/ground.md)")
    ankle_slew: bool | AnkleSlewSection = Field(
        False, description="in single support the stance ankles' torques change at a bounded rate (a push's onset "
                           "would step them and tip the foot): true, false or its settings (docs/ground.md)")
    edge: bool | EdgeSection = Field(
        False, description="after a sideways push the contact QP's CoP bound on the stance sole's pushed edge moves "
                           "to edge.margin: true, false or its settings (docs/ground.md)")
    hip_strategy: bool | HipStrategySection = Field(False, description="after a sideways push the contact QP gives way "
                                                    "on the hip's roll and height first: true, false or its settings")
    rebase: bool | RebaseSection = Field(False, description="a wide step's new swing row re-based (docs/ground.md)")

    @field_validator("type", mode="after")
    @classmethod
    def _type(cls, v):
        if v not in CONTROLLER_TYPES and not re.fullmatch(r"[A-Za-z_][\w.]*:[A-Za-z_]\w*", v):
            fail(f"expected one of {', '.join(CONTROLLER_TYPES)} or module:Class, got {v!r}")
        return v

    @field_validator("kp", mode="before")
    @classmethod
    def _kp(cls, v):
        return parse_gains(v, positive=True)

    @field_validator("kd", mode="before")
    @classmethod
    def _kd(cls, v):
        return parse_gains(v, positive=False)

    def gains(self) -> tuple[np.ndarray, np.ndarray]:
        """(Kp, Kd) as 11-vectors."""
        return gain_vectors(self.kp, self.kd)

    def stepping_law(self) -> SteppingSection | None:
        """``stepping``'s settings (true: the defaults), None when off."""
        return settings_of(self.stepping, SteppingSection)

    def recovery_law(self) -> RecoverySection | None:
        """``recovery``'s settings (true: the defaults), None when off."""
        return settings_of(self.recovery, RecoverySection)

    def feet_apart_law(self) -> FeetApartSection | None:
        """``feet_apart``'s settings (true: the defaults), None when off."""
        return settings_of(self.feet_apart, FeetApartSection)

    def speed_gait_law(self) -> SpeedGaitSection | None:
        """``speed_gait``'s settings (true: the defaults), None when off."""
        return settings_of(self.speed_gait, SpeedGaitSection)

    def quick_step_law(self) -> QuickStepSection | None:
        """``quick_step``'s settings (true: the defaults), None when off."""
        return settings_of(self.quick_step, QuickStepSection)

    def settled_return_law(self) -> SettledReturnSection | None:
        """``settled_return``'s settings (true: the defaults), None when off."""
        return settings_of(self.settled_return, SettledReturnSection)

    def hip_strategy_law(self) -> HipStrategySection | None:
        """``hip_strategy``'s settings (true: the defaults), None when off."""
        return settings_of(self.hip_strategy, HipStrategySection)

    def catch_up_law(self) -> CatchUpSection | None:
        """``catch_up``'s settings (true: the defaults), None when off."""
        return settings_of(self.catch_up, CatchUpSection)

    def ramp(self) -> TouchdownRampSection | None:
        """``touchdown_ramp``'s settings (true: the defaults), None when off."""
        return settings_of(self.touchdown_ramp, TouchdownRampSection)

    def slew(self) -> AnkleSlewSection | None:
        """``ankle_slew``'s settings (true: the defaults), None when off."""
        return settings_of(self.ankle_slew, AnkleSlewSection)

    def edge_law(self) -> EdgeSection | None:
        """``edge``'s settings (true: the defaults), None when off."""
        return settings_of(self.edge, EdgeSection)

    def observer(self) -> DisturbanceObserverSection | None:
        """``disturbance_observer``'s settings (true: the defaults), None when off."""
        return settings_of(self.disturbance_observer, DisturbanceObserverSection)

    @model_validator(mode="after")
    def _hurwitz(self):
        kp, kd = self.gains()
        # eq. (13): A = [[0, I], [-Kp, -Kd]] must be Hurwitz (with Kp > 0: every Kd entry > 0)
        re_max = hurwitz_margin(kp, kd)
        if re_max >= -1e-9 or np.any(kd <= 0):
            i = int(np.argmin(kd))
            fail(f"A of eq. (13) is not Hurwitz (max Re(eig) = {max(re_max, 0.0):.3g} >= 0): expected positive "
                 f"gains, got kd = {kd[i]:g} on output {ERROR_KEYS[i]}", "kd")
        return self


# ---------------------------------------------------------------------- initial state
ErrorsSection = create_model(
    "ErrorsSection", __base__=Section, __doc__="y(0): the outputs' initial errors (m, rad, -); ẏ(0) = 0.",
    **{k: (float, Field(0.0, ge=-0.2, le=0.2, description=f"output {i}, {OUTPUT_NAMES[i]} ({OUTPUT_UNITS[i]})"))
       for i, k in enumerate(ERROR_KEYS)})


class StandingSection(Section):
    """A standing start (support: contact): both feet on the ground, a double-support domain, then the
    first step (docs/ground.md)."""

    lift_off: float = Field(0.8, ge=0.2, le=3.0, description="the planned lift-off of the trailing foot (s): "
                                                             "the hip reaches the first step's theta0 when s_d does")
    window: float = Field(0.1, ge=0.05, le=0.5, description="the trailing foot unloads over this last part of "
                                                            "double support (s)")
    pole: float = Field(8.0, gt=0.0, le=40.0, description="double support's pole for the hip's position and "
                                                          "contour rows (1/s: Kp = pole², Kd = 2 pole; the "
                                                          "other rows keep controller.kp, kd)")


class InitialSection(Section):
    """Where and how the run starts: left stance, on the walking pattern up to ``errors``."""

    phase: float = Field(0.1, ge=0.0, le=0.95, description="where in the first step the run starts "
                                                           "(fraction of theta0 -> theta*); not with standing")
    errors: ErrorsSection = Field(default_factory=ErrorsSection)
    standing: StandingSection | None = Field(None, description="start standing on both feet in double support "
                                                                "(support: contact)")

    def error_vector(self) -> np.ndarray:
        """y(0): ``errors`` as an 11-vector in the order of the outputs (m, rad, -)."""
        return np.array([getattr(self.errors, k) for k in ERROR_KEYS], float)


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
    model: ModelParams = Field(default_factory=ModelParams)
    controller: ControllerSection = Field(default_factory=ControllerSection)
    s_d: SdSection = Field(default_factory=PaperSd, description="the desired position along the contour s_d(t)")
    contour: ContourSection = Field(default_factory=LineContour, description="the desired contour Γ_d "
                                    "(docs/contours.md); line: the paper's X_w axis")
    initial: InitialSection = Field(default_factory=InitialSection)
    disturbances: DisturbancesSection = Field(default_factory=DisturbancesSection)
    guard: GuardSection = Field(default_factory=GuardSection)
    faults: FaultsSection = Field(default_factory=FaultsSection)
    video: VideoSection = Field(default_factory=VideoSection)

    def contact_qp(self) -> WrenchConstraintSection | None:
        """``controller.wrench_constraint``'s bounds (true: the defaults), None when off; left out, it is on with
        support: contact alone (the paper's law when held)."""
        wc = self.controller.wrench_constraint
        if wc is None:
            wc = self.support == "contact"
        return settings_of(wc, WrenchConstraintSection)

    def noise_seed(self) -> int:
        """The sensor noise's seed: ``disturbances.noise.seed``, else ``seed``."""
        seed = self.disturbances.noise.seed
        return self.seed if seed is None else seed

    @model_validator(mode="after")
    def _robot(self):
        if self.contour.type != "line" and self.model.robot == "paper" and "robot" in self.model.model_fields_set:
            fail("expected yaw (or no robot named) for a curved contour: the paper's biped has no yaw joint and "
                 "cannot turn", "model.robot")
        return self

    @model_validator(mode="after")
    def _friction_cone(self):
        wc = self.contact_qp()
        if wc is not None and self.model.friction - wc.mu_margin <= 0:
            fail(f"expected less than the friction mu = {self.model.friction:g} (the QP bounds the friction ratio by "
                 f"mu - mu_margin), got {wc.mu_margin:g}", "controller.wrench_constraint.mu_margin")
        return self

    @model_validator(mode="after")
    def _ankle_slew(self):
        if self.controller.slew() is not None and self.controller.observer() is None:
            fail("the limit holds from a push's onset, which the disturbance observer feels: it needs "
                 "controller.disturbance_observer", "controller.ankle_slew")
        return self

    @model_validator(mode="after")
    def _edge(self):
        if self.controller.edge_law() is not None and (self.controller.observer() is None or self.contact_qp() is None):
            fail("the bound moves after a push the disturbance observer feels, in the contact QP: it needs "
                 "controller.disturbance_observer and controller.wrench_constraint", "controller.edge")
        return self

    @model_validator(mode="after")
    def _touchdown_ramp(self):
        if self.controller.ramp() is not None and self.support != "contact":
            fail("the ramp follows the landing foot's measured contact force: it needs support: contact",
                 "controller.touchdown_ramp")
        return self

    @model_validator(mode="after")
    def _control_dt(self):
        dt = self.controller.control_dt
        if dt is not None and dt < self.model.timestep * 0.999:
            fail(f"expected at least the timestep {self.model.timestep} s, got {dt}", "controller.control_dt")
        if self.initial.standing is not None:
            if self.support != "contact":
                fail("a standing start needs support: contact", "initial.standing")
            if "phase" in self.initial.model_fields_set:
                fail("a standing start begins before the first step: no phase", "initial.phase")
            e = self.initial.errors
            for k in ("q9", "z_sw", "swing_nx", "swing_ny"):
                if getattr(e, k) != 0.0:
                    fail("a standing start has no q9 error (the two flat feet fix the pelvis' pitch: q9 follows "
                         "theta_ph), and the trailing foot stands flat on the ground", f"initial.errors.{k}")
        return self


# ---------------------------------------------------------------------- units
_UNIT = re.compile(r"^(m/s²|m/s|1/s²|1/s|rad/m|N·m|N|kg|rad|deg|s|m|-)(?:$|[:;, ])|\((m/s²|m/s|1/s²|1/s|N|kg|rad|deg|s|m|-)"
                   r"(?:[;,)][^)]*)?\)")


def key_unit(path: str, schema: type[BaseModel] | None = None) -> str | None:
    """The unit of a dotted scenario key (``disturbances.push.magnitude`` -> ``N``), from its description;
    None when it has none (or the key is not in the schema)."""
    field = field_at(path.split("."), schema or ScenarioFile)
    m = _UNIT.search(field.description or "") if field is not None else None
    if m is None:
        return None
    unit = m.group(1) or m.group(2)
    return None if unit == "-" else unit
