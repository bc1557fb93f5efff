"""The hybrid system's domains, guards and resets as a graph (as in FROST's multi-domain walking).

The paper's eq. (4) has one continuous domain (single support, mirrored between the legs) and one guard
(the swing foot's touchdown, eq. 3) whose reset is the rigid impact with the coordinate swap (eq. 2).
A standing start adds a domain before it:

    double support --(lift-off: the trailing foot's normal force reaches zero; reset: identity)-->
    single support --(touchdown, eq. 3; reset: the impact map, eq. 2)--> single support (the other leg)

:data:`DOUBLE_SUPPORT` and :data:`SINGLE_SUPPORT` are the domains; :class:`LiftOffGuard` is the
double-support guard (the touchdown guard is contourwalk.hybrid.guard); :class:`TrailingFoot` records
the trailing foot's measures while both feet stand.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from contourwalk.config.names import OUTPUT_NAMES
from contourwalk.control.double_support import NAMES as DOUBLE_SUPPORT_OUTPUTS


@dataclass(frozen=True)
class Domain:
    """A continuous domain: its name, the feet in contact, the outputs it tracks, the guard that ends it,
    the reset at that guard and the domain that follows."""

    name: str
    contacts: int
    outputs: tuple[str, ...]
    guard: str
    reset: str
    next: str


DOUBLE_SUPPORT = Domain("double_support", 2, DOUBLE_SUPPORT_OUTPUTS, "lift_off", "identity", "single_support")
SINGLE_SUPPORT = Domain("single_support", 1, OUTPUT_NAMES, "touchdown", "impact", "single_support")


def domain_graph(standing_start: bool) -> list[Domain]:
    """The domains in the order a run visits them (the last one repeats, the legs swapping)."""
    return [DOUBLE_SUPPORT, SINGLE_SUPPORT] if standing_start else [SINGLE_SUPPORT]


class LiftOffGuard:
    """Double support ends when the trailing foot's normal contact force is at most ``force_max`` (N, the
    touchdown guard's firm contact: below it the unloading foot stands on its edge) once its planned
    unloading has begun (from ``armed_from``, s).  If it has not by ``force_by`` (s), the trailing foot is
    lifted anyway (``forced``)."""

    def __init__(self, armed_from: float, force_by: float, force_max: float = 20.0):
        self.armed_from, self.force_by, self.force_max = armed_from, force_by, force_max
        self.forced = False

    def __call__(self, t: float, normal_force: float) -> bool:
        """Whether the step that ended at t (s), with the trailing foot's normal force (N), ends double support."""
        if t >= self.armed_from and normal_force <= self.force_max:
            return True
        if t >= self.force_by:
            self.forced = True
            return True
        return False


@dataclass
class TrailingFoot:
    """The trailing foot while both feet stand: per row its slip (m) and rotation (rad) from its pose at
    the start, the centre of pressure's margin in its sole (m, NaN when unloaded) and friction ratio."""

    slip: list = field(default_factory=list)
    rotation: list = field(default_factory=list)
    cop_margin: list = field(default_factory=list)
    friction_ratio: list = field(default_factory=list)
    normal_force: list = field(default_factory=list)

    def add(self, measure: dict) -> None:
        for k in ("slip", "rotation", "cop_margin", "friction_ratio", "normal_force"):
            getattr(self, k).append(float(measure[k]))

    def summary(self, dt: float, settle: float = 0.02) -> dict:
        """summary.json's double_support_trailing_* keys (dt: the rows' timestep, s); the centre of
        pressure's and the friction's also from ``settle`` s on (the contacts' settling at the start,
        as the ``_settled`` figures leave out 20 ms after each touchdown)."""
        def big(x):
            x = np.asarray(x, float)
            x = x[np.isfinite(x)]
            return float(np.max(x)) if len(x) else None

        def small(x):
            x = np.asarray(x, float)
            x = x[np.isfinite(x)]
            return float(np.min(x)) if len(x) else None

        k = round(settle / dt)
        return {"double_support_trailing_slip_max": big(self.slip),
                "double_support_trailing_rotation_max": big(self.rotation),
                "double_support_trailing_cop_margin_min": small(self.cop_margin),
                "double_support_trailing_cop_margin_min_settled": small(self.cop_margin[k:]),
                "double_support_trailing_friction_ratio_max": big(self.friction_ratio),
                "double_support_trailing_friction_ratio_max_settled": big(self.friction_ratio[k:])}
