"""The names of the controller's outputs y (eq. 11 + the swing foot's tilt), in their order: the one list
that the outputs, the log, the scenario keys and the gait files use."""

from __future__ import annotations

OUTPUT_NAMES = ("x_h - s_d", "y_h", "q9", "theta_rh", "theta_ph", "x_h2sw", "y_h2sw", "z_sw", "z_h",
                "swing_nx", "swing_ny")
PATTERN_NAMES = OUTPUT_NAMES[2:9]  # h_c of eq. (8): the rows of the walking pattern phi
OUTPUT_UNITS = ("m", "m", "rad", "rad", "rad", "m", "m", "m", "m", "-", "-")  # of the 11 outputs y
# the 11 outputs y as scenario keys (initial.errors): the first two by their meaning
ERROR_KEYS = ("position", "contour") + OUTPUT_NAMES[2:]
