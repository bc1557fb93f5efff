"""Gait families (docs/ground.md): one gait per hip speed, each member optimized from the member
made so far nearest in speed, stretched to its step length."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from contourwalk.config.atomic import atomic_write
from contourwalk.config.gait_schema import OptimizerFile
from contourwalk.gaitopt.settings import member_config, with_settings
from contourwalk.gaitopt.solve import OptimizationResult, optimize


def scaled_start(x: np.ndarray, cfg: OptimizerFile, f: float) -> np.ndarray:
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


def optimize_family(cfg: OptimizerFile, progress=None) -> list[OptimizationResult]:
    """A gait family: the gait at ``nominal_speed`` (after the continuation), then one member per speed of
    ``cfg.family`` in that order, each started from the member made so far nearest in speed, stretched
    to its step length (:func:`member_config`)."""
    first = optimize(with_settings(cfg, family=[]), progress)
    first.gait.speed = cfg.nominal_speed
    results = [first]
    L_ref = cfg.bounds.step_length[0]
    for v in cfg.family:
        if progress:
            progress(f"gait optimize: family member at {v} m/s")
        near = min(results, key=lambda r: abs(r.gait.speed - v))
        member = member_config(cfg, v, L_ref)
        L = 0.5 * (member.bounds.step_length[0] + member.bounds.step_length[1])
        res = optimize(member, progress, scaled_start(near.x, member, L / near.gait.step_length))
        res.gait.speed = v
        results.append(res)
    return results


def write_family(results: list[OptimizationResult], out: Path, name: str) -> list[str]:
    """Each member to ``<out stem>_<speed>.yaml`` beside the family file ``out``, then ``out`` listing them
    (every file atomically); the members' file names."""
    names = []
    for r in results:
        path = out.with_name(f"{out.stem}_{r.gait.speed:.2f}{out.suffix}")
        r.gait.save(path)
        names.append(path.name)
    atomic_write(out, "# contourwalk gait family (docs/ground.md): members made by `contourwalk gait optimize`\n"
                      f"name: {name}\nmembers: [{', '.join(sorted(names))}]\n")
    return names
