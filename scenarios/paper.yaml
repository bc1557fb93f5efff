# The paper's scenario (Sec. VI.B): track the X_w axis and s_d(t) = 2.3 e^(-0.3 (t + 0.5)) + 0.6 t - 2.2 m
# with Kp = 841, Kd = 58 (double pole at -29 rad/s), the stance foot held in full static contact.
name: paper
description: >
  Sec. VI.B of the paper in MuJoCo: left stance at t = 0 with a 2 cm contour error, a 2 cm position
  error and small walking-pattern errors; the biped must converge to the X_w axis and to s_d(t).
duration: 15.0
support: held
gait: default
controller:
  type: contouring
  kp: 841.0
  kd: 58.0
s_d:
  type: paper          # 2.3 exp(-0.3 (t + 0.5)) + 0.6 t - 2.2
initial:
  phase: 0.1           # start 10 % into the first step
  errors:              # y(0): output errors at t = 0 (m, rad); ẏ(0) = 0
    position: 0.02     # x_h - s_d(0)
    contour: 0.02      # y_h
    z_h: 0.005
    theta_ph: 0.02
    x_h2sw: 0.01
video:
  fps: 30
  width: 640
  height: 480
