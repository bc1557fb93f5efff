"""The position row's catch-up rate by the error's sign (issue 16, controller.catch_up.ahead, kernel.pd): while
the hip is ahead of s_d (x_h - s_d > 0, after a forward push) the row closes its error at ``ahead`` instead of
``position``; behind it (after a backward push) at ``position``, as before."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.config.names import N_OUTPUTS, Output
from contourwalk.control import kernel

FORWARD_15 = {"magnitude": 150.0, "direction_deg": 0.0, "start": 3.06, "duration": 0.1}  # 15 N·s forward
SHIPPED = {"controller__disturbance_observer": True, "controller__touchdown_ramp": True, "controller__recovery": True,
           "controller__feet_apart": True, "controller__ankle_slew": True}  # sweep_ground_push.yaml's set: (catch_up aside)


class _Rows(NamedTuple):  # (the fields of Work that kernel.pd reads and writes)
    y: np.ndarray
    ydot: np.ndarray
    v: np.ndarray


def _command(position: float, ahead: float) -> kernel.Command:
    z = np.zeros(N_OUTPUTS)
    rate, rate_ahead = z.copy(), z.copy()
    rate[Output.X_H], rate_ahead[Output.X_H] = position, ahead
    return kernel.Command(np.full(N_OUTPUTS, 841.0), np.full(N_OUTPUTS, 58.0), z.copy(), z.copy(), rate, rate_ahead)


@pytest.mark.parametrize("e, edot", [(0.02, 0.3), (-0.02, 0.3), (0.003, 0.2), (0.0045, -0.1), (-0.09, 0.6)])
def test_ahead_the_rate_is_aheads_behind_it_is_positions(e, edot):
    """kernel.pd (compiled) and ContouringController.command's mirror: position 0.1, ahead 0.05 m/s.  For e > 0 the
    threshold is 0.05 Kd / Kp = 3.4 mm and beyond it v = -Kd (ė + 0.05); for e < 0 the position row's law with
    0.1 m/s (6.9 mm); inside the thresholds the paper's law; the other rows the paper's law."""
    from contourwalk.controllers.contouring import ContouringController

    rows = _Rows(np.full(N_OUTPUTS, e), np.full(N_OUTPUTS, edot), np.zeros(N_OUTPUTS))
    kernel.pd(_command(0.1, 0.05), rows)
    c = 0.05 if e > 0 else 0.1
    paper = -841.0 * e - 58.0 * edot
    expected = paper if abs(e) <= c * 58.0 / 841.0 else -58.0 * (edot + c * np.sign(e))
    assert rows.v[Output.X_H] == expected
    np.testing.assert_array_equal(rows.v[1:], paper)
    assert (e > 0.0035 or e < -0.0069) == (rows.v[Output.X_H] != paper)
    mirror = ContouringController.__new__(ContouringController)
    mirror.terms = _command(0.1, 0.05)
    v = mirror.command(0.0, np.full(N_OUTPUTS, e), np.full(N_OUTPUTS, edot))
    assert v[Output.X_H] == pytest.approx(expected, abs=1e-12)
    # without ahead (0): the position rate on both signs, as before
    rows0 = _Rows(np.full(N_OUTPUTS, e), np.full(N_OUTPUTS, edot), np.zeros(N_OUTPUTS))
    kernel.pd(_command(0.1, 0.0), rows0)
    expected0 = paper if abs(e) <= 0.1 * 58.0 / 841.0 else -58.0 * (edot + 0.1 * np.sign(e))
    assert rows0.v[Output.X_H] == expected0


def _run(catch_up, push, duration, **over):
    extra = {"disturbances": {"push": push}} if push else {}
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, controller__catch_up=catch_up,
                        **SHIPPED, **extra, **over)
    return build_simulation(scn).run()


def test_without_a_push_it_changes_nothing():
    """No push: x_h - s_d stays far inside 3.4 mm, and the run equals the run without ``ahead`` bit for bit."""
    a = _run({"position": 0.1, "contour": 0.1}, None, 2.0)
    b = _run({"position": 0.1, "contour": 0.1, "ahead": 0.05}, None, 2.0)
    assert b.ctrl.terms.catch_up_ahead[Output.X_H] == 0.05 and not np.any(a.ctrl.terms.catch_up_ahead)
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    n = a.log.n
    assert np.abs(b.log.y[:n, Output.X_H]).max() < 0.05 * 58.0 / 841.0
    np.testing.assert_array_equal(b.log.qpos[:n], a.log.qpos[:n])


def test_a_forward_push_is_braked_over_more_steps_and_recovered():
    """15 N·s forward at 3.06 s, the shipped sweep's set (observer, ramp, recovery, feet_apart, ankle_slew),
    stepping off: with the position rate 0.1 m/s on both signs the hip, 0.4-0.6 m/s fast after the push, is asked
    back to ṡ_d - 0.1 and the run falls after the push's second touchdown; with 0.05 m/s while ahead the braking
    asked below the gait's speed is halved, the run walks on and 4 s after the push both errors are within 2 mm and
    the soles never passed through each other."""
    plain = _run({"position": 0.1, "contour": 0.1}, FORWARD_15, 7.45)
    assert plain.stop_reason != "completed" and plain.d.time < 4.0
    sim = _run({"position": 0.1, "contour": 0.1, "ahead": 0.05}, FORWARD_15, 7.45)
    assert sim.stop_reason == "completed"
    n, t = sim.log.n, sim.log.t[:sim.log.n]
    after = t >= FORWARD_15["start"]
    assert np.max(sim.log.y[:n][after, Output.X_H]) > 0.05  # m: the push did put the hip centimetres ahead
    late = t >= FORWARD_15["start"] + 4.0
    assert np.max(np.abs(sim.log.y[:n][late, :2])) <= 2e-3
    from contourwalk.analysis.footprints import feet_gap
    from contourwalk.app.runner import log_arrays

    assert feet_gap(sim.plant, log_arrays(sim))["feet_gap_min"] >= 0.0


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.catch_up.ahead"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__catch_up={"ahead": -0.05})
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__catch_up={"position": 0.1})
    assert scn.file.controller.catch_up_law().ahead is None


def test_the_shipped_push_sweep_runs_with_it():
    """scenarios/sweep_ground_push.yaml closes x_h - s_d at 0.05 m/s while the hip is ahead, 0.1 behind (both halves)."""
    from contourwalk.app.sweep import load_sweep

    sweep = load_sweep("sweep_ground_push")
    assert sweep.file.set["controller.catch_up"] == {"position": 0.1, "contour": 0.1, "ahead": 0.05}
    assert sweep.file.success.feet_gap == 0.0
