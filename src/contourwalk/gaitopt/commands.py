"""``contourwalk gait optimize|check``: the commands on parsed options (contourwalk.app.cli)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from contourwalk.config.atomic import atomic_write
from contourwalk.config.errors import ConfigError
from contourwalk.control.gait import GaitFamily, load_gait_or_family, resolve_gait_path
from contourwalk.gaitopt.check import check, format_table
from contourwalk.gaitopt.family import member_config, optimize_family
from contourwalk.gaitopt.settings import DEFAULT_OUT, OptimizerConfig
from contourwalk.gaitopt.solve import optimize


def optimize_main(argv=None) -> int:
    """``contourwalk gait optimize [--out FILE] [--config FILE]``: 0 when the result passes the check."""
    from contourwalk.app.cli import parse_args

    return optimize_command(parse_args(["gait", "optimize", *(argv or [])]))


def check_main(argv=None) -> int:
    """``contourwalk gait check GAIT [--config FILE]``: 0 when every residual and margin holds, 1 otherwise."""
    from contourwalk.app.cli import parse_args

    return check_command(parse_args(["gait", "check", *(argv or [])]))


def optimize_command(a) -> int:
    """The command on parsed options (contourwalk.app.cli)."""
    cfg = OptimizerConfig.load(a.config)
    out = Path(a.out) if a.out else DEFAULT_OUT
    if cfg.family:  # members <out stem>_<speed>.yaml beside the family file ``out``
        results = optimize_family(cfg, progress=None if a.quiet else print)
        names = []
        for r in results:
            path = out.with_name(f"{out.stem}_{r.gait.speed:.2f}{out.suffix}")
            r.gait.save(path)
            names.append(path.name)
        atomic_write(out, "# contourwalk gait family (docs/ground.md): members made by `contourwalk gait optimize`\n"
                        f"name: {cfg.name}\nmembers: [{', '.join(sorted(names))}]\n")
        bad = [(r.gait.speed, x.name) for r in results for x in r.residuals if not x.ok]
        for r in results:
            print(f"member {r.gait.speed:.2f} m/s: {r.message}; worst violation {r.max_violation:.3g}")
        print(f"wrote {out} and {len(names)} members")
    else:
        res = optimize(cfg, progress=None if a.quiet else print)
        res.gait.save(out)
        bad = [(None, r.name) for r in res.residuals if not r.ok]
        print(format_table(res.residuals))
        print(f"wrote {out}")
    if bad:
        print("gait optimize: violated: " + ", ".join(n if v is None else f"{n} ({v:.2f} m/s)" for v, n in bad),
              file=sys.stderr)
        return 1
    return 0


def check_command(a) -> int:
    """The command on parsed options (contourwalk.app.cli); ``a.file`` a gait file or a shipped gait's name."""
    cfg = OptimizerConfig.load(a.config)
    path = resolve_gait_path(a.file)
    loaded = load_gait_or_family(path)  # (the schema holds the order to >= 2)
    b = cfg.biped()
    # a family: each member against its own settings (member_config: its speed window, step, bounds)
    members = loaded.members if isinstance(loaded, GaitFamily) else [loaded]
    bad = []
    for gait in members:
        mc = cfg if len(members) == 1 or gait.speed == cfg.nominal_speed else \
            member_config(cfg, gait.speed, cfg.step_length[0])
        try:
            with np.errstate(all="ignore"):
                rows = check(gait, mc, b)
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ConfigError(str(path), None, f"the gait cannot be evaluated on this model ({exc})") from None
        speed = f", made for {gait.speed:g} m/s" if gait.speed is not None else ""
        print(f"gait {gait.name} ({path}{speed}): order {gait.order}, theta0 {gait.theta0:.4f} m, "
              f"theta* {gait.theta_end:.4f} m, y_std {gait.y_std:.4f} m")
        print(format_table(rows))
        tag = f" ({gait.speed:g} m/s)" if len(members) > 1 else ""
        bad += [r.name + tag for r in rows if not r.ok]
    if bad:
        print(f"gait check: violated: {', '.join(bad)}", file=sys.stderr)
        return 1
    print("gait check: all residuals and margins hold")
    return 0
