"""The swing sole kept off the stance sole (issue 16, controller.feet_apart, contourwalk.control.feet_apart): the
lateral swing row's reference never closer to the stance foot than a floor, in the world; on the gait it never acts."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import SCENARIO_DIR, load_scenario
from contourwalk.config.errors import ConfigError
from contourwalk.config.names import N_OUTPUTS
from contourwalk.control.feet_apart import ROW, ROW_X, FeetApart, soft_floor
from contourwalk.model.kinematics import SOLE

NV = 4


def test_the_soft_floor_is_c1_and_never_below_zero():
    b = 0.004
    for x in (-b, b):  # h and h′ continuous at both ends of the band
        lo, hi = soft_floor(x - 1e-9, b), soft_floor(x + 1e-9, b)
        assert lo[0] == pytest.approx(hi[0], abs=1e-8) and lo[1] == pytest.approx(hi[1], abs=1e-5)
    xs = np.linspace(-0.02, 0.02, 401)
    h = np.array([soft_floor(x, b)[0] for x in xs])
    assert np.all(h >= 0.0) and np.all(np.diff(h) >= 0.0)
    assert soft_floor(0.01, b) == (0.01, 1.0, 0.0) and soft_floor(-0.01, b) == (0.0, 0.0, 0.0)
    num = (soft_floor(1e-3 + 1e-7, b)[0] - soft_floor(1e-3 - 1e-7, b)[0]) / 2e-7
    assert num == pytest.approx(soft_floor(1e-3, b)[1], rel=1e-6)


def _work(stance: int, p_sw, r, rng, yaw: float = 0.0, p_st=(0.0, 0.0)):
    """Outputs at a made-up state: the swing sole at p_sw = (x, y) (its Jacobian rows, drift and velocity random), the
    swing rows' reference at r (y = p_sw − r), ẏ = J q̇ and ṗ = J_sw q̇ for one q̇; the stance sole at p_st, its foot
    yawed by ``yaw`` (rad).  (wk, data)."""
    qd = rng.normal(size=NV)
    pos, jac, drift, vel = np.zeros((6, 3)), rng.normal(size=(6, 3, NV)), rng.normal(size=(6, 3)), np.zeros((6, 3))
    so = SOLE[1 - stance]
    pos[so, :2], pos[SOLE[stance], :2] = p_sw, p_st
    vel[so] = jac[so] @ qd
    A = rng.normal(size=(6 + N_OUTPUTS, NV))
    y, drift_y = np.zeros(N_OUTPUTS), rng.normal(size=N_OUTPUTS)
    y[ROW_X], y[ROW] = p_sw[0] - r[0], p_sw[1] - r[1]
    kin = SimpleNamespace(position=pos, jacobian=jac, drift=drift, velocity=vel)
    wk = SimpleNamespace(step=[SimpleNamespace(stance=stance)], kinematics=kin, A=A, y=y, ydot=A[6:] @ qd,
                         drift=drift_y, qd=qd)
    xmat = np.zeros((2, 9))
    xmat[stance, [0, 1, 3, 4, 8]] = np.cos(yaw), -np.sin(yaw), np.sin(yaw), np.cos(yaw), 1.0
    return wk, SimpleNamespace(xmat=xmat)


def _across(wk, stance: int, yaw: float) -> float:
    """The reference's distance from the stance sole across the stance foot (m, outward positive)."""
    so, st = SOLE[1 - stance], SOLE[stance]
    p, q = wk.kinematics.position[so], wk.kinematics.position[st]
    r = p[:2] - wk.y[[ROW_X, ROW]]
    s = -1.0 if stance == 0 else 1.0
    return s * (-np.sin(yaw) * (r[0] - q[0]) + np.cos(yaw) * (r[1] - q[1]))


def test_the_row_tracks_the_floor_across_the_stance_foot_where_the_reference_comes_too_close():
    """The right foot swinging (stance 0, the left sole at y = 0.11 m), floor 0.214 m: a reference 0.20 m from the
    stance foot becomes 0.214 m from it, and the row's rate is its Jacobian times q̇ (the chain rule; where h′ = 0 the
    swing sole's own); inside the band between the two; 0.23 m away the rows are untouched; with the stance foot yawed
    by 31 mrad and the reference 0.13 m behind, the distance is across the foot (not the world's y); mirrored for the
    left foot swinging."""
    rng = np.random.default_rng(1)
    fa = FeetApart(floor=0.214, band=0.004, feet=(0, 1))
    wk, data = _work(0, (0.0, 0.11 - 0.195), (0.0, 0.11 - 0.20), rng, p_st=(0.0, 0.11))
    assert fa.engaged(wk, data) and fa.rows(wk, data)
    assert _across(wk, 0, 0.0) == pytest.approx(0.214, abs=1e-12)  # at the floor (h = 0 below the band)
    np.testing.assert_allclose(wk.A[6 + ROW], wk.kinematics.jacobian[SOLE[1], 1])
    assert wk.ydot[ROW] == pytest.approx(wk.A[6 + ROW] @ wk.qd, abs=1e-12)
    assert fa.updates == 1 and fa.steps == 1 and fa.closest == pytest.approx(0.20)
    for x in (0.001, -0.002):  # inside the band: still ẏ = J q̇, and the reference between r and the floor
        wk, data = _work(0, (0.0, 0.11 - 0.21), (0.0, 0.11 - (0.214 + x)), rng, p_st=(0.0, 0.11))
        A0 = wk.A.copy()
        fa.rows(wk, data)
        assert wk.ydot[ROW] == pytest.approx(wk.A[6 + ROW] @ wk.qd, abs=1e-12)
        assert not np.allclose(wk.A[6 + ROW], A0[6 + ROW]) and np.allclose(wk.A[6:6 + ROW], A0[6:6 + ROW])
        assert 0.214 < _across(wk, 0, 0.0) < 0.218 and _across(wk, 0, 0.0) >= 0.214 + x
    wk, data = _work(0, (0.0, 0.11 - 0.23), (0.0, 0.11 - 0.23), rng, p_st=(0.0, 0.11))
    before = (wk.y.copy(), wk.A.copy(), wk.drift.copy(), wk.ydot.copy())
    assert not fa.engaged(wk, data) and not fa.rows(wk, data)
    for a, b in zip(before, (wk.y, wk.A, wk.drift, wk.ydot)):
        np.testing.assert_array_equal(a, b)
    yaw = 0.031  # the reference 0.213 m away across the world's y, 0.13 m behind: 4 mm closer across the foot
    wk, data = _work(0, (-0.13, 0.11 - 0.213), (-0.13, 0.11 - 0.213), rng, yaw=yaw, p_st=(0.0, 0.11))
    assert _across(wk, 0, yaw) < 0.2095 and fa.rows(wk, data)
    assert _across(wk, 0, yaw) == pytest.approx(0.214, abs=1e-12)
    assert wk.ydot[ROW] == pytest.approx(wk.A[6 + ROW] @ wk.qd, abs=1e-12)
    wk, data = _work(1, (0.0, -0.11 + 0.19), (0.0, -0.11 + 0.19), rng, p_st=(0.0, -0.11))  # the left foot swinging
    assert fa.rows(wk, data)
    assert wk.kinematics.position[SOLE[0], 1] - wk.y[ROW] == pytest.approx(-0.11 + 0.214, abs=1e-12)
    assert fa.steps == 2  # (a step: a stance sole 2 cm or more from the last one)


def _run(feet_apart, stepping, push, duration):
    over = {"disturbances": {"push": push}} if push else {}
    scn = load_scenario(SCENARIO_DIR / "ground_push.yaml", duration=duration, controller__stepping=stepping,
                        controller__disturbance_observer=True, controller__catch_up={"position": 0.1, "contour": 0.1},
                        controller__touchdown_ramp=True, controller__recovery=True, controller__feet_apart=feet_apart,
                        **over)
    return build_simulation(scn).run()


def _gap(sim) -> float:
    from contourwalk.analysis.footprints import feet_gap

    n = sim.log.n
    return feet_gap(sim.plant, {"q": sim.log.qpos[:n], "time": sim.log.t[:n]})["feet_gap_min"]


LEFT_8 = {"magnitude": 80.0, "direction_deg": 90.0, "start": 3.0, "duration": 0.1}  # 8 N·s to the left


def test_a_sideways_push_without_stepping_keeps_the_soles_apart():
    """8 N·s to the left at 3.0 s, stepping off (the shipped sweep's other settings): the hip-relative landings put a
    sole 18 mm through the other (the run completes within 2 mm: a success but for the feet); with the floor the
    soles stay apart and 4 s after the push both errors are within 2 mm."""
    plain = _run(False, False, LEFT_8, 7.45)
    assert plain.stop_reason == "completed" and _gap(plain) < -0.01  # m
    sim = _run(True, False, LEFT_8, 7.45)
    assert sim.stop_reason == "completed" and _gap(sim) > 0.002
    assert sim.ctrl.feet_apart.steps >= 1 and sim.ctrl.feet_apart.closest < 0.21  # m: it acted
    n, t = sim.log.n, sim.log.t[:sim.log.n]
    late = t >= LEFT_8["start"] + 4.0
    assert np.max(np.abs(sim.log.y[:n][late, :2])) <= 2e-3


def test_without_a_push_it_never_acts():
    """No push: the reference stays 0.2200 m from the stance foot (the floor's band begins at 0.218 m), the floor
    never acts, and the run is the run without it."""
    a, b = _run(False, False, None, 2.0), _run(True, False, None, 2.0)
    assert b.ctrl.feet_apart.updates == 0
    assert a.stop_reason == b.stop_reason == "completed" and len(a.impacts) == len(b.impacts) >= 5
    n = a.log.n
    np.testing.assert_allclose(b.log.qpos[:n], a.log.qpos[:n], rtol=0, atol=1e-9)


def test_bad_settings_name_the_key():
    with pytest.raises(ConfigError, match="controller.feet_apart.gap"):
        load_scenario(SCENARIO_DIR / "ground_push.yaml", controller__feet_apart={"gap": -0.01})
    with pytest.raises(ConfigError, match="controller.feet_apart"):
        build_simulation(load_scenario(SCENARIO_DIR / "ground_curve.yaml", controller__feet_apart=True))


def test_the_shipped_push_sweep_keeps_the_soles_apart():
    """scenarios/sweep_ground_push.yaml turns the floor on for both halves (stepping off and the capture step), met
    smoothly and over the wide band only after a sideways push (engage 1.0: not on a forward push's sideways wobble)."""
    from contourwalk.app.sweep import load_sweep

    sweep = load_sweep("sweep_ground_push")
    assert sweep.file.set["controller.feet_apart"] == {"smooth": True, "wide": 0.01, "engage": 1.0}
    assert sweep.file.success.feet_gap == 0.0
