"""The hip's roll and height given way before the contour row after a sideways push (the contact QP's weights).

The contact QP (contourwalk.control.contact_qp) returns the feasible command v nearest the PD law's in the weighted
norm Σ w_i (v_i − v_PD,i)²; its default weights let the hip's position and contour rows give way first (w = 1) and
hold the pelvis' roll θ_rh and the hip's height z_h (w = 30).  Where a sideways push has put the capture point
beyond the stance sole's edge (the CoP at its bound: the ankle has no authority left) the contour row's demand,
braking the hip sideways, is then simply not met.  Two other rows can still meet part of it, through the stance
foot's ground wrench, affine in v (λ = λ₀ + Λ v, eq. 12):

- θ_rh, the stance hip's roll: an angular acceleration of the pelvis and trunk about it changes the lateral force
  the sole must carry for the same CoP (the hip strategy: the upper body rolled towards the fall pushes the hip
  back);
- z_h, the hip's height: the sideways force that brings the hip back over the CoP is, for an inverted pendulum,
  (y_cop − y_h)(g + z̈_h)/z_h: an upward acceleration of the hip brakes it harder for the same CoP.

With their weights lowered to ``roll`` and ``height`` the QP trades their tracking for the contour row's while the
CoP is at its bound; the PD law (eq. 13) brings them back as the CoP gets room.

When.  After a sideways push: from an update at which the disturbance observer's estimate (the external force the
controller's model carries, work.disturbance, N; zero within the observer's deadband) is across the line more than
along it, |F_y| > |F_x|, until ``hold`` after the last such update (a forward push's sideways wobble does not start
it: with the capture point's trigger alone, forward 15-20 N·s lost 4 runs of 20 and won 2).  Within that,
the weights are lowered while the hip moves sideways faster than the contour row's catch-up asks, by more than
``trigger`` of capture point: |ė_y − ė*| / ω > trigger (m), ė* = −clip((Kp/Kd) e_y, ±c) the rate target of
the contour row's catch-up rate c (contourwalk.control.stepping.rate_target; c = 0 without catch-up: ė* = 0),
ω = √(g/z_h); and until ``hold`` (s) after the last update at which it did.  On the gait |ė_y|/ω stays below 1 mm
(docs/ground.md, "Stepping to recover"), so with no push the weights are never lowered and the run is the run
without it, bit for bit (tested).  After ``hold`` the weights return to the gait's geometrically over ``ramp`` (s):
a step in a weight is a step in the QP's command where the QP is active.

What it does to the paper's conditions: nothing where the QP is inactive (v = v_PD, eq. 13); where it is active the
command is another feasible one (a different trade of the rows' errors), off the zero-dynamics manifold in θ_rh and
z_h by bounded errors that the PD law closes.  Measured: docs/ground.md, "The hip's roll and height after a
sideways push".
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from contourwalk.config.names import Output
from contourwalk.control.soles import push_side
from contourwalk.control.stepping import rate_target

ROWS = (Output.THETA_RH.value, Output.Z_H.value)


@dataclass
class HipStrategy:
    """Settings: omega (1/s): √(g/z_h) of the gait; roll, height (−): the weights of θ_rh and z_h in the contact QP
    while it acts; trigger (m); hold, ramp (s).  ``command``: the controller's kernel.Command (gains, catch-up
    rates), ``weights``: the contact QP's weights (changed in place), both set by :meth:`bind`."""

    omega: float
    roll: float = 1.0
    height: float = 1.0
    trigger: float = 0.03
    hold: float = 2.0
    ramp: float = 0.5
    command: object = None
    weights: np.ndarray | None = None
    base: np.ndarray = field(default_factory=lambda: np.zeros(2))  # the rows' own weights (set by bind)
    until: float = -np.inf  # s: it acts until then
    sideways_until: float = -np.inf  # s: a sideways push was felt until hold before then
    updates: int = 0  # control updates at which it acted
    onsets: int = 0  # times it started acting

    def bind(self, command, weights: np.ndarray) -> None:
        self.command, self.weights = command, weights
        self.base = weights[list(ROWS)].copy()

    def excess(self, y: np.ndarray, ydot: np.ndarray) -> float:
        """|ė_y − ė*| / ω (m): how far the capture point runs from where the contour row's catch-up asks."""
        c, r = self.command, Output.Y_H
        target = rate_target(float(y[r]), float(c.kp[r] / c.kd[r]), float(c.catch_up[r]))
        return abs(float(ydot[r]) - target) / self.omega

    def update(self, t: float, y: np.ndarray, ydot: np.ndarray, force: np.ndarray) -> bool:
        """At the control update at t (s) with the outputs y, ẏ and the observer's estimated external force
        ``force`` (world, N; zero within its deadband): set the two rows' weights; whether they are lowered."""
        if push_side(force) != 0.0:  # (a push across the line)
            self.sideways_until = t + self.hold
        if t < self.sideways_until and self.excess(y, ydot) > self.trigger:
            if t >= self.until:
                self.onsets += 1
            self.until = t + self.hold
        on = t < self.until
        u = (t - self.until) / self.ramp if self.ramp > 0.0 else np.inf  # (the weights back: geometric, over ramp)
        for k, w in enumerate((self.roll, self.height)):
            b = float(self.base[k])
            self.weights[ROWS[k]] = w if on else (b if u >= 1.0 else w * (b / w) ** u)
        self.updates += int(on)
        return on

    def summary(self) -> dict:
        """summary.json's keys: how often it acted."""
        return {"hip_strategy_updates": self.updates, "hip_strategy_onsets": self.onsets}
