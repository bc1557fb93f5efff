# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_0.60
order: 6
theta0: -0.09178834794274093
theta_end: 0.08281265205675525
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.08281265205675525, -0.11192687364981443, -0.1701955539311878, 0.034304689118433915, 0.04403199000957789,
    0.1179398035698399, 0.09178834794274093]
  y_h2sw: [-0.11239830547489266, -0.11730016405854247, -0.11918338208102257, -0.11844116603732054, -0.11657643618004404,
    -0.11266365604513913, -0.10760169452510734]
  z_sw: [0.0, 9.602241433189225e-06, 0.08446515102682084, 0.04008992768568446, 0.04664783142044955, 0.002150618425239881,
    0.0]
  z_h: [0.687384529391311, 0.6777934513516174, 0.6816498569121596, 0.711795499397779, 0.6872653635766134,
    0.6968911449464915, 0.687384529391311]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 2.211772431870429e-17, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 2.255140518769849e-16, 'A1[x_h2sw]': 9.71445146547012e-17, 'A1[y_h2sw]': 2.7755575615628914e-17,
  'A1[z_sw]': 9.362469560087105e-17, 'A1[z_h]': 1.1102230246251565e-16, 'A1[swing_nx]': 1.1097834462468685e-16,
  'A1[swing_ny]': 6.938893903907228e-18, 'A1[theta+ - theta0]': 1.5265566588595902e-16, 'A2[thetadot+/thetadot- - 1]': 0.0,
  'A3[x_h - s_d]': 0.0, 'A3[y_h]': 9.159339953157541e-16, 'A3[q9]': 0.04840053430325636, 'A3[theta_rh]': 0.013294032665423724,
  'A3[theta_ph]': 1.664503955887114e-16, 'A3[x_h2sw]': 4.6629367034256575e-15, 'A3[y_h2sw]': 1.1102230246251565e-16,
  'A3[z_sw]': 1.2430811588415303e-14, 'A3[z_h]': 2.886579864025407e-15, 'A3[swing_nx]': 0.0019340771594276163,
  'A3[swing_ny]': 0.011183293979687578, 'A1-A3 paper rows, exact (max)': 1.2430811588415303e-14, eq16.residual: 2.255140518769849e-16,
  eq16.knee_branch: 1.1331292574515115, touchdown.z_sw(theta*): 0.0, touchdown.dz_sw/dtheta(theta*): -0.07390398996269505,
  liftoff.dz_sw/dtheta(theta0): 0.0003299720425387117, impact.normal_impulse: 0.13549964775179826, impact.friction_ratio: 0.5999926216069355,
  impact.cop_margin: 0.05031167141963829, impact.old_stance_vz_min: -0.0009989999980829477, impact.assumptions_hold: 1.0,
  clearance.mid_step: 0.04346022835035599, clearance.z_sw_inside: 0.00019045193808179856, clearance.profile: 9.99999981852323e-07,
  knee.min_flexion: 1.1260453486769983, joint_limits.min_margin: 0.4067886899619747, decoupling.cond_max: 29.13874034039438,
  contact.normal_force_min: 92.01988172395454, contact.friction_ratio_max: 0.568920497802282, contact.cop_margin_min: 0.009426040087287119,
  feet.lateral_gap_min: 0.009999474141002856, cost: 17038.031584823057, smoothness.x_h2sw: 1.807070625727689,
  smoothness.y_h2sw: 0.0038068359621036846, smoothness.z_sw: 0.4819120877547261, smoothness.z_h: 0.054326858384239535,
  torque.max_abs: 129.6866776104948, step_length: 0.1746009999994962}
notes: 'gait optimize: SLSQP, 35 iterations, 860 evaluations, 24.5 s; cost = integral of |u|^2 per metre
  at 0.6 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.05 rad/m (not exactly reachable
  with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0023983054748926602, 0.007342770739416965, 0.008105849003324226, 0.006494237943222697, 0.0063634389362061256,
  0.002663656045139126, -0.0023983054748926602]
support: contact
speed: 0.6
