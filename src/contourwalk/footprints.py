"""The footprint figure of a run on the ground: each stance foot's sole outline where it stood, the
measured centre of pressure inside it, the hip's path and the desired contour (the X_w axis)."""

from __future__ import annotations

import itertools
from pathlib import Path

import mujoco
import numpy as np

from . import foot
from .analysis import step_starts
from .model import SIDES, Biped


def stance_geometry(plant: Biped, log: dict) -> dict:
    """Per step: the stance sole's outline in the world (at the step's first row, (4, 2) m), and per
    row the measured CoP in the world ((n, 2) m, NaN where the foot carries less than 2 % of the weight)."""
    m, d = plant.model, mujoco.MjData(plant.model)
    q, stance, W = log["q"], log["stance"], log["contact_wrench"]
    n = len(q)
    cop = np.full((n, 2), np.nan)
    fmin = 0.02 * plant.total_mass * plant.params.gravity
    half, outlines = foot.half_size(plant.params), []
    starts = step_starts(stance)
    for i in range(n):
        side = SIDES[int(stance[i])]
        d.qpos[:] = q[i]
        mujoco.mj_kinematics(m, d)
        R = d.xmat[plant.foot[side]].reshape(3, 3)
        p = d.site_xpos[plant.sole[side]]
        Fl, Tl = R.T @ W[i, :3], R.T @ W[i, 3:]
        if Fl[2] > fmin:
            c = foot.cop_from_wrench(Fl, Tl)
            cop[i] = (p + R @ np.r_[c, 0.0])[:2]
        if i in starts:
            c0 = foot.sole_center(plant.params, side)
            corners = [c0 + half * np.array(s) for s in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
            outlines.append(np.array([(p + R @ np.r_[cc, 0.0])[:2] for cc in corners]))
    return {"outlines": outlines, "cop": cop, "hip": q[:, :2], "starts": starts}


def settled_motion(plant: Biped, log: dict, settle: float = 0.02) -> dict:
    """The stance foot's largest rotation (rad) and horizontal slip (m) within each step, measured from its
    pose ``settle`` s after the step's touchdown (the window the CoP criterion also leaves out: a soft
    MuJoCo impact tilts the landing foot for a few ms before it lies flat)."""
    m, d = plant.model, mujoco.MjData(plant.model)
    q, stance, t = log["q"], log["stance"], log["time"]
    bounds = list(step_starts(stance)) + [len(t)]
    rot, slip = 0.0, 0.0
    for a, e in itertools.pairwise(bounds):
        side = SIDES[int(stance[a])]
        i0 = int(np.searchsorted(t, t[a] + settle))
        if i0 >= e:
            continue
        poses = []
        for i in range(i0, e):
            d.qpos[:] = q[i]
            mujoco.mj_kinematics(m, d)
            poses.append((d.xpos[plant.foot[side]].copy(), d.xmat[plant.foot[side]].reshape(3, 3).copy()))
        p0, R0 = poses[0]
        for p, R in poses[1:]:
            rot = max(rot, float(np.arccos(np.clip((np.trace(R0.T @ R) - 1.0) / 2.0, -1.0, 1.0))))
            slip = max(slip, float(np.hypot(*(p - p0)[:2])))
    return {"stance_rotation_max_settled": rot, "stance_slip_max_settled": slip}


def plot_footprints(plant: Biped, log: dict, path: Path, title: str = "") -> Path:
    """footprints.png: the whole walk (top) and its last four steps to scale (bottom)."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    from .figures import save_figure

    g = stance_geometry(plant, log)
    fig, axes = plt.subplots(2, 1, figsize=(11, 7.5), gridspec_kw={"height_ratios": [1, 1.6]})
    starts = list(g["starts"]) + [len(g["hip"])]
    for k, ax in enumerate(axes):
        first = 0 if k == 0 else max(0, len(g["outlines"]) - 4)
        rows = slice(starts[first], len(g["hip"]))
        for j in range(first, len(g["outlines"])):
            ax.add_patch(Polygon(g["outlines"][j], closed=True, fill=True, fc="0.88", ec="0.35", lw=0.8))
        cop = g["cop"][rows]
        ax.plot(cop[:, 0], cop[:, 1], ".", ms=1.5, color="tab:orange", label="measured centre of pressure")
        hip = g["hip"][rows]
        ax.plot(hip[:, 0], hip[:, 1], "-", lw=1.2, color="tab:blue", label="hip path (x_h, y_h)")
        lo, hi = hip[:, 0].min() - 0.2, hip[:, 0].max() + 0.2
        ax.plot([lo, hi], [0, 0], "-", color="tab:red", lw=0.8, label="desired contour (X_w axis)")
        ax.set_xlim(lo, hi)
        ax.set_xlabel("X_w (m)")
        ax.set_ylabel("Y_w (m)")
        ax.grid(alpha=0.3)
        if k == 1:
            ax.set_aspect("equal")
            ax.set_title("the last four steps, to scale")
    axes[0].set_title("the whole walk (Y_w stretched)")
    fig.suptitle(title or "stance footprints and centre of pressure")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=9, markerscale=6, frameon=False)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    return save_figure(fig, path, dpi=110)
