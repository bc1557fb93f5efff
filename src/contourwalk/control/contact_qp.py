"""The contact-respecting command: the feasible v closest to the PD law's v.

The stance solve of eq. (12) gives the ground wrench that the model needs, lambda, affinely in the
commanded output accelerations v (lambda = lambda_0 + Lambda v).  A flat foot standing on the
ground (no weld) can supply it only if

    F_z >= normal_min,   |F_t| <= mu' F_z (8-face pyramid),   |T_z| <= mu_t' F_z,
    CoP = (-T_y, T_x) / F_z inside the sole shrunk by cop_margin       (foot axes, about the sole site)

which is linear in lambda, hence in v.  :class:`WrenchConstraint` keeps v = v_PD (eq. 13) when these
hold and otherwise solves the QP

    min_v  sum_i w_i (v_i - v_PD,i)^2 + rho |s|^2   s.t.  G (lambda_0 + Lambda v) <= h + s,  s >= 0

(task-space inverse dynamics with the contact wrench constrained; the slack s keeps it solvable when
no v can satisfy the contact, rho large).  Solver: DAQP.  This class is the specification: the
compiled loop runs the same QP built and solved in compiled code (contourwalk.control.wrench_qp,
``WrenchConstraint.compiled``); both keep their diagnostics in one array.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import daqp
import mujoco
import numpy as np
import scipy.linalg as sla

from contourwalk.control import wrench_qp
from contourwalk.model import foot
from contourwalk.model.biped import Biped

# default weights of the outputs (order of outputs.OUTPUT_NAMES): the hip's position and contour
# errors give way first; the swing foot's pattern rows (it must land where and as planned) last
DEFAULT_WEIGHTS = (1.0, 1.0, 30.0, 30.0, 30.0, 100.0, 100.0, 100.0, 30.0, 100.0, 100.0)


@dataclass
class WrenchConstraint:
    """Bounds on the stance foot's ground wrench and the QP that enforces them.

    cop_margin (m): the CoP stays this far inside the sole; mu (-): the friction ratio bound
    (the 8-face pyramid inscribed in the cone |F_t| <= mu F_z); torsion (m): |T_z| <= torsion F_z;
    normal_min (N): the smallest normal force; weights: w_i of the outputs; slack_weight: rho.
    """

    biped: Biped
    cop_margin: float = 0.01
    mu: float = 0.6
    torsion: float = 0.05
    normal_min: float = 20.0
    weights: tuple[float, ...] = DEFAULT_WEIGHTS
    slack_weight: float = 1e8
    edge: object = None  # contourwalk.control.edge.EdgeBound (controller.edge): the pushed edge's CoP bound, or None
    _G: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        p = self.biped.params
        if np.any(foot.half_size(p) - self.cop_margin <= 0):
            raise ValueError("cop_margin leaves no sole")
        # G w <= h for the local wrench w about the sole site: F_z >= normal_min, the friction pyramid,
        # |T_z| <= torsion F_z, and the CoP at least cop_margin inside every edge of the sole
        for side in ("L", "R"):
            G = foot.wrench_rows(p, side, self.mu, self.torsion, self.cop_margin)
            h = np.r_[-self.normal_min, np.zeros(len(G) - 1)]
            self._G[side] = (G, h)
        self.W = np.asarray(self.weights, dtype=float)
        nv = self.biped.nv
        self._M = np.zeros((nv, nv))
        # the same QP compiled (the compiled loop runs it); its stats are this object's diagnostics
        self.compiled = wrench_qp.make(np.stack([self._G["L"][0], self._G["R"][0]]), h, self.W, self.slack_weight, nv)
        self._stats = self.compiled.stats

    # ------------------------------------------------------------------ per-call diagnostics (both versions)
    active = property(lambda self: bool(self._stats[wrench_qp.ACTIVE]),
                      doc="the last call solved the QP (the PD law's v violated a bound)")
    violation = property(lambda self: float(self._stats[wrench_qp.VIOLATION]),
                         doc="the largest bound violation of the last v_PD (N or N m)")
    slack = property(lambda self: float(self._stats[wrench_qp.SLACK]),
                     doc="the largest slack of the last QP (N or N m): > 0 where no v satisfies the contact")
    slack_max = property(lambda self: float(self._stats[wrench_qp.SLACK_MAX]), doc="the largest slack over all calls")
    calls = property(lambda self: int(self._stats[wrench_qp.CALLS]))
    active_calls = property(lambda self: int(self._stats[wrench_qp.ACTIVE_CALLS]))

    # ------------------------------------------------------------------ bounds
    def rows(self, data: mujoco.MjData, stance: str) -> tuple[np.ndarray, np.ndarray]:
        """(G, h) with G lambda <= h for the world-axes wrench lambda = [F; T about the sole site]."""
        G, h = self._G[stance]
        R = data.xmat[self.biped.foot[stance]].reshape(3, 3)
        Rt = np.zeros((6, 6))
        Rt[:3, :3] = R.T
        Rt[3:, 3:] = R.T
        return G @ Rt, h

    def margins(self, data: mujoco.MjData, stance: str, wrench: np.ndarray) -> np.ndarray:
        """h - G lambda (>= 0 where every bound holds), one per bound."""
        G, h = self.rows(data, stance)
        return h - G @ wrench

    # ------------------------------------------------------------------ the affine map
    def wrench_map(self, data: mujoco.MjData, A: np.ndarray, Jst: np.ndarray, wrench: np.ndarray,
                   v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(lambda_0, Lambda) with lambda(v') = lambda_0 + Lambda v' for the stance solve of eq. (12):
        q̈ = A^-1 [-J̇_st q̇; v' - drift] (A = [J_st; J_y]), tau = M q̈ + bias, J_bᵀ lambda = tau_b.
        ``wrench`` is lambda at ``v`` (what the solve just gave)."""
        ny = A.shape[0] - 6
        mujoco.mj_fullM(self.biped.model, data, self._M)
        E = np.zeros((A.shape[0], ny))
        E[6:] = np.eye(ny)
        X = sla.solve(A, E, check_finite=False)  # dq̈/dv
        Lam = sla.solve(Jst[:, :6].T, self._M[:6] @ X, check_finite=False)
        return wrench - Lam @ v, Lam

    # ------------------------------------------------------------------ the command
    def project(self, data: mujoco.MjData, stance: str, v_pd: np.ndarray, wrench: np.ndarray,
                A: np.ndarray, Jst: np.ndarray) -> np.ndarray | None:
        """The feasible v closest to ``v_pd`` (weighted), or None when ``v_pd`` itself is feasible."""
        st = self._stats
        st[wrench_qp.CALLS] += 1
        if self.edge is not None:  # (the pushed edge's CoP bound after a sideways push: contourwalk.control.edge)
            self.edge.update(float(data.time), stance, data)
        G, h = self.rows(data, stance)
        viol = G @ wrench - h
        st[wrench_qp.VIOLATION] = max(0.0, viol.max())
        if st[wrench_qp.VIOLATION] <= 0.0:
            st[wrench_qp.ACTIVE], st[wrench_qp.SLACK] = 0.0, 0.0
            return None
        st[wrench_qp.ACTIVE] = 1.0
        st[wrench_qp.ACTIVE_CALLS] += 1
        lam0, Lam = self.wrench_map(data, A, Jst, wrench, v_pd)
        ny, nc = len(v_pd), len(h)
        # variables x = [v; s]
        H = np.zeros((ny + nc, ny + nc))
        H[:ny, :ny] = np.diag(2.0 * self.W)
        H[ny:, ny:] = 2.0 * self.slack_weight * np.eye(nc)
        f = np.zeros(ny + nc)
        f[:ny] = -2.0 * self.W * v_pd
        Ac = np.zeros((2 * nc, ny + nc))
        Ac[:nc, :ny] = G @ Lam
        Ac[:nc, ny:] = -np.eye(nc)
        Ac[nc:, ny:] = np.eye(nc)  # s >= 0
        bu = np.r_[h - G @ lam0, np.full(nc, 1e30)]
        bl = np.r_[np.full(nc, -1e30), np.zeros(nc)]
        x, _, flag, _ = daqp.solve(H, f, Ac, bu, bl, np.zeros(2 * nc, dtype=np.int32))
        st[wrench_qp.EXIT_FLAG] = flag
        if flag < 1:
            raise np.linalg.LinAlgError(f"contact QP failed (DAQP exit flag {flag})")
        st[wrench_qp.SLACK] = np.max(x[ny:])
        st[wrench_qp.SLACK_MAX] = max(st[wrench_qp.SLACK_MAX], st[wrench_qp.SLACK])
        return x[:ny]
