"""A standing start: the robot on both feet, and the plan of the double-support domain that brings it
onto the first single-support step of the gait (docs/ground.md, "Standing start").

The keyframe puts both feet where the first step's θ0 configuration has them (the stance foot at x_st,
the trailing foot where the gait's swing foot starts, φ₄(θ0), φ₅(θ0)), and the hip and trunk at the
scenario's initial errors: x_h = s_d(0) + error, y_h = error, z_h = φ₇(θ0) + error, θ_ph = error.  x_st is
placed so that the hip reaches θ0 (θ = x_h − x_st, eq. 11) when s_d(t) reaches it at the planned lift-off
t_lift.  In double support the hip's references end at t_lift on the gait's own state at θ0 (value, rate,
acceleration), so that single support continues them; the lateral one is designed so that the
centre of pressure of a linear inverted pendulum at the hip stays inside the two soles throughout and
inside the stance sole over the last ``window`` s, where the trailing foot unloads.
"""

from __future__ import annotations

from dataclasses import dataclass

import daqp
import mujoco
import numpy as np

from contourwalk.control import kernel
from contourwalk.control.gait import Gait
from contourwalk.control.manifold import ManifoldEvaluator
from contourwalk.control.outputs import pattern, work
from contourwalk.model import foot
from contourwalk.model.biped import Biped
from contourwalk.model.kinematics import Frame, Point, bind, robot

POLY = np.polynomial.polynomial
Z_H = 6  # phi_7 (z_h) in the gait's rows


def quintic(start: tuple, end: tuple, T: float) -> np.ndarray:
    """Coefficients (increasing powers of t) of the quintic from (x, ẋ, ẍ) = ``start`` at t = 0 to
    ``end`` at t = T (s)."""
    x0, v0, a0 = start
    x1, v1, a1 = end
    A = np.array([[T**3, T**4, T**5], [3 * T**2, 4 * T**3, 5 * T**4], [6 * T, 12 * T**2, 20 * T**3]])
    b = np.array([x1 - (x0 + v0 * T + 0.5 * a0 * T**2), v1 - (v0 + a0 * T), a1 - a0])
    return np.r_[x0, v0, 0.5 * a0, np.linalg.solve(A, b)]


def evaluate(c: np.ndarray, t: float, T: float) -> tuple[float, float, float]:
    """(x, ẋ, ẍ) of the polynomial c at t clamped to [0, T]."""
    t = min(max(t, 0.0), T)
    return (float(POLY.polyval(t, c)), float(POLY.polyval(t, POLY.polyder(c))),
            float(POLY.polyval(t, POLY.polyder(c, 2))))


def lateral_reference(T: float, y0: float, end: tuple, support: tuple, stance: tuple, window: float,
                      omega2: float, offset: float = 0.0, extra: int = 10, grid: int = 121) -> np.ndarray:
    """The hip's lateral reference c(t) on [0, T] (polynomial coefficients, m): from (y0, 0, 0) to
    ``end`` = (c, ċ, c̈) at T, with the centre of pressure of a linear inverted pendulum
    p = c + offset − c̈/ω² inside ``support`` = (lo, hi) (m) throughout and inside ``stance`` over the
    last ``window`` s; the least jerk ∫ c⃛² dt.  The quintic through the ends plus
    (t (T − t))³ Σ a_j (t/T)^j, j < ``extra``, solved for a by a QP (DAQP).  Raises ValueError where
    no such c exists."""
    base = quintic((y0, 0.0, 0.0), end, T)
    w3 = POLY.polypow([0.0, T, -1.0], 3)
    basis = [POLY.polymul(w3, np.r_[np.zeros(j), 1.0 / T**j]) for j in range(extra)]
    ts = np.linspace(0.0, T, grid)

    def d(c, k):
        return POLY.polyval(ts, POLY.polyder(c, k)) if len(c) > k else np.zeros_like(ts)

    pb = d(base, 0) + offset - d(base, 2) / omega2
    Pj = np.array([d(b, 0) - d(b, 2) / omega2 for b in basis]).T
    Jb, Jj = d(base, 3), np.array([d(b, 3) for b in basis]).T
    H = 2.0 * Jj.T @ Jj * (T / grid) + 1e-12 * np.eye(extra)
    f = 2.0 * Jj.T @ Jb * (T / grid)
    last = ts >= T - window
    lo = np.where(last, stance[0], support[0]) - pb
    hi = np.where(last, stance[1], support[1]) - pb
    x, _, flag, _ = daqp.solve(H, f, Pj, hi, lo, np.zeros(grid, dtype=np.int32))
    if flag < 1:
        raise ValueError(f"no lateral reference keeps the centre of pressure in the support (DAQP exit {flag}): "
                         "a longer double support is needed")
    c = base.copy()
    for a, b in zip(x, basis):
        c = POLY.polyadd(c, a * b)
    return c


@dataclass
class StandingPlan:
    """The double-support domain's plan: the first step's gait, the stance foot's x_st (m), the planned
    lift-off t_lift (s), the unloading window (s), the references of y_h and z_h (polynomials in t, m)."""

    gait: Gait
    x_st: float
    t_lift: float
    window: float
    y_ref: np.ndarray
    z_ref: np.ndarray
    qpos_nominal: np.ndarray  # the keyframe without errors

    def hip_reference(self, t: float) -> tuple[tuple, tuple]:
        """((y, ẏ, ÿ), (z, ż, z̈)) of the hip's lateral and vertical references at t (m, m/s, m/s²)."""
        return evaluate(self.y_ref, t, self.t_lift), evaluate(self.z_ref, t, self.t_lift)


def feet_poses(biped: Biped, qpos: np.ndarray) -> dict:
    """{side: (sole site position (3,), foot quaternion (4,))} at qpos."""
    d = mujoco.MjData(biped.model)
    d.qpos[:] = qpos
    mujoco.mj_kinematics(biped.model, d)
    return {s: (d.site_xpos[biped.sole[s]].copy(), d.xquat[biped.foot[s]].copy()) for s in "LR"}


def keyframe(biped: Biped, gait: Gait, x_st: float, hip: np.ndarray, trailing_offset=(0.0, 0.0),
             iters: int = 50, tol: float = 1e-12) -> np.ndarray:
    """qpos standing on both feet at rest: the feet as in the left stance's θ0 configuration of ``gait``
    with its stance sole at x_st (the trailing foot moved by ``trailing_offset`` (dx, dy), m), and
    [x_h, y_h, θ_rh, θ_ph, z_h] = ``hip`` (m, rad) by Newton steps (least squares: the pelvis' pitch is
    fixed by the two flat feet, so the trunk joint q9 follows θ_ph)."""
    ev = ManifoldEvaluator(biped, gait)
    q = ev.configuration("L", gait.theta0, x_st)
    feet = feet_poses(biped, q)
    feet["R"][0][:2] += np.asarray(trailing_offset, float)
    m = biped.model
    d = mujoco.MjData(m)
    d.qpos[:] = q
    d.qpos[0] = hip[0]
    rb, wk = robot(biped), work(biped.nv, m.nu)
    pat = pattern(gait.phis())  # (only the raw rows' values are used: phi_2 = phi_3 = 0)
    wk.step[0].stance, wk.step[0].x_st = 0, x_st
    dat = bind(m, d)
    target = np.asarray(hip, float)
    kin, H = wk.kinematics, Point.HIP
    for _ in range(iters):
        mujoco.mj_forward(m, d)
        kernel.linearize_entry(dat, rb, pat, np.zeros(3), wk)
        res, jac = [], []
        for s, site, frame in (("L", Point.SOLE_L, Frame.FOOT_L), ("R", Point.SOLE_R, Frame.FOOT_R)):
            p, quat = feet[s]
            e = np.zeros(3)
            mujoco.mju_subQuat(e, d.xquat[biped.foot[s]], quat)  # (body axes)
            res += [d.site_xpos[biped.sole[s]] - p, d.xmat[biped.foot[s]].reshape(3, 3) @ e]
            jac += [kin.jacobian[site], kin.rotation_jacobian[frame]]
        raw = np.array([kin.position[H, 0], kin.position[H, 1], wk.y[3], wk.y[4], kin.position[H, 2]])
        J = np.vstack(jac + [wk.A[6 + 0], kin.jacobian[H, 1], wk.A[6 + 3], wk.A[6 + 4], kin.jacobian[H, 2]])
        r = np.concatenate(res + [raw - target])
        if np.max(np.abs(r)) < tol:
            return d.qpos.copy()
        mujoco.mj_integratePos(m, d.qpos, np.linalg.lstsq(J, -r, rcond=None)[0], 1.0)
    raise ValueError(f"no standing pose has these initial errors (residual {np.max(np.abs(r)):.2g})")


def plan(biped: Biped, gait: Gait, s_d, t_lift: float, window: float = 0.1, margin: float = 0.02) -> StandingPlan:
    """The standing start's plan for lift-off at t_lift (s) onto the left stance of ``gait``: x_st, the
    nominal keyframe and the hip's references (see the module's docstring).  ``margin`` (m): the
    designed centre of pressure stays this far inside the soles."""
    sd0, (s1, v1, a1) = s_d(0.0), s_d(t_lift)
    x_st = s1 - gait.theta0
    th = gait.theta0 + 1e-12  # (just inside the step: the pattern's own derivatives at θ0)
    sg, dsg, ddsg = (float(v[0]) for v in gait.sigma("L").extended(th))
    ph, dph, ddph = (v[Z_H] for v in gait.phi("L").extended(th))
    y_end = (sg, dsg * v1, ddsg * v1**2 + dsg * a1)  # y = σ(θ), ẏ = σ' θ̇, ÿ = σ'' θ̇² + σ' θ̈ with θ̇ = ṡ_d
    z_end = (float(ph), float(dph) * v1, float(ddph) * v1**2 + float(dph) * a1)
    q0 = keyframe(biped, gait, x_st, np.array([sd0[0], 0.0, 0.0, 0.0, z_end[0]]))
    d = mujoco.MjData(biped.model)
    d.qpos[:] = q0
    mujoco.mj_kinematics(biped.model, d)
    mujoco.mj_comPos(biped.model, d)
    com = d.subtree_com[biped.pelvis]
    edges = {}
    for s in "LR":
        cy = d.site_xpos[biped.sole[s]][1] + float(foot.sole_center(biped.params, s)[1])
        edges[s] = (cy - 0.5 * biped.params.foot_width + margin, cy + 0.5 * biped.params.foot_width - margin)
    y_ref = lateral_reference(t_lift, 0.0, y_end, (edges["R"][0], edges["L"][1]), edges["L"], window,
                              biped.params.gravity / float(com[2]), float(com[1] - q0[1]))
    z_ref = quintic((z_end[0], 0.0, 0.0), z_end, t_lift)
    return StandingPlan(gait, x_st, t_lift, window, y_ref, z_ref, q0)


def initial_pose(biped: Biped, p: StandingPlan, s_d, errors: np.ndarray) -> np.ndarray:
    """The keyframe with the scenario's initial errors (errors: the 11 output errors of
    config.schema.ERROR_KEYS): position, contour, theta_rh, theta_ph, z_h move the hip and trunk;
    x_h2sw, y_h2sw move the trailing foot; q9 must be zero (the two flat feet fix the pelvis' pitch:
    q9 follows θ_ph); z_sw and the swing foot's tilt must be zero (the foot stands on the ground)."""
    if errors[2] != 0.0 or errors[7] != 0.0 or errors[9] != 0.0 or errors[10] != 0.0:
        raise ValueError("a standing start has no q9, z_sw or swing-foot tilt error")
    hip = np.array([s_d(0.0)[0] + errors[0], errors[1], errors[3], errors[4], p.z_ref[0] + errors[8]])
    return keyframe(biped, p.gait, p.x_st, hip, (errors[5], errors[6]))
