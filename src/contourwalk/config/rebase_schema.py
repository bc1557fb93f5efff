"""``controller.rebase``: the lateral swing row re-based at a wide step's touchdown (contourwalk.control.rebase,
docs/ground.md "The swing row re-based after a wide step")."""

from __future__ import annotations

from pydantic import Field

from contourwalk.config.validation import Section


class RebaseSection(Section):
    """The lateral swing row re-based after a wide step (contourwalk.control.rebase): at the first control update after
    a touchdown that the lateral capture step moved outward (after a sideways push on that foot's side), the new swing
    row's Bezier coefficients (eq. 9) are shifted so that its pattern starts where the swing foot is, fading to the
    gait's landing.  Needs controller.stepping with its lateral capture step (without it the gate never opens)."""

    threshold: float = Field(0.025, ge=0.0, le=0.5, description="m: the least |y_h2sw − φ₅| of the new swing row "
                                                               "at the touchdown")
    outward: float = Field(0.01, ge=-1.0, le=0.2, description="m: the least outward Δ_y the lateral capture step "
                                                             "gave the landing (-1: any)")
    sideways: bool = Field(True, description="only after a push the observer felt mostly across the line (|F_y| > "
                                             "|F_x|) on the landing foot's side, within hold")
    push_side: bool = Field(True, description="with sideways: the landing foot on the push's side only")
    stood: bool = Field(True, description="or the new swing foot's own last landing was moved outward (it stands wide)")
    hold: float = Field(4.0, ge=0.0, le=100.0, description="s: the sideways gate holds this long after the last such "
                                                           "update")
    over: float | None = Field(0.02, ge=-0.1, le=0.5, description="m: or at any touchdown with the capture point "
                               "this far beyond the old stance sole's outer edge (on the push's side); null: not so")
    carry: float = Field(0.0, ge=0.0, le=1.0, description="the share of the error kept to the landing (0: faded to "
                                                          "the gait's landing; 1: the whole row shifted)")
