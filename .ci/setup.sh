#!/usr/bin/env bash
# Set-up on a fresh machine (root, Debian): the Debian libraries for headless rendering, a venv
# in .venv with the project installed (editable, with the dev tools), and the compiled loop compiled
# once (Numba caches it beside the sources: the first run then starts as fast as later ones).  Safe to
# run again.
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
# 0.05 s of the paper run and of the ground run compile the loop (held and ground runs share it, the
# standing start's double support included) and the ground run's set-up entry points (the standing
# plan's keyframe) into Numba's cache: the first real run then compiles nothing
out="$(mktemp -d)"
start=$EPOCHREALTIME
for cfg in paper ground; do
    if ! .venv/bin/contourwalk run --config "$cfg" --duration 0.05 --no-video --out "$out/$cfg" >"$out/output" 2>&1; then
        cat "$out/output" >&2
        exit 1
    fi
done
awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "setup.sh: the loop compiled in %.1f s (cached beside the sources)\n", b - a }'
rm -rf "$out"
