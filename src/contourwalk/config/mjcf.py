"""The MJCF files (mjcf/scene.xml with mjcf/biped.xml) and the parameters they write: the paper's link
masses and lengths (Sec. VI) and the defaults of ModelParams.  Lengths in m, masses in kg, times in s."""

from __future__ import annotations

from pathlib import Path

import mujoco

MJCF_DIR = Path(__file__).resolve().parents[1] / "mjcf"
if not MJCF_DIR.exists():  # editable install / source checkout: mjcf/ at the repository top
    MJCF_DIR = Path(__file__).resolve().parents[3] / "mjcf"
SCENE_XML = MJCF_DIR / "scene.xml"



def mjcf_paper_parameters(path: Path = SCENE_XML) -> dict[str, float]:
    """The paper's parameters (Sec. VI) as the MJCF writes them: link masses m1 (lower limb), m2
    (upper limb), mT (trunk) in kg; lengths l1 (lower limb), l2 (upper limb), l3 (trunk) and the hip
    width w in m."""
    spec = mujoco.MjSpec.from_file(str(path))
    body = spec.body
    return {"m1": float(body("shin_L").mass), "m2": float(body("thigh_L").mass),
            "mT": float(body("trunk").mass), "l1": 0.0 - float(body("foot_L").pos[2]),
            "l2": 0.0 - float(body("shin_L").pos[2]), "l3": float(spec.site("trunk_top").pos[2]),
            "w": 2 * float(body("thigh_L").pos[1])}


PAPER = mjcf_paper_parameters()  # m1 = 3, m2 = 6, mT = 20 kg; l1 = l2 = 0.4, l3 = 0.8, w = 0.3 m


def mjcf_defaults(path: Path = SCENE_XML) -> dict:
    """The model parameters written in the MJCF (the left foot, its weld, the options): the defaults
    of :class:`ModelParams`.  Lengths in m, masses in kg, times in s."""
    spec = mujoco.MjSpec.from_file(str(path))
    g, eq = spec.geom("foot_L"), spec.equality("hold_L")
    return {
        "foot_length": 2 * float(g.size[0]), "foot_width": 2 * float(g.size[1]),
        "foot_thickness": 2 * float(g.size[2]),
        "foot_inset": 0.0 - float(g.pos[1]),  # the left sole's centre sits at y = -inset
        "foot_forward": float(g.pos[0]), "foot_mass": float(spec.body("foot_L").mass),
        "timestep": float(spec.option.timestep),
        "contact_solref": tuple(map(float, g.solref)), "contact_solimp": tuple(map(float, g.solimp)),
        "friction": float(g.friction[0]),
        "weld_solref": tuple(map(float, eq.solref)), "weld_solimp": tuple(map(float, eq.solimp)),
        "gravity": 0.0 - float(spec.option.gravity[2]),
    }
