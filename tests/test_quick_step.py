"""A quick step after a sideways push (issue 16, controller.quick_step, contourwalk.control.quick_step): while the
hip's lateral capture point lies beyond the stance sole's edge, the step in progress goes on as a slower member of the
gait family (a shorter step at the same hip speed) at the same fraction of its phase; with no push it changes
nothing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from push_set import SET_WITH_CAPTURE_STEP

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.control.quick_step import QuickStep
from contourwalk.control.stepping import X_H2SW, Y_H2SW

SHIPPED = SET_WITH_CAPTURE_STEP  # sweep_ground_push.yaml's set: before controller.edge, capture-step half
OMEGA = 3.77  # 1/s: √(g/z_h) at the gait's hip height


def _sim(duration, push=None, **kw):
    over = {"disturbances": {"push": push}} if push else {}
    return build_simulation(load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, **kw, **over))


FEET = """<mujoco><worldbody>
  <body pos="0 0.078 0"><freejoint/><geom name="foot_L" type="box" size="0.13 0.075 0.01"/></body>
  <body pos="0 -0.078 0"><geom name="foot_R" type="box" size="0.13 0.075 0.01"/></body>
</worldbody></mujoco>"""


def _feet(y_h: float, vy: float):
    """A model with the two sole boxes (centres ±0.078 m, half-width 0.075 m) and data whose free joint (the hip's
    stand-in: QuickStep reads qpos[1], qvel[1]) is at y_h (m), moving at vy (m/s)."""
    m = mujoco.MjModel.from_xml_string(FEET)
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    d.geom_xpos[0, 1], d.geom_xpos[1, 1] = 0.078, -0.078
    d.qpos[1], d.qvel[1] = y_h, vy
    return m, d


def test_the_capture_point_beyond_the_stance_sole():
    """ξ_y = y_h + ẏ_h/ω against the stance sole's edges: outward beyond the outer edge less ``margin``; inward beyond
    the inner edge by more than ``inner`` (the gait's own ξ passes the inner edge, by ≤ 4 mm, in mid-step)."""
    q = QuickStep(omega=OMEGA, margin=0.0, inner=0.1)
    m, d = _feet(0.09, 0.30)  # left stance: ξ = 0.09 + 0.0796 = 0.1696, 1.66 cm beyond the left sole's outer edge
    out, side = q.beyond(m, d, 0)
    assert side == 1.0 and out == pytest.approx(0.09 + 0.30 / OMEGA - 0.078 - 0.075, abs=1e-12)
    assert q.wanted(m, d, 0, 0.4, 3.1) and q.log[-1][:3] == (3.1, 0, 0.4)
    assert not q.wanted(m, d, 0, 0.4, 3.101)  # once per step
    q.new_step()
    assert not q.wanted(m, d, 0, 0.65, 3.2)  # past ``latest`` (0.6)
    # the right stance with ξ at 0.1696: 0.2476 from the right sole's centre, 0.0226 beyond inner edge + inner
    out, side = q.beyond(m, d, 1)
    assert side == -1.0 and out == pytest.approx(0.1696 + 0.078 - 0.075 - 0.1, abs=1e-4)
    m, d = _feet(-0.003, -0.28)  # the gait in mid-step (left stance, ξ -0.077): inside, either way
    assert q.beyond(m, d, 0)[0] < 0.0 and not q.wanted(m, d, 0, 0.5, 3.1)
    # a negative margin: outward from 7 cm inside the outer edge (ξ 0.1: 2.2 cm out of the sole's centre)
    assert QuickStep(omega=OMEGA, margin=-0.07).beyond(*_feet(0.1, 0.0), 0)[0] == pytest.approx(0.1 - 0.078 - 0.005)


def test_the_step_goes_on_as_the_shorter_member_at_the_same_fraction():
    """ContouringController._quicken: the member for ``speed`` (0.3 m/s: 8.7 cm against the 0.45 m/s blend's 13.3),
    the phase at the same fraction of it, the hip where it was; the lateral capture step's offset kept."""
    sim = _sim(3.05, **SHIPPED, controller__quick_step=True)
    sim.run()
    ctrl = sim.ctrl
    step = ctrl.work.step[0]
    f0, x_h = ctrl._theta_fraction(), float(step.theta + step.x_st)
    length0 = ctrl.gait.step_length
    ctrl.stepping.offset[:] = (0.0, 0.02)
    ctrl.stepping._moved = True
    ctrl._quicken(sim.d.time)
    member = ctrl.family.at(0.3)
    assert ctrl.quick.active and ctrl.gait.step_length == pytest.approx(member.step_length, abs=1e-12)
    assert ctrl.gait.step_length < 0.7 * length0
    assert ctrl._theta_fraction() == pytest.approx(f0, abs=1e-12)
    assert float(step.theta + step.x_st) == pytest.approx(x_h, abs=1e-12)
    assert np.allclose(ctrl.stepping.offset, (0.0, 0.02))
    base = ctrl.stepping._base[int(step.stance)]
    rows = [X_H2SW, Y_H2SW]
    assert np.allclose(ctrl.pattern.a[int(step.stance), rows, -2:], base + np.array([[0.0], [0.02]]))


@pytest.mark.parametrize("shipped", [True, False])
def test_without_a_push_it_changes_nothing(shipped):
    """No push: ξ never leaves the stance sole by the margins and no step is quick.  With the shipped set (its
    capture step, the recovery step and the soles' floor run compute in Python already) the run is the run without
    the key bit for bit; alone the key moves compute from the compiled loop to Python, the same compiled functions
    called from there: equal to 1e-12 m."""
    kw = SHIPPED if shipped else {}
    a = _sim(2.0, **kw).run()
    b = _sim(2.0, **kw, controller__quick_step=True)
    assert b.ctrl.quick is not None and b.ctrl.compiled() is None
    b.run()
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    assert b.ctrl.quick.log == []
    n = a.log.n
    if shipped:
        np.testing.assert_array_equal(b.log.qpos[:n], a.log.qpos[:n])
    else:
        np.testing.assert_allclose(b.log.qpos[:n], a.log.qpos[:n], rtol=0.0, atol=1e-12)


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.quick_step.speed"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__quick_step={"speed": 0.0})
    with pytest.raises(ConfigError, match="controller.quick_step.latest"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__quick_step={"latest": 1.5})
    with pytest.raises(ConfigError, match="controller.quick_step.*gait family"):
        _sim(1.0, gait="ground_0.40", controller__quick_step=True)


def test_a_push_towards_the_stance_foot_shortens_the_swing_in_progress():
    """15 N·s left at 3.0 s (towards the left stance foot; the shipped set + the capture step): ξ leaves the left sole
    over its outer edge mid-step, the right swing goes on as the 0.3 m/s member from the same fraction and lands at
    ~3.19 s instead of 3.249 s; the right stance that follows starts at its own member's θ0."""
    push = {"magnitude": 150.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.1}
    plain = _sim(3.3, push, **SHIPPED).run()
    first = next(i.t for i in plain.impacts if i.t > 3.0)
    assert first == pytest.approx(3.249, abs=0.005)
    sim = _sim(3.3, push, **SHIPPED, controller__quick_step=True).run()
    t, stance, fraction, beyond, side = sim.ctrl.quick.log[0]
    assert stance == 0 and side == 1.0 and 0.4 < fraction < 0.6 and 3.05 < t < 3.15 and beyond > 0.0
    quick = next(i.t for i in sim.impacts if i.t > 3.0)
    assert quick < first - 0.04
