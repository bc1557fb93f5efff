"""The rough edges a new user hit (issue 19), each held by a test."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest
from scenario_files import scenario, write

from contourwalk.app import cli

NO_PUSH = {"disturbances.push": {"magnitude": 0.0, "direction_deg": 90.0, "start": 0.1, "duration": 0.1}}


def test_a_controller_that_raises_says_what_and_where(tmp_path, monkeypatch, capsys):
    """1. A ValueError inside the user's command(): its type, message and line reach the terminal; --debug
    prints the traceback; the log and summary are as before."""
    mod = tmp_path / "raising_ctrl.py"
    mod.write_text(textwrap.dedent('''\
        import contourwalk as cw


        class Raising(cw.ContouringController):
            def command(self, t, y, yd):
                if t > 0.01:
                    raise ValueError("my own error")
                return super().command(t, y, yd)
        '''))
    line = 7  # the raise
    monkeypatch.syspath_prepend(str(tmp_path))
    path = write(tmp_path / "s.yaml", scenario(**NO_PUSH, duration=0.2, **{"controller.type": "raising_ctrl:Raising"}))
    out = tmp_path / "o"
    assert cli.main(["run", "--config", str(path), "--out", str(out), "--no-video", "--no-figures", "--quiet"]) == 1
    cap = capsys.readouterr()
    assert f"  controller_error: ValueError: my own error (at {mod}:{line}, in command)" in cap.out
    assert "--debug or CONTOURWALK_DEBUG=1 for the traceback" in cap.err and "Traceback" not in cap.err
    import json

    summary = json.loads((out / "summary.json").read_text())
    assert summary["stop_reason"] == "controller_error" and summary["stop_message"] == "ValueError: my own error"
    assert np.load(out / "log.npz")["time"].shape[0] >= 10
    assert cli.main(["run", "--config", str(path), "--out", str(out), "--no-video", "--no-figures", "--quiet",
                     "--debug"]) == 1
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and f'"{mod}", line {line}' in err
    monkeypatch.setenv("CONTOURWALK_DEBUG", "1")
    assert cli.main(["run", "--config", str(path), "--out", str(out), "--no-video", "--no-figures", "--quiet"]) == 1
    assert "Traceback (most recent call last)" in capsys.readouterr().err


def test_gait_optimize_without_out_never_writes_a_shipped_gait(tmp_path, monkeypatch, capsys):
    """2. Without --out the gait goes to runs/gaits/NAME.yaml (the optimizer itself is replaced by the shipped
    gait here: it takes minutes)."""
    from contourwalk.config.paths import GAIT_DIR
    from contourwalk.control.gait import Gait
    from contourwalk.gaitopt import solve
    from contourwalk.gaitopt.check import Residual

    shipped = (GAIT_DIR / "default.yaml").read_bytes()

    class Result:
        gait = Gait.load(GAIT_DIR / "default.yaml")
        residuals = (Residual("cost", 1.0, "report", True),)

    monkeypatch.setattr(solve, "optimize", lambda cfg, progress=None, **kw: Result())
    monkeypatch.chdir(tmp_path)
    assert cli.main(["gait", "optimize", "--quiet"]) == 0
    name = "default"  # controllers/gaits/optimize.yaml's name:
    assert (tmp_path / "runs" / "gaits" / f"{name}.yaml").exists()
    assert f"wrote runs/gaits/{name}.yaml" in capsys.readouterr().out
    assert (GAIT_DIR / "default.yaml").read_bytes() == shipped


def test_figure_labels_name_what_they_show(tmp_path, monkeypatch):
    """4./5. contour.png labels y_h - sigma with a swaying gait, shows the first steps' path and says what the
    grey lines are; pattern.png's labels name the errors h_c - phi."""
    from contourwalk.analysis import figures

    figs = []
    monkeypatch.setattr(figures, "save_figure", lambda fig, path, dpi=120: figs.append(fig))
    n = 3000
    t = np.arange(n) * 1e-3
    q = np.zeros((n, 18))
    q[:, 0] = np.linspace(0.0, 1.5, n)
    log = {"time": t, "y": np.zeros((n, 11)), "q": q, "s_d": np.zeros((n, 3))}
    figures.contour_figure(log, [0.5, 1.0, 1.5, 2.0], tmp_path / "c.png", sway=True)
    figures.contour_figure(log, [0.5, 1.0, 1.5, 2.0], tmp_path / "c.png", sway=False)
    figures.pattern_figure(log, [0.5], tmp_path / "p.png")
    sway, plain, pattern = figs
    assert "y_h - \\sigma" in sway.axes[1].get_ylabel() and "sigma" not in plain.axes[1].get_ylabel()
    top = sway.axes[0]
    assert top.get_lines()[1].get_xdata().max() <= q[int(1.5 / 1e-3), 0] + 1e-9  # the path up to the 3rd touchdown
    assert "first 3 steps" in top.get_title()
    assert "touchdown" in [txt.get_text() for txt in sway.axes[1].get_legend().get_texts()]
    assert "grey lines: touchdowns" in sway.axes[1].get_title()
    labels = [ax.get_ylabel() for ax in pattern.axes[:7]]
    assert labels[0] == r"$q_9 - \phi_1$ (rad)" and all(r"\phi_" in lb for lb in labels)


def test_designed_pole_is_the_controllers_not_the_scenarios():
    """4. An own law (own command()) prints no designed pole taken from the scenario's gains."""
    import contourwalk as cw

    class Own(cw.ContouringController):
        def command(self, t, y, yd):
            return -1600.0 * y - 80.0 * yd

    res = cw.run("paper", duration=0.3, controller=Own)
    assert res.summary["designed_pole"] is None
    assert "(designed: n/a, the controller's own law)" in res.report_lines()[1]
    res = cw.run("paper", duration=0.3, controller__kp=1600.0, controller__kd=80.0)
    assert res.summary["designed_pole"] == -40.0 and "(designed 40)" in res.report_lines()[1]


def test_a_push_after_the_runs_end_is_an_error_or_a_warning(tmp_path, capsys):
    """6. The file's own duration: one line naming the key, exit 2; a shorter --duration: a warning naming it."""
    late = {"disturbances.push": {"magnitude": 80.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.15}}
    path = write(tmp_path / "late.yaml", scenario(**late, duration=1.0))
    assert cli.main(["run", "--config", str(path), "--no-video", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"contourwalk: {path}: disturbances.push.start: expected a start before the run's end; starts "
                   "at 3 s, at or after the run's end (1 s): it would never act")
    ok = write(tmp_path / "ok.yaml", scenario(**late, duration=4.0))
    assert cli.main(["run", "--config", str(ok), "--no-video", "--no-figures", "--quiet", "--duration", "0.2",
                     "--out", str(tmp_path / "o")]) == 0
    err = capsys.readouterr().err
    assert (f"contourwalk: warning: {ok}: disturbances.push.start: starts at 3 s, at or after the run's end (0.2 s)"
            in err)


@pytest.mark.parametrize("phrase", ["≤ 0.005 mm", "< 0.001 mm", "override `command()`)"])
def test_the_readme_says_what_the_runs_give(phrase):
    """7. The README's figures and descriptions that were wrong."""
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    assert phrase not in readme


def test_the_readmes_controller_object_example_runs():
    """7. The README shows how to build a controller object (plant, gait, s_d); the code runs as written."""
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    section = readme.split("## Your own controller\n", 1)[1].split("\n## ", 1)[0]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    names: dict = {}
    exec(compile(code, "README.md", "exec"), names)  # noqa: S102 - the README's own example, run as written
    res = names["res"]
    assert res.summary["stop_reason"] == "completed" and res.summary["designed_pole"] == -20.0
    assert res.summary["controller"] == "contouring"


def test_the_shipped_ground_gait_passes_its_own_check(capsys):
    """3. `gait check ground` checks each member against the settings the family was made with
    (optimize_ground.yaml: its model, support: contact) and the CoP bound where the optimizer imposes it;
    the finer grid's minimum (9.2 mm at 0.5 m/s) is reported beside."""
    assert cli.main(["gait", "check", "ground"]) == 0
    out = capsys.readouterr().out
    assert "gait check: all residuals and margins hold" in out and "model_hash" not in out
    member = out.split("gait ground_0.50 ")[1].split("\ngait ")[0]
    fine = next(ln for ln in member.splitlines() if ln.startswith("contact.cop_margin_min_fine"))
    assert 0.009 < float(fine.split()[1]) < 0.01 and "report" in fine



def test_a_family_member_checked_alone_passes_with_its_familys_settings(capsys):
    """A member file (`gait check controllers/gaits/ground_0.60.yaml`) is checked against the settings
    its family was made with (optimize_ground.yaml) at its own speed, as within the family; a gait with
    no settings of its own or of a family uses optimize.yaml."""
    from contourwalk.config.paths import GAIT_DIR
    from contourwalk.gaitopt.check import made_with

    assert made_with(GAIT_DIR / "ground_0.60.yaml") == (GAIT_DIR / "optimize_ground.yaml", True)
    assert made_with(GAIT_DIR / "ground.yaml") == (GAIT_DIR / "optimize_ground.yaml", False)
    assert made_with(GAIT_DIR / "default.yaml") == (None, False)
    assert cli.main(["gait", "check", str(GAIT_DIR / "ground_0.60.yaml")]) == 0
    out = capsys.readouterr().out
    assert "gait check: all residuals and margins hold" in out and "model_hash" not in out

def test_the_video_overlay_the_pole_beside_the_line_and_a_ground_camera(biped):
    """8. Each frame says t, s_d and the two tracking errors; the s_d pole stands beside the line (not in
    the robot); the ground camera is low enough to see the feet on the floor."""
    import mujoco

    from contourwalk.analysis import render

    text = render.overlay_text(1.234, 0.5678, (0.00012, -0.00003))
    assert text == "t  1.23 s   s_d  0.57 m   y_h   +0.12 mm   x_h - s_d   -0.03 mm"
    img = np.full((120, 320, 3), 200, np.uint8)
    out = render.draw_overlay(img, text)
    assert out.shape == img.shape and (out[:16, :200] != 200).any() and (out[60:] == 200).all()
    scene = mujoco.MjvScene(biped.model, maxgeom=20)
    render._add_decorations(scene, (-5.0, 5.0), 1.0)
    pole = next(scene.geoms[k] for k in range(scene.ngeom) if scene.geoms[k].type == mujoco.mjtGeom.mjGEOM_CYLINDER)
    assert pole.pos[0] == pytest.approx(1.0) and pole.pos[1] == pytest.approx(render.MARKER_POLE_OFFSET)
    assert render.MARKER_POLE_OFFSET >= 0.4  # beside the hip (on the line within millimetres), past the feet
    cam = render.make_camera(biped.model, "ground")
    assert cam.elevation > -10.0 and render.LOOKAT_Z["ground"] < 0.5
