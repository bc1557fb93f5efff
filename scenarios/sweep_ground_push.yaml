# `contourwalk sweep --config scenarios/sweep_ground_push.yaml`: pushes on the trunk while walking on the
# ground alone (scenarios/ground_push.yaml: contacts alone, a constant 0.45 m/s, the disturbance observer
# on), with and without stepping to recover (controller.stepping with the lateral capture step, docs/ground.md).  One 0.1 s push per
# run, in four directions (0 forward, 90 left, 180 backward, 270 right), at 5 times across one step (0.3 s), of 2-30 N·s
# (magnitude x 0.1 s).  A run succeeds when it does not fall and its contour and position errors are
# within 2 mm over [7.25, 7.45] s, i.e. 4.0-4.45 s after the push, and its soles never pass through each other.  Writes
# runs/sweeps/ground_push/{results.csv, summary.json, success.png}; the boundary per direction:
# `python -m contourwalk.app.push_boundary runs/sweeps/ground_push/results.csv`.
name: ground_push
base: ground_push
duration: 7.45
set:
  disturbances.push: {magnitude: 100, direction_deg: 90, start: 3.0, duration: 0.1}
  controller.disturbance_observer: true   # the push in the controller's model (docs/ground.md); false: without it
  controller.catch_up: {position: 0.1, contour: 0.1, ahead: 0.05}  # x_h - s_d and y_h - sigma closed at <= 0.1 m/s, x_h - s_d at 0.05 while ahead (docs/ground.md)
  controller.touchdown_ramp: true         # the ankles' torques follow the landing foot's built load (docs/ground.md)
  controller.recovery: true               # a recovery step (the swing on a clock) after a backward push (docs/ground.md)
  controller.feet_apart: {smooth: true, wide: 0.01, engage: 1.0}  # the swing sole's reference never within 4 mm of the stance sole, met smoothly, over 10 mm after a sideways push (docs/ground.md)
  controller.ankle_slew: true             # the stance ankles' torques move <= 5 N·m per ms after a push's onset (docs/ground.md)
  controller.speed_gait: true             # a touchdown with the hip > 0.1 m/s ahead of ṡ_d steps with the family's member for its speed (docs/ground.md)
  controller.edge: true                   # after a sideways push the stance sole's CoP may reach the pushed edge while the foot lies flat (docs/ground.md)
  controller.rebase: true                 # after a wide step's touchdown the lateral swing row starts where the foot is (docs/ground.md)
  controller.two_step: true               # after a floor step the landing on the push's side planned two steps ahead (docs/ground.md)
  controller.settled_return: {give_way: 10, capture: 0.05}  # the contour row's return at 0.2 m/s once settled (docs/ground.md)
sample: grid
parameters:
  controller.stepping: {values: [false, {lateral: true}]}  # the 8 cm law along, the lateral capture step sideways
  disturbances.push.direction_deg: {values: [0, 90, 180, 270]}
  disturbances.push.start: {linspace: [3.0, 3.24, 5]}                          # s: one step
  disturbances.push.magnitude: {values: [20, 40, 60, 80, 100, 150, 200, 300]}  # N: 2-30 N·s
success:
  contour_error: 0.002     # max |y_h - sigma| over the window (m)
  position_error: 0.002    # max |x_h - s_d| over the window (m)
  window: 0.2
  feet_gap: 0.0            # m: a run whose feet pass through each other (the model lets them) fails
plot: {x: disturbances.push.start, y: disturbances.push.magnitude}
