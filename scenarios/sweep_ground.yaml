# `contourwalk sweep --config scenarios/sweep_ground.yaml`: the largest initial contour and position
# errors from which the ground scenario (scenarios/ground.yaml: contacts alone, realistic foot) still
# walks back to the line and to s_d(t).  The walking-pattern errors stay the paper's; 6 s per run.
# Writes runs/sweeps/ground/{results.csv, summary.json, success.png}.
name: ground
base: ground_errors
duration: 6.0
set:
  initial.errors.y_h2sw: 0.0   # the paper's pattern errors (ground_errors' -0.02 follows its 2 cm only): the swing
                               # foot moves with the hip, so from 2 cm of contour error the feet start through
                               # each other (results.csv's feet_gap_min; they do not collide in the model)
sample: grid
parameters:
  initial.errors.contour: {values: [0.0, 0.01, 0.02, 0.03, 0.04, 0.05]}    # m
  initial.errors.position: {values: [0.0, 0.01, 0.02, 0.03, 0.04, 0.05]}   # m
success:
  contour_error: 0.002     # max |y_h - sigma| over the last second (m)
  position_error: 0.002    # max |x_h - s_d| over the last second (m)
  window: 1.0
plot: {x: initial.errors.position, y: initial.errors.contour}
