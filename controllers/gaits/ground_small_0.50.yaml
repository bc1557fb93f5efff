# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_small_0.50
order: 6
theta0: -0.07723505714417168
theta_end: 0.06826594285754167
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.06826594285754167, -0.0925252654546393, -0.1513560471866066, 0.020155728843912944, 0.02965494740389846,
    0.09954854278532838, 0.07723505714417168]
  y_h2sw: [-0.11181497744083824, -0.11710974810532392, -0.11937476536906812, -0.11924037185358517, -0.11737878596667556,
    -0.11358398844875944, -0.10818502255916176]
  z_sw: [0.0, 6.7159474212883625e-06, 0.08074745198865615, 0.039269206125625566, 0.04850309873557235,
    0.0014622732547677402, 0.0]
  z_h: [0.6886683536775069, 0.6800930711955631, 0.6837435700810562, 0.7054533030969662, 0.6934118455067195,
    0.6971876335204407, 0.6886683536775069]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 1.2576745200831851e-17, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 0.0, 'A1[x_h2sw]': 1.1102230246251565e-16, 'A1[y_h2sw]': 2.7755575615628914e-17, 'A1[z_sw]': 1.7358764885872393e-17,
  'A1[z_h]': 4.440892098500626e-16, 'A1[swing_nx]': 1.9788470181891106e-19, 'A1[swing_ny]': 6.938893903907228e-18,
  'A1[theta+ - theta0]': 4.163336342344337e-17, 'A2[thetadot+/thetadot- - 1]': 0.0, 'A3[x_h - s_d]': 0.0,
  'A3[y_h]': 2.220446049250313e-16, 'A3[q9]': 0.0383406877986224, 'A3[theta_rh]': 0.010520379793808822,
  'A3[theta_ph]': 1.318754692283764e-16, 'A3[x_h2sw]': 1.9984014443252818e-15, 'A3[y_h2sw]': 2.7755575615628914e-17,
  'A3[z_sw]': 4.752708643307457e-15, 'A3[z_h]': 4.440892098500626e-16, 'A3[swing_nx]': 0.002534200340028381,
  'A3[swing_ny]': 0.012487692877350076, 'A1-A3 paper rows, exact (max)': 4.752708643307457e-15, eq16.residual: 2.393918396847994e-16,
  eq16.knee_branch: 1.1358659843430126, touchdown.z_sw(theta*): 0.0, touchdown.dz_sw/dtheta(theta*): -0.06029951360130258,
  liftoff.dz_sw/dtheta(theta0): 0.0002769443820128774, impact.normal_impulse: 0.10689836078888516, impact.friction_ratio: 0.599990647565102,
  impact.cop_margin: 0.035463792037634244, impact.old_stance_vz_min: -0.000998999997350343, impact.assumptions_hold: 1.0,
  clearance.mid_step: 0.04270244247795427, clearance.z_sw_inside: 0.00018193266044441136, clearance.profile: 9.999999840588913e-07,
  knee.min_flexion: 1.1216298091275931, joint_limits.min_margin: 0.4262555971511798, decoupling.cond_max: 30.145094252217657,
  contact.normal_force_min: 218.6028243293395, contact.friction_ratio_max: 0.3101208267582662, contact.cop_margin_min: 0.010000998552411808,
  contact.cop_margin_min_fine: 0.009499490904847502, feet.lateral_gap_min: 0.04000000000000001, cost: 18360.781714879406,
  smoothness.x_h2sw: 1.361405858587104, smoothness.y_h2sw: 0.00425735462648337, smoothness.z_sw: 0.4622183843824861,
  smoothness.z_h: 0.03852857454150983, torque.max_abs: 122.33902119297483, step_length: 0.14550100000171334}
notes: 'gait optimize: SLSQP, 21 iterations, 507 evaluations, 13.9 s; cost = integral of |u|^2 per metre
  at 0.5 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.05 rad/m (not exactly reachable
  with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.001814977440838231, 0.0071365707648974085, 0.008189693161526351, 0.007876059399642806, 0.0065813121715003935,
  0.0035839884487594443, -0.001814977440838231]
support: contact
speed: 0.5
