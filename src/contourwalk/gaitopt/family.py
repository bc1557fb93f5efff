"""Gait families (docs/ground.md): one gait per hip speed, each member optimized from the member
made so far nearest in speed, stretched to its step length."""

from __future__ import annotations

import dataclasses

import numpy as np

from contourwalk.gaitopt.settings import OptimizerConfig
from contourwalk.gaitopt.solve import OptimizationResult, optimize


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


def scaled_start(x: np.ndarray, cfg: OptimizerConfig, f: float) -> np.ndarray:
    """The decision vector x of a gait stretched by f along the phase: the phase values and x_h2sw's
    interior coefficients times f, the slopes d/dtheta (touchdown, hip, sway) divided by f."""
    n = cfg.order - 3
    x = np.array(x, dtype=float)
    x[[0, 1]] *= f
    x[[3, 4]] /= f
    x[5:5 + n] *= f
    if cfg.sway:
        x[5 + 4 * n + 1] /= f
    return x


def optimize_family(cfg: OptimizerConfig, progress=print) -> list[OptimizationResult]:
    """A gait family: the gait at ``nominal_speed`` (after the continuation), then one member per speed of
    ``cfg.family`` in that order, each started from the member made so far nearest in speed, stretched
    to its step length (:func:`member_config`)."""
    first = optimize(dataclasses.replace(cfg, family=()), progress)
    first.gait.speed = cfg.nominal_speed
    results = [first]
    L_ref = cfg.step_length[0]
    for v in cfg.family:
        if progress:
            progress(f"gait optimize: family member at {v} m/s")
        near = min(results, key=lambda r: abs(r.gait.speed - v))
        mc = member_config(cfg, v, L_ref)
        L = 0.5 * (mc.step_length[0] + mc.step_length[1])
        res = optimize(mc, progress, scaled_start(near.x, mc, L / near.gait.step_length))
        res.gait.speed = v
        results.append(res)
    return results
