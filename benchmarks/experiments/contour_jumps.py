"""Per-row output-rate jumps at the touchdowns (closed loop, held), per unit hip speed: the straight line
against circles, for the hip-yaw biped with the straight-line gait in the path frame."""
import sys

import numpy as np

from contourwalk.app.runner import run_scenario
from contourwalk.app.scenario import load_scenario
from contourwalk.control.contour_outputs import OUTPUT_NAMES_YAW

GAIT = sys.argv[1] if len(sys.argv) > 1 else "default"  # the straight gait (docs/contours.md), or: curve
cases = [("line", {"contour": {"type": "line"}, "model.robot": "yaw"})] + [
    (f"R={R}", {"contour": {"type": "circle", "radius": R, "turn": "left"}}) for R in (4.0, 2.0, 1.0)]
res = {}
for name, ov in cases:
    scn = load_scenario("circle", gait=GAIT, **{k.replace(".", "__"): v for k, v in ov.items()})
    r = run_scenario(scn, duration=12.0, write=False, video=False, progress=False)
    log = r.log
    t, yd = log["time"], log["ydot"]
    jumps = []
    for ti in r.summary["impact_times"]:
        if ti < 3.0:
            continue
        i = int(np.searchsorted(t, ti))
        pre, post = yd[i - 2], yd[i + 3]  # ẏ before the touchdown row and once the weld holds the foot
        speed = max(abs(log["ydot"][i - 2, 0] + log["s_d"][i - 2, 1]), 1e-9)
        jumps.append((post - pre) / speed)
    res[name] = np.mean(np.abs(jumps), axis=0)
    print(name, r.summary["contour_error_max_last_5s"] * 1e3, r.summary["position_error_max_last_5s"] * 1e3,
          file=sys.stderr)
print("| row | " + " | ".join(res) + " |")
print("|---|" + "---|" * len(res))
for k, n in enumerate(OUTPUT_NAMES_YAW):
    print(f"| {n} | " + " | ".join(f"{res[c][k]:.2e}" for c in res) + " |")
