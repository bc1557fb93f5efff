# The ground scenario at a constant 0.45 m/s for pushes (scenarios/sweep_ground_push.yaml, docs/ground.md
# "Stepping to recover"): contacts alone, the realistic foot, the gait family `ground`, the contact QP;
# zero initial errors, starting at the beginning of a step at speed.  controller.stepping moves the
# swing foot's landing point from the capture point's error (contourwalk.control.stepping).
name: ground_push
description: >
  The contouring controller on the ground alone at a constant 0.45 m/s, for push-recovery sweeps.
duration: 8.0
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
s_d:
  type: constant
  v: 0.45
initial:
  phase: 0.0
  errors: {}
video:
  fps: 30
  width: 640
  height: 480
