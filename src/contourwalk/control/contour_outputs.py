"""The contouring outputs of eq. (11) along a curved contour, for the hip-yaw biped (13 outputs).

The paper's outputs with the X_w axis replaced by the contour's curvilinear coordinates
(contourwalk.control.contour): x_h -> r_m (the arc length of the hip's closest point), y_h -> r_c
(its signed distance), and the walking pattern in the path's frame:

    y = [r_m - s_d(t), r_c - sigma(theta), q9, theta_r,h, theta_p,h, x_h2sw, y_h2sw, z_sw, z_h,
         n_x,sw, n_y,sw, psi_H - psi(r_m), psi_sw - psi(r_m,sw)]

theta = r_m - r_m,st (the hip's progress along the path from the stance foot's closest point);
x_h2sw = r_m,sw - r_m and y_h2sw = r_c,sw - r_c (the swing sole's curvilinear position from the
hip's); theta_p,h is the trunk's lean along the tangent at the hip; psi_H, psi_sw the headings of
the pelvis's and the swing foot's x axes against the tangent psi at their closest points (the two
yaw hinges make them outputs; the swing foot lands pointing along the tangent at its landing
point).  On ``{type: line}`` every row is the kernel's (contourwalk.control.kernel.outputs) exactly.
The rows' Jacobians and drifts follow by the chain rule (contour.chain).
"""

from __future__ import annotations

from math import atan2, pi

import numpy as np
from numba import njit

from contourwalk.control import contour as cg
from contourwalk.control.bezier import bezier
from contourwalk.control.dynamics import solve_for
from contourwalk.control.kernel import pd
from contourwalk.control.outputs import height_rows, hip_roll_row, subtract_pattern, swing_tilt_rows, trunk_joint_row
from contourwalk.model.kinematics import SOLE, Frame, Point, kinematics
from contourwalk.model.linalg import matvec as _matvec

HIP, TRUNK_TOP, PELVIS = Point.HIP, Point.TRUNK_TOP, Frame.PELVIS

NY_YAW = 13
OUTPUT_NAMES_YAW = ("r_m - s_d", "r_c", "q9", "theta_rh", "theta_ph", "x_h2sw", "y_h2sw", "z_sw", "z_h",
                    "swing_nx", "swing_ny", "psi_hip", "psi_swing")
# track: [hint for the hip's closest point, the swing sole's, r_m of the stance foot (m)]
HINT_HIP, HINT_SWING, S_STANCE = range(3)


@njit(cache=True)
def _wrap(a):
    return a - 2.0 * pi * np.floor((a + pi) / (2.0 * pi))


@njit(cache=True)
def heading(R, Jr, dr, om, J):
    """psi = atan2(e_y, e_x) of a body's x axis e = R e_x: value, Jacobian row into J, drift.
    ė = ω × e; the drift of ë is J̇_r q̇ × e + ω × (ω × e)."""
    ex, ey, ez = R[0], R[3], R[6]
    rho2 = ex * ex + ey * ey
    for j in range(J.shape[0]):
        J[j] = Jr[2, j] - ez * (ex * Jr[0, j] + ey * Jr[1, j]) / rho2
    edx, edy = om[1] * ez - om[2] * ey, om[2] * ex - om[0] * ez
    edz = om[0] * ey - om[1] * ex
    wx, wy = om[1] * edz - om[2] * edy, om[2] * edx - om[0] * edz  # ω × ė = ω × (ω × e)
    ax, ay = dr[1] * ez - dr[2] * ey + wx, dr[2] * ex - dr[0] * ez + wy
    drift = (ex * ay - ey * ax) / rho2 - 2.0 * (ex * edx + ey * edy) * (ex * edy - ey * edx) / rho2**2
    return atan2(ey, ex), drift


@njit(cache=True)
def curved_outputs(dat, rb, pat, s_d, wk, segments, track, loc_hip, loc_sw, scratch):
    """y, J (into A's last rows), drift and ẏ of the 13 outputs above at the points and frames in
    wk.kinematics; theta, its rate and the phase fraction into wk.step.
    ``track`` (3,): the closest points' hints and the stance foot's r_m; loc_*: (contour.LOCATE,)
    scratch for the hip's and the swing sole's closest points; scratch: (nv,)."""
    step = wk.step[0]
    st = step.stance
    sw = 1 - st
    kin = wk.kinematics
    p, Jp, dp, vp, y, J, drift = kin.position, kin.jacobian, kin.drift, kin.velocity, wk.y, wk.A[6:], wk.drift
    so = SOLE[sw]
    cg.locate(segments, p[HIP, 0], p[HIP, 1], track[HINT_HIP], loc_hip)
    cg.locate(segments, p[so, 0], p[so, 1], track[HINT_SWING], loc_sw)
    track[HINT_HIP], track[HINT_SWING] = loc_hip[cg.S], loc_sw[cg.S]
    lh, ls = loc_hip, loc_sw
    vh0, vh1, vs0, vs1 = vp[HIP, 0], vp[HIP, 1], vp[so, 0], vp[so, 1]
    # r_m of the hip: value, Jacobian (row 0), drift; the phase theta = r_m - r_m,st (m)
    y[0] = lh[cg.S] - s_d[0]
    d_s = cg.chain(lh[cg.S_X], lh[cg.S_Y], lh[cg.S_XX], lh[cg.S_XY], lh[cg.S_YY], Jp[HIP, 0], Jp[HIP, 1],
                   vh0, vh1, dp[HIP, 0], dp[HIP, 1], J[0])
    Jth = J[0]
    drift[0] = d_s - s_d[2]
    theta = lh[cg.S] - track[S_STANCE]
    thd = lh[cg.S_X] * vh0 + lh[cg.S_Y] * vh1
    step.theta, step.theta_dot = theta, thd
    step.phase_fraction = (theta - pat.theta0) / (pat.theta_end - pat.theta0)
    ph, dph, ddph = wk.pattern[0], wk.pattern[1], wk.pattern[2]
    bezier(pat.a[st], pat.theta0, pat.theta_end, theta, ph, dph, ddph, pat.basis)
    # r_c of the hip (row 1)
    y[1] = lh[cg.RC]
    drift[1] = cg.chain(lh[cg.RC_X], lh[cg.RC_Y], lh[cg.RC_XX], lh[cg.RC_XY], lh[cg.RC_YY], Jp[HIP, 0],
                        Jp[HIP, 1], vh0, vh1, dp[HIP, 0], dp[HIP, 1], J[1])
    # q9, theta_r,h = asin(dz / w) (the straight line's rows)
    trunk_joint_row(dat, rb, y, J, drift, 2)
    hip_roll_row(p, Jp, dp, vp, st, rb.w, y, J, drift, 3)
    # theta_p,h = atan2(dx, dz), dx the trunk top's lean along the tangent t at the hip's closest point:
    # dx = t·(top - H)_xy with t = (cos psi, sin psi), ṫ = psi̇ n
    ct, stn = np.cos(lh[cg.PSI]), np.sin(lh[cg.PSI])
    kap = lh[cg.CURV]
    ex, ey = p[TRUNK_TOP, 0] - p[HIP, 0], p[TRUNK_TOP, 1] - p[HIP, 1]
    vx_, vy_ = vp[TRUNK_TOP, 0] - vp[HIP, 0], vp[TRUNK_TOP, 1] - vp[HIP, 1]
    dx = ct * ex + stn * ey
    en = -stn * ex + ct * ey  # the lean along the normal
    psid = kap * thd  # psi̇ at the hip's closest point
    dz = p[TRUNK_TOP, 2] - p[HIP, 2]
    r2 = dx * dx + dz * dz
    gx, gz = dz / r2, -dx / r2
    hxx, hzz, hxz = -2 * dx * dz / r2**2, 2 * dx * dz / r2**2, (dx * dx - dz * dz) / r2**2
    # dx's Jacobian: t·(J_top - J_H) + en kappa J_s; its drift: t·(drift) + 2 psi̇ n·(v) - psi̇² dx + en kappa s̈_drift
    vxx = ct * vx_ + stn * vy_ + en * psid
    vzz = vp[TRUNK_TOP, 2] - vp[HIP, 2]
    y[4] = atan2(dx, dz)
    for j in range(rb.nv):
        jdx = ct * (Jp[TRUNK_TOP, 0, j] - Jp[HIP, 0, j]) + stn * (Jp[TRUNK_TOP, 1, j] - Jp[HIP, 1, j]) + en * kap * Jth[j]
        J[4, j] = gx * jdx + gz * (Jp[TRUNK_TOP, 2, j] - Jp[HIP, 2, j])
    ddx = (ct * (dp[TRUNK_TOP, 0] - dp[HIP, 0]) + stn * (dp[TRUNK_TOP, 1] - dp[HIP, 1])
           + 2.0 * psid * (-stn * vx_ + ct * vy_) - psid * psid * dx + en * kap * d_s)
    drift[4] = gx * ddx + gz * (dp[TRUNK_TOP, 2] - dp[HIP, 2]) + hxx * vxx * vxx + 2 * hxz * vxx * vzz + hzz * vzz * vzz
    # x_h2sw = r_m,sw - r_m, y_h2sw = r_c,sw - r_c
    y[5] = ls[cg.S] - lh[cg.S]
    d5 = cg.chain(ls[cg.S_X], ls[cg.S_Y], ls[cg.S_XX], ls[cg.S_XY], ls[cg.S_YY], Jp[so, 0], Jp[so, 1],
                  vs0, vs1, dp[so, 0], dp[so, 1], J[5])
    drift[5] = d5 - d_s
    for j in range(rb.nv):
        J[5, j] -= Jth[j]
    y[6] = ls[cg.RC] - lh[cg.RC]
    d6 = cg.chain(ls[cg.RC_X], ls[cg.RC_Y], ls[cg.RC_XX], ls[cg.RC_XY], ls[cg.RC_YY], Jp[so, 0], Jp[so, 1],
                  vs0, vs1, dp[so, 0], dp[so, 1], J[6])
    drift[6] = d6 - drift[1]
    for j in range(rb.nv):
        J[6, j] -= J[1, j]
    # z_sw, z_h; the swing foot level (the straight line's rows)
    height_rows(p, Jp, dp, so, Jth, y, J, drift, 7, 8)
    R = dat.xmat[rb.feet[sw]]
    frame = Frame.FOOT_L.value + sw
    Jr, al, om = kin.rotation_jacobian[frame], kin.rotation_drift[frame], kin.angular_velocity[frame]
    swing_tilt_rows(R, Jr, al, om, y, J, drift, 9)
    # the pelvis's heading against the tangent at the hip's closest point: psi = psi_0 + kappa (r_m - s_0)
    v11, d11 = heading(dat.xmat[rb.bodies[HIP]], kin.rotation_jacobian[PELVIS], kin.rotation_drift[PELVIS],
                       kin.angular_velocity[PELVIS], J[11])
    y[11] = _wrap(v11 - lh[cg.PSI])
    drift[11] = d11 - kap * d_s
    for j in range(rb.nv):
        J[11, j] -= kap * Jth[j]
    # the swing foot's heading against the tangent at its own closest point
    v12, d12 = heading(R, Jr, al, om, J[12])
    ks = ls[cg.CURV]
    y[12] = _wrap(v12 - ls[cg.PSI])
    d_ss = d5  # the swing sole's r_m drift
    drift[12] = d12 - ks * d_ss
    for j in range(rb.nv):
        J[12, j] -= ks * (J[5, j] + Jth[j])
    # minus the pattern: r_c - sigma(theta), h_c - phi(theta), by the chain rule through theta
    subtract_pattern(y, J, drift, ph, dph, ddph, Jth, d_s, thd, 1)
    _matvec(J, dat.qvel, wk.ydot)
    wk.ydot[0] -= s_d[1]


@njit(cache=True)
def curved_linearize(dat, rb, pat, s_d, wk, segments, track, loc_hip, loc_sw, scratch):
    """The points and frames (contourwalk.model.kinematics), then the 13 outputs."""
    kinematics(dat, rb, wk.kinematics)
    curved_outputs(dat, rb, pat, s_d, wk, segments, track, loc_hip, loc_sw, scratch)


@njit(cache=True)
def curved_control(dat, rb, pat, cmd, s_d, wk, segments, track, loc_hip, loc_sw, scratch):
    """The contouring controller along the contour: the outputs, the PD law (eq. 13), the stance solve
    (eq. 12); the torques in wk.u.  False where [J_st; J_y] is singular."""
    curved_linearize(dat, rb, pat, s_d, wk, segments, track, loc_hip, loc_sw, scratch)
    pd(cmd, wk)
    return solve_for(dat, rb, wk)
