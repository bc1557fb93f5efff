"""The stance sole's CoP bound on the edge a sideways push drives it to, loosened after the push
(``controller.edge``, docs/ground.md "The CoP bound on the pushed edge").

The contact QP (contourwalk.control.contact_qp, eq. 12's wrench bounded) keeps the centre of pressure
``cop_margin`` (1 cm) inside every edge of the stance sole.  After a sideways push the capture point
ξ_y = y_h + ẏ_h/ω lies beyond the stance sole's edge on the push's side (a push to the left: the +y edge,
the left stance sole's outer edge, or the right stance sole's inner one) and the QP holds the CoP at
that bound for the whole stance: the hip's sideways acceleration (linear inverted pendulum)

    ÿ_h = ω² (y_h − y_cop),      ω² = g / z_h

is then 1 cm x ω² = 0.14 m/s² smaller than the sole could give.  :class:`EdgeBound` moves that one
bound, the edge on the push's side, to ``margin`` (m) inside the edge, from the first control update at
which the disturbance observer feels a force whose sideways part is larger than its part along the line
(|F_y| > |F_x|, the estimate beyond its deadband; contourwalk.control.disturbance) until ``hold`` (s)
after the last such update, whichever foot stands.  The other three bounds keep ``cop_margin``.  With no
push the observer's estimate is exactly zero and the bounds are the QP's own, bit for bit.

The sole's axes: the CoP bounds are in the stance foot's axes (contourwalk.model.foot.cop_rows, rows
y <= y_max and y >= y_min); on the straight line the foot's y is the world's to the feet's yaw, so the
push's world F_y picks the edge.
"""

from __future__ import annotations

import numpy as np

from contourwalk.control.soles import push_side
from contourwalk.model import foot

# the rows of the lateral CoP bounds in foot.wrench_rows' G (after F_z, the 8-face pyramid, |T_z|, x <= x_max,
# x >= x_min): y <= y_max (the +y edge) and y >= y_min (the -y edge)
COP_Y_MAX, COP_Y_MIN = 13, 14


class EdgeBound:
    """The contact QP's CoP bound on the pushed edge at ``margin`` (m) from a sideways push felt until ``hold`` (s)
    after it.  ``wc``: the contourwalk.control.contact_qp.WrenchConstraint whose rows it sets (in place, per call
    of :meth:`update`); ``disturbance``: the observer's estimate as the controller uses it (Work.disturbance,
    nv: N on the base's translation, world axes)."""

    def __init__(self, wc, disturbance: np.ndarray, margin: float = 0.0, hold: float = 2.0, roll: float | None = None):
        p = wc.biped.params
        if not 0.0 <= margin < min(foot.half_size(p)):
            raise ValueError(f"expected 0 <= margin < the sole's half width, got {margin}")
        self.wc, self.disturbance, self.margin, self.hold = wc, disturbance, float(margin), float(hold)
        self.roll = None if roll is None else float(roll)
        self.base = {s: wc._G[s][0][[COP_Y_MAX, COP_Y_MIN]].copy() for s in ("L", "R")}  # the QP's own rows
        # the bounds at `margin`: the same rows with the CoP `margin` inside the ±y edges
        self.loose = {s: foot.cop_rows(p, s, self.margin)[2:4] for s in ("L", "R")}
        self._params, self._feet = p, wc.biped.foot
        self.margin_now = wc.cop_margin  # m: the pushed edge's bound at the last update
        self.side = 0.0  # +1: the +y edge loosened, -1: the -y edge, 0: none
        self.until = -np.inf  # s: it holds until then
        self.active_time = 0.0  # s: how long it held (the control updates' spacing, summed)
        self._t = None
        self.rows_set = None  # the stance whose row is loosened now, or None

    def felt(self) -> float:
        """+1 / -1: the observer feels a force mostly across the line (|F_y| > |F_x|) to +y / -y; 0: none such."""
        return push_side(self.disturbance)

    def update(self, t: float, stance: str, data=None) -> bool:
        """The bounds for the control update at time ``t`` (s) with ``stance`` standing: the pushed edge's at
        ``margin`` while the gate holds, else the QP's own.  True while loosened.  With ``roll`` (rad) and
        ``data`` (MjData): the bound goes back towards cop_margin as the stance foot rolls onto that edge,
        linearly, cop_margin at a roll of ``roll``."""
        side = self.felt()
        if side != 0.0 and (t >= self.until or side == self.side):  # a new sideways push, or the same one going on
            self.side, self.until = side, t + self.hold
        active = t < self.until and self.side != 0.0
        if self._t is not None and self.rows_set is not None:
            self.active_time += t - self._t
        self._t = t
        if active or self.rows_set is not None:
            for s in ("L", "R"):  # the QP's own rows, then the loosened one
                self.wc._G[s][0][[COP_Y_MAX, COP_Y_MIN]] = self.base[s]
            self.rows_set = None
        if active:
            k = 0 if self.side > 0.0 else 1
            row, m = self.loose[stance][k], self.margin
            if self.roll is not None and data is not None:  # back towards cop_margin as the foot rolls onto it
                R = data.xmat[self._feet[stance]]  # (row-major: R[7] = the foot's y axis' world z = sin of its roll)
                toward = -self.side * float(np.arctan2(R[7], R[8]))  # rad: rolled onto the pushed edge (> 0)
                m += min(1.0, max(0.0, toward / self.roll)) * (self.wc.cop_margin - self.margin)
                row = foot.cop_rows(self._params, stance, m)[2 + k]
            self.wc._G[stance][0][COP_Y_MAX + k] = row
            self.margin_now, self.rows_set = m, stance
        return active
