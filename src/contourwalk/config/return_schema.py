"""The contouring controller's keys for a sideways push and the return to the line after it (docs/ground.md): the
contour row's catch-up rate raised once the hip follows its return (``controller.settled_return``,
contourwalk.control.settled_return) and the hip's roll and height given way first (``controller.hip_strategy``,
contourwalk.control.hip_strategy)."""

from __future__ import annotations

from pydantic import Field

from contourwalk.config.validation import Section


class SettledReturnSection(Section):
    """The return to the line, faster once settled (contourwalk.control.settled_return, docs/ground.md): after a
    push, once the hip has followed the contour row's catch-up (controller.catch_up.contour, c₀) for ``hold``, that
    row's rate rises towards ``rate`` at ``slew``, and falls back to c₀ at the first update it does not (and near
    the line, √(2 brake |e_y|))."""

    rate: float = Field(0.2, gt=0.0, le=2.0, description="m/s: the contour row's catch-up rate once settled")
    capture: float = Field(0.02, gt=0.0, le=0.2, description="m: settled while |ė_y - ė*|/ω, the capture point's "
                                                             "run from the catch-up's rate target, is within this")
    engage: float = Field(0.02, gt=0.0, le=1.0, description="m: and |e_y| beyond this (the row returning at all)")
    give_way: float = Field(1.0, ge=0.0, le=1e4, description="m/s²: and the contact QP's |v - v_PD| on the contour "
                                                            "row within this (the CoP with room)")
    hold: float = Field(0.6, ge=0.0, le=10.0, description="s: settled at every update for this long before it rises")
    slew: float = Field(0.25, gt=0.0, le=100.0, description="m/s²: the rate's rate of change, up and down")
    brake: float = Field(0.3, gt=0.0, le=100.0, description="m/s²: near the line the rate is at most "
                                                            "√(2 brake |e_y|) (not below c₀)")


class HipStrategySection(Section):
    """The hip's roll and height after a sideways push (contourwalk.control.hip_strategy, docs/ground.md): while the
    hip moves sideways faster than the contour row's catch-up asks (by more than ``trigger`` of capture point) and
    ``hold`` after, the contact QP's weights of the hip-roll row θ_rh and the hip-height row z_h are ``roll`` and
    ``height`` (the gait's: 30), so that they give way before the contour row (1)."""

    roll: float = Field(1.0, gt=0.0, le=1e4, description="the contact QP's weight of θ_rh while it acts")
    height: float = Field(1.0, gt=0.0, le=1e4, description="the contact QP's weight of z_h while it acts")
    trigger: float = Field(0.03, gt=0.0, le=0.5, description="m: |ė_y - ė*|/ω, the capture point's run from the "
                                                             "catch-up's rate, beyond which it acts")
    hold: float = Field(2.0, ge=0.0, le=100.0, description="s: and until this long after it last was")
    ramp: float = Field(0.5, ge=0.0, le=10.0, description="s: then back to the gait's weight over this time "
                                                          "(geometrically)")
