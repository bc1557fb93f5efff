"""The landing after a floor step, planned two steps ahead (issue 16, controller.two_step,
contourwalk.control.two_step): in a stance whose foot landed at the soles' floor with the capture point beyond its
inner edge, the swing foot lands beyond the capture point by what its own stance needs to bring ξ back inside the
floor landing after it; with no push it changes nothing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from push_set import SET_WITH_CAPTURE_STEP

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.control.two_step import TwoStep, lip_rate

SHIPPED = SET_WITH_CAPTURE_STEP | {"controller__edge": True}  # sweep_ground_push.yaml's set:, capture-step half
OMEGA = 3.77  # 1/s: √(g/z_h) at the gait's hip height
FEET = """<mujoco><worldbody>
  <body pos="0 0.078 0"><freejoint/><geom name="foot_L" type="box" size="0.13 0.075 0.01"/></body>
  <body pos="0 -0.078 0"><geom name="foot_R" type="box" size="0.13 0.075 0.01"/></body>
</worldbody></mujoco>"""


def _sim(duration, push=None, **kw):
    over = {"disturbances": {"push": push}} if push else {}
    return build_simulation(load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, **kw, **over))


WORLD = """<mujoco><worldbody>
  <geom name="foot_L" type="box" pos="0 0.078 0" size="0.13 0.075 0.01"/>
  <geom name="foot_R" type="box" pos="0 -0.078 0" size="0.13 0.075 0.01"/>
  <body pos="0 0 0.7"><freejoint/><geom type="sphere" size="0.05"/></body>
</worldbody></mujoco>"""


def _state(y: float, vy: float):
    """The two soles (centres ±0.078 m, half-width 0.075 m, in the world body: no mass) and one free body, the CoM, at
    y (m) moving at vy (m/s)."""
    m = mujoco.MjModel.from_xml_string(WORLD)
    d = mujoco.MjData(m)
    d.qpos[1], d.qvel[1] = y, vy
    mujoco.mj_forward(m, d)
    return m, d


def _plan(**kw):
    return TwoStep(omega=OMEGA, step_time=0.295, y_std=0.11, inset=0.03, gap=0.08, **kw)


def test_the_lip_rate_is_the_pendulum_integrated():
    """lip_rate: ẏ(τ)/ω of ÿ = ω² (y − p), p the sole's point nearest ξ, against the pendulum integrated in 0.1 ms steps."""
    for y, v, c in ((-0.05, -0.3, 0.078), (-0.2, -0.6, -0.3), (0.0, 0.1, 0.078)):
        xi = y + v / OMEGA
        p = c + np.clip(xi - c, -0.065, 0.065)
        yy, vv = y, v
        for _ in range(2000):  # 0.2 s
            vv += OMEGA**2 * (yy - p) * 1e-4
            yy += vv * 1e-4
        assert lip_rate(y, v, c, 0.065, OMEGA, 0.2) == pytest.approx(vv / OMEGA, abs=2e-4)


def test_it_arms_at_a_floor_step_only():
    """Left stance (its inner edge at y = 0.003): ξ 0.133 m beyond it with the contour row's capture offset 0.12 m
    towards the right foot arms the plan; not at the touchdown's own update, not past ``latest``, not with ξ within
    ``inner`` or a small contour offset (a touchdown's transient), and once armed the target is the formula's."""
    m, d = _state(-0.05, -0.3)  # ξ = -0.05 - 0.0796 = -0.1296
    plan = _plan()
    plan.new_step()
    plan.update(m, d, 0, 0.0, 3.52, -0.12)  # the touchdown's update (the old step's phase): skipped
    assert not plan.armed
    plan.update(m, d, 0, 0.01, 3.521, -0.12)
    beyond = 0.078 - (-0.05 - 0.3 / OMEGA) - 0.075
    assert plan.armed and plan.log == [(3.521, 0, 0.01, pytest.approx(beyond, abs=1e-9))]
    d_plan = (0.08 + 0.02) * np.exp(-OMEGA * 0.295)
    want = lip_rate(-0.05, -0.3, 0.078, 0.065, OMEGA, 0.99 * 0.295) + 0.0 - (d_plan + 0.03 - 0.11)
    assert plan.target == pytest.approx(want, abs=1e-9) and plan.target < -0.1
    for fraction, e_xi, y in ((0.01, -0.05, -0.05), (0.01, -0.12, 0.03), (0.2, -0.12, -0.05)):
        plan.new_step()
        m, d = _state(y, -0.3)
        plan.update(m, d, 0, 0.0, 3.0, e_xi)
        plan.update(m, d, 0, fraction, 3.001, e_xi)
        assert not plan.armed and plan.target is None, (fraction, e_xi, y)
    plan.new_step()  # the right stance, mirrored: ξ 0.133 m beyond its inner edge towards +y
    m, d = _state(0.05, 0.3)
    plan.update(m, d, 1, 0.0, 3.0, 0.12)
    plan.update(m, d, 1, 0.01, 3.001, 0.12)
    assert plan.armed and plan.target > 0.1


def test_the_offset_is_the_further_out_limited():
    """combine: the capture step's offset where further out than the plan's, at most ``max_step``; the first value at
    once, then at most ``speed``."""
    plan = _plan(max_step=0.15, speed=1.0)
    assert plan.combine(-0.03, -1.0, 3.0) == -0.03  # not armed: the capture step's
    plan.armed, plan.target = True, -0.12
    assert plan.combine(-0.03, -1.0, 3.0) == pytest.approx(-0.12)  # at once
    assert plan.combine(-0.14, -1.0, 3.001) == pytest.approx(-0.121)  # the capture step further out, 1 m/s
    plan.target = -0.3
    assert plan.combine(-0.03, -1.0, 3.1) == pytest.approx(-0.15)  # max_step
    plan.target = 0.0
    assert plan.combine(0.0, -1.0, 3.105) == pytest.approx(-0.145)  # back in at 1 m/s


@pytest.mark.parametrize("pushed", [False, True])
def test_without_a_floor_step_it_changes_nothing(pushed):
    """No push, or a 10 N·s forward push: no stance starts with ξ beyond its inner edge; the run is the run without the
    key bit for bit (the shipped set runs compute in Python already)."""
    push = {"magnitude": 100.0, "direction_deg": 0.0, "start": 1.5, "duration": 0.1} if pushed else None
    a = _sim(2.5, push, **SHIPPED).run()
    b = _sim(2.5, push, **SHIPPED, controller__two_step=True).run()
    assert b.ctrl.stepping.lateral.two_step is not None and b.ctrl.stepping.lateral.two_step.log == []
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) >= 6
    np.testing.assert_array_equal(b.log.qpos[: b.log.n], a.log.qpos[: a.log.n])


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.two_step.max_step"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__two_step={"max_step": 0.0})
    with pytest.raises(ConfigError, match="controller.two_step.freeze"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__two_step={"freeze": 1.5})
    sim = _sim(0.1, controller__two_step=True)  # without the lateral capture step: nothing to plan
    assert sim.ctrl.stepping is None


def _landings(sim):
    """(stance, t, the ended step's lateral offset, m) at each touchdown of ``sim``, run."""
    out, ctrl, set_stance = [], sim.ctrl, sim.ctrl.set_stance

    def landing(stance, x_st, y_st, t):
        out.append((stance, t, float(ctrl.stepping.offset[1])))
        set_stance(stance, x_st, y_st, t)

    ctrl.set_stance = landing
    sim.run()
    return out


def test_after_a_right_push_the_landing_after_the_floor_step_goes_wide():
    """15 N·s to the right at 3.24 s (the shipped set, no re-based swing rows): the left foot lands at the floor at
    ~3.52 s with ξ beyond its inner edge; the plan arms there and the right swing's lateral offset at its landing is
    the plan's, at max_step (0.15 m outward), where the capture step alone gets to 0.133 m."""
    push = {"magnitude": 150.0, "direction_deg": 270.0, "start": 3.24, "duration": 0.1}
    plain = _landings(_sim(3.85, push, **SHIPPED))
    sim = _sim(3.85, push, **SHIPPED, controller__two_step=True)
    planned = _landings(sim)
    assert sim.stop_reason == "completed"
    t, stance, fraction, beyond = sim.ctrl.stepping.lateral.two_step.log[0]
    assert stance == 0 and 3.5 < t < 3.56 and fraction <= 0.1 and beyond > 0.1
    a, b = (next(o for o in out if o[1] > 3.6) for out in (plain, planned))
    assert a[0] == b[0] == "R" and abs(a[1] - b[1]) < 0.02
    assert b[2] < a[2] - 0.01 and b[2] == pytest.approx(-0.15, abs=0.005), (a, b)


def test_summary_counts_the_re_bases_and_the_planned_landings():
    """summary.json (README): after right 15 N·s at 3.24 s with the sweep's right-push levers, `rebase_fires` >= 1
    with `rebase_error_max` > 0.1 m (the wide step's swing row) and `two_step_steps` >= 1 (the floor step at ~3.52 s);
    unpushed, both are 0."""
    from contourwalk.app.runner import run_scenario

    levers = {"controller__rebase": True, "controller__two_step": True,
              "controller__feet_apart": {"smooth": True, "wide": 0.01, "engage": 1.0}}
    push = {"magnitude": 150.0, "direction_deg": 270.0, "start": 3.24, "duration": 0.1}
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=3.85, **(SHIPPED | levers),
                        disturbances={"push": push})
    s = run_scenario(scn, video=False, figures=False, log=False, write=False, progress=False).summary
    assert s["rebase_fires"] >= 1 and s["rebase_error_max"] > 0.1 and s["two_step_steps"] >= 1, s
    calm = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=1.0, **(SHIPPED | levers))
    s = run_scenario(calm, video=False, figures=False, log=False, write=False, progress=False).summary
    assert s["rebase_fires"] == 0 and s["rebase_error_max"] is None and s["two_step_steps"] == 0, s
