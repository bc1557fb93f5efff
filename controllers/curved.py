"""The contouring controller along a curved contour, for the hip-yaw biped (issue 18, docs/contours.md).

The paper's law (eq. 12-13) on the 13 outputs of contourwalk.control.contour_outputs: r_m - s_d(t),
r_c - sigma(theta), the walking pattern in the path's frame, the swing foot's tilt, and the headings
of the pelvis and of the swing foot against the path's tangent.  The outputs, the PD law and the
stance solve are the compiled kernel's functions; the loop calls :meth:`compute` from Python each
control step (``compiled()`` is None).
"""

from __future__ import annotations

import numpy as np

from contourwalk.config.errors import ConfigError
from contourwalk.control import contour as cg
from contourwalk.control import kernel
from contourwalk.control.contour_outputs import HINT_SWING, NY_YAW, OUTPUT_NAMES_YAW, S_STANCE, curved_control
from contourwalk.control.dynamics import solve_entry
from contourwalk.control.gait import Gait, GaitFamily
from contourwalk.control.outputs import pattern, work
from contourwalk.control.trajectory import Trajectory
from contourwalk.model.biped import SIDES, Biped
from contourwalk.model.kinematics import bind, robot

from .base import Controller, Diagnostics
from .contouring import KD_PAPER, KP_PAPER, WorkDiagnostics, check_gains


def yaw_gains(k) -> np.ndarray:
    """13 gains from a scalar, 13 values, or the 11 of a paper scenario (the two heading rows then take
    the swing foot's tilt gain, the last of the 11)."""
    k = np.asarray(k, dtype=float)
    if k.ndim == 0:
        return np.full(NY_YAW, float(k))
    if k.shape == (11,):
        return np.concatenate([k, [k[-1], k[-1]]])
    return np.broadcast_to(k, (NY_YAW,)).copy()


class CurvedContouringController(Controller):
    """Input-output linearizing contouring controller (eq. 12) along ``contour`` for the hip-yaw biped.

    Parameters as :class:`ContouringController`, plus ``contour``: a contourwalk.control.contour.Contour
    (default: the X_w axis).  The gait's pattern is tracked in the path's frame (docs/contours.md).
    """

    name = "contouring"
    output_names = OUTPUT_NAMES_YAW

    def __init__(self, biped: Biped, gait: Gait | GaitFamily, s_d: Trajectory, kp=KP_PAPER, kd=KD_PAPER,
                 contour: cg.Contour | None = None, check_condition_every: int = 0, wrench_constraint=None):
        if biped.nv - 6 != NY_YAW:
            raise ConfigError(None, "model.robot", "the curved contouring controller needs the hip-yaw biped (yaw)")
        self.biped, self.s_d = biped, s_d
        self.contour = contour if contour is not None else cg.line()
        self.family = gait if isinstance(gait, GaitFamily) else None
        if self.family is not None:  # the first step's member: for the speed at the start, or the curvature there
            gait = self.family.at(s_d(0.0)[1] if self.family.key == "speed" else
                                  cg.curvature_at(self.contour, s_d(0.0)[0]))
        self.kp, self.kd = yaw_gains(kp), yaw_gains(kd)
        # the contact QP (contourwalk.control.contact_qp) or None; its 11 paper weights get the two heading
        # rows' (the pelvis's as the trunk's, 30; the swing foot's as its other pattern rows, 100)
        self.wrench_constraint = wrench_constraint
        if wrench_constraint is not None and len(wrench_constraint.W) == 11:
            wrench_constraint.W = np.concatenate([wrench_constraint.W, [30.0, 100.0]])
        check_gains(self.kp[:11], self.kd[:11])  # the paper's rows; the heading rows' as theirs (a PD each):
        if not (np.all(self.kp[11:] > 0) and np.all(self.kd[11:] > 0)):  # Hurwitz when both are positive
            raise ConfigError(None, "controller.kp", "expected positive gains for the heading rows")
        self.robot = robot(biped)
        self.work = work(biped.nv, biped.nu, NY_YAW)
        self.terms = kernel.Command(self.kp.copy(), self.kd.copy(), *(np.zeros(NY_YAW) for _ in range(4)))
        self.track = np.zeros(3)  # the closest points' hints and the stance foot's r_m (contour_outputs)
        self._loc = np.zeros((3, cg.LOCATE))
        self._scratch = np.zeros(biped.nv)
        self.diagnostics: Diagnostics = WorkDiagnostics(self.work)
        self.set_gait(gait)
        self.set_condition_check(check_condition_every)
        self._bound = (None, None)
        self.stance, self.x_st, self.y_st = "L", 0.0, 0.0

    @property
    def check_condition_every(self) -> int:
        return int(self.work.step[0].condition_every)

    def set_condition_check(self, every: int) -> None:
        self.work.step[0].condition_every = every

    def set_gait(self, gait: Gait) -> None:
        self.gait = gait
        self.pattern = pattern(gait.phis(), gait.sigmas() if gait.has_sway else None)

    def reset(self, data, stance: str, x_st: float, y_st: float, t: float) -> None:
        self._new_step(stance, x_st, y_st)

    def set_stance(self, stance: str, x_st: float, y_st: float, t: float) -> None:
        """A new step: the stance foot's closest point on the contour gives theta's origin r_m,st."""
        self._new_step(stance, x_st, y_st)
        if self.family is not None and self.family.key == "curvature":  # the curvature where this step lands
            self.set_gait(self.family.at(cg.curvature_at(self.contour, self.track[S_STANCE] + self.gait.step_length)))
        elif self.family is not None:
            from .contouring import ContouringController

            speed = ContouringController.touchdown_speed(self, t, self.gait.step_length)
            self.set_gait(self.family.at(speed))

    def _new_step(self, stance: str, x_st: float, y_st: float) -> None:
        Controller.set_stance(self, stance, x_st, y_st, 0.0)
        self.work.step[0].stance, self.work.step[0].x_st = SIDES.index(stance), x_st
        tr = self.track
        old_stance = tr[S_STANCE]
        cg.locate(self.contour.segments, x_st, y_st, tr[HINT_SWING], self._loc[2])  # the landing foot
        tr[S_STANCE] = self._loc[2, cg.S]
        tr[HINT_SWING] = old_stance  # the new swing foot stood there

    def phase_fraction(self) -> float:
        return (float(self.work.step[0].theta) - self.gait.theta0) / self.gait.step_length

    def compute(self, t: float, data) -> np.ndarray:
        if self._bound[0] is not data:
            self._bound = (data, bind(self.biped.model, data))
        dat, wk = self._bound[1], self.work
        if not curved_control(dat, self.robot, self.pattern, self.terms, np.array(self.s_d(t)), wk,
                              self.contour.segments, self.track, self._loc[0], self._loc[1], self._scratch):
            raise np.linalg.LinAlgError("singular decoupling matrix [J_st; J_y]")
        wc = self.wrench_constraint
        if wc is not None:  # the contact cannot supply what v needs: the nearest v it can (as ContouringController)
            v_c = wc.project(data, self.stance, wk.v, wk.wrench, wk.A, wk.A[:6])
            if v_c is not None:
                wk.v[:] = v_c
                if not solve_entry(dat, self.robot, wk):
                    raise np.linalg.LinAlgError("singular decoupling matrix [J_st; J_y]")
        return wk.u
