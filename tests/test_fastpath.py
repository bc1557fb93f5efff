"""The fast paths of the control loop against their reference implementations.

* the controller (contourwalk.fastpath) against Kinematics + OutputFunction + StanceSolver:
  u, y, ẏ, v, J, drift, q̈, the predicted wrench, the phase and cond([J_st; J_y]) on seeded states,
  for both stances, the contouring controller and the baseline (its own command);
* Support.measure_fast against Support.measure, the loop's ż_sw against Kinematics, and the
  one-call fault pre-test against the detailed fault checks;
* a closed-loop run with the fast controller against the same run with the reference one.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from contourwalk.controllers import make as make_controller
from test_outputs import random_states

from contourwalk.errors import SimulationFault
from contourwalk.gait import GAIT_DIR, Gait
from contourwalk.impact import switching_surface
from contourwalk.kinematics import Kinematics
from contourwalk.model import Biped
from contourwalk.runner import build_simulation
from contourwalk.scenario import default_scenario_path, scenario_from_dict
from contourwalk.trajectory import PaperTrajectory
from contourwalk.yamlio import load_yaml

RTOL = 1e-9


@pytest.fixture(scope="module")
def biped():
    return Biped()


@pytest.fixture(scope="module")
def gait():
    return Gait.load(GAIT_DIR / "handmade.yaml")


def close(a, b, what):
    a, b = np.asarray(a, float), np.asarray(b, float)
    err = np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))
    assert err <= RTOL, f"{what}: relative difference {err:.2e}"


@pytest.mark.parametrize("kind", ["contouring", "baseline"])
def test_fast_controller_equals_reference_on_seeded_states(biped, gait, kind):
    s_d = PaperTrajectory()
    fast = make_controller(kind, biped, gait, s_d, check_condition_every=1)
    ref = make_controller(kind, biped, gait, s_d, check_condition_every=1, reference=True)
    assert not fast.reference and ref.reference
    d = mujoco.MjData(biped.model)
    rng = np.random.default_rng(7)
    for k, (stance, qpos, qvel) in enumerate(random_states(biped, 12, seed=11)):
        d.qpos[:], d.qvel[:] = qpos, qvel
        mujoco.mj_forward(biped.model, d)
        # theta = x_h - x_st over and beyond the step (-0.091 .. 0.159 m): phi continued past its ends
        x_st = float(d.site_xpos[biped.site_hip][0]) - rng.uniform(-0.15, 0.25)
        y_st = float(d.site_xpos[biped.sole[stance]][1])
        t = rng.uniform(0.0, 10.0)
        for c in (fast, ref):
            c.set_stance(stance, x_st, y_st, t)
        u_ref = ref.compute(t, d).copy()
        dr = ref.diagnostics
        r = {n: np.copy(getattr(dr, n)) for n in ("y", "ydot", "v", "J", "drift", "qacc", "wrench")}
        u_fast = fast.compute(t, d)
        df = fast.diagnostics
        close(u_fast, u_ref, f"state {k}: u")
        for n, val in r.items():
            close(getattr(df, n), val, f"state {k}: {n}")
        assert df.theta == pytest.approx(dr.theta, abs=1e-12)
        assert df.theta_dot == pytest.approx(dr.theta_dot, abs=1e-12)
        assert df.condition == pytest.approx(dr.condition, rel=1e-9)


def test_power_basis_equals_bernstein(gait):
    from contourwalk.fastpath import power_basis

    for stance in ("L", "R"):
        bz = gait.phi(stance)
        P = power_basis(bz)
        for theta in np.linspace(bz.theta0 - 0.05, bz.theta_end + 0.05, 7):
            s = bz.s(theta)
            ph = P @ s ** np.arange(bz.M + 1)
            close(ph, np.concatenate(bz.all(theta)), f"phi at theta {theta:.3f}")


def paper_data(**changes):
    data = load_yaml(default_scenario_path())
    data["gait"] = "handmade"
    data.update(changes)
    return data


@pytest.mark.parametrize("support", ["held", "contact"])
def test_measure_fast_and_swing_height_equal_reference(support):
    """Along a real run (touchdowns included): the stance measures and the swing sole's height and
    vertical speed from the loop's one-call versions equal the reference ones."""
    sim = build_simulation(scenario_from_dict(paper_data(support=support, duration=2.0), "m.yaml"))
    sup, kin = sim.support, Kinematics(sim.plant)
    fast_measure, fast_height = sup.measure_fast, sim._swing_height
    seen = {"steps": 0, "defined": 0}

    def measure(data, side):
        res = fast_measure(data, side)
        wrench = sup.wrench.copy()
        ref = sup.measure(data, side)
        for name, val in zip(("slip", "rotation", "cop_margin", "friction_ratio", "normal_force"), res):
            if np.isnan(ref[name]):
                assert np.isnan(val), name
            else:
                assert val == pytest.approx(ref[name], rel=1e-9, abs=1e-12), name
                seen["defined"] += name == "cop_margin"
        close(wrench, sup.wrench, "wrench")
        seen["steps"] += 1
        return res

    def swing_height(swing):
        z, zd = fast_height(swing)
        zr, zdr = switching_surface(kin.update(sim.d), swing)
        assert z == zr and zd == pytest.approx(zdr, rel=1e-9, abs=1e-12)
        return z, zd

    sup.measure_fast, sim._swing_height = measure, swing_height
    sim.run()
    assert sim.stop_reason != "error", sim.stop_message  # an assertion above ends the run
    assert seen["steps"] == sim.log.n
    if support == "held":  # (with contacts alone the robot may fall at once: what ran is compared)
        assert sim.stop_reason == "completed" and len(sim.impacts) >= 1
        assert seen["defined"] > 0.9 * seen["steps"]


def test_fault_pretest_flags_every_fault():
    """_faults_possible is True whenever _check_faults raises (the loop skips the detailed checks
    only when the pre-test is False), and False on a normal walking state."""
    sim = build_simulation(scenario_from_dict(paper_data(duration=0.3), "f.yaml"))
    sim.run()
    d, m = sim.d, sim.m
    assert sim.stop_reason == "completed"
    assert not sim._faults_possible()
    saved = {f: getattr(d, f).copy() for f in ("qpos", "qvel", "qacc")}

    def restore():
        for f, val in saved.items():
            getattr(d, f)[:] = val
        d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number = 0
        mujoco.mj_kinematics(m, d)

    o = sim.opts
    trunk = sim._trunk_body
    faults = {
        "qpos NaN": lambda: d.qpos.__setitem__(9, np.nan),
        "qvel inf": lambda: d.qvel.__setitem__(3, np.inf),
        "qacc NaN": lambda: d.qacc.__setitem__(12, np.nan),
        "speed": lambda: d.qvel.__setitem__(8, 1.0001 * o.max_speed),
        "warning": lambda: setattr(d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)], "number", 1),
        "pelvis low": lambda: d.xpos.__setitem__((sim.plant.pelvis, 2), o.fall_height - 1e-9),
        "trunk tilt": lambda: d.xmat.__setitem__((trunk, 8), np.cos(o.fall_tilt + 1e-6)),
        "hip low": lambda: d.site_xpos.__setitem__((sim.plant.hip_site["R"], 2), 0.3 - 1e-9),
        "capsule low": lambda: d.geom_xpos.__setitem__((int(sim._body_geoms[-1]), 2), -1e-9),
    }
    for name, make_fault in faults.items():
        restore()
        make_fault()
        with pytest.raises(SimulationFault):
            sim._check_faults()
        assert sim._faults_possible(), name
    restore()
    assert not sim._faults_possible()


def test_closed_loop_fast_equals_reference():
    """The same run with the fast and the reference controller: the same log (to rounding)."""
    logs = []
    for reference in (False, True):
        sim = build_simulation(scenario_from_dict(paper_data(duration=0.8), "c.yaml"))
        sim.ctrl.reference = reference
        sim.run()
        assert sim.stop_reason == "completed"
        logs.append(sim.log.arrays())
    fast, ref = logs
    assert fast.keys() == ref.keys()
    for name in ("qpos", "qvel", "u", "y", "ydot", "v", "theta", "wrench", "z_sw", "swing_force"):
        assert np.allclose(fast[name], ref[name], rtol=1e-7, atol=1e-9), name
    assert np.array_equal(fast["stance"], ref["stance"])
