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
def tridiagonal(S, d, e, w):
    """Householder reduction of the symmetric S (n x n; only its lower triangle is read, S is
    destroyed) to a tridiagonal matrix with the same eigenvalues: its diagonal into d (n,), its
    off-diagonal into e[:n-1] (w: scratch (n,))."""
    n = S.shape[0]
    for k in range(n - 2):
        norm = 0.0
        for i in range(k + 1, n):
            norm += S[i, k] * S[i, k]
        d[k] = S[k, k]
        if norm == 0.0:
            e[k] = 0.0
            continue
        norm = sqrt(norm)
        alpha = -norm if S[k + 1, k] >= 0.0 else norm
        e[k] = alpha
        S[k + 1, k] -= alpha  # the reflector's v = x - alpha e_1, in S[k+1:, k]
        vv = 0.0
        for i in range(k + 1, n):
            vv += S[i, k] * S[i, k]
        beta = 2.0 / vv
        for i in range(k + 1, n):  # w = beta S v (the lower triangle, column by column)
            w[i] = 0.0
        for j in range(k + 1, n):
            vj = S[j, k]
            s = S[j, j] * vj
            for i in range(j + 1, n):
                w[i] += S[i, j] * vj
                s += S[i, j] * S[i, k]
            w[j] += s
        K = 0.0
        for i in range(k + 1, n):
            w[i] *= beta
            K += S[i, k] * w[i]
        K *= 0.5 * beta
        for i in range(k + 1, n):  # q = w - K v
            w[i] -= K * S[i, k]
        for j in range(k + 1, n):  # S <- S - v qᵀ - q vᵀ (= H S H)
            vj, qj = S[j, k], w[j]
            for i in range(j, n):
                S[i, j] -= S[i, k] * qj + w[i] * vj
    d[n - 2], d[n - 1] = S[n - 2, n - 2], S[n - 1, n - 1]
    e[n - 2] = S[n - 1, n - 2]


@njit(cache=True)
def extreme_eigenvalues(d, e):
    """(λ_min, λ_max) of the symmetric tridiagonal matrix with diagonal d (n,) and off-diagonal
    e[:n-1] (e is overwritten), to an absolute error of a few eps·max|λ|: bisection on Sturm counts
    (the number of negative pivots of T - x I is the number of eigenvalues below x), both at once,
    from Gershgorin's bounds and the diagonal (a Rayleigh quotient of each unit vector)."""
    n = d.shape[0]
    low, high, dmin, dmax = np.inf, -np.inf, np.inf, -np.inf
    for i in range(n):
        r = (abs(e[i - 1]) if i > 0 else 0.0) + (abs(e[i]) if i < n - 1 else 0.0)
        low, high = min(low, d[i] - r), max(high, d[i] + r)
        dmin, dmax = min(dmin, d[i]), max(dmax, d[i])
    for i in range(n - 1):
        e[i] = e[i] * e[i]
    a0, b0, a1, b1 = low, dmin, dmax, high  # λ_min in [a0, b0], λ_max in [a1, b1]
    tol = 2.3e-16 * max(abs(low), abs(high))
    while b0 - a0 > tol or b1 - a1 > tol:
        m0, m1 = 0.5 * (a0 + b0), 0.5 * (a1 + b1)
        q0, q1 = d[0] - m0, d[0] - m1
        some, every = q0 < 0.0, q1 < 0.0  # some pivot negative at m0: λ_min < m0; all at m1: λ_max < m1
        for i in range(1, n):
            if q0 == 0.0:
                q0 = -1e-300
            if q1 == 0.0:
                q1 = -1e-300
            q0 = d[i] - m0 - e[i - 1] / q0
            q1 = d[i] - m1 - e[i - 1] / q1
            some |= q0 < 0.0
            every &= q1 < 0.0
        if some:
            b0 = m0
        else:
            a0 = m0
        if every:
            b1 = m1
        else:
            a1 = m1
    return 0.5 * (a0 + b0), 0.5 * (a1 + b1)


CONDITION_SQUARED_UP_TO = 1e3  # condition_number: AᵀA's route below this, the Jacobi SVD beyond


@njit(cache=True)
def condition_number(A, S, v):
    """The 2-norm condition number σ_max / σ_min of A (m x n, m >= n; as numpy.linalg.cond) to a
    relative error of about 2e-10 or better: from the extreme eigenvalues of AᵀA (:func:`tridiagonal`,
    :func:`extreme_eigenvalues`), whose relative error is about eps·cond² (forming AᵀA costs accuracy
    at the small end: 1.5e-10 at cond 1e3), and beyond 1e3 (near a singular A) from the singular
    values themselves (:func:`jacobi_condition_number`, eps·cond); inf where A is singular.  S:
    scratch (n, n), v: scratch (3, n)."""
    n = A.shape[1]
    for i in range(n):  # the lower triangle of AᵀA
        for j in range(i + 1):
            s = 0.0
            for k in range(A.shape[0]):
                s += A[k, i] * A[k, j]
            S[i, j] = s
    tridiagonal(S, v[0], v[1], v[2])
    smallest, largest = extreme_eigenvalues(v[0], v[1])
    if smallest > 0.0 and largest < (CONDITION_SQUARED_UP_TO * CONDITION_SQUARED_UP_TO) * smallest:
        return sqrt(largest / smallest)
    return jacobi_condition_number(A, S)


@njit(cache=True, inline="always")
def _jacobi_rotation(X, p, q, tiny):
    """The one-sided Jacobi rotation (c, s) that makes columns p and q of X orthogonal; s = 0 where they
    already are (to 1e-15 relative) or where either's squared norm is at most ``tiny``."""
    a, b, g = 0.0, 0.0, 0.0
    for i in range(X.shape[0]):
        a += X[i, p] * X[i, p]
        b += X[i, q] * X[i, q]
        g += X[i, p] * X[i, q]
    if abs(g) <= 1e-15 * sqrt(a * b) or min(a, b) <= tiny:
        return 1.0, 0.0
    zeta = (b - a) / (2.0 * g)
    t = (1.0 if zeta >= 0.0 else -1.0) / (abs(zeta) + sqrt(1.0 + zeta * zeta))
    c = 1.0 / sqrt(1.0 + t * t)
    return c, c * t


@njit(cache=True, inline="always")
def _rotate_columns(X, p, q, c, s):
    """Columns p, q of X ← (c x_p − s x_q, s x_p + c x_q)."""
    for i in range(X.shape[0]):
        xp, xq = X[i, p], X[i, q]
        X[i, p], X[i, q] = c * xp - s * xq, s * xp + c * xq


@njit(cache=True)
def jacobi_condition_number(A, U):
    """The 2-norm condition number σ_max / σ_min of A (as numpy.linalg.cond), from its singular
    values by one-sided Jacobi rotations of the columns of U (scratch, A's shape): accurate to about
    eps·cond, 7-8 x the cost of :func:`condition_number`'s AᵀA route, which calls it beyond 1e3."""
    n = A.shape[1]
    for i in range(A.shape[0]):
        copy(U[i], A[i])
    for _ in range(100):
        rotated = False
        for p in range(n - 1):
            for q in range(p + 1, n):
                c, s = _jacobi_rotation(U, p, q, -1.0)
                if s == 0.0:
                    continue
                rotated = True
                _rotate_columns(U, p, q, c, s)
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
                c, s = _jacobi_rotation(B, p, q, tiny)
                if s == 0.0:
                    continue
                rotated = True
                _rotate_columns(B, p, q, c, s)
                _rotate_columns(V, p, q, c, s)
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
