# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: default_k-0.25
order: 6
theta0: -0.09114405694192725
theta_end: 0.15885694305807296
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.15885694305807296, -0.20055035533391552, -0.19043756075672716, -0.10521913918120525, 0.014451427179481132,
    0.12678902094623176, 0.09114405694192725]
  y_h2sw: [-0.15, -0.1499978844643296, -0.14946574875650814, -0.14894056071541023, -0.14867012851688716,
    -0.14965839877532816, -0.15]
  z_sw: [0.0, 8.264248921242898e-05, 0.041613101126224274, 0.07489691350213395, 0.03302600467528197, 0.004097682680397175,
    0.0]
  z_h: [0.6883961384951816, 0.6882266596205747, 0.6877070621212253, 0.6889889850492626, 0.687753094253528,
    0.6884121739992416, 0.6883961384951816]
robot:
  foot_length: 0.22
  foot_width: 0.12
  foot_thickness: 0.02
  foot_inset: 0.0
  foot_forward: 0.0
  foot_mass: 0.3
  timestep: 0.001
  contact_solref: [0.002, 2.5]
  contact_solimp: [0.99, 0.999, 0.0005, 0.5, 2.0]
  friction: 0.8
  weld_solref: [0.002, 1.0]
  weld_solimp: [0.9999, 0.9999, 0.001, 0.5, 2.0]
  mass_scale: 1.0
  gravity: 9.81
model_hash: 39bb812c5a5fe8af
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 0.0, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0, 'A1[theta_ph]': 0.0,
  'A1[x_h2sw]': 5.551115123125783e-17, 'A1[y_h2sw]': 2.7755575615628914e-17, 'A1[z_sw]': 1.7473784844817443e-17,
  'A1[z_h]': 2.220446049250313e-16, 'A1[swing_nx]': 0.0, 'A1[swing_ny]': 0.0, 'A1[theta+ - theta0]': 9.71445146547012e-17,
  'A2[thetadot+/thetadot- - 1]': 0.0, 'A3[x_h - s_d]': 0.0, 'A3[y_h]': 6.245004513516506e-17, 'A3[q9]': 3.875545717679785e-14,
  'A3[theta_rh]': 0.004999000000904426, 'A3[theta_ph]': 2.4885394271471667e-16, 'A3[x_h2sw]': 1.9984014443252818e-15,
  'A3[y_h2sw]': 6.676789192949035e-17, 'A3[z_sw]': 1.9975340825872934e-15, 'A3[z_h]': 6.192962809237201e-16,
  'A3[swing_nx]': 0.004149548650091983, 'A3[swing_ny]': 2.8449465006019636e-16, 'A1-A3 paper rows, exact (max)': 3.875545717679785e-14,
  eq16.residual: 2.983724378680108e-16, eq16.knee_branch: 1.0758716194679128, touchdown.z_sw(theta*): 0.0,
  touchdown.dz_sw/dtheta(theta*): -0.09834399095356833, liftoff.dz_sw/dtheta(theta0): 0.0013026992362799514,
  impact.normal_impulse: 0.17502400325325343, impact.friction_ratio: 0.5999942868877115, impact.cop_margin: 0.054311318287988845,
  impact.old_stance_vz_min: 0.0008462488847698231, impact.assumptions_hold: 1.0, clearance.mid_step: 0.041288072332178516,
  clearance.z_sw_inside: 9.939676023516911e-05, clearance.profile: 9.999999972548244e-07, knee.min_flexion: 1.0707395235285966,
  joint_limits.min_margin: 0.35211731955171977, decoupling.cond_max: 27.702618845041737, contact.normal_force_min: 355.56659188642016,
  contact.friction_ratio_max: 0.29018494242403015, contact.cop_margin_min: -0.18101094775829651, feet.lateral_gap_min: 0.17901745459094442,
  cost: 21014.587418615567, smoothness.x_h2sw: 3.213136887329891, smoothness.y_h2sw: 0.00014918598846937198,
  smoothness.z_sw: 0.29473571973338714, smoothness.z_h: 2.6239943612695018e-05, torque.max_abs: 90.06346532646205,
  step_length: 0.2500010000000002}
notes: 'default re-solved for a circle of curvature -0.25 1/m (contourwalk gait optimize --curvature,
  docs/contours.md): the end slopes of x_h2sw, y_h2sw and the start slopes of x_h2sw, y_h2sw, z_sw, z_h
  per stance, so that A2, A3[r_c] and the absorbed rows'' A3 vanish there'
curvature: -0.25
coefficients_right:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.15885694305807296, -0.2005502937763089, -0.19043756075672716, -0.10521913918120525, 0.014451427179481132,
    0.12714653427918823, 0.09114405694192725]
  y_h2sw: [0.15, 0.15000205285788729, 0.14946574875650814, 0.14894056071541023, 0.14867012851688716, 0.14858347756226617,
    0.15]
  z_sw: [0.0, 8.308079241688275e-05, 0.041613101126224274, 0.07489691350213395, 0.03302600467528197, 0.004097682680397175,
    0.0]
  z_h: [0.6883961384951816, 0.6882287076454772, 0.6877070621212253, 0.6889889850492626, 0.687753094253528,
    0.6884121739992416, 0.6883961384951816]
