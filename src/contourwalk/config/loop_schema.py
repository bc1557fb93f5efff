"""The hybrid loop's settings in a scenario: when a step ends (``guard:``, the touchdown guard of
contourwalk.hybrid.guard) and when a run must stop (``faults:``, the fault monitor of contourwalk.hybrid.faults).
The loop reads these sections themselves; their defaults are the values every shipped scenario runs with."""

from __future__ import annotations

from pydantic import Field

from contourwalk.config.validation import Section


class GuardSection(Section):
    """The touchdown guard (eq. 3 read from MuJoCo's contacts): when the swing foot's step ends."""

    touchdown_force: float = Field(20.0, gt=0, le=1e4, description="N: normal contact force on the swing foot that, "
                                   "with the sole moving down (eq. 3), is a touchdown (about 5 % of the weight); "
                                   "lighter touches are scuffs")
    contact_force_min: float = Field(1.0, gt=0, le=1e4, description="N: past theta* any contact this firm is a "
                                                                     "touchdown (a gentle, late landing)")
    min_step_fraction: float = Field(0.5, ge=0, lt=1.0, description="a touchdown counts only past this fraction of "
                                                                    "the step's phase (-)")
    lift_height: float = Field(0.002, gt=0, le=0.1, description="m: the swing sole this high without contact force "
                                                                "has lifted off")
    settle_max: float = Field(0.03, ge=0, le=0.5, description="s: contacts alone: MuJoCo's q̇⁺ is read at the landing "
                                                              "foot's slowest moment, at most this late")


class FaultsSection(Section):
    """The fault monitor: a run that falls, diverges or loses its decoupling stops with that stop_reason."""

    fall_height: float = Field(0.45, ge=0, description="m: the pelvis below this is a fall")
    fall_tilt: float = Field(1.0, gt=0, le=3.15, description="rad: the trunk tilted beyond this is a fall")
    hip_height: float = Field(0.3, ge=0, description="m: a hip joint below this is a fall")
    max_speed: float = Field(50.0, gt=0, description="rad/s or m/s: any |q̇| beyond this is divergence")
    condition_max: float = Field(1e3, gt=1, description="cond([J_st; J_y]) beyond this stops the run "
                                                        "(singular_decoupling; walking: 33-49) (-)")
    condition_every: int = Field(50, ge=1, le=10_000, description="check the condition number every this many "
                                 "control updates, at every one above a tenth of condition_max (-)")
