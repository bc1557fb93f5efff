"""The guard of the hybrid loop: the paper's switching surface (eq. 3), the sole's vertical speed
the loop and the log use, and the touchdown rule the loop runs."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.config.loop_schema import GuardSection
from contourwalk.hybrid.guard import TouchdownGuard, on_switching_surface, sole_zdot
from contourwalk.model import coords
from contourwalk.model.biped import other


def test_on_switching_surface_truth_table():
    assert on_switching_surface(0.0, -0.1)
    assert on_switching_surface(-0.001, -0.1)  # already below the floor, still falling
    assert not on_switching_surface(0.001, -0.1)
    assert on_switching_surface(0.001, -0.1, tol=0.002)
    assert not on_switching_surface(0.0, 0.0)  # ż_sw < 0 is strict
    assert not on_switching_surface(0.0, 0.1)  # lifting off, not landing


@pytest.mark.parametrize("stance", ["L", "R"])
def test_sole_zdot_is_the_swing_sole_vertical_speed(biped, stance):
    m = biped.model
    d = mujoco.MjData(m)
    rng = np.random.default_rng(5)
    sg = 1.0 if stance == "L" else -1.0
    sw = other(stance)
    foot, sole = biped.foot[sw], biped.sole[sw]
    for z_sw in (0.0, 0.03, 0.08):
        q = coords.inverse_map(biped, 0.1, -sg * 0.15, [0, 0, 0, 0.1, -sg * 0.15, z_sw, 0.76], stance)
        coords.qpos_from_paper(biped, q, stance, data=d)
        d.qvel[:] = coords.qvel_from_paper(biped, d, rng.normal(0, 0.5, 9), stance)
        mujoco.mj_forward(m, d)
        assert abs(d.site_xpos[sole][2] - z_sw) < 1e-12
        zd = float(sole_zdot(d.cvel[foot], d.site_xpos[sole], d.subtree_com[m.body_rootid[foot]]))
        # against the central difference of z_sw along q ⊕ t q̇
        zs = []
        for t in (-1e-6, 1e-6):
            d2 = mujoco.MjData(m)
            d2.qpos[:] = d.qpos
            mujoco.mj_integratePos(m, d2.qpos, d.qvel, t)
            mujoco.mj_kinematics(m, d2)
            zs.append(d2.site_xpos[sole][2])
        assert abs((zs[1] - zs[0]) / 2e-6 - zd) < 1e-8 * max(1.0, abs(zd))
        assert abs(zd) > 1e-3  # the speed is not trivially zero


def guard():
    return TouchdownGuard(GuardSection(touchdown_force=20.0, contact_force_min=1.0, min_step_fraction=0.5,
                                       lift_height=0.002))


FALLING, RISING = -0.2, 0.2


def test_touchdown_needs_lift_off_first():
    g = guard()
    assert not g(0.0, 0.0, 300.0, 0.9, FALLING)  # still on the floor from the last step
    assert not g(0.1, 0.001, 0.0, 0.9, FALLING)  # in the air but below the lift height
    assert not g.lifted
    assert not g(0.2, 0.01, 0.0, 0.9, FALLING)
    assert g.lifted
    assert g(0.3, 0.0, 300.0, 0.9, FALLING)


def test_touchdown_rule():
    g = guard()
    g(0.0, 0.05, 0.0, 0.1, FALLING)  # lifted
    assert not g(0.1, 0.0, 300.0, 0.4, FALLING)  # firm, but before half the step: a scuff
    assert not g(0.2, 0.0, 15.0, 0.8, FALLING)  # past half the step, lighter than 20 N: a scuff
    assert not g(0.3, 0.0, 300.0, 0.8, RISING)  # firm, but the sole moves up
    assert g(0.4, 0.0, 21.0, 0.8, FALLING)  # a landing
    g.new_step()
    g(0.5, 0.05, 0.0, 0.1, FALLING)
    assert not g(0.6, 0.0, 0.9, 1.0, RISING)
    assert g(0.7, 0.0, 1.1, 1.0, RISING)  # past theta*, any contact of 1 N: a gentle, late landing


def test_switching_surface_time_is_noted():
    g = guard()
    g(0.0, 0.05, 0.0, 0.1, FALLING)
    g(0.1, 0.01, 0.0, 0.3, FALLING)
    assert g.surface_time is None
    assert not g(0.2, -0.0001, 0.0, 0.45, FALLING)
    assert g.surface_time == 0.2  # S (eq. 3) reached before any contact force
    g(0.3, -0.0002, 0.0, 0.5, FALLING)
    assert g.surface_time == 0.2  # the first time
    g.new_step()
    assert g.surface_time is None and not g.lifted
    g(0.4, 0.05, 0.0, 0.1, FALLING)
    g(0.5, -0.0001, 0.0, 0.45, RISING)
    assert g.surface_time is None  # below the floor but rising: not S


def test_the_loop_runs_this_guard(biped):
    """The loop's touchdown times are where this rule fires on the logged swing-foot signals."""
    from contourwalk.app.runner import build_simulation
    from contourwalk.app.scenario import default_scenario_path, scenario_from_dict
    from contourwalk.config.yamlio import load_yaml

    data = load_yaml(default_scenario_path())
    data.update(gait="handmade", duration=3.0)
    sim = build_simulation(scenario_from_dict(data, "g.yaml")).run()
    log = sim.log.arrays()
    assert len(sim.impacts) >= 2
    g, found, surface = guard(), [], []
    g.record.settings[0] = sim.guard.record.settings[0]
    gait = sim.ctrl.gait
    for i in range(sim.log.n):
        frac = (log["theta"][i] - gait.theta0) / gait.step_length
        if g(log["t"][i], log["z_sw"][i], log["swing_force"][i], frac, log["zdot_sw"][i]):
            found.append(log["t"][i])
            surface.append(g.surface_time)
            g.new_step()
    assert found == [imp.t for imp in sim.impacts]
    assert surface == [imp.surface_time for imp in sim.impacts]


def test_the_guard_keys_of_a_scenario_are_the_loops_settings():
    """``guard.<key>`` in a scenario (docs/scenario.md) is what the loop's touchdown rule and the landing's
    settling read; a lift-off height the swing sole never reaches leaves the step unended."""
    import contourwalk as cw

    keys = {"touchdown_force": 150.0, "contact_force_min": 2.0, "min_step_fraction": 0.6, "lift_height": 0.003}
    sim = cw.simulation(cw.load("ground_errors", duration=0.7, guard__settle_max=0.01,
                                **{f"guard__{k}": v for k, v in keys.items()}))
    assert {k: float(sim.guard.settings[k]) for k in keys} == keys and sim.scenario.guard.settle_max == 0.01
    assert len(cw.run("ground_errors", duration=0.7).sim.impacts) == 2
    never = cw.run("ground_errors", duration=0.7, guard__lift_height=0.05)
    assert never.summary["stop_reason"] == "completed" and never.sim.impacts == []
