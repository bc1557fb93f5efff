# A circle of radius 2 m, turning left, at a constant 0.4 m/s (issue 18, docs/contours.md): the paper's
# controller along a curved contour, on the hip-yaw biped (no robot named: a curved contour uses it),
# the stance foot held as in the paper.  2 cm initial contour error.
name: circle
description: >
  The contouring controller along a circle of radius 2 m (left turn) at 0.4 m/s, the stance foot held:
  from a 2 cm contour error the hip must converge onto the circle and to s_d(t) along it.
duration: 25.0
support: held
gait: curve            # the family over curvature (docs/contours.md), blended at each touchdown
controller:
  type: contouring
  kp: 841.0
  kd: 58.0
contour:
  type: circle
  radius: 2.0
  turn: left
s_d:
  type: constant
  v: 0.4
  s0: 0.0
initial:
  phase: 0.1
  errors:
    contour: 0.02      # r_c: 2 cm off the circle
video:
  fps: 30
  width: 640
  height: 480
