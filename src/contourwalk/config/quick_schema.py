"""``controller.quick_step``: a quick step after a sideways push (contourwalk.control.quick_step, docs/ground.md
"A quick step after a sideways push"); ``controller.two_step``: the landing after a floor step, planned two steps
ahead (contourwalk.control.two_step, docs/ground.md "The landing after a floor step")."""

from __future__ import annotations

from pydantic import Field

from contourwalk.config.validation import Section


class QuickStepSection(Section):
    """A quick step after a sideways push (contourwalk.control.quick_step): with a gait family, while the hip's lateral
    capture point lies beyond the stance sole's edge, the step in progress goes on as a slower member's (shorter)."""

    speed: float = Field(0.3, gt=0.0, le=1.0, description="m/s: the family member whose shorter step is taken")
    margin: float = Field(0.0, ge=-0.07, le=0.1, description="m: beyond the stance sole's outer edge from which a "
                                                              "step is quick (negative: within it)")
    inner: float = Field(0.15, ge=0.03, le=0.5, description="m: beyond the sole's inner edge (towards the swing foot) "
                                                           "from which a step is quick")
    latest: float = Field(0.6, ge=0.0, le=0.9, description="the phase fraction up to which a step may become quick "
                                                          "(the capture point outward)")
    inner_latest: float = Field(0.1, ge=0.0, le=0.9, description="the phase fraction up to which a step may become "
                                                                "quick with the capture point inward")
    restart: bool = Field(True, description="the step after a quick one starts its phase at θ0")


class TwoStepSection(Section):
    """The landing after a floor step, planned two steps ahead (contourwalk.control.two_step): in a stance that starts
    with the CoM's capture point beyond its sole's inner edge, the swing foot lands beyond the capture point by what its
    own stance needs to bring it back inside the floor landing after it.  Acts with the lateral capture step only."""

    inner: float = Field(0.1, ge=0.0, le=0.5, description="m: at the step's start the capture point beyond the stance "
                                                          "sole's inner edge by more than this arms the plan")
    offset: float = Field(0.08, ge=0.0, le=0.5, description="m: and the contour row's capture offset e_y + ė_y/ω beyond "
                                                           "this towards the swing foot")
    margin: float = Field(0.02, ge=-0.05, le=0.1, description="m: how far inside the next floor landing's inner edge "
                                                             "the capture point is to end")
    latest: float = Field(0.1, ge=0.0, le=0.5, description="the phase fraction up to which a step may be armed")
    max_step: float = Field(0.15, gt=0.0, le=0.25, description="m: the largest lateral offset outward it asks")
    speed: float = Field(1.0, gt=0.0, le=10.0, description="m/s: the largest rate of change of its offset (after "
                                                          "its first value)")
    freeze: float = Field(0.9, gt=0.0, le=1.0, description="the phase fraction from which its offset is held")
