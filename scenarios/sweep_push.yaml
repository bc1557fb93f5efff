# `contourwalk sweep --config scenarios/sweep_push.yaml`: where does a lateral push on the trunk
# stop the contouring controller from walking back to the line?  Push magnitude against push time
# over the walk of scenarios/compare.yaml (soft contour gain, see there), one push to the left,
# 5 s per run.  Writes runs/sweeps/push/{results.csv, summary.json, success.png}.
name: push
base: compare.yaml
duration: 5.0
set:
  disturbances.push: {magnitude: 100, direction_deg: 90, start: 2.0, duration: 0.2}
sample: grid
parameters:
  disturbances.push.magnitude: {linspace: [0, 400, 9]}     # N
  disturbances.push.start: {linspace: [2.0, 3.0, 6]}       # s
success:
  contour_error: 0.01      # max |y_h| over the last second (m)
  position_error: 0.01     # max |x_h - s_d| over the last second (m)
  window: 1.0
plot: {x: disturbances.push.start, y: disturbances.push.magnitude}
