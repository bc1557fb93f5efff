"""The swing sole kept off the stance sole: a floor under the swing foot's lateral reference, in the world.

The walking pattern's lateral swing row is hip-relative (eq. 9-11: y_h2sw − φ₅(θ), y_h2sw = y_sw − y_h), so the
swing sole is asked to be at r = y_h + φ₅(θ) in the world wherever the hip goes.  Where the hip has come closer to
the stance foot than on the gait (after a sideways push, or returning to the line) r passes closer to the stance sole
than the gait does, and the soles, whose inner edges are only 10 mm apart on the gait's 0.22 m (0.15 m wide, 3 cm
inset), pass through each other: the model's feet do not collide (mjcf/README.md), a robot's would.  A landing
predicted wide enough mid-step (contourwalk.control.stepping, ``width``) is not enough: the hip moves on after the
prediction, and the swing foot with it.

The floor, in the stance foot's frame (its yaw ψ: after a push the robot turns a little, 31 mrad after 10 N·s to
the right, and across the world's y the soles, a step length apart along, come 4 mm closer than across the feet).  With
n = (−sin ψ, cos ψ) the stance foot's lateral axis, s the swing foot's outward direction (−1 when the right foot
swings), p_st the stance sole point, r = (r_x, r_y) the swing sole's reference in the world, and
x = s n·(r − p_st) − f how far the reference is beyond the floor f = 2 (inset + width/2) + ``gap`` (the sole-point
distance across at which the soles' inner edges are ``gap`` apart; m), the lateral row tracks

    r_y' = r_y + (s / cos ψ) (h(x) − x),   h(x) = x (x ≥ b),  (x + b)² / (4b) (|x| < b),  0 (x ≤ −b),   b = ``band``

instead of r_y: the reference is never closer to the stance foot than f across it, is C¹ in r (h′ = 1 at b, 0 at −b),
and is the pattern's wherever it is at least f + b away (on the gait, 0.2200 m against f + b = 0.218 m: nothing
changes).  Whatever r is (the gait's pattern, a landing moved by the stepping law, a recovery swing's r(t)), it is
read off the swing rows, r = p_sw − y, with J_r = J_sw − J_y, ṙ = v_sw − ẏ, r̈ = J_r q̈ + (drift_sw − drift_y); by the
chain rule (the stance foot held still)

    ṙ_y' = h′ ṙ_y + (1 − h′) tan ψ ṙ_x,   r̈_y' = h′ r̈_y + (1 − h′) tan ψ r̈_x + (s / cos ψ) h″ ẋ²,   ẋ = s n·ṙ

and the row becomes y' = p_sw,y − r_y' (J' = J_sw,y − J_r,y', ÿ' = J' q̈ + drift').  While it acts the foot is held in
the stance foot's frame, not the hip's: the hip may go on moving, the swing sole does not come closer.

What it does to the paper's conditions: on the gait it never acts (the run is the run without it); where it acts the
landing is wider than φ₅(θ*) asks, off the zero-dynamics manifold by a bounded |y_st − y_std| (Theorem 3), as a
landing the stepping law moved; the contour output and its reference are unchanged.  Straight line only (the floor
is across the world's y, the line's normal).  Measured: docs/ground.md, "The soles kept apart".
"""

from __future__ import annotations

from dataclasses import dataclass

from contourwalk.config.names import Output
from contourwalk.control.soles import push_side
from contourwalk.model.kinematics import SOLE

ROW, ROW_X, CONTOUR = Output.Y_H2SW.value, Output.X_H2SW.value, Output.Y_H.value


def soft_floor(x: float, b: float) -> tuple[float, float, float]:
    """h(x), h′(x), h″(x) of the floor (m, −, 1/m): x for x ≥ b, (x + b)²/(4b) on (−b, b), 0 for x ≤ −b."""
    if x >= b:
        return x, 1.0, 0.0
    if x <= -b:
        return 0.0, 0.0, 0.0
    return (x + b) ** 2 / (4.0 * b), (x + b) / (2.0 * b), 1.0 / (2.0 * b)


def smooth_floor(x: float, b: float) -> tuple[float, float, float]:
    """h(x), h′(x), h″(x) of the C² floor (m, −, 1/m): h′ the smoothstep 3u² − 2u³ of u = (x + b)/(2b), so
    h = 2b (u³ − u⁴/2) on (−b, b) (x above, 0 below: h(b) = b as ∫₀¹ h′ du = 1/2), h″ = 3u(1 − u)/b zero at both
    edges (continuous, peak 0.75/b against the C¹ floor's constant 0.5/b) and h‴ = 3(1 − 2u)/(2b²) bounded."""
    if x >= b:
        return x, 1.0, 0.0
    if x <= -b:
        return 0.0, 0.0, 0.0
    u = (x + b) / (2.0 * b)
    return 2.0 * b * u ** 3 * (1.0 - 0.5 * u), u * u * (3.0 - 2.0 * u), 3.0 * u * (1.0 - u) / b


@dataclass
class FeetApart:
    """The floor's settings (m) and counts.  floor: f, the least sole-point distance across the stance foot; band: b;
    smooth: h the C² smooth_floor, not the C¹ soft_floor; feet: the foot bodies' ids (L, R) in the controller's model
    (their yaw)."""

    floor: float
    band: float = 0.004
    smooth: bool = False  # the C² floor (smooth_floor) instead of the C¹ one (soft_floor)
    wide: float | None = None  # m: the band of a step that starts off the line (|e_y| > engage) or pushed, or None
    engage: float = 0.02  # m: |y_h − σ| at a step's first update beyond which its band is ``wide``
    hold: int = 15  # steps: and this many steps after the observer last felt a sideways force (|F_y| > |F_x|)
    feet: tuple[int, int] = (-1, -1)
    updates: int = 0  # control updates at which the floor changed the row
    steps: int = 0  # steps in which it did
    closest: float = float("inf")  # m: the smallest distance across of the pattern's reference where it acted
    _step: tuple | None = None  # the stance sole point of the last step counted
    _stance: int = -1  # the stance of the last update (a new step: its band chosen)
    b: float = 0.0  # m: this step's band (``band``, or ``wide``)
    wide_steps: int = 0  # steps whose band was ``wide``
    _since: int = 1 << 30  # steps begun since the observer last felt a sideways force

    def _frame(self, wk, data) -> tuple[int, float, float, float]:
        """(stance, s, sin ψ, cos ψ) at the outputs in wk; ψ the stance foot's yaw (data.xmat)."""
        st = int(wk.step[0].stance)
        R = data.xmat[self.feet[st]]
        c, sn = float(R[0]), float(R[3])
        norm = (c * c + sn * sn) ** 0.5
        return st, (-1.0 if st == 0 else 1.0), sn / norm, c / norm

    def _band(self, wk) -> float:
        """This step's band b (m), chosen at its first update: ``wide`` where the step starts off the line (|e_y| >
        ``engage``) or within ``hold`` steps of a sideways force felt by the observer, else ``band`` (so with no
        push, or one along the line that leaves |e_y| ≤ ``engage``, the floor is the one without ``wide``)."""
        if self.wide is None:
            return self.band
        st = int(wk.step[0].stance)
        new = st != self._stance
        self._since += new
        if push_side(wk.disturbance) != 0.0:
            self._since = 0
        if new:
            self._stance = st
            away = abs(float(wk.y[CONTOUR])) > self.engage or self._since <= self.hold
            self.b = self.wide if away else self.band
            self.wide_steps += self.b != self.band
        return self.b

    def margin(self, wk, data) -> float:
        """x (m): how far the swing rows' reference (the outputs in wk) is beyond the floor, across the stance foot."""
        st, s, sn, c = self._frame(wk, data)
        p, q = wk.kinematics.position[SOLE[1 - st]], wk.kinematics.position[SOLE[st]]
        rx, ry = float(p[0] - wk.y[ROW_X]), float(p[1] - wk.y[ROW])
        return s * (-sn * (rx - q[0]) + c * (ry - q[1])) - self.floor

    def engaged(self, wk, data) -> bool:
        """Whether the floor changes the row at the outputs in wk (the reference within f + b of the stance foot)."""
        return self.margin(wk, data) < self._band(wk)

    def rows(self, wk, data) -> bool:
        """The lateral swing row of the outputs in wk (value, Jacobian row, drift, rate) with the floor; whether it
        changed it."""
        x, b = self.margin(wk, data), self._band(wk)
        if x >= b:
            return False
        st, s, sn, c = self._frame(wk, data)
        so, kin = SOLE[1 - st], wk.kinematics
        h, dh, ddh = (smooth_floor if self.smooth else soft_floor)(x, b)
        A, y, ydot, drift = wk.A, wk.y, wk.ydot, wk.drift
        tan = sn / c
        jx, jy = kin.jacobian[so, 0], kin.jacobian[so, 1]
        rdx, rdy = float(kin.velocity[so, 0] - ydot[ROW_X]), float(kin.velocity[so, 1] - ydot[ROW])
        xdot = s * (-sn * rdx + c * rdy)
        r_y = float(kin.position[so, 1] - y[ROW])
        # r_y' and its Jacobian row, rate and drift: J_r' = h′ J_r,y + (1 − h′) tan ψ J_r,x (J_r = J_sw − J_y)
        Jr = dh * (jy - A[6 + ROW]) + (1.0 - dh) * tan * (jx - A[6 + ROW_X])
        dr = (dh * (kin.drift[so, 1] - drift[ROW]) + (1.0 - dh) * tan * (kin.drift[so, 0] - drift[ROW_X])
              + s / c * ddh * xdot * xdot)
        y[ROW] = kin.position[so, 1] - (r_y + s / c * (h - x))
        A[6 + ROW] = jy - Jr
        drift[ROW] = kin.drift[so, 1] - dr
        ydot[ROW] = kin.velocity[so, 1] - (dh * rdy + (1.0 - dh) * tan * rdx)
        self.updates += 1
        here = (round(float(kin.position[SOLE[st], 0]), 3), round(float(kin.position[SOLE[st], 1]), 3))
        if self._step is None or abs(here[0] - self._step[0]) + abs(here[1] - self._step[1]) > 0.02:
            self._step, self.steps = here, self.steps + 1
        self.closest = min(self.closest, x + self.floor)
        return True

    def summary(self) -> dict:
        """summary.json's keys: how often the floor acted and how close the pattern's reference came (m)."""
        return {"feet_apart_updates": self.updates, "feet_apart_steps": self.steps,
                "feet_apart_closest": None if self.updates == 0 else float(self.closest),
                **({} if self.wide is None else {"feet_apart_wide_steps": self.wide_steps})}
