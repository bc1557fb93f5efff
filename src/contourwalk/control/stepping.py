"""Stepping to recover: where the contact QP has no authority left (the CoP at its bound), move the coming
swing foot's landing point, φ₄(θ*) and φ₅(θ*) (the step length and width), from the state.

The instantaneous capture point of a linear inverted pendulum at the hip, ξ = p + ṗ/ω with ω = √(g/z_h),
is where the foot must land to bring the hip to rest above it.  Relative to where the gait's reference
puts it, its error is

    e_ξ = e + ė/ω,   e = [x_h − s_d(t), y_h − σ(θ)]   (the position and contour outputs of eq. 11)

zero on the zero-error manifold.  Beyond a deadband (touchdowns leave a few mm of e_ξ on the gait), the
swing foot's landing target moves by Δ = gain · (e_ξ less the deadband), limited to ``max_step`` and, laterally,
never towards the stance foot (the swing leg would cross it); Δ is added to the last two Bezier
coefficients of φ₄ and φ₅ (eq. 9: the target's value and slope at θ* move, φ at θ0 does not), and held
from ``freeze`` of the step's phase on (the foot must get there).  A new step starts from the gait's
own pattern.  With no push e_ξ stays within the deadband and the pattern is the gait's, bit for bit.

What it does to the paper's conditions: A1–A3 (Theorem 2) hold for the landing at φ(θ*); a moved landing
starts the next step off the manifold (y_st ≠ y_std), which Theorem 3 allows as a bounded |y_st − y_std|;
the controller keeps the phase going (ContouringController.set_stance takes x_st at the gait's landing point,
x_st − Δ_x, so θ⁺ = θ0, not θ0 − Δ_x); the contour output is y_h itself, so the line is regained over the
next steps (docs/ground.md, "Stepping to recover").

The lateral capture step (``lateral``, off by default): sideways, the pattern's landing target is relative to
the hip (φ₅ = y_sw − y_h), so the foot already follows the hip's offset e_y; what it does not follow is the
hip's velocity.  The foot that brings the hip to rest over it (the capture point relative to the hip) is
ė_y/ω further out, and while the contour row closes its error at a bounded rate c (controller.catch_up) the
hip is meant to move at ė* = −clip((Kp/Kd) e_y, ±c), so Δ_y = gain (ė_y − ė*)/ω less ``deadband``.  It acts in
a step from the first update at which the contact QP gave way on the contour row y_h (|v − v_PD| on it beyond
``give_way``, m/s²: the CoP at its bound, the ankle out of authority) until ``freeze`` (the step of the push
included), moving at most ``speed`` (m/s: a jump of centimetres mid-swing tips the stance foot), inward (towards
the stance foot) at most ``inward``; outward (away from the stance foot) at ``outward_speed`` and, past ``freeze``,
growing outward by the capture step alone until ``outward_freeze`` (both off by default: a push late in a step
leaves the swing foot 50-100 ms to move out, docs/ground.md).  And (``width``) never narrower than the gait's step width less ``narrow``
from the stance foot: the hip-relative landing is narrower than the gait's wherever the hip has come closer to the
stance foot than on the gait (returning to the line), and the soles, 9.5 mm apart on the gait, pass through each
other (the model's feet do not collide).  Measured: docs/ground.md "Stepping to recover".  After a floor step the
lateral offset may be the two-step plan's instead (``two_step``, contourwalk.control.two_step; off by default).

The deadband's default, 8 cm, is what the ankle recovers alone (measured with the disturbance observer: runs
without stepping came back from |e_ξ| of 82-92 mm along and 82-100 mm sideways); with 5 mm the law moved
landings the ankle would have absorbed and lost cases the plain law wins (docs/ground.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from contourwalk.config.names import PATTERN_ROWS, Output

X_H2SW = 1 + PATTERN_ROWS.index(Output.X_H2SW)  # rows of Pattern.a (row 0: the sway)
Y_H2SW = 1 + PATTERN_ROWS.index(Output.Y_H2SW)


def capture_error(y: np.ndarray, ydot: np.ndarray, omega: float) -> np.ndarray:
    """e_ξ = e + ė/ω (m), along and sideways: the capture point's error from the position and contour rows."""
    return np.array([y[Output.X_H] + ydot[Output.X_H] / omega, y[Output.Y_H] + ydot[Output.Y_H] / omega])


def rate_target(e: float, kp_kd: float, c: float) -> float:
    """ė* (m/s), the rate at which a row with a catch-up rate c (m/s) is asked to close its error e: eq. (13)'s
    −(Kp/Kd) e limited to ±c (contourwalk.control.kernel.pd); 0 without a catch-up rate (c = 0)."""
    return -float(np.clip(kp_kd * e, -c, c))


@dataclass
class CapturePointStepping:
    """The stepping law's settings and state.  omega (1/s): √(g/z_h) of the gait; gain (−); deadband (m)
    on each axis of e_ξ; max_step (m): the largest |Δ_x|, |Δ_y|; inward (m): how far towards the stance
    foot Δ_y may go; freeze: the phase fraction from which Δ is held."""

    omega: float
    gain: float = 1.0
    deadband: float = 0.08
    max_step: tuple[float, float] = (0.1, 0.08)
    inward: float = 0.0
    freeze: float = 0.75
    lateral: LateralCapture | None = None  # the lateral capture step (None: Δ_y from e_ξ as along)
    offset: np.ndarray = field(default_factory=lambda: np.zeros(2))  # Δ (m) of this step
    largest: np.ndarray = field(default_factory=lambda: np.zeros(2))  # the largest |Δ| of any step (m)
    steps: int = 0  # steps whose landing moved
    _base: np.ndarray | None = field(default=None, repr=False)
    _moved: bool = False
    _acting: bool = False  # the lateral capture step acts in this step
    _t: float | None = None  # the time of the last update (s)

    def new_step(self, a: np.ndarray) -> None:
        """A new step (or blend) with the pattern's coefficients a (Pattern.a, changed in place later)."""
        self._base = a[:, [X_H2SW, Y_H2SW], -2:].copy()
        self.offset[:] = 0.0
        self._moved = False
        self._acting = False
        self._t = None

    def apply(self, a: np.ndarray, stance: int) -> None:
        """This step's offset Δ on stance ``stance``'s swing rows of a (a new pattern mid-step: the same landing moves)."""
        a[stance, [X_H2SW, Y_H2SW], -2:] = self._base[stance] + self.offset[:, None]

    def error(self, y: np.ndarray, ydot: np.ndarray) -> np.ndarray:
        """e_ξ (m): the capture point's error from the outputs' position and contour rows."""
        return capture_error(y, ydot, self.omega)

    def update(self, a: np.ndarray, stance: int, y: np.ndarray, ydot: np.ndarray, fraction: float,
               give_way: float = 0.0, t: float = 0.0, y_st: float | None = None) -> bool:
        """Move the landing target of stance ``stance``'s (0 = L, 1 = R) swing foot in a from the outputs
        y, ẏ of the last control update at phase ``fraction`` (give_way: |v − v_PD| of its contact QP on the
        contour row, m/s²; t: its time, s; y_st: the stance foot's lateral position, m); whether the pattern now differs from the gait's."""
        if self._base is None or fraction < 0.0:
            return self._moved
        late = fraction >= self.freeze  # past freeze: held, but for the lateral offset's outward growth to outward_freeze
        ts = self.lateral.two_step if self.lateral is not None else None  # (contourwalk.control.two_step)
        planned = ts is not None and ts.armed and fraction < ts.freeze  # the landing after a floor step: planned
        if late and not planned and (self.lateral is None or fraction >= self._outward_freeze()):
            return self._moved
        e = self.error(y, ydot)
        d = self.gain * np.sign(e) * np.maximum(np.abs(e) - self.deadband, 0.0)
        lim = np.asarray(self.max_step, float)
        d = np.clip(d, -lim, lim)
        inward = self.inward
        side = -1.0 if stance == 0 else 1.0  # the swing foot's outward direction (the right foot swings: -y)
        if self.lateral is not None:
            d[1], inward = self._lateral(y, ydot, give_way, t, side), self.lateral.inward
        if planned:  # two steps ahead (the capture step's offset where further out), until the plan's freeze
            d[0] = self.offset[0] if late else d[0]
            d[1] = ts.combine(side * max(side * d[1], -inward), side, t)
            if self.lateral.width > 0.0 and y_st is not None:
                d[1] = self._no_narrower(d[1], stance, y, ydot, fraction, y_st)
        elif late:  # between freeze and outward_freeze: the along offset held, the lateral one grows only outward,
            d[0], d[1] = self.offset[0], side * max(side * d[1], side * self.offset[1])  # by the capture step alone
        else:
            d[1] = side * max(side * d[1], -inward)
            if self.lateral is not None and self.lateral.width > 0.0 and y_st is not None:
                d[1] = self._no_narrower(d[1], stance, y, ydot, fraction, y_st)
        if not np.any(d) and not self._moved:
            return False
        self.offset[:] = d
        self.apply(a, stance)
        if np.any(d) and not self._moved:
            self.steps += 1
        self._moved = self._moved or bool(np.any(d))
        self.largest[:] = np.maximum(self.largest, np.abs(d))
        return self._moved

    def _outward_freeze(self) -> float:
        """The phase fraction up to which the lateral offset may still grow outward (freeze unless set later)."""
        late = self.lateral.outward_freeze if self.lateral is not None else None
        return self.freeze if late is None else max(late, self.freeze)

    def _lateral(self, y: np.ndarray, ydot: np.ndarray, give_way: float, t: float, side: float) -> float:
        """Δ_y (m) of the lateral capture step: gain (ė_y − ė*)/ω less the deadband once it acts in this step
        (else 0), moving at most ``speed`` (m/s) from the last update's, outward (``side``) at most ``outward_speed``."""
        lc = self.lateral
        e, edot = float(y[Output.Y_H]), float(ydot[Output.Y_H])
        target = rate_target(e, lc.kp_kd, lc.rate)  # ė* (m/s): the catch-up's rate target
        x = lc.gain * (edot - target) / self.omega
        d = float(np.sign(x) * max(abs(x) - lc.deadband, 0.0))
        self._acting = self._acting or (give_way > lc.give_way and d != 0.0)
        d = float(np.clip(d, -lc.max_step, lc.max_step)) if self._acting else 0.0
        dt = max(t - self._t, 0.0) if self._t is not None else 0.0  # (no move at a step's first update)
        out = lc.speed if lc.outward_speed is None else lc.outward_speed
        lo, hi = (out, lc.speed) if side < 0.0 else (lc.speed, out)  # the rate limits towards -y and +y
        d = float(np.clip(d, self.offset[1] - lo * dt, self.offset[1] + hi * dt))
        self._t = t
        return d

    def _no_narrower(self, dy: float, stance: int, y: np.ndarray, ydot: np.ndarray, fraction: float,
                     y_st: float) -> float:
        """Δ_y moved outward where the landing would be narrower, from the stance foot, than the gait's width less
        ``narrow``: the landing's lateral position is y_land + e_y(T) + Δ_y (the pattern is hip-relative; y_land
        the gait's, mirrored for the right stance; e_y(T) ≈ e_y + ė_y (1 − fraction) step_time)."""
        lc = self.lateral
        side = -1.0 if stance == 0 else 1.0  # the swing foot's outward direction
        e_t = float(y[Output.Y_H] + ydot[Output.Y_H] * max(1.0 - fraction, 0.0) * lc.step_time)
        width = side * (side * lc.width / 2.0 + e_t + dy - y_st)  # the landing's distance from the stance foot
        need = lc.width - lc.narrow - width
        return dy + side * need if need > 0.0 else dy


@dataclass
class LateralCapture:
    """The lateral capture step's settings: gain (−); give_way (m/s²): the contact QP's |v − v_PD| on the contour
    row beyond which it acts; deadband (m): the capture offset ignored; max_step, inward (m): the largest
    |Δ_y| outward, inward; speed (m/s): the largest rate of change of Δ_y; width (m): the gait's step width (0: no
    floor), narrow (m): how much narrower than it a landing may be, step_time (s): the gait's; outward_speed (m/s): the
    rate limit away from the stance foot (None: speed); outward_freeze: the phase fraction up to which Δ_y may still
    grow outward past the step's freeze (None: freeze); rate (m/s), kp_kd (1/s): the contour row's catch-up rate and
    Kp/Kd (ė*)."""

    gain: float = 0.7
    give_way: float = 0.0
    deadband: float = 0.01
    max_step: float = 0.15
    inward: float = 0.06
    speed: float = 0.5
    width: float = 0.0
    narrow: float = 0.005
    step_time: float = 0.3
    outward_speed: float | None = None  # m/s: the largest rate of change outward (None: speed)
    outward_freeze: float | None = None  # the phase fraction to which it may still grow outward (None: freeze)
    rate: float = 0.0
    kp_kd: float = 841.0 / 58.0
    two_step: object | None = None  # contourwalk.control.two_step.TwoStep: the landing after a floor step (None: off)
