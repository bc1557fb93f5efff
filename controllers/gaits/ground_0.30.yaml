# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground_0.30
order: 6
theta0: -0.021968419653054804
theta_end: 0.06533258034699393
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.06533258034699393, -0.07989218673798511, -0.0955332270355415, -0.06418629551839296, -0.017064131591588545,
    0.03465741914943654, 0.021968419653054804]
  y_h2sw: [-0.11060793725417178, -0.11629361252796343, -0.1192659595056415, -0.12027661585692145, -0.11862257346982011,
    -0.11518273874954855, -0.10939206274582822]
  z_sw: [0.0, 6.417812038343811e-06, 0.04285486046292396, 0.06745070633949811, 0.039208999306530656, 0.0016011225926013924,
    0.0]
  z_h: [0.6907668857500133, 0.690539647208352, 0.6896618026719424, 0.6916825814360736, 0.6899308069439606,
    0.6909380521583232, 0.6907668857500133]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 7.101524229780054e-17, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 1.0408340855860843e-16, 'A1[x_h2sw]': 2.3592239273284576e-16, 'A1[y_h2sw]': 5.551115123125783e-17,
  'A1[z_sw]': 3.826032597059151e-17, 'A1[z_h]': 2.220446049250313e-16, 'A1[swing_nx]': 0.0, 'A1[swing_ny]': 6.938893903907228e-18,
  'A1[theta+ - theta0]': 2.185751579730777e-16, 'A2[thetadot+/thetadot- - 1]': 1.1102230246251565e-16,
  'A3[x_h - s_d]': 1.1102230246251565e-16, 'A3[y_h]': 3.3861802251067274e-15, 'A3[q9]': 0.06376608251520949,
  'A3[theta_rh]': 0.01742797258159392, 'A3[theta_ph]': 7.0771063255011e-16, 'A3[x_h2sw]': 1.3322676295501878e-15,
  'A3[y_h2sw]': 1.5543122344752192e-15, 'A3[z_sw]': 3.653354745461468e-14, 'A3[z_h]': 3.5475095083725705e-15,
  'A3[swing_nx]': 0.0026185608455665532, 'A3[swing_ny]': 0.014894573075590384, 'A1-A3 paper rows, exact (max)': 3.653354745461468e-14,
  eq16.residual: 2.185751579730777e-16, eq16.knee_branch: 1.132703223203047, touchdown.z_sw(theta*): 0.0,
  touchdown.dz_sw/dtheta(theta*): -0.11004152937083184, liftoff.dz_sw/dtheta(theta0): 0.0004410816855481766,
  impact.normal_impulse: 0.17363749678877416, impact.friction_ratio: 0.5999942651787202, impact.cop_margin: 0.051012342041171485,
  impact.old_stance_vz_min: -0.0013323333550338118, impact.assumptions_hold: 1.0, clearance.mid_step: 0.040462769777494065,
  clearance.z_sw_inside: 9.851562498924393e-05, clearance.profile: 9.99999989243912e-07, knee.min_flexion: 1.132703223203047,
  joint_limits.min_margin: 0.44652094218760807, decoupling.cond_max: 37.139356753448766, contact.normal_force_min: 343.07926904190157,
  contact.friction_ratio_max: 0.21987298759755575, contact.cop_margin_min: 0.02751378841550109, feet.lateral_gap_min: 0.009999462224937111,
  cost: 24910.72301378272, smoothness.x_h2sw: 0.5127018277926716, smoothness.y_h2sw: 0.004755989312626477,
  smoothness.z_sw: 0.31253380971522166, smoothness.z_h: 7.411504356722423e-05, torque.max_abs: 74.32453361128294,
  step_length: 0.08730100000004874}
notes: 'gait optimize: SLSQP, 26 iterations, 628 evaluations, 18.8 s; cost = integral of |u|^2 per metre
  at 0.3 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.0666667 rad/m (not exactly
  reachable with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0006079372541717829, 0.006321917678756321, 0.008618629955808805, 0.009939066703816576, 0.00784073072596604,
  0.005182738749548549, -0.0006079372541717829]
support: contact
speed: 0.3
