"""How far the feet's mass moves the dynamics from the paper's massless feet.

MuJoCo's feet weigh 0.3 kg (box inertia); the paper's are massless.  The same gait-like states
are evaluated on the default biped and on one with 1e-3 kg feet (the box inertia scales with
the mass: 1.2e-6 to 5.2e-6 kg·m²), which stands for the paper's massless foot:

- the pinned stance dynamics of eq. (1) in the paper's nine coordinates (the 9 x 9 block of
  M11 and the first 9 entries of c11, gravity and velocity terms included: as the foot's mass
  goes to zero the swing ankle decouples and this block is the paper's M_L, c_L);
- the linearizing torques of the paper's nine joints, u = M11 q̈11 + c11 with q̈11 such that
  ÿ = 0 for the 11 outputs (stance foot held);
- the rigid impact map's q̇⁺ and impulse at the touchdown states of the drop experiments.

Measured (seeded, these states): M9 0.8-0.9 %, c9 1.6-2.2 %, u9 0.9-1.9 % (at most 0.9 N·m);
q̇⁺ median 3.6 % of the jump (kinetic-energy norm 2.8 %, max 8.5 %), force impulse 7.3 % median,
8.6 % max.  The bounds below are these numbers with some room; docs/impact.md has the table.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from contourwalk.analysis.impactcheck import make_cases
from contourwalk.control.bezier import Bezier
from contourwalk.control.outputs import OutputFunction
from contourwalk.model import coords
from contourwalk.model.biped import Biped, ModelParams
from contourwalk.model.impact import rigid_impact
from contourwalk.model.kinematics import Kinematics

LIGHT = 1e-3  # kg: the stand-in for the paper's massless foot


def simple_gait() -> dict[str, Bezier]:
    """The hand-made gait of test_outputs (order 5, step 0.3 m, rows 0-2 zero)."""
    a = np.zeros((7, 6))
    a[3] = np.linspace(-0.15, 0.15, 6)
    a[4] = [-0.15, -0.16, -0.165, -0.165, -0.16, -0.15]
    a[5] = [0.0, 0.05, 0.09, 0.09, 0.05, 0.0]
    a[6] = [0.76, 0.765, 0.77, 0.772, 0.765, 0.76]
    aR = a.copy()
    aR[4] *= -1.0
    return {"L": Bezier(a, -0.15, 0.15), "R": Bezier(aR, -0.15, 0.15)}


@pytest.fixture(scope="module")
def bipeds():
    heavy = Biped()
    light = Biped(ModelParams(foot_mass=LIGHT))
    assert heavy.params.foot_mass == 0.3
    assert light.model.body_inertia[light.foot["L"]].max() < 1e-5  # box inertia: 1.2e-6 .. 5.2e-6 kg·m²
    return heavy, light


def stance_terms(biped, phi, qpos, qvel, stance):
    """(M11, c11, u11): the pinned dynamics and the torques giving ÿ = 0 (q11 order)."""
    m = biped.model
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = qpos, qvel
    mujoco.mj_forward(m, d)
    kin = Kinematics(biped).update(d)
    out = OutputFunction(biped, phi)
    out.bind(d)
    x_st = float(d.site_xpos[biped.sole[stance]][0])
    _, _, J, drift = out.evaluate(kin, stance, x_st, 0.0, (kin.points["hip"].p[0], 0.0, 0.0))
    T, a0 = coords.pinned_basis(biped, kin, stance)
    qdd11 = np.linalg.solve(J @ T, -drift - J @ a0)  # ÿ = J (T q̈11 + a0) + drift = 0
    M11, c11 = coords.pinned_dynamics(biped, d, stance)
    return M11, c11, M11 @ qdd11 + c11


def test_foot_mass_moves_the_stance_dynamics_and_torques_by_about_two_percent(bipeds):
    heavy, light = bipeds
    phi = simple_gait()
    rng = np.random.default_rng(0)
    d = mujoco.MjData(heavy.model)
    rows = []
    for i in range(12):
        stance = "LR"[i % 2]
        sg = 1.0 if stance == "L" else -1.0
        theta = rng.uniform(-0.12, 0.12)
        q = coords.inverse_map(heavy, theta, -sg * 0.15, phi[stance](theta), stance)
        coords.qpos_from_paper(heavy, q, stance, data=d)
        d.qvel[:] = coords.qvel_from_paper(heavy, d, rng.normal(0, 0.5, 9), stance)
        Mh, ch, uh = stance_terms(heavy, phi, d.qpos, d.qvel, stance)
        Ml, cl, ul = stance_terms(light, phi, d.qpos, d.qvel, stance)
        rows.append((np.linalg.norm(Mh[:9, :9] - Ml[:9, :9]) / np.linalg.norm(Ml[:9, :9]),
                     np.linalg.norm(ch[:9] - cl[:9]) / np.linalg.norm(cl[:9]),
                     np.linalg.norm(uh[:9] - ul[:9]) / np.linalg.norm(ul[:9]),
                     np.abs(uh[:9] - ul[:9]).max(), np.abs(uh[9:]).max(), np.abs(ul[9:]).max()))
    r = np.array(rows)
    print("\nfoot 0.3 kg against 1e-3 kg, 12 gait-like stance states (median / max):")
    for k, name in enumerate(("M9 (Frobenius)", "c9", "u9 (the paper's joints)")):
        print(f"  {name:<24s} {100 * np.median(r[:, k]):5.2f} % / {100 * r[:, k].max():5.2f} %")
    print(f"  max |u9 difference| {r[:, 3].max():.2f} N·m; swing-ankle torques {r[:, 4].max():.1e} N·m "
          f"(0.3 kg) and {r[:, 5].max():.1e} N·m (1e-3 kg)")
    assert r[:, 0].max() < 0.015  # measured 0.93 %
    assert r[:, 1].max() < 0.03  # measured 2.2 %
    assert r[:, 2].max() < 0.03  # measured 1.9 %
    assert r[:, 3].max() < 1.5  # N·m, measured 0.91
    # the comparison is not vacuous: a 0.3 kg foot does change the model
    assert r[:, 0].min() > 1e-3 and r[:, 1].min() > 1e-3


def test_foot_mass_moves_the_impact_map_by_a_few_percent(bipeds):
    heavy, light = bipeds
    cases, _ = make_cases(24, seed=0)  # inside the map's assumptions with 0.3 kg feet
    rows = []
    changed = 0
    for c in cases:
        res = []
        for b in (heavy, light):
            d = mujoco.MjData(b.model)
            d.qpos[:], d.qvel[:] = c.qpos, c.qvel
            mujoco.mj_forward(b.model, d)
            res.append(rigid_impact(b, d, c.landing))
        M = np.zeros((light.model.nv, light.model.nv))
        mujoco.mj_fullM(light.model, d, M)  # the light model's inertia: the metric of the jump
        h, lt = res
        e, jump = h.qvel_post - lt.qvel_post, lt.qvel_post - lt.qvel_pre
        rows.append((np.linalg.norm(e) / np.linalg.norm(jump), np.sqrt((e @ M @ e) / (jump @ M @ jump)),
                     np.linalg.norm(h.impulse[:3] - lt.impulse[:3]) / np.linalg.norm(lt.impulse[:3])))
        changed += h.assumptions_hold != lt.assumptions_hold
    r = np.array(rows)
    print("\nrigid impact map, foot 0.3 kg against 1e-3 kg, 24 touchdowns (median / max):")
    for k, name in enumerate(("q̇⁺ (MuJoCo qvel)", "q̇⁺ (kinetic-energy norm)", "force impulse")):
        print(f"  {name:<26s} {100 * np.median(r[:, k]):5.2f} % / {100 * r[:, k].max():5.2f} %")
    print(f"  the map's assumptions hold for one foot mass and not the other in {changed} of 24")
    assert changed <= 2  # measured 1 (old stance foot at -0.003 m/s with the light foot)
    assert np.median(r[:, 0]) < 0.05  # measured 3.6 %
    assert np.median(r[:, 1]) < 0.04 and r[:, 1].max() < 0.12  # measured 2.8 % / 8.5 %
    assert np.median(r[:, 2]) < 0.10 and r[:, 2].max() < 0.12  # measured 7.3 % / 8.6 %
    assert np.median(r[:, 2]) > 0.03  # the landing foot's own momentum is part of the impulse
