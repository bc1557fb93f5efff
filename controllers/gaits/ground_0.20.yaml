# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_0.20
order: 6
theta0: -0.008967690814252463
theta_end: 0.04923330918558476
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.04923330918558476, -0.05894300004652073, -0.08022772896684437, -0.060244948174268544, -0.026784719900567088,
    0.016828592277693448, 0.008967690814252463]
  y_h2sw: [-0.11042696573927221, -0.11630123060431405, -0.1194403038480468, -0.12060613015610575, -0.11901791996048736,
    -0.1155519208181108, -0.10957303426072779]
  z_sw: [0.0, 6.541749159317192e-06, 0.042841130171963664, 0.06803513463633282, 0.038897463005394636,
    0.0016330832785373419, 0.0]
  z_h: [0.6902868442481677, 0.6901324662491548, 0.6892709794446198, 0.691253814418133, 0.689462381601632,
    0.6903850850862127, 0.6902868442481677]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 1.474514954580286e-16, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 3.2959746043559335e-16, 'A1[x_h2sw]': 1.5265566588595902e-16, 'A1[y_h2sw]': 1.8041124150158794e-16,
  'A1[z_sw]': 2.3922922500546837e-16, 'A1[z_h]': 1.1102230246251565e-16, 'A1[swing_nx]': 1.1107632836493524e-16,
  'A1[swing_ny]': 6.938893903907228e-18, 'A1[theta+ - theta0]': 2.411265631607762e-16, 'A2[thetadot+/thetadot- - 1]': 0.0,
  'A3[x_h - s_d]': 0.0, 'A3[y_h]': 7.216449660063518e-15, 'A3[q9]': 0.09448816551482242, 'A3[theta_rh]': 0.02600967270075515,
  'A3[theta_ph]': 1.113680398096375e-16, 'A3[x_h2sw]': 2.5091040356528538e-14, 'A3[y_h2sw]': 6.106226635438361e-15,
  'A3[z_sw]': 9.165498221497259e-14, 'A3[z_h]': 7.414208136324874e-15, 'A3[swing_nx]': 0.003892624055996427,
  'A3[swing_ny]': 0.022495101488893988, 'A1-A3 paper rows, exact (max)': 9.165498221497259e-14, eq16.residual: 3.2959746043559335e-16,
  eq16.knee_branch: 1.141223485576633, touchdown.z_sw(theta*): 0.0, touchdown.dz_sw/dtheta(theta*): -0.16835620816225588,
  liftoff.dz_sw/dtheta(theta0): 0.000674395542276128, impact.normal_impulse: 0.25896190999998914, impact.friction_ratio: 0.5999961640441709,
  impact.cop_margin: 0.051143739124341954, impact.old_stance_vz_min: -0.001999000038537649, impact.assumptions_hold: 1.0,
  clearance.mid_step: 0.04057217719614392, clearance.z_sw_inside: 9.851562498707158e-05, clearance.profile: 9.99999987071564e-07,
  knee.min_flexion: 1.141223485576633, joint_limits.min_margin: 0.4565784382620921, decoupling.cond_max: 54.42911371320183,
  contact.normal_force_min: 344.60344040573875, contact.friction_ratio_max: 0.18129646498552726, contact.cop_margin_min: 0.028086949093026323,
  feet.lateral_gap_min: 0.00999955496149088, cost: 35613.34971001401, smoothness.x_h2sw: 0.302690474038373,
  smoothness.y_h2sw: 0.005066977456924915, smoothness.z_sw: 0.3135129919873073, smoothness.z_h: 5.923625386982696e-05,
  torque.max_abs: 72.0142900839268, step_length: 0.05820099999983722}
notes: 'gait optimize: SLSQP, 24 iterations, 583 evaluations, 20.6 s; cost = integral of |u|^2 per metre
  at 0.2 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.1 rad/m (not exactly reachable
  with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0004269657392722149, 0.006329680871708054, 0.008748283738330715, 0.010179186348442832, 0.008262696701411346,
  0.005551920818110807, -0.0004269657392722149]
support: contact
speed: 0.2
