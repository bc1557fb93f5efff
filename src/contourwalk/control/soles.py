"""The two sides, for the push levers: the stance soles' lateral place read from MuJoCo (the levers that put the
capture point against a sole's edges: contourwalk.control.quick_step, rebase, two_step), and the side of a push the
disturbance observer feels (edge, feet_apart, rebase, hip_strategy)."""

from __future__ import annotations

import mujoco

SIDE_SIGN = (1.0, -1.0)  # a stance foot's outward direction in y (stance 0, the left foot: +y)


def push_side(force) -> float:
    """+1 / −1: the observer's estimated external force (world, N; [F_x, F_y, ...]) lies mostly across the line,
    |F_y| > |F_x|, towards +y / −y; 0: it does not (a push along the line, or none)."""
    fx, fy = float(force[0]), float(force[1])
    return (1.0 if fy > 0.0 else -1.0) if abs(fy) > abs(fx) else 0.0


class Soles:
    """The two foot boxes (geoms ``foot_L``, ``foot_R``) of a model, looked up at the first call."""

    def __init__(self) -> None:
        self._ids: list[int] | None = None
        self._half: list[float] = []

    def sole(self, model, data, stance: int) -> tuple[float, float]:
        """(m, m): stance ``stance``'s sole centre y (world, data.geom_xpos) and its half width (the box's y size)."""
        if self._ids is None:
            self._ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"foot_{s}") for s in "LR"]
            self._half = [float(model.geom_size[g][1]) for g in self._ids]
        return float(data.geom_xpos[self._ids[stance]][1]), self._half[stance]
