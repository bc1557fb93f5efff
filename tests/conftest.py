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
    from contourwalk.model import Biped

    return Biped()
