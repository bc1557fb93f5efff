"""The sole: a rectangle in the foot's frame, a ground wrench's centre of pressure on it, its margin
to the edges, and the same as linear rows in the wrench (for constraints).

Coordinates are the foot body's axes with the origin at the sole site (the point on the sole plane
under the ankle, ``sole_L``/``sole_R``).  The rectangle's centre is at (foot_forward, ∓foot_inset)
(the inset points towards the midline: −y for the left foot, +y for the right), its half sizes are
(foot_length/2, foot_width/2).  ``side`` is "L"/"R", or an array of 0 (L) / 1 (R) for row-wise calls.
"""

from __future__ import annotations

import numpy as np

from contourwalk.model.biped import ModelParams


def _lateral_sign(side) -> float | np.ndarray:
    """+1 for the left foot, −1 for the right ("L"/"R", or 0/1 row-wise)."""
    if isinstance(side, str):
        return 1.0 if side == "L" else -1.0
    return np.where(np.asarray(side) == 0, 1.0, -1.0)


def sole_center(params: ModelParams, side) -> np.ndarray:
    """Centre (x, y) of the sole rectangle relative to the sole site, m: (2,) or (n, 2) row-wise."""
    y = -_lateral_sign(side) * params.foot_inset
    return np.stack(np.broadcast_arrays(np.float64(params.foot_forward), y), axis=-1)


def half_size(params: ModelParams) -> np.ndarray:
    """Half length and half width of the sole (2,), m."""
    return np.array([params.foot_length / 2, params.foot_width / 2])


def sole_corners(params: ModelParams, side: str) -> np.ndarray:
    """The four sole corners of foot ``side`` in its body frame (origin at the ankle) (4, 3), m."""
    (cx, cy), (hx, hy) = sole_center(params, side), half_size(params)
    z = -params.foot_thickness
    return np.array([[cx + sx * hx, cy + sy * hy, z] for sx in (-1, 1) for sy in (-1, 1)])


def cop_from_wrench(F_local: np.ndarray, T_local: np.ndarray) -> np.ndarray:
    """Centre of pressure (x, y), m, of a ground wrench on the sole plane, both in the foot's axes:
    force F (N) and moment T (N·m) about the sole site, (3,) or (n, 3).  (−T_y/F_z, T_x/F_z);
    inf or NaN where F_z = 0."""
    F, T = np.asarray(F_local), np.asarray(T_local)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.stack([-T[..., 1] / F[..., 2], T[..., 0] / F[..., 2]], axis=-1)


def cop_margin(params: ModelParams, side, cop_xy: np.ndarray) -> float | np.ndarray:
    """Signed distance (m) of a centre of pressure (x, y) relative to the sole site to the sole
    rectangle's boundary: positive inside, negative outside.  ``cop_xy`` (2,) gives a float,
    (n, 2) an (n,) array (``side`` then "L"/"R" or one 0/1 per row)."""
    cop = np.asarray(cop_xy, dtype=float)
    with np.errstate(invalid="ignore"):
        d = half_size(params) - np.abs(cop - sole_center(params, side))
        dx, dy = d[..., 0], d[..., 1]
        inside = (dx >= 0) & (dy >= 0)
        margin = np.where(inside, np.minimum(dx, dy), -np.hypot(np.minimum(dx, 0.0), np.minimum(dy, 0.0)))
    return float(margin) if margin.ndim == 0 else margin


def edge_distances(params: ModelParams, side, cop_xy: np.ndarray) -> np.ndarray:
    """Distances (m) of a centre of pressure to the sole's four edges, positive inside:
    (toe, heel, left, right) = (x_max − x, x − x_min, y_max − y, y − y_min); (4,) or (n, 4)."""
    rel = np.asarray(cop_xy, dtype=float) - sole_center(params, side)
    (hx, hy) = half_size(params)
    return np.stack([hx - rel[..., 0], hx + rel[..., 0], hy - rel[..., 1], hy + rel[..., 1]], axis=-1)


def wrench_rows(params: ModelParams, side: str, mu: float, torsion: float, cop_margin: float) -> np.ndarray:
    """G (15, 6) of the bounds G w ≤ h on a foot's ground wrench w = [F_x, F_y, F_z, T_x, T_y, T_z] (the
    foot's axes, about the sole site): row 0 −F_z (≤ −the smallest normal force), rows 1-8 the 8-face
    pyramid inscribed in the cone |F_t| ≤ mu F_z, rows 9-10 |T_z| ≤ torsion F_z (m), rows 11-14 the centre
    of pressure at least cop_margin (m) inside every edge (:func:`cop_rows`); h is 0 but for row 0."""
    m = mu * np.cos(np.pi / 8)  # the inscribed 8-face pyramid
    G = [[0, 0, -1, 0, 0, 0]]
    G += [[np.cos(a), np.sin(a), -m, 0, 0, 0] for a in np.arange(8) * np.pi / 4]
    G += [[0, 0, -torsion, 0, 0, 1], [0, 0, -torsion, 0, 0, -1]]
    return np.vstack([np.array(G, dtype=float), cop_rows(params, side, cop_margin)])


def cop_rows(params: ModelParams, side: str, margin: float = 0.0) -> np.ndarray:
    """A (4, 6): for a wrench w = [F; T] in the foot's axes about the sole site with F_z > 0,
    A w ≤ 0 exactly when its centre of pressure is at least ``margin`` (m) inside every edge;
    −(A w)/F_z are then the edge distances less the margin (the order of :func:`edge_distances`)."""
    (cx, cy), (hx, hy) = sole_center(params, side), half_size(params) - margin
    A = np.zeros((4, 6))
    A[0, [2, 4]] = [-(cx + hx), -1.0]  # x ≤ x_max:  −T_y − x_max F_z ≤ 0
    A[1, [2, 4]] = [cx - hx, 1.0]  # x ≥ x_min:  T_y + x_min F_z ≤ 0
    A[2, [2, 3]] = [-(cy + hy), 1.0]  # y ≤ y_max:  T_x − y_max F_z ≤ 0
    A[3, [2, 3]] = [cy - hy, -1.0]  # y ≥ y_min:  −T_x + y_min F_z ≤ 0
    return A
