"""The double-support wrench split, compiled: eq. (12) with both feet flat and the two-stage QP of
contourwalk.control.double_support.DoubleSupportQP (its specification: numpy's SVD and pinv, the
daqp bindings' own solve), built here and solved by contourwalk.control.daqp_solver.

With the feet's Jacobian J_c (12, nv) at their sole points, J̇_c q̇ = dc, the outputs' rows J (5, nv)
and drift, the inertia's base rows M[:6] and the bias forces:

    q̈ = q̈_p + N ξ                  (J_c q̈ = −dc; N: J_c's null space, SVD)
    ÿ = E ξ + c,  E = J N,  c = J q̈_p + drift
    λ / W = λ_0 + Λ ξ + N_λ η       (the base rows of M q̈ + c = [0; u] + J_cᵀ λ, λ in the range of the
                                     11 strongest constraint directions U_r; N_λ: the internal wrenches)

Stage 1 keeps v = v_PD (ξ = E⁻¹ (v_PD − c)) and picks the split η nearest even loads within the
bounds G λ ≤ h; where none holds them, stage 2 picks the feasible v nearest v_PD (weighted) with its
split.  Each QP falls back to a penalized slack on every row where it is infeasible.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from contourwalk.control import daqp_solver
from contourwalk.control.wrench_qp import world_rows
from contourwalk.model.linalg import solve as lu_solve
from contourwalk.model.linalg import svd_columns

NY = 5  # the outputs of double support
NC = 12  # the two feet's constraints: [F_L; T_L; F_R; T_R]
STRONG = 11  # the contact wrench lies in the range of the 11 strongest constraint directions
WRENCH_WEIGHTS = (1.0, 1.0, 1.0, 100.0, 100.0, 100.0)  # |F/W|² + |T/(0.1 m W)|², per foot
REGULARIZATION = 1e-10  # added to each QP's Hessian's diagonal
SPLIT_WEIGHT = 1e-3  # stage 2: the split's cost beside the command's

STATS = np.dtype([("calls", np.int64), ("active_calls", np.int64),
                  ("active", np.int64),  # 1: the last call changed v from v_PD
                  ("slack", np.float64),  # the last call's largest bound violation (N)
                  ("slack_max", np.float64),  # over all calls (N)
                  ("exit_flag", np.int64)])  # DAQP's, of the last QP solved (0: the last call failed before DAQP)


class TwoFootQP(NamedTuple):
    """The compiled two-foot QP: each foot's bounds (foot axes), the weights, four DAQP problems
    (stage 1 and 2, each with its slack form) and scratch (sized for nv)."""

    G: np.ndarray  # (2, nf, 6) per foot (0 = L, 1 = R): rows on [F; T about the sole], foot axes
    weights: np.ndarray  # (NY,) w_i of stage 2
    slack_weight: float  # on the slack (wrenches in units of the weight)
    weight: float  # W (N): the robot's weight
    stats: np.ndarray  # (1,) STATS record
    stage1: daqp_solver.Problem  # η: NC - 6 - 1 variables ... (see make)
    stage1_slack: daqp_solver.Problem
    stage2: daqp_solver.Problem
    stage2_slack: daqp_solver.Problem
    G_world: np.ndarray  # (2 nf + 1, NC) the bounds on λ (world axes); h: (2 nf + 1,)
    h: np.ndarray
    G_foot: np.ndarray  # (nf, 6) scratch
    Jc_B: np.ndarray  # (NC, nv) the SVD of J_c: B = J_c V
    Jc_V: np.ndarray  # (nv, nv)
    Jc_sigma: np.ndarray  # (nv,)
    Jc_order: np.ndarray  # (nv,) int64
    Jb: np.ndarray  # (6, STRONG) J_c[:, :6]ᵀ U_r
    Jb_B: np.ndarray  # (6, STRONG)
    Jb_V: np.ndarray  # (STRONG, STRONG)
    Jb_sigma: np.ndarray  # (STRONG,)
    Jb_order: np.ndarray  # (STRONG,) int64
    Ur: np.ndarray  # (NC, STRONG)
    P: np.ndarray  # (NC, 6) U_r pinv(J_b)
    N: np.ndarray  # (nv, NY) J_c's null space
    qacc_p: np.ndarray  # (nv,)
    L: np.ndarray  # (NC, NY + ne) [Λ, N_λ]
    lam0: np.ndarray  # (NC,)
    lam: np.ndarray  # (NC,) scratch (units of W)
    base: np.ndarray  # (6,) scratch
    MN: np.ndarray  # (6, NY) M[:6] N
    E: np.ndarray  # (NY, NY)
    c: np.ndarray  # (NY,)
    xi: np.ndarray  # (NY,)
    rhs: np.ndarray  # (NY,)
    LU: np.ndarray  # (NY, NY) scratch
    piv: np.ndarray  # (NY,) int64
    GL: np.ndarray  # (2 nf + 1, NY + ne) G L
    x: np.ndarray  # (NY + ne,) [ξ; η]


def failure(flag: int) -> str:
    """What a failed split (its stats' exit_flag) says."""
    if flag == 0:
        return "double-support split failed: the feet's constraints or the outputs lost rank (J_c, J_b or E singular)"
    return f"double-support QP failed (DAQP exit flag {flag})"


def make(G: np.ndarray, weights, slack_weight: float, weight: float, nv: int) -> TwoFootQP:
    """A two-foot QP with each foot's bounds G (2, nf, 6) (foot axes: the rows G w ≤ h, h zero but for
    the normal row's), stage 2's weights (NY,), the slack's weight and the robot's weight W (N)."""
    G = np.ascontiguousarray(G, float)
    nf = G.shape[1]
    nb = 2 * nf + 1
    ne = STRONG - 6
    z = np.zeros

    def with_slack(n):
        return daqp_solver.problem(n + nb, 2 * nb)

    return TwoFootQP(G, np.ascontiguousarray(weights, float), float(slack_weight), float(weight),
                     np.zeros(1, STATS).view(np.recarray), daqp_solver.problem(ne, nb), with_slack(ne),
                     daqp_solver.problem(NY + ne, nb), with_slack(NY + ne), z((nb, NC)), z(nb), z((nf, 6)),
                     z((NC, nv)), z((nv, nv)), z(nv), np.zeros(nv, np.int64), z((6, STRONG)), z((6, STRONG)),
                     z((STRONG, STRONG)), z(STRONG), np.zeros(STRONG, np.int64), z((NC, STRONG)), z((NC, 6)),
                     z((nv, NY)), z(nv), z((NC, NY + ne)), z(NC), z(NC), z(6), z((6, NY)), z((NY, NY)), z(NY),
                     z(NY), z(NY), z((NY, NY)), np.zeros(NY, np.int64), z((nb, NY + ne)), z(NY + ne))


@njit(cache=True)
def bounds(qp, R_left, R_right, normal_min_left, normal_min_right, trailing_max):
    """G_world λ ≤ h (λ = [λ_L; λ_R], world axes, N): each foot's rows rotated (R: its rotation,
    row-major 9), its smallest normal force (N), and the trailing (right) foot's F_z ≤ trailing_max."""
    nf = qp.G.shape[1]
    for i in range(qp.G_world.shape[0]):
        qp.h[i] = 0.0
        for j in range(NC):
            qp.G_world[i, j] = 0.0
    for side in range(2):
        world_rows(qp.G[side], R_left if side == 0 else R_right, qp.G_foot)
        for r in range(nf):
            for k in range(6):
                qp.G_world[side * nf + r, 6 * side + k] = qp.G_foot[r, k]
    qp.h[0], qp.h[nf] = -normal_min_left, -normal_min_right  # (row 0 of each foot: −F_z ≤ −N_min)
    qp.G_world[2 * nf, 8], qp.h[2 * nf] = 1.0, trailing_max


@njit(cache=True)
def _solve_qp(qp, plain, slack, n):
    """Solve ``plain`` (n variables, its H, f, A, bupper filled); where it fails, its slack form with
    the same rows: min ½xᵀHx + fᵀx + ½ ρ |s|² s.t. A x − s ≤ b, s ≥ 0.  The solution into plain.x, the
    largest slack returned (units of W); -1.0 where DAQP failed (its flag in stats)."""
    nb = plain.bupper.shape[0]
    for i in range(n):
        plain.H[i, i] += REGULARIZATION
    for i in range(nb):
        plain.blower[i] = -daqp_solver.INF
        plain.sense[i] = 0
    flag = daqp_solver.solve(plain)
    qp.stats[0].exit_flag = flag
    if flag >= 1:
        return 0.0
    m = n + nb
    for i in range(m):
        slack.f[i] = plain.f[i] if i < n else 0.0
        for j in range(m):
            slack.H[i, j] = plain.H[i, j] if i < n and j < n else 0.0
        if i >= n:
            slack.H[i, i] = qp.slack_weight
    for r in range(2 * nb):
        for j in range(m):
            slack.A[r, j] = 0.0
        slack.sense[r] = 0
    for r in range(nb):
        for j in range(n):
            slack.A[r, j] = plain.A[r, j]
        slack.A[r, n + r] = -1.0
        slack.A[nb + r, n + r] = 1.0
        slack.bupper[r], slack.blower[r] = plain.bupper[r], -daqp_solver.INF
        slack.bupper[nb + r], slack.blower[nb + r] = daqp_solver.INF, 0.0
    flag = daqp_solver.solve(slack)
    qp.stats[0].exit_flag = flag
    if flag < 1:
        return -1.0
    largest = 0.0
    for i in range(n):
        plain.x[i] = slack.x[i]
    for r in range(nb):
        largest = max(largest, slack.x[n + r])
    return largest


@njit(cache=True, inline="always")
def _dot_rows(X, i, Y, j, diagonal):
    """Σ_k X[k, i] diagonal[k mod 6] Y[k, j] (Xᵀ D Y's entry)."""
    s = 0.0
    for k in range(X.shape[0]):
        s += X[k, i] * diagonal[k % 6] * Y[k, j]
    return s


@njit(cache=True, inline="always")
def _constraints(qp, stage, lam, first, n, nb, W):
    """A stage's rows G (λ_base + L x) ≤ h in its unknowns x = columns first … first + n of L:
    stage.A = (G L)[:, first:first + n], stage.bupper = h / W − G λ_base (λ in units of the weight W)."""
    for r in range(nb):
        s = 0.0
        for i in range(NC):
            s += qp.G_world[r, i] * lam[i]
        stage.bupper[r] = qp.h[r] / W - s
        for a in range(n):
            stage.A[r, a] = qp.GL[r, first + a]


@njit(cache=True)
def split(qp, Jc, dc, J, drift, v_pd, M6, bias, qacc, lam, ydd):
    """(q̈ (nv,), λ (NC,) in N, ÿ (NY,)) into qacc, lam, ydd for the feet's Jacobian Jc (NC, nv) with
    drift dc, the outputs' rows J (NY, nv) and drift, the PD law's v_pd, the inertia's base rows M6
    (6, nv), the bias forces; the bounds from :func:`bounds`.  True, or False where an SVD did not
    converge, J_c or J_b lost rank, E is singular or DAQP failed."""
    st = qp.stats[0]
    st.calls += 1
    st.exit_flag = 0  # (stays 0 where the split fails before DAQP: an SVD, J_c, J_b or E)
    nv = Jc.shape[1]
    ne = STRONG - 6
    W = qp.weight
    D = WRENCH_WEIGHTS  # (a tuple: no array allocated per call)
    warm = st.calls > 1  # (the SVDs start from the last call's: the feet's Jacobian changes little per step)
    if not svd_columns(Jc, qp.Jc_B, qp.Jc_V, qp.Jc_sigma, qp.Jc_order, warm):
        return False
    # q̈_p = −J_c⁺ dc = −Σ_k v_k (u_kᵀ dc) / σ_k over J_c's NC directions; N: the rest of V
    for i in range(nv):
        qp.qacc_p[i] = 0.0
    if qp.Jc_sigma[qp.Jc_order[NC - 1]] <= 0.0:  # (the feet's constraints dependent: no split)
        return False
    for k in range(NC):
        j = qp.Jc_order[k]
        s = qp.Jc_sigma[j]
        ud = 0.0
        for i in range(NC):
            ud += qp.Jc_B[i, j] / s * dc[i]
        for i in range(nv):
            qp.qacc_p[i] -= qp.Jc_V[i, j] * ud / s
        if k < STRONG:
            for i in range(NC):
                qp.Ur[i, k] = qp.Jc_B[i, j] / s
    for k in range(NY):
        j = qp.Jc_order[NC + k]
        for i in range(nv):
            qp.N[i, k] = qp.Jc_V[i, j]
    # J_b = J_c[:, :6]ᵀ U_r; P = U_r pinv(J_b); N_λ = U_r null(J_b)
    for a in range(6):
        for k in range(STRONG):
            s = 0.0
            for i in range(NC):
                s += Jc[i, a] * qp.Ur[i, k]
            qp.Jb[a, k] = s
    if not svd_columns(qp.Jb, qp.Jb_B, qp.Jb_V, qp.Jb_sigma, qp.Jb_order, warm) or qp.Jb_sigma[qp.Jb_order[5]] <= 0.0:
        return False
    for i in range(NC):
        for a in range(6):
            qp.P[i, a] = 0.0
        for k in range(ne):
            qp.L[i, NY + k] = 0.0
    for k in range(STRONG):
        j = qp.Jb_order[k]
        for i in range(NC):
            uv = 0.0  # (U_r V_b)[i, column j]
            for r in range(STRONG):
                uv += qp.Ur[i, r] * qp.Jb_V[r, j]
            if k < 6:  # pinv(J_b) = Σ_k v_k u_kᵀ / σ_k
                s = qp.Jb_sigma[j]
                for a in range(6):
                    qp.P[i, a] += uv * qp.Jb_B[a, j] / (s * s)
            else:
                qp.L[i, NY + k - 6] = uv
    # λ_0 = P (M[:6] q̈_p + bias[:6]) / W; Λ = P M[:6] N / W; E = J N, c = J q̈_p + drift
    for a in range(6):
        s = bias[a]
        for j in range(nv):
            s += M6[a, j] * qp.qacc_p[j]
        qp.base[a] = s
        for k in range(NY):
            s = 0.0
            for j in range(nv):
                s += M6[a, j] * qp.N[j, k]
            qp.MN[a, k] = s
    for i in range(NC):
        s = 0.0
        for a in range(6):
            s += qp.P[i, a] * qp.base[a]
        qp.lam0[i] = s / W
        for k in range(NY):
            s = 0.0
            for a in range(6):
                s += qp.P[i, a] * qp.MN[a, k]
            qp.L[i, k] = s / W
    for r in range(NY):
        s = drift[r]
        for j in range(nv):
            s += J[r, j] * qp.qacc_p[j]
        qp.c[r] = s
        qp.rhs[r] = v_pd[r] - s
        for k in range(NY):
            s = 0.0
            for j in range(nv):
                s += J[r, j] * qp.N[j, k]
            qp.E[r, k] = s
    if not lu_solve(qp.E, qp.rhs, qp.xi, qp.LU, qp.piv):
        return False
    nb = qp.h.shape[0]
    for r in range(nb):
        for k in range(NY + ne):
            s = 0.0
            for i in range(NC):
                s += qp.G_world[r, i] * qp.L[i, k]
            qp.GL[r, k] = s
    # stage 1: v = v_PD, the split η nearest even loads: min |λ_pd + N_λ η|²_D, G N_λ η ≤ h/W − G λ_pd
    for i in range(NC):
        s = qp.lam0[i]
        for k in range(NY):
            s += qp.L[i, k] * qp.xi[k]
        qp.lam[i] = s
    one = qp.stage1
    for a in range(ne):
        for b in range(ne):
            one.H[a, b] = 2.0 * _dot_rows(qp.L, NY + a, qp.L, NY + b, D)
        s = 0.0
        for i in range(NC):
            s += qp.L[i, NY + a] * D[i % 6] * qp.lam[i]
        one.f[a] = 2.0 * s
    _constraints(qp, one, qp.lam, NY, ne, nb, W)
    slack = _solve_qp(qp, one, qp.stage1_slack, ne)
    if slack < 0.0:
        return False
    for a in range(ne):
        qp.x[NY + a] = one.x[a]
    for k in range(NY):
        qp.x[k] = qp.xi[k]
    st.active = 1 if slack > 1e-9 else 0
    if st.active != 0:  # stage 2: the feasible v nearest v_PD, and the split with it
        st.active_calls += 1
        two = qp.stage2
        n = NY + ne
        for a in range(n):
            for b in range(n):
                e = 0.0
                if a < NY and b < NY:
                    for r in range(NY):
                        e += qp.E[r, a] * qp.weights[r] * qp.E[r, b]
                two.H[a, b] = 2.0 * e + 2.0 * SPLIT_WEIGHT * _dot_rows(qp.L, a, qp.L, b, D)
            f = 0.0
            if a < NY:
                for r in range(NY):
                    f += qp.E[r, a] * qp.weights[r] * (qp.c[r] - v_pd[r])
            s = 0.0
            for i in range(NC):
                s += qp.L[i, a] * D[i % 6] * qp.lam0[i]
            two.f[a] = 2.0 * f + 2.0 * SPLIT_WEIGHT * s
        _constraints(qp, two, qp.lam0, 0, n, nb, W)
        slack = _solve_qp(qp, two, qp.stage2_slack, n)
        if slack < 0.0:
            return False
        for a in range(n):
            qp.x[a] = two.x[a]
    st.slack = slack * W
    st.slack_max = max(st.slack_max, st.slack)
    # λ = (λ_0 + L [ξ; η]) W, q̈ = q̈_p + N ξ, ÿ = E ξ + c
    for i in range(NC):
        s = qp.lam0[i]
        for k in range(NY + ne):
            s += qp.L[i, k] * qp.x[k]
        lam[i] = s * W
    for j in range(nv):
        s = qp.qacc_p[j]
        for k in range(NY):
            s += qp.N[j, k] * qp.x[k]
        qacc[j] = s
    for r in range(NY):
        s = qp.c[r]
        for k in range(NY):
            s += qp.E[r, k] * qp.x[k]
        ydd[r] = s
    return True
