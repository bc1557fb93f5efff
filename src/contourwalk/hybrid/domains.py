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
from numba import njit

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


LIFT_OFF = np.dtype([("active", np.int64),  # 1 while both feet stand (the compiled loop tests the guard)
                     ("armed_from", np.float64),  # s
                     ("force_by", np.float64),  # s
                     ("force_max", np.float64),  # N
                     ("forced", np.int64)])  # 1: fired at force_by, the trailing foot still loaded


@njit(cache=True)
def lifts_off(guard, t, normal_force):
    """Whether the step that ended at t (s), with the trailing foot's normal contact force (N), ends
    double support (``guard``: a LIFT_OFF record, see :class:`LiftOffGuard`)."""
    g = guard[0]
    if t >= g.armed_from and normal_force <= g.force_max:
        return True
    if t >= g.force_by:
        g.forced = 1
        return True
    return False


class LiftOffGuard:
    """Double support ends when the trailing foot's normal contact force is at most ``force_max`` (N, the
    touchdown guard's firm contact: below it the unloading foot stands on its edge) once its planned
    unloading has begun (from ``armed_from``, s).  If it has not by ``force_by`` (s), the trailing foot is
    lifted anyway (``forced``).  ``record``: its settings and state, which the compiled loop tests
    (:func:`lifts_off`)."""

    def __init__(self, armed_from: float, force_by: float, force_max: float = 20.0):
        self.record = np.zeros(1, LIFT_OFF).view(np.recarray)
        r = self.record[0]
        r.active, r.armed_from, r.force_by, r.force_max = 1, armed_from, force_by, force_max

    armed_from = property(lambda self: float(self.record[0].armed_from))
    force_by = property(lambda self: float(self.record[0].force_by))
    force_max = property(lambda self: float(self.record[0].force_max))
    forced = property(lambda self: bool(self.record[0].forced))

    def __call__(self, t: float, normal_force: float) -> bool:
        """Whether the step that ended at t (s), with the trailing foot's normal force (N), ends double support."""
        return bool(lifts_off(self.record, t, normal_force))


def no_lift_off() -> np.recarray:
    """The record of a run without double support (the compiled loop's argument: never active)."""
    return np.zeros(1, LIFT_OFF).view(np.recarray)


@dataclass
class TrailingFoot:
    """The trailing foot while both feet stand: per row its slip (m) and rotation (rad) from its pose at
    the start, the centre of pressure's margin in its sole (m, NaN when unloaded), friction ratio and
    normal force (N), from the log's rows (:meth:`measure`)."""

    slip: np.ndarray = field(default_factory=lambda: np.zeros(0))
    rotation: np.ndarray = field(default_factory=lambda: np.zeros(0))
    cop_margin: np.ndarray = field(default_factory=lambda: np.zeros(0))
    friction_ratio: np.ndarray = field(default_factory=lambda: np.zeros(0))
    normal_force: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def measure(self, support, side: int, wrench: np.ndarray, foot: dict, landing_pos: np.ndarray,
                landing_quat: np.ndarray) -> None:
        """The measures of the rows given: the trailing foot ``side`` (0 = L, 1 = R), its ground contacts'
        wrench per row (world axes, about its sole point), its raw log columns ``foot`` (name:
        (n, width), log.FOOT_FIELDS) and its pose at the start (support.measure_rows computes them)."""
        n = wrench.shape[0]
        m = support.measure_rows(np.full(n, side, np.int8), wrench, foot["cfrc"], foot["com"], foot["sole"],
                                 foot["pos"], foot["quat"], foot["mat"], np.tile(landing_pos, (n, 1)),
                                 np.tile(landing_quat, (n, 1)))
        self.slip, self.rotation = m["slip"], m["rotation"]
        self.cop_margin, self.friction_ratio = m["cop_margin"], m["friction_ratio"]
        R = foot["mat"].reshape(-1, 3, 3)
        self.normal_force = np.einsum("nj,nj->n", R[:, :, 2], wrench[:, :3])  # (Rᵀ F)_z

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
