#!/usr/bin/env bash
# Set-up on a fresh machine (root, Debian): the Debian libraries for headless rendering, a venv
# in .venv with the project installed (editable, with the dev tools).  Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    export DEBIAN_FRONTEND=noninteractive
    # another apt-get (an unattended upgrade, a second job) may hold the dpkg lock: wait for it up to 2 min
    APT=(apt-get -o DPkg::Lock::Timeout=120)
    "${APT[@]}" update -qq
    # EGL and OSMesa (software OpenGL through Mesa) for offscreen MuJoCo rendering; ffmpeg for mp4;
    # xvfb (a virtual X server) for the test of `contourwalk view` (mujoco.viewer needs a display).
    "${APT[@]}" install -y -qq --no-install-recommends \
        libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri libosmesa6 ffmpeg xvfb xauth >/dev/null
fi

[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e '.[dev,dask,gym]'
