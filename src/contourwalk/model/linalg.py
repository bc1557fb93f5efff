"""Small dense linear algebra for compiled code, as plain loops.

``numpy.linalg`` inside Numba pulls in LAPACK wrappers that took several seconds to compile; these
loops compile in a fraction of that and run as fast at the sizes of the controller (17 x 17).  The
tests hold them to ``numpy.linalg``.
"""

from __future__ import annotations

from math import sqrt

import numpy as np
from numba import njit


@njit(cache=True)
def copy(dst, src):
    """dst = src for 1-D arrays of one length."""
    for i in range(dst.shape[0]):
        dst[i] = src[i]


@njit(cache=True)
def zero(a):
    """a = 0 for a 2-D array."""
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            a[i, j] = 0.0


@njit(cache=True)
def matvec(J, x, out):
    """out = J x."""
    for i in range(J.shape[0]):
        s = 0.0
        for j in range(J.shape[1]):
            s += J[i, j] * x[j]
        out[i] = s


@njit(cache=True)
def combine(out, ca, a, cb, b):
    """out = ca a + cb b (rows of a Jacobian)."""
    for j in range(out.shape[0]):
        out[j] = ca * a[j] + cb * b[j]


@njit(cache=True)
def solve(A, b, x, LU, piv):
    """x = A⁻¹ b by LU decomposition with partial pivoting (LU, piv: scratch); False if A is singular."""
    n = A.shape[0]
    for i in range(n):
        x[i] = b[i]
        for j in range(n):
            LU[i, j] = A[i, j]
    for k in range(n):
        p = k
        big = abs(LU[k, k])
        for i in range(k + 1, n):
            if abs(LU[i, k]) > big:
                p, big = i, abs(LU[i, k])
        if big == 0.0:
            return False
        piv[k] = p
        if p != k:
            for j in range(n):
                LU[k, j], LU[p, j] = LU[p, j], LU[k, j]
            x[k], x[p] = x[p], x[k]
        inv = 1.0 / LU[k, k]
        for i in range(k + 1, n):
            f = LU[i, k] * inv
            if f != 0.0:
                for j in range(k + 1, n):
                    LU[i, j] -= f * LU[k, j]
                x[i] -= f * x[k]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * x[j]
        x[i] = s / LU[i, i]
    return True


@njit(cache=True)
def condition_number(A, U):
    """The 2-norm condition number σ_max / σ_min of A (as numpy.linalg.cond), from its singular
    values by one-sided Jacobi rotations of the columns of U (scratch, A's shape)."""
    n = A.shape[1]
    for i in range(A.shape[0]):
        copy(U[i], A[i])
    for _ in range(100):
        rotated = False
        for p in range(n - 1):
            for q in range(p + 1, n):
                a, b, g = 0.0, 0.0, 0.0
                for i in range(A.shape[0]):
                    a += U[i, p] * U[i, p]
                    b += U[i, q] * U[i, q]
                    g += U[i, p] * U[i, q]
                if abs(g) <= 1e-15 * sqrt(a * b):
                    continue
                rotated = True
                zeta = (b - a) / (2.0 * g)
                t = (1.0 if zeta >= 0.0 else -1.0) / (abs(zeta) + sqrt(1.0 + zeta * zeta))
                c = 1.0 / sqrt(1.0 + t * t)
                s = c * t
                for i in range(A.shape[0]):
                    up, uq = U[i, p], U[i, q]
                    U[i, p], U[i, q] = c * up - s * uq, s * up + c * uq
        if not rotated:
            break
    smax, smin = 0.0, np.inf
    for j in range(n):
        norm = 0.0
        for i in range(A.shape[0]):
            norm += U[i, j] * U[i, j]
        smax, smin = max(smax, sqrt(norm)), min(smin, sqrt(norm))
    return smax / smin if smin > 0.0 else np.inf


@njit(cache=True)
def svd_columns(A, B, V, sigma, order, warm=False):
    """The singular value decomposition A = U Σ Vᵀ of A (m, n) by one-sided Jacobi rotations of its
    columns (Hestenes): B = A V (m, n) with orthogonal columns, V (n, n) orthogonal, the column norms
    σ into ``sigma`` (n,) and ``order`` (n,) the columns by decreasing σ.  Column j = order[k] gives
    σ_k, v_k = V[:, j] and, where σ_k > 0, u_k = B[:, j] / σ_k; the columns beyond rank(A) span A's
    null space (B's column there is zero to rounding).  ``warm``: start from the V given (the last
    call's, for a matrix that changed little; made orthonormal again first) instead of the identity:
    a sweep or two instead of several.  False if the rotations did not converge."""
    m, n = A.shape
    if warm:
        for j in range(n):  # modified Gram-Schmidt on V's columns
            for k in range(j):
                g = 0.0
                for i in range(n):
                    g += V[i, k] * V[i, j]
                for i in range(n):
                    V[i, j] -= g * V[i, k]
            norm = 0.0
            for i in range(n):
                norm += V[i, j] * V[i, j]
            norm = sqrt(norm)
            for i in range(n):
                V[i, j] /= norm
    else:
        for i in range(n):
            for j in range(n):
                V[i, j] = 1.0 if i == j else 0.0
    for i in range(m):
        for j in range(n):
            s = 0.0
            for k in range(n):
                s += A[i, k] * V[k, j]
            B[i, j] = s
    tiny = 0.0  # columns this small (1e-14 of A's Frobenius norm, squared) are A's null space
    for i in range(m):
        for j in range(n):
            tiny += A[i, j] * A[i, j]
    tiny *= 1e-28
    converged = False
    for _ in range(60):
        rotated = False
        for p in range(n - 1):
            for q in range(p + 1, n):
                a, b, g = 0.0, 0.0, 0.0
                for i in range(m):
                    a += B[i, p] * B[i, p]
                    b += B[i, q] * B[i, q]
                    g += B[i, p] * B[i, q]
                if abs(g) <= 1e-15 * sqrt(a * b) or min(a, b) <= tiny:
                    continue
                rotated = True
                zeta = (b - a) / (2.0 * g)
                t = (1.0 if zeta >= 0.0 else -1.0) / (abs(zeta) + sqrt(1.0 + zeta * zeta))
                c = 1.0 / sqrt(1.0 + t * t)
                s = c * t
                for i in range(m):
                    bp, bq = B[i, p], B[i, q]
                    B[i, p], B[i, q] = c * bp - s * bq, s * bp + c * bq
                for i in range(n):
                    vp, vq = V[i, p], V[i, q]
                    V[i, p], V[i, q] = c * vp - s * vq, s * vp + c * vq
        if not rotated:
            converged = True
            break
    for j in range(n):
        norm = 0.0
        for i in range(m):
            norm += B[i, j] * B[i, j]
        sigma[j] = sqrt(norm)
        order[j] = j
    for k in range(1, n):  # insertion sort by decreasing sigma
        j = k
        while j > 0 and sigma[order[j - 1]] < sigma[order[j]]:
            order[j - 1], order[j] = order[j], order[j - 1]
            j -= 1
    return converged
