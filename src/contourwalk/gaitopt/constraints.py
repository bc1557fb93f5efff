"""Residuals, constraint margins and cost of a gait along its step and at its impact (Theorem 2,
A1-A3; the contact constraints over the speed x acceleration box), for the optimizer and the check."""

from __future__ import annotations

import mujoco
import numpy as np

from contourwalk.config.gait_schema import OptimizerFile
from contourwalk.config.names import TILT_ROWS, Output
from contourwalk.control.gait import Gait
from contourwalk.gaitopt.evaluation import GaitModel
from contourwalk.gaitopt.settings import BOUNDED_ROWS, FINE_GRID, PAPER_ROWS, SAGITTAL_ROWS, settings_biped
from contourwalk.model import foot
from contourwalk.model.biped import PAPER, Biped
from contourwalk.model.impact import rigid_impact, sole_corners

_FINE: dict[int, tuple[np.ndarray, np.ndarray]] = {}


def _fine_basis(M: int) -> tuple[np.ndarray, np.ndarray]:
    """The fine phase grid s (FINE_GRID,) and its Bernstein basis matrix (FINE_GRID, M+1)."""
    if M not in _FINE:
        from contourwalk.control.bezier import bernstein

        s = np.linspace(0.0, 1.0, FINE_GRID)
        _FINE[M] = (s, np.array([bernstein(M, si) for si in s]))
    return _FINE[M]


def _leg_extensions(theta: np.ndarray, y_st: float, phi: np.ndarray, thk: float,
                    sigma: np.ndarray | float = 0.0) -> np.ndarray:
    """|hip joint - ankle| (m) of the stance and swing legs (left stance) along the phase, (n, 2):
    smooth in phi, so the knee constraint is ``D_max(knee_min) - extension >= 0``."""
    w = PAPER["w"]
    d_st = np.stack([-theta, y_st - sigma - w / 2 + 0.0 * theta, thk - phi[:, 6]], axis=1)
    d_sw = np.stack([phi[:, 3], phi[:, 4] + w / 2, phi[:, 5] + thk - phi[:, 6]], axis=1)
    return np.stack([np.linalg.norm(d_st, axis=1), np.linalg.norm(d_sw, axis=1)], axis=1)


def clearance_profile(s: np.ndarray) -> np.ndarray:
    """The clearance profile z_sw(s) >= clearance (4 s (1 - s))² (1 at mid-step, 0.56 at s = 1/4)."""
    return (4.0 * s * (1.0 - s)) ** 2


def speed_acceleration_corners(cfg: OptimizerFile) -> list[tuple[float, float]]:
    """(θ̇², θ̈) at the corners of the speed x acceleration box: the contact constraints are affine
    (normal force, centre of pressure) or convex (friction cone) in these, so corners suffice."""
    return [(v * v, a) for v in cfg.speeds for a in cfg.accelerations]


class Evaluator:
    """Residuals, margins and cost of a gait (any gait, not only the optimizer's)."""

    def __init__(self, cfg: OptimizerFile, biped: Biped | None = None):
        self.cfg = cfg
        self.biped = biped if biped is not None else settings_biped(cfg)
        self.gait_model = GaitModel(self.biped)
        self._core_cache: dict = {}

    # -------------------------------------------------------------- along the step
    def step(self, gait: Gait, grid: int | None = None) -> dict:
        cfg, gait_model = self.cfg, self.gait_model
        n = grid or cfg.grid
        phi, sig = gait.phi("L"), gait.sigma("L")
        y_st = -gait.y_land
        s = np.linspace(0.0, 1.0, n)
        thetas = gait.theta0 + s * gait.step_length
        points = []
        for th in thetas:
            p, dp, ddp = phi.all(th)
            sg, dsg, ddsg = (float(v[0]) for v in sig.all(th))
            qpos = gait_model.configuration(th, y_st, p, "L", sigma=sg)
            point = gait_model.step_point(qpos, dp, ddp, "L", dsig=dsg, ddsig=ddsg)
            point["theta"], point["phi"], point["sigma"] = th, p, sg
            points.append(point)
        return {"s": s, "theta": thetas, "points": points}

    def step_measures(self, gait: Gait, samples: dict) -> dict:
        """Vectors of constraint margins (>= 0 is satisfied) and the cost from step()."""
        cfg, biped, gait_model = self.cfg, self.biped, self.gait_model
        points = samples["points"]
        l1, l2 = PAPER["l1"], PAPER["l2"]
        D_max = np.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * np.cos(cfg.constraints.knee_min))
        v2 = cfg.nominal_speed**2
        U = np.array([p["u"][0] + v2 * p["u"][2] for p in points])  # (n, 11) torques at the nominal speed
        usq = np.sum(U * U, axis=1)
        # ∫|u|² dt over a step / step length = mean over the phase of |u|² / θ̇ (trapezoid in theta)
        cost = float(np.trapezoid(usq, samples["theta"]) / gait.step_length / cfg.nominal_speed)
        # clearance and leg extension are cheap (no dynamics): on a fine phase grid
        sf, B = _fine_basis(gait.order)
        phi = gait.phi("L")
        pf = B @ gait.a.T  # (FINE_GRID, 7): phi on the fine grid
        ext = _leg_extensions(gait.theta0 + sf * gait.step_length, -gait.y_land, pf, biped.params.foot_thickness,
                              sigma=B @ gait.sway)
        knee_margin = (D_max - ext).ravel()  # leg extension below the knee_min extension
        q = np.array([p["qpos"][gait_model._hinge_adr] for p in points])
        lim = np.concatenate([(q - gait_model.ranges[:, 0] - cfg.constraints.joint_margin).ravel(),
                              (gait_model.ranges[:, 1] - cfg.constraints.joint_margin - q).ravel()])
        mu = biped.params.friction - cfg.constraints.mu_margin
        fmin = cfg.constraints.normal_force_min * gait_model.weight
        nf, fr, cop = [], [], []
        for p in points:
            W = p["wrench"]
            for v2c, acc in speed_acceleration_corners(cfg):
                w = W[0] + acc * W[1] + v2c * W[2]
                F, T = w[:3], w[3:]
                nf.append(F[2] - fmin)
                fr.append(mu * F[2] - np.hypot(F[0], F[1]))
                cop += list(foot.edge_distances(biped.params, "L", foot.cop_from_wrench(F, T)))
        z = pf[:, 5]
        mid = float(phi(gait.theta0 + 0.5 * gait.step_length)[5])
        # lateral gap between the soles' edges (left stance at y_st = -y_land, the swing sole at sigma + phi_5)
        gap = (-gait.y_land - (B @ gait.sway) - pf[:, 4] - 2 * biped.params.foot_inset - biped.params.foot_width)
        return {"cost": cost, "U": U, "knee": knee_margin, "limits": lim, "normal": np.array(nf),
                "friction": np.array(fr), "cop": np.array(cop), "z_sw": z, "s_fine": sf, "mid": mid, "gap": gap}

    # -------------------------------------------------------------- impact
    def impact(self, gait: Gait) -> dict:
        """Theorem 2 at the gait's touchdown: q*, q̇⁻ (θ̇⁻ = 1), the rigid impact, and the new stance's
        output values (A1) and rates (A2, A3) per unit θ̇⁻."""
        M = gait.order
        phiL, phiR = gait.phi("L"), gait.phi("R")
        key = (gait.theta0, gait.theta_end, gait.a[:, M].tobytes(), gait.a[:, M - 1].tobytes(),
               gait.sway[M - 1:].tobytes())
        core = self._core_cache.get(key)
        if core is None:
            core = self._impact_core(gait)
            self._core_cache = {key: core}  # the finite-difference sweeps reuse the last one
        vals, rates = core["vals"], core["rates"]
        pR, dpR, _ = phiR.all(core["theta_plus"])
        X, Y, PHI = Output.X_H, Output.Y_H, slice(Output.Q9, Output.Z_H + 1)
        tilt = list(TILT_ROWS)
        y_val = np.zeros(len(Output))
        y_val[X] = 0.0  # x_h - s_d: neither x_h nor s_d jumps at an impact
        sR, dsR = float(gait.sigma("R")(core["theta_plus"])[0]), float(gait.sigma("R").d(core["theta_plus"])[0])
        y_val[Y] = vals[Y] - sR  # y_h - sigma_R(theta+)
        y_val[PHI] = vals[PHI] - pR
        y_val[tilt] = vals[tilt]
        thd_pre = 1.0
        thd_post = rates[X]
        ydot = np.zeros(len(Output))
        ydot[X] = thd_post - thd_pre  # ẋ_h⁺ - ṡ_d (ṡ_d = θ̇⁻)
        ydot[Y] = rates[Y] - dsR * thd_post
        ydot[PHI] = rates[PHI] - dpR * thd_post
        ydot[tilt] = rates[tilt]
        out = dict(core)
        out.update({"A1": y_val, "A3": ydot, "A2": thd_post / thd_pre - 1.0,
                    "dz_start": float(phiL.d(gait.theta0)[5])})
        return out

    def _impact_core(self, gait: Gait) -> dict:
        """The part of :meth:`impact` that depends only on phi(theta*) and phi'(theta*)."""
        gait_model, biped = self.gait_model, self.biped
        th_end = gait.theta_end
        p, dp, _ = gait.phi("L").all(th_end)
        sg, dsg = float(gait.sway[-1]), float(gait.sigma("L").d(th_end)[0])
        y_st = -gait.y_land
        qstar = gait_model.configuration(th_end, y_st, p, "L", sigma=sg)
        impact = gait_model.impact_map(qstar, "L")
        dpe = np.r_[dp[3:7], dsg]
        qd_pre = impact["v0"] + impact["V"] @ dpe
        d = gait_model.data
        d.qpos[:] = qstar
        d.qvel[:] = qd_pre
        mujoco.mj_forward(biped.model, d)
        kin = gait_model.kin.update(d)
        # eq. (16): the left-stance quantities at q* against their targets
        valsL, _, _ = gait_model.rows["L"].jac(kin)
        target16 = np.r_[th_end, sg - y_st, p]
        got16 = valsL[list(PAPER_ROWS)].copy()
        got16[Output.Y_H] -= y_st  # ȳ_h = y_h - y_st
        eq16 = np.abs(got16 - target16)
        res = rigid_impact(biped, d, "R", kin=kin)
        # swap: right stance with (x_st, y_st) = the landing sole's position
        sole = d.site_xpos[biped.sole["R"]].copy()
        knees = d.qpos[gait_model.knee_adr].copy()  # knee flexion at q*: the IK branch of D is unique in Q
        d.qvel[:] = res.qvel_post
        mujoco.mj_forward(biped.model, d)
        kin = gait_model.kin.update(d)
        vals, J, _ = gait_model.rows["R"].jac(kin)
        vals = vals.copy()
        rates = J @ res.qvel_post
        # the old stance foot's sole corners after the impact (lift-off: none driven into the ground)
        Jp, Jr = np.zeros((3, biped.nv)), np.zeros((3, biped.nv))
        mujoco.mj_jacBody(biped.model, d, Jp, Jr, biped.foot["L"])
        vb, wb = Jp @ d.qvel, Jr @ d.qvel
        R = d.xmat[biped.foot["L"]].reshape(3, 3)
        corner_vz = np.array([(vb + np.cross(wb, R @ c))[2] for c in sole_corners(biped, "L")])
        return {"qstar": qstar, "qvel_pre": qd_pre, "result": res, "theta_plus": vals[0] - sole[0],
                "vals": vals, "rates": rates, "eq16": eq16, "knees": knees, "corner_vz": corner_vz,
                "dz_end": float(dp[5]), "z_end": float(p[5]),
                "foot_v": impact["foot_v"][:, 0] + impact["foot_v"][:, 1:] @ dpe}

    def impact_margins(self, impact: dict) -> dict:
        """Margins (>= 0 satisfied) of the impact map's own assumptions."""
        cfg, biped = self.cfg, self.biped
        res = impact["result"]
        lam = res.impulse
        F, T = lam[:3], lam[3:]  # landing foot flat and facing +X: sole frame = world
        mu = biped.params.friction - cfg.constraints.mu_margin
        Fz = np.r_[F[:2], F[2] if abs(F[2]) > 1e-12 else 1e-12]
        return {"normal": np.array([F[2]]), "friction": np.array([mu * F[2] - np.hypot(F[0], F[1])]),
                "cop": foot.edge_distances(biped.params, "R", foot.cop_from_wrench(Fz, T)),
                "lift": impact["corner_vz"]}

    # -------------------------------------------------------------- the optimizer's vector
    def constraint_vector(self, gait: Gait, imp_map: dict | None = None) -> tuple[float, np.ndarray, dict]:
        """(cost, g >= 0, parts) for the optimizer: everything but the exact rows (eliminated)."""
        cfg = self.cfg
        samples = self.step(gait)
        measures = self.step_measures(gait, samples)
        impact = self.impact(gait)
        impact_checks = self.impact_margins(impact)
        A3 = impact["A3"]
        parts = {
            "step_length": np.array([gait.step_length - cfg.bounds.step_length[0],
                                     cfg.bounds.step_length[1] - gait.step_length]),
            "clearance.mid": np.array([measures["mid"] - cfg.constraints.clearance]),
            "clearance.profile": (measures["z_sw"][1:-1]
                                  - cfg.constraints.clearance * clearance_profile(measures["s_fine"][1:-1])),
            "clearance.coefficients": gait.a[5, 2:-2] - 1e-3,
            "knee": measures["knee"],
            "joint_limits": measures["limits"],
            "contact.normal_force": measures["normal"] / self.gait_model.weight,  # (scaled by the weight: SLSQP
            "contact.friction": measures["friction"] / self.gait_model.weight,  # needs constraints of one size)
            "impact.normal_impulse": impact_checks["normal"] - 1e-3,
            "impact.friction": impact_checks["friction"],
            "impact.cop": impact_checks["cop"],
            "impact.old_stance_lift": impact_checks["lift"] + cfg.lift_tol,
            "liftoff.slope": np.array([impact["dz_start"]]),
            "A3.bounded": np.r_[cfg.constraints.bounded_max - A3[list(BOUNDED_ROWS + SAGITTAL_ROWS)],
                                cfg.constraints.bounded_max + A3[list(BOUNDED_ROWS + SAGITTAL_ROWS)]],
        }
        if cfg.support == "contact":
            parts["contact.cop"] = measures["cop"] - cfg.constraints.cop_min
        if cfg.feet_gap_min > -1:
            parts["feet.lateral_gap"] = measures["gap"] - cfg.feet_gap_min
        g = np.concatenate(list(parts.values()))
        return measures["cost"], g, parts
