"""Test-wide setup.  MuJoCo picks its OpenGL back-end when it is first imported, so the headless
default must be in the environment before any test module imports mujoco."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
if os.environ["MUJOCO_GL"] in ("egl", "osmesa"):
    os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
