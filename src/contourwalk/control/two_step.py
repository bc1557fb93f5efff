"""The landing after a floor step, planned two steps ahead (``controller.two_step``; docs/ground.md, "The landing
after a floor step").

After a large sideways push the stance that follows the one holding the capture point is the other foot, put down at
the soles' floor (``stepping.lateral.width``: the feet do not cross) with the linear inverted pendulum's capture point
of the CoM, ξ_y = y + ẏ/ω (m, ω = √(g/z_h), 1/s), beyond its INNER edge: no CoP on that sole holds ξ, which runs
away from it as e^(ωt).  The swing foot of that stance (the foot on the push's side) must land so that its own stance
brings ξ back far enough for the floor landing after it, next to it, to hold ξ; the lateral capture step
(contourwalk.control.stepping) lands it AT ξ (its offset grows at 0.5 m/s until the step's freeze, 0.11 m), and the
walk crabs sideways, each floor stance adding 0.4-0.7 m/s.

Two steps ahead, with the LIP: the landing sole's centre c, its CoP at c for its stance T (the gait's step time)
and ξ_d the capture point at its touchdown; at its end ξ − c = (ξ_d − c) e^(ωT).  The floor landing after it puts the
other sole's inner edge W' = w − narrow − 2 inset − b from c (w: the gait's ankle width, b: the sole's half width,
inset: the sole centre's inset from the ankle towards the line; W' = 0.08 m on the shipped model), so ξ ends
``margin`` inside it when

    (ξ_d − c) · (−s) ≥ (W' + margin) e^(−ωT),     s: the landing foot's outward direction (−1: the right foot)

i.e. the landing sole lies d = (W' + margin) e^(−ωT) beyond ξ_d (3.3 cm at margin 0.02 m, T = 0.295 s).  ξ_d is
predicted with the LIP on the stance sole's CoP p (the point of the sole less ``cop_margin`` nearest ξ; :func:`lip_rate`)
over the step's time left τ = (1 − f) T.  The swing pattern is hip-relative (φ₅ = y_sw − y_h, eq. 11), so the
landing's ankle is y_h(T) + φ₅(θ*) + Δ_y, and with the hip moving as the CoM

    Δ_y = ẏ(τ)/ω + (y − y_h) + s (d + inset − |φ₅(θ*)|)

taken where it is further out than the lateral capture step's own offset, at most ``max_step`` (m), changing at
``speed`` (m/s) after its first value, which is taken at once (the step's start: the swing foot is still near the
ground), and held from ``freeze`` of the step's phase.  The plan is armed for one step when, at the step's first
update within ``latest`` of its phase, ξ lies beyond the stance sole's inner edge by more than ``inner`` (m) AND the
contour row's capture offset e_y + ė_y/ω lies beyond ``offset`` (m) towards the swing foot (the floor step after a
push, not a touchdown's transient).  On the unpushed gait ξ stays inside the stance sole's inner edge at the steps'
starts (by 14 mm or more), so an unpushed run is the run without it, bit for bit.

What the LIP does not see: the swing leg's own outward swing stalls ξ in the last ~50 ms of the step (angular
momentum: the CMP leaves the CoP), so ξ_d comes out ~0.1 m short of the prediction and the target sits at
``max_step`` for most of the step (measured, docs/ground.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from contourwalk.control.soles import SIDE_SIGN, Soles


def lip_rate(y: float, v: float, c: float, reach: float, omega: float, tau: float) -> float:
    """ẏ(τ)/ω (m) of the linear inverted pendulum ÿ = ω² (y − p) from y (m), ẏ = v (m/s), the CoP p fixed at the point
    of [c − reach, c + reach] nearest the capture point ξ = y + v/ω (the sole less its margin)."""
    xi = y + v / omega
    p = c + min(max(xi - c, -reach), reach)
    a, b = (xi - p) / 2.0, (y - p - v / omega) / 2.0  # y − p = a e^(ωt) + b e^(−ωt)
    return float(a * np.exp(omega * tau) - b * np.exp(-omega * tau))


@dataclass
class TwoStep:
    """The two-step landing's settings and state.  omega (1/s); step_time (s): the gait's; y_std (m): |φ₅(θ*)|, the
    pattern's landing offset from the hip; inset (m): the sole centre's inset from the ankle; gap (m): W', from a
    sole's centre to the inner edge of a floor landing beside it; inner, offset, margin, max_step, cop_margin (m);
    speed (m/s); latest, freeze (phase fractions)."""

    omega: float
    step_time: float
    y_std: float
    inset: float
    gap: float
    inner: float = 0.1
    margin: float = 0.02
    offset: float = 0.08
    latest: float = 0.1
    max_step: float = 0.15
    speed: float = 1.0
    freeze: float = 0.9
    cop_margin: float = 0.01
    armed: bool = False  # this step's landing is planned two steps ahead
    target: float | None = None  # Δ_y (m) of the last update, None while not armed
    log: list = field(default_factory=list)  # (t, stance, fraction, beyond (m)) at each arming
    _checked: bool = False
    _fresh: bool = False  # no update yet since the touchdown (its phase is the last step's)
    _last: float | None = None  # the offset taken at the last update (m), None before the first
    _tl: float = 0.0  # its time (s)
    _soles: Soles = field(default_factory=Soles)

    def new_step(self) -> None:
        """A touchdown: the next step is checked afresh."""
        self.armed, self.target, self._checked, self._last, self._fresh = False, None, False, None, True

    def _sole(self, model, data, stance: int) -> tuple[float, float]:
        return self._soles.sole(model, data, stance)

    def update(self, model, data, stance: int, fraction: float, t: float, e_xi: float) -> None:
        """Arm the plan at a floor step; while armed, the target Δ_y of the swing foot's landing from the CoM's state
        (``e_xi``: the contour row's capture offset e_y + ė_y/ω, m, of the last update)."""
        if self._fresh:  # (the first update after a touchdown still reads the old step's phase)
            self._fresh = False
            return
        if self._checked and not self.armed:
            return
        c, half = self._sole(model, data, stance)
        mujoco.mj_subtreeVel(model, data)  # (the CoM's velocity, data.subtree_linvel[0]: derived, not state)
        y, v = float(data.subtree_com[0][1]), float(data.subtree_linvel[0][1])
        s = -SIDE_SIGN[stance]  # the swing foot's outward direction
        if not self._checked:
            if not 0.0 <= fraction <= self.latest:
                self._checked = fraction > self.latest
                return
            beyond = SIDE_SIGN[stance] * (c - y - v / self.omega) - half  # + beyond the inner edge
            if beyond <= self.inner or s * e_xi <= self.offset:
                return
            self.armed, self._checked = True, True
            self.log.append((t, stance, fraction, beyond))
        tau = max(1.0 - fraction, 0.0) * self.step_time
        vt = lip_rate(y, v, c, half - self.cop_margin, self.omega, tau)  # ẏ(τ)/ω (m)
        d = (self.gap + self.margin) * np.exp(-self.omega * self.step_time)
        self.target = float(vt + y - float(data.qpos[1]) + s * (d + self.inset - self.y_std))  # (+ CoM − hip)

    def summary(self) -> dict:
        """summary.json's key: how many steps' landings were planned two steps ahead."""
        return {"two_step_steps": len(self.log)}

    def combine(self, dy: float, side: float, t: float) -> float:
        """The lateral offset (m): the capture step's ``dy`` or, where further out (``side``), the target, at most
        ``max_step`` outward, changing at most ``speed`` after its first value."""
        if not self.armed or self.target is None:
            return dy
        x = side * min(max(side * dy, side * self.target), self.max_step)
        if self._last is not None:
            step = self.speed * max(t - self._tl, 0.0)
            x = float(np.clip(x, self._last - step, self._last + step))
        self._last, self._tl = x, t
        return x
