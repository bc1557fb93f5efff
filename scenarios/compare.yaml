# `contourwalk compare`: the paper's contouring controller beside the velocity-tracking baseline
# (controllers/baseline.py, the approach of the paper's ref. [10]) on the same walk and the same two
# pushes: to the left at 3.3 s, then forwards at 5.1 s.  The controller type below is replaced by
# each of the two in turn.
#
# Gains: the paper's (Kp = 841, Kd = 58, a double pole at -29 rad/s) on every output but the contour
# error y_h, which gets Kp = 36, Kd = 12 (a double pole at -6 rad/s).  With the stance foot held and
# every joint actuated, the paper's gain makes the hip so stiff that a push of 100 N moves it by less
# than a millimetre and the next foot lands where it would have anyway; the softer gain lets the push
# move the hip and so where the next foot lands, which is what the baseline then keeps.  (A softer
# gain on x_h - s_d too makes this gait's touchdowns diverge; with the paper's, a forward push of
# 200 N moves the hip by about a millimetre.)
name: compare
description: >
  Contouring controller and velocity-tracking baseline, lateral and forward push.
duration: 8.0
support: held
gait: handmade
controller:
  type: contouring
  kp: [841, 36, 841, 841, 841, 841, 841, 841, 841, 841, 841]
  kd: [58, 12, 58, 58, 58, 58, 58, 58, 58, 58, 58]
s_d:
  type: paper
initial:
  phase: 0.1
disturbances:
  push:
    - {magnitude: 120, direction_deg: 90, start: 3.3, duration: 0.2}   # lateral, to the left (+Y_w)
    - {magnitude: 200, direction_deg: 0, start: 5.1, duration: 0.2}    # forward (+X_w)
