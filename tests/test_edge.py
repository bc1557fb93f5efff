"""The contact QP's CoP bound on the pushed edge of the stance sole after a sideways push (issue 16,
controller.edge, contourwalk.control.edge.EdgeBound): from a force the disturbance observer feels mostly across the
line (|F_y| > |F_x|) until ``hold`` after it, the stance sole's bound on the push's side is ``margin`` inside its
edge (back towards cop_margin as the foot rolls onto that edge, with ``roll``); with no push nothing changes."""

from __future__ import annotations

import numpy as np
import pytest
from push_set import SET_WITH_CAPTURE_STEP

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.control.contact_qp import WrenchConstraint
from contourwalk.control.edge import COP_Y_MAX, COP_Y_MIN, EdgeBound
from contourwalk.model import foot
from contourwalk.model.biped import Biped

SET = SET_WITH_CAPTURE_STEP  # the push sweep's set: without controller.edge, the capture step (tests/push_set.py)


class _Data:
    """What EdgeBound reads of MjData: the feet's rotations (row-major 9)."""

    def __init__(self, biped, roll=0.0):
        self.xmat = np.zeros((biped.model.nbody, 9))
        c, s = np.cos(roll), np.sin(roll)
        self.xmat[:] = [1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c]  # about x by `roll` (the +y side up for roll > 0)


@pytest.fixture(scope="module")
def biped():
    return Biped(load_scenario(SCENARIO_DIR / "ground_push.yaml").model, support="contact")


def _bound(biped, **kw):
    wc = WrenchConstraint(biped, cop_margin=0.01)
    force = np.zeros(biped.nv)
    return wc, force, EdgeBound(wc, force, **kw)


def _cop_row_ok(wc, side, y):
    """Whether a wrench of 400 N with its CoP at y (m, foot axes, about the sole site; x at the sole's centre) keeps
    every CoP bound of the QP's rows for ``side``."""
    cx = foot.sole_center(wc.biped.params, side)[0]
    w = np.array([0.0, 0.0, 400.0, 400.0 * y, -400.0 * cx, 0.0])  # (T_x = y F_z, T_y = -x F_z)
    G, h = wc._G[side]
    return bool(np.all(G[11:15] @ w <= h[11:15] + 1e-9))


def test_without_a_sideways_force_the_rows_are_the_qps_own(biped):
    wc, force, edge = _bound(biped)
    rows = {s: wc._G[s][0].copy() for s in "LR"}
    for t in np.arange(0.0, 1.0, 0.01):
        assert not edge.update(t, "L" if t < 0.5 else "R")
    force[:3] = [40.0, 30.0, 0.0]  # a push along the line (|F_x| > |F_y|): not a sideways one
    assert not edge.update(1.0, "L")
    for s in "LR":
        np.testing.assert_array_equal(wc._G[s][0], rows[s])


def test_a_sideways_push_loosens_the_pushed_edge_of_the_stance_sole_only_until_hold_after_it(biped):
    wc, force, edge = _bound(biped, margin=0.0, hold=0.5)
    p = biped.params
    rows = {s: wc._G[s][0].copy() for s in "LR"}
    y_in = {s: foot.sole_center(p, s)[1] + 0.5 * p.foot_width - 0.005 for s in "LR"}  # 5 mm inside the +y edge
    assert not _cop_row_ok(wc, "L", y_in["L"])  # (the QP's own bound: 1 cm)
    force[:3] = [5.0, 30.0, 0.0]  # to the left (+y)
    assert edge.update(3.0, "L")
    assert _cop_row_ok(wc, "L", y_in["L"]) and not _cop_row_ok(wc, "L", y_in["L"] + 0.006)
    np.testing.assert_array_equal(np.delete(wc._G["L"][0], COP_Y_MAX, 0), np.delete(rows["L"], COP_Y_MAX, 0))
    force[:] = 0.0  # the push is over; the right foot lands: its +y (inner) edge now
    assert edge.update(3.2, "R")
    assert _cop_row_ok(wc, "R", y_in["R"])
    np.testing.assert_array_equal(wc._G["L"][0], rows["L"])
    np.testing.assert_array_equal(wc._G["R"][0][COP_Y_MIN], rows["R"][COP_Y_MIN])
    assert edge.update(3.0 + 0.5 - 1e-6, "R") and not edge.update(3.5, "R")
    for s in "LR":
        np.testing.assert_array_equal(wc._G[s][0], rows[s])
    force[:3] = [0.0, -30.0, 0.0]  # a push to the right (-y): the -y edge
    assert edge.update(4.0, "R")
    np.testing.assert_array_equal(wc._G["R"][0][COP_Y_MIN], foot.cop_rows(p, "R", 0.0)[3])
    np.testing.assert_array_equal(wc._G["R"][0][COP_Y_MAX], rows["R"][COP_Y_MAX])


def test_with_roll_the_bound_goes_back_as_the_foot_rolls_onto_that_edge(biped):
    wc, force, edge = _bound(biped, margin=0.0, hold=2.0, roll=0.01)
    force[:3] = [0.0, 30.0, 0.0]  # to the left: the +y edge; rolling onto it lifts the -y side (roll about x < 0)
    for roll, margin in ((0.0, 0.0), (-0.005, 0.005), (-0.02, 0.01), (0.02, 0.0)):
        assert edge.update(3.0, "L", _Data(biped, roll))
        assert edge.margin_now == pytest.approx(margin)
        np.testing.assert_allclose(wc._G["L"][0][COP_Y_MAX], foot.cop_rows(biped.params, "L", margin)[2])


@pytest.mark.parametrize("edge", [{"margin": 0.0, "roll": None}, True])
def test_without_a_push_the_run_is_the_run_without_it(edge):
    """Unpushed ground_push with the shipped sweep's set (the capture step), 1.2 s, 4 touchdowns: with the key on,
    the log equals the log without it, bit for bit."""
    logs = []
    for e in (False, edge):
        sim = build_simulation(load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=1.2, controller__edge=e,
                                             **SET)).run()
        assert sim.stop_reason == "completed" and len(sim.impacts) >= 4
        logs.append(sim.log)
    assert sim.ctrl.wrench_constraint.edge.active_time == 0.0
    n = logs[0].n
    assert logs[1].n == n
    for name in ("qpos", "qvel", "y", "v"):
        np.testing.assert_array_equal(getattr(logs[0], name)[:n], getattr(logs[1], name)[:n])


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.edge.margin"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__edge={"margin": -0.01}, **SET)
    with pytest.raises(ConfigError, match="controller.edge.roll"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__edge={"roll": 0.0}, **SET)
    with pytest.raises(ConfigError, match="controller.edge.*disturbance_observer"):  # (it would never act)
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__edge=True)
    assert load_scenario(SCENARIO_DIR / "ground_push.yaml").file.controller.edge_law() is None


def test_left_15_at_3_0_towards_the_stance_foot_is_recovered():
    """15 N·s to the left at 3.0 s, the left foot standing (the shipped sweep's set, the capture step: the sweep's
    one left 15 N·s failure): without the key the run falls; with it (margin 0, roll 5 mrad) the left sole's CoP may
    reach its outer edge while the foot stays flat, the run walks on, both errors within 2 mm 4.25-4.45 s after the
    push and the soles never through each other.  The bound held from the push's onset until ~2 s after it."""
    push = {"disturbances": {"push": {"magnitude": 150.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.1}}}
    runs = {}
    for e in (False, True):
        scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=7.45, controller__edge=e, **push, **SET)
        runs[e] = build_simulation(scn).run()
    assert runs[False].stop_reason == "diverged"
    sim = runs[True]
    assert sim.stop_reason == "completed"
    log, n = sim.log, sim.log.n
    window = log.t[:n] >= 7.25
    assert np.max(np.abs(log.y[:n][window, :2])) <= 2e-3
    edge = sim.ctrl.wrench_constraint.edge
    assert edge.side == 1.0 and 2.0 < edge.active_time < 2.3
    from contourwalk.analysis.footprints import feet_gap

    assert feet_gap(sim.plant, {"q": log.qpos[:n], "time": log.t[:n]})["feet_gap_min"] >= 0.0


def test_the_shipped_push_sweep_runs_with_it():
    """scenarios/sweep_ground_push.yaml turns the bound on for both halves (stepping off and the capture step)."""
    from contourwalk.app.sweep import load_sweep

    sweep = load_sweep("sweep_ground_push")
    assert sweep.file.set["controller.edge"] is True
    assert sweep.file.success.feet_gap == 0.0
