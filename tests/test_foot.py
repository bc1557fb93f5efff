"""The sole rectangle (contourwalk.model.foot): centre of pressure and its margin with a forward and a
lateral offset of the sole, against hand-computed values, and the compiled foot geom where foot.py
says the sole is."""

import mujoco
import numpy as np
import pytest
from pydantic import ValidationError

from contourwalk.model import foot
from contourwalk.model.biped import Biped, ModelParams

# sole 0.2 x 0.1 m, centre 4 cm forward of the ankle and 2 cm towards the midline:
# left foot x in [-0.06, 0.14], y in [-0.07, 0.03]; right foot y in [-0.03, 0.07]
P = ModelParams(foot_length=0.2, foot_width=0.1, foot_inset=0.02, foot_forward=0.04)


@pytest.mark.parametrize("side, cop, margin", [
    ("L", (0.0, 0.0), 0.03),      # 3 cm from the inner (+y) edge
    ("L", (0.13, -0.02), 0.01),   # 1 cm behind the toe
    ("L", (-0.07, 0.0), -0.01),   # 1 cm behind the heel
    ("L", (0.17, 0.07), -0.05),   # 3 cm past the toe, 4 cm past the inner edge: hypot
    ("L", (0.0, -0.04), 0.03),
    ("R", (0.0, -0.04), -0.01),   # the right sole is shifted to +y
    ("R", (0.0, 0.0), 0.03),
])
def test_cop_margin_with_forward_offset(side, cop, margin):
    assert foot.cop_margin(P, side, np.array(cop)) == pytest.approx(margin, abs=1e-15)


def test_cop_margin_rows_match_single():
    rng = np.random.default_rng(0)
    cops = rng.uniform(-0.2, 0.2, (50, 2))
    sides = rng.integers(0, 2, 50)
    rows = foot.cop_margin(P, sides, cops)
    assert rows.shape == (50,) and (rows > 0).any() and (rows < 0).any()
    assert np.array_equal(rows, [foot.cop_margin(P, "LR"[s], c) for s, c in zip(sides, cops)])


def test_cop_from_wrench():
    # 100 N up with 2 N·m about x and -3 N·m about y: the pressure sits 3 cm forward, 2 cm left
    assert np.allclose(foot.cop_from_wrench(np.array([0.0, 0, 100]), np.array([2.0, -3, 0])), [0.03, 0.02])
    rows = foot.cop_from_wrench(np.array([[0.0, 0, 100], [5, 5, 50]]), np.array([[2.0, -3, 0], [-1, 1, 9]]))
    assert np.allclose(rows, [[0.03, 0.02], [-0.02, -0.02]])


def test_forward_offset_compiles_where_foot_says(biped):
    """The compiled sole geom's bottom face is foot.sole_corners, and the sole site stays under the ankle."""
    b = Biped(P)
    m = b.model
    for side in ("L", "R"):
        g, body = b.foot_geom[side], b.foot[side]
        pos, half = m.geom_pos[g], m.geom_size[g]
        assert np.allclose(pos, [0.04, -0.02 if side == "L" else 0.02, -0.01])
        assert np.allclose(m.body_ipos[body], pos)
        assert np.allclose(m.site_pos[b.sole[side]], [0.0, 0.0, -0.02])
        bottom = np.array([pos + [sx * half[0], sy * half[1], -half[2]] for sx in (-1, 1) for sy in (-1, 1)])
        assert np.allclose(foot.sole_corners(P, side), bottom)
    d = b.make_data()
    mujoco.mj_kinematics(m, d)  # the sole's centre in world: sole site + R (forward, ∓inset, 0)
    g, s = b.foot_geom["L"], b.sole["L"]
    R = d.xmat[b.foot["L"]].reshape(3, 3)
    centre = d.site_xpos[s] + R @ np.append(foot.sole_center(P, "L"), 0.0)
    assert np.allclose(d.geom_xpos[g] - R @ [0, 0, m.geom_size[g][2]], centre)
    assert b.hash() != biped.hash()


@pytest.mark.parametrize("value", [-0.01, 0.06, float("nan")])
def test_foot_forward_validated(value):
    with pytest.raises(ValidationError, match="foot_forward"):
        ModelParams(foot_forward=value)


@pytest.mark.parametrize("side", ["L", "R"])
def test_cop_rows_are_the_margin_constraint(side):
    """A w ≤ 0 exactly when the CoP is `margin` inside the sole; −A w / F_z are the edge distances."""
    rng = np.random.default_rng(1)
    F = np.column_stack([rng.normal(0, 50, 400), rng.normal(0, 50, 400), rng.uniform(10, 500, 400)])
    T = rng.normal(0, 30, (400, 3))
    cop = foot.cop_from_wrench(F, T)
    w = np.hstack([F, T])
    d = foot.edge_distances(P, side, cop)
    assert np.allclose(-(w @ foot.cop_rows(P, side).T) / F[:, 2:], d)
    margin = foot.cop_margin(P, side, cop)
    assert np.allclose(np.where(margin >= 0, d.min(axis=1), margin), margin)
    for m in (0.0, 0.01):
        inside = np.all(w @ foot.cop_rows(P, side, m).T <= 0, axis=1)
        assert 20 < inside.sum() < 380 and np.array_equal(inside, margin >= m)
