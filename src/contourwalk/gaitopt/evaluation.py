"""The manifold quantities the optimizer and the check evaluate on one biped: the 11 raw output
rows of a stance leg, manifold velocities, torques and ground wrenches along a step (eq. 12), and the
affine impact map at its end (eq. 2)."""

from __future__ import annotations

import mujoco
import numpy as np
import scipy.linalg as sla

from contourwalk.control.dynamics import forces_entry, rows_entry
from contourwalk.control.outputs import RawRows
from contourwalk.gaitopt.settings import PHI_SWING, SWING_ROWS, X_ROW, Y_ROW
from contourwalk.model.biped import HINGES, Biped, other
from contourwalk.model.coords import inverse_map, qpos_from_paper
from contourwalk.model.impact import impulse_map
from contourwalk.model.kinematics import Kinematics


class _Rows:
    """The 11 raw quantities of one stance leg: x_h, y_h, h_c (eq. 8), swing sole normal (n_x, n_y):
    the kernel's outputs with a zero pattern and s_d = 0 (contourwalk.control.outputs.RawRows).

    ``jac(kin)`` returns values (11,), Jacobian (11, nv) and drift (11,) (ḧ = J q̈ + drift); its
    ``work`` then holds [J_st; J_rows] after ``stance_rows``.
    """

    def __init__(self, biped: Biped, stance: str):
        self.stance = stance
        self.raw = RawRows(biped)

    @property
    def work(self):
        return self.raw.work

    def jac(self, kin: Kinematics):
        return self.raw(kin, self.stance)

    def matrix(self, kin: Kinematics):
        """[J_st; J_rows] (17 x nv) and the rows' values."""
        vals, _, _ = self.jac(kin)
        rows_entry(self.work)
        return self.work.A, vals


class GaitModel:
    """What the optimizer and the check evaluate on one biped: manifold configurations, velocities,
    torques and ground wrenches along a step, and the impact at its end.  Reuses one MjData."""

    def __init__(self, biped: Biped):
        self.biped = biped
        self.m = biped.model
        self.data = mujoco.MjData(self.m)
        self.kin = Kinematics(biped)
        self.rows = {s: _Rows(biped, s) for s in ("L", "R")}
        self.M = np.zeros((biped.nv, biped.nv))
        self.weight = biped.total_mass * biped.params.gravity
        self._hinge_adr = np.array([biped.qadr[n] for n in HINGES])
        jid = [mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in HINGES]
        self.ranges = self.m.jnt_range[jid].copy()
        self.knee_adr = [biped.qadr["knee_L"], biped.qadr["knee_R"]]

    # -------------------------------------------------------------- configuration (inverse map D)
    def configuration(self, theta: float, y_st: float, phi: np.ndarray, stance: str = "L",
                      sigma: float = 0.0) -> np.ndarray:
        """qpos of D(theta, sigma - y_st, phi) (eq. 16, the library's inverse map) with the stance sole
        flat at (0, y_st) and the swing sole level.  phi_1..3 are taken as zero; a leg out of reach is
        pulled straight (the optimizer's line searches meet such points)."""
        hc = np.array(phi, dtype=float)
        hc[:3] = 0.0
        q = inverse_map(self.biped, theta, sigma - y_st, hc, stance, clip=True)
        return qpos_from_paper(self.biped, q, stance, (0.0, y_st), self.data)

    # -------------------------------------------------------------- velocity and dynamics on the manifold
    def _velocity_matrix(self, stance: str):
        """[J_st; J_rows] (17 x nv) at the current configuration (qvel = 0), and the rows' values."""
        d = self.data
        d.qvel[:] = 0.0
        mujoco.mj_forward(self.m, d)
        A, vals = self.rows[stance].matrix(self.kin.update(d))
        return A.copy(), vals.copy()

    def step_point(self, qpos: np.ndarray, dphi: np.ndarray, ddphi: np.ndarray, stance: str = "L",
                   dsig: float = 0.0, ddsig: float = 0.0) -> dict:
        """Manifold quantities at one phase: q' = dq/dtheta, and the hinge torques u and the stance
        wrench as u = u_g + θ̈ u_a + θ̇² u_b (likewise the wrench), from three terms of M q̈ + bias.
        dsig, ddsig: the sway's dsigma/dtheta, d2sigma/dtheta2 (ẏ_h = sigma' θ̇)."""
        d = self.data
        d.qpos[:] = qpos
        A, vals = self._velocity_matrix(stance)
        mujoco.mj_fullM(self.m, d, self.M)
        g = d.qfrc_bias.copy()  # qvel = 0: gravity only

        lu, piv = sla.lu_factor(A, check_finite=False)
        rhs = np.zeros(A.shape[0])
        rhs[X_ROW] = 1.0  # ẋ_h = θ̇ = 1
        rhs[Y_ROW] = dsig  # ẏ_h = sigma' θ̇
        rhs[SWING_ROWS] = dphi[PHI_SWING]  # ḣ_c = phi' θ̇ (the absorbed rows; rows 0..2 of phi are zero)
        qp = sla.lu_solve((lu, piv), rhs, check_finite=False)
        d.qvel[:] = qp
        mujoco.mj_forward(self.m, d)
        kin = self.kin.update(d)
        _, dst = kin.foot_jacobian(stance)
        _, _, drift = self.rows[stance].jac(kin)
        acc = np.zeros(A.shape[0])
        acc[:6] = -dst
        acc[6:] = -drift
        acc[SWING_ROWS] += ddphi[PHI_SWING]
        acc[Y_ROW] += ddsig
        qpp_b = sla.lu_solve((lu, piv), acc, check_finite=False)
        c = d.qfrc_bias - g
        tau = np.stack([g, self.M @ qp, self.M @ qpp_b + c])  # (3, nv): gravity, θ̈, θ̇²
        # λ and u of each term as in the stance solve of eq. (12) (its work holds J_st in A[:6])
        lam, u = np.zeros((3, 6)), np.zeros((3, self.m.nu))
        forces_entry(kin.bound(d), kin.robot, self.rows[stance].work, tau, lam, u)
        return {"qpos": qpos, "qdot": qp, "u": u, "wrench": lam, "A": A, "values": vals}

    # -------------------------------------------------------------- impact
    def impact_map(self, qpos: np.ndarray, stance: str = "L") -> dict:
        """The impact at a touchdown configuration as affine maps of phi'(theta*) (rows 3..6) and the
        sway's sigma'(theta*) (column 5): q̇⁻ = v0 + V [dphi; dsigma] (θ̇⁻ = 1), and the new stance's raw
        row rates C q̇⁺ = r0 + R [dphi; dsigma]."""
        d = self.data
        new = other(stance)
        d.qpos[:] = qpos
        A, _ = self._velocity_matrix(stance)
        lu = sla.lu_factor(A, check_finite=False)
        rhs = np.zeros((A.shape[0], 6))
        rhs[X_ROW, 0] = 1.0
        rhs[SWING_ROWS, 1:5] = np.eye(4)
        rhs[Y_ROW, 5] = 1.0  # ẏ_h = sigma' θ̇
        sol = sla.lu_solve(lu, rhs, check_finite=False)  # columns: v0, V
        mujoco.mj_fullM(self.m, d, self.M)
        kin = self.kin
        Jl, _ = kin.foot_jacobian(new)
        post, _ = impulse_map(self.M, Jl, sol)  # q̇⁺ of each column (eq. 2)
        _, C, _ = self.rows[new].jac(kin)
        rates = C @ post
        return {"v0": sol[:, 0], "V": sol[:, 1:], "r0": rates[:, 0], "R": rates[:, 1:], "foot_v": Jl @ sol}
