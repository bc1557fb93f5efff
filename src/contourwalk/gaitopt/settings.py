"""The gait optimizer's settings (controllers/gaits/optimize.yaml: the schema's OptimizerFile, as validated)
and the output rows each part of Theorem 2 concerns (docs/gait.md)."""

from __future__ import annotations

from pathlib import Path

from contourwalk.config.gait_schema import OptimizerFile
from contourwalk.config.names import Output
from contourwalk.config.paths import GAIT_DIR
from contourwalk.config.validation import validate
from contourwalk.config.yamlio import load_yaml
from contourwalk.model.biped import Biped, ModelParams

DEFAULT_CONFIG = GAIT_DIR / "optimize.yaml"
DEFAULT_OUT = GAIT_DIR / "default.yaml"

# rows of the 11 outputs (eq. 11 + swing tilt, contourwalk.config.names.Output)
PAPER_ROWS = tuple(range(Output.Z_H + 1))
ABSORBED_ROWS = (Output.X_H2SW, Output.Y_H2SW, Output.Z_SW, Output.Z_H)  # absorbed by a_1
EXACT_ROWS = (Output.X_H, Output.Y_H)  # A2 (x_h - s_d rate) and the contour rate y_h: exact through phi_4', phi_5'(theta*)
SAGITTAL_ROWS = (Output.Q9, Output.THETA_PH)  # vanish with EXACT_ROWS when y_std = -w/2, else bounded
BOUNDED_ROWS = (Output.THETA_RH,)  # the impact cannot zero it with v_z < 0 (docs/gait.md)
# the rows of phi (eq. 9: q9, theta_rh, theta_ph, x_h2sw, y_h2sw, z_sw, z_h) of the absorbed outputs
PHI_ABSORBED = tuple(r - Output.Q9 for r in ABSORBED_ROWS)
# rows of [J_st; J_rows] q̇ = rhs (the stance foot's 6 rows first)
X_ROW, Y_ROW = 6 + Output.X_H, 6 + Output.Y_H
SWING_ROWS = slice(6 + ABSORBED_ROWS[0], 6 + ABSORBED_ROWS[-1] + 1)
PHI_SWING = slice(PHI_ABSORBED[0], PHI_ABSORBED[-1] + 1)
SMOOTH_ROWS = ("x_h2sw", "y_h2sw", "z_sw", "z_h")  # (+ the sway sigma, weight ``sway_smoothness``)
FINE_GRID = 81  # phase samples for the cheap kinematic constraints (clearance, leg extension)


def load_settings(path: str | Path | None = None) -> OptimizerFile:
    """The optimizer's settings (:class:`contourwalk.config.gait_schema.OptimizerFile`) from a file, validated;
    None: controllers/gaits/optimize.yaml (the schema's defaults if it is missing)."""
    if path is None:
        path = DEFAULT_CONFIG
        if not Path(path).exists():
            return OptimizerFile()
    return validate(OptimizerFile, load_yaml(path), str(path))


def with_settings(cfg: OptimizerFile, **changes) -> OptimizerFile:
    """A copy of the settings with ``changes`` by key, ``bounds__step_length=[lo, hi]`` for bounds.step_length,
    validated like a file (ConfigError)."""
    data = cfg.model_dump()
    for key, value in changes.items():
        *path, last = key.split("__")
        node = data
        for part in path:
            node = node[part]
        node[last] = value
    return validate(OptimizerFile, data, None)


def settings_biped(cfg: OptimizerFile) -> Biped:
    """The biped the settings are for (their ``model`` section, the support)."""
    return Biped(cfg.model or ModelParams(), support=cfg.support)


def member_config(cfg: OptimizerFile, speed: float, length_ref: float) -> OptimizerFile:
    """A gait family member's settings: at ``speed`` (m/s) with the step length L = max(step_time speed,
    step_min), theta* in [0.2, 0.9] L and theta_0 in [-0.8, -0.1] L (started at 0.583 L, -0.417 L), the
    touchdown slope's bounds scaled by length_ref / L (the same downward speed of the sole), the rows
    bounded per m of phase (A3, the old stance foot's lift) allowed max(1, length_ref / L) times more,
    the contact constraints over 0.75 .. 1.25 of its speed.  With the step time kept, the sway's lateral
    acceleration sigma'' θ̇² keeps its size at every speed: that is what lets it start from rest."""
    L = max(cfg.step_time * speed, cfg.step_min)
    k = length_ref / L
    slope = cfg.bounds.touchdown_slope
    return with_settings(
        cfg, family=[], continuation=[], name=f"{cfg.name}_{speed:.2f}", nominal_speed=speed,
        speeds=[0.75 * speed, 1.25 * speed], bounds__step_length=[0.97 * L, 1.03 * L],
        bounds__theta_end=[0.2 * L, 0.9 * L], bounds__theta0=[-0.8 * L, -0.1 * L],
        initial__theta_end=0.583 * L, initial__theta0=-0.417 * L,
        bounds__touchdown_slope=[slope[0] * k, slope[1] * k],
        initial__touchdown_slope=cfg.initial.touchdown_slope * k,
        constraints__bounded_max=cfg.constraints.bounded_max * max(1.0, k), lift_tol=cfg.lift_tol * max(1.0, k))
