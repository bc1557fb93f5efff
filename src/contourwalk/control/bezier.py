"""Bezier polynomials of eq. (9): phi(theta) = sum_k a_k C(M,k) s^k (1-s)^(M-k), s = (theta-theta0)/(theta*-theta0).

Evaluated as ``a @ basis(s)`` with Bernstein basis vectors, so that phi, dphi/dtheta and
d2phi/dtheta2 are three matrix-vector products with precomputed coefficient matrices.
"""

from __future__ import annotations

from math import comb

import numpy as np


def bernstein(M: int, s: float) -> np.ndarray:
    """The M+1 Bernstein basis polynomials of order M at s."""
    k = np.arange(M + 1)
    binom = np.array([comb(M, int(i)) for i in k], dtype=float)
    return binom * s**k * (1.0 - s) ** (M - k)


class Bezier:
    """A vector Bezier polynomial in theta.

    Parameters
    ----------
    a : (n, M+1) array, the coefficients a_k as columns (eq. 9).
    theta0, theta_end : the phase at the start and the end of a step (theta_0, theta^*), m.
    """

    def __init__(self, a: np.ndarray, theta0: float, theta_end: float):
        self.a = np.atleast_2d(np.asarray(a, dtype=float))
        self.M = self.a.shape[1] - 1
        self.theta0 = float(theta0)
        self.theta_end = float(theta_end)
        self.span = self.theta_end - self.theta0
        M = self.M
        # derivative coefficients in s: d/ds sum a_k B_k^M = M sum (a_{k+1}-a_k) B_k^{M-1}
        self.da = M * np.diff(self.a, axis=1) if M >= 1 else np.zeros((self.a.shape[0], 1))
        self.dda = (M - 1) * np.diff(self.da, axis=1) if M >= 2 else np.zeros((self.a.shape[0], 1))
        self._binom = [np.array([comb(n, i) for i in range(n + 1)], dtype=float) for n in range(M + 1)]

    def s(self, theta: float) -> float:
        return (theta - self.theta0) / self.span

    def _basis(self, n: int, s: float) -> np.ndarray:
        k = np.arange(n + 1)
        return self._binom[n] * s**k * (1.0 - s) ** (n - k)

    def __call__(self, theta: float) -> np.ndarray:
        """phi(theta), shape (n,)."""
        return self.a @ self._basis(self.M, self.s(theta))

    def d(self, theta: float) -> np.ndarray:
        """dphi/dtheta, shape (n,), in units of phi per m."""
        if self.M < 1:
            return np.zeros(self.a.shape[0])
        return (self.da @ self._basis(self.M - 1, self.s(theta))) / self.span

    def dd(self, theta: float) -> np.ndarray:
        """d2phi/dtheta2, shape (n,)."""
        if self.M < 2:
            return np.zeros(self.a.shape[0])
        return (self.dda @ self._basis(self.M - 2, self.s(theta))) / self.span**2

    def all(self, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(phi, dphi/dtheta, d2phi/dtheta2) at theta."""
        return self(theta), self.d(theta), self.dd(theta)

    def extended(self, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(phi, dphi/dtheta, d2phi/dtheta2) with phi continued linearly (C¹) outside
        [theta0, theta*]: the walking pattern a controller tracks when a step runs late or early.

        Inside the step this is :meth:`all`.  Past theta* the polynomial itself would turn back
        (z_sw rises again after its zero at theta*), so a swing foot that has not touched down
        (e.g. under a model mismatch that holds it a millimetre high) would be lifted away from
        the ground; continued along its end tangent it keeps descending and lands.
        """
        if self.theta0 <= theta <= self.theta_end:
            return self.all(theta)
        edge = self.theta_end if theta > self.theta_end else self.theta0
        p, dp = self(edge), self.d(edge)
        return p + dp * (theta - edge), dp, np.zeros_like(dp)

