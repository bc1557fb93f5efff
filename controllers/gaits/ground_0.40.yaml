# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: ground
order: 6
theta0: -0.05
theta_end: 0.07000099999999768
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.07000099999999768, -0.09001076074126664, -0.10067095181541712, -0.0567698444931214, 0.005030467839430995,
    0.06804527906369129, 0.05]
  y_h2sw: [-0.1107150829847942, -0.11599323461664443, -0.11871757900230993, -0.11955072524570207, -0.11794374356007259,
    -0.11467142163944254, -0.1092849170152058]
  z_sw: [0.0, 6.4864140162443625e-06, 0.04286080993665729, 0.06696716683917518, 0.039481951481234685,
    0.0015733751419655573, 0.0]
  z_h: [0.690457112975488, 0.6902703686182549, 0.6894218141447399, 0.6912783507504545, 0.6895954317849663,
    0.6905862971659843, 0.690457112975488]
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
margins: {'A1[x_h - s_d]': 0.0, 'A1[y_h]': 9.367506770274758e-17, 'A1[q9]': 0.0, 'A1[theta_rh]': 0.0,
  'A1[theta_ph]': 1.0408340855860838e-16, 'A1[x_h2sw]': 1.8041124150158794e-16, 'A1[y_h2sw]': 1.249000902703301e-16,
  'A1[z_sw]': 5.557416266030665e-17, 'A1[z_h]': 5.551115123125783e-16, 'A1[swing_nx]': 1.1107628245019211e-16,
  'A1[swing_ny]': 6.938893903907231e-18, 'A1[theta+ - theta0]': 1.942890293094024e-16, 'A2[thetadot+/thetadot- - 1]': 1.1102230246251565e-16,
  'A3[x_h - s_d]': 1.1102230246251565e-16, 'A3[y_h]': 1.0547118733938987e-15, 'A3[q9]': 0.04833145336895655,
  'A3[theta_rh]': 0.013086585197109542, 'A3[theta_ph]': 8.881754476614162e-16, 'A3[x_h2sw]': 3.552713678800501e-15,
  'A3[y_h2sw]': 7.216449660063518e-16, 'A3[z_sw]': 1.739705384959378e-14, 'A3[z_h]': 2.867497905789662e-15,
  'A3[swing_nx]': 0.0019815245040159524, 'A3[swing_ny]': 0.011093295598552317, 'A1-A3 paper rows, exact (max)': 1.739705384959378e-14,
  eq16.residual: 3.3306690738754696e-16, eq16.knee_branch: 1.131985698231221, touchdown.z_sw(theta*): 0.0,
  touchdown.dz_sw/dtheta(theta*): -0.07866810153076663, liftoff.dz_sw/dtheta(theta0): 0.00032431799816223973,
  impact.normal_impulse: 0.13144102875578476, impact.friction_ratio: 0.5999923920275544, impact.cop_margin: 0.05073847558400127,
  impact.old_stance_vz_min: -0.0009990000000069863, impact.assumptions_hold: 1.0, clearance.mid_step: 0.04037443636543397,
  clearance.z_sw_inside: 9.851562499999893e-05, clearance.profile: 9.999999965003281e-07, knee.min_flexion: 1.131985698231221,
  joint_limits.min_margin: 0.4475273287474202, decoupling.cond_max: 31.28001605941655, contact.normal_force_min: 352.14576727150205,
  contact.friction_ratio_max: 0.19727398343431318, contact.cop_margin_min: 0.014389174023811888, feet.lateral_gap_min: 0.009999314675244675,
  cost: 20218.108742474662, smoothness.x_h2sw: 0.862061111380527, smoothness.y_h2sw: 0.004112608805074546,
  smoothness.z_sw: 0.31178439377358813, smoothness.z_h: 6.433442484724709e-05, torque.max_abs: 77.41124498547649,
  step_length: 0.12000099999999768}
notes: 'gait optimize: SLSQP, 21 iterations, 517 evaluations, 15.8 s; cost = integral of |u|^2 per metre
  at 0.4 m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by 0.05 rad/m (not exactly reachable
  with a downward touchdown velocity, docs/gait.md); the swing-tilt rows are reported.'
sway: [0.0007150829847941962, 0.006022269010352417, 0.008109561217160942, 0.009441377530478383, 0.007135694069289687,
  0.00467142163944254, -0.0007150829847941962]
support: contact
speed: 0.4
