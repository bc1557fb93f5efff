# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_0.07
order: 6
theta0: -0.0021000000000000003
theta_end: 0.01827099999380174
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.01827099999380174, -0.02167575337851338, -0.051793535931515366, -0.0470043764484718, -0.03126048141731014,
    0.003683058609087176, 0.0021000000000000003]
  y_h2sw: [-0.11016389300461218, -0.1161443511652039, -0.11944034112409199, -0.12079062454451803, -0.11933520005994765,
    -0.1159199613259331, -0.10983610699538782]
  z_sw: [0.0, 6.573395216839208e-06, 0.04282984259508365, 0.0686472925575148, 0.03862151093539755, 0.0016373629350385803,
    0.0]
  z_h: [0.6896678924948315, 0.6896242669135357, 0.6887437195070681, 0.6906476385966941, 0.6888213053937648,
    0.6896557099481746, 0.6896678924948315]
robot:
  foot_length: 0.26
  foot_width: 0.15
  foot_thickness: 0.02
  foot_inset: 0.03
  foot_forward: 0.05
  foot_mass: 0.4
  timestep: 0.001
  contact_solref: [0.002, 2.5]
  contact_solimp: [0.99, 0.999, 0.0005, 0.5, 2.0]
  friction: 0.8
  weld_solref: [0.002, 1.0]
  weld_solimp: [0.9999, 0.9999, 0.001, 0.5, 2.0]
  mass_scale: 1.0
  gravity: 9.81
model_hash: 22160f8359d8f902
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 1.708702623837155e-16, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 2.2117724318704298e-16, 'A1[x_h2sw]': 2.7755575615628914e-17, 'A1[y_h2sw]': 1.942890293094024e-16,
  'A1[z_sw]': 1.9405224767228124e-16, 'A1[z_h]': 5.551115123125783e-16, 'A1[swing_nx]': 1.1117942481760283e-16,
  'A1[swing_ny]': 1.3877787807814454e-17, 'A1[theta+ - theta0]': 1.222980050563649e-16, 'A2[thetadot+/thetadot- - 1]': 1.1102230246251565e-16,
  'A3[x_h - s_d]': 1.1102230246251565e-16, 'A3[y_h]': 3.042011087472929e-14, 'A3[q9]': 0.2629375961238618,
  'A3[theta_rh]': 0.07313189823924893, 'A3[theta_ph]': 7.766738709332235e-16, 'A3[x_h2sw]': 2.349231920106831e-13,
  'A3[y_h2sw]': 2.19824158875781e-14, 'A3[z_sw]': 3.7858843664195785e-13, 'A3[z_h]': 6.4254157550180935e-15,
  'A3[swing_nx]': 0.01108890370500637, 'A3[swing_ny]': 0.06440264051267341, 'A1-A3 paper rows, exact (max)': 3.7858843664195785e-13,
  eq16.residual: 6.661338147750939e-16, eq16.knee_branch: 1.15116425730596, touchdown.z_sw(theta*): 0.0,
  touchdown.dz_sw/dtheta(theta*): -0.4822629037956248, liftoff.dz_sw/dtheta(theta0): 0.0019361038394303531,
  impact.normal_impulse: 0.7317941098321415, impact.friction_ratio: 0.5999986335761658, impact.cop_margin: 0.051224643745430176,
  impact.old_stance_vz_min: -0.005713285710800801, impact.assumptions_hold: 1.0, clearance.mid_step: 0.04069655893889135,
  clearance.z_sw_inside: 9.85156249988125e-05, clearance.profile: 9.999995855616839e-07, knee.min_flexion: 1.1499935133901198,
  joint_limits.min_margin: 0.47895678715009105, decoupling.cond_max: 278.9470457894134, contact.normal_force_min: 344.7969952379836,
  contact.friction_ratio_max: 0.14575088176519804, contact.cop_margin_min: 0.025511292381927425, feet.lateral_gap_min: 0.009999679870696027,
  cost: 98780.26839784104, smoothness.x_h2sw: 0.1672639558445047, smoothness.y_h2sw: 0.00524579602612512,
  smoothness.z_sw: 0.3150573453374165, smoothness.z_h: 4.9393123529294574e-05, torque.max_abs: 69.93198747518204,
  step_length: 0.02037099999380174}
notes: 'gait optimize: SLSQP, 25 iterations, 605 evaluations, 47.2 s; cost = integral of |u|^2 per metre
  at 0.07 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.285714 rad/m (not exactly
  reachable with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.00016389300461218788, 0.006172983153906645, 0.00868792241912005, 0.01028114526954079, 0.008607940111869657,
  0.005919961325933098, -0.00016389300461218788]
support: contact
speed: 0.07
