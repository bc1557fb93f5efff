# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.
# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);
# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.
name: handmade
order: 5
theta0: -0.15
theta_end: 0.15
coefficients:
  q9: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_rh: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  theta_ph: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  x_h2sw: [-0.15, -0.09, -0.03, 0.03, 0.09, 0.15]
  y_h2sw: [-0.15, -0.16, -0.165, -0.165, -0.16, -0.15]
  z_sw: [0.0, 0.05, 0.09, 0.09, 0.05, 0.0]
  z_h: [0.76, 0.76, 0.76, 0.76, 0.76, 0.76]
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
margins: {}
notes: hand-made starting gait (A1 only)
