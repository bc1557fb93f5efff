"""A quick step after a sideways push: while the hip's lateral capture point is outside the stance sole, the step in
progress is re-based onto a slower member of the gait family, a shorter step at the same hip speed, so that it
ends sooner and the next foot can step towards the capture point (docs/ground.md, "A quick step").

The gait family keeps one step TIME per speed (docs/ground.md, "How it starts from rest"): its member for speed v
steps L(v) ≈ 0.29 s × v.  At the hip's speed ẋ_h the member for v < ẋ_h ends its step after L(v) / ẋ_h instead
of L(ṡ_d) / ẋ_h; its rows are in the phase θ, so they ask φ''(θ) θ̇², (ẋ_h / L(v))² × the member's own
accelerations per unit of phase-time: at 0.45 m/s the 0.3 m/s member's 8.7 cm step lasts 0.19 s and asks 2.3× the
gait's.

The linear inverted pendulum at the hip, ξ = y_h + ẏ_h / ω (m, ω = √(g/z_h)), runs away from the CoP at the rate ω
once ξ leaves the sole: the time left on that stance foot is what the step's duration decides.  The law here, at a
control update: when ξ lies beyond the stance sole's OUTER edge by more than ``margin`` (the swing foot cannot reach it
without crossing; the next swing, the stance foot's, must start sooner), in the step's first ``latest`` of phase, or
beyond its INNER edge (towards the swing foot) by more than ``inner``, in its first ``inner_latest`` (at the
touchdown: the foot landed far short of ξ, the swing foot must get there before ξ runs further), the step goes on
with the member for ``speed`` at the same fraction of its phase:

    θ' = θ0' + f L',   f = (θ − θ0) / L,   x_st' = x_h − θ'

(the hip stays where it is; θ = x_h − x_st, eq. 11's phase, goes on at θ̇ = ẋ_h, so the rest of the step lasts
(1 − f) L' / ẋ_h).  Once per step.  On the gait ξ stays inward of the stance sole's centre, and past its inner edge by
a few mm only after mid-step (docs/ground.md), so an unpushed run is the run without it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from contourwalk.control.soles import SIDE_SIGN, Soles


@dataclass
class QuickStep:
    """The quick step's settings and what it did.  speed (m/s): the family member whose (shorter) step is taken;
    margin (m): how far beyond the stance sole's outer edge the capture point must be (negative: within it); inner
    (m): how far beyond its inner edge; latest, inner_latest: the phase fractions up to which a step may be re-based
    for an outward, an inward capture point; omega (1/s): √(g/z_h) of the gait."""

    omega: float
    speed: float = 0.3
    margin: float = 0.0
    inner: float = 0.15
    latest: float = 0.6
    inner_latest: float = 0.1
    restart: bool = True  # the step after a quick one starts its phase at θ0 (else θ⁺ = the quick member's θ0)
    active: bool = False  # this step was re-based
    log: list = field(default_factory=list)  # (t, stance, fraction, beyond (m), side: +1 outward / -1 inward)
    _done: bool = False
    _soles: Soles = field(default_factory=Soles)

    def new_step(self) -> bool:
        """A touchdown; whether the step that ended was a quick one."""
        was, self._done, self.active = self.active, False, False
        return was

    def beyond(self, model, data, stance: int) -> tuple[float, float]:
        """(m, side): how far the capture point ξ_y lies beyond the stance sole's outer (side +1) or inner (−1) edge
        (negative: within), from the hip's position and velocity (the free joint's y, ẏ) and the sole box."""
        c, half = self._soles.sole(model, data, stance)
        xi = float(data.qpos[1] + data.qvel[1] / self.omega)
        d = SIDE_SIGN[stance] * (xi - c)  # + outward of the sole's centre
        return (d - half - self.margin, 1.0) if d >= 0.0 else (-d - half - self.inner, -1.0)

    def wanted(self, model, data, stance: int, fraction: float, t: float) -> bool:
        """Whether the step in progress is to be re-based now (at most once per step)."""
        if self._done or not 0.0 <= fraction <= self.latest:
            return False
        out, side = self.beyond(model, data, stance)
        if out <= 0.0 or (side < 0.0 and fraction > self.inner_latest):
            return False
        self._done = True
        self.log.append((t, stance, fraction, out, side))
        return True
