"""The gait optimizer's settings (controllers/gaits/optimize.yaml, flattened) and the output rows
each part of Theorem 2 concerns (docs/gait.md)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

from contourwalk.config.names import Output
from contourwalk.config.schema import OptimizerFile, validate
from contourwalk.config.yamlio import load_yaml
from contourwalk.control.gait import GAIT_DIR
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


_F = OptimizerFile()  # the defaults, from the schema (contourwalk.config.schema.OptimizerFile)


@dataclass
class OptimizerConfig:
    """Settings of ``gait optimize`` and the bounds ``gait check`` holds a gait to (optimize.yaml), flattened;
    keys, meaning and defaults: :class:`contourwalk.config.schema.OptimizerFile`."""

    name: str = _F.name
    order: int = _F.order
    y_std: float = _F.y_std  # m, phi_5(theta*): the landing foot's lateral offset from the hip
    grid: int = _F.grid
    nominal_speed: float = _F.nominal_speed  # m/s
    speeds: tuple[float, float] = tuple(_F.speeds)  # m/s, ṡ_d range for the contact constraints
    accelerations: tuple[float, float] = tuple(_F.accelerations)  # m/s², s̈_d range
    support: str = _F.support
    # the sway (docs/ground.md): sigma(theta), the landing foot at y_land, the feet's lateral gap
    sway: bool = _F.sway
    y_land: float = _F.y_land
    sway_max: float = _F.sway_max
    sway_end: tuple[float, float] = tuple(_F.sway_end)
    sway_smoothness: float = _F.sway_smoothness
    feet_gap_min: float = _F.feet_gap_min
    lift_tol: float = _F.lift_tol
    continuation: tuple[float, ...] = tuple(_F.continuation)
    family: tuple[float, ...] = tuple(_F.family)
    step_time: float = _F.step_time
    step_min: float = _F.step_min
    # bounds of the decision variables
    theta_end: tuple[float, float] = tuple(_F.bounds.theta_end)
    theta0: tuple[float, float] = tuple(_F.bounds.theta0)
    z_h: tuple[float, float] = tuple(_F.bounds.z_h)
    touchdown_slope: tuple[float, float] = tuple(_F.bounds.touchdown_slope)
    hip_slope: tuple[float, float] = tuple(_F.bounds.hip_slope)
    step_length: tuple[float, float] = tuple(_F.bounds.step_length)
    # constraints
    clearance: float = _F.constraints.clearance
    knee_min: float = _F.constraints.knee_min
    joint_margin: float = _F.constraints.joint_margin
    normal_force_min: float = _F.constraints.normal_force_min
    mu_margin: float = _F.constraints.mu_margin
    cop_min: float = _F.constraints.cop_min
    bounded_max: float = _F.constraints.bounded_max
    equality_tol: float = _F.constraints.equality_tol
    condition_max: float = _F.constraints.condition_max
    # weights of the rows SMOOTH_ROWS
    smoothness: tuple[float, float, float, float] = tuple(getattr(_F.smoothness, r) for r in SMOOTH_ROWS)
    # initial guess
    init_theta_end: float = _F.initial.theta_end
    init_theta0: float = _F.initial.theta0
    init_z_h: float = _F.initial.z_h
    init_clearance: float = _F.initial.clearance
    init_touchdown_slope: float = _F.initial.touchdown_slope
    # solver
    maxiter: int = _F.solver.maxiter
    ftol: float = _F.solver.ftol
    fd_step: float = _F.solver.fd_step
    model: dict = field(default_factory=dict)  # ModelParams overrides
    source: str | None = None

    def biped(self) -> Biped:
        return Biped(ModelParams(**self.model) if self.model else ModelParams(), support=self.support)

    @classmethod
    def from_file(cls, f: OptimizerFile, source: str | None = None) -> OptimizerConfig:
        """The flattened settings of a validated optimizer file."""
        kw: dict = {"source": source, "name": f.name, "order": f.order, "y_std": f.y_std, "grid": f.grid,
                    "nominal_speed": f.nominal_speed, "speeds": tuple(f.speeds),
                    "accelerations": tuple(f.accelerations), "support": f.support, "sway": f.sway,
                    "y_land": f.y_land, "sway_max": f.sway_max, "sway_end": tuple(f.sway_end),
                    "sway_smoothness": f.sway_smoothness, "feet_gap_min": f.feet_gap_min, "lift_tol": f.lift_tol,
                    "continuation": tuple(f.continuation), "family": tuple(f.family),
                    "step_time": f.step_time, "step_min": f.step_min}
        kw.update({k: tuple(v) for k, v in f.bounds.model_dump().items()})
        kw.update(f.constraints.model_dump())
        kw.update({f"init_{k}": v for k, v in f.initial.model_dump().items()})
        kw.update(f.solver.model_dump())
        kw["smoothness"] = tuple(getattr(f.smoothness, r) for r in SMOOTH_ROWS)
        model = {} if f.model is None else f.model.model_dump(exclude_unset=True)
        model = {k: tuple(v) if isinstance(v, list) else v for k, v in model.items()}
        kw["model"] = model
        return cls(**kw)

    @classmethod
    def load(cls, path: str | Path | None) -> OptimizerConfig:
        if path is None:
            path = DEFAULT_CONFIG
            if not Path(path).exists():
                return cls()
        return cls.from_file(validate(OptimizerFile, load_yaml(path), str(path)), str(path))


def member_config(cfg: OptimizerConfig, speed: float, length_ref: float) -> OptimizerConfig:
    """A gait family member's settings: at ``speed`` (m/s) with the step length L = max(step_time speed,
    step_min), theta* in [0.2, 0.9] L and theta_0 in [-0.8, -0.1] L (started at 0.583 L, -0.417 L), the
    touchdown slope's bounds scaled by length_ref / L (the same downward speed of the sole), the rows
    bounded per m of phase (A3, the old stance foot's lift) allowed max(1, length_ref / L) times more,
    the contact constraints over 0.75 .. 1.25 of its speed.  With the step time kept, the sway's lateral
    acceleration sigma'' θ̇² keeps its size at every speed: that is what lets it start from rest."""
    L = max(cfg.step_time * speed, cfg.step_min)
    k = length_ref / L
    return dataclasses.replace(
        cfg, family=(), continuation=(), name=f"{cfg.name}_{speed:.2f}", nominal_speed=speed,
        speeds=(0.75 * speed, 1.25 * speed), step_length=(0.97 * L, 1.03 * L),
        theta_end=(0.2 * L, 0.9 * L), theta0=(-0.8 * L, -0.1 * L), init_theta_end=0.583 * L, init_theta0=-0.417 * L,
        touchdown_slope=(cfg.touchdown_slope[0] * k, cfg.touchdown_slope[1] * k),
        init_touchdown_slope=cfg.init_touchdown_slope * k,
        bounded_max=cfg.bounded_max * max(1.0, k), lift_tol=cfg.lift_tol * max(1.0, k))
