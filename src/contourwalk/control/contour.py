"""The desired contour Γ_d on the walking surface, as compiled geometry (Sec. III, before eq. 5).

The paper sets the contour up in curvilinear coordinates: r_c along the contour's normal is the
contouring error, r_m along it the position, and takes the X_w axis, r_c = y_h, r_m = x_h (eq. 6).
Here Γ_d is a chain of segments, each a straight line or a circular arc, joined with a common
tangent (G¹): ``{type: line}`` (the X_w axis, the paper's), ``circle``, ``arc`` followed by a line,
``waypoints`` (straight segments joined by fillet arcs).  Every contour starts at the origin along
+X_w, where the robot starts.

:func:`locate` finds the closest point of a point (x, y) (m) on the contour and returns, in one
row (the ``LOCATE`` layout), the arc length s = r_m (m), the signed distance r_c (m, positive to the
left of the tangent, as y_h), the tangent heading psi (rad) and the curvature kappa (1/m) there, the
gradients of s and r_c in (x, y) and their Hessians, so that any output built on them has its
Jacobian and drift J̇q̇ by the chain rule (:func:`chain`): for f(p(q)), J_f = ∇f J_p and
f̈ = J_f q̈ + ∇f J̇_p q̇ + ṗᵀ H_f ṗ.  On a segment psi = psi_0 + kappa (s - s_0), so ∇psi = kappa ∇s.

On a line (Frenet): ∇s = t, ∇r_c = n.  On an arc of centre c, radius R = 1/|kappa|, d = |p - c|,
phi = atan2(p - c): s = s_0 + (phi - phi_0)/kappa, r_c = 1/kappa - sign(kappa) d, so
∇s = t / (1 - kappa r_c), ∇r_c = n.
"""

from __future__ import annotations

from math import atan2, cos, inf, pi, sin, sqrt
from typing import NamedTuple

import numpy as np
from numba import njit

LINE, ARC = 0, 1
# a segment's row: type, start point (m), start heading (rad), curvature (1/m), arc length at the
# start (m), length (m; inf: it goes on for ever; the first segment also extends backwards)
TYPE, X0, Y0, PSI0, KAPPA, S0, LENGTH = range(7)
# locate()'s result row
S, RC, PSI, CURV, S_X, S_Y, RC_X, RC_Y, S_XX, S_XY, S_YY, RC_XX, RC_XY, RC_YY, SEGMENT = range(15)
LOCATE = 15


class Contour(NamedTuple):
    """The contour as compiled data: ``segments`` (n, 7) rows (TYPE .. LENGTH); ``straight``: the
    X_w axis alone (the paper's eq. 5), where r_c = y_h and r_m = x_h exactly."""

    segments: np.ndarray
    straight: bool

    @property
    def max_curvature(self) -> float:
        """The largest |kappa| along the contour (1/m)."""
        return float(np.max(np.abs(self.segments[:, KAPPA])))


def _segment(kind, x0, y0, psi0, kappa, s0, length):
    return [float(kind), x0, y0, psi0, kappa, s0, length]


def _end(row):
    """The end point and heading of a finite segment row."""
    kind, x0, y0, psi0, kappa, _, length = row
    if kind == LINE:
        return x0 + length * cos(psi0), y0 + length * sin(psi0), psi0
    psi1 = psi0 + kappa * length
    # centre c = p0 + n0 / kappa; the end is c - n1 / kappa
    return (x0 - sin(psi0) / kappa + sin(psi1) / kappa, y0 + cos(psi0) / kappa - cos(psi1) / kappa, psi1)


def line() -> Contour:
    """The X_w axis (eq. 5)."""
    return Contour(np.array([_segment(LINE, 0.0, 0.0, 0.0, 0.0, 0.0, inf)]), True)


def circle(radius: float, turn: str = "left") -> Contour:
    """A circle from the origin tangent to +X_w, centre (0, +R) (left) or (0, -R) (right); r_m keeps
    growing lap after lap."""
    kappa = (1.0 if turn == "left" else -1.0) / radius
    return Contour(np.array([_segment(ARC, 0.0, 0.0, 0.0, kappa, 0.0, inf)]), False)


def arc(radius: float, angle: float, turn: str = "left") -> Contour:
    """An arc from the origin tangent to +X_w through ``angle`` (rad), then the straight line on."""
    kappa = (1.0 if turn == "left" else -1.0) / radius
    first = _segment(ARC, 0.0, 0.0, 0.0, kappa, 0.0, radius * angle)
    x1, y1, psi1 = _end(first)
    return Contour(np.array([first, _segment(LINE, x1, y1, psi1, 0.0, radius * angle, inf)]), False)


def waypoints(points, fillet: float) -> Contour:
    """Straight segments through ``points`` (m; the first [0, 0], the second on +X_w) joined at each
    inner point by an arc of radius ``fillet`` (m) tangent to both; the last segment goes on.

    Raises ValueError (the message names the problem) when two fillets overlap or a point repeats."""
    p = np.asarray(points, dtype=float)
    heading = [atan2(p[i + 1, 1] - p[i, 1], p[i + 1, 0] - p[i, 0]) for i in range(len(p) - 1)]
    lengths = [float(np.hypot(*(p[i + 1] - p[i]))) for i in range(len(p) - 1)]
    if min(lengths) <= 0.0:
        raise ValueError("two consecutive points are equal")
    turns = [(heading[i + 1] - heading[i] + pi) % (2 * pi) - pi for i in range(len(heading) - 1)]
    if any(abs(b) >= pi - 1e-9 for b in turns):
        raise ValueError("the path turns back on itself")
    tangent = [fillet * np.tan(abs(b) / 2) for b in turns]  # the fillet's tangent length at each inner point
    rows, s = [], 0.0
    x, y = p[0]
    for i, L in enumerate(lengths):
        before = tangent[i - 1] if i > 0 else 0.0
        after = tangent[i] if i < len(turns) else 0.0
        straight = L - before - after
        if straight < -1e-12:
            raise ValueError(f"the fillets at points {i} and {i + 1} overlap (segment {L:.3g} m, "
                             f"tangent lengths {before:.3g} + {after:.3g} m)")
        last = i == len(lengths) - 1
        rows.append(_segment(LINE, float(x), float(y), heading[i], 0.0, s, inf if last else max(straight, 0.0)))
        if last:
            break
        s += max(straight, 0.0)
        x, y, _ = _end(rows[-1])
        b = turns[i]
        if b != 0.0:
            rows.append(_segment(ARC, float(x), float(y), heading[i], (1.0 if b > 0 else -1.0) / fillet, s,
                                 fillet * abs(b)))
            s += fillet * abs(b)
            x, y, _ = _end(rows[-1])
    return Contour(np.array(rows), False)


def from_spec(spec: dict) -> Contour:
    """The contour of a scenario's ``contour`` mapping (validated by the schema)."""
    kind = spec.get("type", "line")
    if kind == "line":
        return line()
    if kind == "circle":
        return circle(spec["radius"], spec.get("turn", "left"))
    if kind == "arc":
        return arc(spec["radius"], spec["angle"], spec.get("turn", "left"))
    if kind == "waypoints":
        return waypoints(spec["points"], spec["fillet"])
    raise ValueError(f"unknown contour type {kind!r}")


def pose(contour: Contour, s) -> tuple[np.ndarray, np.ndarray]:
    """The contour's points (n, 2) (m) and tangent headings (n,) (rad) at arc lengths ``s`` (m); before
    the first segment its backward extension."""
    s = np.atleast_1d(np.asarray(s, dtype=float))
    xy, psi = np.zeros((len(s), 2)), np.zeros(len(s))
    seg = contour.segments
    k = np.clip(np.searchsorted(seg[:, S0], s, side="right") - 1, 0, len(seg) - 1)
    for i, (si, ki) in enumerate(zip(s, k, strict=True)):
        kind, x0, y0, psi0, kappa, s0, _ = seg[ki]
        u = si - s0
        if kind == LINE:
            xy[i], psi[i] = (x0 + u * cos(psi0), y0 + u * sin(psi0)), psi0
        else:
            p = psi0 + kappa * u
            xy[i], psi[i] = (x0 + (sin(p) - sin(psi0)) / kappa, y0 - (cos(p) - cos(psi0)) / kappa), p
    return xy, psi


def curvature_at(contour: Contour, s: float) -> float:
    """The contour's curvature (1/m, > 0 turning left) at arc length s (m)."""
    seg = contour.segments
    k = int(np.clip(np.searchsorted(seg[:, S0], s, side="right") - 1, 0, len(seg) - 1))
    return float(seg[k, KAPPA])


def points(contour: Contour, s_from: float, s_to: float, step: float = 0.01) -> np.ndarray:
    """Points (n, 2) of the contour from arc length s_from to s_to (m), every ``step`` m (figures, the video)."""
    return pose(contour, np.arange(s_from, s_to + step / 2, step))[0]


# ---------------------------------------------------------------------- compiled geometry
@njit(cache=True)
def _wrap(a):
    """a in (-pi, pi]."""
    return a - 2.0 * pi * np.floor((a + pi) / (2.0 * pi))


@njit(cache=True)
def _local(row, x, y, hint, lo, hi):
    """Segment ``row``'s closest point to (x, y): (arc length s, squared distance), s clamped to
    [s_0 + lo, s_0 + hi]; on an arc the angle is unwrapped about the arc length ``hint``."""
    x0, y0, psi0, kappa, s0 = row[X0], row[Y0], row[PSI0], row[KAPPA], row[S0]
    c0, s0_ = cos(psi0), sin(psi0)
    if row[TYPE] == LINE:
        u = (x - x0) * c0 + (y - y0) * s0_
        u = min(max(u, lo), hi)
        px, py = x0 + u * c0, y0 + u * s0_
        return s0 + u, (x - px) ** 2 + (y - py) ** 2
    cx, cy = x0 - s0_ / kappa, y0 + c0 / kappa
    phi0 = atan2(y0 - cy, x0 - cx)
    u_hint = min(max(hint - s0, lo), hi)
    d_hint = kappa * u_hint  # phi - phi0 at the hint
    dphi = d_hint + _wrap(atan2(y - cy, x - cx) - phi0 - d_hint)
    u = min(max(dphi / kappa, lo), hi)
    phi = phi0 + kappa * u
    R = 1.0 / abs(kappa)
    px, py = cx + R * cos(phi), cy + R * sin(phi)
    return s0 + u, (x - px) ** 2 + (y - py) ** 2


@njit(cache=True)
def locate(segments, x, y, hint, out):
    """The closest point of (x, y) (m) on the contour into ``out`` (LOCATE,): s, r_c, psi, kappa,
    ∇s, ∇r_c, the Hessians of s and r_c (xx, xy, yy), the segment's index.  ``hint`` (m): the arc
    length found last time (a circle's laps are told apart by it; 0 at the start)."""
    n = segments.shape[0]
    best, best_d, best_s = 0, inf, 0.0
    for k in range(n):
        lo = -inf if k == 0 else 0.0
        hi = inf if k == n - 1 else segments[k, LENGTH]
        s, d2 = _local(segments[k], x, y, hint, lo, hi)
        if d2 < best_d - 1e-15 or (abs(d2 - best_d) <= 1e-15 and abs(s - hint) < abs(best_s - hint)):
            best, best_d, best_s = k, d2, s
    row = segments[best]
    x0, y0, psi0, kappa, s0 = row[X0], row[Y0], row[PSI0], row[KAPPA], row[S0]
    c0, s0_ = cos(psi0), sin(psi0)
    for i in range(LOCATE):
        out[i] = 0.0
    out[SEGMENT] = best
    if row[TYPE] == LINE:
        # s = s_0 + (p - p_0)·t, r_c = (p - p_0)·n: on the X_w axis exactly x and y (eq. 6)
        out[S] = s0 + (x - x0) * c0 + (y - y0) * s0_
        out[RC] = (x - x0) * -s0_ + (y - y0) * c0
        out[PSI] = psi0
        out[S_X], out[S_Y], out[RC_X], out[RC_Y] = c0, s0_, -s0_, c0
        return
    cx, cy = x0 - s0_ / kappa, y0 + c0 / kappa
    dx, dy = x - cx, y - cy
    d2 = dx * dx + dy * dy
    d = sqrt(d2)
    sg = 1.0 if kappa > 0 else -1.0
    out[S] = best_s
    out[RC] = 1.0 / kappa - sg * d
    out[PSI] = psi0 + kappa * (best_s - s0)
    out[CURV] = kappa
    # s = s_0 + (phi - phi_0)/kappa with phi = atan2(dy, dx): ∇phi = (-dy, dx)/d²
    out[S_X], out[S_Y] = -dy / d2 / kappa, dx / d2 / kappa
    out[S_XX], out[S_XY], out[S_YY] = (2 * dx * dy / d2**2 / kappa, (dy * dy - dx * dx) / d2**2 / kappa,
                                       -2 * dx * dy / d2**2 / kappa)
    # r_c = 1/kappa - sign(kappa) d: ∇d = (dx, dy)/d, ∇²d = (I - u uᵀ)/d
    out[RC_X], out[RC_Y] = -sg * dx / d, -sg * dy / d
    out[RC_XX], out[RC_XY], out[RC_YY] = -sg * dy * dy / (d2 * d), sg * dx * dy / (d2 * d), -sg * dx * dx / (d2 * d)


@njit(cache=True)
def chain(gx, gy, hxx, hxy, hyy, Jx, Jy, vx, vy, ddx, ddy, J):
    """f(p(q)) by the chain rule from ∇f = (gx, gy) and ∇²f at p = (x, y): the Jacobian row into J
    (from J_p's rows Jx, Jy); returns the drift ∇f·J̇_p q̇ + ṗᵀ ∇²f ṗ (ṗ = (vx, vy), J̇_p q̇ = (ddx, ddy))."""
    for j in range(J.shape[0]):
        J[j] = gx * Jx[j] + gy * Jy[j]
    return gx * ddx + gy * ddy + hxx * vx * vx + 2.0 * hxy * vx * vy + hyy * vy * vy
