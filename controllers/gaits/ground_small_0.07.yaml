# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_small_0.07
order: 6
theta0: -0.0021000000003758568
theta_end: 0.018271000001432544
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.018271000001432544, -0.021673634757044664, -0.051799141652083956, -0.04659064669811326,
    -0.03160310526100555, 0.004048837669514035, 0.0021000000003758568]
  y_h2sw: [-0.11013144048499574, -0.11612540884973072, -0.11943320421847513, -0.1207957285580486, -0.11934797829017552,
    -0.11594379747151637, -0.10986855951500427]
  z_sw: [0.0, 5.469582041393678e-06, 0.042871548496372966, 0.06823729596467082, 0.039212143264441474,
    0.0013068926998250233, 0.0]
  z_h: [0.6896637783145735, 0.6896231365470694, 0.6887435588544812, 0.6906567951674822, 0.6888138863207138,
    0.6896598684815514, 0.6896637783145735]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 1.315950386854281e-16, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 1.1275702593849246e-16, 'A1[x_h2sw]': 9.71445146547012e-17, 'A1[y_h2sw]': 1.6653345369377348e-16,
  'A1[z_sw]': 1.039660343738797e-16, 'A1[z_h]': 1.1102230246251565e-16, 'A1[swing_nx]': 1.110763731566975e-16,
  'A1[swing_ny]': 1.387778780781446e-17, 'A1[theta+ - theta0]': 7.28583859910259e-17, 'A2[thetadot+/thetadot- - 1]': 0.0,
  'A3[x_h - s_d]': 0.0, 'A3[y_h]': 1.84297022087776e-14, 'A3[q9]': 0.21096536259437493, 'A3[theta_rh]': 0.05840323801371944,
  'A3[theta_ph]': 2.7736305073644916e-16, 'A3[x_h2sw]': 1.4144241333724494e-13, 'A3[y_h2sw]': 1.2656542480726785e-14,
  'A3[z_sw]': 2.2569641468239698e-13, 'A3[z_h]': 3.1171246139827247e-14, 'A3[swing_nx]': 0.014536928485900158,
  'A3[swing_ny]': 0.07168956375734047, 'A1-A3 paper rows, exact (max)': 2.2569641468239698e-13, eq16.residual: 1.1275702593849246e-16,
  eq16.knee_branch: 1.1511742616290448, touchdown.z_sw(theta*): 0.0, touchdown.dz_sw/dtheta(theta*): -0.38492740652172386,
  liftoff.dz_sw/dtheta(theta0): 0.001610990734153883, impact.normal_impulse: 0.5840837860158072, impact.friction_ratio: 0.5999982879203672,
  impact.cop_margin: 0.03622449450313014, impact.old_stance_vz_min: -0.005713285713160825, impact.assumptions_hold: 1.0,
  clearance.mid_step: 0.0406855542093255, clearance.z_sw_inside: 9.851562500007871e-05, clearance.profile: 9.999999820639593e-07,
  knee.min_flexion: 1.1499896388261392, joint_limits.min_margin: 0.4791175495355351, decoupling.cond_max: 280.67205169846295,
  contact.normal_force_min: 344.7461036954482, contact.friction_ratio_max: 0.14607594055191886, contact.cop_margin_min: 0.010431876118511027,
  contact.cop_margin_min_fine: 0.01044139812135643, feet.lateral_gap_min: 0.04000000000000001, cost: 98837.77291748924,
  smoothness.x_h2sw: 0.17069296611278684, smoothness.y_h2sw: 0.005250086420348287, smoothness.z_sw: 0.3190561367745669,
  smoothness.z_h: 5.023882438260984e-05, torque.max_abs: 69.9410602691987, step_length: 0.0203710000018084}
notes: 'gait optimize: SLSQP, 26 iterations, 625 evaluations, 15.4 s; cost = integral of |u|^2 per metre
  at 0.07 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.285714 rad/m (not exactly
  reachable with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0001314404849957321, 0.006146956316962073, 0.008668755954509283, 0.01028475765920527, 0.008599264616972347,
  0.0059437974715163665, -0.0001314404849957321]
support: contact
speed: 0.07
