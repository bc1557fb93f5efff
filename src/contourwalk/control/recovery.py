"""A recovery step: after a large push along the line, the swing foot on a trajectory of time, not of the phase.

The walking pattern's swing rows are h_c(q) − φ(θ) with θ = x_h − x_st (eq. 9-11): the step's timing and the
foot's path follow the hip's progress.  After a backward push that stops the hip behind the stance foot, θ
stops and the swing foot hangs (20 N·s at 3.24 s: 1.1 s), where the capture point asks for a step back.

When a recovery swing starts.  The capture point's error along the line, e_ξ = e + ė/ω (e = x_h − s_d,
ω = √(g/z_h); the e_ξ of contourwalk.control.stepping), beyond ``threshold``, and (behind) the capture point
ξ = x_h + ẋ_h/ω itself behind the stance sole's heel less ``heel_margin``: where the CoP in the sole can no
longer bring the hip over the foot.  (A push that stops the hip over the sole is left to the ankle: the phase
goes on once the hip moves again.)  Ahead only with ``forward`` (measured worse, docs/ground.md).

The recovery swing.  In place of the x_h2sw, y_h2sw, z_sw rows, the swing sole's world position tracks r(t):

    y_sw = p_sw(q) − r(t)     (J = ∂p_sw/∂q, ÿ = J q̈ + J̇ q̇ − r̈; the other rows keep the gait's pattern in θ)

r(t) is a quintic in time from the reference's own state (position, rate and acceleration: the output error is
continuous at the switch) to the landing target at t_end with zero rate and acceleration, planned again from its
own state whenever the target moves (the same polynomial where it does not); the height goes first to at least
``clearance`` at the swing's middle, then down to arrive at ``land_speed``.  The rest of the swing lasts the
gait's remaining time at its own speed, (1 − f) L / ṡ_d (f the phase fraction at the start, L the step length),
at least ``shortest``; the guard's phase fraction is the larger of θ's and this clock's.  With ``sway_clock`` the
sway σ is taken on the same clock (θ_c from θ at the start to θ* at t_end) instead of θ.

The landing target along the line (Raibert's rule on the gait): x = x̂_h + k_T v + gain (v − v_des)/ω, x̂_h = x_h +
v τ the hip at the landing (v = ẋ_h, τ the time left), k_T = φ₄(θ*)/ṡ_d (the gait lands φ₄(θ*) = 6.5 cm ahead of
the hip at 0.45 m/s), v_des = ṡ_d plus the position row's rate target (eq. 13's −(Kp/Kd) e limited to the catch-up
rate, contourwalk.control.kernel.pd); x − x̂_h within [−max_backward, max_forward].  Sideways the gait's landing
point σ(θ*) + φ₅(θ*), moved outwards by e_ξ's lateral part (at most ``max_step``).  Held from ``freeze`` of the
recovery swing on.

After a recovery landing the phase restarts at θ0 (ContouringController.set_stance: x_st = x_h − θ0).  The next
step is a recovery swing as well (from the trailing foot as it stands, for a whole step L/ṡ_d) while the speed's
capture-point error |ẋ_h − v_des|/ω exceeds ``exit``; otherwise it is the gait's, with the swing rows' error at its
start (the trailing foot is not where φ(θ0) has it) faded out over the first ``fade`` of the step in θ:
r(θ) = φ(θ) + d₀ (1 − β), β the quintic smoothstep of the phase fraction (C²: φ's rate and acceleration take over).

What it does to A1–A3 and the contour output: a recovery swing leaves the zero-dynamics manifold in its swing
rows; its landing is not φ(θ*) (moved and re-timed), so that step's hybrid invariance is not held.  With the
phase restarted at θ0 the next step's pattern rows start where the gait's do, its swing rows' mismatch is faded
out, and the fade step lands at the gait's φ(θ*): A1–A3 hold again from the step after it, and what is left off
the gait is the stance foot's place under the hip, a bounded |y_st − y_std| of Theorem 3.  The contour output
y_h − σ(θ) keeps its meaning (with ``sway_clock`` σ runs on the recovery clock for that step); the hip is brought
back to the line by the PD law.  With no push no recovery swing starts and nothing changes (the compiled law runs).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from contourwalk.config.names import Output
from contourwalk.control.stepping import capture_error, rate_target
from contourwalk.model.kinematics import SOLE, Point

ROWS = (Output.X_H2SW, Output.Y_H2SW, Output.Z_SW)  # the swing rows a recovery step replaces


def quintic(p0, v0, a0, p1, v1, a1, T):
    """Coefficients c (6,) of p(s) = Σ c_k s^k, s in [0, T] (s), with p, ṗ, p̈ = (p0, v0, a0) at 0 and (p1, v1, a1) at T."""
    T = max(T, 1e-4)
    c0, c1, c2 = p0, v0, 0.5 * a0
    d = p1 - (c0 + c1 * T + c2 * T * T)
    e = v1 - (c1 + 2 * c2 * T)
    f = a1 - 2 * c2
    c3 = (10 * d - 4 * e * T + 0.5 * f * T * T) / T**3
    c4 = (-15 * d + 7 * e * T - f * T * T) / T**4
    c5 = (6 * d - 3 * e * T + 0.5 * f * T * T) / T**5
    return np.array([c0, c1, c2, c3, c4, c5])


def evaluate(c, s):
    """(p, ṗ, p̈) of :func:`quintic`'s polynomial at s (s); beyond its end the end's rate goes on (no acceleration)."""
    return (c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5])))),
            c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5]))),
            2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5])))


def smoothstep(u):
    """β(u) = 10u³ − 15u⁴ + 6u⁵ on [0, 1] (0 and 1 beyond) and its first two derivatives."""
    if u <= 0.0 or u >= 1.0:
        return (0.0 if u <= 0.0 else 1.0), 0.0, 0.0
    return u**3 * (10 - 15 * u + 6 * u * u), 30 * u * u * (1 - u) ** 2, 60 * u * (1 - u) * (1 - 2 * u)


@dataclass
class RecoveryStep:
    """The recovery step's settings (m, s, m/s) and state.  omega (1/s): √(g/z_h) of the gait."""

    omega: float
    threshold: float = 0.06
    exit: float = 0.03
    shortest: float = 0.12
    clearance: float = 0.03
    land_speed: float = 0.05
    gain: float = 0.5
    max_forward: float = 0.22
    max_backward: float = 0.12
    max_step: float = 0.08
    freeze: float = 0.8
    fade: float = 0.5
    heel: float = -0.08  # m: the sole's heel edge along x from the sole point (under the ankle)
    heel_margin: float = 0.05
    forward: bool = False  # recovery swings after forward pushes as well
    latest: float = 0.9  # no recovery starts past this phase fraction of a gait step
    weight: float | None = None  # the contact QP's weight of the swing rows during a recovery swing (None: the gait's)
    sway_clock: bool = True  # the sway σ on the recovery swing's clock too
    command: object = None  # the controller's kernel.Command (its catch-up rate), set by start_recovery
    # state
    steps: int = 0  # recovery swings so far
    fades: int = 0
    active: bool = False
    t0: float = 0.0
    t_end: float = 0.0
    f0: float = 0.0
    target: np.ndarray = field(default_factory=lambda: np.zeros(3))
    log: list = field(default_factory=list)  # (t0, t_end, f0, kind, target at the landing)
    _c: list = field(default_factory=list)  # per axis (t_start, coefficients)
    _fresh: bool = True  # the first update of a step
    _after: bool = False  # the last step was a recovery step
    _d0: np.ndarray | None = None  # the fade's initial swing-row error
    _weights: np.ndarray | None = None  # the contact QP's weights (changed during a recovery swing)
    _gait_weights: np.ndarray | None = None
    _z_seg: str | None = None

    # ------------------------------------------------------------------ the step's start and end
    def landed(self) -> bool:
        """A touchdown: whether the step that ended was a recovery step (then the phase restarts at θ0)."""
        was = self.active
        if was:
            self.log[-1] = self.log[-1][:4] + (self.target.copy(),)
        self._after, self.active, self._fresh, self._d0 = was, False, True, None
        if self._weights is not None and self._gait_weights is not None:
            self._weights[:] = self._gait_weights
        return was

    def fraction(self, theta_fraction: float, t: float) -> float:
        """The guard's phase fraction: θ's, or the recovery clock's where it is further."""
        if not self.active:
            return theta_fraction
        clock = self.f0 + (1.0 - self.f0) * (t - self.t0) / max(self.t_end - self.t0, 1e-6)
        return max(theta_fraction, clock)

    def e_xi(self, wk) -> float:
        return float(capture_error(wk.y, wk.ydot, self.omega)[0])

    # ------------------------------------------------------------------ each control update
    def engaged(self, t: float, wk, gait, s_d, theta_fraction: float) -> bool:
        """From the last update's outputs in wk: whether this update runs the swing rows in Python (a recovery
        swing or the fade after one); starts a recovery swing where e_ξ asks for one."""
        fresh, self._fresh = self._fresh, False
        if self.active:
            return True
        if fresh and self._after:
            self._after = False
            if abs(self.e_v(t, wk, s_d)) > self.exit:
                self._start(t, wk, gait, s_d, 0.0, from_foot=True)
                return True
            self._d0 = None  # set by the first rows() of the step
            self.fades += 1
            return True
        if self._d0 is not None:
            return True
        if 0.0 <= theta_fraction < self.latest and self._beyond(wk):
            self._start(t, wk, gait, s_d, theta_fraction, from_foot=False)
            return True
        return False

    def _beyond(self, wk) -> bool:
        """Whether a recovery swing should start: |e_ξ| beyond the threshold and, behind, the capture point
        ξ = x_h + ẋ_h/ω behind the stance sole's heel (less heel_margin): where the ankle alone (the CoP in the
        sole) can no longer bring the hip forward over the foot.  Ahead only with ``forward``."""
        e = self.e_xi(wk)
        if e > self.threshold:
            return self.forward
        if e >= -self.threshold:
            return False
        kin = wk.kinematics
        xi = kin.position[Point.HIP, 0] + kin.velocity[Point.HIP, 0] / self.omega
        return bool(xi - kin.position[SOLE[int(wk.step[0].stance)], 0] < self.heel + self.heel_margin)

    def _start(self, t, wk, gait, s_d, f, from_foot: bool) -> None:
        kin, so = wk.kinematics, SOLE[1 - int(wk.step[0].stance)]
        p, vel = kin.position[so], kin.velocity[so]
        speed = max(float(s_d(t)[1]), 0.05)
        self.active, self.t0, self.f0 = True, t, f
        self.t_end = t + max(self.shortest, (1.0 - f) * gait.step_length / speed)
        th = float(wk.step[0].theta) if not from_foot else gait.theta0
        self._clock = (th, (gait.theta_end - th) / (self.t_end - t))  # θ_c(t) = θ_c0 + rate (t - t0)
        self.steps += 1
        self._c = []
        for i, r in enumerate(ROWS):
            # the reference's state now: the pattern's (the error y is kept), or the foot's own (a new step)
            pos = float(p[i]) if from_foot else float(p[i] - wk.y[r])
            rate = float(vel[i]) if from_foot else float(vel[i] - wk.ydot[r])
            self._c.append([t, quintic(pos, rate, 0.0, pos, rate, 0.0, 1.0)])
        self.target[:] = np.nan
        self._z_seg = None
        self.log.append((t, self.t_end, f, "foot" if from_foot else "push", None))
        if self._weights is not None and self.weight is not None:
            if self._gait_weights is None:
                self._gait_weights = self._weights.copy()
            self._weights[list(ROWS)] = self.weight

    def v_des(self, t, wk, s_d) -> float:
        """The hip speed the position row asks for (m/s): ṡ_d plus eq. (13)'s rate target -(Kp/Kd) e, limited to
        the catch-up rate c (contourwalk.control.kernel.pd; without one, ṡ_d)."""
        c, X = self.command, Output.X_H
        rate = 0.0 if c is None else rate_target(float(wk.y[X]), float(c.kp[X] / c.kd[X]), float(c.catch_up[X]))
        return float(s_d(t)[1]) + rate

    def e_v(self, t, wk, s_d) -> float:
        """The capture point's error from the speed alone (m): (ẋ_h − v_des) / ω."""
        return (float(wk.kinematics.velocity[Point.HIP, 0]) - self.v_des(t, wk, s_d)) / self.omega

    def _targets(self, t, wk, gait, s_d) -> np.ndarray:
        """The landing point (world, m) for a landing at t_end from the state now."""
        kin, st = wk.kinematics, int(wk.step[0].stance)
        hip, vh = kin.position[Point.HIP], kin.velocity[Point.HIP]
        tau = max(self.t_end - t, 0.0)
        phi_end = gait.phi("LR"[st])(gait.theta_end)
        sig_end = gait.sigma("LR"[st])(gait.theta_end)[0]
        # along: where the hip will be, plus the gait's landing ahead of it for the speed (φ₄(θ*) per ṡ_d of the
        # gait), plus the speed's error over ω (the capture point's share of it)
        v, vd = float(vh[0]), self.v_des(t, wk, s_d)
        ahead = float(phi_end[3]) / max(float(s_d(t)[1]), 0.05)
        hip_end = float(hip[0]) + v * tau
        x = hip_end + min(max(ahead * v + self.gain * (v - vd) / self.omega, -self.max_backward), self.max_forward)
        # sideways: the gait's landing point, moved outwards by e_ξ's lateral part
        out = -1.0 if st == 0 else 1.0  # the swing foot's outward direction
        ey = float(capture_error(wk.y, wk.ydot, self.omega)[1])
        dy = min(max(ey * out, 0.0), self.max_step) * out
        y = sig_end + float(phi_end[4]) + dy
        return np.array([x, y, 0.0])

    def _plan(self, t, target) -> None:
        """The x, y quintics again from their own state now to the target (zero rate and acceleration there)."""
        tau = max(self.t_end - t, 1e-3)
        for i in range(2):
            t_c, c = self._c[i]
            p, v, a = evaluate(c, t - t_c)
            self._c[i] = [t, quintic(p, v, a, target[i], 0.0, 0.0, tau)]

    def _z(self, t):
        """z's reference: up to max(z, clearance) at the swing's middle, then down to 0 at t_end, arriving at
        land_speed (and on down at it until the touchdown)."""
        if t >= self.t_end:
            return -self.land_speed * (t - self.t_end), -self.land_speed, 0.0
        mid = self.t0 + 0.5 * (self.t_end - self.t0)
        t_c, c = self._c[2]
        if self._z_seg is None or (self._z_seg == "up" and t >= mid):
            p, v, a = evaluate(c, t - t_c)
            if t < mid:
                c, self._z_seg = quintic(p, v, a, max(p, self.clearance), 0.0, 0.0, mid - t), "up"
            else:
                c, self._z_seg = quintic(p, v, a, 0.0, -self.land_speed, 0.0, self.t_end - t), "down"
            self._c[2] = [t, c]
            t_c = t
        return evaluate(c, t - t_c)

    def _sway(self, t, wk, gait) -> None:
        """The contour row y_h − σ(θ_c) with the sway on the recovery clock θ_c(t) instead of θ (chain rule
        through θ undone: wk.pattern holds σ, σ′, σ″ at θ)."""
        kin, r = wk.kinematics, Output.Y_H
        th0, rate = self._clock
        tc = th0 + rate * (t - self.t0)
        sg, dsg, ddsg = (float(x[0]) for x in gait.sigma("LR"[int(wk.step[0].stance)]).extended(tc))
        s0, ds0, dds0 = (float(x) for x in wk.pattern[:, 0])
        thd = float(wk.step[0].theta_dot)
        wk.y[r] += s0 - sg
        wk.A[6 + r] += ds0 * kin.jacobian[Point.HIP, 0]
        wk.drift[r] += ds0 * kin.drift[Point.HIP, 0] + dds0 * thd * thd - ddsg * rate * rate
        wk.ydot[r] += ds0 * thd - dsg * rate

    def rows(self, t: float, wk, gait, s_d, pattern_theta0: float, step_length: float) -> None:
        """Replace the swing rows of the outputs in wk (values, Jacobian rows, drift, rates) for this update."""
        kin = wk.kinematics
        so = SOLE[1 - int(wk.step[0].stance)]
        J, drift, y, ydot = wk.A[6:], wk.drift, wk.y, wk.ydot
        if not self.active:  # the fade after a recovery landing: r(θ) = φ(θ) + d0 (1 − β(s))
            if self._d0 is None:
                self._d0 = np.array([y[r] for r in ROWS])
            s = (float(wk.step[0].theta) - pattern_theta0) / (self.fade * step_length)
            b, db, ddb = smoothstep(s)
            if b >= 1.0:
                self._d0 = None if s > 1.5 else self._d0
                return
            L = self.fade * step_length
            Jx, thd = kin.jacobian[Point.HIP, 0], float(wk.step[0].theta_dot)
            for k, r in enumerate(ROWS):
                d = self._d0[k]
                y[r] -= d * (1.0 - b)
                J[r] += (d * db / L) * Jx
                drift[r] += d * db / L * kin.drift[Point.HIP, 0] + d * ddb / L**2 * thd * thd
                ydot[r] += d * db / L * thd
            return
        if t < self.t0 + self.freeze * (self.t_end - self.t0) or np.isnan(self.target[0]):
            target = self._targets(t, wk, gait, s_d)
            if np.isnan(self.target[0]) or np.max(np.abs(target - self.target)) > 1e-6:
                self.target[:] = target
                self._plan(t, target)
        if self.sway_clock:
            self._sway(t, wk, gait)
        for i, r in enumerate(ROWS):
            if i < 2:
                t_c, c = self._c[i]
                p, v, a = evaluate(c, t - t_c) if t < self.t_end else (evaluate(c, self.t_end - t_c)[0], 0.0, 0.0)
            else:
                p, v, a = self._z(t)
            y[r] = kin.position[so, i] - p
            J[r] = kin.jacobian[so, i]
            drift[r] = kin.drift[so, i] - a
            ydot[r] = kin.velocity[so, i] - v
