"""Curved contours (issue 18): the contour's geometry and the 13 outputs of the hip-yaw biped against
finite differences on every contour type, the line equal to the paper's outputs exactly, the
scenario key's errors, and a short circle that converges.

Finite differences as tests/test_outputs.py: central, ε = 1e-6 for gradients and Jacobians (through
``mj_integratePos``), the five-point stencil (ε = 1e-3) on q(t) = q0 ⊕ t q̇ for the drifts.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.config.paths import GAIT_DIR
from contourwalk.control import contour as cg
from contourwalk.control.contour_outputs import NY_YAW, curved_linearize
from contourwalk.control.gait import Gait
from contourwalk.control.outputs import evaluate, pattern, work
from contourwalk.model.biped import HINGES_YAW, SCENES, Biped, ModelParams
from contourwalk.model.kinematics import bind, robot

EPS_J, EPS_D = 1e-6, 1e-3

CONTOURS = {
    "line": cg.line(),
    "circle_left": cg.circle(2.0, "left"),
    "circle_right": cg.circle(1.5, "right"),
    "arc": cg.arc(1.5, 1.2, "right"),
    "waypoints": cg.waypoints([[0, 0], [2, 0], [4, 2], [6, 2], [8, -1]], 1.0),
}
# points near each contour (x, y, hint): on a straight part, on an arc, on a joint's neighbourhood
POINTS = {
    "line": [(0.3, 0.02, 0.0), (-0.5, -0.1, 0.0), (4.0, 0.3, 4.0)],
    "circle_left": [(0.3, 0.05, 0.0), (2.0, 2.1, 3.1), (-0.2, 0.02, 0.0), (0.1, 3.9, 6.3)],
    "circle_right": [(0.4, -0.1, 0.0), (1.5, -1.4, 2.3)],
    "arc": [(0.5, -0.05, 0.5), (1.6, -1.0, 1.7), (2.5, -2.5, 3.5)],
    "waypoints": [(1.0, 0.1, 1.0), (2.05, 0.2, 2.0), (3.0, 1.1, 3.0), (5.0, 1.9, 5.0), (7.0, 0.4, 7.0)],
}


def located(c, x, y, hint):
    out = np.zeros(cg.LOCATE)
    cg.locate(c.segments, x, y, hint, out)
    return out


@pytest.mark.parametrize("name", CONTOURS)
def test_geometry_against_finite_differences(name):
    """∇s, ∇r_c and their Hessians (the chain rule's terms) against central differences."""
    c, h = CONTOURS[name], 1e-6
    for x, y, hint in POINTS[name]:
        o = located(c, x, y, hint)
        for val, grad, hess in ((cg.S, (cg.S_X, cg.S_Y), (cg.S_XX, cg.S_XY, cg.S_YY)),
                                (cg.RC, (cg.RC_X, cg.RC_Y), (cg.RC_XX, cg.RC_XY, cg.RC_YY))):
            f = lambda dx, dy, k=val, x=x, y=y, o=o: located(c, x + dx, y + dy, o[cg.S])[k]
            gx, gy = (f(h, 0) - f(-h, 0)) / (2 * h), (f(0, h) - f(0, -h)) / (2 * h)
            assert abs(gx - o[grad[0]]) < 1e-7 and abs(gy - o[grad[1]]) < 1e-7, (name, x, y, val)
            g = lambda dx, dy, k=grad, x=x, y=y, o=o: located(c, x + dx, y + dy, o[cg.S])[list(k)]
            H = np.array([(g(1e-5, 0) - g(-1e-5, 0)) / 2e-5, (g(0, 1e-5) - g(0, -1e-5)) / 2e-5])
            assert np.allclose(H, [[o[hess[0]], o[hess[1]]], [o[hess[1]], o[hess[2]]]], atol=1e-6), (name, x, y)
        # the tangent heading: psi at the closest point, psi = psi_0 + kappa (s - s_0)
        fp = lambda dx, dy, x=x, y=y, o=o: located(c, x + dx, y + dy, o[cg.S])[cg.PSI]
        assert abs((fp(h, 0) - fp(-h, 0)) / (2 * h) - o[cg.CURV] * o[cg.S_X]) < 1e-7
        # the closest point is where it says: p - r_c n on the contour, at distance |r_c|
        n = np.array([-np.sin(o[cg.PSI]), np.cos(o[cg.PSI])])
        foot = np.array([x, y]) - o[cg.RC] * n
        assert abs(located(c, *foot, o[cg.S])[cg.RC]) < 1e-12


def test_line_is_the_paper_x_and_y_exactly():
    o = located(cg.line(), 1.2345678, -0.0123457, 0.0)
    assert o[cg.S] == 1.2345678 and o[cg.RC] == -0.0123457 and o[cg.PSI] == 0.0 and o[cg.CURV] == 0.0


def test_circle_counts_laps_and_starts_at_the_origin():
    c = cg.circle(2.0, "left")
    o = located(c, 0.0, 0.0, 0.0)
    assert abs(o[cg.S]) < 1e-15 and abs(o[cg.RC]) < 1e-15 and abs(o[cg.PSI]) < 1e-15
    # a lap and a quarter on: the hint tells the laps apart
    o = located(c, 2.0, 2.0, 2.5 * np.pi * 2.0 - 0.1)
    assert abs(o[cg.S] - 2.5 * np.pi * 2.0) < 1e-12 and abs(o[cg.PSI] - 2.5 * np.pi) < 1e-12
    # turning right the centre is on the right: outside the circle is the left, r_c > 0
    assert abs(located(cg.circle(2.0, "right"), 2.1, -2.0, np.pi)[cg.RC] - 0.1) < 1e-12


def test_waypoints_are_tangent_at_the_joints():
    """The fillets join the straight segments with a common point and heading (G1), and s is continuous."""
    c = CONTOURS["waypoints"]
    for k in range(c.segments.shape[0] - 1):
        x1, y1, psi1 = cg._end(c.segments[k])
        nxt = c.segments[k + 1]
        assert np.allclose([x1, y1], nxt[[cg.X0, cg.Y0]], atol=1e-12)
        assert abs(psi1 - nxt[cg.PSI0]) < 1e-12
        assert abs(c.segments[k, cg.S0] + c.segments[k, cg.LENGTH] - nxt[cg.S0]) < 1e-12
    with pytest.raises(ValueError, match="overlap"):
        cg.waypoints([[0, 0], [1, 0], [1.5, 1], [3, 1]], 2.0)


# ---------------------------------------------------------------------- the 13 outputs
YAW = Biped(ModelParams(robot="yaw"))


def yaw_gait() -> Gait:
    return Gait.load(GAIT_DIR / "default.yaml")


class Outputs:
    """curved_outputs at (qpos, qvel) for one contour and stance, s_d = 0."""

    def __init__(self, contour, stance=0, s_stance=-0.15):
        self.m, self.d = YAW.model, mujoco.MjData(YAW.model)
        self.rb = robot(YAW)
        self.wk = work(YAW.nv, YAW.nu, NY_YAW)
        g = yaw_gait()
        self.pat = pattern(g.phis())
        self.contour = contour
        self.wk.step[0].stance = stance
        self.s_stance = s_stance
        self.dat = bind(self.m, self.d)

    def __call__(self, qpos, qvel, hint=0.0):
        self.d.qpos[:], self.d.qvel[:] = qpos, qvel
        mujoco.mj_forward(self.m, self.d)
        track = np.array([hint, hint, self.s_stance])
        curved_linearize(self.dat, self.rb, self.pat, np.zeros(3), self.wk, self.contour.segments, track,
                         np.zeros(cg.LOCATE), np.zeros(cg.LOCATE), np.zeros(YAW.nv))
        return self.wk.y.copy(), self.wk.A[6:].copy(), self.wk.drift.copy(), self.wk.ydot.copy()


def walking_state(rng, x=0.3, y=0.02, yaw=0.05):
    """A single-support-like pose: knees bent, hips yawed a little, the pelvis at (x, y), random q̇."""
    q = np.zeros(YAW.model.nq)
    q[:3] = x, y, 0.7
    q[3:7] = np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)
    for name, val in (("hip_pitch_L", -0.5), ("knee_L", 1.0), ("ankle_pitch_L", -0.5), ("hip_pitch_R", -0.3),
                      ("knee_R", 1.1), ("ankle_pitch_R", -0.6), ("hip_yaw_L", 0.04), ("hip_yaw_R", -0.06),
                      ("hip_roll_L", 0.02), ("trunk", 0.03)):
        q[YAW.qadr[name]] = val
    q[7:] += 0.02 * rng.standard_normal(YAW.model.nq - 7)
    return q, 0.5 * rng.standard_normal(YAW.nv)


@pytest.mark.parametrize("name", CONTOURS)
def test_outputs_against_finite_differences(name):
    """Every row's Jacobian and drift (ÿ = J q̈ + drift) against central differences."""
    rng = np.random.default_rng(3)
    ev = Outputs(CONTOURS[name], stance=int(name == "arc"))
    x, y, hint = POINTS[name][0]
    q0, qd = walking_state(rng, x, y)
    y0, J, drift, ydot = ev(q0, qd, hint)
    assert y0.shape == (NY_YAW,)
    m, nv = YAW.model, YAW.nv

    def shifted(v, t):
        q = q0.copy()
        mujoco.mj_integratePos(m, q, v, t)
        return q

    Jfd = np.zeros_like(J)
    for i in range(nv):
        e = np.zeros(nv)
        e[i] = 1.0
        Jfd[:, i] = (ev(shifted(e, EPS_J), qd, hint)[0] - ev(shifted(e, -EPS_J), qd, hint)[0]) / (2 * EPS_J)
    assert np.abs(Jfd - J).max() < 1e-6 * max(1.0, np.abs(J).max()), (name, np.abs(Jfd - J).max(axis=1))
    assert np.allclose(ydot, J @ qd)
    h = EPS_D
    ys = [ev(shifted(qd, k * h), qd, hint)[0] for k in (-2, -1, 0, 1, 2)]
    ydd = (-ys[0] + 16 * ys[1] - 30 * ys[2] + 16 * ys[3] - ys[4]) / (12 * h * h)
    err = np.abs(ydd - drift) / np.maximum(np.abs(drift), 0.01)
    assert err.max() < 1e-5, (name, err)


def test_outputs_on_the_line_are_the_papers_exactly():
    """On {type: line} rows 0-10 equal the kernel's outputs (x_h - s_d, y_h, h_c - phi, the tilt) bit for bit."""
    rng = np.random.default_rng(5)
    ev = Outputs(cg.line(), s_stance=-0.15)
    q0, qd = walking_state(rng)
    y, J, drift, ydot = ev(q0, qd)
    wk = ev.wk
    wk.step[0].x_st = -0.15  # the kernel's theta = x_h - x_st
    evaluate(ev.dat, ev.rb, ev.pat, np.zeros(3), wk)  # (at the points and frames curved_linearize left)
    n = 11
    assert np.array_equal(wk.y[:n], y[:n]) and np.array_equal(wk.A[6:6 + n], J[:n])
    assert np.array_equal(wk.drift[:n], drift[:n]) and np.array_equal(wk.ydot[:n], ydot[:n])


def test_the_yaw_biped_is_the_paper_biped_with_two_hinges_more():
    paper = Biped(ModelParams())
    assert YAW.nv == paper.nv + 2 and YAW.nu == 13 and len(HINGES_YAW) == 13
    assert np.isclose(YAW.total_mass, paper.total_mass)
    # at zero yaw the two models put every site at the same place
    for key in ("stand",):
        d0, d1 = mujoco.MjData(paper.model), mujoco.MjData(YAW.model)
        mujoco.mj_resetDataKeyframe(paper.model, d0, paper.model.key(key).id)
        mujoco.mj_resetDataKeyframe(YAW.model, d1, YAW.model.key(key).id)
        mujoco.mj_forward(paper.model, d0)
        mujoco.mj_forward(YAW.model, d1)
        assert np.allclose(d0.site_xpos, d1.site_xpos, atol=1e-15)
    # the raw scene_yaw.xml is the model the code builds, array for array (as tests/test_mjcf.py for scene.xml)
    raw = mujoco.MjModel.from_xml_path(str(SCENES["yaw"]))
    for name in ("body_mass", "body_inertia", "body_pos", "jnt_axis", "jnt_range", "geom_size", "geom_friction",
                 "eq_solref", "eq_solimp", "site_pos"):
        assert np.array_equal(getattr(raw, name), getattr(YAW.model, name)), name
    # each yaw axis runs along its thigh, through the hip joint
    for s in "LR":
        j = mujoco.mj_name2id(raw, mujoco.mjtObj.mjOBJ_JOINT, f"hip_yaw_{s}")
        assert np.array_equal(raw.jnt_axis[j], [0, 0, 1]) and np.array_equal(raw.jnt_pos[j], [0, 0, 0])
        assert raw.body_pos[raw.body(f"shin_{s}").id][2] == -0.4  # the knee below it on the thigh's z axis


# ---------------------------------------------------------------------- scenarios
BAD_CONTOURS = [
    ({"type": "waypoints", "points": [[0, 0], [2, 0], [4, 2]], "fillet": 0.2}, "contour.fillet"),
    ({"type": "waypoints", "points": [[0, 0], [1, 0], [1.5, 1], [3, 1]], "fillet": 2.0}, "contour.fillet"),
    ({"type": "circle", "radius": 0.3}, "contour.radius"),
    ({"type": "spiral"}, "contour.type"),
    ({"type": "waypoints", "points": [[1, 0], [3, 0]], "fillet": 1.0}, "contour.points"),
]


@pytest.mark.parametrize("contour, key", BAD_CONTOURS)
def test_a_bad_contour_is_a_one_line_error(tmp_path, capsys, contour, key):
    import yaml

    from contourwalk.app import cli

    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"contour": contour, "duration": 0.1}))
    rc = cli.main(["run", "--config", str(path), "--no-video", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and err.startswith(f"contourwalk: {path}: {key}: "), err
    assert not (tmp_path / "out").exists()


def test_a_curved_contour_needs_the_yaw_biped_and_gets_it():
    from contourwalk.app.scenario import scenario_from_dict
    from contourwalk.config.errors import ConfigError

    assert scenario_from_dict({"contour": {"type": "circle", "radius": 2.0}}).model.robot == "yaw"
    assert scenario_from_dict({}).model.robot == "paper"
    assert scenario_from_dict({"model": {"robot": "yaw"}}).model.robot == "yaw"
    with pytest.raises(ConfigError, match="model.robot"):
        scenario_from_dict({"contour": {"type": "arc", "radius": 2.0, "angle": 1.0}, "model": {"robot": "paper"}})


def test_a_short_circle_run_converges():
    """scenarios/circle.yaml for 4 s: from 2 cm off the circle onto it, turning with it, held."""
    from contourwalk.app.runner import run_scenario
    from contourwalk.app.scenario import load_scenario

    res = run_scenario(load_scenario("circle"), duration=4.0, write=False, video=False, progress=False)
    s, log = res.summary, res.log
    assert s["stop_reason"] == "completed" and s["steps"] >= 5
    assert s["contour_error_initial"] > 0.019 and s["contour_error_max_last_5s"] > 0.01  # (the window holds t = 0)
    last = log["time"] > 3.0
    y = log["y"]
    assert np.abs(y[last, 1]).max() < 2e-4 and np.abs(y[last, 0]).max() < 2e-4  # r_c, r_m - s_d below 0.2 mm
    hip = log["q"][:, :2]
    radius = np.hypot(hip[last, 0], hip[last, 1] - 2.0)
    assert np.abs(radius - 2.0).max() < 2e-4  # on the circle of centre (0, 2 m)
    heading = np.arctan2(hip[-1, 1] - 2.0, hip[-1, 0]) + np.pi / 2  # the angle travelled round the centre
    assert heading > 0.6  # 1.6 m at 0.4 m/s on R = 2 m: 0.8 rad


def test_the_video_draws_the_path_on_the_floor_and_turns_with_it():
    """The floor's strip runs along the circle; the follow camera's heading is the tangent's at the hip."""
    from contourwalk.analysis import render

    c = cg.circle(2.0, "left")
    path = cg.points(c, 0.0, 2.0 * np.pi * 2.0, 0.05)
    scene = mujoco.MjvScene(YAW.model, maxgeom=1000)
    scene.ngeom = 0
    render._add_path_decorations(scene, path, (2.0, 2.0, np.pi / 2))
    strip = np.array([scene.geoms[i].pos for i in range(len(path) - 1)])
    assert np.abs(np.hypot(strip[:, 0], strip[:, 1] - 2.0) - 2.0).max() < 1e-3  # the segments' centres: on it
    assert np.allclose(scene.geoms[len(path) - 1].pos[:2], [2.0, 2.0])  # the s_d marker at its place
    hips = np.array([[0.0, 0.0], [2.0, 2.0], [0.0, 4.0], [-2.0, 2.0], [0.0, 0.01]])
    assert np.allclose(render._hip_headings(c, hips), [0.0, np.pi / 2, np.pi, 1.5 * np.pi, 2 * np.pi], atol=1e-2)


def test_gait_check_along_circles_keeps_A1_exact_and_names_the_failing_curvature(capsys):
    """The straight gait in the path's frame: A1 exact on every circle (the swap is the line's in the path's
    coordinates); the contour row's A3 grows with the curvature; at 0.5 1/m the rigid map drives the old
    stance foot into the ground (a violated assumption, exit 1)."""
    from contourwalk.app import cli
    from contourwalk.gaitopt.curvature import impact_rows

    g = yaw_gait()
    rows = {k: impact_rows(g, k) for k in (0.0, 0.25, 0.5)}
    assert all(np.abs(r["A1"]).max() < 1e-12 for r in rows.values())
    rc = [abs(rows[k]["A3"][1]) for k in (0.0, 0.25, 0.5)]
    assert rc[0] < rc[1] < rc[2]
    assert rows[0.25]["assumptions_hold"] and not rows[0.5]["assumptions_hold"]
    assert cli.main(["gait", "check", "default", "--curvature", "0.25", "0.5"]) == 1
    cap = capsys.readouterr()
    assert "| A3[r_c] per unit θ̇⁻ |" in cap.out and "gait check: violated: curvature 0.5" in cap.err


def test_a_curvature_member_meets_theorem_2_on_its_circle():
    """gait optimize --curvature: on its circle A2, A3[r_c] and the absorbed rows' A3 vanish at both
    touchdowns (the straight gait's are 7e-4, 7e-3, ...), the impact's assumptions hold, and the two
    stances' patterns differ (the inner and the outer foot)."""
    from contourwalk.gaitopt.curvature import CONDITION_ROWS, curved_member, impact_rows

    g = yaw_gait()
    m = curved_member(g, 0.5)
    assert m.curvature == 0.5 and m.a_right is not None
    assert not np.allclose(m.a_for("R"), g.a_for("R"))  # its own right stance
    for stance in "LR":
        r = impact_rows(m, 0.5, stance=stance)
        assert np.abs(r["A1"]).max() < 1e-12 and r["assumptions_hold"]
        assert np.abs(r["A3"][list(CONDITION_ROWS)]).max() < 1e-10
        assert abs(r["A3"][3]) < 5e-3  # theta_rh at the line's bounded level (docs/gait.md)
    straight = impact_rows(g, 0.5)
    assert abs(straight["A3"][1]) > 5e-3 and not straight["assumptions_hold"]


def test_the_shipped_family_over_curvature(tmp_path):
    """controllers/gaits/curve.yaml: members for -0.5 .. 0.5 1/m, blended by curvature (both stances'
    coefficients), each file round-trips its own right stance."""
    from contourwalk.control.gait import GaitFamily, load_gait_or_family

    fam = load_gait_or_family(GAIT_DIR / "curve.yaml")
    assert isinstance(fam, GaitFamily) and fam.key == "curvature"
    assert list(fam.values) == [-0.5, -0.25, 0.0, 0.25, 0.5]
    a, b = fam.members[3], fam.members[4]
    mid = fam.at(0.375)
    assert mid.curvature == 0.375 and np.allclose(mid.a_for("R"), 0.5 * (a.a_for("R") + b.a_for("R")))
    assert np.allclose(mid.a_for("L"), 0.5 * (a.a_for("L") + b.a_for("L")))
    assert fam.at(2.0) is fam.members[-1]
    b.save(tmp_path / "m.yaml")
    back = Gait.load(tmp_path / "m.yaml")
    assert back.curvature == b.curvature and np.array_equal(back.a_for("R"), b.a_for("R"))
