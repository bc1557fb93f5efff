"""The lateral swing row re-based at a wide step's touchdown (``controller.rebase``, docs/ground.md "The swing row
re-based after a wide step").

The walking pattern's lateral swing row is hip-relative (eq. 9-11: y = y_h2sw − φ₅(θ), y_h2sw = y_sw − y_h, m), and a
new step's pattern starts at φ₅(θ0), where the gait's swing foot is at the touchdown.  After a sideways push the hip
is far from there: the failing right 15 N·s pushes end a stance with the capture point beyond the stance sole's outer
edge, the other foot lands at the soles' floor (contourwalk.control.feet_apart) with the capture point 0.17-0.2 m
beyond its inner edge, and at the touchdown after it, which the lateral capture step (contourwalk.control.stepping)
moved outward, the new swing foot (the one that stood at the floor) is 0.2-0.24 m from where φ₅(θ0) puts it: the row
asks an acceleration of Kp × 0.2 m = 170 m/s² at once, and the run diverges within 5 ms.

At the first control update after such a touchdown :class:`Rebase` moves the new swing row's Bezier coefficients
(eq. 9, φ₅(θ) = Σ_j a_j B_j(θ), M = 6, a_j in m) by

    Δφ(θ) = δ₀ B₀(θ) + δ₁ Σ_{j=1..M−1} w_j B_j(θ),   w_j = (M−1−j)/(M−2)  (1, ¾, ½, ¼, 0),
    Δφ(θ_now) = e (m),   dΔφ/dθ(θ_now) = 0

so that the pattern starts where the foot is (the error's value, not its rate: the rate matched at the impact, 0.3-0.7
m/s, was worse, docs/ground.md), fades back to the gait's over the step, and lands where the gait's landing coefficients
a_{M−1}, a_M (the stepping law's, which moves them from there) put it.  ``carry`` (0..1) keeps that fraction of e
on the whole row instead (a constant shift of all coefficients: the landing moved by carry·e too; the stepping law's
base moves with it), the rest faded as above.

The gate: the wide-step case, not the error's size (the error is as large after a left or forward push, where a gate
on |e| alone lost runs).  While the disturbance observer's sideways gate holds (``sideways``: a force mostly across
the line, |F_y| > |F_x|, felt within ``hold``, s; contourwalk.control.edge's test), the re-base acts at a touchdown
with |e| > ``threshold`` (m) where

  - *wide*: the landing that just happened was moved outward (away from the other foot) by the lateral capture step
    or its width floor by at least ``outward`` (m; the stepping law's Δ_y at the landing), the landing foot on the
    push's side (``push_side``): the old stance foot, left behind by the hip, swings from where it stands;
  - *stood*: the new swing foot's own last landing was so moved (``stood``): it stands wide, further out than the
    hip-relative pattern starts it (the crab walk after the push, either foot);
  - *over*: the capture point ξ_y = y_h + ẏ_h/ω lies more than ``over`` (m) beyond the old stance sole's outer edge,
    on the push's side: that foot must swing out from under the hip at once.

A touchdown of the foot away from the push whose landing the floor moved while ξ was still on the old stance sole
(left 15 N·s at 3.03 s: 2 mm inside its outer edge) is not re-based: that re-base lost the run.  Without stepping's
lateral capture step the gate never opens and nothing is touched; with no push, or a push along the line, the
observer's sideways gate stays shut and the run is the run without the key, bit for bit.  It runs in the
controller's Python path, where the lateral capture step runs too (a coefficient change is data the compiled kernel
would read from Pattern.a as well; ContouringController.compiled() is not changed).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from contourwalk.config.names import PATTERN_ROWS, Output
from contourwalk.control import kernel
from contourwalk.control.bezier import bezier
from contourwalk.control.soles import SIDE_SIGN, Soles, push_side

ROW = 1 + PATTERN_ROWS.index(Output.Y_H2SW)  # the lateral swing row of Pattern.a (row 0: the sway)


def shapes(M: int) -> np.ndarray:
    """(2, M+1): the re-base's two coefficient shapes, δ₀ on a_0 and the linear blend w_j on a_1..a_{M−1} (w_{M−1} = 0:
    the landing's a_{M−1}, a_M untouched)."""
    E = np.zeros((2, M + 1))
    E[0, 0] = 1.0
    E[1, 1:M] = np.linspace(1.0, 0.0, M - 1)
    return E


def shift(a: np.ndarray, theta0: float, theta_end: float, theta: float, e: float, carry: float = 0.0) -> np.ndarray:
    """The coefficient change (m, like a: (M+1,)) that moves the Bezier row a (eq. 9) by e (m) at θ (m) with its slope
    there unchanged: carry·e on every coefficient, (1 − carry)·e by the two shapes (:func:`shapes`)."""
    M = a.shape[0] - 1
    E = shapes(M)
    val, d1, d2 = np.zeros(2), np.zeros(2), np.zeros(2)
    bezier(E, theta0, theta_end, theta, val, d1, d2, np.zeros((3, M + 1)))
    delta = np.linalg.solve(np.array([val, d1]), np.array([(1.0 - carry) * e, 0.0]))
    return delta @ E + carry * e


@dataclass
class Rebase:
    """The re-base's settings and what it did (the module's docstring): omega (1/s): √(g/z_h) of the gait; threshold
    (m): the least |e| of the new swing row; outward (m): the least outward Δ_y of a wide landing; sideways, push_side,
    stood: the gate's parts; hold (s); carry (−): the share of e kept to the landing; over (m, or None: off);
    disturbance: the observer's estimate (Work.disturbance, N; world axes)."""

    omega: float = 3.8
    threshold: float = 0.025
    outward: float = 0.01
    sideways: bool = True
    push_side: bool = True
    stood: bool = True
    hold: float = 4.0
    carry: float = 0.0
    over: float | None = 0.02
    disturbance: np.ndarray | None = None
    fires: list = field(default_factory=list)  # (t, stance, e (m), ė (m/s), Δ_y out (m), past (m), wide) per re-base
    switches: list = field(default_factory=list)  # (t, stance, Δ_y out, push side, past, gate open) per touchdown
    _stance: int | None = None
    _landing: float = 0.0  # m: the stepping law's Δ_y at the last update (the landing's, at a touchdown)
    _side: float = 0.0  # +1 / −1: the sideways push felt (+y / −y), 0: none
    _until: float = -np.inf  # s: felt until then
    _soles: Soles = field(default_factory=Soles)
    _out: list = field(default_factory=lambda: [0.0, 0.0])  # m: each foot's last landing's outward Δ_y

    def _felt(self, t: float) -> float:
        """The observer's sideways gate at t (edge's: |F_y| > |F_x|, held ``hold``): the push's side or 0."""
        side = 0.0 if self.disturbance is None else push_side(self.disturbance)
        if side != 0.0:
            self._side, self._until = side, t + self.hold
        return self._side if t < self._until else 0.0

    def beyond(self, model, data, stance: int) -> float:
        """How far (m) the hip's capture point ξ_y = y_h + ẏ_h/ω lies beyond the outer edge of stance ``stance``'s sole
        (negative: within it), from the free joint's y, ẏ and the sole box."""
        c, half = self._soles.sole(model, data, stance)
        xi = float(data.qpos[1] + data.qvel[1] / self.omega)
        return SIDE_SIGN[stance] * (xi - c) - half

    def update(self, ctrl, dat, data, t: float) -> bool:
        """At each control update of ctrl (the contouring controller, after its stepping law's update; ``data`` its
        MjData, ``dat`` the bound form): at the first one after a touchdown, the new swing row re-based where the
        gate opens.  Whether it was."""
        st_law = ctrl.stepping
        if st_law is None or st_law.lateral is None:
            return False
        side = self._felt(t)
        stance = int(ctrl.work.step[0].stance)
        landing, self._landing = self._landing, float(st_law.offset[1])
        if self._stance is None or stance == self._stance:
            self._stance = stance
            return False
        self._stance = stance
        out = SIDE_SIGN[stance] * landing  # m: the landing (the new stance foot) moved outward by the capture step
        old = 1 - stance  # the foot that stood until now: the new swing foot
        past = self.beyond(ctrl.biped.model, data, old)  # m: ξ beyond that sole's outer edge at the touchdown
        swing_out, self._out[stance] = self._out[old], out  # m: the new swing foot's own last landing's outward Δ_y
        felt = not self.sideways or side != 0.0
        wide = out >= self.outward and (not self.sideways or (side == SIDE_SIGN[stance] if self.push_side else felt))
        stood = self.stood and felt and swing_out >= self.outward  # the new swing foot stands where it landed wide
        over = (self.over is not None and past > self.over  # ξ went out over the old stance's pushed edge
                and (not self.sideways or side == SIDE_SIGN[old]))
        self.switches.append((t, stance, out, side, past, wide or over or stood))
        if not (wide or over or stood):  # (the outputs not touched: the run is the run without the key)
            return False
        wk, pat = ctrl.work, ctrl.pattern
        kernel.linearize_entry(dat, ctrl.robot, pat, np.array(ctrl.s_d(t)), wk)  # the new stance's outputs
        e, ed = float(wk.y[Output.Y_H2SW]), float(wk.ydot[Output.Y_H2SW])
        if abs(e) <= self.threshold or abs(float(wk.step[0].theta_dot)) < 1e-3:
            return False
        d = shift(pat.a[stance, ROW], pat.theta0, pat.theta_end, float(wk.step[0].theta), e, self.carry)
        pat.a[stance, ROW] += d
        if st_law._base is not None:  # the stepping law's landing base moves with a carried share
            st_law._base[stance, 1] += d[-2:]
        self.fires.append((t, stance, e, ed, out, past, wide, over, stood))
        return True

    def summary(self) -> dict:
        """summary.json's keys: how many touchdowns re-based the swing row, and the largest |e| (m)."""
        return {"rebase_fires": len(self.fires),
                "rebase_error_max": max((abs(f[2]) for f in self.fires), default=None)}
