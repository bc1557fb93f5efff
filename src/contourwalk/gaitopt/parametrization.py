"""The gait optimizer and the gait check (Sec. VI.A): Bezier walking patterns phi(theta) whose
zero-error manifold is hybrid invariant (Theorem 2, A1-A3) as far as this model allows.

Reading of Theorem 2 in this code (docs/gait.md has the derivation and the numbers):

- q* is the manifold configuration at theta* in left stance with y_st = -y_std, y_std = phi_5(theta*):
  the inverse map D of eq. (16).  q̇⁻ is the manifold velocity there with θ̇ = 1 (it is linear in θ̇).
- The impact is :func:`contourwalk.model.impact.rigid_impact` with the right foot landing flat (6-D); the
  swap makes the right leg the stance leg with (x_st, y_st) = the landing sole's position.
- A1: the right-stance outputs vanish at q*.  With phi_1..3 = 0 this fixes a_0 from a_M:
  theta_0 = -phi_4(theta*), phi_4(theta_0) = -theta*, phi_5(theta_0) = phi_5(theta*), phi_6(theta_0) = 0,
  phi_7(theta_0) = phi_7(theta*).  Imposed exactly by elimination.
- A2: θ̇⁺ = θ̇⁻.  A3: every right-stance output rate vanishes after the impact.  The rates of
  x_h2sw, y_h2sw, z_sw, z_h are absorbed exactly by a_1 (phi'(theta_0)).  The other rows (A2, y_h, q9,
  theta_rh, theta_ph, and this model's two swing-foot tilt outputs) change only through the landing
  foot's velocity v = (v_x, v_y, v_z) (its yaw rate is identically zero: no hip yaw joints), linearly.
  The optimizer makes A2 and the contour row (y_h) exact with (v_x, v_y), i.e. with phi_4'(theta*)
  and phi_5'(theta*); with the landing foot under its hip (y_std = -w/2) the q9 and theta_ph rows
  then vanish too.  theta_rh cannot vanish with v_z < 0 (eq. 3): it is bounded (``bounded_max``) and
  minimized by the choice of the impact configuration and the touchdown slope.  The tilt rows
  (MuJoCo's addition) are reported.

Decision variables (left stance, order M >= 4): theta*, theta_0, z_h(theta*), the touchdown slope
dz_sw/dtheta(theta*), dz_h/dtheta(theta*), and the interior coefficients a_2 .. a_{M-2} of the rows
x_h2sw, y_h2sw, z_sw, z_h.  a_0, a_1, a_{M-1}, a_M follow from A1, A3, A2 + the y_h row, and the
impact configuration.  Cost: the integral of squared hinge torque per metre walked at the
nominal speed (relative to the initial guess's) plus a weighted curvature of the pattern.  Solver:
SLSQP (scipy) from the documented initial guess, with finite-difference gradients of the cost and
all constraints computed in one pass.
"""

from __future__ import annotations

import numpy as np

from contourwalk.config.gait_schema import OptimizerFile
from contourwalk.control.gait import MIRROR_ROW, Gait
from contourwalk.gaitopt.evaluation import GaitModel
from contourwalk.gaitopt.settings import ABSORBED_ROWS, PHI_ABSORBED


class Parametrization:
    """Decision vector x <-> Gait, with A1, the absorbed A3 rows, A2 and the contour row eliminated.

    x = [theta*, theta_0, z_h*, dz_sw/dtheta(theta*), dz_h/dtheta(theta*), interior a_2..a_{M-2} of the
    rows x_h2sw, y_h2sw, z_sw, z_h (row-major)], and with a sway [sigma(theta*), dsigma/dtheta(theta*),
    interior a_2..a_{M-2} of sigma].  With a sway, A1 and A3 of the contour row y_h - sigma are absorbed
    by sigma's a_0, a_1 (like the rows 5..8), the landing foot's lateral velocity is zero
    (phi_5'(theta*) = -sigma'(theta*)) and A2 alone is solved with phi_4'(theta*).
    """

    ROWS = PHI_ABSORBED  # rows of phi (3..6: x_h2sw, y_h2sw, z_sw, z_h)

    def __init__(self, cfg: OptimizerFile, gait_model: GaitModel):
        self.cfg, self.gait_model = cfg, gait_model
        self.M = cfg.order
        self.n_int = self.M - 3  # a_2 .. a_{M-2}
        self.n = 5 + 4 * self.n_int + ((2 + self.n_int) if cfg.sway else 0)
        self._cache: dict = {}

    def bounds(self) -> list[tuple[float | None, float | None]]:
        cfg = self.cfg
        bounds = cfg.bounds
        bnd = [bounds.theta_end, bounds.theta0, bounds.z_h, bounds.touchdown_slope, bounds.hip_slope]
        lim = {3: (-0.5, 0.5), 4: (-0.4, 0.0), 5: (0.0, 0.3), 6: (cfg.bounds.z_h[0] - 0.1, cfg.bounds.z_h[1] + 0.1)}
        for r in self.ROWS:
            bnd += [lim[r]] * self.n_int
        if cfg.sway:
            bnd += [tuple(cfg.sway_end), (-3.0, 3.0)] + [(-cfg.sway_max, cfg.sway_max)] * self.n_int
        return bnd

    def initial(self) -> np.ndarray:
        """The documented initial guess: x_h2sw linear from -theta* to -theta_0, the swing foot under its
        hip (y_h2sw = y_std), z_h constant, and a z_sw bump whose Bezier peak is ``init_clearance``;
        with a sway, sigma = 0 at both ends and a bump of 2 cm towards the stance foot."""
        cfg, M = self.cfg, self.M
        ks = np.arange(2, M - 1) / M
        x_int = -cfg.initial.theta_end + ks * (cfg.initial.theta_end - cfg.initial.theta0)
        y_int = np.full(self.n_int, cfg.y_land if cfg.sway else cfg.y_std)
        # a symmetric bump: a_k = h * 4 s_k (1 - s_k) / peak factor so phi_6(0.5) ~ init_clearance
        z_int = 4 * ks * (1 - ks)
        from contourwalk.control.bezier import bernstein

        full = np.r_[0.0, 0.0, z_int, 0.0, 0.0]
        scale = cfg.initial.clearance / float(full @ bernstein(M, 0.5))
        z_int = z_int * scale
        h_int = np.full(self.n_int, cfg.initial.z_h)
        x = np.r_[cfg.initial.theta_end, cfg.initial.theta0, cfg.initial.z_h, cfg.initial.touchdown_slope, 0.0,
                  x_int, y_int, z_int, h_int]
        if cfg.sway:
            x = np.r_[x, 0.0, 0.0, 0.02 * z_int / max(float(z_int.max()), 1e-12)]
        return x

    def gait(self, x: np.ndarray) -> Gait:
        cfg, M, gait_model = self.cfg, self.M, self.gait_model
        th_end, th0, zh, sz, sh = x[:5]
        span = th_end - th0
        a = np.zeros((7, M + 1))
        sway = np.zeros(M + 1)
        k = 5 + 4 * self.n_int
        if cfg.sway:
            sig_end, dsig_end = x[k], x[k + 1]
            y5 = cfg.y_land - sig_end  # phi_5(theta*): the landing foot at y_land
            y5_0 = cfg.y_land + sig_end  # phi_5(theta_0): the old stance foot (at -y_land) from the hip (A1)
        else:
            sig_end = dsig_end = 0.0
            y5 = y5_0 = cfg.y_std
        aM = np.array([0, 0, 0, -th0, y5, 0.0, zh])
        a0 = np.array([0, 0, 0, -th_end, y5_0, 0.0, zh])  # A1
        key = (th_end, th0, zh, sig_end)
        impact = self._cache.get(key)
        if impact is None:
            qstar = gait_model.configuration(th_end, -(y5 + sig_end), aM, "L", sigma=sig_end)
            impact = gait_model.impact_map(qstar, "L")
            self._cache = {key: impact}  # the finite-difference sweeps reuse the last one
        r0, R = impact["r0"], impact["R"]
        fixed = np.array([sz, sh])
        if cfg.sway:
            # A2 exact with phi_4'(theta*); the landing foot's lateral velocity zero: phi_5' = -sigma'
            d5 = -dsig_end
            rest = R[0, 1] * d5 + R[0, 2:4] @ fixed + R[0, 4] * dsig_end
            dxy = np.array([(1.0 - r0[0] - rest) / R[0, 0], d5])
        else:
            # A2 and the contour row exact: rows 0, 1 of r0 + R dphi = [1, 0] for (phi_4', phi_5'), given phi_6', phi_7'
            rhs = np.array([1.0, 0.0]) - r0[:2] - R[:2, 2:4] @ fixed
            dxy = np.linalg.solve(R[:2, :2], rhs)
        dphi_end = np.r_[dxy, fixed]
        rates = r0 + R[:, :4] @ dphi_end + R[:, 4] * dsig_end  # new-stance raw rates per unit θ̇⁻; rates[0] = θ̇⁺
        dphi0_R = rates[list(ABSORBED_ROWS)] / rates[0]  # phi_R'(theta_0), rows 3..6
        dphi0_L = dphi0_R.copy()
        dphi0_L[MIRROR_ROW - 3] *= -1.0
        a[:, 0], a[:, M] = a0, aM
        a[3:7, M - 1] = aM[3:7] - dphi_end * span / M
        a[3:7, 1] = a0[3:7] + dphi0_L * span / M
        j = 5
        for r in self.ROWS:
            a[r, 2:M - 1] = x[j:j + self.n_int]
            j += self.n_int
        if cfg.sway:
            # A1, A3 of the contour row: sigma_R(theta_0) = y_h at q* and sigma_R'(theta_0) = ẏ_h⁺ / θ̇⁺,
            # sigma_L = -sigma_R
            sway[M], sway[M - 1] = sig_end, sig_end - dsig_end * span / M
            sway[0] = -sig_end
            sway[1] = sway[0] - (rates[1] / rates[0]) * span / M
            sway[2:M - 1] = x[k + 2:k + 2 + self.n_int]
        return Gait(a, th0, th_end, name=cfg.name, sway=sway, support=cfg.support)
