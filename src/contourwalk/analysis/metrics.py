"""What a run's log says, against what the paper's analysis predicts (the summary.json numbers)."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from scipy.optimize import least_squares

from contourwalk.config.gains import output_dynamics


def lyapunov_W(kp: np.ndarray, kd: np.ndarray) -> np.ndarray:
    """W > 0 with Aᵀ W + W A = -I for A of eq. (13): V(x) = xᵀ W x (eq. 15), x = [y; ẏ] ordered
    output by output as in the log: x = [y_1..y_n, ẏ_1..ẏ_n]."""
    return sla.solve_continuous_lyapunov(output_dynamics(kp, kd).T, -np.eye(2 * len(kp)))


MIN_INITIAL_ERROR = 1e-4  # ‖y(0)‖ below this (m, rad): no transient to fit a decay rate to


def fit_decay_rate(t: np.ndarray, ynorm: np.ndarray) -> float:
    """λ (1/s) fitted to ‖y(t)‖ ≈ ‖y(0)‖ (1 + λ t) e^(-λ t), the critically damped response of a
    double pole at -λ from rest (ẏ(0) = 0), by least squares on the log of the ratio, over the
    transient down to 1 % of ‖y(0)‖.  Below that a floor dominates: with the 1 ms semi-implicit
    step a curved walking pattern leaves a steady error of ≈ (Kd/Kp)(dt/2)·(pattern acceleration),
    40-90 µm here, about 0.1-0.25 % of the paper scenario's ‖y(0)‖."""
    y0 = ynorm[0]
    if not y0 > MIN_INITIAL_ERROR:
        return float("nan")
    # the transient: from the start until ‖y‖ first falls below 1 % of ‖y(0)‖
    below = np.nonzero(ynorm < 1e-2 * y0)[0]
    end = int(below[0]) if len(below) else len(ynorm)
    keep = np.zeros(len(ynorm), bool)
    keep[:end] = True
    tt, r = t[keep], ynorm[keep] / y0

    def resid(lam):
        return np.log(np.maximum((1 + lam[0] * tt) * np.exp(-lam[0] * tt), 1e-300)) - np.log(r)

    lo, hi = 0.1, 1e3
    sol = least_squares(resid, x0=[20.0], bounds=([lo], [hi]))
    lam = float(sol.x[0])
    return float("nan") if not lo * 1.01 < lam < hi * 0.99 else lam  # at a bound: nothing was fitted


def after_times(t: np.ndarray, times, width: float) -> np.ndarray:
    """Whether each sample time t (s, ascending) lies in [t_i, t_i + width) of some t_i of ``times``: the
    rows within ``width`` s after a touchdown.  O(n + k log n), not a pass over t per touchdown (a 300 s run's
    713 touchdowns took 11 s that way)."""
    n = len(t)
    times = np.asarray(times, float)
    if not len(times) or not n:
        return np.zeros(n, bool)
    edge = np.zeros(n + 1, np.int64)
    np.add.at(edge, np.searchsorted(t, times, side="left"), 1)
    np.add.at(edge, np.searchsorted(t, times + width, side="left"), -1)
    return np.cumsum(edge[:n]) > 0


def step_starts(stance: np.ndarray) -> np.ndarray:
    """Indices where a new step begins (row 0 and each stance change)."""
    return np.concatenate([[0], np.nonzero(np.diff(stance.astype(int)) != 0)[0] + 1])


def summarize(log: dict, impacts: list, *, scenario: str, support: str, stop_reason: str,
              stop_message: str, wall_time: float, kp: np.ndarray, kd: np.ndarray,
              impact_guard: float = 0.1, timestep: float | None = None) -> dict:
    t = log["time"]
    y, yd = log["y"], log["ydot"]
    n = len(t)
    out: dict = {"scenario": scenario, "support": support}
    dt = timestep if timestep is not None else (t[1] - t[0] if n > 1 else 0.0)
    out["sim_time"] = float(t[-1] + dt) if n else 0.0
    out["wall_time"] = float(wall_time)
    out["real_time_factor"] = out["sim_time"] / wall_time if wall_time > 0 else None
    out["steps"] = len(impacts)
    out["fell"] = stop_reason == "fell"
    out["stop_reason"] = stop_reason
    out["stop_message"] = stop_message
    if n == 0:
        return out
    last = t >= (t[-1] - 5.0)
    imp_t = np.array([im.t for im in impacts])
    near_impact = after_times(t, imp_t, impact_guard)
    out["contour_error_initial"] = float(abs(y[0, 1]))
    out["contour_error_max_last_5s"] = float(np.max(np.abs(y[last, 1])))
    out["position_error_initial"] = float(abs(y[0, 0]))
    out["position_error_max_last_5s"] = float(np.max(np.abs(y[last, 0])))
    pat = last & ~near_impact
    out["pattern_error_max_last_5s"] = float(np.max(np.abs(y[pat, 2:9]))) if pat.any() else None
    out["pattern_error_max_last_5s_all"] = float(np.max(np.abs(y[last, 2:9])))
    # convergence within 1 s to 1 % of the initial errors
    for key, col in (("contour", 1), ("position", 0)):
        e0 = abs(y[0, col])
        below = np.abs(y[:, col]) < 0.01 * e0 if e0 > 0 else np.ones(n, bool)
        # first time after which the error stays below 1 % until the first impact
        first_imp = int(np.searchsorted(t, imp_t[0])) if len(imp_t) else n
        idx = np.nonzero(~below[:first_imp])[0]
        t1 = float(t[idx[-1] + 1]) if len(idx) and idx[-1] + 1 < n else (0.0 if not len(idx) else None)
        out[f"{key}_error_time_to_1pct"] = t1
    # decay rate: the first step (until the first impact)
    end = int(np.searchsorted(t, imp_t[0])) if len(imp_t) else n
    ynorm = np.linalg.norm(y[:end], axis=1)
    rate = fit_decay_rate(t[:end] - t[0], ynorm) if end > 10 else float("nan")
    out["output_decay_rate"] = rate if np.isfinite(rate) else None
    out["designed_pole"] = float(-kd[0] / 2) if np.allclose(kd**2, 4 * kp) else None
    # V = xᵀ W x at each step's start (eq. 15), just after the switch
    W = lyapunov_W(kp, kd)
    starts = step_starts(log["stance"])
    x = np.hstack([y, yd])
    out["lyapunov_post_impact"] = [float(x[i] @ W @ x[i]) for i in starts]
    # linearization: ‖ÿ - v‖ / max(‖v‖, 1) in continuous phases (away from impacts)
    ydd, v = log["ydd"], log["v"]
    cont = ~near_impact
    res = np.linalg.norm(ydd - v, axis=1) / np.maximum(np.linalg.norm(v, axis=1), 1.0)
    out["linearization_residual_median"] = float(np.median(res[cont])) if cont.any() else None
    out["linearization_residual_p95"] = float(np.percentile(res[cont], 95)) if cont.any() else None
    errs = [im.velocity_rel_error for im in impacts]
    out["impact_velocity_rel_error"] = [None if e is None else float(e) for e in errs]
    out["impact_assumptions_hold"] = [bool(im.assumptions_hold) for im in impacts]
    # the touchdowns as they are: the error against ‖q̇⁻‖ (not against the map's jump), the assumptions with
    # the gait's lift_tol, and the map that keeps the trailing foot on the ground where it can stay
    fig = lambda x: None if x is None else float(x)
    out["impact_velocity_abs_error"] = [fig(im.velocity_abs_error) for im in impacts]
    out["impact_assumptions_hold_gait"] = [bool(im.assumptions_hold_gait) for im in impacts]
    out["impact_velocity_abs_error_double_support"] = [fig(im.velocity_abs_error_double_support) for im in impacts]
    out["impact_trailing_kept"] = [bool(im.trailing_kept) for im in impacts]
    out["impact_times"] = [float(im.t) for im in impacts]
    out["switching_surface_times"] = [None if im.surface_time is None else float(im.surface_time)
                                      for im in impacts]
    out["stance_slip_max"] = float(np.max(log["slip"]))
    out["stance_rotation_max"] = float(np.max(log["rotation"]))
    cm = log["cop_margin"][np.isfinite(log["cop_margin"])]
    out["cop_margin_min"] = float(np.min(cm)) if len(cm) else None
    out["cop_outside_fraction"] = float(np.mean(log["cop_margin"][np.isfinite(log["cop_margin"])] < 0)) if len(cm) else None
    if "cop_margin_needed" in log:  # the wrench the controller's model needed (its λ)
        cn = log["cop_margin_needed"][np.isfinite(log["cop_margin_needed"])]
        fn = log["friction_ratio_needed"][np.isfinite(log["friction_ratio_needed"])]
        out["cop_margin_needed_min"] = float(np.min(cn)) if len(cn) else None
        out["cop_needed_outside_fraction"] = float(np.mean(cn < 0)) if len(cn) else None
        out["friction_ratio_needed_max"] = float(np.max(fn)) if len(fn) else None
    fz = log["contact_wrench"][:, 2]
    out["stance_normal_force_min"] = float(np.min(fz))  # N; negative: the foot would have lifted off
    out["stance_unloaded_fraction"] = float(np.mean(~np.isfinite(log["cop_margin"])))
    fr = log["friction_ratio"][np.isfinite(log["friction_ratio"])]
    out["friction_ratio_max"] = float(np.max(fr)) if len(fr) else None
    out["friction_ratio_p99"] = float(np.percentile(fr, 99)) if len(fr) else None
    if "weld_wrench" in log:  # held support: what the weld adds to the contacts (zero without a weld)
        ww = log["weld_wrench"]
        moment = np.linalg.norm(ww[:, 3:], axis=1)  # N·m about the sole point
        out["weld_moment_median"] = float(np.median(moment))
        out["weld_moment_max"] = float(np.max(moment))
        out["weld_force_z_min"] = float(np.min(ww[:, 2]))  # N; negative: the weld pulls the foot down
        out["weld_force_z_max"] = float(np.max(ww[:, 2]))
        out["weld_pull_down_100N_fraction"] = float(np.mean(ww[:, 2] < -100.0))
    out["torque_max"] = float(np.max(np.abs(log["u"])))
    out.update(ground_measures(log, imp_t, last))
    return out


def ground_measures(log: dict, impact_times: np.ndarray, last: np.ndarray, settle: float = 0.02) -> dict:
    """What walking on the ground alone is judged by: the hip's mean lateral offset over each pair of
    consecutive steps (the straight line tracked on average when the hip sways), the measured CoP
    margin outside ``settle`` s after each touchdown, and the slip and rotation within each step."""
    t, stance = log["time"], log["stance"]
    y_h = log["q"][:, 1]  # the hip H is the pelvis' origin
    starts = step_starts(stance)
    bounds = list(starts) + [len(t)]
    out: dict = {}
    # |mean of y_h| over two consecutive whole steps, for pairs that lie in the last 5 s
    offs = [abs(float(np.mean(y_h[bounds[k]:bounds[k + 2]]))) for k in range(len(bounds) - 2)
            if bounds[k + 2] < len(t) and last[bounds[k]]]
    out["hip_path_offset_max_last_5s"] = max(offs) if offs else None
    settled = ~after_times(t, impact_times, settle)
    cm = log["cop_margin"][settled]
    cm = cm[np.isfinite(cm)]
    out["cop_margin_min_settled"] = float(np.min(cm)) if len(cm) else None
    out["stance_slip_max_per_step"] = float(np.max(log["slip"]))  # slip is measured from each landing
    return out
