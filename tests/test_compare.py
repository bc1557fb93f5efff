"""`contourwalk compare` on the shipped scenarios/compare.yaml: after a lateral and a forward push the
contouring controller returns to the line (y_h = 0) and to s_d(t), while the velocity-tracking
baseline keeps its offsets.

Measured on this scenario (8 s, handmade gait; last 1 s of the run):
  contouring  mean y_h +0.2 mm (|y_h| <= 2.1 mm, the step-to-step sway), mean x_h - s_d -0.3 mm (<= 2.0 mm);
  baseline    mean y_h +12.6 mm (10.2 ... 14.6 mm), mean x_h - s_d -16.0 mm.
The lateral push moves both hips by about 13 mm; the baseline's position error grows by a few mm at
every touchdown (velocity tracking never gives back the position an impact cost) and the forward
push adds little to it (the x_h loop keeps the paper's stiff gains).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from contourwalk.app import cli


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    out = tmp_path_factory.mktemp("compare")
    rc = cli.main(["compare", "--out", str(out), "--quiet"])
    report = json.loads((out / "compare.json").read_text())
    logs = {c: np.load(out / c / "log.npz") for c in ("contouring", "baseline")}
    return rc, out, report, logs


def window(log, t0, t1=None):
    t = log["time"]
    sel = (t >= t0) & (t < (t1 if t1 is not None else t[-1] + 1))
    return log["y"][sel]


def test_both_walk_through_both_pushes(compared):
    rc, out, report, _ = compared
    assert rc == 0
    assert [p["start"] for p in report["pushes"]] == [3.3, 5.1]
    assert np.allclose(report["pushes"][0]["force"], [0, 120, 0], atol=1e-9)  # lateral
    assert np.allclose(report["pushes"][1]["force"], [200, 0, 0], atol=1e-9)  # forward
    for name, r in report["controllers"].items():
        assert r["stop_reason"] == "completed", (name, r["stop_message"])
        assert r["sim_time"] == pytest.approx(8.0)
    assert (out / "compare.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_lateral_push_moves_both_hips(compared):
    _, _, _, logs = compared
    for name, log in logs.items():
        before = window(log, 2.3, 3.3)[:, 1]
        assert abs(before.mean()) < 1e-3, name  # on the line before the push
        assert np.max(np.abs(window(log, 3.3, 4.0)[:, 1])) > 8e-3, name  # pushed off it by centimetres


def test_contouring_returns_to_the_line_and_to_s_d(compared):
    _, _, report, logs = compared
    last = window(logs["contouring"], 7.0)
    assert abs(last[:, 1].mean()) < 1e-3  # measured +0.2 mm
    assert np.max(np.abs(last[:, 1])) < 4e-3  # measured 2.1 mm: the sway of each step
    assert abs(last[:, 0].mean()) < 1e-3  # measured -0.3 mm
    assert np.max(np.abs(last[:, 0])) < 4e-3  # measured 2.0 mm: the dip at each touchdown
    r = report["controllers"]["contouring"]
    assert abs(r["contour_error_mean_last"]) < 1e-3 and abs(r["position_error_mean_last"]) < 1e-3


def test_baseline_keeps_its_offsets(compared):
    _, _, report, logs = compared
    last = window(logs["baseline"], 7.0)
    assert last[:, 1].mean() > 6e-3  # measured +12.6 mm: the lateral offset the push left
    assert np.min(last[:, 1]) > 4e-3  # measured 10.2 mm: off the line the whole time
    assert last[:, 0].mean() < -6e-3  # measured -16.0 mm behind s_d(t)
    r = report["controllers"]["baseline"]
    c = report["controllers"]["contouring"]
    assert abs(r["contour_error_mean_last"]) > 5 * max(abs(c["contour_error_mean_last"]), 1e-3)
    assert abs(r["position_error_mean_last"]) > 5 * max(abs(c["position_error_mean_last"]), 1e-3)


def test_compare_writes_one_video_of_both_runs(tmp_path, capsys):
    """`contourwalk compare --video`: the contouring run, then the baseline's, in one mp4."""
    import os

    import mediapy
    from scenario_files import scenario, write

    from contourwalk.analysis.render import RenderingUnavailable, probe_gl

    if probe_gl() is None and not os.environ.get("CI"):
        pytest.skip(str(RenderingUnavailable("no OpenGL")))
    path = write(tmp_path / "c.yaml", scenario(**{"disturbances.push": None}, duration=0.5,
                                               video={"fps": 10, "width": 160, "height": 120}))
    rc = cli.main(["compare", "--config", str(path), "--out", str(tmp_path / "o"), "--video",
                   str(tmp_path / "both.mp4"), "--camera", "side", "--quiet"])
    assert rc == 0, capsys.readouterr().err
    with mediapy.VideoReader(str(tmp_path / "both.mp4")) as r:
        assert r.num_images == 2 * 5 and r.shape == (120, 160)  # 0.5 s logged (0 ... 0.499 s) at 10 fps: 5 frames, twice
    assert json.loads((tmp_path / "o" / "compare.json").read_text())["video"] == str(tmp_path / "both.mp4")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["both.mp4", "c.yaml", "o"]
