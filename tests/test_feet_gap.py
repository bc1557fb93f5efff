"""How close the feet come (they do not collide with each other in the model): feet_gap against the foot
boxes' geometry, a sole put through the other, the summary's keys, and a push sweep's success.feet_gap."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import yaml
from scenario_files import write

from contourwalk.analysis.footprints import feet_distance, feet_gap
from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import load_scenario
from contourwalk.app.sweep import load_sweep, run_sweep
from contourwalk.app.sweep_results import ADDED_FIELDS, columns, resume_rows


def one(q):
    return {"q": q[None], "time": np.zeros(1)}


def test_feet_gap_is_the_boxes_distance_and_negative_through_each_other():
    sim = build_simulation(load_scenario("ground_push"), 0.01)
    p, q = sim.plant, sim.d.qpos.copy()
    d = mujoco.MjData(p.model)
    d.qpos[:] = q
    mujoco.mj_kinematics(p.model, d)
    gL, gR = p.foot_geom["L"], p.foot_geom["R"]
    assert np.allclose(d.geom_xmat[[gL, gR]].reshape(2, 3, 3), np.eye(3), atol=0.02)  # flat, not yawed
    inner = abs(d.geom_xpos[gL, 1] - d.geom_xpos[gR, 1]) - p.model.geom_size[gL, 1] - p.model.geom_size[gR, 1]
    gap = feet_gap(p, one(q))
    assert abs(gap["feet_gap_min"] - inner) < 1e-3 and gap["feet_gap_min_time"] == 0.0
    assert gap["feet_gap_min"] > 0.005  # the gait's stance: the inner edges a centimetre apart
    for side, inward in (("L", -1.0), ("R", 1.0)):  # a hip roll that swings the foot under the body
        qq = q.copy()
        qq[p.qadr[f"hip_roll_{side}"]] += inward * 0.05
        assert feet_gap(p, one(qq))["feet_gap_min"] < -0.005
        qq[p.qadr[f"hip_roll_{side}"]] -= inward * 0.25  # far apart: the reach
        assert feet_gap(p, one(qq)) == {"feet_gap_min": 0.1, "feet_gap_min_time": None}
    rows = {"q": np.stack([q, qq, q]), "time": np.array([0.0, 0.001, 0.002])}
    assert feet_gap(p, rows)["feet_gap_min_time"] == 0.0  # the first of the closest rows


def test_a_sweep_counts_feet_through_each_other_as_a_failure(tmp_path):
    from contourwalk.analysis.sweep_plot import _outcome
    from contourwalk.config.sweep_schema import SuccessSection

    def sweep(gap):
        data = {"name": f"gap{gap}", "base": "ground_push", "duration": 0.4,
                "parameters": {"seed": {"values": [1]}},
                "success": {"contour_error": 0.05, "position_error": 0.05, "window": 0.2, "feet_gap": gap}}
        return run_sweep(load_sweep(write(tmp_path / f"s{gap}.yaml", data)), out_dir=tmp_path / f"o{gap}",
                         workers=0, progress=False)

    ok, strict = sweep(0.0), sweep(0.05)  # the feet pass ~1 cm apart: within 0, not within 5 cm
    gap = ok.rows[0]["feet_gap_min"]
    assert 0.005 < gap < 0.05
    assert ok.rows[0]["success"] and not strict.rows[0]["success"]
    assert strict.rows[0]["stop_reason"] == "completed"
    assert _outcome(strict.rows[0], SuccessSection(feet_gap=0.05)) == "feet_overlap"
    assert _outcome(strict.rows[0], SuccessSection()) == "completed"
    header = (tmp_path / "o0.0" / "results.csv").read_text().splitlines()[0].split(",")
    assert "feet_gap_min" in header


def test_resume_reads_a_results_file_without_the_added_columns(tmp_path):
    params = ["seed"]
    old = [c for c in columns(params) if c not in ADDED_FIELDS]
    row = {"index": "0", "seed": "1", "success": "True", "stop_reason": "completed", "sim_time": "0.4",
           "steps": "1", "wall_time": "0.1", "cpu_time": "0.1", "message": ""}
    path = tmp_path / "results.csv"
    path.write_text(",".join(old) + "\n" + ",".join(row.get(c, "0.001") for c in old) + "\n")
    kept = resume_rows(path, params, [{"seed": 1}])
    assert len(kept) == 1 and kept[0]["success"] is True and kept[0]["feet_gap_min"] is None
    path.write_text(",".join(old[:-1]) + "\n")  # another file still refused
    try:
        resume_rows(path, params, [{"seed": 1}])
    except Exception as exc:  # noqa: BLE001
        assert "another sweep" in str(exc)
    else:
        raise AssertionError("a results.csv of other columns was read")


def test_the_shipped_push_sweep_requires_the_feet_apart():
    from contourwalk.config.paths import SCENARIO_DIR

    data = yaml.safe_load((SCENARIO_DIR / "sweep_ground_push.yaml").read_text())
    assert data["success"]["feet_gap"] == 0.0
    assert load_sweep("sweep_ground_push").file.success.feet_gap == 0.0


def test_a_ground_runs_summary_says_how_close_the_feet_came(tmp_path):
    from contourwalk.app.runner import run_scenario

    res = run_scenario(load_scenario("ground_push"), duration=0.5, write=False, progress=False)
    s = res.summary
    assert 0.005 < s["feet_gap_min"] < 0.05 and 0.0 <= s["feet_gap_min_time"] < 0.5
    held = run_scenario(load_scenario("paper"), duration=0.2, write=False, progress=False).summary
    assert "feet_gap_min" not in held  # held support: the feet are not on the ground alone


def test_feet_that_start_through_each_other_are_named_and_the_shipped_ground_scenarios_start_apart():
    """ground_errors' paper errors without its y_h2sw = -contour start the swing sole 5.6 mm into the stance
    sole: build_simulation warns, naming initial.errors; every shipped ground scenario starts with the feet apart."""
    import warnings

    from contourwalk.config.errors import ContourwalkWarning

    with pytest.warns(ContourwalkWarning, match=r"initial\.errors: the feet start 5\.\d mm through each other"):
        build_simulation(load_scenario("ground_errors", initial__errors__y_h2sw=0.0), duration=0.01)
    for name in ("ground", "ground_errors", "ground_curve", "ground_small_foot", "ground_push"):
        with warnings.catch_warnings():
            warnings.simplefilter("error", ContourwalkWarning)
            sim = build_simulation(load_scenario(name), duration=0.01)
        assert feet_distance(sim.plant, sim.d.qpos) > 0.001, name
