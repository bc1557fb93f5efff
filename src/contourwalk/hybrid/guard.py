"""The guard of the hybrid loop (eq. 4): when the swing foot's step ends.

The paper's switching surface S is z_sw = 0 with ż_sw < 0 (eq. 3).  MuJoCo's soft contacts need a
rule that reads the contact itself: :func:`touchdown` is the one the loop runs (compiled, inside
contourwalk.hybrid.flow), and it notes when S was first reached in each step beside it.
:class:`TouchdownGuard` owns its settings and state (a :class:`GuardRecord`, which the compiled loop
is given) and calls the same function for Python callers.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from contourwalk.config.loop_schema import GuardSection

SETTINGS = np.dtype([(name, np.float64) for name in ("touchdown_force", "contact_force_min", "min_step_fraction",
                                                     "lift_height")])  # the compiled rule's part of GuardSection
STATE = np.dtype([("lifted", np.float64),  # 0/1
                  ("surface_time", np.float64)])  # s: when S was first reached in this step (NaN: not yet)


class GuardRecord(NamedTuple):
    """The guard's settings and state, one record each (numpy record arrays of length 1)."""

    settings: np.recarray
    state: np.recarray


@njit(cache=True)
def sole_zdot(cvel, sole, com):
    """Vertical velocity (m/s) of a sole point p on a foot whose cvel = [ω; v_c] is given at its
    root's subtree com c: v = v_c + ω × (p - c), as mj_objectVelocity."""
    return cvel[5] + cvel[0] * (sole[1] - com[1]) - cvel[1] * (sole[0] - com[0])


@njit(cache=True)
def sole_zdot_rows(cvel, sole, com, out):
    """:func:`sole_zdot` of each row."""
    for i in range(out.shape[0]):
        out[i] = sole_zdot(cvel[i], sole[i], com[i])


@njit(cache=True)
def on_switching_surface(z_sw, zdot_sw, tol=0.0):
    """S of eq. (3): z_sw = 0 (at or below tol, m) and ż_sw < 0."""
    return z_sw <= tol and zdot_sw < 0.0


@njit(cache=True)
def touchdown(guard, t, z_sw, zdot, force, fraction):
    """Whether the step that began at time t (s) ended in a touchdown, from the swing sole's height
    z_sw (m) and vertical speed ż_sw (m/s), its normal contact force (N) and the phase fraction
    (θ - θ_0) / step length.  Once the foot has lifted off (no contact force, sole above
    lift_height) and the phase has passed min_step_fraction: a force above touchdown_force with the
    sole moving down, or above contact_force_min once the phase has reached θ* (a gentle, late
    landing).  Lighter touches are scuffs.  ``guard``: a GuardRecord."""
    settings, state = guard.settings[0], guard.state[0]
    if state.lifted == 0.0 and force == 0.0 and z_sw > settings.lift_height:
        state.lifted = 1.0
    if state.lifted == 0.0:
        return False
    if np.isnan(state.surface_time) and on_switching_surface(z_sw, zdot):
        state.surface_time = t
    return fraction > settings.min_step_fraction and (
        (force > settings.touchdown_force and zdot < 0.0) or (force > settings.contact_force_min and fraction >= 1.0))


class TouchdownGuard:
    """The touchdown rule's settings (a scenario's ``guard``, :class:`GuardSection`) and state (see :func:`touchdown`)."""

    def __init__(self, settings: GuardSection | None = None):
        section = settings or GuardSection()
        settings = np.zeros(1, SETTINGS).view(np.recarray)
        settings[0] = tuple(getattr(section, name) for name in SETTINGS.names)
        self.record = GuardRecord(settings, np.zeros(1, STATE).view(np.recarray))
        self.settings = self.record.settings[0]
        self.new_step()

    def new_step(self) -> None:
        self.record.state[0] = (0.0, np.nan)

    @property
    def lifted(self) -> bool:
        return bool(self.record.state[0].lifted)

    @property
    def surface_time(self) -> float | None:
        """When S (eq. 3) was first reached in this step (s), or None."""
        t = self.record.state[0].surface_time
        return None if np.isnan(t) else float(t)

    def __call__(self, t: float, z_sw: float, force: float, fraction: float, zdot: float) -> bool:
        return bool(touchdown(self.record, t, z_sw, zdot, force, fraction))
