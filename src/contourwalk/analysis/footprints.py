"""The footprint figure of a run on the ground: each stance foot's sole outline where it stood, the
measured centre of pressure inside it, the hip's path and the desired contour (the X_w axis)."""

from __future__ import annotations

import itertools
from pathlib import Path

import mujoco
import numpy as np

from contourwalk.analysis.metrics import step_starts
from contourwalk.model import foot
from contourwalk.model.biped import SIDES, Biped


def stance_poses(plant: Biped, log: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The stance foot at every row of the log, from its q: the sole site (n, 3), the foot body's
    origin (n, 3) and its rotation (n, 3, 3), world axes."""
    m, d = plant.model, mujoco.MjData(plant.model)
    q, stance = log["q"], log["stance"]
    n = len(q)
    sole, origin, R = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3, 3))
    for i in range(n):
        side = SIDES[int(stance[i])]
        d.qpos[:] = q[i]
        mujoco.mj_kinematics(m, d)
        sole[i], origin[i] = d.site_xpos[plant.sole[side]], d.xpos[plant.foot[side]]
        R[i] = d.xmat[plant.foot[side]].reshape(3, 3)
    return sole, origin, R


def feet_gap(plant: Biped, log: dict, reach: float = 0.1) -> dict:
    """The smallest distance between the two foot boxes over the run (m, 3-D, mj_geomDistance; negative:
    they interpenetrate) and when (s).  The feet do not collide with each other in the model (mjcf/README.md,
    "Collisions"), so a step that puts one sole through the other goes on in MuJoCo as a real robot's would
    not; a push sweep counts such a run as a failure with ``success.feet_gap`` (docs/ground.md).  Farther
    apart than ``reach`` counts as ``reach``."""
    d = mujoco.MjData(plant.model)
    q, t = log["q"], log["time"]
    best, when = reach, None
    for i in range(len(q)):
        dist = feet_distance(plant, q[i], reach, d)
        if dist < best:
            best, when = dist, float(t[i])
    return {"feet_gap_min": best, "feet_gap_min_time": when}


def feet_distance(plant: Biped, qpos: np.ndarray, reach: float = 0.1, d: mujoco.MjData | None = None) -> float:
    """The distance between the two foot boxes at ``qpos`` (m, mj_geomDistance; negative: through each
    other; ``reach`` where they are farther apart).  ``d``: scratch MjData to reuse."""
    m = plant.model
    d = mujoco.MjData(m) if d is None else d
    d.qpos[:] = qpos
    mujoco.mj_kinematics(m, d)
    return float(mujoco.mj_geomDistance(m, d, plant.foot_geom["L"], plant.foot_geom["R"], reach, np.zeros(6)))


def sole_outline(plant: Biped, side: str, sole: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The sole's corners in the world ((4, 2) m) of foot ``side`` whose sole site is at ``sole`` with rotation R."""
    c0, half = foot.sole_center(plant.params, side), foot.half_size(plant.params)
    corners = [np.r_[c0 + half * np.array(s), 0.0] for s in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    return np.array([(sole + R @ cc)[:2] for cc in corners])


def trailing_outline(plant: Biped, log: dict) -> np.ndarray:
    """The trailing foot's sole outline ((4, 2) m) at the log's first row: the foot that stands beside the
    stance foot in a standing start's double support (the log's stance is the first single-support leg)."""
    m, d = plant.model, mujoco.MjData(plant.model)
    side = SIDES[1 - int(log["stance"][0])]
    d.qpos[:] = log["q"][0]
    mujoco.mj_kinematics(m, d)
    return sole_outline(plant, side, d.site_xpos[plant.sole[side]], d.xmat[plant.foot[side]].reshape(3, 3))


def stance_geometry(plant: Biped, log: dict, double_support: float = 0.0) -> dict:
    """Per step: the stance sole's outline in the world (at the step's first row, (4, 2) m), and per
    row the measured CoP in the world ((n, 2) m, NaN where the foot carries less than 2 % of the weight).
    ``double_support`` (s): a standing start's time on both feet; the trailing foot's outline then too
    (``trailing``, else None)."""
    stance, W = log["stance"], log["contact_wrench"]
    sole, _, R = stance_poses(plant, log)
    Fl = np.einsum("nji,nj->ni", R, W[:, :3])  # Rᵀ F, Rᵀ T: the wrench in the foot's axes
    Tl = np.einsum("nji,nj->ni", R, W[:, 3:])
    loaded = Fl[:, 2] > 0.02 * plant.total_mass * plant.params.gravity
    c = np.zeros((len(W), 3))
    c[loaded, :2] = foot.cop_from_wrench(Fl[loaded], Tl[loaded])
    cop = np.where(loaded[:, None], (sole + np.einsum("nij,nj->ni", R, c))[:, :2], np.nan)
    starts = step_starts(stance)
    outlines = [sole_outline(plant, SIDES[int(stance[i])], sole[i], R[i]) for i in starts]
    trailing = trailing_outline(plant, log) if double_support > 0.0 else None
    return {"outlines": outlines, "cop": cop, "hip": log["q"][:, :2], "starts": starts, "trailing": trailing}


def settled_motion(plant: Biped, log: dict, settle: float = 0.02) -> dict:
    """The stance foot's largest rotation (rad) and horizontal slip (m) within each step, measured from its
    pose ``settle`` s after the step's touchdown (the window the CoP criterion also leaves out: a soft
    MuJoCo impact tilts the landing foot for a few ms before it lies flat)."""
    t = log["time"]
    _, origin, R = stance_poses(plant, log)
    bounds = list(step_starts(log["stance"])) + [len(t)]
    rot, slip = 0.0, 0.0
    for a, e in itertools.pairwise(bounds):
        i0 = int(np.searchsorted(t, t[a] + settle))
        if i0 + 1 >= e:
            continue
        cos = (np.einsum("ij,nij->n", R[i0], R[i0 + 1:e]) - 1.0) / 2.0  # (tr(R0ᵀ R) - 1) / 2
        rot = max(rot, float(np.max(np.arccos(np.clip(cos, -1.0, 1.0)))))
        slip = max(slip, float(np.max(np.hypot(*(origin[i0 + 1:e, :2] - origin[i0, :2]).T))))
    return {"stance_rotation_max_settled": rot, "stance_slip_max_settled": slip}


def plot_footprints(plant: Biped, log: dict, path: Path, title: str = "", desired: np.ndarray | None = None,
                    double_support: float = 0.0) -> Path:
    """footprints.png: the whole walk (top) and its last four steps to scale (bottom); ``desired``: a curved
    contour's points (n, 2), m (default: the X_w axis); ``double_support`` (s): a standing start's time on both
    feet, whose trailing foot is drawn too (hatched) where it stood."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    from contourwalk.analysis.figures import save_figure

    g = stance_geometry(plant, log, double_support)
    fig, axes = plt.subplots(2, 1, figsize=(11, 7.5), gridspec_kw={"height_ratios": [1, 1.6]})
    starts = list(g["starts"]) + [len(g["hip"])]
    for k, ax in enumerate(axes):
        first = 0 if k == 0 else max(0, len(g["outlines"]) - 4)
        rows = slice(starts[first], len(g["hip"]))
        for j in range(first, len(g["outlines"])):
            ax.add_patch(Polygon(g["outlines"][j], closed=True, fill=True, fc="0.88", ec="0.35", lw=0.8,
                                 label="stance foot" if j == first else None))
        if g["trailing"] is not None and first == 0:  # a standing start: the trailing foot until lift-off
            ax.add_patch(Polygon(g["trailing"], closed=True, fill=False, hatch="///", ec="tab:green", lw=0.8,
                                 label=f"trailing foot (double support, {double_support:.2f} s)"))
        cop = g["cop"][rows]
        ax.plot(cop[:, 0], cop[:, 1], ".", ms=1.5, color="tab:orange", label="measured centre of pressure")
        hip = g["hip"][rows]
        ax.plot(hip[:, 0], hip[:, 1], "-", lw=1.2, color="tab:blue", label="hip path (x_h, y_h)")
        lo, hi = hip[:, 0].min() - 0.2, hip[:, 0].max() + 0.2
        if desired is None:
            ax.plot([lo, hi], [0, 0], "-", color="tab:red", lw=0.8, label="desired contour (X_w axis)")
        else:
            ax.plot(desired[:, 0], desired[:, 1], "-", color="tab:red", lw=0.8, label="desired contour")
            ax.set_ylim(hip[:, 1].min() - 0.3, hip[:, 1].max() + 0.3)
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
    fig.legend(handles, labels, loc="lower center", ncol=5 if g["trailing"] is not None else 4, fontsize=9,
               markerscale=6, frameon=False)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    return save_figure(fig, path, dpi=110)
