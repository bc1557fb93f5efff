# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_small_0.30
order: 6
theta0: -0.021987937888516388
theta_end: 0.06531306211147388
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.06531306211147388, -0.07987059831184863, -0.09550016230310293, -0.06356517327144316, -0.017499412997527792,
    0.03504928588335449, 0.021987937888516388]
  y_h2sw: [-0.11057616547511473, -0.11630200644573294, -0.11930010652502336, -0.12032923034598667, -0.11867651323483479,
    -0.11523240616710381, -0.10942383452488527]
  z_sw: [0.0, 5.374933313304066e-06, 0.04290013622176773, 0.06671403247876617, 0.039912898294694146, 0.0012807763776949597,
    0.0]
  z_h: [0.6907630516273977, 0.6905377634539347, 0.6896569932256766, 0.6917009952370838, 0.6899188045759068,
    0.6909434770044999, 0.6907630516273977]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 4.83554168928535e-17, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0, 'A1[theta_ph]': 0.0,
  'A1[x_h2sw]': 2.7755575615628914e-17, 'A1[y_h2sw]': 1.3877787807814457e-17, 'A1[z_sw]': 1.3875096368087376e-16,
  'A1[z_h]': 1.1102230246251565e-16, 'A1[swing_nx]': 1.0182590580318711e-19, 'A1[swing_ny]': 1.765636956548422e-37,
  'A1[theta+ - theta0]': 7.28583859910259e-17, 'A2[thetadot+/thetadot- - 1]': 0.0, 'A3[x_h - s_d]': 0.0,
  'A3[y_h]': 9.992007221626409e-16, 'A3[q9]': 0.0512776432132383, 'A3[theta_rh]': 0.013948586779612174,
  'A3[theta_ph]': 3.474284255411009e-17, 'A3[x_h2sw]': 6.661338147750939e-16, 'A3[y_h2sw]': 6.661338147750939e-16,
  'A3[z_sw]': 1.2296695779678846e-14, 'A3[z_h]': 2.194425197110661e-15, 'A3[swing_nx]': 0.003412960585128133,
  'A3[swing_ny]': 0.01663291909380682, 'A1-A3 paper rows, exact (max)': 1.2296695779678846e-14, eq16.residual: 1.1102230246251565e-16,
  eq16.knee_branch: 1.1327211313441847, touchdown.z_sw(theta*): 0.0, touchdown.dz_sw/dtheta(theta*): -0.08802485957973695,
  liftoff.dz_sw/dtheta(theta0): 0.00036940699281598147, impact.normal_impulse: 0.13889936394361893, impact.friction_ratio: 0.5999928377042023,
  impact.cop_margin: 0.0360119595013299, impact.old_stance_vz_min: -0.0013323333607343226, impact.assumptions_hold: 1.0,
  clearance.mid_step: 0.04037801679981721, clearance.z_sw_inside: 9.851562499678246e-05, clearance.profile: 9.99999996782451e-07,
  knee.min_flexion: 1.1327211313441847, joint_limits.min_margin: 0.4469316878846996, decoupling.cond_max: 37.16603261606667,
  contact.normal_force_min: 343.00842455065515, contact.friction_ratio_max: 0.2203971831347831, contact.cop_margin_min: 0.0127217456447547,
  contact.cop_margin_min_fine: 0.012621175939780974, feet.lateral_gap_min: 0.03999998772062044, cost: 24903.531957882802,
  smoothness.x_h2sw: 0.5195954447357529, smoothness.y_h2sw: 0.0048042461304361565, smoothness.z_sw: 0.31550819130282104,
  smoothness.z_h: 7.640442973037507e-05, torque.max_abs: 74.3287215829022, step_length: 0.08730099999999026}
notes: 'gait optimize: SLSQP, 27 iterations, 656 evaluations, 22.9 s; cost = integral of |u|^2 per metre
  at 0.3 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.0666667 rad/m (not exactly
  reachable with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0005761654751147347, 0.006323338512874598, 0.008637340552889887, 0.009992171655043309, 0.007871188715592054,
  0.005232406167103803, -0.0005761654751147347]
support: contact
speed: 0.3
