# Walking on the ground alone from the paper's initial errors (issue 10, docs/ground.md; from rest:
# scenarios/ground.yaml): no weld, no mocap body; MuJoCo's flat-foot
# contacts are all that hold the stance foot.  A realistic foot (0.26 x 0.15 m, 0.4 kg; the ankle 5 cm
# behind the sole's centre and 3 cm outside it), mu = 0.8, the gait `ground` (narrow steps of 2-12 cm
# with a lateral sway of the hip, made by `contourwalk gait optimize --config
# controllers/gaits/optimize_ground.yaml`), and the contouring controller with the contact QP (the
# feasible v nearest the PD law's, contourwalk.control.contact_qp).
#
# What differs from the paper scenario, and why (numbers in docs/ground.md):
# - s_d: the paper's form with the final speed 0.4 m/s and the time offset c = 9 s, so that s_d' rises
#   from 0.37 to 0.40 m/s over the run; from rest (the paper's c = 0.5 s) the robot falls in the first
#   1-3 s: a walking pattern in theta moves the centre of pressure between the feet with the sway's
#   lateral acceleration, which scales with the speed squared.
# - initial.phase: 0.0 (the paper: 0.1): with the paper's 2 cm errors the first step then lasts long
#   enough for the QP-limited transient to settle before the first touchdown.
# - initial.errors.y_h2sw: -0.02 (the paper: 0), minus the contour error, so that the swing foot does not
#   start inside the stance foot.
name: ground_errors
description: >
  The contouring controller on a realistic foot on the ground alone: 15 s from the paper's initial
  errors at 0.37-0.40 m/s, with a lateral sway of the hip that the straight line is tracked about.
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
  type: paper
  A: 1.533333
  b: 0.3
  c: 9.0
  v: 0.4
  d: -1.466667
initial:
  phase: 0.0
  errors:
    position: 0.02
    contour: 0.02
    z_h: 0.005
    theta_ph: 0.02
    x_h2sw: 0.01
    y_h2sw: -0.02        # the swing foot where the gait puts it: without it the hip's 2 cm carries the swing
                         # sole 5.6 mm into the stance sole (the feet do not collide in the model)
video:
  fps: 30
  width: 640
  height: 480
