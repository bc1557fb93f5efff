"""Coordinates (coords.py): the paper's q ∈ R^9 (and q11) against MuJoCo's qpos/qvel for both
stances, the inverse map D of the paper's remark, and the left/right mirror.

Mirror convention (the paper's w -> -w): reflecting the robot in its sagittal plane swaps the
legs and negates the roll angles, q11_R = S q11_L with S = diag(MIRROR_SIGNS), so
M_R(S q) = S M_L(q) S, c_R(S q, S q̇) = S c_L(q, q̇) and Δ_R = S Δ_L S.
"""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from contourwalk.control.outputs import PATTERN_ROWS, RawRows
from contourwalk.hybrid.reset import paper_reset_map
from contourwalk.model import coords
from contourwalk.model.biped import HINGES, other
from contourwalk.model.kinematics import Kinematics

S = np.diag(coords.MIRROR_SIGNS)


def gait_q(biped, rng, stance, z_sw=None):
    """A seeded gait-like q ∈ R^9 from the inverse map (q9 = theta_rh = theta_ph = 0)."""
    sg = 1.0 if stance == "L" else -1.0
    while True:
        h = [0, 0, 0, rng.uniform(-0.2, 0.2), -sg * rng.uniform(0.12, 0.25),
             rng.uniform(0.0, 0.08) if z_sw is None else z_sw, rng.uniform(0.72, 0.78)]
        try:
            return coords.inverse_map(biped, rng.uniform(-0.15, 0.15), -sg * rng.uniform(0.1, 0.18), h, stance)
        except ValueError:
            continue


def general_q11(biped, rng, stance):
    """q11 off the D-manifold: a gait pose with every angle perturbed, swing ankle random."""
    q = gait_q(biped, rng, stance)
    return np.concatenate([q + rng.normal(0.0, 0.08, 9), rng.normal(0.0, 0.2, 2)])


def test_q11_names_cover_all_hinges_once(biped):
    for s in ("L", "R"):
        names = coords.q11_names(s)
        assert sorted(names) == sorted(HINGES)
        assert names[:5] == [f"{j}_{s}" for j in ("ankle_roll", "ankle_pitch", "knee", "hip_pitch", "hip_roll")]
        assert names[5:8] == [f"{j}_{other(s)}" for j in ("hip_roll", "hip_pitch", "knee")]
        assert names[8] == "trunk" and names[9:] == [f"ankle_pitch_{other(s)}", f"ankle_roll_{other(s)}"]
        # the mirror maps each name to the same joint of the other leg
        mirrored = coords.q11_names(other(s))
        assert [n.replace(f"_{s}", "_X").replace(f"_{other(s)}", f"_{s}").replace("_X", f"_{other(s)}")
                for n in names] == mirrored


@pytest.mark.parametrize("stance", ["L", "R"])
def test_qpos_round_trip_and_stance_placement(biped, stance):
    rng = np.random.default_rng(10 if stance == "L" else 11)
    m = biped.model
    d = mujoco.MjData(m)
    for _ in range(10):
        xy = tuple(rng.uniform(-1, 1, 2))
        # 9 entries: swing sole levelled
        q = gait_q(biped, rng, stance) + rng.normal(0, 0.05, 9)
        qpos = coords.qpos_from_paper(biped, q, stance, foot_xy=xy, data=d)
        assert np.allclose(coords.paper_q(biped, qpos, stance), q, atol=1e-12)
        assert np.isclose(np.linalg.norm(qpos[3:7]), 1.0)
        mujoco.mj_kinematics(m, d)
        assert np.allclose(d.site_xpos[biped.sole[stance]], [xy[0], xy[1], 0.0], atol=1e-12)
        assert np.allclose(d.xmat[biped.foot[stance]].reshape(3, 3), np.eye(3), atol=1e-12)
        assert np.allclose(d.xmat[biped.foot[other(stance)]].reshape(3, 3)[:, 2], [0, 0, 1], atol=1e-12)
        # 11 entries: taken as given
        q11 = general_q11(biped, rng, stance)
        qpos = coords.qpos_from_paper(biped, q11, stance, foot_xy=xy, data=d)
        assert np.allclose(qpos[coords.q11_qadr(biped, stance)], q11, atol=1e-12)
        mujoco.mj_kinematics(m, d)
        assert np.allclose(d.xmat[biped.foot[stance]].reshape(3, 3), np.eye(3), atol=1e-12)


@pytest.mark.parametrize("stance", ["L", "R"])
def test_qvel_round_trip_and_pinned_basis(biped, stance):
    rng = np.random.default_rng(20 if stance == "L" else 21)
    m = biped.model
    d = mujoco.MjData(m)
    kin = Kinematics(biped)
    dofs = coords.q11_dofs(biped, stance)
    for _ in range(10):
        coords.qpos_from_paper(biped, general_q11(biped, rng, stance), stance, data=d)
        qd11 = rng.normal(0, 1.0, 11)
        d.qvel[:] = coords.qvel_from_paper(biped, d, qd11, stance)
        mujoco.mj_forward(m, d)
        kin.update(d)
        assert np.allclose(d.qvel[dofs], qd11, atol=1e-12)
        Jst, dst = kin.foot_jacobian(stance)
        assert np.abs(Jst @ d.qvel).max() < 1e-12  # the stance foot is at rest
        # pinned basis: J_st T = 0 and J_st a0 + J̇_st q̇ = 0
        T, a0 = coords.pinned_basis(biped, kin, stance)
        assert np.abs(Jst @ T).max() < 1e-12 and np.abs(Jst @ a0 + dst).max() < 1e-10
        # 9 entries: the swing ankle's rates keep the swing sole level (ṅ_x = ṅ_y = 0)
        coords.qpos_from_paper(biped, gait_q(biped, rng, stance), stance, data=d)
        qd9 = rng.normal(0, 1.0, 9)
        d.qvel[:] = coords.qvel_from_paper(biped, d, qd9, stance)
        mujoco.mj_forward(m, d)
        kin.update(d)
        assert np.allclose(d.qvel[dofs[:9]], qd9, atol=1e-12)
        fr = kin.frames[f"foot_{other(stance)}"]
        assert np.abs(np.cross(fr.w, fr.R[:, 2])[:2]).max() < 1e-12


@pytest.mark.parametrize("stance", ["L", "R"])
def test_inverse_map_round_trip_on_a_grid(biped, stance):
    """h(D(x̄_h, ȳ_h, h_c)) = (x̄_h, ȳ_h, h_c) on a grid of gait-like arguments (588 of 720 points within reach)."""
    m = biped.model
    d = mujoco.MjData(m)
    kin = Kinematics(biped)
    rows = RawRows(biped)
    sg = 1.0 if stance == "L" else -1.0
    grid = itertools.product(np.linspace(-0.18, 0.18, 5),  # x̄_h
                             -sg * np.array([0.08, 0.15, 0.2]),  # ȳ_h
                             np.linspace(-0.25, 0.25, 4),  # x_h2sw
                             -sg * np.array([0.12, 0.3]),  # y_h2sw
                             [0.0, 0.1],  # z_sw
                             [0.7, 0.76, 0.8])  # z_h
    n = worst = 0
    for xb, yb, xs, ys, zs, zh in grid:
        h_c = np.array([0, 0, 0, xs, ys, zs, zh])
        try:
            q = coords.inverse_map(biped, xb, yb, h_c, stance)
        except ValueError:  # refused only when a leg cannot reach (l1 + l2 = 0.8 m)
            thk, w2 = biped.params.foot_thickness, sg * 0.15
            reach = max(np.linalg.norm([xb, yb + w2, zh - thk]), np.linalg.norm([xs, ys + w2, zs + thk - zh]))
            assert reach > 0.8 - 1e-12
            continue
        n += 1
        assert q[2] > 0 and q[7] > 0  # knees bent the right way
        coords.qpos_from_paper(biped, q, stance, data=d)
        mujoco.mj_forward(m, d)
        kin.update(d)
        got = rows(kin, stance)[0][list(PATTERN_ROWS)]  # h_c(q) of eq. (8)
        hip = kin.points["hip"].p
        sole = kin.points[f"sole_{stance}"].p
        err = max(np.abs(got - h_c).max(), abs(hip[0] - sole[0] - xb), abs(hip[1] - sole[1] - yb))
        worst = max(worst, err)
        assert err < 1e-9, (xb, yb, xs, ys, zs, zh, got - h_c)
    assert n >= 550  # 588 of the 720 points are within reach
    print(f"\ninverse map, {stance} stance: {n} grid points, worst |h(D(x)) - x| = {worst:.1e}")


def test_inverse_map_refuses_what_it_cannot_do(biped):
    with pytest.raises(ValueError):
        coords.inverse_map(biped, 0.0, -0.15, [0.1, 0, 0, 0.1, -0.15, 0.0, 0.76], "L")
    with pytest.raises(ValueError):
        coords.inverse_map(biped, 0.0, -0.15, [0, 0, 0, 0.1, -0.15, 0.0, 0.9], "L")  # out of reach


def test_mirrored_configuration_is_the_reflected_robot(biped):
    """qpos_from_paper(S q11, R) places every body at the y-reflection of qpos_from_paper(q11, L)."""
    rng = np.random.default_rng(30)
    m = biped.model
    dL, dR = mujoco.MjData(m), mujoco.MjData(m)
    swap = {n: n.replace("_L", "_X").replace("_R", "_L").replace("_X", "_R") for n in ("sole_L", "sole_R",
                                                                                        "hip_L", "hip_R")}
    for _ in range(5):
        q11 = general_q11(biped, rng, "L")
        coords.qpos_from_paper(biped, q11, "L", foot_xy=(0.2, 0.15), data=dL)
        coords.qpos_from_paper(biped, S @ q11, "R", foot_xy=(0.2, -0.15), data=dR)
        for a, b in swap.items():
            pa = dL.site_xpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, a)]
            pb = dR.site_xpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, b)]
            assert np.allclose(pa * [1, -1, 1], pb, atol=1e-12)
        for s in ("hip", "trunk_top"):
            i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s)
            assert np.allclose(dL.site_xpos[i] * [1, -1, 1], dR.site_xpos[i], atol=1e-12)


def test_mirror_of_the_pinned_dynamics(biped):
    """M_R(S q) = S M_L(q) S and c_R(S q, S q̇) = S c_L(q, q̇), gravity and velocity terms included."""
    rng = np.random.default_rng(31)
    m = biped.model
    dL, dR = mujoco.MjData(m), mujoco.MjData(m)
    worst = 0.0
    for _ in range(8):
        q11, qd11 = general_q11(biped, rng, "L"), rng.normal(0, 1.0, 11)
        coords.qpos_from_paper(biped, q11, "L", data=dL)
        dL.qvel[:] = coords.qvel_from_paper(biped, dL, qd11, "L")
        coords.qpos_from_paper(biped, S @ q11, "R", data=dR)
        dR.qvel[:] = coords.qvel_from_paper(biped, dR, S @ qd11, "R")
        ML, cL = coords.pinned_dynamics(biped, dL, "L")
        MR, cR = coords.pinned_dynamics(biped, dR, "R")
        eM = np.abs(MR - S @ ML @ S).max() / np.abs(ML).max()
        ec = np.abs(cR - S @ cL).max() / np.abs(cL).max()
        worst = max(worst, eM, ec)
        assert eM < 1e-10 and ec < 1e-10
        # and the mirror is not trivial: M_L(q) itself is not S-symmetric
        assert np.abs(ML - S @ ML @ S).max() > 1e-4 * np.abs(ML).max()
    print(f"\nmirror of the pinned dynamics: worst relative difference {worst:.1e}")


def pre_impact(biped, rng, stance, d):
    """A pre-impact state: swing sole flat on the floor, stance foot at rest, swing sole moving down."""
    q = gait_q(biped, rng, stance, z_sw=0.0)
    coords.qpos_from_paper(biped, q, stance, data=d)
    while True:
        qd = rng.normal(0, 0.5, 9)
        d.qvel[:] = coords.qvel_from_paper(biped, d, qd, stance)
        mujoco.mj_forward(biped.model, d)
        kin = Kinematics(biped).update(d)
        if kin.points[f"sole_{other(stance)}"].v[2] < -0.05:
            return q, qd


def test_mirror_of_the_reset_map_and_the_coordinate_swap(biped):
    """Δ_R(S x) = S Δ_L(x) on (q11, q̇11); q⁺ is q⁻ relabelled; the impulse is the reflected one."""
    rng = np.random.default_rng(32)
    m = biped.model
    dL, dR = mujoco.MjData(m), mujoco.MjData(m)
    # q⁺ = P q⁻: new stance leg <- old swing leg, swing ankle <- old stance ankle
    P = np.eye(11)[[10, 9, 7, 6, 5, 4, 3, 2, 8, 1, 0]]
    reflect_F, reflect_M = np.array([1, -1, 1]), np.array([-1, 1, -1])  # a moment is a pseudo-vector
    for _ in range(6):
        q, qd = pre_impact(biped, rng, "L", dL)
        coords.qpos_from_paper(biped, S[:9, :9] @ q, "R", data=dR)
        dR.qvel[:] = coords.qvel_from_paper(biped, dR, S[:9, :9] @ qd, "R")
        qmL, qdmL, qpL, qdpL, rL = paper_reset_map(biped, dL, "L")
        qmR, qdmR, qpR, qdpR, rR = paper_reset_map(biped, dR, "R")
        assert np.allclose(qmR, S @ qmL, atol=1e-12) and np.allclose(qdmR, S @ qdmL, atol=1e-10)
        assert np.allclose(qpL, P @ qmL, atol=1e-12)
        assert np.allclose(qpR, S @ qpL, atol=1e-12)
        scale = np.abs(qdpL).max()
        assert np.abs(qdpR - S @ qdpL).max() < 1e-9 * scale
        assert np.allclose(rR.impulse[:3], reflect_F * rL.impulse[:3], atol=1e-9)
        assert np.allclose(rR.impulse[3:], reflect_M * rL.impulse[3:], atol=1e-9)
        # the map really acts: the velocities jump
        assert np.abs(qdpL - P @ qdmL).max() > 0.01
