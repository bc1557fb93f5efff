"""The PD law's catch-up rate (issue 16, controller.catch_up, contourwalk.control.kernel.pd): beyond
|e| = c Kd / Kp a row is asked for v = -Kd (ė + c sign e), the paper's law with its rate target -(Kp/Kd) e
limited to ±c; below it the paper's law bit for bit."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.config.names import N_OUTPUTS, Output
from contourwalk.control import kernel

BACKWARD_15 = {"magnitude": 150.0, "direction_deg": 180.0, "start": 3.0, "duration": 0.1}  # 15 N·s backward
LEFT_10 = {"magnitude": 100.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.1}  # 10 N·s to the left


class _Rows(NamedTuple):  # (the fields of Work that kernel.pd reads and writes)
    y: np.ndarray
    ydot: np.ndarray
    v: np.ndarray


def _command(c: float) -> kernel.Command:
    z = np.zeros(N_OUTPUTS)
    rate = z.copy()
    rate[Output.X_H] = c
    return kernel.Command(np.full(N_OUTPUTS, 841.0), np.full(N_OUTPUTS, 58.0), z.copy(), z.copy(), rate, z.copy())


@pytest.mark.parametrize("e, edot", [(0.003, 0.2), (-0.0068, -0.5), (0.02, 0.3), (-0.09, 0.1), (-0.09, 0.6)])
def test_the_law_is_the_papers_near_the_target_and_rate_limited_beyond(e, edot):
    """kernel.pd (compiled) and ContouringController.command's mirror of it: with c = 0.1 m/s the threshold is
    c Kd / Kp = 6.9 mm; inside it v = -Kp e - Kd ė exactly, beyond it v = -Kd (ė + c sign e), which asks for no
    acceleration once the error closes at c; the other rows keep the paper's law."""
    rows = _Rows(np.full(N_OUTPUTS, e), np.full(N_OUTPUTS, edot), np.zeros(N_OUTPUTS))
    kernel.pd(_command(0.1), rows)
    paper = -841.0 * e - 58.0 * edot
    limited = -58.0 * (edot + 0.1 * np.sign(e))
    expected = paper if abs(e) <= 0.1 * 58.0 / 841.0 else limited
    assert rows.v[Output.X_H] == expected
    np.testing.assert_array_equal(rows.v[1:], paper)
    assert (abs(e) > 0.0069) == (rows.v[Output.X_H] != paper)
    if abs(e) > 0.0069:  # closing at the limit: no acceleration asked
        rows.ydot[Output.X_H] = -0.1 * np.sign(e)
        kernel.pd(_command(0.1), rows)
        assert rows.v[Output.X_H] == 0.0


def test_the_law_is_continuous_at_the_threshold():
    """At |e| = c Kd / Kp both forms give the same v (to rounding): no jump when the limit takes over."""
    edge = 0.1 * 58.0 / 841.0
    out = []
    for e in (edge * (1 - 1e-9), edge * (1 + 1e-9)):
        rows = _Rows(np.full(N_OUTPUTS, e), np.full(N_OUTPUTS, 0.05), np.zeros(N_OUTPUTS))
        kernel.pd(_command(0.1), rows)
        out.append(rows.v[Output.X_H])
    assert abs(out[0] - out[1]) < 1e-6


def _run(catch_up, push, duration, **extra):
    over = {"disturbances": {"push": push}} if push else {}
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, controller__disturbance_observer=True,
                        controller__catch_up=catch_up, **extra, **over)
    return build_simulation(scn).run()


def test_a_backward_push_that_the_plain_law_overshoots_is_recovered():
    """15 N·s backward at 3.0 s (0.45 m/s, the observer on): the hip nearly stops, x_h - s_d reaches ~9 cm, and
    the paper's law (the CoP at the heel) runs the hip at twice the gait's speed to make it up and falls at a
    touchdown; with a catch-up rate of 0.1 m/s the hip stays within ṡ_d + 0.2 m/s, and 4 s after the push the
    contour and position errors are within 2 mm."""
    plain = _run(False, BACKWARD_15, 7.45)
    assert plain.stop_reason != "completed" and plain.d.time < 4.0
    n = plain.log.n
    assert plain.log.qvel[:n, 0].max() > 0.9  # m/s: the overshoot
    sim = _run({"position": 0.1}, BACKWARD_15, 7.45)
    assert sim.stop_reason == "completed"
    n, t = sim.log.n, sim.log.t[:sim.log.n]
    after = t >= BACKWARD_15["start"]
    assert np.min(sim.log.y[:n][after, Output.X_H]) < -0.05  # m: the push did put the hip centimetres behind
    assert sim.log.qvel[:n][after, 0].max() < 0.45 + 0.2
    late = t >= BACKWARD_15["start"] + 4.0
    assert np.max(np.abs(sim.log.y[:n][late, :2])) <= 2e-3


def test_without_a_push_it_changes_nothing():
    """No push: x_h - s_d stays far inside c Kd / Kp, and the run equals the run without it bit for bit."""
    a, b = _run(False, None, 2.0), _run(True, None, 2.0)
    assert b.ctrl.terms.catch_up[Output.X_H] == 0.1 and not np.any(a.ctrl.terms.catch_up)
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    n = a.log.n
    assert np.abs(b.log.y[:n, Output.X_H]).max() < 0.1 * 58.0 / 841.0
    np.testing.assert_array_equal(b.log.qpos[:n], a.log.qpos[:n])


def test_a_sideways_push_is_brought_back_to_the_line_at_the_contour_rate():
    """10 N·s to the left at 3.0 s (the shipped sweep's settings: the observer, the touchdown ramp): with the
    paper's law on y_h - σ(θ) the hip, 4-8 cm off the line, is pulled back with the CoP at its bound and swings
    across the line step after step until a touchdown diverges (3.54 s); with the contour row's rate limited to
    0.1 m/s (the shipped sweep's) the hip, as far off, comes back and the run is within 2 mm 4 s after the push."""
    ramp = {"controller__touchdown_ramp": True}
    plain = _run({"position": 0.1}, LEFT_10, 7.45, **ramp)
    assert plain.stop_reason != "completed" and plain.d.time < 4.0
    sim = _run({"position": 0.1, "contour": 0.1}, LEFT_10, 7.45, **ramp)
    assert sim.ctrl.terms.catch_up[Output.Y_H] == 0.1
    assert sim.stop_reason == "completed"
    n, t = sim.log.n, sim.log.t[:sim.log.n]
    assert np.max(np.abs(sim.log.y[:n, Output.Y_H])) > 0.05  # m: the push put the hip centimetres off the line
    late = t >= LEFT_10["start"] + 4.0
    assert np.max(np.abs(sim.log.y[:n][late, :2])) <= 2e-3


def test_the_contour_rate_without_a_push_changes_nothing():
    """No push: |y_h - σ(θ)| stays inside c Kd / Kp (6.9 mm at 0.1 m/s) and the run is the run without the
    contour rate, bit for bit."""
    a, b = _run({"position": 0.1}, None, 2.0), _run({"position": 0.1, "contour": 0.1}, None, 2.0)
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    n = a.log.n
    assert np.abs(b.log.y[:n, Output.Y_H]).max() < 0.1 * 58.0 / 841.0
    np.testing.assert_array_equal(b.log.qpos[:n], a.log.qpos[:n])


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.catch_up.position"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__catch_up={"position": -0.1})
    with pytest.raises(ConfigError, match="controller.catch_up"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__catch_up={"speed": 0.1})


def test_the_controllers_python_command_is_the_compiled_law():
    """ContouringController.command (what a subclass's own law starts from) gives kernel.pd's v."""
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=0.1, controller__catch_up={"position": 0.1})
    ctrl = build_simulation(scn).ctrl
    rng = np.random.default_rng(3)
    for _ in range(20):
        rows = _Rows(rng.normal(0, 0.02, N_OUTPUTS), rng.normal(0, 0.3, N_OUTPUTS), np.zeros(N_OUTPUTS))
        kernel.pd(ctrl.terms, rows)
        np.testing.assert_allclose(ctrl.command(0.0, rows.y, rows.ydot), rows.v, rtol=0, atol=1e-12)
