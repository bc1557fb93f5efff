"""Outputs (Sec. III): every quantity's Jacobian and drift against central finite differences.

For a scalar h(q): the Jacobian row J (over MuJoCo's nv = 17 velocity coordinates) is checked
column by column with h(q ⊕ ε e_i) - h(q ⊖ ε e_i), where ⊕ is ``mj_integratePos`` (the free
joint's quaternion cannot be perturbed entry by entry); the drift d (ḧ = J q̈ + d) is checked on
the curve q(t) = q0 ⊕ t q̇, along which MuJoCo's q̈ is zero, so that ḧ(0) = d.  Central
differences: second order (ε = 1e-6) for J and ḣ, the five-point stencil (ε = 1e-3) for ḧ.
Bound: relative error ≤ 1e-6 (drifts and rates relative to max(|value|, 0.01), since some are
zero, e.g. a joint angle's drift).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.control.bezier import Bezier
from contourwalk.control.outputs import OUTPUT_NAMES, OutputFunction, RawRows
from contourwalk.model import coords
from contourwalk.model.biped import Biped
from contourwalk.model.kinematics import Kinematics

TOL = 1e-6
FLOOR = 0.01  # relative-error floor for drifts and rates that may be (near) zero
EPS_J = 1e-6
EPS_D = 1e-3


def simple_gait() -> dict[str, Bezier]:
    """A hand-made Bezier walking pattern (order 5, 7 rows, rows 0-2 zero), step 0.3 m; the right
    stance mirrors y_h2sw (eq. 10).  z_h is curved so that the phase terms of the drift matter."""
    a = np.zeros((7, 6))
    a[3] = np.linspace(-0.15, 0.15, 6)  # x_h2sw
    a[4] = [-0.15, -0.16, -0.165, -0.165, -0.16, -0.15]  # y_h2sw (left stance)
    a[5] = [0.0, 0.05, 0.09, 0.09, 0.05, 0.0]  # z_sw
    a[6] = [0.76, 0.765, 0.77, 0.772, 0.765, 0.76]  # z_h
    aR = a.copy()
    aR[4] *= -1.0
    return {"L": Bezier(a, -0.15, 0.15), "R": Bezier(aR, -0.15, 0.15)}


class Evaluator:
    """Evaluates a list of quantities (or the output stack) at (qpos, qvel[, t])."""

    def __init__(self, biped: Biped):
        self.biped = biped
        self.d = mujoco.MjData(biped.model)
        self.kin = Kinematics(biped)

    def at(self, qpos, qvel):
        m, d = self.biped.model, self.d
        d.qpos[:], d.qvel[:] = qpos, qvel
        mujoco.mj_forward(m, d)
        self.kin.update(d)
        return self.kin

    def shifted(self, qpos, v, t):
        q = qpos.copy()
        mujoco.mj_integratePos(self.biped.model, q, v, t)
        return q


def quantities(ev: Evaluator, rows: dict[str, RawRows]):
    """Every quantity the outputs are made of, with their Jacobians and drifts, at the state last
    evaluated: the six points' coordinates (Kinematics), then the raw rows of both stances
    (x_h, y_h, h_c(q) of eq. 8, the swing foot's tilt: the compiled outputs with a zero pattern)."""
    kin = ev.kin
    vals, J, drift, names = [], [], [], []
    for name, pt in kin.points.items():
        for ax in range(3):
            vals.append(pt.p[ax])
            J.append(pt.J[ax].copy())
            drift.append(pt.drift[ax])
            names.append(f"{name}[{ax}]")
    for stance in ("L", "R"):
        v, Jr, dr = rows[stance](kin, stance)
        vals += list(v)
        J += list(Jr.copy())
        drift += list(dr)
        names += [f"{n} ({stance} stance)" for n in ("x_h", "y_h", *OUTPUT_NAMES[2:])]
    return np.array(vals), np.array(J), np.array(drift), names


def rel(a, b, floor=0.0):
    return np.linalg.norm(np.asarray(a) - np.asarray(b)) / max(np.linalg.norm(b), floor)


def test_quantities_jacobian_and_drift_against_finite_differences(biped, random_states):
    ev = Evaluator(biped)
    rows = {s: RawRows(biped) for s in ("L", "R")}
    nv = biped.nv

    def values(qpos, qvel):
        ev.at(qpos, qvel)
        return quantities(ev, rows)[0]

    worst = {"J": 0.0, "rate": 0.0, "drift": 0.0}
    for stance, qpos, qvel in random_states(8, seed=1):
        ev.at(qpos, qvel)
        _, J, drift, names = quantities(ev, rows)
        # Jacobian, column by column
        Jfd = np.zeros_like(J)
        for i in range(nv):
            e = np.zeros(nv)
            e[i] = 1.0
            Jfd[:, i] = (values(ev.shifted(qpos, e, EPS_J), qvel)
                         - values(ev.shifted(qpos, e, -EPS_J), qvel)) / (2 * EPS_J)
        # rate and drift along q(t) = q0 ⊕ t q̇ (q̈ = 0)
        f = {k: values(ev.shifted(qpos, qvel, k * EPS_D), qvel) for k in (-2, -1, 0, 1, 2)}
        fj = {k: values(ev.shifted(qpos, qvel, k * EPS_J), qvel) for k in (-1, 1)}
        rate_fd = (fj[1] - fj[-1]) / (2 * EPS_J)
        drift_fd = (-f[2] + 16 * f[1] - 30 * f[0] + 16 * f[-1] - f[-2]) / (12 * EPS_D**2)
        for r, name in enumerate(names):
            eJ = rel(Jfd[r], J[r])
            eR = rel(rate_fd[r], J[r] @ qvel, FLOOR)
            eD = rel(drift_fd[r], drift[r], FLOOR)
            worst["J"], worst["rate"], worst["drift"] = (max(worst["J"], eJ), max(worst["rate"], eR),
                                                         max(worst["drift"], eD))
            assert eJ <= TOL, f"{name}: Jacobian relative error {eJ:.2e}"
            assert eR <= TOL, f"{name}: J q̇ against dh/dt, relative error {eR:.2e}"
            assert eD <= TOL, f"{name}: drift {drift[r]:.6g} against FD {drift_fd[r]:.6g} ({eD:.2e})"
    print(f"\n{len(names)} quantities x 8 states: worst relative errors J {worst['J']:.1e}, "
          f"J q̇ {worst['rate']:.1e}, drift {worst['drift']:.1e}")


def test_kinematics_points_and_foot_jacobian(biped, random_states):
    """Kinematics' point Jacobians, drifts and velocities, and the 6-D foot Jacobian's rotational
    part (ω = Jr q̇ against the quaternion's finite difference)."""
    ev = Evaluator(biped)
    for stance, qpos, qvel in random_states(4, seed=2):
        kin = ev.at(qpos, qvel)
        pts = {k: (p.p.copy(), p.J.copy(), p.drift.copy(), p.v.copy()) for k, p in kin.points.items()}
        Jfoot = {s: kin.foot_jacobian(s)[0].copy() for s in ("L", "R")}
        quat0 = {s: ev.d.xquat[biped.foot[s]].copy() for s in ("L", "R")}

        def positions(t, qpos=qpos, qvel=qvel):
            k2 = ev.at(ev.shifted(qpos, qvel, t), qvel)
            return {k: p.p.copy() for k, p in k2.points.items()}, {
                s: ev.d.xquat[biped.foot[s]].copy() for s in ("L", "R")}

        P = {k: positions(k * EPS_D)[0] for k in (-2, -1, 0, 1, 2)}
        Pj, Qj = zip(*(positions(k * EPS_J) for k in (-1, 1)))
        for name, (p, J, drift, v) in pts.items():
            assert np.allclose(J @ qvel, v, atol=1e-12)
            v_fd = (Pj[1][name] - Pj[0][name]) / (2 * EPS_J)
            a_fd = (-P[2][name] + 16 * P[1][name] - 30 * P[0][name] + 16 * P[-1][name] - P[-2][name]) / (
                12 * EPS_D**2)
            assert rel(v_fd, v, FLOOR) <= TOL, name
            assert rel(a_fd, drift, FLOOR) <= TOL, name
        for s in ("L", "R"):
            # world angular velocity from the quaternion's central difference: 2 Im(q̇ q*)
            qd = (Qj[1][s] - Qj[0][s]) / (2 * EPS_J)
            conj = quat0[s] * np.array([1, -1, -1, -1])
            w_fd = np.zeros(4)
            mujoco.mju_mulQuat(w_fd, qd, conj)
            w_fd = 2 * w_fd[1:]
            assert rel(w_fd, Jfoot[s][3:] @ qvel, FLOOR) <= TOL
            assert np.allclose(Jfoot[s][:3], pts[f"sole_{s}"][1])


def s_d(t: float):
    """A desired position with all three derivatives exact (m, m/s, m/s²)."""
    return (0.1 + 0.6 * t + 0.05 * np.sin(3 * t), 0.6 + 0.15 * np.cos(3 * t), -0.45 * np.sin(3 * t))


def simple_sway() -> dict[str, Bezier]:
    """A lateral sway sigma(theta) for simple_gait (m, towards the stance foot), mirrored for the right stance."""
    a = np.array([[-0.004, 0.01, 0.03, 0.035, 0.02, 0.004]])
    return {"L": Bezier(a, -0.15, 0.15), "R": Bezier(-a, -0.15, 0.15)}


@pytest.mark.parametrize("sway", [False, True], ids=["paper", "sway"])
def test_output_function_stack_against_finite_differences(biped, random_states, sway):
    """y = h(t, q) of eq. (11) + swing tilt: J and drift (with ∂²h/∂t² and the phase terms); with a
    sway the contour row is y_h - sigma(theta)."""
    phi = simple_gait()
    out = OutputFunction(biped, phi, simple_sway() if sway else None)
    ev = Evaluator(biped)
    out.bind(ev.d)
    nv = biped.nv
    t0 = 0.4

    def y_at(qpos, qvel, stance, x_st, t):
        kin = ev.at(qpos, qvel)
        y, yd, J, dr = out.evaluate(kin, stance, x_st, t, s_d(t))
        return y.copy(), yd.copy(), J.copy(), dr.copy()

    worst = [0.0, 0.0, 0.0]
    rng = np.random.default_rng(4)
    for stance, qpos, qvel in random_states(8, seed=3):
        # the stance foot's x so that the phase theta = x_h - x_st is inside the step
        ev.at(qpos, qvel)
        x_st = float(ev.d.site_xpos[biped.site_hip][0]) - rng.uniform(-0.1, 0.1)
        y, yd, J, dr = y_at(qpos, qvel, stance, x_st, t0)
        assert np.all(np.isfinite(y)) and J.shape == (11, nv)
        Jfd = np.zeros_like(J)
        for i in range(nv):
            e = np.zeros(nv)
            e[i] = 1.0
            Jfd[:, i] = (y_at(ev.shifted(qpos, e, EPS_J), qvel, stance, x_st, t0)[0]
                         - y_at(ev.shifted(qpos, e, -EPS_J), qvel, stance, x_st, t0)[0]) / (2 * EPS_J)
        # along (t0 + τ, q0 ⊕ τ q̇): ẏ and ÿ = J·0 + drift
        f = {k: y_at(ev.shifted(qpos, qvel, k * EPS_D), qvel, stance, x_st, t0 + k * EPS_D)[0]
             for k in (-2, -1, 0, 1, 2)}
        fj = {k: y_at(ev.shifted(qpos, qvel, k * EPS_J), qvel, stance, x_st, t0 + k * EPS_J)[0] for k in (-1, 1)}
        yd_fd = (fj[1] - fj[-1]) / (2 * EPS_J)
        ydd_fd = (-f[2] + 16 * f[1] - 30 * f[0] + 16 * f[-1] - f[-2]) / (12 * EPS_D**2)
        for r in range(11):
            eJ, eR, eD = rel(Jfd[r], J[r]), rel(yd_fd[r], yd[r], FLOOR), rel(ydd_fd[r], dr[r], FLOOR)
            worst = [max(worst[0], eJ), max(worst[1], eR), max(worst[2], eD)]
            assert eJ <= TOL, f"output {r}: Jacobian relative error {eJ:.2e}"
            assert eR <= TOL, f"output {r}: ẏ relative error {eR:.2e}"
            assert eD <= TOL, f"output {r}: drift {dr[r]:.6g} against FD {ydd_fd[r]:.6g} ({eD:.2e})"
    print(f"\noutput stack x 8 states: worst relative errors J {worst[0]:.1e}, ẏ {worst[1]:.1e}, "
          f"drift {worst[2]:.1e}")


def test_output_function_values_on_the_pattern(biped):
    """On a pose built by the inverse map from phi(theta), y = 0 (the walking pattern holds)."""
    phi = simple_gait()
    out = OutputFunction(biped, phi)
    ev = Evaluator(biped)
    out.bind(ev.d)
    for stance in ("L", "R"):
        sg = 1.0 if stance == "L" else -1.0
        for theta in (-0.1, 0.0, 0.12):
            h = phi[stance](theta)
            q = coords.inverse_map(biped, theta, -sg * 0.15, h, stance)
            coords.qpos_from_paper(biped, q, stance, foot_xy=(0.4, sg * 0.15), data=ev.d)
            kin = ev.at(ev.d.qpos.copy(), np.zeros(biped.nv))
            x_h = kin.points["hip"].p[0]
            y, _, _, _ = out.evaluate(kin, stance, 0.4, 0.0, (x_h, 0.0, 0.0))
            assert abs(out.theta - theta) < 1e-12
            assert np.abs(y[2:9]).max() < 1e-9, (stance, theta, y)
            assert np.abs(y[9:11]).max() < 1e-9  # qpos_from_paper levels the swing sole
            assert abs(y[1]) < 1e-9 and abs(y[0]) < 1e-12
