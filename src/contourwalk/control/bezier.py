"""Bezier polynomials of eq. (9): phi(theta) = sum_k a_k C(M,k) s^k (1-s)^(M-k), s = (theta-theta0)/(theta*-theta0).

One implementation, compiled: :func:`bernstein_into` (the basis), :func:`polynomial` (phi and its
first two derivatives in theta) and :func:`bezier` (the same continued along the end tangent outside
[theta0, theta*], what the controller tracks).  :class:`Bezier` is a named view of them for Python
callers; the compiled outputs (contourwalk.control.outputs) call them directly.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def bernstein_into(n, s, out):
    """out[k] = C(n, k) s^k (1 - s)^(n - k), k = 0 .. n (n >= 0)."""
    for k in range(n + 1):
        c = 1.0
        for i in range(k):
            c = c * (n - i) / (i + 1)
        out[k] = c * s**k * (1.0 - s) ** (n - k)


@njit(cache=True)
def polynomial(a, theta0, theta_end, theta, val, d1, d2, basis):
    """phi(theta), dphi/dtheta, d2phi/dtheta2 of the rows of a (n, M+1) (eq. 9) into val, d1, d2
    (n,); basis: (3, M+1) scratch."""
    M = a.shape[1] - 1
    span = theta_end - theta0
    s = (theta - theta0) / span
    bernstein_into(M, s, basis[0])
    if M >= 1:
        bernstein_into(M - 1, s, basis[1])
    if M >= 2:
        bernstein_into(M - 2, s, basis[2])
    for r in range(a.shape[0]):
        # d/ds sum a_k B_k^M = M sum (a_{k+1} - a_k) B_k^{M-1}, and once more for the second derivative
        v, dv, ddv = 0.0, 0.0, 0.0
        for k in range(M + 1):
            v += a[r, k] * basis[0, k]
        for k in range(M):
            dv += M * (a[r, k + 1] - a[r, k]) * basis[1, k]
        for k in range(M - 1):
            ddv += M * (M - 1) * (a[r, k + 2] - 2.0 * a[r, k + 1] + a[r, k]) * basis[2, k]
        val[r], d1[r], d2[r] = v, dv / span, ddv / span**2


@njit(cache=True)
def bezier(a, theta0, theta_end, theta, val, d1, d2, basis):
    """:func:`polynomial`, continued linearly (C¹) along the end tangent outside [theta0, theta*]
    (the second derivative 0 there)."""
    edge = min(max(theta, theta0), theta_end)
    polynomial(a, theta0, theta_end, edge, val, d1, d2, basis)
    if edge != theta:
        for r in range(a.shape[0]):
            val[r] += d1[r] * (theta - edge)
            d2[r] = 0.0


def bernstein(M: int, s: float) -> np.ndarray:
    """The M+1 Bernstein basis polynomials of order M at s."""
    out = np.zeros(M + 1)
    bernstein_into(M, float(s), out)
    return out


class Bezier:
    """A vector Bezier polynomial in theta (a view of :func:`polynomial` and :func:`bezier`).

    Parameters
    ----------
    a : (n, M+1) array, the coefficients a_k as columns (eq. 9).
    theta0, theta_end : the phase at the start and the end of a step (theta_0, theta^*), m.
    """

    def __init__(self, a: np.ndarray, theta0: float, theta_end: float):
        self.a = np.ascontiguousarray(np.atleast_2d(np.asarray(a, dtype=float)))
        self.M = self.a.shape[1] - 1
        self.theta0 = float(theta0)
        self.theta_end = float(theta_end)
        self.span = self.theta_end - self.theta0
        self._basis = np.zeros((3, self.M + 1))

    def s(self, theta: float) -> float:
        return (theta - self.theta0) / self.span

    def _evaluate(self, function, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = self.a.shape[0]
        val, d1, d2 = np.zeros(n), np.zeros(n), np.zeros(n)
        function(self.a, self.theta0, self.theta_end, float(theta), val, d1, d2, self._basis)
        return val, d1, d2

    def __call__(self, theta: float) -> np.ndarray:
        """phi(theta), shape (n,)."""
        return self._evaluate(polynomial, theta)[0]

    def d(self, theta: float) -> np.ndarray:
        """dphi/dtheta, shape (n,), in units of phi per m."""
        return self._evaluate(polynomial, theta)[1]

    def dd(self, theta: float) -> np.ndarray:
        """d2phi/dtheta2, shape (n,)."""
        return self._evaluate(polynomial, theta)[2]

    def all(self, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(phi, dphi/dtheta, d2phi/dtheta2) at theta."""
        return self._evaluate(polynomial, theta)

    def extended(self, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(phi, dphi/dtheta, d2phi/dtheta2) with phi continued linearly (C¹) outside
        [theta0, theta*]: the walking pattern a controller tracks when a step runs late or early.

        Inside the step this is :meth:`all`.  Past theta* the polynomial itself would turn back
        (z_sw rises again after its zero at theta*), so a swing foot that has not touched down
        (e.g. under a model mismatch that holds it a millimetre high) would be lifted away from
        the ground; continued along its end tangent it keeps descending and lands.
        """
        return self._evaluate(bezier, theta)
