"""Test-wide setup and shared fixtures.  MuJoCo picks its OpenGL back-end when it is first imported,
so the headless default must be in the environment before any test module imports mujoco."""

import os

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")
if os.environ["MUJOCO_GL"] in ("egl", "osmesa"):
    os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])


@pytest.fixture(scope="session")
def biped():
    """The default biped (the raw mjcf/scene.xml).  Shared: do not change its model."""
    from contourwalk.model.biped import Biped

    return Biped()


@pytest.fixture(scope="session")
def random_states(biped):
    """``random_states(n, seed)``: n seeded states of the default biped near gait poses, stances
    alternating L, R: a pose from the inverse map, every hinge perturbed (so q9, theta_rh, theta_ph
    are not zero), a tilted and shifted base, random qvel (all 17).  A list of (stance, qpos, qvel)."""
    import mujoco
    import numpy as np

    from contourwalk.model import coords
    from contourwalk.model.biped import HINGES

    def make(n: int, seed: int) -> list[tuple[str, np.ndarray, np.ndarray]]:
        rng = np.random.default_rng(seed)
        m = biped.model
        d = mujoco.MjData(m)
        out = []
        while len(out) < n:
            stance = "LR"[len(out) % 2]
            sg = 1.0 if stance == "L" else -1.0
            try:
                q = coords.inverse_map(biped, rng.uniform(-0.15, 0.15), -sg * rng.uniform(0.1, 0.18),
                                       [0, 0, 0, rng.uniform(-0.2, 0.2), -sg * rng.uniform(0.12, 0.25),
                                        rng.uniform(0.0, 0.08), rng.uniform(0.72, 0.78)], stance)
            except ValueError:
                continue
            coords.qpos_from_paper(biped, q, stance, data=d)
            for name in HINGES:
                d.qpos[biped.qadr[name]] += rng.normal(0.0, 0.1)
            d.qpos[0:3] += rng.normal(0.0, 0.05, 3)
            dq, tilt = np.zeros(4), np.r_[1.0, rng.normal(0.0, 0.05, 3)]
            mujoco.mju_mulQuat(dq, d.qpos[3:7].copy(), tilt / np.linalg.norm(tilt))
            d.qpos[3:7] = dq / np.linalg.norm(dq)
            qvel = rng.normal(0.0, 1.0, m.nv)
            qvel[:6] *= 0.5
            out.append((stance, d.qpos.copy(), qvel))
        return out

    return make


def need(module: str):
    """Import an optional test dependency (the `gym` extra, ...): skip without it, but fail in CI, where
    .ci/setup.sh must have installed it (a skip there would hide a missing install step)."""
    if os.environ.get("CI"):
        import importlib

        return importlib.import_module(module)
    return pytest.importorskip(module)
