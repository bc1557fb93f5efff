"""``gait check``'s residuals and margins of a gait, named, each with its bound (docs/gait.md), and the
pattern's smoothness measures."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from contourwalk.config.errors import ConfigError
from contourwalk.config.gait_schema import OptimizerFile
from contourwalk.config.names import OUTPUT_NAMES, TILT_ROWS
from contourwalk.control.gait import Gait, GaitFamily, load_gait_or_family, resolve_gait_path
from contourwalk.gaitopt.constraints import Evaluator, clearance_profile, speed_acceleration_corners
from contourwalk.gaitopt.settings import (
    ABSORBED_ROWS,
    BOUNDED_ROWS,
    EXACT_ROWS,
    PAPER_ROWS,
    PHI_SWING,
    SAGITTAL_ROWS,
    SMOOTH_ROWS,
    load_settings,
    member_config,
    settings_biped,
)
from contourwalk.model.biped import HINGES, PAPER, Biped
from contourwalk.model.impact import cop_margin


@dataclass
class Residual:
    """One named residual or margin of ``gait check``."""

    name: str
    value: float
    bound: str  # e.g. "<= 1e-08", ">= 0.04", "report"
    ok: bool
    unit: str = ""
    note: str = ""


def smoothness(gait: Gait, weights=(1.0, 1.0, 1.0, 1.0)) -> float:
    """S = sum over the rows x_h2sw, y_h2sw, z_sw, z_h of w_r ∫_0^1 (d²phi_r/ds²)² ds (m² w), exact by
    Gauss-Legendre quadrature (the integrand is a polynomial of degree 2(M-2))."""
    M = gait.order
    if M < 2:
        return 0.0
    x, w = np.polynomial.legendre.leggauss(M)
    s = 0.5 * (x + 1.0)
    bz = gait.phi("L")
    dd = np.array([bz.dd(bz.theta0 + si * bz.span) * bz.span**2 for si in s])  # (n, 7): d²phi/ds²
    return float(0.5 * np.sum(w[:, None] * dd[:, PHI_SWING] ** 2 * np.asarray(weights)[None, :]))


def sway_smoothness(gait: Gait) -> float:
    """∫_0^1 (d²sigma/ds²)² ds (m²) of the sway, exact by Gauss-Legendre quadrature."""
    M = gait.order
    x, w = np.polynomial.legendre.leggauss(max(M, 1))
    s = 0.5 * (x + 1.0)
    bz = gait.sigma("L")
    dd = np.array([float(bz.dd(bz.theta0 + si * bz.span)[0]) * bz.span**2 for si in s])
    return float(0.5 * np.sum(w * dd**2))


def check(gait: Gait, cfg: OptimizerFile, biped: Biped | None = None, fine: int = 41) -> list[Residual]:
    """Every residual and margin of a gait, named, each with its bound and whether it holds."""
    evaluator = Evaluator(cfg, biped)
    biped = evaluator.biped
    tol = cfg.constraints.equality_tol
    out: list[Residual] = []

    def add(name, value, bound, ok, unit="", note=""):
        out.append(Residual(name, float(value), bound, bool(ok), unit, note))

    if gait.model_hash and gait.model_hash != biped.hash():
        add("model_hash", 0.0, f"== {biped.hash()}", False, note=f"gait made for model {gait.model_hash}")
    impact = evaluator.impact(gait)
    for i, nm in enumerate(OUTPUT_NAMES):
        unit = "rad" if nm in ("q9", "theta_rh", "theta_ph") else ("-" if i in TILT_ROWS else "m")
        tag = " (tilt, MuJoCo's addition)" if i in TILT_ROWS else ""
        add(f"A1[{nm}]", abs(impact["A1"][i]), f"<= {tol:g}", abs(impact["A1"][i]) <= tol, unit, tag.strip())
    add("A1[theta+ - theta0]", abs(impact["theta_plus"] - gait.theta0), f"<= {tol:g}",
        abs(impact["theta_plus"] - gait.theta0) <= tol, "m")
    add("A2[thetadot+/thetadot- - 1]", abs(impact["A2"]), f"<= {tol:g}", abs(impact["A2"]) <= tol, "-")
    # landing foot under its hip, no sway: q9, theta_ph exact
    sagittal = abs(gait.y_std + PAPER["w"] / 2) < 1e-12 and not gait.has_sway
    for i, nm in enumerate(OUTPUT_NAMES):
        v = abs(impact["A3"][i])
        unit = "rad/m" if nm in ("q9", "theta_rh", "theta_ph") else ("1/m" if i in TILT_ROWS else "m/m")
        if i in BOUNDED_ROWS or (i in SAGITTAL_ROWS and not sagittal):
            add(f"A3[{nm}]", v, f"<= {cfg.constraints.bounded_max:g}", v <= cfg.constraints.bounded_max, unit,
                "bounded: not exactly reachable with v_z < 0 (docs/gait.md)")
        elif i in TILT_ROWS:
            add(f"A3[{nm}]", v, "report", True, unit, "tilt, MuJoCo's addition; not reachable")
        else:
            add(f"A3[{nm}]", v, f"<= {tol:g}", v <= tol, unit, "per unit thetadot-")
    exact = EXACT_ROWS + ABSORBED_ROWS + (SAGITTAL_ROWS if sagittal else ())
    p9 = float(np.max(np.abs(np.r_[impact["A1"][list(PAPER_ROWS)], impact["A3"][list(exact)], impact["A2"]])))
    add("A1-A3 paper rows, exact (max)", p9, f"<= {tol:g}", p9 <= tol, "",
        "A1 all 9, A2, A3 all but " + ", ".join(OUTPUT_NAMES[i] for i in PAPER_ROWS if i not in exact))
    # eq. (16)
    add("eq16.residual", float(np.max(impact["eq16"])), f"<= {tol:g}", float(np.max(impact["eq16"])) <= tol, "m, rad")
    kmin = float(np.min(impact["knees"]))
    add("eq16.knee_branch", kmin, f">= {cfg.constraints.knee_min:g}", kmin >= cfg.constraints.knee_min, "rad",
        "knee flexion at q*: the positive IK branch is the unique solution in Q")
    # touchdown (eq. 3)
    add("touchdown.z_sw(theta*)", abs(impact["z_end"]), f"<= {tol:g}", abs(impact["z_end"]) <= tol, "m")
    add("touchdown.dz_sw/dtheta(theta*)", impact["dz_end"], f"<= {cfg.bounds.touchdown_slope[1]:g}",
        impact["dz_end"] <= cfg.bounds.touchdown_slope[1] + 1e-12, "m/m")
    add("liftoff.dz_sw/dtheta(theta0)", impact["dz_start"], ">= 0", impact["dz_start"] >= -1e-12, "m/m")
    res = impact["result"]
    add("impact.normal_impulse", res.normal_impulse, "> 0", res.normal_impulse > 0, "N s per m/s")
    add("impact.friction_ratio", res.friction_ratio, f"<= {biped.params.friction - cfg.constraints.mu_margin:g}",
        res.friction_ratio <= biped.params.friction - cfg.constraints.mu_margin + 1e-9)
    add("impact.cop_margin", res.cop_margin, ">= 0", res.cop_margin >= 0, "m")
    add("impact.old_stance_vz_min", res.old_stance_vz_min, f">= {-cfg.lift_tol:g}",
        res.old_stance_vz_min >= -cfg.lift_tol - 1e-9, "m/s per m/s")
    # the map's own assumptions, with the old stance foot's corners allowed lift_tol of downward speed
    viol = [v for v in res.violations if not (v.startswith("old stance") and res.old_stance_vz_min >= -cfg.lift_tol)]
    add("impact.assumptions_hold", float(not viol), "== 1", not viol, "", "; ".join(viol))
    # along the step, on a fine grid
    samples = evaluator.step(gait, grid=fine)
    measures = evaluator.step_measures(gait, samples)
    z = measures["z_sw"]
    limits = cfg.constraints
    add("clearance.mid_step", measures["mid"], f">= {limits.clearance:g}", measures["mid"] >= limits.clearance - 1e-9,
        "m")
    zin = float(np.min(z[1:-1]))
    add("clearance.z_sw_inside", zin, "> 0", zin > 0, "m")
    prof = float(np.min(z[1:-1] - cfg.constraints.clearance * clearance_profile(measures["s_fine"][1:-1])))
    add("clearance.profile", prof, ">= 0", prof >= -1e-9, "m", "z_sw - clearance (4 s (1-s))^2, min over the step")
    knees = np.array([p["qpos"][evaluator.gait_model.knee_adr] for p in samples["points"]])
    add("knee.min_flexion", float(knees.min()), f">= {limits.knee_min:g}", knees.min() >= limits.knee_min - 1e-9,
        "rad")
    q = np.array([p["qpos"][evaluator.gait_model._hinge_adr] for p in samples["points"]])
    lo = q - evaluator.gait_model.ranges[:, 0]
    hi = evaluator.gait_model.ranges[:, 1] - q
    marg = np.minimum(lo, hi).min(axis=0)
    j = int(np.argmin(marg))
    add("joint_limits.min_margin", float(marg[j]), f">= {limits.joint_margin:g}", marg[j] >= limits.joint_margin - 1e-9,
        "rad", f"closest: {HINGES[j]}")
    conds = []
    for p in samples["points"]:
        A = p["A"].copy()
        dphi = gait.phi("L").d(p["theta"])
        A[6 + 2:6 + 9] -= np.outer(dphi, A[6])
        conds.append(np.linalg.cond(A))
    add("decoupling.cond_max", float(max(conds)), f"<= {limits.condition_max:g}", max(conds) <= limits.condition_max,
        "", "cond([J_st; J_y]) over the step")
    # contact at the corners of the speed x acceleration box
    fmin = cfg.constraints.normal_force_min * evaluator.gait_model.weight
    W = []
    for p in samples["points"]:
        for v2c, acc in speed_acceleration_corners(cfg):
            W.append(p["wrench"][0] + acc * p["wrench"][1] + v2c * p["wrench"][2])
    W = np.array(W)
    add("contact.normal_force_min", float(W[:, 2].min()), f">= {fmin:.1f}", W[:, 2].min() >= fmin - 1e-9, "N",
        f"speeds {list(cfg.speeds)} m/s, accelerations {list(cfg.accelerations)} m/s^2")
    frs = np.hypot(W[:, 0], W[:, 1]) / W[:, 2]
    add("contact.friction_ratio_max", float(frs.max()), f"<= {biped.params.friction - cfg.constraints.mu_margin:g}",
        frs.max() <= biped.params.friction - cfg.constraints.mu_margin + 1e-9)
    def cop_margins(wrenches):
        return np.array([cop_margin(biped, "L", np.array([-w[4] / w[2], w[3] / w[2]])) for w in wrenches])

    # the CoP bound where the optimizer imposes it, at its own phase grid (cfg.grid points): between those
    # points the margin of a gait on its bound dips below it (the shipped ground members at 0.5 and 0.6 m/s by
    # 0.8 and 0.6 mm on this check's finer grid, reported beside as contact.cop_margin_min_fine)
    Wg = np.array([p["wrench"][0] + acc * p["wrench"][1] + v2c * p["wrench"][2]
                   for p in evaluator.step(gait, grid=cfg.grid)["points"]
                   for v2c, acc in speed_acceleration_corners(cfg)])
    cops, fine_cops = cop_margins(Wg), cop_margins(W)
    cop_ok = True if cfg.support == "held" else cops.min() >= cfg.constraints.cop_min - 1e-9
    k = int(np.argmin(cops))
    add("contact.cop_margin_min", float(cops.min()), "report (support: held)" if cfg.support == "held"
        else f">= {cfg.constraints.cop_min:g}", cop_ok, "m",
        f"on the optimizer's {cfg.grid}-point phase grid; CoP at ({-Wg[k, 4] / Wg[k, 2]:+.3f}, "
        f"{Wg[k, 3] / Wg[k, 2]:+.3f}) m from the sole site")
    k = int(np.argmin(fine_cops))
    add("contact.cop_margin_min_fine", float(fine_cops.min()), "report", True, "m",
        f"on {fine} phase points; CoP at ({-W[k, 4] / W[k, 2]:+.3f}, {W[k, 3] / W[k, 2]:+.3f}) m")
    # foot-to-foot lateral gap while the swing foot passes the stance foot
    ygap = float(measures["gap"].min())
    add("feet.lateral_gap_min", ygap, "report" if cfg.feet_gap_min <= -1 else f">= {cfg.feet_gap_min:g}",
        ygap >= cfg.feet_gap_min - 1e-9, "m", "between the soles' edges while the swing foot passes")
    add("cost", measures["cost"], "report", True, "N^2 m^2 s/m",
        f"integral of |u|^2 per metre at {cfg.nominal_speed} m/s")
    for i, r in enumerate(SMOOTH_ROWS):
        wt = np.zeros(4)
        wt[i] = 1.0
        add(f"smoothness.{r}", smoothness(gait, wt), "report", True, "m^2", "∫(d²phi/ds²)² ds")
    add("torque.max_abs", float(np.abs(measures["U"]).max()), "report", True, "N m", f"at {cfg.nominal_speed} m/s")
    L = gait.step_length
    add("step_length", L, f"in [{cfg.bounds.step_length[0]:g}, {cfg.bounds.step_length[1]:g}]",
        cfg.bounds.step_length[0] - 1e-9 <= L <= cfg.bounds.step_length[1] + 1e-9, "m")
    return out


def format_table(rows: list[Residual]) -> str:
    w = max(len(r.name) for r in rows)
    lines = [f"{'residual / margin':<{w}}  {'value':>12}  {'bound':<24} {'':4} note"]
    for r in rows:
        flag = "ok" if r.ok else "FAIL"
        lines.append(f"{r.name:<{w}}  {r.value:>12.4g}  {r.bound + (' ' + r.unit if r.unit else ''):<24} "
                     f"{flag:4} {r.note}")
    return "\n".join(lines)


@dataclass
class GaitReport:
    """``gait check`` of one gait: its residuals and margins (``of_family``: a member of a family file)."""

    gait: Gait
    path: Path
    rows: list[Residual]
    of_family: bool


def made_with(path: Path) -> tuple[Path | None, bool]:
    """The optimizer settings a gait file was made with, and whether they are its family's:
    optimize_NAME.yaml beside a gait NAME.yaml (controllers/gaits/optimize_ground.yaml for ground), else
    optimize_FAMILY.yaml of a family file beside it that lists it as a member (a member checked alone),
    else (None, False): controllers/gaits/optimize.yaml."""
    own = path.parent / f"optimize_{path.stem}.yaml"
    if own.exists():
        return own, False
    for family in sorted(path.parent.glob("*.yaml")):
        settings = path.parent / f"optimize_{family.stem}.yaml"
        if family == path or not settings.exists():
            continue
        data = yaml.safe_load(family.read_text())
        if isinstance(data, dict) and path.name in (data.get("members") or []):
            return settings, True
    return None, False


def check_gait_file(file: str | Path, config: str | Path | None = None) -> Iterator[GaitReport]:
    """``gait check`` of a gait file, a gait family file or a shipped gait's name against the optimizer
    settings ``config`` (default: optimize_NAME.yaml beside a gait NAME.yaml if there is one, the settings
    it was made with, else controllers/gaits/optimize.yaml): one report per gait, in the file's order,
    each as it is checked; a family's members each against its own settings (:func:`member_config`: its
    speed window, step, bounds).  ConfigError for a gait that cannot be evaluated on the model."""
    path = resolve_gait_path(file)
    family_settings = False
    if config is None:
        config, family_settings = made_with(path)
    cfg = load_settings(config)
    loaded = load_gait_or_family(path)  # (the schema holds the order to >= 2)
    biped = settings_biped(cfg)
    members = loaded.members if isinstance(loaded, GaitFamily) else [loaded]
    for gait in members:
        own = len(members) == 1 and not family_settings  # a gait checked against its own settings
        member = cfg if own or gait.speed is None or gait.speed == cfg.nominal_speed else \
            member_config(cfg, gait.speed, cfg.bounds.step_length[0])
        try:
            with np.errstate(all="ignore"):
                rows = check(gait, member, biped)
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ConfigError(str(path), None, f"the gait cannot be evaluated on this model ({exc})") from None
        yield GaitReport(gait, path, rows, len(members) > 1)
