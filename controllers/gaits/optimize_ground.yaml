# Settings of `contourwalk gait optimize` for walking on the ground alone (support: contact, docs/ground.md):
#   contourwalk gait optimize --config controllers/gaits/optimize_ground.yaml --out controllers/gaits/ground.yaml
# (a gait family: ground.yaml lists the members ground_<speed>.yaml, one per speed, blended by speed)
# A realistic foot (0.26 x 0.15 m, 0.4 kg, the ankle 5 cm behind the sole's centre and 3 cm outside it),
# narrow steps (the landing foot 0.11 m from the line, 1 cm between the soles' edges) and a lateral
# sway sigma(theta) of the hip; the ground wrench the model needs keeps its centre of pressure 1 cm
# inside the sole, its friction ratio below mu - 0.2 and its normal force above 20 % of the weight over
# 0.37-0.43 m/s.  The optimization starts at 0.3 m/s (it converges from the initial guess there) and
# continues to 0.4 m/s.  Keys: docs/scenario.md.
name: ground
order: 6
support: contact
sway: true
y_land: -0.11
feet_gap_min: 0.005
lift_tol: 0.001
grid: 13
nominal_speed: 0.4
speeds: [0.37, 0.43]
accelerations: [0.0, 0.05]
continuation: [0.3]
# the family (controllers/gaits/ground.yaml lists the members ground_<speed>.yaml): the 0.4 m/s gait above,
# then members for other speeds with the step time kept (step length 0.3 s x speed, at least 2 cm), each
# from the member nearest in speed.  The 0.5 and 0.6 m/s members end 0.8 and 0.6 mm short of the CoP bound
# on gait check's finer phase grid (docs/ground.md), so this command exits 1 naming them.
family: [0.5, 0.6, 0.3, 0.2, 0.13, 0.07]
step_time: 0.3
step_min: 0.02
bounds:
  theta_end: [0.03, 0.13]
  theta0: [-0.2, -0.05]
  z_h: [0.60, 0.78]
  touchdown_slope: [-0.5, -0.05]
  hip_slope: [-1.0, 1.0]
  step_length: [0.12, 0.15]
constraints:
  cop_min: 0.01
  mu_margin: 0.2
  normal_force_min: 0.2
  bounded_max: 0.05
initial:
  theta_end: 0.08
  theta0: -0.07
  z_h: 0.72
  clearance: 0.06
  touchdown_slope: -0.2
solver: {maxiter: 100}
model: {foot_length: 0.26, foot_width: 0.15, foot_inset: 0.03, foot_forward: 0.05, foot_mass: 0.4}
