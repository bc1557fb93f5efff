"""The paper's contouring controller: input-output linearization of the time-dependent outputs
of eq. (11) with PD output feedback (eq. 12-13).

    y = [x_h - s_d(t), y_h, h_c(q) - phi(theta), n_x,sw, n_y,sw]
    v = -Kp y - Kd ẏ,   u such that ÿ = v  with the stance foot in full static contact

The inertia comes from ``mj_fullM``, the bias forces from ``qfrc_bias``, the output Jacobians and
drifts from site/body Jacobians and ``mj_jacDot`` (contourwalk.outputs), and the stance foot's
constraint enters as in contourwalk.dynamics.StanceSolver.  The two swing-foot tilt outputs are
MuJoCo's addition (the paper's swing foot is massless and unactuated): they keep the swing
foot level so that it lands flat.
"""

from __future__ import annotations

import numpy as np

from contourwalk.analysis import hurwitz_margin
from contourwalk.dynamics import StanceSolver
from contourwalk.errors import ConfigError
from contourwalk.fastpath import FastLinearization
from contourwalk.gait import Gait, GaitFamily
from contourwalk.kinematics import Kinematics
from contourwalk.model import Biped
from contourwalk.outputs import OUTPUT_NAMES, OutputFunction
from contourwalk.trajectory import Trajectory

from .base import Controller, Diagnostics

KP_PAPER = 841.0  # 1/s², Sec. VI.B
KD_PAPER = 58.0  # 1/s: double pole at -29 rad/s


def check_gains(kp: np.ndarray, kd: np.ndarray, source: str | None = None) -> None:
    """Gains must be positive and A = [[0, I], [-Kp, -Kd]] of eq. (13) Hurwitz."""
    if np.any(~np.isfinite(kp)) or np.any(kp <= 0):
        raise ConfigError(source, "controller.kp", "expected positive gains")
    if np.any(~np.isfinite(kd)) or np.any(kd <= 0):
        raise ConfigError(source, "controller.kd", "expected positive gains")
    if hurwitz_margin(kp, kd) >= 0:
        raise ConfigError(source, "controller", "A of eq. (13) is not Hurwitz")


class ContouringController(Controller):
    """Input-output linearizing contouring controller (eq. 12) for 11 outputs.

    Parameters
    ----------
    biped : the plant model (the controller's own copy may differ from the plant: mismatch studies)
    gait : the walking pattern phi(theta)
    s_d : the desired position along the contour, s_d(t) (m)
    kp, kd : scalars or 11 per-output gains (defaults: the paper's 841, 58)
    check_condition_every : evaluate cond([J_st; J_y]) every this many calls (0: never)
    reference : compute with the reference classes (Kinematics, OutputFunction, StanceSolver)
        instead of their one-pass fast path (contourwalk.fastpath); the two agree to ~1e-12
    """

    name = "contouring"
    output_names = OUTPUT_NAMES

    def __init__(self, biped: Biped, gait: Gait | GaitFamily, s_d: Trajectory, kp=KP_PAPER, kd=KD_PAPER,
                 check_condition_every: int = 0, reference: bool = False, wrench_constraint=None):
        self.biped = biped
        self.family = gait if isinstance(gait, GaitFamily) else None
        self.s_d = s_d
        if self.family is not None:  # the first step's blend: for the speed at the start
            gait = self.family.at(s_d(0.0)[1])
        self.gait = gait
        self.s_d = s_d
        # contourwalk.contact_qp.WrenchConstraint or None (the paper's unconstrained law)
        self.wrench_constraint = wrench_constraint
        self.v_pd = np.zeros(11)  # the PD law's v of the last call (v differs where the QP was active)
        self.kp = np.broadcast_to(np.asarray(kp, dtype=float), (11,)).copy()
        self.kd = np.broadcast_to(np.asarray(kd, dtype=float), (11,)).copy()
        check_gains(self.kp, self.kd)
        self.kin = Kinematics(biped)
        sway = gait.sigmas() if gait.has_sway else None
        self.outputs = OutputFunction(biped, gait.phis(), sway)
        self.solver = StanceSolver(biped)
        self.fast = FastLinearization(biped, gait.phis(), sway)
        self.fast.set_gains(self.kp, self.kd)
        self.kp.setflags(write=False)  # the fast path holds them as its PD matrix
        self.kd.setflags(write=False)
        # command() is eq. (13) unless a subclass (the baseline) has its own: then it is called as it is
        self._pd_command = type(self).command is ContouringController.command
        self.reference = reference
        self.diagnostics = Diagnostics()
        self.check_condition_every = check_condition_every
        self._calls = 0
        self._bound = None
        self.stance, self.x_st, self.y_st = "L", 0.0, 0.0

    def phase_fraction(self) -> float:
        return (self.diagnostics.theta - self.gait.theta0) / self.gait.step_length

    def set_gait(self, gait: Gait) -> None:
        """Track another walking pattern from now on (a gait family's blend for the coming step)."""
        self.gait = gait
        sway = gait.sigmas() if gait.has_sway else None
        self.outputs.set_pattern(gait.phis(), sway)
        self.fast.set_pattern(gait.phis(), sway)

    def reset(self, data, stance: str, x_st: float, y_st: float, t: float) -> None:
        Controller.set_stance(self, stance, x_st, y_st, t)  # (the first step keeps the initial gait)

    def set_stance(self, stance: str, x_st: float, y_st: float, t: float) -> None:
        """A new step: with a gait family, the blend for the hip speed the step will have (ṡ_d at
        the step's planned middle, from the current speed and the gait's step length)."""
        super().set_stance(stance, x_st, y_st, t)
        if self.family is not None:
            self.set_gait(self.family.at(self.touchdown_speed(t, self.gait.step_length)))

    def touchdown_speed(self, t: float, distance: float) -> float:
        """ṡ_d (m/s) when s_d has advanced ``distance`` (m) from time t (s): the hip speed at the coming
        touchdown, the moment a gait family's member is most speed-sensitive (the CoP's jump between
        the feet is made by the pattern's lateral acceleration, which scales with the speed squared)."""
        s0 = self.s_d(t)[0]
        tt = t
        for _ in range(2000):  # 10 ms steps, at most 20 s ahead
            tt += 0.01
            s, v, _ = self.s_d(tt)
            if s - s0 >= distance:
                return float(v)
        return float(self.s_d(tt)[1])

    def command(self, t: float, y: np.ndarray, yd: np.ndarray) -> np.ndarray:
        """v = -Kp y - Kd ẏ (eq. 13): the commanded output accelerations."""
        return -self.kp * y - self.kd * yd

    def compute(self, t: float, data) -> np.ndarray:
        if self.reference:
            return self._compute_reference(t, data)
        fast = self.fast
        y, yd, J, drift = fast.outputs(data, self.stance, self.x_st, self.s_d(t))
        v = fast.pd() if self._pd_command else self.command(t, y, yd)
        qacc, u, wrench = fast.solve(data, self.stance, v)  # eq. (12)
        if self.wrench_constraint is not None:
            self.v_pd[:] = v
            v_c = self.wrench_constraint.project(data, self.stance, v, wrench, fast.A, fast.A[:6])
            if v_c is not None:  # the contact cannot supply what v needs: the nearest v it can
                qacc, u, wrench = fast.solve(data, self.stance, v_c)
        dg = self.diagnostics  # (as _record, inline: this runs at every physics step)
        dg.y, dg.ydot, dg.v, dg.drift, dg.J, dg.qacc, dg.wrench = y, yd, fast.v, drift, J, qacc, wrench
        dg.theta, dg.theta_dot = fast.theta, fast.theta_dot
        self._calls += 1
        if self.check_condition_every and self._calls % self.check_condition_every == 0:
            dg.condition = fast.decoupling_condition()
        return u

    def _compute_reference(self, t: float, data) -> np.ndarray:
        """The same computation with the reference classes (slow, one class per quantity)."""
        if self._bound is not data:
            self.outputs.bind(data)
            self._bound = data
        kin = self.kin.update(data)
        y, yd, J, drift = self.outputs.evaluate(kin, self.stance, self.x_st, t, self.s_d(t))
        v = self.command(t, y, yd)
        qacc, u, wrench = self.solver.solve(data, kin, self.stance, J, v - drift)  # eq. (12)
        if self.wrench_constraint is not None:
            self.v_pd[:] = v
            v_c = self.wrench_constraint.project(data, self.stance, v, wrench, self.solver.A, self.solver.A[:6])
            if v_c is not None:
                v = v_c
                qacc, u, wrench = self.solver.solve(data, kin, self.stance, J, v - drift)
        return self._record(y, yd, v, drift, J, qacc, wrench, self.outputs.theta, self.outputs.theta_dot, u)

    def _record(self, y, yd, v, drift, J, qacc, wrench, theta, theta_dot, u) -> np.ndarray:
        dg = self.diagnostics
        dg.y, dg.ydot, dg.v, dg.drift, dg.J = y, yd, v, drift, J
        dg.qacc, dg.wrench = qacc, wrench
        dg.theta, dg.theta_dot = theta, theta_dot
        self._calls += 1
        if self.check_condition_every and self._calls % self.check_condition_every == 0:
            dg.condition = self.solver.decoupling_condition()
        return u
