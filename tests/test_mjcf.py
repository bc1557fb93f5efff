"""The MJCF files are the model: the raw mjcf/scene.xml compiles to exactly the model that
`contourwalk run` simulates with default parameters; the defaults of ModelParams are read from it;
its keyframes are the states they say; its comments cite files that exist."""

import re
import shutil
from pathlib import Path

import mujoco
import numpy as np

from contourwalk.app.runner import build_simulation
from contourwalk.app.scenario import default_scenario_path, load_scenario
from contourwalk.config.mjcf import MJCF_DIR, SCENE_XML, mjcf_defaults, mjcf_paper_parameters
from contourwalk.model.biped import Biped, ModelParams


def numeric_arrays(m: mujoco.MjModel) -> dict[str, np.ndarray]:
    """Every numeric array of an MjModel and of its options."""
    out = {}
    for obj, prefix in ((m, ""), (m.opt, "opt.")):
        for name in dir(obj):
            if name.startswith("_"):
                continue
            v = getattr(obj, name)
            if isinstance(v, (np.ndarray, int, float)) and not isinstance(v, bool) and not callable(v):
                a = np.asarray(v)
                if a.dtype.kind in "fiub":
                    out[prefix + name] = a
    return out


def test_raw_scene_is_the_default_model(biped):
    raw, built = numeric_arrays(mujoco.MjModel.from_xml_path(str(SCENE_XML))), numeric_arrays(biped.model)
    assert raw.keys() == built.keys() and len(raw) > 400
    assert "geom_solref" in raw and "body_inertia" in raw and "eq_solimp" in raw and "opt.timestep" in raw
    differ = [k for k in raw if raw[k].shape != built[k].shape or not np.array_equal(raw[k], built[k])]
    assert differ == []


def test_scenario_parameters_override_the_mjcf(biped):
    b = Biped(ModelParams(friction=0.6, foot_mass=0.4, contact_solref=(0.004, 1.0), timestep=0.0005))
    m, m0 = b.model, biped.model
    feet_floor = [b.foot_geom["L"], b.foot_geom["R"], b.floor_geom]
    assert np.all(m.geom_friction[feet_floor, 0] == 0.6) and np.all(m0.geom_friction[feet_floor, 0] == 0.8)
    assert np.all(m.geom_solref[feet_floor] == [0.004, 1.0])
    feet = [b.foot["L"], b.foot["R"]]
    assert np.all(m.body_mass[feet] == 0.4)
    assert np.allclose(m.body_inertia[feet], m0.body_inertia[feet] * 0.4 / 0.3)  # the box inertia, scaled
    assert m.opt.timestep == 0.0005


def test_defaults_come_from_the_mjcf(tmp_path):
    defaults = mjcf_defaults()
    p = ModelParams()
    assert all(getattr(p, k) == v for k, v in defaults.items())
    assert set(defaults) == set(type(p).model_fields) - {"mass_scale", "robot"}
    # an edit of the MJCF is an edit of the defaults
    for f in MJCF_DIR.glob("*.xml"):
        shutil.copy(f, tmp_path / f.name)
    biped_xml = tmp_path / "biped.xml"
    text = biped_xml.read_text()
    assert text.count('friction="0.8 0.02 0.001"') == 1
    biped_xml.write_text(text.replace('friction="0.8 0.02 0.001"', 'friction="0.7 0.02 0.001"'))
    edited = mjcf_defaults(tmp_path / "scene.xml")
    assert edited["friction"] == 0.7 and {k: v for k, v in edited.items() if k != "friction"} == {
        k: v for k, v in defaults.items() if k != "friction"}


def test_the_mjcf_has_the_papers_robot(biped):
    """Sec. VI: m1 = 3, m2 = 6, mT = 20 kg; l1 = l2 = l3/2 = 0.4 m, w = 0.3 m; the legs mirror each other."""
    assert mjcf_paper_parameters() == {"m1": 3.0, "m2": 6.0, "mT": 20.0, "l1": 0.4, "l2": 0.4, "l3": 0.8, "w": 0.3}
    m = biped.model
    for name in ("thigh", "shin", "foot"):
        left, right = m.body(f"{name}_L").id, m.body(f"{name}_R").id
        assert np.array_equal(m.body_pos[right], m.body_pos[left] * [1, -1, 1])
        assert np.array_equal(m.body_ipos[right], m.body_ipos[left] * [1, -1, 1])
        assert m.body_mass[right] == m.body_mass[left]


def key(m: mujoco.MjModel, name: str) -> int:
    k = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, name)
    assert k >= 0, name
    return k


def test_paper_keyframe_is_the_paper_initial_state(biped):
    sim = build_simulation(load_scenario(default_scenario_path()), duration=0.01)
    m, k = biped.model, key(biped.model, "paper")
    state = {"qpos": sim.d.qpos, "qvel": sim.d.qvel, "mpos": sim.d.mocap_pos, "mquat": sim.d.mocap_quat}
    # on a change of the paper scenario or its gait, paste this into biped.xml's key "paper"
    text = " ".join(f'{n}="' + " ".join("%.12g" % (x + 0.0) for x in np.round(np.ravel(v), 12)) + '"'
                    for n, v in state.items())
    for name, value in state.items():
        assert np.allclose(getattr(m, f"key_{name}")[k], np.ravel(value), rtol=0, atol=1e-11), text


def test_stand_keyframe_stands_on_both_feet(biped):
    m = biped.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, key(m, "stand"))
    mujoco.mj_forward(m, d)
    assert np.all(d.qvel == 0)
    for s in ("L", "R"):
        assert abs(d.site_xpos[biped.sole[s], 2]) < 1e-12  # the sole on the floor
        assert np.allclose(d.xmat[biped.foot[s]], np.eye(3).ravel())  # flat
        assert np.allclose(d.xpos[biped.foot[s]], d.mocap_pos[biped.anchor_mocap[s]])  # at its anchor
    assert d.ncon > 0  # the feet touch the floor


def test_mjcf_cites_files_that_exist():
    root = Path(__file__).resolve().parents[1]  # the repository
    cited = set()
    for f in (root / "mjcf").glob("*.xml"):
        for comment in re.findall(r"<!--(.*?)-->", f.read_text(), flags=re.DOTALL):
            cited |= set(re.findall(r"[\w./-]+\.(?:md|xml|py|yaml)\b", comment))
    assert "mjcf/README.md" in cited and "docs/impact.md" in cited
    missing = [c for c in cited if not (root / c).exists() and not (root / "mjcf" / c).exists()]
    assert missing == []
