"""``controller.edge``: the contact QP's CoP bound on the pushed edge of the stance sole after a sideways push
(contourwalk.control.edge, docs/ground.md "The CoP bound on the pushed edge")."""

from __future__ import annotations

from pydantic import Field

from contourwalk.config.validation import Section


class EdgeSection(Section):
    """The CoP bound on the pushed edge (contourwalk.control.edge, docs/ground.md): from the first control update at
    which the disturbance observer feels a force mostly across the line (|F_y| > |F_x|) until ``hold`` after the
    last, the stance sole's CoP bound on the push's side is ``margin`` inside its edge instead of
    wrench_constraint.cop_margin (the other bounds unchanged), back towards cop_margin as the foot rolls onto it."""

    margin: float = Field(0.0, ge=0.0, le=0.05, description="m: the CoP stays this far inside the pushed edge")
    hold: float = Field(2.0, ge=0.0, le=100.0, description="s: and until this long after the observer last felt "
                                                           "a sideways force")
    roll: float | None = Field(0.005, gt=0.0, le=0.5, description="rad: the bound goes back towards cop_margin as the "
                               "stance foot rolls onto that edge, all the way at this roll; null: it stays at margin")
