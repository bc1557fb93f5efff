"""The interface between the simulation loop and a controller.

The loop (contourwalk.hybrid.simulation) uses exactly what :class:`Controller` declares: ``reset`` once,
``set_stance`` at every touchdown, ``compute`` at the control rate (zero-order hold in between) or,
where ``compiled`` gives them, the controller's compiled parts inside its own compiled steps,
``phase_fraction`` for the touchdown guard, ``set_condition_check`` from the fault monitor, and the
``diagnostics`` for its log.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np


@dataclass
class Diagnostics:
    """What the last ``compute`` saw and commanded (for logs and tests)."""

    y: np.ndarray = field(default_factory=lambda: np.zeros(11))  # outputs (m, rad, -)
    ydot: np.ndarray = field(default_factory=lambda: np.zeros(11))
    v: np.ndarray = field(default_factory=lambda: np.zeros(11))  # commanded ÿ
    drift: np.ndarray = field(default_factory=lambda: np.zeros(11))
    J: np.ndarray | None = None  # output Jacobian (11, nv)
    qacc: np.ndarray | None = None  # predicted q̈ (rad/s², m/s²)
    wrench: np.ndarray = field(default_factory=lambda: np.zeros(6))  # predicted stance wrench
    theta: float = 0.0  # phase (m)
    theta_dot: float = 0.0
    condition: float = 0.0  # condition number of [J_st; J_y] when checked, else 0


class Controller:
    """Base class: a controller maps (t, MuJoCo state) to the 11 hinge torques (N·m)."""

    name = "controller"
    output_names: tuple[str, ...] = ()
    check_condition_every: int = 0  # evaluate cond([J_st; J_y]) every this many calls (0: never)

    def reset(self, data: mujoco.MjData, stance: str, x_st: float, y_st: float, t: float) -> None:
        self.set_stance(stance, x_st, y_st, t)

    def set_stance(self, stance: str, x_st: float, y_st: float, t: float) -> None:
        """A new step begins: stance leg and the stance foot's position (x_st, y_st) in m (eq. 11)."""
        self.stance, self.x_st, self.y_st = stance, x_st, y_st

    def compute(self, t: float, data: mujoco.MjData) -> np.ndarray:
        raise NotImplementedError

    def phase_fraction(self) -> float:
        """How far the step has come at the last ``compute``: (θ - θ_0) / step length (1 at θ*).
        A controller without a phase returns 1 (any firm touch after lift-off ends the step)."""
        return 1.0

    def compiled(self):
        """The controller as compiled parts (a contourwalk.control.kernel.Compiled) that the loop runs inside
        its compiled steps; None (this default): the loop calls ``compute`` from Python."""
        return

    def set_condition_check(self, every: int) -> None:
        """Evaluate cond([J_st; J_y]) into ``diagnostics.condition`` every ``every`` calls (0: never)."""
        self.check_condition_every = every

    diagnostics: Diagnostics
