"""``controller.quick_step``: a quick step after a sideways push (contourwalk.control.quick_step, docs/ground.md
"A quick step after a sideways push")."""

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
