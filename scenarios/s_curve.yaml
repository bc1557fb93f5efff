# An S-curve (issue 18, docs/contours.md): two arcs of radius 1.5 m, left then right, joined by a straight
# segment, then straight on; the paper's s_d(t) and initial errors, the hip-yaw biped, the stance foot held.
name: s_curve
description: >
  The contouring controller along an S-curve: straight, a 60 degree arc of radius 1.5 m to the left, a
  straight segment, a 60 degree arc of 1.5 m to the right, straight on; the paper's s_d(t) (0 to 0.6 m/s)
  and initial errors, the stance foot held.
duration: 15.0
support: held
gait: curve            # the family over curvature (docs/contours.md), blended at each touchdown
controller:
  type: contouring
  kp: 841.0
  kd: 58.0
contour:
  type: waypoints
  points: [[0.0, 0.0], [2.0, 0.0], [3.5, 2.598], [5.5, 2.598]]
  fillet: 1.5
s_d:
  type: paper          # 2.3 exp(-0.3 (t + 0.5)) + 0.6 t - 2.2
initial:
  phase: 0.1
  errors:              # as scenarios/paper.yaml
    position: 0.02
    contour: 0.02
    z_h: 0.005
    theta_ph: 0.02
    x_h2sw: 0.01
video:
  fps: 30
  width: 640
  height: 480
