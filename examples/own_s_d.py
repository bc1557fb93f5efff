"""Your own s_d(t): the paper scenario walking a speed profile (speed up to 0.6 m/s, slow to 0.4 m/s), given
as a mapping of scenario keys; then the same with a constant speed.  The s_d forms: docs/scenario.md.

    python examples/own_s_d.py
"""

import contourwalk as cw

profile = {"type": "piecewise", "speeds": [[0.0, 0.3], [1.0, 0.6], [3.0, 0.4]], "blend": 0.8}
for s_d in (profile, {"type": "constant", "v": 0.4}):
    res = cw.run("paper", duration=4.0, s_d=s_d, initial__errors={"position": 0.0, "contour": 0.0})
    log = res.log
    x_h, sd = log["q"][:, 0], log["s_d"][:, 0]  # q[:, 0]: the pelvis x = x_h; s_d: (s_d, ṡ_d, s̈_d)
    err = abs(x_h - sd).max()
    print(f"s_d {s_d['type']:>9}: walked {x_h[-1] - x_h[0]:.2f} m in {res.summary['sim_time']:.1f} s, "
          f"{res.summary['steps']} steps, max |x_h - s_d| {err * 1e6:.0f} µm, {res.summary['stop_reason']}")
