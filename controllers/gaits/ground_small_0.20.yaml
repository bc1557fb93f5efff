# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_small_0.20
order: 6
theta0: -0.008972263608168048
theta_end: 0.049228736391694256
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.049228736391694256, -0.058936330431369824, -0.08022250678645601, -0.05955241541954635, -0.027249051615176552,
    0.01720311193500422, 0.008972263608168048]
  y_h2sw: [-0.11039449687262655, -0.11628527850886934, -0.11943677080771406, -0.12061988175645802, -0.11903345786699263,
    -0.11557859952596693, -0.10960550312737345]
  z_sw: [0.0, 5.462250496672995e-06, 0.042889557139141846, 0.06717969801118226, 0.03966643631020944, 0.001304629919592333,
    0.0]
  z_h: [0.6902829666907654, 0.6901322636025842, 0.6892697728359795, 0.6912699906522226, 0.6894517379589176,
    0.6903888151368982, 0.6902829666907654]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 6.288372600415926e-18, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 0.0, 'A1[x_h2sw]': 6.938893903907228e-18, 'A1[y_h2sw]': 6.938893903907228e-17, 'A1[z_sw]': 1.734918843633753e-17,
  'A1[z_h]': 1.1102230246251565e-16, 'A1[swing_nx]': 0.0, 'A1[swing_ny]': 0.0, 'A1[theta+ - theta0]': 3.469446951953614e-18,
  'A2[thetadot+/thetadot- - 1]': 2.220446049250313e-16, 'A3[x_h - s_d]': 2.220446049250313e-16, 'A3[y_h]': 1.1102230246251565e-16,
  'A3[q9]': 0.07588218915148165, 'A3[theta_rh]': 0.020789528127991105, 'A3[theta_ph]': 9.576395717065304e-16,
  'A3[x_h2sw]': 2.220446049250313e-15, 'A3[y_h2sw]': 2.220446049250313e-16, 'A3[z_sw]': 1.421931149214739e-15,
  'A3[z_h]': 4.439157375024649e-15, 'A3[swing_nx]': 0.00509031464488062, 'A3[swing_ny]': 0.025074333872905363,
  'A1-A3 paper rows, exact (max)': 4.439157375024649e-15, eq16.residual: 1.1102230246251565e-16, eq16.knee_branch: 1.1412340639994982,
  touchdown.z_sw(theta*): 0.0, touchdown.dz_sw/dtheta(theta*): -0.13449561893391035, liftoff.dz_sw/dtheta(theta0): 0.0005631089324945535,
  impact.normal_impulse: 0.20687594757417985, impact.friction_ratio: 0.5999951667370631, impact.cop_margin: 0.03614353758534199,
  impact.old_stance_vz_min: -0.001998999994759683, impact.assumptions_hold: 1.0, clearance.mid_step: 0.04046553773413201,
  clearance.z_sw_inside: 9.851562500306089e-05, clearance.profile: 1.0000000003895781e-06, knee.min_flexion: 1.1412340639994982,
  joint_limits.min_margin: 0.4570655101275689, decoupling.cond_max: 54.51947382340834, contact.normal_force_min: 344.5929233540712,
  contact.friction_ratio_max: 0.18141136908241737, contact.cop_margin_min: 0.01313587109991092, contact.cop_margin_min_fine: 0.013045274693896491,
  feet.lateral_gap_min: 0.04000000000000001, cost: 35631.02393522866, smoothness.x_h2sw: 0.3077266836718182,
  smoothness.y_h2sw: 0.005076220694863052, smoothness.z_sw: 0.31628265268272904, smoothness.z_h: 6.070562948972404e-05,
  torque.max_abs: 72.02094683272009, step_length: 0.05820099999986231}
notes: 'gait optimize: SLSQP, 23 iterations, 561 evaluations, 13.8 s; cost = integral of |u|^2 per metre
  at 0.2 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.1 rad/m (not exactly reachable
  with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0003944968726265432, 0.006306694303130919, 0.008735255804822463, 0.010192649987722636, 0.008253808660014073,
  0.005578599525966927, -0.0003944968726265432]
support: contact
speed: 0.2
