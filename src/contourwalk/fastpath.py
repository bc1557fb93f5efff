"""The controller's per-step computation in one pass: outputs (eq. 11) and the stance solve (eq. 12).

This is the fast path of :class:`contourwalk.outputs.OutputFunction` (with :class:`Kinematics`)
and :class:`contourwalk.dynamics.StanceSolver`, which stay the reference: clear, one class per
quantity.  Both compute the same numbers (``tests/test_fastpath.py`` holds them equal to ~1e-12
on seeded states); the fast path only arranges the work so that Python makes few calls into C.

* **One Jacobian stack.**  Every output is a combination of a few rows: the pelvis centre H and the
  pelvis' rotation, the trunk top, each sole and foot rotation, and the unit row of q9.  These 22
  rows ``G`` and their drifts ``Gd`` (``mj_jacDot``) are written by 6 MuJoCo calls into one buffer;
  ``[G; Gd] q̇`` gives every velocity and drift in one product.
* **The outputs are a table.**  ``T`` (17 x 25) holds in its first 22 columns the chain-rule factors
  ``C`` with ``[J_st; J_y] = C G`` (hip-roll and trunk-pitch gains, the swing sole's normal,
  -dphi/dtheta on the phase row x_h; its first six rows pick the stance foot's rows), and in its last
  three the terms that are not products with G: ẏ's -ṡ_d, the drift's quadratic terms (ω×(ω×r),
  the roll angle's dż², the phase's -d2phi/dtheta2 θ̇², -s̈_d) and the output values y.  Only the
  38 state-dependent entries of ``T`` are rewritten at each call.  Then

      A    = T [G; 0]                         = [J_st; J_y]
      linT = T [e_y, (G q̇; 1, 0, 0), (Gd q̇; 0, 1, 0)] = [[0; y], [J_st q̇; ẏ], [J̇_st q̇; drift]]
           = T Wᵀ, with W's last two rows written by the product GG q̇ itself

  are two matrix products, and the PD law v = -Kp y - Kd ẏ is a third one on linT (which also
  gives the stance solve's right-hand side b = [-J̇_st q̇; v - drift]).
* **The free joint's structure.**  H is the origin of the pelvis, the free joint's body: its rows
  are [I 0] (translation) and [0 R 0] (rotation; MuJoCo's qvel[3:6] is the local angular velocity),
  with zero drifts, so they need no MuJoCo call.
* **Hip roll from the pelvis' rotation.**  Both hip joints sit on the pelvis, so
  J(H_sw) - J(H_st) = -[r]x J_r,pelvis with r = H_sw - H_st, and their drift difference is
  α×r + ω×(ω×r) (α = J̇_r q̇): two rows of G instead of two more sites' Jacobians.
* **Bezier terms from a precomputed matrix.**  phi, dphi/dtheta and d2phi/dtheta2 (7 rows each) are
  one (21 x M+1) matrix in the power basis times [1, s, ..., s^M].
* **LAPACK directly.**  ``dgesv`` on the 17 x 17 system (``scipy.linalg.solve`` adds ~20 µs of
  checks at this size); ``mj_mulM`` for M q̈ without forming M.
* **The same structure for the wrench.**  The stance foot's 6 x 6 base block is
  [[I, -[r]x R], [0, R]] (r = sole - pelvis origin, R the pelvis' rotation: MuJoCo's free joint has
  world linear and local angular velocity), so J_bᵀ λ = τ_b solves as F = τ_b[:3],
  T = R τ_b[3:] - r x F.

Units as in the reference classes: m, rad, N, N·m; Jacobian rows over MuJoCo's nv = 17 velocities.
"""

from __future__ import annotations

import struct
from math import asin, atan2, comb, sqrt

import mujoco
import numpy as np
from scipy.linalg import lapack

from .bezier import Bezier
from .model import PAPER, SIDES, Biped, other

# rows of the Jacobian stack G (and of its drift Gd)
HIP = 0  # pelvis centre H: x, y, z
PELVIS = 3  # pelvis rotation
TRUNK_TOP = 6
SOLE = {"L": 9, "R": 15}
FOOT = {"L": 12, "R": 18}  # foot rotation
Q9 = 21  # the trunk hinge's unit row
NG = 22
# the table's last three columns
YDOT_TERM, DRIFT_TERM, VALUE = NG, NG + 1, NG + 2
NY = 11
NA = 6 + NY  # rows of [J_st; J_y]


def power_basis(bz: Bezier) -> np.ndarray:
    """(3n x M+1) matrix P with [phi; dphi/dtheta; d2phi/dtheta2] = P [1, s, ..., s^M]."""
    M, n = bz.M, bz.a.shape[0]
    # Bernstein -> power basis: B_k^M(s) = sum_j C(M,k) C(M-k,j-k) (-1)^(j-k) s^j
    T = np.zeros((M + 1, M + 1))
    for k in range(M + 1):
        for j in range(k, M + 1):
            T[k, j] = comb(M, k) * comb(M - k, j - k) * (-1.0) ** (j - k)
    c = bz.a @ T  # phi = c @ [s^j]
    P = np.zeros((3 * n, M + 1))
    P[:n] = c
    for j in range(1, M + 1):
        P[n:2 * n, j - 1] = c[:, j] * j / bz.span
    for j in range(2, M + 1):
        P[2 * n:, j - 2] = c[:, j] * j * (j - 1) / bz.span**2
    return P


def _constant_table(stance: str) -> np.ndarray:
    """T with its constant entries: the stance foot's rows and the outputs' fixed factors."""
    T = np.zeros((NA, NG + 3))
    sw = other(stance)
    for i in range(3):  # stance foot: sole point and foot rotation
        T[i, SOLE[stance] + i] = 1.0
        T[3 + i, FOOT[stance] + i] = 1.0
    r = 6
    T[r + 0, HIP + 0] = 1.0  # x_h - s_d
    T[r + 1, HIP + 1] = 1.0  # y_h
    T[r + 2, Q9] = 1.0  # q9
    T[r + 5, SOLE[sw] + 0] = 1.0  # x_h2sw = x_sw - x_h (x_h: dynamic, with the phase term)
    T[r + 6, SOLE[sw] + 1] = 1.0  # y_h2sw = y_sw - y_h
    T[r + 6, HIP + 1] = -1.0
    T[r + 7, SOLE[sw] + 2] = 1.0  # z_sw
    T[r + 8, HIP + 2] = 1.0  # z_h
    return T


def _dynamic_index(stance: str) -> np.ndarray:
    """Flat indices into T of the entries ``outputs`` rewrites, in the order it writes them."""
    fsw = FOOT[other(stance)]
    r = 6
    cells = [(r + 2 + i, HIP + 0) for i in range(7)]  # -dphi_i/dtheta on x_h (pitch: also -gx)
    cells += [(r + 1, HIP + 0)]  # -dsigma/dtheta on x_h (the sway; 0 without one)
    cells += [(r + 3, PELVIS + 0), (r + 3, PELVIS + 1)]  # hip roll
    cells += [(r + 4, TRUNK_TOP + 0), (r + 4, TRUNK_TOP + 2), (r + 4, HIP + 2)]  # trunk pitch
    cells += [(r + 9, fsw + 1), (r + 9, fsw + 2), (r + 10, fsw + 2), (r + 10, fsw + 0)]  # swing tilt
    cells += [(r + 0, YDOT_TERM)]  # -ṡ_d
    cells += [(r + i, DRIFT_TERM) for i in range(NY)]
    cells += [(r + i, VALUE) for i in range(NY)]
    return np.array([i * (NG + 3) + j for i, j in cells], dtype=np.intp)


class FastLinearization:
    """Outputs y, ẏ, J, drift and the stance solve (q̈, u, λ) at the state in ``data``.

    ``outputs(data, stance, x_st, s_d)``, then the command v (``pd()`` for eq. 13, or any array),
    then ``solve(data, stance, v)``.  ``data`` must hold current position/velocity stages (after
    ``mj_forward`` or ``mj_step1``).  Returned arrays are views of this object's buffers,
    overwritten by the next call (as the reference classes' are).
    """

    def __init__(self, biped: Biped, gait_phi: dict[str, Bezier], sway: dict[str, Bezier] | None = None):
        self.biped = biped
        m = self.m = biped.model
        nv = m.nv
        self.w_hip = PAPER["w"]
        self.site = {"hip": biped.site_hip, "tt": biped.site_trunk_top,
                     "hip_L": biped.hip_site["L"], "hip_R": biped.hip_site["R"],
                     "sole_L": biped.sole["L"], "sole_R": biped.sole["R"]}
        self.tt_body = int(m.site_bodyid[biped.site_trunk_top])
        # the hip centre H is the pelvis' origin and the pelvis is the free joint's body (dofs 0-5)
        self.pelvis_is_free_origin = bool(
            m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE and m.jnt_bodyid[0] == biped.pelvis
            and m.jnt_dofadr[0] == 0 and m.site_bodyid[biped.site_hip] == biped.pelvis
            and not np.any(m.site_pos[biped.site_hip]))
        self.q9_adr = biped.qadr["trunk"]
        # the Jacobian stack [G; 0 (3 rows, the table's last columns); Gd] and its product with q̇
        self.GG = np.zeros((2 * NG + 3, nv))
        self.G, self._G_ext, self.Gd = self.GG[:NG], self.GG[:NG + 3], self.GG[NG + 3:]
        self.G[Q9, biped.dof["trunk"]] = 1.0  # constant; MuJoCo never writes this row
        # W (3 x 25), rows [e_value, (G q̇; 1 at the ẏ term), (Gd q̇; 1 at the drift term)], row-major:
        # its flat entries 25 ... 71 are [G q̇; 1, 0, 0; Gd q̇], which is what GG q̇ gives (GG's three
        # zero rows land on the ẏ row's term columns), so the product is written into W directly and
        # only the ẏ term's 1 is put back after it
        self.W = np.zeros((3, NG + 3))
        self.W[0, VALUE] = self.W[1, YDOT_TERM] = self.W[2, DRIFT_TERM] = 1.0
        self._W_flat = self.W.reshape(-1)
        self.w = self._W_flat[NG + 3:2 * (NG + 3) + NG]  # [G q̇; 0; Gd q̇], a view of W
        self._ydot_one = NG + 3 + YDOT_TERM  # W[1, YDOT_TERM] in the flat view
        self.WT = self.W.T
        # the table, per stance
        self.T = {s: _constant_table(s) for s in SIDES}
        self._T_flat = {s: self.T[s].reshape(-1) for s in SIDES}
        self._T_idx = {s: _dynamic_index(s) for s in SIDES}
        # the dynamic entries are packed into a float64 buffer by struct (a C loop) and then set with one
        # fancy index: numpy's own conversion of a tuple of Python floats costs 2-3 x more
        n_dyn = len(self._T_idx["L"])
        self._dyn = np.zeros(n_dyn)
        self._pack_dyn = struct.Struct(f"{n_dyn}d").pack_into
        self._pack6 = struct.Struct("6d").pack_into
        # results
        self.A = np.zeros((NA, nv))  # [J_st; J_y]
        self.J = self.A[6:]
        self.linT = np.zeros((NA, 3))  # T Wᵀ: columns [0; y], [J_st q̇; ẏ], [J̇_st q̇; drift]
        self.y, self.ydot, self.drift = self.linT[6:, 0], self.linT[6:, 1], self.linT[6:, 2]
        self._rhs = self.linT[:, 2]
        self._lin_flat = self.linT.reshape(-1)
        # [v; b] of pd(): v = -Kp y - Kd ẏ and b = [-J̇_st q̇; v - drift] in one product with linT
        self._vb = np.zeros(NY + NA)
        self.v, self.b = self._vb[:NY], self._vb[NY:]
        self._b_ready = False  # b belongs to the last outputs() and pd()
        self.V = np.zeros(NA)  # [0; v] for a command v of the caller's own
        self.qacc = np.zeros(nv)
        self.tau = np.zeros(nv)
        self._tau_b = self.tau[:6]
        self._Jst = self.A[:6]
        self._JstT_wrench = np.zeros(nv)
        self._U = np.zeros(nv)  # [0; u]
        self.u = self._U[6:]
        self.wrench = np.zeros(6)
        self.K = np.zeros((NY + NA, 3 * NA))
        self.theta = 0.0
        self.theta_dot = 0.0
        self._bound = None
        self.set_pattern(gait_phi, sway)

    def set_pattern(self, gait_phi: dict[str, Bezier], sway: dict[str, Bezier] | None = None) -> None:
        """The walking pattern phi and the sway sigma (None: sigma = 0) as power-basis matrices:
        [phi; sigma], [dphi; dsigma], [d2phi; d2sigma] = P [1, s, ..., s^M] (8 rows each)."""
        P = {}
        for st in SIDES:
            bz = gait_phi[st]
            sg = sway[st].a[0] if sway is not None else np.zeros(bz.M + 1)
            P[st] = power_basis(Bezier(np.vstack([bz.a, sg]), bz.theta0, bz.theta_end))
        self.P = P
        self.bz = {s: (gait_phi[s].theta0, 1.0 / gait_phi[s].span) for s in SIDES}
        self._k = np.arange(gait_phi["L"].M + 1, dtype=float)
        self._pw = np.zeros(gait_phi["L"].M + 1)
        self._ph = np.zeros(3 * 8)
        if self._bound is not None:
            self.bind(self._bound)

    def set_gains(self, kp: np.ndarray, kd: np.ndarray) -> None:
        """Gains of :meth:`pd`: [v; b] = K linT (flattened), v = -Kp y - Kd ẏ (eq. 13) and
        b = [-J̇_st q̇; v - drift], the right-hand side of the stance solve."""
        self.K[:] = 0.0
        for i in range(NY):
            r = 6 + i  # linT's row of output i: [y, ẏ, drift]
            self.K[i, 3 * r] = self.K[NY + r, 3 * r] = -kp[i]
            self.K[i, 3 * r + 1] = self.K[NY + r, 3 * r + 1] = -kd[i]
        for r in range(NA):
            self.K[NY + r, 3 * r + 2] = -1.0  # -J̇_st q̇ (stance rows), -drift (output rows)

    # ------------------------------------------------------------------ per data
    def bind(self, data: mujoco.MjData) -> None:
        """Cache views into ``data`` (MjData buffers never move)."""
        b, G, Gd, s = self.biped, self.G, self.Gd, self.site
        sx = self._site_xpos = data.site_xpos
        self._qvel, self._qpos, self._bias = data.qvel, data.qpos, data.qfrc_bias
        self._pelvis_R, self._pelvis_x = data.xmat[b.pelvis], data.xpos[b.pelvis]
        # (jacp, jacr, site) for mj_jacSite and (jacp, jacr, point, body) for mj_jacDot
        self._jac = [(G[TRUNK_TOP:TRUNK_TOP + 3], None, s["tt"])]
        self._jacdot = [(Gd[TRUNK_TOP:TRUNK_TOP + 3], None, sx[s["tt"]], self.tt_body)]
        self._pelvis_rows = None
        if self.pelvis_is_free_origin:
            # H is the origin of the free joint's body: J_H = [I 0], J_r = [0 R 0] (qvel[3:6] is the
            # local angular velocity), and both drifts are zero (R [ω]x ω = 0): no MuJoCo call
            G[HIP:HIP + 6] = 0.0
            G[HIP:HIP + 3, 0:3] = np.eye(3)
            Gd[HIP:HIP + 6] = 0.0
            self._pelvis_rows = (G[PELVIS:PELVIS + 3, 3:6], data.xmat[b.pelvis].reshape(3, 3))
        else:
            self._jac.append((G[HIP:HIP + 3], G[PELVIS:PELVIS + 3], s["hip"]))
            self._jacdot.append((Gd[HIP:HIP + 3], Gd[PELVIS:PELVIS + 3], sx[s["hip"]], b.pelvis))
        for side in SIDES:
            so, fo, site = SOLE[side], FOOT[side], s[f"sole_{side}"]
            self._jac.append((G[so:so + 3], G[fo:fo + 3], site))
            self._jacdot.append((Gd[so:so + 3], Gd[fo:fo + 3], sx[site], b.foot[side]))
        # per stance: what outputs() and solve() look up
        self._per_stance = {st: (self._T_flat[st], self._T_idx[st], self.T[st], self.P[st],
                                 *self.bz[st], s[f"hip_{other(st)}"], s[f"hip_{st}"], s[f"sole_{other(st)}"],
                                 data.xmat[b.foot[other(st)]], FOOT[other(st)])
                            for st in SIDES}
        self._bound = data

    # ------------------------------------------------------------------ outputs
    def outputs(self, data: mujoco.MjData, stance: str, x_st: float, s_d: tuple[float, float, float]):
        """(y, ẏ, J, drift) of eq. (11) + swing tilt, as OutputFunction.evaluate."""
        if data is not self._bound:
            self.bind(data)
        self._b_ready = False
        m = self.m
        if self._pelvis_rows is not None:
            rows, R = self._pelvis_rows
            rows[:] = R
        for jp, jr, site in self._jac:
            mujoco.mj_jacSite(m, data, jp, jr, site)
        for jp, jr, point, body in self._jacdot:
            mujoco.mj_jacDot(m, data, jp, jr, point, body)
        np.dot(self.GG, self._qvel, out=self.w)
        w = self.w.tolist()
        self._W_flat[self._ydot_one] = 1.0
        xp = self._xp = self._site_xpos.tolist()
        T_flat, T_idx, T, P, th0, inv_span, i_hip_sw, i_hip_st, i_sole_sw, xmat_sw, fo = \
            self._per_stance[stance]
        xh, yh, zh = xp[self.site["hip"]]
        vhx = w[HIP]
        theta = xh - x_st
        self.theta, self.theta_dot = theta, vhx
        # walking pattern phi(theta) and its derivatives
        s = (theta - th0) * inv_span
        if 0.0 <= s <= 1.0:
            np.power(s, self._k, out=self._pw)
            np.dot(P, self._pw, out=self._ph)
            phi, dphi, ddphi = self._ph.reshape(3, 8).tolist()
        else:  # beyond the step's ends phi continues along its end tangent (Bezier.extended)
            edge = 1.0 if s > 1.0 else 0.0
            np.power(edge, self._k, out=self._pw)
            np.dot(P, self._pw, out=self._ph)
            phi, dphi, _ = self._ph.reshape(3, 8).tolist()
            dth = (s - edge) / inv_span
            phi = [p + dp * dth for p, dp in zip(phi, dphi)]
            ddphi = [0.0] * 8
        thd2 = vhx * vhx
        # hip roll: dz = z(H_sw) - z(H_st), both on the pelvis (r = H_sw - H_st)
        a, bb = xp[i_hip_sw], xp[i_hip_st]
        rx, ry, rz = a[0] - bb[0], a[1] - bb[1], a[2] - bb[2]
        wx, wy, wz = w[PELVIS:PELVIS + 3]
        rr = rz / self.w_hip
        c = sqrt(1.0 - rr * rr)
        g = 1.0 / (self.w_hip * c)  # d theta / d dz
        h = rr / (self.w_hip**2 * c**3)  # d2 theta / d dz2
        dzdot = wx * ry - wy * rx  # (ω × r)_z
        # g (ω×(ω×r))_z + h dż²,  ω×(ω×r) = ω (ω·r) - r (ω·ω)
        q_roll = g * (wz * (wx * rx + wy * ry + wz * rz) - rz * (wx * wx + wy * wy + wz * wz)) + h * dzdot * dzdot
        # trunk pitch: d = trunk top - H
        tt = xp[self.site["tt"]]
        dx, dz = tt[0] - xh, tt[2] - zh
        r2 = dx * dx + dz * dz
        gx, gz = dz / r2, -dx / r2
        hxx, hxz = -2 * dx * dz / r2**2, (dx * dx - dz * dz) / r2**2
        vx, vz = w[TRUNK_TOP] - vhx, w[TRUNK_TOP + 2] - w[HIP + 2]
        q_pitch = hxx * (vx * vx - vz * vz) + 2 * hxz * vx * vz
        # swing foot's sole normal n = R e_z; ω×(ω×n) = ω (ω·n) - n (ω·ω)
        xm = xmat_sw.tolist()
        nx, ny, nz = xm[2], xm[5], xm[8]
        ox, oy, oz = w[fo:fo + 3]
        on, oo = ox * nx + oy * ny + oz * nz, ox * ox + oy * oy + oz * oz
        ps = xp[i_sole_sw]
        self._pack_dyn(self._dyn, 0,
            # chain-rule factors (the order of _dynamic_index)
            -dphi[0], -dphi[1], -gx - dphi[2], -1.0 - dphi[3], -dphi[4], -dphi[5], -dphi[6], -dphi[7],
            g * ry, -g * rx, gx, gz, -gz, nz, -ny, nx, -nz,
            # ẏ: -ṡ_d
            -s_d[1],
            # drift: -s̈_d (∂²h/∂t²), the quadratic terms and the phase's -d2phi/dtheta2 θ̇² (-d2sigma θ̇²)
            -s_d[2], -ddphi[7] * thd2, -ddphi[0] * thd2, q_roll - ddphi[1] * thd2, q_pitch - ddphi[2] * thd2,
            -ddphi[3] * thd2, -ddphi[4] * thd2, -ddphi[5] * thd2, -ddphi[6] * thd2,
            ox * on - nx * oo, oy * on - ny * oo,
            # y
            xh - s_d[0], yh - phi[7], self._qpos[self.q9_adr] - phi[0], asin(rr) - phi[1], atan2(dx, dz) - phi[2],
            ps[0] - xh - phi[3], ps[1] - yh - phi[4], ps[2] - phi[5], zh - phi[6], nx, ny)
        T_flat[T_idx] = self._dyn
        np.dot(T, self._G_ext, out=self.A)
        np.dot(T, self.WT, out=self.linT)
        return self.y, self.ydot, self.J, self.drift

    def pd(self) -> np.ndarray:
        """v = -Kp y - Kd ẏ (eq. 13) for the last outputs, with the gains of :meth:`set_gains`
        (and the stance solve's right-hand side for this v, in the same product)."""
        np.dot(self.K, self._lin_flat, out=self._vb)
        self._b_ready = True
        return self.v

    # ------------------------------------------------------------------ stance solve
    def solve(self, data: mujoco.MjData, stance: str, v: np.ndarray):
        """(q̈, u, λ) for ÿ = v with the stance foot fixed, as StanceSolver.solve(..., v - drift)."""
        if not (self._b_ready and v is self.v):  # a command of the caller's: b = [0; v] - [J̇_st q̇; drift]
            self.V[6:] = v
            self.v[:] = v
            np.subtract(self.V, self._rhs, out=self.b)
        _, _, qacc, info = lapack.dgesv(self.A, self.b)
        if info > 0:
            raise np.linalg.LinAlgError("singular decoupling matrix [J_st; J_y]")
        self.qacc = qacc
        tau = self.tau
        mujoco.mj_mulM(self.m, data, tau, qacc)
        tau += self._bias
        # J_bᵀ λ = τ_b with J_b = [[I, -[r]x R], [0, R]]: F = τ_b[:3], T = R τ_b[3:] - r x F
        t0, t1, t2, t3, t4, t5 = self._tau_b.tolist()
        R = self._pelvis_R.tolist()
        p = self._xp[self.site["sole_" + stance]]  # (site positions from outputs(): the same state)
        o = self._xp[self.site["hip"]] if self.pelvis_is_free_origin else self._pelvis_x.tolist()
        rx, ry, rz = p[0] - o[0], p[1] - o[1], p[2] - o[2]
        self._pack6(self.wrench, 0, t0, t1, t2,  # (struct writes into the array's memory)
                    R[0] * t3 + R[1] * t4 + R[2] * t5 - (ry * t2 - rz * t1),
                    R[3] * t3 + R[4] * t4 + R[5] * t5 - (rz * t0 - rx * t2),
                    R[6] * t3 + R[7] * t4 + R[8] * t5 - (rx * t1 - ry * t0))
        # [0; u] = τ - J_stᵀ λ
        np.dot(self.wrench, self._Jst, out=self._JstT_wrench)
        np.subtract(tau, self._JstT_wrench, out=self._U)
        return qacc, self.u, self.wrench

    def decoupling_condition(self) -> float:
        """Condition number (2-norm) of the last [J_st; J_y], as numpy.linalg.cond."""
        s = np.linalg.svd(self.A, compute_uv=False)
        return float(s[0] / s[-1])
