"""The rigid impact map of eq. (2), checked against its own assumptions.

At touchdown the swing foot lands flat and becomes fixed (a 6-D inelastic constraint on the
landing foot's sole), the old stance foot leaves the ground (no impulse on it), then the
coordinates swap (stance <- swing).  With J the landing foot's 6 x nv Jacobian at its sole:

    Λ   = -(J M⁻¹ Jᵀ)⁻¹ J q̇⁻            impulse [force N·s (3); moment N·m·s about the sole point (3)]
    q̇⁺  = q̇⁻ + M⁻¹ Jᵀ Λ = (I - M⁻¹Jᵀ(JM⁻¹Jᵀ)⁻¹J) q̇⁻

in MuJoCo's floating-base coordinates (where the swap is only a relabelling, see
:func:`contourwalk.hybrid.reset.paper_reset_map`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from contourwalk.model import foot
from contourwalk.model.biped import Biped, other
from contourwalk.model.kinematics import Kinematics


@dataclass
class ImpactResult:
    """What the rigid impact map gives, and whether its assumptions hold."""

    qvel_pre: np.ndarray
    qvel_post: np.ndarray
    impulse: np.ndarray  # [F (3) N·s, moment about the sole point (3) N·m·s], world frame
    landing: str
    normal_impulse: float = 0.0
    friction_ratio: float = 0.0  # |Λ_xy| / Λ_z
    cop: np.ndarray = field(default_factory=lambda: np.zeros(2))  # impulse centre of pressure, m (sole frame)
    cop_margin: float = 0.0  # m, positive inside the sole rectangle
    old_stance_vz_min: float = 0.0  # m/s, lowest vertical speed of the old stance sole's corners
    assumptions_hold: bool = False
    violations: list[str] = field(default_factory=list)


def sole_corners(biped: Biped, side: str) -> np.ndarray:
    """The four sole corners of foot ``side`` in its body frame (4, 3), m (:func:`foot.sole_corners`)."""
    return foot.sole_corners(biped.params, side)


def cop_margin(biped: Biped, side: str, cop: np.ndarray) -> float:
    """Signed distance (m) of a centre of pressure (sole frame, relative to the sole site) to the
    sole rectangle's boundary: positive inside, negative outside (:func:`foot.cop_margin`)."""
    return foot.cop_margin(biped.params, side, cop)


def impulse_map(M: np.ndarray, J: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rigid impact of eq. (2) with the landing foot's 6 x nv Jacobian J: the impulse
    λ = -(J M⁻¹ Jᵀ)⁻¹ J q̇⁻ that stops the foot, and q̇⁺ = q̇⁻ + M⁻¹ Jᵀ λ.  ``qvel`` (nv,) or (nv, k)
    columns (the map is linear in q̇⁻)."""
    MinvJT = np.linalg.solve(M, J.T)
    lam = -np.linalg.solve(J @ MinvJT, J @ qvel)
    return qvel + MinvJT @ lam, lam


def mass_matrix(biped: Biped, data: mujoco.MjData, out: np.ndarray | None = None) -> np.ndarray:
    """M (nv, nv) at the state in ``data`` (its position stage current), into ``out`` if given."""
    nv = biped.model.nv
    M = np.zeros((nv, nv)) if out is None else out
    mujoco.mj_fullM(biped.model, data, M)
    return M


def rigid_impact(biped: Biped, data: mujoco.MjData, landing: str, mu: float | None = None,
                 kin: Kinematics | None = None, M: np.ndarray | None = None) -> ImpactResult:
    """The rigid impact map at the state in ``data`` (kinematics must be current).

    ``landing`` is the foot that touches down; mu defaults to the model's friction.  ``kin`` (a
    :class:`Kinematics` updated on ``data``) and ``M`` (:func:`mass_matrix` of ``data``) may be
    given, else they are computed (``kin`` with an mj_forward first).
    """
    m = biped.model
    mu = biped.params.friction if mu is None else mu
    if kin is None:
        mujoco.mj_forward(m, data)
        kin = Kinematics(biped).update(data)
    M = mass_matrix(biped, data) if M is None else M
    J, _ = kin.foot_jacobian(landing)
    qv = data.qvel.copy()
    qpost, lam = impulse_map(M, J, qv)
    res = ImpactResult(qvel_pre=qv, qvel_post=qpost, impulse=lam, landing=landing)
    # assumptions of the map: positive normal impulse inside the friction cone, CoP in the sole,
    # old stance foot not driven into the ground
    R = kin.frames[f"foot_{landing}"].R
    F = R.T @ lam[:3]
    Tq = R.T @ lam[3:]
    res.normal_impulse = float(F[2])
    res.friction_ratio = float(np.hypot(F[0], F[1]) / F[2]) if F[2] > 0 else np.inf
    if F[2] > 0:
        res.cop = foot.cop_from_wrench(F, Tq)
    res.cop_margin = cop_margin(biped, landing, res.cop) if F[2] > 0 else -np.inf
    old = other(landing)
    Jold = np.zeros((3, m.nv))
    Jr = np.zeros((3, m.nv))
    mujoco.mj_jacBody(m, data, Jold, Jr, biped.foot[old])
    vb, wb = Jold @ qpost, Jr @ qpost
    Rold = data.xmat[biped.foot[old]].reshape(3, 3)
    vz = []
    for c in sole_corners(biped, old):  # the corner's z velocity: (v + ω × R c)_z
        r = Rold @ c
        vz.append(float(vb[2] + (wb[0] * r[1] - wb[1] * r[0])))
    res.old_stance_vz_min = min(vz)
    if F[2] <= 0:
        res.violations.append("normal impulse not positive")
    elif res.friction_ratio > mu:
        res.violations.append(f"friction ratio {res.friction_ratio:.3f} > mu {mu}")
    if F[2] > 0 and res.cop_margin < 0:
        res.violations.append(f"impulse centre of pressure {res.cop_margin * 1e3:.1f} mm outside the sole")
    if res.old_stance_vz_min < -1e-6:
        res.violations.append(f"old stance foot driven into the ground ({res.old_stance_vz_min:.3f} m/s)")
    res.assumptions_hold = not res.violations
    return res


@dataclass
class DoubleSupportImpact:
    """The impact with the trailing (old stance) foot kept on the ground where it can be: both feet's sole
    motions stopped (12 constraints, their least-squares impulse: the two flat feet's constraints are
    nearly dependent, see contourwalk.control.double_support), unless the trailing foot's normal impulse
    would pull it down, when it lifts and the single-support map applies (a unilateral contact)."""

    qvel_post: np.ndarray
    impulse: np.ndarray  # (12,) [landing foot (6); trailing foot (6)], world axes, about the sole points
    trailing_kept: bool  # the trailing foot's normal impulse is positive: it stays on the ground


def double_support_impact(biped: Biped, data: mujoco.MjData, landing: str, kin: Kinematics | None = None,
                          single: ImpactResult | None = None, M: np.ndarray | None = None) -> DoubleSupportImpact:
    """The double-support impact map at the state in ``data``: Λ = −(J M⁻¹ Jᵀ)⁺ J q̇⁻ with J both feet's
    6 × nv Jacobians at their soles, q̇⁺ = q̇⁻ + M⁻¹ Jᵀ Λ; if the trailing foot's normal impulse is not
    positive, the single-support map (``single``, else computed) instead.  ``kin`` and ``M`` as for
    :func:`rigid_impact`."""
    m = biped.model
    if kin is None:
        mujoco.mj_forward(m, data)
        kin = Kinematics(biped).update(data)
    old = other(landing)
    M = mass_matrix(biped, data) if M is None else M
    J = np.vstack([kin.foot_jacobian(landing)[0], kin.foot_jacobian(old)[0]])
    qv = data.qvel.copy()
    MinvJT = np.linalg.solve(M, J.T)
    lam = -np.linalg.lstsq(J @ MinvJT, J @ qv, rcond=1e-9)[0]
    R_old = kin.frames[f"foot_{old}"].R
    if float((R_old.T @ lam[6:9])[2]) > 0.0:
        return DoubleSupportImpact(qv + MinvJT @ lam, lam, True)
    single = single if single is not None else rigid_impact(biped, data, landing, kin=kin)
    return DoubleSupportImpact(single.qvel_post, np.r_[single.impulse, np.zeros(6)], False)
