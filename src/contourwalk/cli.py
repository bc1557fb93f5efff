"""The ``contourwalk`` command-line tool.

    contourwalk run [--config FILE] [--out DIR] [--video PATH] [--duration S] [--no-video] [--no-figures]
    contourwalk sweep --config SWEEP.yaml [--workers N] [--scheduler ADDRESS] [--out DIR]
    contourwalk compare [--config FILE] [--out DIR] [--duration S]
    contourwalk impact-check [...]
    contourwalk gait optimize [--out FILE] [--config FILE]
    contourwalk gait check FILE

Bad input (a missing or malformed file, an unknown key, a bad value) prints one line
``contourwalk: <file>: <key>: <what was expected>`` on stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import os
import sys


def _die(msg: str, code: int = 2) -> int:
    msg = " ".join(line.strip() for line in str(msg).splitlines() if line.strip())  # always one line
    print(f"contourwalk: {msg}", file=sys.stderr)
    return code


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints usage + message)
        self.exit(2, f"contourwalk: {self.prog}: {message}\n")


def cmd_run(argv) -> int:
    p = _Parser(prog="contourwalk run", description="Run a scenario (default: the paper's, Sec. VI.B).")
    p.add_argument("--config", help="scenario YAML (default: the shipped scenarios/paper.yaml)")
    p.add_argument("--out", help="output folder (default: runs/<scenario>/)")
    p.add_argument("--video", help="video path (default: videos/<scenario>.mp4)")
    p.add_argument("--duration", type=float, help="simulated seconds (overrides the scenario)")
    p.add_argument("--no-video", action="store_true", help="do not render a video")
    p.add_argument("--no-figures", action="store_true", help="do not draw the figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    if not a.no_video:
        from .render import configure_gl

        configure_gl()
    from .runner import no_mujoco_log_file, run_scenario
    from .scenario import default_scenario_path, load_scenario

    no_mujoco_log_file()
    scn = load_scenario(a.config or default_scenario_path())
    res = run_scenario(scn, out_dir=a.out, video=False if a.no_video else (a.video or None),
                       duration=a.duration, progress=not a.quiet, figures=not a.no_figures)
    s = res.summary
    print(f"{s['scenario']}: {s['stop_reason']} after {s['sim_time']:.2f} s simulated, {s['steps']} steps, "
          f"{s['wall_time']:.1f} s wall")
    if s.get("contour_error_max_last_5s") is not None:
        print(f"  last 5 s: |y_h| <= {s['contour_error_max_last_5s'] * 1e3:.2f} mm, "
              f"|x_h - s_d| <= {s['position_error_max_last_5s'] * 1e3:.2f} mm; "
              f"decay rate {s['output_decay_rate'] or float('nan'):.1f} 1/s (designed 29)")
    print(f"  wrote {res.out_dir}/summary.json, log.npz" + ("" if a.no_figures else ", contour.png, position.png, "
                                                                         "pattern.png")
          + (f"; video {res.video}" if res.video else ""))
    return 0 if s["stop_reason"] == "completed" else 1


def cmd_sweep(argv) -> int:
    p = _Parser(prog="contourwalk sweep",
                description="Many runs of a scenario over a grid or a seeded random sample of its parameters.")
    p.add_argument("--config", required=True, help="sweep YAML (see contourwalk.sweep)")
    p.add_argument("--out", help="output folder (default: runs/sweeps/<sweep>/)")
    p.add_argument("--workers", type=int, help="local worker processes (default: one per core; 0: in this process)")
    p.add_argument("--scheduler", help="Dask scheduler address (tcp://host:port), or 'local' for a local Dask "
                                       "cluster of --workers processes")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    from .sweep import load_sweep, run_sweep

    sw = load_sweep(a.config)
    res = run_sweep(sw, out_dir=a.out, workers=a.workers, scheduler=a.scheduler, progress=not a.quiet)
    s = res.summary
    reasons = ", ".join(f"{k} {v}" for k, v in sorted(s["stop_reasons"].items()))
    print(f"{s['sweep']}: {s['successes']}/{s['runs_done']} runs succeeded ({reasons}) of {s['runs']}; "
          f"{s['wall_time']:.1f} s wall, {s['runs_per_minute'] or 0:.1f} runs/min on {s['workers']} workers"
          + ("; INTERRUPTED" if s["interrupted"] else ""))
    print(f"  wrote {res.out_dir}/" + ", ".join(s["files"]))
    return 130 if s["interrupted"] else 0


def cmd_compare(argv) -> int:
    p = _Parser(prog="contourwalk compare",
                description="The contouring controller and the velocity-tracking baseline on one scenario.")
    p.add_argument("--config", help="scenario YAML (default: the shipped scenarios/compare.yaml)")
    p.add_argument("--out", help="output folder (default: runs/compare/<scenario>/)")
    p.add_argument("--duration", type=float, help="simulated seconds (overrides the scenario)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    if a.duration is not None and not a.duration > 0:
        return _die(f"--duration: expected a positive number of seconds, got {a.duration}")
    from .compare import run_compare
    from .runner import no_mujoco_log_file

    no_mujoco_log_file()
    rep = run_compare(a.config, out_dir=a.out, duration=a.duration, progress=not a.quiet)
    w = rep["window"]
    for name, r in rep["controllers"].items():
        print(f"{name:>10}: {r['stop_reason']} after {r['sim_time']:.2f} s, {r['steps']} steps; last {w:g} s: "
              f"mean y_h {r.get('contour_error_mean_last', float('nan')) * 1e3:+7.2f} mm, "
              f"mean x_h - s_d {r.get('position_error_mean_last', float('nan')) * 1e3:+7.2f} mm")
    print(f"  wrote {rep['out_dir']}/compare.png, compare.json, contouring/, baseline/")
    return 0 if all(r["stop_reason"] == "completed" for r in rep["controllers"].values()) else 1


def cmd_impact_check(argv) -> int:
    from .impactcheck import main

    return main(argv)


def cmd_gait(argv) -> int:
    p = _Parser(prog="contourwalk gait", description="Gait optimization and checks.")
    p.add_argument("action", choices=("optimize", "check"))
    a, rest = p.parse_known_args(argv)
    from . import gaitopt

    return gaitopt.optimize_main(rest) if a.action == "optimize" else gaitopt.check_main(rest)


COMMANDS = {"run": cmd_run, "sweep": cmd_sweep, "compare": cmd_compare, "impact-check": cmd_impact_check,
            "gait": cmd_gait}


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if argv else 2
    cmd, rest = argv[0], argv[1:]
    if cmd not in COMMANDS:
        return _die(f"unknown command {cmd!r} (expected one of: {', '.join(COMMANDS)})")
    from .errors import ConfigError

    try:
        return int(COMMANDS[cmd](rest) or 0)
    except ConfigError as exc:
        return _die(str(exc))
    except SystemExit as exc:  # argparse: usage errors (status 2, already printed) and --help (0)
        return exc.code if isinstance(exc.code, int) else 2
    except KeyboardInterrupt:
        return _die("interrupted", 130)
    except Exception as exc:  # an internal error: one line, the traceback on request
        if os.environ.get("CONTOURWALK_DEBUG"):
            raise
        return _die(f"internal error: {type(exc).__name__}: {exc} (set CONTOURWALK_DEBUG=1 for the traceback)", 1)


if __name__ == "__main__":
    sys.exit(main())
