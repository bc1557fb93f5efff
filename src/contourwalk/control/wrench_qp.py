"""The contact QP of contourwalk.control.contact_qp, compiled: the feasible command closest to the
PD law's, built and solved inside the compiled loop.

:class:`~contourwalk.control.contact_qp.WrenchConstraint` is the specification (numpy, daqp.solve);
:func:`project` is the same formulation in compiled code:

    min_v  sum_i w_i (v_i - v_PD,i)^2 + rho |s|^2   s.t.  G (lambda_0 + Lambda v) <= h + s,  s >= 0

with G, h the bounds (normal force, friction pyramid, torsion, CoP; WrenchConstraint's own rows, in
the foot's axes) rotated into world axes, and lambda(v) = lambda_0 + Lambda v the stance solve's
ground wrench (eq. 12), affine in the commanded output accelerations v.  The QP is built here
(:func:`build`) and solved by contourwalk.control.daqp_solver; a double-support QP (the wrench split
between two feet) is another builder for the same solver.
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import numpy as np
from numba import njit

from contourwalk.control import daqp_solver
from contourwalk.model.linalg import solve as lu_solve
from contourwalk.model.mjapi import mj_mulM

# stats: [calls, active calls, active (0/1), violation (N or N m), slack (N or N m), slack max, exit flag]
CALLS, ACTIVE_CALLS, ACTIVE, VIOLATION, SLACK, SLACK_MAX, EXIT_FLAG = range(7)


class Projection(IntEnum):
    """What :func:`project` did to v (compiled code returns the plain int)."""

    KEPT = 0  # v_PD's wrench is inside every bound
    REPLACED = 1  # v is the QP's: the caller solves eq. (12) again for it
    FAILED = -1  # DAQP failed (its exit flag in stats) or A is singular


KEPT, REPLACED, FAILED = int(Projection.KEPT), int(Projection.REPLACED), int(Projection.FAILED)


class WrenchQP(NamedTuple):
    """The compiled contact QP: its bounds, weights, its daqp_solver.Problem and scratch."""

    enabled: np.ndarray  # (1,) 0: no contact QP (the paper's law; nothing else is read)
    G: np.ndarray  # (2, nc, 6) the bounds' rows per stance (0 = L, 1 = R), foot axes, wrench about the sole
    h: np.ndarray  # (nc,)
    weights: np.ndarray  # (ny,) w_i
    slack_weight: float  # rho
    stats: np.ndarray  # (7,) see CALLS ...
    v_pd: np.ndarray  # (ny,) the PD law's v of the last call
    qp: daqp_solver.Problem  # x = [v; s]: n = ny + nc, 2 nc rows
    G_world: np.ndarray  # (nc, 6) scratch: G in world axes
    Lam: np.ndarray  # (6, ny) dlambda/dv
    M_rows: np.ndarray  # (6, nv) the inertia matrix' base rows
    At: np.ndarray  # (nv, nv) scratch: [J_st; J_y]ᵀ
    Y: np.ndarray  # (6, nv) M[:6] [J_st; J_y]⁻¹
    Jbt: np.ndarray  # (6, 6) J_st's base columns, transposed
    unit: np.ndarray  # (nv,) scratch
    column: np.ndarray  # (nv,) scratch
    LU: np.ndarray  # (nv, nv) scratch
    piv: np.ndarray  # (nv,) scratch
    LU6: np.ndarray  # (6, 6) scratch
    piv6: np.ndarray  # (6,) scratch


def make(G: np.ndarray, h: np.ndarray, weights: np.ndarray, slack_weight: float, nv: int) -> WrenchQP:
    """A compiled contact QP with bounds G (2, nc, 6) lambda_local <= h per stance, weights w (ny,)."""
    G, h, weights = np.ascontiguousarray(G, float), np.ascontiguousarray(h, float), np.ascontiguousarray(weights, float)
    nc, ny = h.shape[0], weights.shape[0]
    qp = daqp_solver.problem(ny + nc, 2 * nc)
    z = np.zeros
    return WrenchQP(np.ones(1), G, h, weights, float(slack_weight), z(7), z(ny), qp, z((nc, 6)), z((6, ny)),
                    z((6, nv)), z((nv, nv)), z((6, nv)), z((6, 6)), z(nv), z(nv), z((nv, nv)),
                    np.zeros(nv, np.int64), z((6, 6)), np.zeros(6, np.int64))


def disabled(nv: int, ny: int = 11) -> WrenchQP:
    """No contact QP: the same types as :func:`make`'s (one compiled loop serves both)."""
    wq = make(np.zeros((2, 0, 6)), np.zeros(0), np.ones(ny), 1.0, nv)
    wq.enabled[0] = 0.0
    return wq


@njit(cache=True)
def world_rows(G, R, out):
    """out = G blockdiag(Rᵀ, Rᵀ): bounds on the world-axes wrench from bounds on the foot-axes one
    (R: the foot's rotation, row-major 9)."""
    for r in range(G.shape[0]):
        for j in range(3):
            a, b = 0.0, 0.0
            for k in range(3):
                a += G[r, k] * R[3 * j + k]
                b += G[r, 3 + k] * R[3 * j + k]
            out[r, j], out[r, 3 + j] = a, b


@njit(cache=True)
def wrench_map(m, d, A, wq):
    """Lambda = dlambda/dv of the stance solve (eq. 12) into wq.Lam: q̈ = A⁻¹ [-J̇_st q̇; v - drift]
    (A = [J_st; J_y]), tau = M q̈ + bias, J_bᵀ lambda = tau_b; so Lambda = J_b⁻ᵀ M[:6] A⁻¹ [0; I].
    False where A or J_b is singular."""
    nv, ny = A.shape[1], wq.Lam.shape[1]
    for i in range(nv):
        for j in range(nv):
            wq.At[i, j] = A[j, i]
    for i in range(6):
        wq.unit[:] = 0.0
        wq.unit[i] = 1.0
        mj_mulM(m, d, wq.M_rows[i].ctypes.data, wq.unit.ctypes.data)  # M e_i = M's row i (M symmetric)
        if not lu_solve(wq.At, wq.M_rows[i], wq.Y[i], wq.LU, wq.piv):  # row i of M[:6] A⁻¹
            return False
    for i in range(6):
        for j in range(6):
            wq.Jbt[i, j] = A[j, i]
    for k in range(ny):
        for i in range(6):
            wq.unit[i] = wq.Y[i, 6 + k]
        if not lu_solve(wq.Jbt, wq.unit[:6], wq.column[:6], wq.LU6, wq.piv6):
            return False
        for i in range(6):
            wq.Lam[i, k] = wq.column[i]
    return True


@njit(cache=True)
def build(wrench, v_pd, wq):
    """The QP in x = [v; s] (wq.qp), from G_world, Lambda and the wrench at v_pd: H = diag(2w, 2 rho),
    f = [-2 w v_PD; 0], rows [G Lambda, -I; 0, I] with G Lambda v - s <= h - G lambda_0 and s >= 0."""
    qp, G, Lam = wq.qp, wq.G_world, wq.Lam
    nc, ny = wq.h.shape[0], wq.weights.shape[0]
    n = ny + nc
    for i in range(n):
        for j in range(n):
            qp.H[i, j] = 0.0
    for i in range(2 * nc):
        for j in range(n):
            qp.A[i, j] = 0.0
    for i in range(ny):
        qp.H[i, i] = 2.0 * wq.weights[i]
        qp.f[i] = -2.0 * wq.weights[i] * v_pd[i]
    for r in range(nc):
        qp.H[ny + r, ny + r] = 2.0 * wq.slack_weight
        qp.f[ny + r] = 0.0
        # h - G lambda_0 = h - G (lambda - Lambda v_PD)
        g_lam = 0.0
        for k in range(6):
            g_lam += G[r, k] * wrench[k]
        g_lam_v = 0.0
        for j in range(ny):
            s = 0.0
            for k in range(6):
                s += G[r, k] * Lam[k, j]
            qp.A[r, j] = s
            g_lam_v += s * v_pd[j]
        qp.A[r, ny + r] = -1.0
        qp.A[nc + r, ny + r] = 1.0
        qp.bupper[r], qp.blower[r] = wq.h[r] - (g_lam - g_lam_v), -daqp_solver.INF
        qp.bupper[nc + r], qp.blower[nc + r] = daqp_solver.INF, 0.0
        qp.sense[r], qp.sense[nc + r] = 0, 0


@njit(cache=True)
def project(m, d, stance, R_foot, wrench, v, A, wq):
    """The feasible v closest to the PD law's (as WrenchConstraint.project): v (the PD law's, in and
    out) is kept when the wrench it needs, ``wrench`` (world axes, about the stance sole), is inside
    every bound (Projection.KEPT), else replaced by the QP's (REPLACED: the caller re-solves eq. 12
    for it); FAILED where DAQP fails (its exit flag in wq.stats) or A is singular (the plain ints).  stance: 0 (L) or 1 (R);
    R_foot: the stance foot's rotation (row-major 9); A = [J_st; J_y]; m, d: MjModel's and MjData's
    addresses (the state of the stance solve)."""
    st = wq.stats
    st[CALLS] += 1.0
    ny, nc = wq.weights.shape[0], wq.h.shape[0]
    for i in range(ny):
        wq.v_pd[i] = v[i]
    world_rows(wq.G[stance], R_foot, wq.G_world)
    violation = 0.0
    for r in range(nc):
        g = -wq.h[r]
        for k in range(6):
            g += wq.G_world[r, k] * wrench[k]
        violation = max(violation, g)
    st[VIOLATION] = violation
    if violation <= 0.0:
        st[ACTIVE], st[SLACK] = 0.0, 0.0
        return KEPT
    st[ACTIVE] = 1.0
    st[ACTIVE_CALLS] += 1.0
    if not wrench_map(m, d, A, wq):
        st[EXIT_FLAG] = 0.0
        return FAILED
    build(wrench, v, wq)
    flag = daqp_solver.solve(wq.qp)
    st[EXIT_FLAG] = flag
    if flag < 1:
        return FAILED
    slack = -np.inf
    for r in range(nc):
        slack = max(slack, wq.qp.x[ny + r])
    st[SLACK] = slack
    st[SLACK_MAX] = max(st[SLACK_MAX], slack)
    for i in range(ny):
        v[i] = wq.qp.x[i]
    return REPLACED
