"""Gain study: the paper scenario's first step with three PD gains (Kd = 2 sqrt(Kp), a double pole at
-Kd/2), against the decay rate fitted to the outputs.

    python examples/gain_study.py
"""

import math

import contourwalk as cw

for kp in (400.0, 841.0, 1600.0):
    kd = 2 * math.sqrt(kp)
    res = cw.run("paper", duration=1.0, controller__kp=kp, controller__kd=kd)
    s = res.summary
    y_h = res.log["y"][:, 1]  # column 1 of y: the contour error y_h (m)
    t = res.log["time"]
    print(f"Kp {kp:6.0f}, Kd {kd:4.0f}: designed pole {s['designed_pole']:6.1f} 1/s, fitted decay rate "
          f"{s['output_decay_rate']:5.1f} 1/s, |y_h| below 1 mm after {t[abs(y_h) < 1e-3][0]:.3f} s, "
          f"{s['stop_reason']}")
