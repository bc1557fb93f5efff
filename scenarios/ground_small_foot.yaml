# The paper's scenario on the ground (scenarios/ground.yaml: its s_d from rest to 0.6 m/s, its initial
# errors, a standing start, 15 s) on a smaller foot: 0.22 x 0.12 m instead of 0.26 x 0.15 m (issue 16's aim).
# What differs from ground.yaml, and why (numbers in docs/ground.md, "A smaller foot"):
# - gait: ground_small, the ground family re-made for this foot (controllers/gaits/optimize_ground_small.yaml);
# - initial.standing.lift_off: 1.0 s instead of 0.8 s.  To move the hip onto the first stance foot the
#   centre of pressure first goes towards the trailing foot, and the stance foot carries only 43-51 N
#   (its 20 N sideways); with 0.8 s it then stands on its edge for single milliseconds (its CoP 0.34 mm
#   outside the sole at 0.49-0.57 s); with 1.0 s it keeps 55 N and stays inside (by 0.09 mm).
name: ground_small_foot
description: >
  The paper's scenario on the ground (scenarios/ground.yaml) on a smaller foot, 0.22 x 0.12 m, with the
  gait family made for it (ground_small) and a longer double support (lift-off at 1.0 s).
duration: 15.0
support: contact
gait: ground_small
model:
  foot_length: 0.22
  foot_width: 0.12
  foot_inset: 0.03
  foot_forward: 0.05
  foot_mass: 0.4
controller:
  type: contouring
  kp: 841.0
  kd: 58.0
  wrench_constraint: {cop_margin: 0.01, mu_margin: 0.2, normal_min: 0.2, torsion: 0.05}
s_d:
  type: paper          # the paper's s_d(t) = 2.3 exp(-0.3 (t + 0.5)) + 0.6 t - 2.2: from rest to 0.6 m/s
initial:
  standing: {lift_off: 1.0, window: 0.1, pole: 8.0}
  errors:              # the paper's (scenarios/paper.yaml)
    position: 0.02
    contour: 0.02
    z_h: 0.005
    theta_ph: 0.02
    x_h2sw: 0.01
video:
  fps: 30
  width: 640
  height: 480
