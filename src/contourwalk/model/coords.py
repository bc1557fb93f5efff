"""The paper's coordinates q ∈ R^9 against MuJoCo's qpos/qvel, the L/R mirror, the pinned model,
and the inverse map D of the paper's remark (Sec. III).

Paper coordinates for stance leg ``s`` and swing leg ``o`` (the figure is not in the text; this
is the documented reading, see README "Coordinates"):

    q = [ankle_roll_s, ankle_pitch_s, knee_s, hip_pitch_s, hip_roll_s,
         hip_roll_o, hip_pitch_o, knee_o, trunk]                       (q1 ... q9)

each the MuJoCo hinge angle of that name (same sign), ordered from the stance foot up.
MuJoCo has two more hinges, the swing ankle's pitch and roll (the paper's foot is massless);
``q11 = [q, ankle_pitch_o, ankle_roll_o]`` are the coordinates of the pinned model in which the
stance foot is fixed flat on the ground.

Mirror (the paper's w -> -w): reflecting a configuration in the sagittal plane swaps the legs
and negates every roll angle, ``q11_R = S q11_L`` with S = diag(±1) from :data:`MIRROR_SIGNS`;
so M_R(S q) = S M_L(q) S, c_R(S q, S q̇) = S c_L(q, q̇) and Δ_R = S Δ_L S.
"""

from __future__ import annotations

import mujoco
import numpy as np

from contourwalk.model.biped import PAPER, Biped, other
from contourwalk.model.kinematics import Kinematics

PAPER_JOINTS = ("ankle_roll", "ankle_pitch", "knee", "hip_pitch", "hip_roll",
                "hip_roll", "hip_pitch", "knee", "trunk")
SWING_ANKLE = ("ankle_pitch", "ankle_roll")
MIRROR_SIGNS = np.array([-1, 1, 1, 1, -1, -1, 1, 1, 1, 1, -1], dtype=float)


def q11_names(stance: str) -> list[str]:
    """MuJoCo hinge names of q11 (the paper's q9 plus the swing ankle) for a stance leg."""
    o = other(stance)
    sides = [stance] * 5 + [o] * 3
    names = [f"{j}_{s}" for j, s in zip(PAPER_JOINTS[:8], sides)] + ["trunk"]
    return names + [f"{j}_{o}" for j in SWING_ANKLE]


def q11_dofs(biped: Biped, stance: str) -> np.ndarray:
    """qvel indices of q11 for a stance leg."""
    return np.array([biped.dof[n] for n in q11_names(stance)])


def q11_qadr(biped: Biped, stance: str) -> np.ndarray:
    return np.array([biped.qadr[n] for n in q11_names(stance)])


def paper_q(biped: Biped, qpos: np.ndarray, stance: str) -> np.ndarray:
    """The paper's q ∈ R^9 from MuJoCo's qpos (rad)."""
    return np.asarray(qpos)[q11_qadr(biped, stance)[:9]].copy()


def _quat_from_mat(R: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R).ravel())
    return q


def place_on_stance_foot(biped: Biped, data: mujoco.MjData, stance: str,
                         foot_xy: tuple[float, float] = (0.0, 0.0)) -> None:
    """Set the free joint so that the stance sole lies flat at (x, y, 0), facing +X_w.

    The hinge angles in ``data.qpos`` are kept; ``mj_kinematics`` is run.
    """
    m = biped.model
    data.qpos[0:3] = 0.0
    data.qpos[3:7] = [1, 0, 0, 0]
    mujoco.mj_kinematics(m, data)
    fb = biped.foot[stance]
    Rf = data.xmat[fb].reshape(3, 3).copy()
    pf = data.xpos[fb].copy()
    # target foot frame: identity rotation, origin thickness above (x, y, 0)
    target_p = np.array([foot_xy[0], foot_xy[1], biped.params.foot_thickness])
    # base_world = T_target * T_foot^-1 (base currently identity)
    Rb = Rf.T
    pb = target_p - Rb @ pf
    data.qpos[0:3] = pb
    data.qpos[3:7] = _quat_from_mat(Rb)
    mujoco.mj_kinematics(m, data)


def level_swing_ankle(biped: Biped, data: mujoco.MjData, stance: str) -> None:
    """Set the swing ankle's pitch and roll so that the swing sole is level (n = e_z)."""
    m = biped.model
    o = other(stance)
    mujoco.mj_kinematics(m, data)
    # rotation of the shin of the swing leg (parent of the foot body)
    shin = m.body_parentid[biped.foot[o]]
    Rpre = data.xmat[shin].reshape(3, 3)
    u = Rpre.T @ np.array([0.0, 0.0, 1.0])
    # R_y(a) R_x(b) e_z = (sin a cos b, -sin b, cos a cos b) = u
    b = -np.arcsin(np.clip(u[1], -1, 1))
    a = np.arctan2(u[0], u[2])
    data.qpos[biped.qadr[f"ankle_pitch_{o}"]] = a
    data.qpos[biped.qadr[f"ankle_roll_{o}"]] = b
    mujoco.mj_kinematics(m, data)


def qpos_from_paper(biped: Biped, q: np.ndarray, stance: str, foot_xy=(0.0, 0.0),
                    data: mujoco.MjData | None = None) -> np.ndarray:
    """MuJoCo qpos from the paper's q ∈ R^9 (stance foot flat at foot_xy, swing foot level).

    ``q`` may also have 11 entries (q11), in which case the swing ankle angles are taken as given.
    """
    d = data if data is not None else mujoco.MjData(biped.model)
    q = np.asarray(q, dtype=float)
    d.qpos[:] = 0.0
    d.qpos[q11_qadr(biped, stance)[: len(q)]] = q
    if len(q) == 9:
        # the pelvis pose matters for the swing foot's orientation: place first, then level
        place_on_stance_foot(biped, d, stance, foot_xy)
        level_swing_ankle(biped, d, stance)
    place_on_stance_foot(biped, d, stance, foot_xy)
    return d.qpos.copy()


def pinned_basis(biped: Biped, kin: Kinematics, stance: str) -> tuple[np.ndarray, np.ndarray]:
    """T (nv, 11) with qvel = T q̇11 when the stance foot is fixed, and a0 (nv,) with
    q̈ = T q̈11 + a0 (the base acceleration that keeps the foot fixed: J q̈ + J̇ q̇ = 0)."""
    nv = biped.nv
    Jst, dst = kin.foot_jacobian(stance)
    Jb, Jj = Jst[:, :6], Jst[:, 6:]
    dofs = q11_dofs(biped, stance)
    P = np.zeros((nv, 11))
    P[dofs, np.arange(11)] = 1.0
    T = P.copy()
    T[:6] = -np.linalg.solve(Jb, Jj @ P[6:])
    a0 = np.zeros(nv)
    a0[:6] = -np.linalg.solve(Jb, dst)
    return T, a0


def qvel_from_paper(biped: Biped, data: mujoco.MjData, qdot: np.ndarray, stance: str) -> np.ndarray:
    """MuJoCo qvel from the paper's q̇ (9) or q̇11 (11), stance foot at rest.

    With 9 entries, the swing ankle rates keep the swing sole level (ṅ_x = ṅ_y = 0).
    ``data`` holds the configuration (qpos); its kinematics are recomputed.
    """
    m = biped.model
    qdot = np.asarray(qdot, dtype=float)
    mujoco.mj_forward(m, data)
    kin = Kinematics(biped)
    data.qvel[:] = 0.0
    kin.update(data)
    T, _ = pinned_basis(biped, kin, stance)
    if len(qdot) == 11:
        return T @ qdot
    # swing ankle rates: n = R e_z, ṅ = ω × n; rows x, y of -[n]x Jr (T [qdot; r]) = 0
    o = other(stance)
    fr = kin.frames[f"foot_{o}"]
    n = fr.R[:, 2]
    skew = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    Jn = (-skew @ fr.Jr)[:2] @ T  # (2, 11)
    r = -np.linalg.solve(Jn[:, 9:], Jn[:, :9] @ qdot)
    return T @ np.concatenate([qdot, r])


def pinned_dynamics(biped: Biped, data: mujoco.MjData, stance: str):
    """The pinned 11-DoF model of the stance phase, eq. (1): M11 q̈11 + c11 = B11 u.

    Returns (M11, c11) at the state in ``data`` (qvel must keep the stance foot at rest),
    computed from MuJoCo's mj_fullM and qfrc_bias: M11 = Tᵀ M T, c11 = Tᵀ (M a0 + qfrc_bias).
    Gravity and velocity terms included; units N·m and kg·m².
    """
    m = biped.model
    mujoco.mj_forward(m, data)
    kin = Kinematics(biped).update(data)
    T, a0 = pinned_basis(biped, kin, stance)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, data, M)
    return T.T @ M @ T, T.T @ (M @ a0 + data.qfrc_bias)


# ---------------------------------------------------------------- inverse map D (Sec. III remark)

def leg_ik(d: np.ndarray, l_upper: float, l_lower: float, clip: bool = False) -> tuple[float, float, float]:
    """(hip roll, hip pitch, knee) placing the ankle at d = ankle - hip joint (pelvis frame, m).

    Knee flexion is positive.  A target out of reach raises ValueError, or with ``clip`` is pulled
    onto the reach sphere (for an optimizer's line searches, whose knee constraint reports it).
    """
    dx, dy, dz = d
    L = np.hypot(dy, dz)
    roll = np.arctan2(dy, -dz)  # R_x(roll) (px, 0, -L) = d
    px, pz = dx, -L
    D2 = px * px + pz * pz
    cb = (D2 - l_upper**2 - l_lower**2) / (2 * l_upper * l_lower)
    if clip:
        cb = float(np.clip(cb, -1.0, 1.0))
    elif not -1.0 <= cb <= 1.0:
        raise ValueError(f"leg target at {np.sqrt(D2):.3f} m is out of reach")
    beta = np.arccos(cb)
    A, B = l_upper + l_lower * np.cos(beta), l_lower * np.sin(beta)
    alpha = np.arctan2(-px, -pz) - np.arctan2(B, A)
    return float(roll), float(alpha), float(beta)


def inverse_map(biped: Biped, xbar_h: float, ybar_h: float, h_c: np.ndarray, stance: str,
                clip: bool = False) -> np.ndarray:
    """D: (x̄_h, ȳ_h, h_c) -> q ∈ R^9, for q9 = theta_r,h = theta_p,h = 0 (pelvis level, trunk upright).

    h_c = [q9, theta_rh, theta_ph, x_h2sw, y_h2sw, z_sw, z_h] (eq. 8); its first three entries
    must be zero.  Lengths in m, angles in rad.  The stance sole is at the origin.  ``clip``: a leg out
    of reach is pulled straight instead of raising ValueError.
    """
    h_c = np.asarray(h_c, dtype=float)
    if np.any(np.abs(h_c[:3]) > 1e-12):
        raise ValueError("the inverse map D needs q9 = theta_r,h = theta_p,h = 0")
    l1, l2, w = PAPER["l1"], PAPER["l2"], PAPER["w"]
    thk = biped.params.foot_thickness
    sgn = 1.0 if stance == "L" else -1.0
    hip = np.array([xbar_h, ybar_h, h_c[6]])
    hip_st = hip + [0, sgn * w / 2, 0]
    hip_sw = hip - [0, sgn * w / 2, 0]
    ankle_st = np.array([0.0, 0.0, thk])
    # swing ankle above the swing sole: (x_h2sw, y_h2sw) from the hip, z_sw above the floor
    ankle_sw = np.array([hip[0] + h_c[3], hip[1] + h_c[4], h_c[5] + thk])
    r_st, a_st, b_st = leg_ik(ankle_st - hip_st, l2, l1, clip=clip)
    r_sw, a_sw, b_sw = leg_ik(ankle_sw - hip_sw, l2, l1, clip=clip)
    # stance foot flat: ankle pitch = -(hip pitch + knee), ankle roll = -hip roll
    return np.array([-r_st, -(a_st + b_st), b_st, a_st, r_st, r_sw, a_sw, b_sw, 0.0])
