# Settings of `contourwalk gait optimize` (and the bounds `contourwalk gait check` holds a gait to).
# Every key is optional; the values here are the defaults that made controllers/gaits/default.yaml.
# See docs/gait.md for the cost, the constraints and what they mean.  Units: m, rad, s, N.
name: default
order: 6                  # Bezier order M (eq. 9); >= 4 (a_0, a_1, a_{M-1}, a_M are eliminated)
y_std: -0.15              # phi_5(theta*) (m): the landing foot under its hip joint, y_std = -w/2 (docs/gait.md)
grid: 13                  # phase samples per step for torques, ground wrench and joint limits
nominal_speed: 0.6        # m/s: the speed of the cost
speeds: [0.0, 0.7]        # m/s: s_d' range the ground-contact constraints must hold over
accelerations: [0.0, 0.18]  # m/s^2: s_d'' range (the paper's s_d(t) has 0 .. 0.18)
support: held             # held: stance CoP reported only; contact: CoP inside the sole is a constraint
bounds:                   # [low, high] of the decision variables
  theta_end: [0.08, 0.25]     # theta* (m)
  theta0: [-0.25, -0.08]      # theta_0 = -x_h2sw(theta*) (m)
  z_h: [0.60, 0.78]           # hip height at touchdown (m)
  touchdown_slope: [-0.5, -0.05]  # dz_sw/dtheta(theta*) (m/m): touchdown with a downward velocity (eq. 3)
  hip_slope: [-1.0, 1.0]      # dz_h/dtheta(theta*) (m/m)
  step_length: [0.25, 0.40]   # theta* - theta_0 (m); a constraint
constraints:
  clearance: 0.04         # m: z_sw >= clearance (4 s (1 - s))^2 over the step (>= 0.04 at mid-step)
  knee_min: 0.2           # rad: knee flexion at least this (no hyperextension; decoupling well conditioned)
  joint_margin: 0.05      # rad: from the MJCF joint ranges
  normal_force_min: 0.2   # fraction of the robot's weight, over the speed x acceleration box
  mu_margin: 0.2          # friction ratio <= mu - mu_margin (stance wrench and impact impulse)
  cop_min: 0.0            # m: CoP margin inside the sole (support: contact only)
  bounded_max: 0.005      # rad/m: |A3[theta_rh]| per unit pre-impact thetadot (not exactly reachable)
  equality_tol: 1.0e-8    # A1, A2, the exact A3 rows, eq. (16), z_sw(theta*)
  condition_max: 1.0e+6   # cond([J_st; J_y]) along the step
smoothness:               # 1/m^2: weights of sum_r w_r int_0^1 (d^2 phi_r/ds^2)^2 ds added to the cost
  x_h2sw: 0.0
  y_h2sw: 10.0             # keeps the swing foot near its hip's plane (less lateral swing-leg reaction)
  z_sw: 0.0
  z_h: 10.0               # keeps the hip height from rippling (torque-optimal ripples load the stance leg)
initial:                  # the initial guess (docs/gait.md)
  theta_end: 0.15
  theta0: -0.15
  z_h: 0.74
  clearance: 0.06
  touchdown_slope: -0.1
solver:                   # scipy.optimize.minimize(method="SLSQP")
  maxiter: 100
  ftol: 1.0e-7
  fd_step: 1.0e-7         # forward-difference step of the gradients
model: {}                 # contourwalk.model.biped.ModelParams overrides (foot_length, foot_inset, ...)
