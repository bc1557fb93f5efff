# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_small
order: 6
theta0: -0.05
theta_end: 0.0700009999999958
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.0700009999999958, -0.09000866892631021, -0.1124578091156249, -0.052947368228409064, 0.010572996322376198,
    0.06843430764262814, 0.05]
  y_h2sw: [-0.11072885868618262, -0.116274546332902, -0.11912476593322675, -0.12001400394029517, -0.11831460085276771,
    -0.11490232201649314, -0.10927114131381738]
  z_sw: [0.0, 5.448282291338867e-06, 0.042930751861895954, 0.06475114132584789, 0.04113311094661281, 0.0012603122240327496,
    0.0]
  z_h: [0.6904494040723288, 0.6901398313310262, 0.6899100462928395, 0.6910988916365898, 0.6896970445355692,
    0.6907128616887589, 0.6904494040723288]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 8.890457814381136e-18, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 2.2551405187698487e-16, 'A1[x_h2sw]': 5.551115123125783e-17, 'A1[y_h2sw]': 2.7755575615628914e-17,
  'A1[z_sw]': 1.0409096950615619e-16, 'A1[z_h]': 2.220446049250313e-16, 'A1[swing_nx]': 0.0, 'A1[swing_ny]': 1.387778780781446e-17,
  'A1[theta+ - theta0]': 2.7755575615628914e-17, 'A2[thetadot+/thetadot- - 1]': 1.1102230246251565e-16,
  'A3[x_h - s_d]': 1.1102230246251565e-16, 'A3[y_h]': 3.3306690738754696e-16, 'A3[q9]': 0.03886606675550061,
  'A3[theta_rh]': 0.010486652568504265, 'A3[theta_ph]': 2.635734132532924e-16, 'A3[x_h2sw]': 2.220446049250313e-16,
  'A3[y_h2sw]': 4.996003610813204e-16, 'A3[z_sw]': 2.485154009662649e-15, 'A3[z_h]': 1.2195106036116954e-15,
  'A3[swing_nx]': 0.002573259207648504, 'A3[swing_ny]': 0.012411292118534705, 'A1-A3 paper rows, exact (max)': 2.485154009662649e-15,
  eq16.residual: 3.8163916471489756e-16, eq16.knee_branch: 1.132025117181443, touchdown.z_sw(theta*): 0.0,
  touchdown.dz_sw/dtheta(theta*): -0.06301508607592239, liftoff.dz_sw/dtheta(theta0): 0.000272411844468249,
  impact.normal_impulse: 0.10528559892623639, impact.friction_ratio: 0.5999905023754278, impact.cop_margin: 0.03573786436725199,
  impact.old_stance_vz_min: -0.0009989999986588093, impact.assumptions_hold: 1.0, clearance.mid_step: 0.04005586455753959,
  clearance.z_sw_inside: 9.851562500166823e-05, clearance.profile: 9.999999999524278e-07, knee.min_flexion: 1.132025117181443,
  joint_limits.min_margin: 0.4453079697833432, decoupling.cond_max: 31.203469124636122, contact.normal_force_min: 350.0159157661474,
  contact.friction_ratio_max: 0.17529477093918577, contact.cop_margin_min: 0.010000999247036707, contact.cop_margin_min_fine: 0.010000999247036707,
  feet.lateral_gap_min: 0.03999975343793838, cost: 20122.097098790746, smoothness.x_h2sw: 0.8952606195781763,
  smoothness.y_h2sw: 0.004518707747407905, smoothness.z_sw: 0.3122327976887309, smoothness.z_h: 7.512440996745722e-05,
  torque.max_abs: 79.66275976586408, step_length: 0.1200009999999958}
notes: 'gait optimize: SLSQP, 20 iterations, 490 evaluations, 13.8 s; cost = integral of |u|^2 per metre
  at 0.4 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.05 rad/m (not exactly reachable
  with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0007288586861826246, 0.006296467728535996, 0.00854479797693014, 0.009897185344824064, 0.007390031289006943,
  0.004902322016493147, -0.0007288586861826246]
support: contact
speed: 0.4
