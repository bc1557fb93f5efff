"""The paper's contouring controller: input-output linearization of the time-dependent outputs
of eq. (11) with PD output feedback (eq. 12-13).

    y = [x_h - s_d(t), y_h - sigma(theta), h_c(q) - phi(theta), n_x,sw, n_y,sw]
    v = -Kp y - Kd ẏ,   u such that ÿ = v  with the stance foot in full static contact

Computed by the compiled kernel (contourwalk.control.kernel: the loop runs it inside its compiled
step); a subclass's own ``command`` or ``compute``, and the contact QP, run from Python at the loop's
callback point, through the same compiled functions; with a contact QP (contourwalk.control.contact_qp) v is the feasible
command closest to the PD law's.  The two swing-foot tilt outputs are
MuJoCo's addition (the paper's swing foot is massless and unactuated): they keep the swing
foot level so that it lands flat.
"""

from __future__ import annotations

import numpy as np

from contourwalk.config.names import OUTPUT_NAMES, Output
from contourwalk.config.scenario_schema import ControllerSection
from contourwalk.config.validation import validate
from contourwalk.control import kernel
from contourwalk.control.dynamics import solve_entry
from contourwalk.control.gait import Gait, GaitFamily
from contourwalk.control.outputs import N_OUTPUTS, Work, pattern, work
from contourwalk.control.trajectory import Trajectory
from contourwalk.model.biped import SIDES, Biped
from contourwalk.model.kinematics import bind, robot

from .base import Controller, Diagnostics

KP_PAPER = 841.0  # 1/s², Sec. VI.B
KD_PAPER = 58.0  # 1/s: double pole at -29 rad/s


def check_gains(kp: np.ndarray, kd: np.ndarray, source: str | None = None) -> None:
    """The scenario's rules for the gains (contourwalk.config.scenario_schema.ControllerSection): finite, Kp
    positive and A = [[0, I], [-Kp, -Kd]] of eq. (13) Hurwitz; ConfigError ``controller.kp|kd: ...``."""
    validate(ControllerSection, {"kp": [float(x) for x in kp], "kd": [float(x) for x in kd]}, source, "controller.")


class WorkDiagnostics(Diagnostics):
    """The diagnostics of the compiled controller: views of its Work."""

    def __init__(self, wk: Work):
        self._wk = wk
        self.y, self.ydot, self.v, self.drift, self.J = wk.y, wk.ydot, wk.v, wk.drift, wk.A[6:]
        self.qacc, self.wrench = wk.qacc, wk.wrench

    theta = property(lambda self: float(self._wk.step[0].theta))
    theta_dot = property(lambda self: float(self._wk.step[0].theta_dot))
    condition = property(lambda self: float(self._wk.step[0].condition))


class ContouringController(Controller):
    """Input-output linearizing contouring controller (eq. 12) for 11 outputs.

    Parameters
    ----------
    biped : the plant model (the controller's own copy may differ from the plant: mismatch studies)
    gait : the walking pattern phi(theta)
    s_d : the desired position along the contour, s_d(t) (m)
    kp, kd : scalars or 11 per-output gains (defaults: the paper's 841, 58)
    check_condition_every : evaluate cond([J_st; J_y]) every this many calls (0: never)
    """

    name = "contouring"
    output_names = OUTPUT_NAMES

    def __init__(self, biped: Biped, gait: Gait | GaitFamily, s_d: Trajectory, kp=KP_PAPER, kd=KD_PAPER,
                 check_condition_every: int = 0, wrench_constraint=None):
        self.biped = biped
        self.family = gait if isinstance(gait, GaitFamily) else None
        if self.family is not None:  # the first step's blend: for the speed at the start
            gait = self.family.at(s_d(0.0)[1])
        self.s_d = s_d
        # contourwalk.control.contact_qp.WrenchConstraint or None (the paper's unconstrained law)
        self.wrench_constraint = wrench_constraint
        # the PD law's v of the last call (v differs where the QP was active); the compiled QP's array
        self.v_pd = wrench_constraint.compiled.v_pd if wrench_constraint is not None else np.zeros(N_OUTPUTS)
        self.kp = np.broadcast_to(np.asarray(kp, dtype=float), (N_OUTPUTS,)).copy()
        self.kd = np.broadcast_to(np.asarray(kd, dtype=float), (N_OUTPUTS,)).copy()
        check_gains(self.kp, self.kd)
        self.robot = robot(biped)
        self.work = work(biped.nv, biped.model.nu)
        self.set_gait(gait)
        self.terms = kernel.Command(*self.command_terms(), *(np.zeros(N_OUTPUTS) for _ in range(3)))  # eq. (13)'s
        # a subclass's own law or computation runs in Python (the loop calls compute at its callback point)
        self._own_command = type(self).command is not ContouringController.command
        self._own_compute = type(self).compute is not ContouringController.compute
        self._own_phase = type(self).phase_fraction is not ContouringController.phase_fraction
        self.diagnostics = WorkDiagnostics(self.work)
        self.set_condition_check(check_condition_every)
        self._bound = (None, None)
        Controller.set_stance(self, "L", 0.0, 0.0, 0.0)
        step = self.work.step[0]
        step.stance, step.x_st = 0, 0.0
        self.double_support = None  # contourwalk.control.double_support.DoubleSupport while both feet stand
        self.stepping = None  # contourwalk.control.stepping.CapturePointStepping, or None
        self.recovery = None  # contourwalk.control.recovery.RecoveryStep, or None
        self.feet_apart = None  # contourwalk.control.feet_apart.FeetApart, or None
        self.speed_gait = None  # m/s: a step whose hip runs this much ahead of ṡ_d takes its speed's member (None: off)
        self.quick = None  # contourwalk.control.quick_step.QuickStep, or None
        self.settled_return = None  # contourwalk.control.settled_return.SettledReturn, or None
        self.hip_strategy = None  # contourwalk.control.hip_strategy.HipStrategy, or None
        self.rebase = None  # contourwalk.control.rebase.Rebase, or None
        self._t = 0.0  # the last compute's time (s)
        self._give_way = 0.0  # |v − v_PD| of the last contact QP on the contour row y_h (m/s²)

    def start_stepping(self, stepping) -> None:
        """Move the swing foot's landing target from the state (contourwalk.control.stepping)."""
        self.stepping = stepping
        stepping.new_step(self.pattern.a)

    def start_recovery(self, recovery) -> None:
        """A recovery step (the swing on a trajectory of time) after a large push (contourwalk.control.recovery)."""
        self.recovery = recovery
        recovery.command = self.terms
        if self.wrench_constraint is not None:
            recovery._weights = self.wrench_constraint.W

    def start_feet_apart(self, floor) -> None:
        """The swing sole's lateral reference kept off the stance foot (contourwalk.control.feet_apart)."""
        self.feet_apart = floor

    def start_speed_gait(self, threshold: float) -> None:
        """With a gait family: after a touchdown with the hip faster than ṡ_d by more than ``threshold`` (m/s), the
        step takes the family's member for the hip's speed, from its θ0 (docs/ground.md, "A step for the hip's speed")."""
        self.speed_gait = threshold

    def start_quick_step(self, quick) -> None:
        """With a gait family: a step whose capture point leaves the stance sole goes on as a shorter member's
        (contourwalk.control.quick_step; docs/ground.md, "A quick step")."""
        self.quick = quick

    def start_settled_return(self, schedule) -> None:
        """The contour row's catch-up rate raised once the hip follows its return (contourwalk.control.settled_return)."""
        self.settled_return = schedule
        schedule.bind(self.terms, self.stepping.lateral if self.stepping is not None else None)

    def start_hip_strategy(self, strategy) -> None:
        """θ_rh's and z_h's QP weights lowered after a sideways push (contourwalk.control.hip_strategy)."""
        self.hip_strategy = strategy
        strategy.bind(self.terms, self.wrench_constraint.W)

    def start_rebase(self, rebase) -> None:
        """The new lateral swing row re-based after a wide step's touchdown (contourwalk.control.rebase)."""
        self.rebase = rebase

    def set_catch_up(self, position: float, contour: float, ahead: float | None = None) -> None:
        """The largest rates (m/s) at which the position row x_h - s_d and the contour row y_h - σ(θ) are asked to
        close a large error (0: the paper's law; contourwalk.control.kernel.pd)."""
        self.terms.catch_up[Output.X_H], self.terms.catch_up[Output.Y_H] = position, contour
        self.terms.catch_up_ahead[Output.X_H] = 0.0 if ahead is None else ahead

    def start_standing(self, double_support) -> None:
        """A standing start: the run begins in double support (its plan's gait for the first step)."""
        self.double_support = double_support
        self.set_gait(double_support.plan.gait)

    def lift_off(self, t: float) -> None:
        """The lift-off guard fired at t (s): single support of the left leg from now on (the plan's gait)."""
        self.double_support = None

    @property
    def check_condition_every(self) -> int:
        return int(self.work.step[0].condition_every)

    def set_condition_check(self, every: int) -> None:
        self.work.step[0].condition_every = every

    def set_gait(self, gait: Gait) -> None:
        """Track another walking pattern from now on (a gait family's blend for the coming step)."""
        self.gait = gait
        self.pattern = pattern(gait.phis(), gait.sigmas() if gait.has_sway else None)
        if getattr(self, "stepping", None) is not None:  # (the new pattern's landing is the gait's)
            self.stepping.new_step(self.pattern.a)

    def reset(self, data, stance: str, x_st: float, y_st: float, t: float) -> None:
        self._new_step(stance, x_st, y_st, t)  # (the first step keeps the initial gait)

    def set_stance(self, stance: str, x_st: float, y_st: float, t: float) -> None:
        """A new step: with a gait family, the blend for the hip speed at the step's coming touchdown
        (ṡ_d when s_d has advanced one step length of the last gait).  After a landing that stepping moved
        by Δ (contourwalk.control.stepping), the phase θ = x_h - x_st goes on from θ0 as on the gait: x_st is
        taken where the gait's landing would have been, x_st - Δ_x (else θ⁺ = θ0 - Δ_x, and the new step's
        pattern would start Δ_x along: the swing foot asked 28 mm up at once after a 3.4 cm shorter step)."""
        step = self.work.step[0]
        x_h, v_h = float(step.theta + step.x_st), float(step.theta_dot)  # the hip at the last update (m, m/s)
        recovered = self.recovery is not None and self.recovery.landed()
        if self.stepping is not None:
            x_st -= float(self.stepping.offset[0])
        self._new_step(stance, x_st, y_st, t)
        fast = False
        if self.family is not None:
            v = self.touchdown_speed(t, self.gait.step_length)
            fast = self.speed_gait is not None and not recovered and v_h - v > self.speed_gait
            self.set_gait(self.family.at(v_h if fast else v))
        elif self.stepping is not None:  # the gait's own landing target again
            self.set_gait(self.gait)
        quick = self.quick is not None and self.quick.new_step() and self.quick.restart
        if self._two_step() is not None:  # (contourwalk.control.two_step: each step checked afresh)
            self._two_step().new_step()
        # the phase restarts at the (new) gait's θ0 with the hip where it is: after the hip's speed's member was
        # taken, after a recovery step's landing (moved and re-timed), after a quick member's landing
        if fast or recovered or quick:
            self._new_step(stance, x_h - self.gait.theta0, y_st, t)

    def _two_step(self):
        """The lateral capture step's two-step plan (contourwalk.control.two_step.TwoStep), or None."""
        st = self.stepping
        return None if st is None or st.lateral is None else st.lateral.two_step

    def _quicken(self, t: float) -> None:
        """The step in progress goes on as the quick step's member at the same fraction of its phase, the hip where
        it is (contourwalk.control.quick_step); the stepping offsets of the step are kept."""
        step, st = self.work.step[0], self.stepping
        g = self.family.at(self.quick.speed)
        if g.step_length >= self.gait.step_length:
            return
        f, x_h = self._theta_fraction(), float(step.theta + step.x_st)
        keep = None if st is None else (st.offset.copy(), st._moved, st._acting, st._t)
        self.set_gait(g)
        theta = g.theta0 + f * g.step_length
        self._new_step(self.stance, x_h - theta, self.y_st, t)
        step.theta, self.quick.active = theta, True
        if keep is not None:
            st.offset[:], st._moved, st._acting, st._t = keep
            if st._moved:
                st.apply(self.pattern.a, int(step.stance))

    def _new_step(self, stance: str, x_st: float, y_st: float, t: float) -> None:
        Controller.set_stance(self, stance, x_st, y_st, t)
        step = self.work.step[0]
        step.stance, step.x_st = SIDES.index(stance), x_st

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

    def _theta_fraction(self) -> float:
        """How far the phase θ is through the step, (θ − θ0) / step length (−)."""
        return (self.diagnostics.theta - self.gait.theta0) / self.gait.step_length

    def phase_fraction(self) -> float:
        f = self._theta_fraction()
        return f if self.recovery is None else self.recovery.fraction(f, self._t)

    def command_terms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Kp, Kd, y_ref) of v = -Kp (y - y_ref) - Kd ẏ: the paper's eq. (13), y_ref = 0."""
        return self.kp.copy(), self.kd.copy(), np.zeros(N_OUTPUTS)

    def command(self, t: float, y: np.ndarray, yd: np.ndarray) -> np.ndarray:
        """v = -Kp (y - y_ref) - Kd ẏ: the commanded output accelerations."""
        c = self.terms
        e = y - c.y_ref
        v = -c.kp * e - c.kd * yd + c.v_residual
        rate = np.where((e > 0.0) & (c.catch_up_ahead > 0.0), c.catch_up_ahead, c.catch_up)  # (kernel.pd)
        far = (rate > 0.0) & (c.kp * np.abs(e) > c.kd * rate)  # (kernel.pd: the rate limited)
        v[far] = -c.kd[far] * (yd[far] + np.sign(e[far]) * rate[far]) + c.v_residual[far]
        return v

    def compiled(self) -> kernel.Compiled | None:
        """The compiled parts (the contact QP's and, while both feet stand, double support's with them,
        contourwalk.control.double_support), unless something in Python computes: a subclass's own
        ``command``, ``compute`` or ``phase_fraction``, stepping (contourwalk.control.stepping), the recovery
        step (contourwalk.control.recovery), the soles' floor (contourwalk.control.feet_apart), the pushed edge's
        CoP bound (contourwalk.control.edge, in the contact QP's Python form) or the quick step
        (contourwalk.control.quick_step)."""
        if (self._own_command or self._own_compute or self._own_phase or self.stepping is not None
                or self.recovery is not None or self.feet_apart is not None or self.quick is not None
                or self.settled_return is not None or self.hip_strategy is not None
                or (self.wrench_constraint is not None and self.wrench_constraint.edge is not None)):
            return None
        wc, ds = self.wrench_constraint, self.double_support
        return kernel.Compiled(self.robot, self.pattern, self.terms, self.work, self.s_d,
                               wc.compiled if wc is not None else None, ds.compiled if ds is not None else None)

    def _data(self, data):
        if self._bound[0] is not data:
            self._bound = (data, bind(self.biped.model, data))
        return self._bound[1]

    def compute(self, t: float, data) -> np.ndarray:
        dat, wk = self._data(data), self.work
        if self.double_support is not None:  # both feet on the ground (contourwalk.control.double_support)
            return self.double_support.compute(t, data, dat, wk)
        if (self.quick is not None and self.family is not None and (self.recovery is None or not self.recovery.active)
                and self.quick.wanted(self.biped.model, data, int(wk.step[0].stance), self._theta_fraction(), t)):
            self._quicken(t)  # (contourwalk.control.quick_step)
        if self.settled_return is not None:  # the contour row's rate (contourwalk.control.settled_return)
            self.settled_return.update(t, wk.y, wk.ydot, wk.disturbance[:3], self._give_way)
            if self.stepping is None:  # (else stepping's update below reads and clears it)
                self._give_way = 0.0
        plan = self._two_step()
        if plan is not None:  # the landing after a floor step, two steps ahead (contourwalk.control.two_step)
            plan.update(self.biped.model, data, int(wk.step[0].stance), self.phase_fraction(), t,
                        float(wk.y[Output.Y_H] + wk.ydot[Output.Y_H] / plan.omega))
        if self.stepping is not None:  # the landing target from the last update's outputs (and contact QP)
            self.stepping.update(self.pattern.a, int(wk.step[0].stance), wk.y, wk.ydot, self.phase_fraction(),
                                 self._give_way, t, self.y_st)
            self._give_way = 0.0
        if self.rebase is not None:  # after a wide step's touchdown, the new swing row (contourwalk.control.rebase)
            self.rebase.update(self, dat, data, t)
        self._t = t
        rec = self.recovery  # the swing rows on the recovery trajectory (or its fade), in Python
        rec_rows = rec is not None and rec.engaged(t, wk, self.gait, self.s_d, self._theta_fraction())
        fa = self.feet_apart  # the swing sole's lateral floor (contourwalk.control.feet_apart)
        if not (self._own_command or rec_rows):  # the compiled law (done again below where the floor acts)
            ok = kernel.control_entry(dat, self.robot, self.pattern, self.terms, np.array(self.s_d(t)), wk)
        if self._own_command or rec_rows or (fa is not None and fa.engaged(wk, data)):  # rows or command in Python
            kernel.linearize_entry(dat, self.robot, self.pattern, np.array(self.s_d(t)), wk)
            if rec_rows:
                rec.rows(t, wk, self.gait, self.s_d, self.gait.theta0, self.gait.step_length)
            if fa is not None:
                fa.rows(wk, data)
            wk.v[:] = self.command(t, wk.y, wk.ydot)
            ok = kernel.solve_for_entry(dat, self.robot, wk)
        if not ok:
            raise np.linalg.LinAlgError("singular decoupling matrix [J_st; J_y]")
        if self.hip_strategy is not None:  # θ_rh's and z_h's weights in the QP (contourwalk.control.hip_strategy)
            self.hip_strategy.update(t, wk.y, wk.ydot, wk.disturbance[:3])
        if self.wrench_constraint is not None:
            self.v_pd[:] = wk.v
            v_c = self.wrench_constraint.project(data, self.stance, wk.v, wk.wrench, wk.A, wk.A[:6])
            if v_c is not None:  # the contact cannot supply what v needs: the nearest v it can
                self._give_way = abs(float(v_c[Output.Y_H] - wk.v[Output.Y_H]))  # (m/s²; stepping reads it)
                wk.v[:] = v_c
                if not solve_entry(dat, self.robot, wk):  # (A, and so its condition, is unchanged)
                    raise np.linalg.LinAlgError("singular decoupling matrix [J_st; J_y]")
        return wk.u

    def solve(self, data, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q̈, u, λ) of eq. (12) for the command v at the last ``compute``'s state (``data`` as there)."""
        wk = self.work
        wk.v[:] = v
        if not solve_entry(self._data(data), self.robot, wk):
            raise np.linalg.LinAlgError("singular decoupling matrix [J_st; J_y]")
        return wk.qacc.copy(), wk.u.copy(), wk.wrench.copy()
