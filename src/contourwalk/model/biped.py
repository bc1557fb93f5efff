"""The biped plant: loading the MJCF with the project's parameters, and named indices.

The robot is ``mjcf/biped.xml`` inside ``mjcf/scene.xml``, which alone is the default model.
:class:`~contourwalk.config.model_params.ModelParams` holds every parameter that a scenario may change (foot size and mass, timestep,
contact parameters); its defaults are read from the MJCF, and :func:`build_spec` applies a
scenario's values to it through :class:`mujoco.MjSpec`.

Coordinates (see README.md, "Coordinates"): MuJoCo's ``qpos`` is the pelvis free joint (7) and
the 11 hinges in the order of :data:`HINGES`; ``qvel`` has 6 base dofs and the 11 hinge dofs in
the same order; ``ctrl`` drives the 11 hinges in that order (so ``B = [0_{6x11}; I_11]``).
``ModelParams(robot="yaw")`` is the hip-yaw biped (``mjcf/biped_yaw.xml``): 13 hinges, :data:`HINGES_YAW`.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from contourwalk.config.errors import ConfigError
from contourwalk.config.mjcf import MJCF_DIR, PAPER, SCENE_XML
from contourwalk.config.model_params import ModelParams

# the robots a scenario may name (model.robot): the paper's 9-joint biped, and the hip-yaw biped
SCENES = {"paper": SCENE_XML, "yaw": MJCF_DIR / "scene_yaw.xml"}


def scene_path(robot: str) -> Path:
    """The scene file of a robot (SCENE_XML read at call time for the paper's)."""
    return SCENE_XML if robot == "paper" else SCENES[robot]

SIDES = ("L", "R")
LEG_JOINTS = ("hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
HINGES = ("trunk",) + tuple(f"{j}_{s}" for s in SIDES for j in LEG_JOINTS)
LEG_JOINTS_YAW = ("hip_roll", "hip_pitch", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")
HINGES_YAW = ("trunk",) + tuple(f"{j}_{s}" for s in SIDES for j in LEG_JOINTS_YAW)
ROBOT_HINGES = {"paper": HINGES, "yaw": HINGES_YAW}



def other(side: str) -> str:
    """The other leg: 'L' -> 'R', 'R' -> 'L'."""
    return "R" if side == "L" else "L"


def build_spec(params: ModelParams, support: str = "held") -> mujoco.MjSpec:
    """The scene's MjSpec with ``params`` applied; with ``support="contact"`` (the ground alone) without
    the stance welds and their mocap anchors, so that nothing but the contacts can hold a foot."""
    spec = mujoco.MjSpec.from_file(str(scene_path(params.robot)))
    p = params
    spec.option.timestep = p.timestep
    spec.option.gravity = [0.0, 0.0, -p.gravity]
    for side, sgn in (("L", 1.0), ("R", -1.0)):
        g = spec.geom(f"foot_{side}")
        g.size = [p.foot_length / 2, p.foot_width / 2, p.foot_thickness / 2]
        g.pos = [p.foot_forward, -sgn * p.foot_inset, -p.foot_thickness / 2]
        g.friction = [p.friction, float(g.friction[1]), float(g.friction[2])]  # torsional, rolling: the MJCF's
        g.solref = list(p.contact_solref)
        g.solimp = list(p.contact_solimp)
        b = spec.body(f"foot_{side}")
        b.mass = p.foot_mass
        b.ipos = [p.foot_forward, -sgn * p.foot_inset, -p.foot_thickness / 2]
        # solid-box inertia of the foot about its centre
        a, bw, c = p.foot_length, p.foot_width, p.foot_thickness
        b.inertia = [p.foot_mass / 12 * (bw**2 + c**2), p.foot_mass / 12 * (a**2 + c**2),
                     p.foot_mass / 12 * (a**2 + bw**2)]
        spec.site(f"sole_{side}").pos = [0.0, 0.0, -p.foot_thickness]
        spec.body(f"anchor_{side}").pos = [0.0, sgn * PAPER["w"] / 2, p.foot_thickness]
        eq = spec.equality(f"hold_{side}")
        eq.solref = list(p.weld_solref)
        eq.solimp = list(p.weld_solimp)
        for link in ("thigh", "shin"):
            bb = spec.body(f"{link}_{side}")
            bb.mass = bb.mass * p.mass_scale
    spec.body("trunk").mass = spec.body("trunk").mass * p.mass_scale
    if support == "contact":
        for side in SIDES:
            spec.delete(spec.equality(f"hold_{side}"))
            spec.delete(spec.body(f"anchor_{side}"))
    floor = spec.geom("floor")
    floor.friction = [p.friction, float(floor.friction[1]), float(floor.friction[2])]
    floor.solref = list(p.contact_solref)
    floor.solimp = list(p.contact_solimp)
    return spec


@dataclass
class Biped:
    """A compiled biped model with named indices.

    Attributes are MuJoCo ids and addresses; ``dof[name]`` is the qvel index of hinge ``name``,
    ``qadr[name]`` its qpos index.  ``sole[s]``/``foot[s]``/``hip_site[s]`` per side ``s``.
    """

    params: ModelParams = field(default_factory=ModelParams)
    support: str = "held"  # "contact": no welds and no anchors in the model (build_spec)
    model: mujoco.MjModel = field(init=False)

    def __post_init__(self) -> None:
        try:
            self.model = build_spec(self.params, self.support).compile()
        except ValueError as exc:  # a malformed MJCF (MuJoCo's XML and compile errors)
            raise ConfigError(str(scene_path(self.params.robot)), None, f"MJCF does not compile: {exc}") from None
        m = self.model
        jid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
        self.robot = self.params.robot
        self.hinges = hinges = ROBOT_HINGES[self.robot]
        self.dof = {n: int(m.jnt_dofadr[jid(n)]) for n in hinges}
        self.qadr = {n: int(m.jnt_qposadr[jid(n)]) for n in hinges}
        self.act = {n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in hinges}
        assert [self.dof[n] for n in hinges] == list(range(6, 6 + len(hinges))), "hinge dofs must follow the base"
        assert [self.act[n] for n in hinges] == list(range(len(hinges))), "actuators must follow the hinges"
        site = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, n)
        body = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n)
        self.site_hip = site("hip")
        self.site_trunk_top = site("trunk_top")
        self.hip_site = {s: site(f"hip_{s}") for s in SIDES}
        self.sole = {s: site(f"sole_{s}") for s in SIDES}
        self.foot = {s: body(f"foot_{s}") for s in SIDES}
        self.foot_geom = {s: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"foot_{s}") for s in SIDES}
        self.floor_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        self.pelvis = body("pelvis")
        held = self.support != "contact"
        self.anchor_mocap = {s: int(m.body_mocapid[body(f"anchor_{s}")]) for s in SIDES} if held else {}
        self.weld = {s: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, f"hold_{s}") for s in SIDES} if held else {}
        self.nv = m.nv
        self.nu = m.nu

    def gait_hash(self) -> str:
        """The hash a gait for this robot records: :meth:`hash`, but for the hip-yaw biped its paper
        twin's: with both yaw hinges at zero it is the paper's biped, so it walks the paper's gaits."""
        return Biped(self.params.replace(robot="paper"), self.support).hash() if self.robot != "paper" else self.hash()

    @property
    def total_mass(self) -> float:
        return float(self.model.body_subtreemass[self.pelvis])

    def make_data(self) -> mujoco.MjData:
        return mujoco.MjData(self.model)

    def hash(self) -> str:
        """A short hash of what the rigid-body dynamics depend on, read off the compiled model.

        A gait records it; a gait made for another robot is refused on load.  It covers the
        kinematic tree (body and joint frames, joint axes), masses and inertias, the feet's sizes
        and the gravity; contact, weld and solver parameters and the timestep do not change the
        rigid model (or the gait's hybrid invariance) and are left out.  Nor do the stance welds and
        their mocap anchors: a ``support="contact"`` model has the hash of its held twin.
        """
        if self.support == "contact":
            return Biped(self.params).hash()
        m = self.model
        feet = [self.foot_geom[s] for s in SIDES]
        parts = [m.body_parentid, m.body_pos, m.body_quat, m.body_mass, m.body_inertia, m.body_ipos,
                 m.body_iquat, m.jnt_type, m.jnt_bodyid, m.jnt_pos, m.jnt_axis, m.dof_armature,
                 m.geom_size[feet], m.geom_pos[feet], m.site_pos, m.opt.gravity]
        h = hashlib.sha256()
        for a in parts:
            h.update(np.round(np.asarray(a, dtype=float), 12).tobytes())
        return h.hexdigest()[:16]


def yaw_state(paper: Biped, yaw: Biped, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A state (qpos, qvel) of the 9-joint biped as the hip-yaw biped's, both yaw hinges at zero."""
    q, v = np.zeros(yaw.model.nq), np.zeros(yaw.nv)
    q[:7], v[:6] = qpos[:7], qvel[:6]
    for n in paper.hinges:
        q[yaw.qadr[n]], v[yaw.dof[n]] = qpos[paper.qadr[n]], qvel[paper.dof[n]]
    return q, v
