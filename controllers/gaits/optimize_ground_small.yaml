# Settings of `contourwalk gait optimize` for the ground family on a smaller foot, 0.22 x 0.12 m (issue 16's aim):
#   contourwalk gait optimize --config controllers/gaits/optimize_ground_small.yaml --out controllers/gaits/ground_small.yaml
# The same settings as optimize_ground.yaml (read its comments) but the foot: 0.22 x 0.12 m instead of 0.26 x 0.15 m,
# the ankle still 5 cm behind the sole's centre and 3 cm outside it.  Every member converges with no violation
# (15 s for the 0.4 m/s gait, about 2 min for the family; docs/ground.md "A smaller foot").
name: ground_small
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
model: {foot_length: 0.22, foot_width: 0.12, foot_inset: 0.03, foot_forward: 0.05, foot_mass: 0.4}
