"""The fast paths of the control loop against their reference implementations.

* the controller (contourwalk.fastpath) against Kinematics + OutputFunction + StanceSolver:
  u, y, ẏ, v, J, drift, q̈, the predicted wrench, the phase and cond([J_st; J_y]) on seeded states,
  for both stances, the contouring controller and the baseline (its own command);
* the log's columns derived after the run from the gathered rows against Support.measure and
  Jacobian velocities at each step, and the one-call fault pre-test against the detailed checks;
* a closed-loop run with the fast controller against the same run with the reference one.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from contourwalk.controllers import make as make_controller

from contourwalk.errors import SimulationFault
from contourwalk.gait import GAIT_DIR, Gait
from contourwalk.impact import cop_margin
from contourwalk.runner import build_simulation
from contourwalk.scenario import default_scenario_path, scenario_from_dict
from contourwalk.sim import STANCE_CODE
from contourwalk.trajectory import PaperTrajectory
from contourwalk.yamlio import load_yaml

RTOL = 1e-9


@pytest.fixture(scope="module")
def gait():
    return Gait.load(GAIT_DIR / "handmade.yaml")


def close(a, b, what):
    a, b = np.asarray(a, float), np.asarray(b, float)
    err = np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))
    assert err <= RTOL, f"{what}: relative difference {err:.2e}"


@pytest.mark.parametrize("kind", ["contouring", "baseline"])
def test_fast_controller_equals_reference_on_seeded_states(biped, gait, kind, random_states):
    s_d = PaperTrajectory()
    fast = make_controller(kind, biped, gait, s_d, check_condition_every=1)
    ref = make_controller(kind, biped, gait, s_d, check_condition_every=1, reference=True)
    d = mujoco.MjData(biped.model)
    rng = np.random.default_rng(7)
    bitwise = 0  # states where the two give bit-identical u
    for k, (stance, qpos, qvel) in enumerate(random_states(12, seed=11)):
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
        bitwise += np.array_equal(u_fast, u_ref)
        for n, val in r.items():
            close(getattr(df, n), val, f"state {k}: {n}")
        assert df.theta == pytest.approx(dr.theta, abs=1e-12)
        assert df.theta_dot == pytest.approx(dr.theta_dot, abs=1e-12)
        assert df.condition == pytest.approx(dr.condition, rel=1e-9)
    assert bitwise < 12  # two computations, not one path twice: equal to RTOL, not bit for bit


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
def test_derived_log_equals_reference_measures(support):
    """Along a real run (touchdowns included): the log's columns computed after the run from the
    gathered rows (stance measures, the wrench the controller needed, the switching surface, the
    stance, x_st, s_d) and the loop's swing-foot contact force (0 without a scan while the box is
    clear of the floor) equal the reference computations made at each step."""
    sim = build_simulation(scenario_from_dict(paper_data(support=support, duration=2.0), "m.yaml"))
    sup, m, d = sim.support, sim.m, sim.d
    ref = []
    jac = np.zeros((3, m.nv))

    def probe(sim, i):
        st = sim.stance
        sw = "R" if st == "L" else "L"
        r = sup.measure(d, st)
        mujoco.mj_jacSite(m, d, jac, None, sim.plant.sole[sw])  # the step's start kinematics
        R = d.xmat[sim.plant.foot[st]].reshape(3, 3)
        w = sim.ctrl.diagnostics.wrench
        Fl, Tl = R.T @ w[:3], R.T @ w[3:]
        need = (cop_margin(sim.plant, st, np.array([-Tl[1] / Fl[2], Tl[0] / Fl[2]])), np.hypot(Fl[0], Fl[1]) / Fl[2]) \
            if Fl[2] > sup.min_normal else (np.nan, np.nan)
        ref.append({"slip": r["slip"], "rotation": r["rotation"], "cop_margin": r["cop_margin"],
                    "friction_ratio": r["friction_ratio"], "wrench": r["wrench"],
                    "weld_wrench": r["weld_wrench"],
                    "cop_margin_needed": need[0], "friction_ratio_needed": need[1],
                    "z_sw": d.site_xpos[sim.plant.sole[sw]][2], "zdot_sw": (jac @ sim.log.qvel[i])[2],
                    "swing_force": sup.foot_contact_normal(d, sw), "stance": STANCE_CODE[st],
                    "x_st": (sim.x_st, sim.y_st), "s_d": sim.s_d(sim.log.t[i])})

    sim.run(probe=probe)
    assert sim.stop_reason != "error", sim.stop_message  # an assertion above ends the run
    n = sim.log.n
    assert len(ref) == n
    log = sim.log.arrays()
    defined = 0
    for name in ref[0]:
        want = np.array([r[name] for r in ref], dtype=float)
        got = np.asarray(log[name], dtype=float)
        assert got.shape[0] == n
        nan = np.isnan(want)
        assert np.array_equal(np.isnan(got), nan), name
        assert np.allclose(got[~nan], want[~nan], rtol=1e-9, atol=1e-12), name
        defined += name == "cop_margin" and int(np.sum(~nan))
    if support == "held":  # (with contacts alone the robot may fall at once: what ran is compared)
        assert sim.stop_reason == "completed" and len(sim.impacts) >= 1
        assert np.any(log["swing_force"] > 0)  # touchdowns were scanned
        assert defined > 0.9 * n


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
        # a NaN among the margins (not the first one: Python's min would skip it)
        "capsule NaN": lambda: d.geom_xpos.__setitem__((int(sim._body_geoms[len(sim._body_geoms) // 2]), 2), np.nan),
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
    for name in ("qpos", "qvel", "u", "y", "ydot", "v", "theta", "z_sw", "swing_force"):
        assert np.allclose(fast[name], ref[name], rtol=1e-7, atol=1e-9), name
    # the stance foot's total wrench as tightly; its split between the contacts and the weld is
    # MuJoCo's solver's, to its tolerance: 1e-9 of the wrench's scale (2 kN)
    total = {k: log["wrench"] + log["weld_wrench"] for k, log in (("fast", fast), ("ref", ref))}
    assert np.allclose(total["fast"], total["ref"], rtol=1e-7, atol=1e-9)
    scale = np.max(np.abs(ref["wrench"]))
    assert np.allclose(fast["wrench"], ref["wrench"], rtol=1e-7, atol=1e-9 * scale)
    assert np.array_equal(fast["stance"], ref["stance"])


def test_gather_equals_direct_reads_and_falls_back(biped):
    """Gather's one fancy index over MjData's buffer copies exactly the requested elements, in
    request order, after the state changes too; other arrays take the slow path."""
    from contourwalk.gather import Gather

    m = biped.model
    d = mujoco.MjData(m)
    fields = {"q": (d.qpos, [3, 0, 7]), "x": (d.site_xpos, [5, 1]), "f": (d.cfrc_ext, [6 * 4 + 2]),
              "R": (d.xmat, list(range(9, 18)))}
    g = Gather(d, fields)
    assert g.fast and g.size == 15
    rng = np.random.default_rng(3)
    for _ in range(3):
        d.qpos[7:] = rng.uniform(-0.3, 0.3, m.nq - 7)
        mujoco.mj_forward(m, d)
        mujoco.mj_rnePostConstraint(m, d)
        out = np.empty(g.size)
        g(out)
        for name, (arr, idx) in fields.items():
            assert np.array_equal(out[g.cols[name]], arr.reshape(-1)[idx]), name
    other = np.arange(5)  # not a float64 array of MjData: copied field by field
    g2 = Gather(d, {"q": (d.qpos, [1]), "o": (other, [4, 2])})
    assert not g2.fast
    out = np.empty(3)
    g2(out)
    assert out.tolist() == [d.qpos[1], 4.0, 2.0]
