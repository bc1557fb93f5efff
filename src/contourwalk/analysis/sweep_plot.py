"""A sweep's success.png: each run's outcome (success, or its stop_reason) over one or two of the swept
scenario keys, each axis labelled with the key's unit from the schema (contourwalk.app.sweep writes it)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from contourwalk.config.scenario_schema import key_unit
from contourwalk.config.sweep_schema import SuccessSection


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


OUTCOME_STYLE = {"success": ("tab:green", "o"), "completed": ("gold", "s"), "fell": ("tab:red", "x"),
                 "diverged": ("tab:purple", "^"), "singular_decoupling": ("tab:brown", "v"),
                 "mujoco_warning": ("tab:pink", "D"), "config_error": ("0.5", "."), "interrupted": ("0.7", "+"),
                 "feet_overlap": ("tab:cyan", "P")}


def _outcome(r: dict, success: SuccessSection | None = None) -> str:
    if r["success"]:
        return "success"
    gap = r.get("feet_gap_min")
    if (r["stop_reason"] == "completed" and success is not None and success.feet_gap is not None
            and _is_number(gap) and gap < success.feet_gap):
        return "feet_overlap"  # the feet came closer than success.feet_gap (through each other)
    return r["stop_reason"]  # "completed" here: it ran to the end but missed the error bounds


def _axis(values: list):
    """Numeric values as they are; anything else as categories (positions + labels)."""
    if all(_is_number(v) for v in values):
        return np.array(values, float), None
    cats = sorted({json.dumps(v) if not isinstance(v, str) else v for v in values})
    idx = {c: i for i, c in enumerate(cats)}
    return np.array([idx[json.dumps(v) if not isinstance(v, str) else v] for v in values], float), cats


def axis_label(path: str) -> str:
    """A parameter's axis label: its key path and its unit (from the schema), e.g. ``disturbances.push.start (s)``."""
    unit = key_unit(path)
    return f"{path} ({unit})" if unit else path


def write_success_plot(path: Path, rows: list[dict], name: str, axes: tuple[str, ...], success: SuccessSection) -> None:
    """success.png of sweep ``name``: each run's outcome over the parameters ``axes`` (one or two key paths; with
    one, the run's final contour error on the other axis), ``success`` the sweep's criteria."""
    import matplotlib.pyplot as plt

    from contourwalk.analysis.figures import save_figure

    fig, ax = plt.subplots(figsize=(8.5, 5))
    xs = axes[0]
    xv, xcats = _axis([r.get(xs) for r in rows])
    if len(axes) > 1:
        ys = axes[1]
        yv, ycats = _axis([r.get(ys) for r in rows])
        ylabel = axis_label(ys)
    else:  # one parameter: the final contour error against it
        yv = np.array([r.get("contour_error_max_window") or np.nan for r in rows], float) * 1e3
        ycats, ylabel = None, f"max |y_h| over the last {success.window:g} s (mm)"
    outcomes = [_outcome(r, success) for r in rows]
    for oc in sorted(set(outcomes), key=lambda o: (o != "success", o)):
        sel = np.array([o == oc for o in outcomes])
        color, marker = OUTCOME_STYLE.get(oc, ("tab:orange", "*"))
        label = {"success": "success", "completed": "completed, errors above bounds"}.get(oc, oc)
        ax.scatter(xv[sel], yv[sel], c=color, marker=marker, s=42, label=f"{label} ({int(sel.sum())})")
    if xcats:
        ax.set_xticks(range(len(xcats)), xcats)
    if ycats:
        ax.set_yticks(range(len(ycats)), ycats)
    ax.set_xlabel(axis_label(xs))
    ax.set_ylabel(ylabel)
    ok = sum(o == "success" for o in outcomes)
    ax.set_title(f"sweep {name}: {ok}/{len(rows)} runs succeed "
                 f"(|y_h| <= {success.contour_error * 1e3:g} mm, "
                 f"|x_h - s_d| <= {success.position_error * 1e3:g} mm"
                 + (f", feet >= {success.feet_gap * 1e3:g} mm apart" if success.feet_gap is not None else "")
                 + ")", fontsize=9)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), title="outcome", title_fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
