# The circle on the ground alone (issue 18, docs/contours.md): scenarios/circle.yaml's contour (R = 2 m, left)
# with the ground issue's foot, gait family and contact QP (scenarios/ground_errors.yaml), no weld.
name: ground_curve
description: >
  The contouring controller along a circle of radius 2 m (left turn) on the ground alone: the realistic
  foot, the ground gait family, the contact QP; the paper's 2 cm initial errors at 0.37-0.40 m/s.
duration: 25.0
support: contact
gait: ground
model:
  foot_length: 0.26
  foot_width: 0.15
  foot_inset: 0.03
  foot_forward: 0.05
  foot_mass: 0.4
controller:
  type: contouring
  kp: 841.0
  kd: 58.0
  wrench_constraint: {cop_margin: 0.01, mu_margin: 0.2, normal_min: 0.2, torsion: 0.05}
contour:
  type: circle
  radius: 2.0
  turn: left
s_d:                   # as scenarios/ground_errors.yaml (0.37 m/s at t = 0, 0.4 m/s on), from s_d(0) = 0
  type: paper
  A: 1.533333
  b: 0.3
  c: 9.0
  v: 0.4
  d: -0.103048          # (ground_errors: -1.466667) so that s_d(0) = 0, the circle's start
initial:
  phase: 0.0
  errors:
    contour: 0.02
    y_h2sw: -0.02        # minus the contour error: the swing foot where the gait puts it, not 10 mm into
                         # the stance foot (the feet do not collide in the model)
video:
  fps: 30
  width: 640
  height: 480
