"""The lateral capture step's law on its own, for the unit tests of contourwalk.control.stepping (test_lateral_step,
test_lateral_outward): a CapturePointStepping with a LateralCapture and the outputs it reads."""

from __future__ import annotations

import numpy as np

from contourwalk.config.names import N_OUTPUTS, Output
from contourwalk.control.stepping import Y_H2SW, CapturePointStepping, LateralCapture

OMEGA = 3.8  # 1/s: the LIP's natural frequency sqrt(g / z_h)


def law(**lateral) -> tuple[CapturePointStepping, np.ndarray]:
    """(the law, its pattern coefficients a) with LateralCapture(**lateral) and a new step started."""
    st = CapturePointStepping(omega=OMEGA, lateral=LateralCapture(**lateral))
    a = np.zeros((2, Y_H2SW + 2, 6))
    st.new_step(a)
    return st, a


def rows(e: float, edot: float) -> tuple[np.ndarray, np.ndarray]:
    """The outputs y, ẏ with the contour row's error e (m) and rate ė (m/s), the rest 0."""
    y, yd = np.zeros(N_OUTPUTS), np.zeros(N_OUTPUTS)
    y[Output.Y_H], yd[Output.Y_H] = e, edot
    return y, yd
