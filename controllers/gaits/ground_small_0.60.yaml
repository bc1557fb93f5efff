# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_small_0.60
order: 6
theta0: -0.08986431944228565
theta_end: 0.08473668056194744
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.08473668056194744, -0.11384790699550695, -0.13179931744289236, 0.08751759246316489, 0.03613476516411234,
    0.11660732251684952, 0.08986431944228565]
  y_h2sw: [-0.1128580522491603, -0.11774194640106925, -0.11833416200026943, -0.11674309021110293, -0.11650604047372429,
    -0.112152089599774, -0.1071419477508397]
  z_sw: [0.0, 8.09862749621347e-06, 0.10947122741311588, 0.0010010000001472417, 0.06798057441419773, 0.0017270189512483766,
    0.0]
  z_h: [0.6875639463734046, 0.6695364072748778, 0.7059206442408139, 0.7133757057980921, 0.7093371451359314,
    0.7055238929092349, 0.6875639463734046]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 3.5561831257524545e-17, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 0.0, 'A1[x_h2sw]': 1.249000902703301e-16, 'A1[y_h2sw]': 4.163336342344337e-17, 'A1[z_sw]': 7.631624630481219e-17,
  'A1[z_h]': 1.1102230246251565e-16, 'A1[swing_nx]': 0.0, 'A1[swing_ny]': 0.0, 'A1[theta+ - theta0]': 4.163336342344337e-17,
  'A2[thetadot+/thetadot- - 1]': 2.220446049250313e-16, 'A3[x_h - s_d]': 2.220446049250313e-16, 'A3[y_h]': 2.498001805406602e-16,
  'A3[q9]': 0.03839625259518273, 'A3[theta_rh]': 0.010632573792272957, 'A3[theta_ph]': 1.5334955527634975e-15,
  'A3[x_h2sw]': 2.220446049250313e-16, 'A3[y_h2sw]': 3.3306690738754696e-16, 'A3[z_sw]': 4.536464520005223e-15,
  'A3[z_h]': 1.1102230246251565e-16, 'A3[swing_nx]': 0.0025135503830493455, 'A3[swing_ny]': 0.012516541480884488,
  'A1-A3 paper rows, exact (max)': 4.536464520005223e-15, eq16.residual: 3.0878077872387166e-16, eq16.knee_branch: 1.1333735048230065,
  touchdown.z_sw(theta*): 0.0, touchdown.dz_sw/dtheta(theta*): -0.05934739037714009, liftoff.dz_sw/dtheta(theta0): 0.00027830175643955504,
  impact.normal_impulse: 0.10832766790894313, impact.friction_ratio: 0.5999907686255818, impact.cop_margin: 0.035328191620151474,
  impact.old_stance_vz_min: -0.0009989999998230908, impact.assumptions_hold: 1.0, clearance.mid_step: 0.04206574582632995,
  clearance.z_sw_inside: 0.00024461537432052055, clearance.profile: 1.0000001401944125e-06, knee.min_flexion: 1.069069875464592,
  joint_limits.min_margin: 0.42892926579557733, decoupling.cond_max: 30.806695934075915, contact.normal_force_min: 182.05538478706254,
  contact.friction_ratio_max: 0.2938108550934819, contact.cop_margin_min: 0.010000999756137025, contact.cop_margin_min_fine: 0.008855240239532033,
  feet.lateral_gap_min: 0.04000000000000001, cost: 20492.755035824423, smoothness.x_h2sw: 1.6261034364382188,
  smoothness.y_h2sw: 0.004100733268545936, smoothness.z_sw: 0.6462551193712662, smoothness.z_h: 0.22493754517284537,
  torque.max_abs: 224.31979923741778, step_length: 0.1746010000042331}
notes: 'gait optimize: SLSQP, 18 iterations, 457 evaluations, 13.5 s; cost = integral of |u|^2 per metre
  at 0.6 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.05 rad/m (not exactly reachable
  with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0028580522491603037, 0.007774248076760007, 0.006374327061476053, 0.006935125451528738, 0.0043859347447482225,
  0.0021520895997740063, -0.0028580522491603037]
support: contact
speed: 0.6
