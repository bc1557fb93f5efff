"""``controller.feet_apart``: the soles' floor under the swing foot's lateral reference (contourwalk.control.feet_apart,
docs/ground.md "The soles kept apart")."""

from __future__ import annotations

from pydantic import Field

from contourwalk.config.validation import Section


class FeetApartSection(Section):
    """The swing sole kept off the stance sole (contourwalk.control.feet_apart): the lateral swing row's reference
    never closer to the stance foot than where the soles' inner edges are ``gap`` apart, in the world."""

    gap: float = Field(0.004, ge=0.0, le=0.05, description="m: the least distance between the soles' inner edges "
                                                          "that the swing foot's reference keeps")
    band: float = Field(0.004, gt=0.0, le=0.05, description="m: the floor's smoothing; beyond gap + band from the "
                                                           "stance sole the reference is the pattern's")
    smooth: bool = Field(False, description="the C² floor (the reference's acceleration continuous across the band, "
                                            "its jerk bounded) instead of the C¹ one (a step in it at the band's "
                                            "edges)")
    wide: float | None = Field(None, gt=0.0, le=0.05, description="m: the band of a step that starts with the hip "
                                                                 "off the line by more than engage, or within hold "
                                                                 "steps of a sideways push felt by the observer: the "
                                                                 "floor met over more room; none: band always")
    engage: float = Field(0.02, gt=0.0, le=1.0, description="m: |y_h - sigma| at a step's start beyond which its band "
                                                           "is wide")
    hold: int = Field(15, ge=0, le=1000, description="steps: a step begun within this many steps of the observer "
                                                    "feeling a sideways force (|F_y| > |F_x|) is wide")
