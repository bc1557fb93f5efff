"""The contour row's return to the line after a sideways push, faster once the robot has settled.

The contour row y_h − σ(θ) closes a large error at the catch-up rate c (controller.catch_up.contour; eq. 13 written
v = −Kd (ė − ė*) with the rate target ė* = −clip((Kp/Kd) e, ±c), contourwalk.control.kernel.pd).  c = 0.1 m/s is
what a robot still recovering from a push can follow (faster, constant rates lose cases: docs/ground.md, "Catching
up after a push"), but a run that survives a push with a lateral excursion of more than ~0.27 m is then not back
within 2 mm 4 s after the push.  So c is scheduled on the state:

- **settled**: at a control update the hip follows the return, |ė_y − ė*| / ω ≤ ``capture`` (m: the capture point
  within that of where the catch-up asks it to be; ω = √(g/z_h)), |e_y| > ``engage`` (m: the row is returning at
  all), the disturbance observer's estimate is zero (the push is over: its deadband), the contact QP did not give
  way on the contour row by more than ``give_way`` (m/s²: the CoP has room).  (The lateral capture step's offset,
  contourwalk.control.stepping, is then at most its gain · ``capture`` less its deadband, 0.4 cm at the defaults; its
  width floor does move most landings of the return outward, the hip being closer to the stance foot than on the
  gait, and is no sign of a recovery);
- settled at every update for ``hold`` (s, two steps), the rate rises from the catch-up's own c₀ towards
  ``rate`` at ``slew`` (m/s²); at the first update that is not settled it falls back towards c₀ at ``slew``;
- near the line it is limited to √(2 ``brake`` |e_y|) (not below c₀): the hip decelerates at ``brake`` (m/s²)
  into the band where the paper's law takes over (|e| < c Kd/Kp), instead of arriving at the faster rate, from
  which the double pole at −29/s would ask up to 1.06 · c / (0.1 m/s) m/s² sideways.

The rate is written into the controller's ``kernel.Command.catch_up`` (the contour row) and the lateral capture
step's rate target (its ė*), so both see the same ė*.  With no push |e_y| stays below 1 mm (< ``engage``), the
schedule never leaves c₀ and nothing is written: the run is the run without it, bit for bit (tested).

What it does to the paper's conditions: nothing to the outputs or the gait (A1–A3); it is the rate target of the
contour row's command law (eq. 13) alone, a first-order approach at rate c beyond |e| = c Kd/Kp as before, with c
between c₀ and ``rate``.  Measured: docs/ground.md, "The return to the line, faster once settled".
"""

from __future__ import annotations

from dataclasses import dataclass
from math import sqrt

import numpy as np

from contourwalk.config.names import Output
from contourwalk.control.stepping import rate_target

ROW = Output.Y_H.value


@dataclass
class SettledReturn:
    """Settings: omega (1/s): √(g/z_h) of the gait; rate (m/s): the contour row's catch-up rate once settled;
    capture, engage (m); give_way (m/s²); hold (s); slew, brake (m/s²).  ``command``: the controller's
    kernel.Command (set by :meth:`bind`; its contour-row catch-up rate at bind time is c₀)."""

    omega: float
    rate: float = 0.2
    capture: float = 0.02
    engage: float = 0.02
    give_way: float = 1.0
    hold: float = 0.6
    slew: float = 0.25
    brake: float = 0.3
    command: object = None
    lateral: object = None  # the lateral capture step's settings (contourwalk.control.stepping.LateralCapture) or None
    base: float = 0.0  # c₀ (m/s): the catch-up's contour rate
    scheduled: float = 0.0  # the slewed rate (m/s), before the brake near the line
    settled_since: float = np.inf  # s: settled at every update since then
    last_t: float | None = None
    updates: int = 0  # control updates with the rate above c₀
    peak: float = 0.0  # the largest rate given (m/s)
    opened: float | None = None  # s: the first time the rate rose

    def bind(self, command, lateral=None) -> None:
        self.command, self.lateral = command, lateral
        self.base = self.scheduled = float(command.catch_up[ROW])

    def settled(self, y: np.ndarray, ydot: np.ndarray, force: np.ndarray, give_way: float) -> bool:
        """Whether the hip follows the return at this update (the conditions of the module's docstring)."""
        c = self.command
        e = float(y[ROW])
        target = rate_target(e, float(c.kp[ROW] / c.kd[ROW]), float(c.catch_up[ROW]))
        return (abs(e) > self.engage and abs(float(ydot[ROW]) - target) / self.omega <= self.capture
                and not np.any(force) and give_way <= self.give_way)

    def update(self, t: float, y: np.ndarray, ydot: np.ndarray, force: np.ndarray, give_way: float = 0.0) -> float:
        """At the control update at t (s) with the last update's outputs y, ẏ, the observer's estimate ``force``
        (N, zero within its deadband) and the last contact QP's |v − v_PD| on the contour row (m/s²): set the
        contour row's rate; returns it (m/s)."""
        dt = 0.0 if self.last_t is None else max(t - self.last_t, 0.0)
        self.last_t = t
        if self.settled(y, ydot, force, give_way):
            self.settled_since = min(self.settled_since, t)
        else:
            self.settled_since = np.inf
        up = t - self.settled_since >= self.hold
        goal = self.rate if up else self.base
        step = self.slew * dt
        self.scheduled = min(self.scheduled + step, goal) if goal > self.scheduled else max(self.scheduled - step, goal)
        if self.scheduled <= self.base and float(self.command.catch_up[ROW]) == self.base:
            return self.base  # (c₀ and nothing to write: the run without it, bit for bit)
        c = max(self.base, min(self.scheduled, sqrt(2.0 * self.brake * abs(float(y[ROW])))))
        self.command.catch_up[ROW] = c
        if self.lateral is not None:
            self.lateral.rate = c
        if c > self.base:
            self.updates += 1
            self.peak = max(self.peak, c)
            self.opened = t if self.opened is None else self.opened
        return c

    def summary(self) -> dict:
        """summary.json's keys: how often and how fast it returned."""
        return {"settled_return_updates": self.updates, "settled_return_peak": self.peak,
                "settled_return_opened": self.opened}
