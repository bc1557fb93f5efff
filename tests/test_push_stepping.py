"""Stepping to recover (issue 16): the capture-point law moves the swing foot's landing point after a push
that the contact QP alone cannot absorb, and does nothing without one."""

from __future__ import annotations

import numpy as np

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario

PUSH = {"magnitude": 80.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.1}  # 8 N·s to the left


def _run(stepping: bool | dict, push: dict | None, duration: float):
    over = {"disturbances": {"push": push}} if push else {}
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, controller__stepping=stepping, **over)
    return build_simulation(scn).run()


def test_stepping_recovers_a_lateral_push_that_falls_without_it():
    """8 N·s to the left at 0.45 m/s (no observer): without stepping the robot falls within 0.6 s; with it
    (a 5 mm deadband: the default 8 cm leaves this push to the ankle) the next steps land wider and the
    contour and position errors are back within 2 mm 4 s after the push."""
    plain = _run(False, PUSH, 7.2)
    assert plain.stop_reason != "completed" and plain.d.time < 4.0
    sim = _run({"deadband": 0.005}, PUSH, 7.2)
    assert sim.stop_reason == "completed"
    st = sim.ctrl.stepping
    assert st.steps >= 2 and st.largest[1] > 0.02  # m: steps moved sideways, by centimetres
    n, t = sim.log.n, sim.log.t[:sim.log.n]
    late = t >= PUSH["start"] + 4.0
    assert np.max(np.abs(sim.log.y[:n][late, :2])) <= 2e-3


def test_without_a_push_the_stepping_law_changes_nothing():
    """No push: the capture point's error stays inside the deadband, no landing moves, and the run equals
    the run without stepping (the same compiled functions, called from Python) to rounding."""
    a, b = _run(False, None, 2.0), _run(True, None, 2.0)
    assert b.ctrl.stepping.steps == 0 and not np.any(b.ctrl.stepping.largest)
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    n = a.log.n
    np.testing.assert_allclose(b.log.qpos[:n], a.log.qpos[:n], rtol=0, atol=1e-9)


def test_after_a_moved_landing_the_phase_goes_on_from_theta0():
    """A landing that stepping moved by Δ_x puts the new stance foot Δ_x from where the gait's landing would be;
    the new step's phase θ = x_h - x_st still starts at θ0 (x_st taken at the gait's landing point), as after
    the unmoved landings, not at θ0 - Δ_x (which starts the whole pattern Δ_x along: the new swing foot asked
    to be centimetres up at once)."""
    push = {"magnitude": 100.0, "direction_deg": 180.0, "start": 3.0, "duration": 0.1}  # 10 N·s backward
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=3.5, controller__stepping={"deadband": 0.02},
                        disturbances={"push": push})
    sim = build_simulation(scn)
    ctrl, seen = sim.ctrl, []
    set_stance = ctrl.set_stance

    def spy(stance, x_st, y_st, t):
        moved = float(ctrl.stepping.offset[0])
        set_stance(stance, x_st, y_st, t)
        seen.append((t, moved, ctrl.pattern.theta0))

    ctrl.set_stance = spy
    sim.run()
    t, theta = sim.log.t[:sim.log.n], sim.log.arrays()["theta"][:sim.log.n]
    starts = [(float(theta[np.searchsorted(t, ts)]) - theta0, moved) for ts, moved, theta0 in seen
              if np.searchsorted(t, ts) < sim.log.n]
    moved = [(d, m) for d, m in starts if abs(m) > 0.01]
    still = [d for d, m in starts if m == 0.0]
    assert moved and still  # landings moved by centimetres, and unmoved ones
    spread = max(abs(d) for d in still)
    for d, m in moved:  # θ⁺ - θ0 a few mm (the landing is not exactly at the moved target), not -Δ_x
        assert abs(d) <= spread + 0.25 * abs(m) and abs(d) < 0.3 * abs(d - m), (d, m, spread)


def test_the_push_boundary_is_the_largest_impulse_every_push_time_survives(tmp_path):
    from contourwalk.analysis.push_boundary import boundary, figures

    rows = []
    for mag, ok in ((20, (True, True)), (40, (True, True)), (60, (True, False)), (80, (True, True))):
        for start, s in zip((3.0, 3.1), ok):
            rows.append({"controller.stepping": "True", "disturbances.push.direction_deg": "90",
                         "disturbances.push.start": str(start), "disturbances.push.magnitude": str(mag),
                         "success": str(s)})
    assert boundary(rows) == {("True", 90.0): 4.0}  # N·s: 60 N fails at one time, so 80 N does not count
    assert [p.name for p in figures(rows, tmp_path)] == ["success_90.png"]


def test_the_push_boundary_command_writes_its_figures_when_its_output_is_cut_short(tmp_path):
    """``python -m contourwalk.app.push_boundary results.csv | head -1``: no traceback, exit 0, figures written."""
    import csv
    import subprocess
    import sys

    fields = ["controller.stepping", "disturbances.push.direction_deg", "disturbances.push.start",
              "disturbances.push.magnitude", "success"]
    with open(tmp_path / "results.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(fields)
        for d in (0, 90):
            w.writerows([["False", d, 3.0, 20, "True"], ["False", d, 3.0, 40, "False"]])
    p = subprocess.Popen([sys.executable, "-m", "contourwalk.app.push_boundary", str(tmp_path / "results.csv")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    p.stdout.readline()
    p.stdout.close()  # as `head -1` does
    err = p.stderr.read().decode()
    assert p.wait(timeout=120) == 0 and "Traceback" not in err, err
    assert sorted(q.name for q in tmp_path.glob("*.png")) == ["success_0.png", "success_90.png"]


def test_the_push_figures_mark_runs_whose_feet_passed_through_each_other():
    from contourwalk.analysis.push_boundary import outcome

    row = {"success": "False", "stop_reason": "completed", "feet_gap_min": "-0.012"}
    assert outcome(row) == "feet through each other"
    assert outcome({**row, "feet_gap_min": "0.004"}) == "fails"  # errors beyond the bounds
    assert outcome({**row, "stop_reason": "diverged"}) == "fails"
    assert outcome({**row, "feet_gap_min": ""}) == "fails" and outcome({"success": "True"}) == "success"
