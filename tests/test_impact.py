"""The hybrid part (Sec. II): the analytic rigid impact map of eq. (2) with its assumption checks, and MuJoCo's own touchdowns against the map (the drop
experiments of `contourwalk impact-check`, with the project's default timestep and contact
parameters; see docs/impact.md).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import scipy.linalg as sla

from contourwalk.analysis import impactcheck
from contourwalk.analysis.impactcheck import ContactSet, make_cases, run_row
from contourwalk.app import cli
from contourwalk.model import coords
from contourwalk.model.biped import Biped, ModelParams, other
from contourwalk.model.impact import cop_margin, rigid_impact, sole_corners
from contourwalk.model.kinematics import Kinematics

# ------------------------------------------------------------------ the rigid map and its checks

def test_cop_margin_and_sole_corners(biped):
    hx, hy = biped.params.foot_length / 2, biped.params.foot_width / 2
    assert np.isclose(cop_margin(biped, "L", np.zeros(2)), min(hx, hy))
    assert np.isclose(cop_margin(biped, "R", np.array([hx - 0.01, 0.0])), 0.01)
    assert np.isclose(cop_margin(biped, "L", np.array([hx + 0.003, 0.0])), -0.003)
    assert np.isclose(cop_margin(biped, "L", np.array([hx + 0.003, hy + 0.004])), -0.005)  # corner
    c = sole_corners(biped, "L")
    assert c.shape == (4, 3) and np.allclose(np.abs(c[:, :2]), [hx, hy]) and np.allclose(c[:, 2], -0.02)


def state_with_impulse(biped: Biped, landing: str, lam, old_vz: float = 0.1, mu=None):
    """A hand-made pre-impact state whose rigid impulse is exactly ``lam`` (world axes; the landing
    sole is flat, so also its own axes) and after which the old stance foot moves straight up at
    ``old_vz`` (m/s; negative: into the ground).  Gait-like pose, landing sole on the floor.

    J q̇⁻ = -(J M⁻¹ Jᵀ) Λ fixes q̇⁻ up to the null space of J; that freedom (which leaves Λ and
    the jump M⁻¹JᵀΛ unchanged) sets the old stance foot's post-impact twist."""
    m = biped.model
    d = mujoco.MjData(m)
    stance = other(landing)
    sg = 1.0 if stance == "L" else -1.0
    q = coords.inverse_map(biped, 0.14, -sg * 0.15, [0, 0, 0, 0.14, -sg * 0.15, 0.0, 0.76], stance)
    coords.qpos_from_paper(biped, q, stance, data=d)
    mujoco.mj_forward(m, d)
    kin = Kinematics(biped).update(d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    J, _ = kin.foot_jacobian(landing)
    Jold, _ = kin.foot_jacobian(stance)
    lam = np.asarray(lam, dtype=float)
    jump = np.linalg.solve(M, J.T @ lam)
    q0 = np.linalg.lstsq(J, -(J @ np.linalg.solve(M, J.T)) @ lam, rcond=None)[0]
    N = sla.null_space(J)
    target = np.array([0, 0, old_vz, 0, 0, 0])
    z = np.linalg.lstsq(Jold @ N, target - Jold @ (q0 + jump), rcond=None)[0]
    d.qvel[:] = q0 + N @ z
    mujoco.mj_forward(m, d)
    return d, rigid_impact(biped, d, landing, mu=mu)


@pytest.mark.parametrize("landing", ["R", "L"])
def test_hand_made_impulses_pass_and_fail_the_assumption_checks(biped, landing):
    hx, hy = biped.params.foot_length / 2, biped.params.foot_width / 2
    mu = biped.params.friction
    Fz = 2.0
    sy = 1.0 if landing == "L" else -1.0
    cases = {
        # name: (impulse [F; moment about the sole point], old stance vz, expected violations)
        "inside": ([0.3, 0.2, Fz, 0.01 * Fz, -0.02 * Fz, 0.001], 0.1, []),
        "friction just inside": ([0.99 * mu * Fz, 0, Fz, 0, 0, 0], 0.1, []),
        "CoP just inside (x)": ([0, 0, Fz, 0, -(hx - 0.002) * Fz, 0], 0.1, []),
        "pulling": ([0, 0, -Fz, 0, 0, 0], 0.1, ["normal impulse not positive"]),
        "sliding": ([0.8 * 1.05 * Fz, 0.6 * 1.05 * Fz, Fz, 0, 0, 0], 0.1, ["friction ratio"]),
        "CoP out at the toe": ([0, 0, Fz, 0, -(hx + 0.01) * Fz, 0], 0.1, ["outside the sole"]),
        "CoP out at the side": ([0, 0, Fz, sy * (hy + 0.005) * Fz, 0, 0], 0.1, ["outside the sole"]),
        "old stance pushed down": ([0.3, 0.2, Fz, 0.01 * Fz, -0.02 * Fz, 0.001], -0.05,
                                   ["old stance foot driven into the ground"]),
    }
    for name, (lam, old_vz, expect) in cases.items():
        _, res = state_with_impulse(biped, landing, lam, old_vz)
        assert np.allclose(res.impulse, lam, atol=1e-9), name  # the hand-made impulse is the map's
        assert len(res.violations) == len(expect), (name, res.violations)
        for e, v in zip(expect, res.violations):
            assert e in v, (name, res.violations)
        assert res.assumptions_hold == (not expect), name
    # the friction check uses mu: the same sliding impulse passes with mu = 1.1
    _, res = state_with_impulse(biped, landing, cases["sliding"][0], 0.1, mu=1.1)
    assert res.assumptions_hold
    # CoP and friction ratio as reported
    _, res = state_with_impulse(biped, landing, cases["CoP out at the toe"][0])
    assert np.allclose(res.cop, [hx + 0.01, 0.0]) and np.isclose(res.cop_margin, -0.01)


def test_rigid_map_algebra_on_touchdown_states(biped):
    """J q̇⁺ = 0 (the landing foot stops), M (q̇⁺ - q̇⁻) = Jᵀ Λ, and the kinetic energy lost is the
    energy of the velocity jump (a perfectly inelastic impact)."""
    cases, _ = make_cases(10, seed=3)
    m = biped.model
    d = mujoco.MjData(m)
    kin = Kinematics(biped)
    M = np.zeros((m.nv, m.nv))
    for c in cases:
        d.qpos[:], d.qvel[:] = c.qpos, c.qvel
        mujoco.mj_forward(m, d)
        kin.update(d)
        res = rigid_impact(biped, d, c.landing, kin=kin)
        J, _ = kin.foot_jacobian(c.landing)
        mujoco.mj_fullM(m, d, M)
        jump = res.qvel_post - res.qvel_pre
        assert np.abs(J @ res.qvel_post).max() < 1e-9 * np.abs(J @ res.qvel_pre).max()
        assert np.allclose(M @ jump, J.T @ res.impulse, atol=1e-9)
        ke = lambda v: 0.5 * v @ M @ v
        assert ke(res.qvel_pre) - ke(res.qvel_post) == pytest.approx(ke(jump), rel=1e-8)
        assert ke(jump) > 0


# ------------------------------------------------------------------ MuJoCo's touchdowns

@pytest.fixture(scope="module")
def drop_cases():
    cases, rejected = make_cases(24, seed=0)
    return cases, rejected


def test_drop_cases_are_the_specified_pre_impact_states(drop_cases):
    cases, rejected = drop_cases
    b = impactcheck.experiment_biped()
    m = b.model
    d = mujoco.MjData(m)
    kin = Kinematics(b)
    assert len(cases) == 24 and {c.landing for c in cases} == {"L", "R"}
    for c in cases:
        d.qpos[:], d.qvel[:] = c.qpos, c.qvel
        mujoco.mj_forward(m, d)
        kin.update(d)
        sole = kin.points[f"sole_{c.landing}"]
        z, zd = sole.p[2], sole.v[2]
        assert 0.5e-3 - 1e-12 <= z <= 1e-3 + 1e-12 and 0.1 <= -zd <= 0.6 and np.isclose(-zd, c.vz)
        assert np.allclose(kin.frames[f"foot_{c.landing}"].R[:, 2], [0, 0, 1], atol=1e-12)  # flat
        Jold, _ = kin.foot_jacobian(other(c.landing))
        assert np.abs(Jold @ d.qvel).max() < 1e-10  # the old stance foot is at rest
        assert 0.72 <= kin.points["hip"].p[2] <= 0.80
        assert np.abs(c.qvel[6:]).max() <= 3.0
        assert rigid_impact(b, d, c.landing, kin=kin).assumptions_hold
    print(f"\nrejected while sampling 24 cases: {rejected}")


def test_mujoco_touchdowns_match_the_rigid_map_with_the_defaults(drop_cases):
    """The issue's bounds, with the project's default timestep and contact parameters:
    median ||q̇⁺_MuJoCo - q̇⁺|| / ||q̇⁺ - q̇⁻|| <= 5 %, median impulse error <= 10 %."""
    cases, _ = drop_cases
    p = ModelParams()
    row = run_row(p.timestep, ContactSet(tuple(p.contact_solref), tuple(p.contact_solimp)), cases)
    print("\n" + impactcheck.format_table([row]))
    assert row.kept >= 20, f"only {row.kept} of 24 touchdowns usable"
    assert row.qvel_med <= 0.05, f"median qvel error {row.qvel_med:.1%}"
    assert row.impulse_med <= 0.10, f"median impulse error {row.impulse_med:.1%}"
    # the same holds in the coordinate-free kinetic-energy norm
    assert row.energy_med <= 0.05


def test_the_drop_experiment_tells_soft_contacts_apart(drop_cases):
    """MuJoCo's default contact parameters (solref 0.02 1, solimp 0.9 0.95 0.001) are far from the
    rigid map in the same experiment: the measurement can fail."""
    cases, _ = drop_cases
    row = run_row(0.001, ContactSet((0.02, 1.0), impactcheck.SOFT), cases[:12])
    assert row.kept >= 10 and row.qvel_med > 0.10


def test_impact_check_command_prints_the_table(capsys):
    assert cli.main(["impact-check", "--quick", "--timesteps", "0.001", "--cases", "4"]) == 0
    out = capsys.readouterr().out
    assert "qvel med" in out and "tc=0.02 z=1" in out and "4 touchdown cases" in out
    assert cli.main(["impact-check", "--cases", "0"]) == 2  # one line, exit 2, like every command
    assert capsys.readouterr().err == "contourwalk: --cases: expected a positive number of cases, got 0\n"
    assert cli.main(["impact-check", "--timesteps", "0.00001"]) == 2  # below the model's timestep limit
    assert capsys.readouterr().err == ("contourwalk: --timesteps: expected timesteps of at least 5e-05 s, "
                                       "got [1e-05]\n")


def test_invalid_rows_are_refused_not_run():
    row = run_row(0.001, ContactSet((-100000.0, -2000.0), impactcheck.HARD), [])
    assert not row.valid and "damping" in row.invalid
    row = run_row(0.001, ContactSet((0.001, 1.0), impactcheck.HARD), [])
    assert not row.valid and "timeconst" in row.invalid
