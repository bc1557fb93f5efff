"""The baseline the paper improves on: velocity tracking without global-position feedback
(the approach of the paper's reference [10]).

Same walking pattern h_c(q) - phi(theta) and swing-foot tilt outputs as the contouring controller,
but

- row 0: the hip's forward *velocity* tracks ṡ_d(t) (relative degree one):
  v_0 = s̈_d - Kd (ẋ_h - ṡ_d), so the position error x_h - s_d is never fed back;
- row 1: the hip's lateral position is held relative to the stance foot, ȳ_h = -y_st,nominal
  (the gait's periodic stance-foot offset), instead of on the line y_h = 0.

The logged y keeps the contouring errors (x_h - s_d, y_h) so that both controllers are compared
on the same numbers.
"""

from __future__ import annotations

from .contouring import ContouringController


class VelocityTrackingController(ContouringController):
    name = "baseline"

    def command_terms(self):
        """Row 0: ẍ_h = s̈_d - Kd (ẋ_h - ṡ_d) (no position feedback: Kp_0 = 0); row 1: the reference
        y_h = y_st - y_st,nominal, set at each step (``set_stance``)."""
        kp, kd, y_ref = super().command_terms()
        kp[0] = 0.0
        return kp, kd, y_ref

    def _new_step(self, stance: str, x_st: float, y_st: float, t: float) -> None:
        super()._new_step(stance, x_st, y_st, t)
        ystd = self.gait.y_std
        self.terms.y_ref[1] = y_st - (-ystd if stance == "L" else ystd)
