"""Stance-phase dynamics with the stance foot in full static contact (eq. 1), in MuJoCo's
floating-base coordinates, and the input-output linearization that the controllers use (eq. 12).

With the stance foot's 6 x nv Jacobian J_st (at its sole) and an output Jacobian J_y (11 x nv),
the stance constraint and the commanded output accelerations fix q̈ (full actuation: the
17 x 17 matrix [J_st; J_y] is square and invertible away from singular poses):

    J_st q̈ + J̇_st q̇ = 0                (stance foot fixed)
    J_y q̈ + drift    = v                (ÿ = v, eq. 12-13)

and the equations of motion M q̈ + qfrc_bias = Bᵀ u + J_stᵀ λ (B = [0 I]: u drives the 11
hinges) then give the ground wrench λ from their 6 base rows and u from the 11 hinge rows.
This is the constrained floating-base form of the paper's pinned model; it is exact for a
welded stance foot and needs neither the pinned model's coordinates nor its Christoffel terms.
"""

from __future__ import annotations

import mujoco
import numpy as np
import scipy.linalg as sla

from contourwalk.model.biped import Biped
from contourwalk.model.kinematics import Kinematics


class StanceSolver:
    """Solves the linearizing problem above; buffers are preallocated.

    ``solve(data, kin, stance, J_y, rhs)`` with ``rhs = v - drift`` returns
    ``(qacc (nv,), u (11,), wrench (6,))``: ``wrench`` = [F (N); τ (N·m) about the stance sole point],
    the ground's wrench on the stance foot in world axes.  Requires ``data`` with current
    position/velocity stages (after mj_forward or mj_step1) and ``kin`` updated on it.
    """

    def __init__(self, biped: Biped):
        self.biped = biped
        nv = biped.nv
        self.M = np.zeros((nv, nv))
        self.A = np.zeros((nv, nv))
        self.b = np.zeros(nv)
        self.qacc = np.zeros(nv)
        self.u = np.zeros(nv - 6)
        self.wrench = np.zeros(6)
        self.tau = np.zeros(nv)

    def solve(self, data: mujoco.MjData, kin: Kinematics, stance: str, J_y: np.ndarray,
              rhs: np.ndarray):
        m = self.biped.model
        Jst, dst = kin.foot_jacobian(stance)
        A, b = self.A, self.b
        A[:6] = Jst
        A[6:] = J_y
        b[:6] = -dst
        b[6:] = rhs
        self.qacc[:] = sla.solve(A, b, check_finite=False)
        mujoco.mj_fullM(m, data, self.M)
        # generalized force needed: M q̈ + bias = [0; u] + J_stᵀ λ
        np.dot(self.M, self.qacc, out=self.tau)
        self.tau += data.qfrc_bias
        self.wrench[:] = sla.solve(Jst[:, :6].T, self.tau[:6], check_finite=False)
        self.u[:] = self.tau[6:] - Jst[:, 6:].T @ self.wrench
        return self.qacc, self.u, self.wrench

    def decoupling_condition(self) -> float:
        """Condition number of the last [J_st; J_y] (a near-singular decoupling matrix)."""
        return float(np.linalg.cond(self.A))
