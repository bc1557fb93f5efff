# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_0.50
order: 6
theta0: -0.07939864949015994
theta_end: 0.06610235050984738
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.06610235050984738, -0.09036413165650559, -0.12795193205844504, -0.06853895970124023, 0.04614972810366313,
    0.10122779973897522, 0.07939864949015994]
  y_h2sw: [-0.11127484294271553, -0.11657059791436321, -0.11911706747239074, -0.11953587179770246, -0.11764742118640228,
    -0.11415293447928836, -0.10872515705728447]
  z_sw: [0.0, 7.950250517943035e-06, 0.042596522419214765, 0.07992985923366766, 0.03480411340538534, 0.0018186150623151719,
    0.0]
  z_h: [0.6885171239191863, 0.6865055077229875, 0.6871500096753035, 0.694831006151954, 0.6886468676975462,
    0.6904588259010166, 0.6885171239191863]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 3.729655473350135e-17, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 2.255140518769849e-16, 'A1[x_h2sw]': 6.938893903907228e-17, 'A1[y_h2sw]': 5.551115123125783e-17,
  'A1[z_sw]': 9.362047085421197e-17, 'A1[z_h]': 1.1102230246251565e-16, 'A1[swing_nx]': 0.0, 'A1[swing_ny]': 0.0,
  'A1[theta+ - theta0]': 1.6653345369377348e-16, 'A2[thetadot+/thetadot- - 1]': 0.0, 'A3[x_h - s_d]': 0.0,
  'A3[y_h]': 9.71445146547012e-16, 'A3[q9]': 0.048413017529572416, 'A3[theta_rh]': 0.013143907618768179,
  'A3[theta_ph]': 5.064548302446259e-16, 'A3[x_h2sw]': 2.6645352591003757e-15, 'A3[y_h2sw]': 1.6653345369377348e-16,
  'A3[z_sw]': 9.797067671013515e-15, 'A3[z_h]': 2.220446049250313e-16, 'A3[swing_nx]': 0.0019602010478521684,
  'A3[swing_ny]': 0.011143114734505915, 'A1-A3 paper rows, exact (max)': 9.797067671013515e-15, eq16.residual: 2.255140518769849e-16,
  eq16.knee_branch: 1.1355496719679554, touchdown.z_sw(theta*): 0.0, touchdown.dz_sw/dtheta(theta*): -0.07499392013725323,
  liftoff.dz_sw/dtheta(theta0): 0.0003278431289658202, impact.normal_impulse: 0.1335956470604588, impact.friction_ratio: 0.5999925165927759,
  impact.cop_margin: 0.050445793386611044, impact.old_stance_vz_min: -0.000999000001985726, impact.assumptions_hold: 1.0,
  clearance.mid_step: 0.0432900955299899, clearance.z_sw_inside: 9.851562500005513e-05, clearance.profile: 9.999999997529346e-07,
  knee.min_flexion: 1.1355496719679554, joint_limits.min_margin: 0.4304315891179761, decoupling.cond_max: 32.03116851425752,
  contact.normal_force_min: 307.09942845168496, contact.friction_ratio_max: 0.29720016702966795, contact.cop_margin_min: 0.009198857160464508,
  feet.lateral_gap_min: 0.009998496584548627, cost: 17690.26043413464, smoothness.x_h2sw: 1.4430334424075546,
  smoothness.y_h2sw: 0.004199574772532702, smoothness.z_sw: 0.35023406708964044, smoothness.z_h: 0.002608119193449841,
  torque.max_abs: 90.66741743337938, step_length: 0.14550100000000732}
notes: 'gait optimize: SLSQP, 23 iterations, 560 evaluations, 22.2 s; cost = integral of |u|^2 per metre
  at 0.5 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.05 rad/m (not exactly reachable
  with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0012748429427155285, 0.006605915147184446, 0.008687280583790378, 0.008851818667321758, 0.00680830237938559,
  0.004152934479288354, -0.0012748429427155285]
support: contact
speed: 0.5
