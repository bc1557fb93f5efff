"""The names of the controller's outputs y (eq. 11 + the swing foot's tilt), in their order: the one list
that the outputs, the log, the scenario keys and the gait files use."""

from __future__ import annotations

from enum import IntEnum


class Output(IntEnum):
    """The rows of y (and of ẏ, v, ÿ in log.npz, and of controller.kp / kd), named once."""

    X_H = 0  # x_h - s_d(t) (m)
    Y_H = 1  # y_h - sigma(theta) (m), the contour error
    Q9 = 2  # the trunk joint (rad)            h_c(q) - phi(theta), eq. (8)-(9): rows Q9 .. Z_H
    THETA_RH = 3  # hip roll (rad)
    THETA_PH = 4  # trunk pitch (rad)
    X_H2SW = 5  # swing sole - H, x (m)
    Y_H2SW = 6  # swing sole - H, y (m)
    Z_SW = 7  # swing sole height (m)
    Z_H = 8  # hip height (m)
    SWING_NX = 9  # the swing sole's normal, x (-)
    SWING_NY = 10  # and y (-)


OUTPUT_NAMES = ("x_h - s_d", "y_h", "q9", "theta_rh", "theta_ph", "x_h2sw", "y_h2sw", "z_sw", "z_h",
                "swing_nx", "swing_ny")  # in Output's order
N_OUTPUTS = len(Output)
PATTERN_ROWS = tuple(range(Output.Q9, Output.Z_H + 1))  # h_c of eq. (8): the rows of h_c(q) - phi(theta)
PATTERN_NAMES = OUTPUT_NAMES[Output.Q9:Output.Z_H + 1]  # the rows of the walking pattern phi
PATTERN_FIRST = Output.Y_H  # the compiled pattern's rows [sigma, phi_1 .. phi_7] are the outputs Y_H .. Z_H
TILT_ROWS = (Output.SWING_NX, Output.SWING_NY)
OUTPUT_UNITS = ("m", "m", "rad", "rad", "rad", "m", "m", "m", "m", "-", "-")  # of the 11 outputs y
# the 11 outputs y as scenario keys (initial.errors): the first two by their meaning
ERROR_KEYS = ("position", "contour") + OUTPUT_NAMES[2:]
