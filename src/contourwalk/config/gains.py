"""The PD gains of eq. (13): Kp, Kd as one number or one per output, and A = [[0, I], [-Kp, -Kd]],
which must be Hurwitz."""

from __future__ import annotations

import numpy as np

from contourwalk.config.validation import fail

OUTPUT_COUNT = 11  # the outputs y (eq. 11 + the swing foot's tilt)


def output_dynamics(kp: np.ndarray, kd: np.ndarray) -> np.ndarray:
    """A = [[0, I], [-Kp, -Kd]] of eq. (13): ẋ = A x for x = [y; ẏ] under v = -Kp y - Kd ẏ."""
    n = len(kp)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(kp), -np.diag(kd)]])


def hurwitz_margin(kp: np.ndarray, kd: np.ndarray) -> float:
    """max Re(eig(A)) of eq. (13) (1/s): negative when A is Hurwitz."""
    return float(np.max(np.linalg.eigvals(output_dynamics(kp, kd)).real))


def parse_gains(v, positive: bool):
    """A gain key's value (one number, or 11: one per output) as given, checked: finite, and with
    ``positive`` every entry > 0 (Kp positive definite)."""
    if isinstance(v, list):
        if len(v) != OUTPUT_COUNT or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            fail("expected a number or a list of 11 numbers (one per output)")
        arr = np.array(v, float)
    elif isinstance(v, (int, float)) and not isinstance(v, bool):
        arr = np.full(OUTPUT_COUNT, float(v))
    else:
        fail(f"expected a number or a list of 11 numbers, got {v!r}")
    if not np.all(np.isfinite(arr)):
        fail(f"expected finite gains, got {v!r}")
    if positive and np.any(arr <= 0):
        fail(f"expected positive gains (Kp positive definite), got {v!r}")
    return [float(x) for x in arr] if isinstance(v, list) else float(v)


def gain_vectors(kp, kd) -> tuple[np.ndarray, np.ndarray]:
    """(Kp, Kd) as 11-vectors (a number is the gain of every output)."""
    return (np.broadcast_to(np.asarray(kp, float), (OUTPUT_COUNT,)).copy(),
            np.broadcast_to(np.asarray(kd, float), (OUTPUT_COUNT,)).copy())
