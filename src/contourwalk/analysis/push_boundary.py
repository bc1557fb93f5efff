"""The push-recovery boundary of a push sweep (scenarios/sweep_ground_push.yaml): per push direction, and
with and without stepping (and the disturbance observer, where the sweep varies it), the largest impulse (N·s = the push's magnitude × its duration) at which every
push time succeeds, and every smaller impulse too; and one success figure per direction.

    python -m contourwalk.app.push_boundary runs/sweeps/ground_push/results.csv [DURATION_S]
"""

from __future__ import annotations

import csv
from collections import defaultdict
from pathlib import Path

DIRECTION, START, MAGNITUDE, STEPPING = ("disturbances.push.direction_deg", "disturbances.push.start",
                                         "disturbances.push.magnitude", "controller.stepping")
OBSERVER = "controller.disturbance_observer"


def setting(row: dict) -> str:
    """The controller setting a row was run with: its stepping value ("True"/"False"), and ", observer X"
    where the sweep varies controller.disturbance_observer (a column of its own), so that runs with and
    without the observer are not counted together."""
    s = row.get(STEPPING, "False")
    return s if OBSERVER not in row else f"{s}, observer {row[OBSERVER].lower()}"


def read(path: str | Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def boundary(rows: list[dict], duration: float = 0.1) -> dict[tuple[str, float], float]:
    """{(setting, direction): the largest impulse (N·s) that succeeds at every push time, every smaller one
    succeeding too (0 where the smallest fails)}; the setting as :func:`setting` gives it."""
    runs: dict = defaultdict(lambda: defaultdict(list))
    for r in rows:
        runs[(setting(r), float(r[DIRECTION]))][float(r[MAGNITUDE])].append(r["success"] == "True")
    out = {}
    for key, by_mag in runs.items():
        best = 0.0
        for mag in sorted(by_mag):
            if not all(by_mag[mag]):
                break
            best = mag * duration
        out[key] = best
    return out


def table(rows: list[dict], duration: float = 0.1) -> list[str]:
    """The boundary as a Markdown table: one row per direction, a column per setting (stepping; the observer)."""
    b = boundary(rows, duration)
    settings = sorted({k[0] for k in b})
    lines = ["| push direction | " + " | ".join(f"stepping {s.lower()}" for s in settings) + " |",
             "|---|" + "---|" * len(settings)]
    for d in sorted({k[1] for k in b}):
        lines.append(f"| {d:g}° | " + " | ".join(f"{b[(s, d)]:g} N·s" for s in settings) + " |")
    return lines


def outcome(r: dict) -> str:
    """A results.csv row as the figures mark it: success; completed but with the feet through each other
    (feet_gap_min < 0, success.feet_gap); or fails (a fall, or errors beyond the bounds)."""
    if r["success"] == "True":
        return "success"
    gap = r.get("feet_gap_min") or ""
    if r.get("stop_reason") == "completed" and gap and float(gap) < 0.0:
        return "feet through each other"
    return "fails"


def _word(direction_deg: float) -> str:
    """The push's direction in the robot's walking frame (0° along the walk, 90° to its left)."""
    return {0.0: "forward", 90.0: "left", 180.0: "backward", 270.0: "right"}.get(direction_deg % 360.0, "")


def figures(rows: list[dict], out_dir: Path, duration: float = 0.1) -> list[Path]:
    """success_<direction>.png: success against push time and impulse, one panel per setting."""
    import matplotlib.pyplot as plt

    from contourwalk.analysis.figures import save_figure

    files = []
    settings = sorted({setting(r) for r in rows})
    b = boundary(rows, duration)
    for d in sorted({float(r[DIRECTION]) for r in rows}):
        fig, axes = plt.subplots(1, len(settings), figsize=(5 * len(settings), 4.4), squeeze=False)
        for ax, s in zip(axes[0], settings):
            sel = [r for r in rows if float(r[DIRECTION]) == d and setting(r) == s]
            for kind, color, marker in (("success", "tab:green", "o"), ("feet through each other", "tab:cyan", "P"),
                                        ("fails", "tab:red", "x")):
                pts = [(float(r[START]), float(r[MAGNITUDE]) * duration) for r in sel if outcome(r) == kind]
                if pts:
                    ax.scatter(*zip(*pts), c=color, marker=marker, label=kind)
            ax.set_title(f"push {d:g}° ({_word(d)}), stepping {s.lower()}\n"
                         f"every push time survives up to {b[(s, d)]:g} N·s", fontsize=9)
            ax.set_xlabel("push start (s)")
            ax.set_ylabel("impulse (N·s)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, frameon=False)
        fig.tight_layout()
        path = out_dir / f"success_{d:g}.png"
        save_figure(fig, path, dpi=100)
        files.append(path)
    return files
