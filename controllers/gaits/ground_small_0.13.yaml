# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_small_0.13
order: 6
theta0: -0.003900000000141179
theta_end: 0.03393100000022759
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.03393100000022759, -0.040243621039675825, -0.066042055607503, -0.05361348876300516, -0.03073964783096217,
    0.008748346535712727, 0.003900000000141179]
  y_h2sw: [-0.11025440181820843, -0.11622170595681518, -0.1194684003355998, -0.12075308624608726, -0.11923497561387227,
    -0.11579473927888476, -0.10974559818179157]
  z_sw: [0.0, 5.487730050742652e-06, 0.04288039268237087, 0.06767713715765528, 0.03943988620095644, 0.001310033202652299,
    0.0]
  z_h: [0.6899151431550388, 0.6898264033332764, 0.688961135442361, 0.6909136493519056, 0.6890771571551304,
    0.6899591416833206, 0.6899151431550388]
robot:
  foot_length: 0.22
  foot_width: 0.12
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
model_hash: 8b07cfd9a3bd2878
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 5.388484797252957e-17, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 0.0, 'A1[x_h2sw]': 1.249000902703301e-16, 'A1[y_h2sw]': 4.163336342344337e-17, 'A1[z_sw]': 2.0834422147805696e-17,
  'A1[z_h]': 3.3306690738754696e-16, 'A1[swing_nx]': 1.0278438888409818e-19, 'A1[swing_ny]': 1.7822422934967983e-37,
  'A1[theta+ - theta0]': 2.0383000842727483e-17, 'A2[thetadot+/thetadot- - 1]': 1.1102230246251565e-16,
  'A3[x_h - s_d]': 1.1102230246251565e-16, 'A3[y_h]': 1.5543122344752192e-15, 'A3[q9]': 0.11523453503024755,
  'A3[theta_rh]': 0.03174027365919108, 'A3[theta_ph]': 3.192990751372036e-16, 'A3[x_h2sw]': 7.771561172376096e-15,
  'A3[y_h2sw]': 1.3322676295501878e-15, 'A3[z_sw]': 1.8337111343247336e-14, 'A3[z_h]': 3.1086244689504383e-15,
  'A3[swing_nx]': 0.007817886027638749, 'A3[swing_ny]': 0.03863560438330604, 'A1-A3 paper rows, exact (max)': 1.8337111343247336e-14,
  eq16.residual: 4.440892098500626e-16, eq16.knee_branch: 1.1472547774719093, touchdown.z_sw(theta*): 0.0,
  touchdown.dz_sw/dtheta(theta*): -0.2077713836757467, liftoff.dz_sw/dtheta(theta0): 0.0008703544792401721,
  impact.normal_impulse: 0.3164339768151667, impact.friction_ratio: 0.5999968397840977, impact.cop_margin: 0.03619920232807735,
  impact.old_stance_vz_min: -0.0030759230769157424, impact.assumptions_hold: 1.0, clearance.mid_step: 0.040566250812488026,
  clearance.z_sw_inside: 9.851562500003027e-05, clearance.profile: 1.00000000003026e-06, knee.min_flexion: 1.1472348435811626,
  joint_limits.min_margin: 0.4677227818633781, decoupling.cond_max: 98.51636284481303, contact.normal_force_min: 344.93558124496775,
  contact.friction_ratio_max: 0.15802194619272383, contact.cop_margin_min: 0.012613517960128731, contact.cop_margin_min_fine: 0.012549339969546505,
  feet.lateral_gap_min: 0.04000000000000001, cost: 53675.026024890205, smoothness.x_h2sw: 0.21447307800480497,
  smoothness.y_h2sw: 0.00520496583045687, smoothness.z_sw: 0.31748212936048537, smoothness.z_h: 5.3087746578428326e-05,
  torque.max_abs: 70.7473594873905, step_length: 0.03783100000036877}
notes: 'gait optimize: SLSQP, 24 iterations, 581 evaluations, 14.6 s; cost = integral of |u|^2 per metre
  at 0.13 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.153846 rad/m (not exactly
  reachable with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0002544018182084397, 0.006243189531351283, 0.008733841608557218, 0.010272891170343731, 0.008472358117492654,
  0.005794739278884748, -0.0002544018182084397]
support: contact
speed: 0.13
