# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_0.13
order: 6
theta0: -0.003900000000129955
theta_end: 0.03393100000027291
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.03393100000027291, -0.04024573159432995, -0.06605209227872541, -0.05437106341665031, -0.03025049465588881,
    0.008380338386094827, 0.003900000000129955]
  y_h2sw: [-0.11028545275352013, -0.1162371376510642, -0.11947097356050489, -0.12074284510545004, -0.11921913901139078,
    -0.11577032136564519, -0.10971454724647987]
  z_sw: [0.0, 6.585319556394466e-06, 0.042829289467820116, 0.06865782379798065, 0.038612628664705245,
    0.0016409154373127224, 0.0]
  z_h: [0.6899193523817923, 0.6898287909293791, 0.6889644996723306, 0.6908928356466862, 0.6890882860523325,
    0.6899538813840461, 0.6899193523817923]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 3.3642793412225203e-16, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 3.2959746043559335e-16, 'A1[x_h2sw]': 1.734723475976807e-16, 'A1[y_h2sw]': 3.7470027081099033e-16,
  'A1[z_sw]': 3.781152114127811e-17, 'A1[z_h]': 0.0, 'A1[swing_nx]': 1.0270365683592027e-19, 'A1[swing_ny]': 6.938893903907228e-18,
  'A1[theta+ - theta0]': 3.37403716077489e-16, 'A2[thetadot+/thetadot- - 1]': 0.0, 'A3[x_h - s_d]': 0.0,
  'A3[y_h]': 2.475797344914099e-14, 'A3[q9]': 0.14359340601377568, 'A3[theta_rh]': 0.03973608165111732,
  'A3[theta_ph]': 2.2151476719593184e-16, 'A3[x_h2sw]': 1.3788969965844444e-13, 'A3[y_h2sw]': 1.8984813721090177e-14,
  'A3[z_sw]': 3.0288141786294354e-13, 'A3[z_h]': 1.1324274851176597e-14, 'A3[swing_nx]': 0.005968103911793907,
  'A3[swing_ny]': 0.03469435255805432, 'A1-A3 paper rows, exact (max)': 3.0288141786294354e-13, eq16.residual: 3.37403716077489e-16,
  eq16.knee_branch: 1.147243902955128, touchdown.z_sw(theta*): 0.0, touchdown.dz_sw/dtheta(theta*): -0.26024933582965004,
  liftoff.dz_sw/dtheta(theta0): 0.0010444322734779951, impact.normal_impulse: 0.3963653316995476, impact.friction_ratio: 0.5999974777854918,
  impact.cop_margin: 0.05119936851943886, impact.old_stance_vz_min: -0.0030759230580611656, impact.assumptions_hold: 1.0,
  clearance.mid_step: 0.04069797269513606, clearance.z_sw_inside: 9.851562500770722e-05, clearance.profile: 1.000000007707211e-06,
  knee.min_flexion: 1.147229330624759, joint_limits.min_margin: 0.4671607987197942, decoupling.cond_max: 98.39329325310274,
  contact.normal_force_min: 344.89296430711204, contact.friction_ratio_max: 0.15793185732138432, contact.cop_margin_min: 0.027594517480448416,
  feet.lateral_gap_min: 0.009999620487590705, cost: 53648.38410795629, smoothness.x_h2sw: 0.2107244088878461,
  smoothness.y_h2sw: 0.005197167125581426, smoothness.z_sw: 0.3150319054720011, smoothness.z_h: 5.1501400202289216e-05,
  torque.max_abs: 70.73809940930587, step_length: 0.03783100000040286}
notes: 'gait optimize: SLSQP, 23 iterations, 558 evaluations, 45.5 s; cost = integral of |u|^2 per metre
  at 0.13 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.153846 rad/m (not exactly
  reachable with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0002854527535201243, 0.006265688629247297, 0.008747327403019454, 0.010259049857204171, 0.008480214499616152,
  0.005770321365645186, -0.0002854527535201243]
support: contact
speed: 0.13
