"""The ``contourwalk`` command-line tool: one argparse parser with a subparser per command.

Bad input (a missing or malformed file, an unknown key, a bad value, a bad option) prints one line
``contourwalk: <file>: <key>: <what was expected>`` on stderr and exits with status 2; Ctrl-C exits
with status 130.
"""

from __future__ import annotations

import argparse
import os
import sys

from contourwalk import __version__


def _die(msg: str, code: int = 2) -> int:
    msg = " ".join(line.strip() for line in str(msg).splitlines() if line.strip())  # always one line
    print(f"contourwalk: {msg}", file=sys.stderr)
    return code


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints usage + message)
        prog = self.prog.removeprefix("contourwalk").strip()
        self.exit(2, f"contourwalk: {prog + ': ' if prog else ''}{message}\n")


def _shipped_sweeps() -> str:
    from contourwalk.config.paths import shipped_sweeps

    return ", ".join(f"{name} ({path.name})" for name, path in shipped_sweeps().items())


def _shipped() -> str:
    from contourwalk.config.paths import shipped_scenarios

    return ", ".join(shipped_scenarios())


def _duration(value: float | None) -> float | None:
    """--duration: positive and capped like the file's ``duration`` (ConfigError)."""
    from contourwalk.config.scenario_schema import check_duration

    return check_duration(value)


def _writable_dir(path, option: str) -> None:
    """Refuse, before any simulation, a folder that cannot be made or written (what the test makes, it removes)."""
    import tempfile
    from pathlib import Path

    from contourwalk.config.errors import ConfigError

    p = Path(path)
    made, q = [], p
    while not q.exists() and q != q.parent:
        made.append(q)
        q = q.parent
    try:
        p.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=p).close()
    except OSError as exc:
        raise ConfigError(None, option, f"cannot write to {p}: {exc.strerror or exc}") from None
    finally:
        for d in made:  # deepest first
            try:
                d.rmdir()
            except OSError:
                break


def _video_path(path) -> None:
    from pathlib import Path

    from contourwalk.config.errors import ConfigError

    p = Path(path)
    if p.suffix.lower() != ".mp4":
        raise ConfigError(None, "--video", f"expected a .mp4 file, got {str(p)!r}")
    _writable_dir(p.parent if str(p.parent) else ".", "--video")


# ---------------------------------------------------------------------- commands
def cmd_run(a) -> int:
    from pathlib import Path

    if not a.no_video:
        from contourwalk.analysis.render import configure_gl

        configure_gl()
    _duration(a.duration)
    from contourwalk.app.runner import no_mujoco_log_file, run_scenario
    from contourwalk.app.scenario import default_scenario_path, load_scenario

    no_mujoco_log_file()
    scn = load_scenario(a.config or default_scenario_path())
    out = Path(a.out) if a.out else Path("runs") / scn.name
    _writable_dir(out, "--out")
    video = None if a.no_video else Path(a.video or Path("videos") / f"{scn.name}.mp4")
    if video is not None:
        _video_path(video)
    res = run_scenario(scn, out_dir=out, video=video or False, duration=a.duration, progress=not a.quiet,
                       figures=not a.no_figures, camera=a.camera)
    for line in res.report_lines():
        print(line)
    if res.sim.stop_traceback is not None and _debug(a):  # --debug, CONTOURWALK_DEBUG=1: the whole traceback
        print(res.sim.stop_traceback, file=sys.stderr, end="")
    elif res.sim.stop_traceback is not None:
        print("  (--debug or CONTOURWALK_DEBUG=1 for the traceback)", file=sys.stderr)
    return res.exit_status()


def _debug(a) -> bool:
    return bool(getattr(a, "debug", False) or os.environ.get("CONTOURWALK_DEBUG"))


def cmd_view(a) -> int:
    from contourwalk.app.viewer import view

    def opened():
        print("  viewer open: close the window or press Ctrl-C to stop", file=sys.stderr, flush=True)

    try:
        res = view(config=a.config, log=a.log, duration=_duration(a.duration), on_open=opened)
    except KeyboardInterrupt:  # (a replay: the window is closed on the way out)
        print("view: interrupted", flush=True)
        return 130
    how = {"completed": "ended", "closed": "window closed", "interrupted": "interrupted"}[res.how]
    print(f"view: {res.what}: {how} after {res.seconds:.2f} s", flush=True)
    return res.exit_status()


def cmd_sweep(a) -> int:
    from contourwalk.app.sweep import load_sweep, run_sweep

    sw = load_sweep(a.config)
    if a.out:
        _writable_dir(a.out, "--out")
    res = run_sweep(sw, out_dir=a.out, workers=a.workers, scheduler=a.scheduler, progress=not a.quiet,
                    resume=a.resume)
    s = res.summary
    reasons = ", ".join(f"{k} {v}" for k, v in sorted(s["stop_reasons"].items()))
    resumed = f"; {s['resumed']} kept from results.csv" if s.get("resumed") else ""
    print(f"{s['sweep']}: {s['successes']}/{s['runs_done']} runs succeeded ({reasons}) of {s['runs']}{resumed}; "
          f"{s['wall_time']:.1f} s wall, {s['runs_per_minute'] or 0:.1f} runs/min on {s['workers']} workers"
          + ("; INTERRUPTED" if s["interrupted"] else ""))
    print(f"  wrote {res.out_dir}/" + ", ".join(s["files"]))
    return 130 if s["interrupted"] else 0


def cmd_compare(a) -> int:
    from pathlib import Path

    video = None
    if a.video:
        from contourwalk.analysis.render import configure_gl

        configure_gl()
        video = Path(a.video)
        _video_path(video)
    _duration(a.duration)
    from contourwalk.app.compare import run_compare
    from contourwalk.app.runner import no_mujoco_log_file

    if a.out:
        _writable_dir(a.out, "--out")
    no_mujoco_log_file()
    rep = run_compare(a.config, out_dir=a.out, duration=a.duration, progress=not a.quiet, video=video,
                      camera=a.camera)
    w = rep["window"]
    for name, r in rep["controllers"].items():
        print(f"{name:>10}: {r['stop_reason']} after {r['sim_time']:.2f} s, {r['steps']} steps; last {w:g} s: "
              f"mean y_h {_mm(r.get('contour_error_mean_last'))}, "
              f"mean x_h - s_d {_mm(r.get('position_error_mean_last'))}")
    print(f"  wrote {rep['out_dir']}/compare.png, compare.json, contouring/, baseline/"
          + (f"; video {rep['video']}" if rep.get("video") else ""))
    if any(r["stop_reason"] == "interrupted" for r in rep["controllers"].values()):
        return 130
    return 0 if all(r["stop_reason"] == "completed" for r in rep["controllers"].values()) else 1


def _mm(x) -> str:
    return "n/a" if x is None else f"{x * 1e3:+7.2f} mm"


def cmd_impact_check(a) -> int:
    """``contourwalk impact-check``: the table of MuJoCo's touchdowns against the rigid impact map."""
    from contourwalk.analysis import impactcheck
    from contourwalk.config.errors import ConfigError
    from contourwalk.config.model_params import MIN_TIMESTEP

    timesteps = list(a.timesteps or impactcheck.DEFAULT_TIMESTEPS)
    if a.cases < 1:
        raise ConfigError(None, "--cases", f"expected a positive number of cases, got {a.cases}")
    if any(not (0 < t <= 0.005) for t in timesteps):
        raise ConfigError(None, "--timesteps", f"expected timesteps in (0, 0.005] s, got {timesteps}")
    if any(t < MIN_TIMESTEP for t in timesteps):  # (ModelParams' limit on model.timestep)
        raise ConfigError(None, "--timesteps", f"expected timesteps of at least {MIN_TIMESTEP:g} s, got {timesteps}")
    rep = impactcheck.impact_table(timesteps, a.cases, a.seed, quick=a.quick, defaults_only=a.defaults_only)
    n_rej = sum(rep.rejected.values())
    print(f"{rep.cases} touchdown cases (seed {a.seed}); {n_rej} sampled states rejected by the rigid map's "
          f"assumptions" + (": " + ", ".join(f"{v} {k}" for k, v in sorted(rep.rejected.items()))
                            if rep.rejected else ""))
    print(f"project defaults: timestep {rep.base.timestep * 1e3:g} ms, {rep.default_set.label}\n")
    print(impactcheck.format_table(rep.rows))
    print("\nqvel: ||qvel_MuJoCo - qvel+_analytic|| / ||qvel+_analytic - qvel-|| at the landing foot's "
          "slowest moment; energy: the same in the M-norm;\nimp: force impulse relative error; CoP: "
          "distance of the impulse centres of pressure; steps: onset to slowest moment.")
    dropped = sum(r.dropped for r in rep.rows if r.valid)
    if dropped:
        print(f"{dropped} case runs dropped (no contact, or the assumptions fail at the contact's onset)")
    print(f"({rep.seconds:.1f} s)")
    return 0


def _gait_out(name: str):
    """Where `gait optimize` writes without --out: runs/gaits/NAME.yaml, never over a shipped gait (to replace
    one, say so: --out controllers/gaits/default.yaml)."""
    from pathlib import Path

    out = Path("runs") / "gaits" / f"{name}.yaml"
    _writable_dir(out.parent, "--out")
    return out


def cmd_gait_optimize(a) -> int:
    """``contourwalk gait optimize``: 0 when the result passes the check, 1 naming what it violates."""
    from pathlib import Path

    from contourwalk.gaitopt.check import format_table
    from contourwalk.gaitopt.family import optimize_family, write_family
    from contourwalk.gaitopt.settings import load_settings
    from contourwalk.gaitopt.solve import optimize

    if a.curvature:  # a family over curvature from a straight gait (docs/contours.md)
        from contourwalk.control.gait import Gait, resolve_gait_path
        from contourwalk.gaitopt.curvature import curvature_table, curved_member, write_curvature_family

        base = Gait.load(resolve_gait_path(a.base))
        out = Path(a.out) if a.out else _gait_out("curve")
        members = [curved_member(base, k, progress=None if a.quiet else print) for k in a.curvature]
        names = write_curvature_family(members, out, out.stem)
        bad = []
        for g in members:
            text, failing = curvature_table(g, [g.curvature])
            print(f"member {g.name} (curvature {g.curvature:g} 1/m):")
            print(text)
            bad += [f"curvature {k}" for k in failing]
        print(f"wrote {out} and {len(names)} members")
        if bad:
            print("gait optimize: violated: " + ", ".join(bad), file=sys.stderr)
            return 1
        return 0
    cfg = load_settings(a.config)
    out = Path(a.out) if a.out else _gait_out(cfg.name or "gait")
    if cfg.family:  # members <out stem>_<speed>.yaml beside the family file ``out``
        results = optimize_family(cfg, progress=None if a.quiet else print)
        names = write_family(results, out, cfg.name)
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


def cmd_gait_check(a) -> int:
    """``contourwalk gait check GAIT``: 0 when every residual and margin holds, 1 naming a violated one;
    ``a.file`` a gait file or a shipped gait's name."""
    from contourwalk.gaitopt.check import check_gait_file, format_table

    bad = []
    for report in check_gait_file(a.file, a.config):
        gait = report.gait
        speed = f", made for {gait.speed:g} m/s" if gait.speed is not None else ""
        print(f"gait {gait.name} ({report.path}{speed}): order {gait.order}, theta0 {gait.theta0:.4f} m, "
              f"theta* {gait.theta_end:.4f} m, y_std {gait.y_std:.4f} m")
        print(format_table(report.rows))
        tag = (f" ({gait.speed:g} m/s)" if gait.speed is not None else f" ({gait.curvature:g} 1/m)") \
            if report.of_family else ""
        # a member made for a circle meets Theorem 2 there (its table below), not on the line above
        curved = gait.curvature is not None
        if curved:
            print("(a member for a curvature: the rows A1-A3 and impact.* above are the 9-joint biped's on the line, "
                  "reported; its own, the hip-yaw biped's on its circle, are below)")
        bad += [r.name + tag for r in report.rows
                if not r.ok and not (curved and r.name.startswith(("A1", "A2", "A3", "impact.")))]
        kappas = a.curvature or ([gait.curvature] if gait.curvature is not None else None)
        if kappas:  # the gait walked along circles by the hip-yaw biped (docs/contours.md); a curved member: its own
            from contourwalk.gaitopt.curvature import curvature_table

            text, failing = curvature_table(gait, kappas)
            print("along circles (hip-yaw biped, the gait in the path's frame, left stance landing the right foot):")
            print(text)
            bad += [f"curvature {k}{tag}" for k in failing]
    if bad:
        print(f"gait check: violated: {', '.join(bad)}", file=sys.stderr)
        return 1
    print("gait check: all residuals and margins hold")
    return 0


# ---------------------------------------------------------------------- the parser
def _scenario_help() -> str:
    return f"scenario file, or a shipped scenario by name ({_shipped()}); default: paper"


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="contourwalk", description="Straight-line contouring control of a 3-D biped in MuJoCo.",
                epilog="`contourwalk COMMAND --help` for a command's options; docs/scenario.md for the files' keys.")
    p.add_argument("--version", action="version", version=f"contourwalk {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser, required=True)

    r = sub.add_parser("run", help="run a scenario (default: the paper's, Sec. VI.B)",
                       description="Run a scenario and write runs/<name>/ (summary.json, log.npz, figures) and "
                                   f"videos/<name>.mp4.  Shipped scenarios: {_shipped()}.")
    r.add_argument("--config", metavar="FILE|NAME", help=_scenario_help())
    r.add_argument("--out", metavar="DIR", help="output folder (default: runs/<scenario>/)")
    r.add_argument("--video", metavar="PATH.mp4", help="video path (default: videos/<scenario>.mp4)")
    r.add_argument("--camera", choices=("follow", "side", "ground"),
                   help="video camera: follow, side, or ground (low, the feet on the floor) (default: the "
                        "scenario's video.camera, follow)")
    r.add_argument("--duration", type=float, metavar="S", help="simulated seconds (overrides the scenario)")
    r.add_argument("--no-video", action="store_true", help="do not render a video")
    r.add_argument("--no-figures", action="store_true", help="do not draw the figures")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--debug", action="store_true", help="print the traceback of an exception that ends the run "
                                                        "(also CONTOURWALK_DEBUG=1)")
    r.set_defaults(func=cmd_run)

    c = sub.add_parser("compare", help="the contouring controller against the velocity-tracking baseline",
                       description="Run one scenario with the contouring controller and with the baseline (same "
                                   "pushes); write compare.png, compare.json and both runs.")
    c.add_argument("--config", metavar="FILE|NAME", help="scenario file or shipped name (default: compare)")
    c.add_argument("--out", metavar="DIR", help="output folder (default: runs/compare/<scenario>/)")
    c.add_argument("--duration", type=float, metavar="S", help="simulated seconds (overrides the scenario)")
    c.add_argument("--video", metavar="PATH.mp4", help="also render both runs side by side into this video")
    c.add_argument("--camera", choices=("follow", "side", "ground"), help="video camera (default: the scenario's)")
    c.add_argument("--quiet", action="store_true", help="no progress bar")
    c.set_defaults(func=cmd_compare)

    s = sub.add_parser("sweep", help="many runs of a scenario over a grid or a random sample of its keys",
                       description="Many runs of a scenario over a grid or a seeded random sample of its "
                                   "parameters (docs/robustness.md, scenarios/sweep_push.yaml).  Shipped sweeps: "
                                   f"{_shipped_sweeps()}.  Every point is checked before the first run; each "
                                   "finished run's row is written to results.csv as it finishes.")
    s.add_argument("--config", required=True, metavar="SWEEP.yaml|NAME",
                   help=f"sweep file (docs/scenario.md), or a shipped sweep by name ({_shipped_sweeps()})")
    s.add_argument("--resume", action="store_true", help="keep the finished runs of the output folder's "
                                                         "results.csv and run only the others")
    s.add_argument("--out", metavar="DIR", help="output folder (default: runs/sweeps/<sweep>/)")
    s.add_argument("--workers", type=int, help="local worker processes (default: one per core; 0: in this process)")
    s.add_argument("--scheduler", metavar="ADDRESS", help="Dask scheduler address (tcp://host:port), or 'local' "
                                                          "for a local Dask cluster of --workers processes")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.set_defaults(func=cmd_sweep)

    v = sub.add_parser("view", help="MuJoCo's interactive viewer: a live run or the replay of a log",
                       description="Open mujoco.viewer: a scenario live at real time (--config), or the replay of "
                                   "a run's log.npz with the contour and the s_d marker (--log; it loops).  "
                                   "Closing the window ends it (exit 0), so does Ctrl-C (exit 130).  Needs a "
                                   "display.")
    g = v.add_mutually_exclusive_group()
    g.add_argument("--config", metavar="FILE|NAME", help=_scenario_help())
    g.add_argument("--log", metavar="runs/X/log.npz", help="replay a log")
    v.add_argument("--duration", type=float, metavar="S", help="simulated seconds of a live run, or seconds of "
                                                               "replay (default: the scenario's; a replay loops "
                                                               "until the window is closed)")
    v.set_defaults(func=cmd_view)

    ic = sub.add_parser("impact-check", help="MuJoCo's touchdowns against the rigid impact map",
                        description="Compare MuJoCo's touchdowns with the analytic rigid impact map over timestep x "
                                    "contact parameters (gravity off, no actuation, old stance foot without "
                                    "contact); docs/impact.md.")
    ic.add_argument("--timesteps", type=float, nargs="+", metavar="DT",
                    help="timesteps in s (default: those of docs/impact.md's table)")
    ic.add_argument("--cases", type=int, default=48, help="touchdown cases (default: %(default)s)")
    ic.add_argument("--seed", type=int, default=0, help="seed of the cases (default: %(default)s)")
    ic.add_argument("--quick", action="store_true", help="8 cases, and only the project's and MuJoCo's defaults")
    ic.add_argument("--defaults-only", action="store_true",
                    help="only the project's default contact parameters and timestep")
    ic.set_defaults(func=cmd_impact_check)

    gp = sub.add_parser("gait", help="gait optimization and checks",
                        description="Optimize a gait, or check one (docs/gait.md).")
    gsub = gp.add_subparsers(dest="action", metavar="ACTION", parser_class=_Parser, required=True)
    go = gsub.add_parser("optimize", help="optimize a hybrid-invariant Bezier gait",
                         description="Optimize a Bezier walking pattern (Sec. VI.A) with hybrid invariance (A1-A3); "
                                     "exit 1 when the result violates a constraint.")
    go.add_argument("--out", metavar="FILE", help="gait file to write (default: runs/gaits/NAME.yaml, NAME the "
                                                  "settings' name; a shipped gait is replaced only when named here)")
    go.add_argument("--config", metavar="FILE", help="optimizer settings (default: controllers/gaits/optimize.yaml)")
    go.add_argument("--quiet", action="store_true", help="no progress lines")
    go.add_argument("--curvature", metavar="K", type=float, nargs="+",
                    help="instead: a gait family over curvature (1/m, > 0 turning left) from the gait --from, each "
                         "member re-solved on its circle for the hip-yaw biped (docs/contours.md); --out: the family "
                         "file (default controllers/gaits/curve.yaml)")
    go.add_argument("--from", dest="base", metavar="GAIT", default="default",
                    help="the straight gait a family over curvature starts from (default: default)")
    go.set_defaults(func=cmd_gait_optimize)
    gc = gsub.add_parser("check", help="every residual and margin of a gait",
                         description="Print every residual and margin of a gait; exit 1 naming a violated one.")
    gc.add_argument("file", metavar="GAIT", help="gait file, or a shipped gait by name (default, handmade, ...)")
    gc.add_argument("--config", metavar="FILE", help="bounds to check against (default: "
                                                     "controllers/gaits/optimize.yaml)")
    gc.add_argument("--curvature", metavar="K", type=float, nargs="+",
                    help="also Theorem 2's A1-A3 along circles of these curvatures (1/m, > 0 turning left) by the "
                         "hip-yaw biped (docs/contours.md)")
    gc.set_defaults(func=cmd_gait_check)
    return p


def parse_args(argv) -> argparse.Namespace:
    """The parsed command line (SystemExit(2) with one line on a usage error)."""
    return build_parser().parse_args(argv)


def _show_warnings() -> None:
    """The library's ContourwalkWarnings as one line each on stderr (others as Python shows them)."""
    import warnings

    from contourwalk.config.errors import ContourwalkWarning

    shown = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, ContourwalkWarning):
            print(f"contourwalk: warning: {message}", file=sys.stderr, flush=True)
        else:
            shown(message, category, filename, lineno, file, line)

    warnings.showwarning = show


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    _show_warnings()
    from contourwalk.config.errors import ConfigError

    try:
        a = parse_args([str(x) for x in argv])
        return int(a.func(a) or 0)
    except ConfigError as exc:
        return _die(str(exc))
    except SystemExit as exc:  # argparse: usage errors (status 2, already printed) and --help/--version (0)
        return exc.code if isinstance(exc.code, int) else 2
    except KeyboardInterrupt:
        return _die("interrupted", 130)
    except Exception as exc:  # an internal error: one line, the traceback on request
        if os.environ.get("CONTOURWALK_DEBUG"):
            raise
        return _die(f"internal error: {type(exc).__name__}: {exc} (set CONTOURWALK_DEBUG=1 for the traceback)", 1)


if __name__ == "__main__":
    sys.exit(main())
