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

import numpy as np

from .contouring import ContouringController


class VelocityTrackingController(ContouringController):
    name = "baseline"

    def command(self, t: float, y: np.ndarray, yd: np.ndarray) -> np.ndarray:
        v = -self.kp * y - self.kd * yd
        # row 0: ẍ_h = s̈_d - Kd (ẋ_h - ṡ_d); y_0 = x_h - s_d has ẏ_0 = ẋ_h - ṡ_d and ÿ_0 = ẍ_h - s̈_d
        v[0] = -self.kd[0] * yd[0]
        # row 1: ȳ_h = y_h - y_st tracks -y_st,nominal: the error is y_h - y_st + y_st,nominal
        ystd = self.gait.y_std
        y_st_nom = -ystd if self.stance == "L" else ystd
        v[1] = -self.kp[1] * (y[1] - self.y_st + y_st_nom) - self.kd[1] * yd[1]
        return v
