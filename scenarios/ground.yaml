# Walking on the ground alone (issue 10, docs/ground.md): no weld, no mocap body; MuJoCo's flat-foot
# contacts are all that hold the stance foot.  A realistic foot (0.26 x 0.15 m, 0.4 kg; the ankle 5 cm
# behind the sole's centre and 3 cm outside it), mu = 0.8, the gait `ground` (narrow steps of 2-18 cm
# with a lateral sway of the hip, made by `contourwalk gait optimize --config
# controllers/gaits/optimize_ground.yaml`), and the contouring controller with the contact QP (the
# feasible v nearest the PD law's, contourwalk.control.contact_qp).  The gait `ground` is a family of gaits
# made for 0.07-0.6 m/s with the same step time (0.3 s), blended by speed once per step.
#
# The paper's scenario (scenarios/paper.yaml) on the ground: its s_d, its initial errors, 15 s.  What differs,
# and why (numbers in docs/ground.md):
# - initial.standing: the robot starts standing on both feet (the first step's theta0 feet), in a
#   double-support domain: the hip's rows absorb the 2 cm errors (their own pole, 8/s: the soles reach
#   0.15 m, the paper's Kp = 841 would ask for a centre of pressure 1.4 m away), the weight shifts onto the
#   left foot, and the trailing foot's lift-off starts the paper's single support at 0.77 s.
# - initial.errors: the paper's, with theta_ph's 0.02 rad carried by the trunk joint (two flat feet fix
#   the pelvis' pitch), x_h2sw's 1 cm by the trailing foot's place.
name: ground
description: >
  The contouring controller on a realistic foot on the ground alone: 15 s along the paper's s_d(t)
  from rest to 0.6 m/s, with a lateral sway of the hip that the straight line is tracked about.
duration: 15.0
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
  type: paper          # the paper's s_d(t) = 2.3 exp(-0.3 (t + 0.5)) + 0.6 t - 2.2: from rest to 0.6 m/s
initial:
  standing: {lift_off: 0.8, window: 0.1, pole: 8.0}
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
