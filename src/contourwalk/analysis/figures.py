"""Figures like the paper's Figs. 2-4, from a run's log."""

from __future__ import annotations

import io
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from contourwalk.config.atomic import atomic_write
from contourwalk.config.names import PATTERN_NAMES

# the panels show the errors h_c(q) - phi(theta) (eq. 11), row by row
PATTERN_LABELS = {"q9": r"$q_9 - \phi_1$ (rad)", "theta_rh": r"$\theta_{r,h} - \phi_2$ (rad)",
                  "theta_ph": r"$\theta_{p,h} - \phi_3$ (rad)", "x_h2sw": r"$x_{h2sw} - \phi_4$ (m)",
                  "y_h2sw": r"$y_{h2sw} - \phi_5$ (m)", "z_sw": r"$z_{sw} - \phi_6$ (m)", "z_h": r"$z_h - \phi_7$ (m)"}
TOUCHDOWN_NOTE = "grey lines: touchdowns (the impacts, eq. 2)"
FIRST_STEPS = 3  # contour.png's top panel: the hip's path over the first steps, where the decay is seen
THIN_ABOVE = 20_000  # a time series longer than this (20 s at 1 ms) is drawn through its envelope ...
THIN_BUCKETS = 4_000  # ... the min and max of each of this many stretches (over 4 per pixel of a panel)


def save_figure(fig, path: str | os.PathLike, dpi: int = 120) -> Path:
    """Write a matplotlib figure as PNG, atomically, and close it."""
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=dpi)
    finally:
        plt.close(fig)
    atomic_write(path, buf.getvalue())
    return Path(path)



def envelope(y: np.ndarray, buckets: int = THIN_BUCKETS, above: int = THIN_ABOVE) -> np.ndarray:
    """The indices of the samples that draw ``y`` (1-D) as a line at a few pixels per stretch: all of them up
    to ``above`` samples, else the first and last and, of each of ``buckets`` equal stretches, its smallest
    and largest sample, in time order.  The line then reaches every extreme it had, and a 600 s run's
    figures cost what a 20 s run's do (matplotlib's own path simplification still draws every sample)."""
    n = len(y)
    if n <= above:
        return np.arange(n)
    size = -(-n // buckets)
    pad = np.concatenate([y, np.full(size * buckets - n, y[-1])]).reshape(buckets, size)
    finite = np.where(np.isfinite(pad), pad, 0.0)
    start = np.arange(buckets) * size
    keep = np.concatenate([[0, n - 1], start + finite.argmin(axis=1), start + finite.argmax(axis=1),
                           np.flatnonzero(~np.isfinite(y))])  # a NaN or inf stays where it was
    return np.unique(np.minimum(keep, n - 1))


def _line(ax, t, y, **kw):
    """ax.plot(t, y) through :func:`envelope`."""
    k = envelope(np.asarray(y, float))
    return ax.plot(np.asarray(t)[k], np.asarray(y)[k], **kw)


def _path(ax, x, y, **kw):
    """ax.plot(x, y) of a path in the plane: beyond ``THIN_ABOVE`` samples, every k-th one and the last (at
    0.6 m/s and 1 ms a sample, 20 000 samples of a longer run are still under 2 cm apart)."""
    k = np.unique(np.r_[np.arange(0, len(x), -(-len(x) // THIN_ABOVE)), len(x) - 1]) if len(x) else slice(None)
    return ax.plot(np.asarray(x)[k], np.asarray(y)[k], **kw)


def _impact_lines(ax, impacts_t, label: bool = False):
    """A light vertical line at each touchdown time (s), across the whole axis: one collection, not a line
    per touchdown (a 120 s run's 240 touchdowns on 12 axes cost 3.9 s as axvline calls)."""
    if len(impacts_t):
        ax.vlines(np.asarray(impacts_t, float), 0.0, 1.0, transform=ax.get_xaxis_transform(), colors="0.85",
                  lw=0.6, zorder=0, label="touchdown" if label else None)


def _error_panels(ax_lin, ax_log, t, err_m, impacts_t, label: str, color: str) -> None:
    """An error (m) against t: in mm on a linear axis, and its magnitude on a log axis, where an
    exponential decay is a straight line and the floor the impacts leave is visible."""
    _line(ax_lin, t, err_m * 1e3, color=color, lw=1.2)
    _impact_lines(ax_lin, impacts_t, label=True)
    if len(impacts_t):
        ax_lin.legend(loc="upper right", fontsize=8)
    ax_lin.axhline(0.0, color="k", lw=0.8)
    ax_lin.set_ylabel(f"{label} (mm)")
    ax_lin.grid(alpha=0.3)
    _line(ax_log, t, np.maximum(np.abs(err_m), 1e-9) * 1e3, color=color, lw=1.0)
    ax_log.set_yscale("log")
    _impact_lines(ax_log, impacts_t)
    ax_log.set_ylabel(f"|{label}| (mm, log)")
    ax_log.set_xlabel("t (s)")
    ax_log.grid(alpha=0.3, which="both")


def curved_contour_figure(log: dict, impacts_t, path: Path, desired: np.ndarray, title: str = "") -> None:
    """A curved contour (docs/contours.md): the hip's path in the plane against the desired one, x-y to
    scale, and the contour error r_c(t)."""
    t, y = log["time"], log["y"]
    hip = log["q"][:, :2]
    fig = plt.figure(figsize=(8, 10))
    gs = fig.add_gridspec(4, 1)
    ax0 = fig.add_subplot(gs[:2])
    ax0.plot(desired[:, 0], desired[:, 1], color="k", lw=1.2, label=r"desired contour $\Gamma_d$")
    _path(ax0, hip[:, 0], hip[:, 1], color="C0", lw=1.2, label=r"hip path $(x_h, y_h)$")
    ax0.plot(hip[0, 0], hip[0, 1], "o", color="C0", ms=4, label="start")
    ax0.set_aspect("equal", adjustable="datalim")
    ax0.set_xlabel(r"$x$ (m)")
    ax0.set_ylabel(r"$y$ (m)")
    ax0.legend(loc="best", fontsize=9)
    ax0.grid(alpha=0.3)
    ax0.set_title(title or "Contour tracking along a curved contour")
    ax1 = fig.add_subplot(gs[2])
    ax2 = fig.add_subplot(gs[3], sharex=ax1)
    _error_panels(ax1, ax2, t, y[:, 1], impacts_t, r"contour error $r_c$", "C0")
    fig.tight_layout()
    save_figure(fig, path)


def contour_figure(log: dict, impacts_t, path: Path, title: str = "", sway: bool = False) -> None:
    """Fig. 2: the hip path (x_h, y_h) against the desired contour (X_w axis) over the first steps, where the
    initial error decays, and the contour error y_h(t) (y_h - sigma(theta) with a swaying gait) over the run."""
    t, y = log["time"], log["y"]
    hip = log["q"][:, :2]  # pelvis position = hip H
    end = int(np.searchsorted(t, impacts_t[FIRST_STEPS - 1])) + 1 if len(impacts_t) >= FIRST_STEPS else len(t)
    fig = plt.figure(figsize=(8, 8.5))
    gs = fig.add_gridspec(3, 1)
    ax0 = fig.add_subplot(gs[0])
    ax0.axhline(0.0, color="k", lw=1.2, label=r"desired contour $\Gamma_d$ ($X_w$ axis)")
    _path(ax0, hip[:end, 0], hip[:end, 1] * 1e3, color="C0", lw=1.4, label=r"hip path $(x_h, y_h)$")
    for k, ti in enumerate(impacts_t[:FIRST_STEPS]):  # where the touchdowns were along the path
        x = hip[min(int(np.searchsorted(t, ti)), len(t) - 1), 0]
        ax0.axvline(x, color="0.8", lw=0.6, zorder=0, label="touchdown" if k == 0 else None)
    ax0.set_xlabel(r"$x_h$ (m)")
    ax0.set_ylabel(r"$y_h$ (mm)")
    ax0.legend(loc="upper right", fontsize=8)
    ax0.grid(alpha=0.3)
    steps = f"the first {FIRST_STEPS} steps" if end < len(t) else "the whole run"
    ax0.set_title((title or "Contour tracking (cf. paper Fig. 2)") + f"\nthe hip's path over {steps}", fontsize=10)
    ax1 = fig.add_subplot(gs[1])
    ax2 = fig.add_subplot(gs[2], sharex=ax1)
    label = r"contour error $y_h - \sigma$" if sway else r"contour error $y_h$"
    _error_panels(ax1, ax2, t, y[:, 1], impacts_t, label, "C0")
    ax1.set_title(f"over the run; {TOUCHDOWN_NOTE}", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def position_figure(log: dict, impacts_t, path: Path, title: str = "") -> None:
    """Fig. 3: x_h(t) against s_d(t), and the position error x_h - s_d."""
    t, y = log["time"], log["y"]
    fig, ax = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    _line(ax[0], t, log["s_d"][:, 0], color="k", ls="--", lw=1.4, label=r"desired $s_d(t)$")
    _line(ax[0], t, log["q"][:, 0], color="C1", lw=1.2, label=r"hip $x_h(t)$")
    ax[0].set_ylabel("position along the contour (m)")
    ax[0].legend(loc="upper left", fontsize=9)
    ax[0].grid(alpha=0.3)
    ax[0].set_title(title or "Position tracking along the contour (cf. paper Fig. 3)")
    _error_panels(ax[1], ax[2], t, y[:, 0], impacts_t, r"$x_h - s_d$", "C1")
    ax[1].set_title(TOUCHDOWN_NOTE, fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def pattern_figure(log: dict, impacts_t, path: Path, title: str = "") -> None:
    """Fig. 4: the seven walking-pattern errors h_c(q) - phi(theta)."""
    t, y = log["time"], log["y"]
    fig, axs = plt.subplots(4, 2, figsize=(10, 9), sharex=True)
    for i, name in enumerate(PATTERN_NAMES):
        ax = axs.flat[i]
        _line(ax, t, y[:, 2 + i], color=f"C{i}", lw=1.0)
        _impact_lines(ax, impacts_t)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_ylabel(PATTERN_LABELS[name], fontsize=9)
        ax.grid(alpha=0.3)
    ax = axs.flat[7]
    _line(ax, t, y[:, 9], lw=1.0, label=r"$n_x$")
    _line(ax, t, y[:, 10], lw=1.0, label=r"$n_y$")
    _impact_lines(ax, impacts_t)
    ax.set_ylabel("swing-foot tilt (-)", fontsize=9)
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3)
    for ax in axs[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(title or r"Walking-pattern errors $h_c(q) - \phi(\theta)$ (cf. paper Fig. 4); grey: touchdowns")
    fig.tight_layout()
    save_figure(fig, path)


def write_figures(log: dict, impacts_t, out_dir: Path, name: str, desired: np.ndarray | None = None,
                  sway: bool = False) -> list[Path]:
    """contour.png, position.png, pattern.png; ``desired``: a curved contour's points (n, 2), m; ``sway``:
    the gait sways (the contour error is y_h - sigma(theta))."""
    out_dir = Path(out_dir)
    paths = [out_dir / "contour.png", out_dir / "position.png", out_dir / "pattern.png"]
    if desired is None:
        contour_figure(log, impacts_t, paths[0], f"{name}: contour tracking (cf. paper Fig. 2)", sway=sway)
    else:
        curved_contour_figure(log, impacts_t, paths[0], desired, f"{name}: the hip's path against the contour")
    position_figure(log, impacts_t, paths[1], f"{name}: position tracking along the contour (cf. Fig. 3)")
    pattern_figure(log, impacts_t, paths[2])
    return paths
