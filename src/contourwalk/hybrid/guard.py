"""The guard of the hybrid loop (eq. 4): when the swing foot's step ends.

The paper's switching surface S is z_sw = 0 with ż_sw < 0 (eq. 3).  MuJoCo's soft contacts need a
rule that reads the contact itself: :func:`touchdown` is the one the loop runs (compiled, inside
contourwalk.hybrid.flow), and it notes when S was first reached in each step beside it.
:class:`TouchdownGuard` holds its state and settings for Python callers.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# the guard's state: [lifted (0/1), the time S was first reached in this step (NaN: not yet)]
LIFTED, SURFACE_TIME = 0, 1
# its settings: [touchdown_force (N), contact_force_min (N), min_step_fraction, lift_height (m)]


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
def touchdown(state, settings, t, z_sw, zdot, force, fraction):
    """Whether the step that began at time t (s) ended in a touchdown, from the swing sole's height
    z_sw (m) and vertical speed ż_sw (m/s), its normal contact force (N) and the phase fraction
    (θ - θ_0) / step length.  Once the foot has lifted off (no contact force, sole above
    lift_height) and the phase has passed min_step_fraction: a force above touchdown_force with the
    sole moving down, or above contact_force_min once the phase has reached θ* (a gentle, late
    landing).  Lighter touches are scuffs."""
    if state[LIFTED] == 0.0 and force == 0.0 and z_sw > settings[3]:
        state[LIFTED] = 1.0
    if state[LIFTED] == 0.0:
        return False
    if np.isnan(state[SURFACE_TIME]) and on_switching_surface(z_sw, zdot):
        state[SURFACE_TIME] = t
    return fraction > settings[2] and ((force > settings[0] and zdot < 0.0)
                                       or (force > settings[1] and fraction >= 1.0))


class TouchdownGuard:
    """The touchdown rule's settings and state (see :func:`touchdown`)."""

    def __init__(self, touchdown_force: float, contact_force_min: float, min_step_fraction: float,
                 lift_height: float):
        self.settings = np.array([touchdown_force, contact_force_min, min_step_fraction, lift_height])
        self.state = np.zeros(2)
        self.new_step()

    def new_step(self) -> None:
        self.state[:] = (0.0, np.nan)

    @property
    def lifted(self) -> bool:
        return bool(self.state[LIFTED])

    @property
    def surface_time(self) -> float | None:
        """When S (eq. 3) was first reached in this step (s), or None."""
        t = self.state[SURFACE_TIME]
        return None if np.isnan(t) else float(t)

    def __call__(self, t: float, z_sw: float, force: float, fraction: float, zdot: float) -> bool:
        return bool(touchdown(self.state, self.settings, t, z_sw, zdot, force, fraction))
