"""The guard of the hybrid loop (eq. 4): when the swing foot's step ends.

The paper's switching surface S is z_sw = 0 with ż_sw < 0 (eq. 3).  MuJoCo's soft contacts need a
rule that reads the contact itself: :class:`TouchdownGuard` is the one the loop uses, and it notes
when S was first reached in each step beside it.
"""

from __future__ import annotations

from collections.abc import Callable


def sole_zdot(cvel, sole, com):
    """Vertical velocity (m/s) of a sole point p on a foot whose cvel = [ω; v_c] is given at its
    root's subtree com c: v = v_c + ω × (p - c), as mj_objectVelocity; one row or one per step."""
    return (cvel[..., 5] + cvel[..., 0] * (sole[..., 1] - com[..., 1])
            - cvel[..., 1] * (sole[..., 0] - com[..., 0]))


def on_switching_surface(z_sw: float, zdot_sw: float, tol: float = 0.0) -> bool:
    """S of eq. (3): z_sw = 0 (at or below tol, m) and ż_sw < 0."""
    return z_sw <= tol and zdot_sw < 0.0


class TouchdownGuard:
    """The touchdown rule: once the swing foot has lifted off (no contact force, sole above
    ``lift_height``) and the phase has passed ``min_step_fraction`` of the step, a normal contact force
    above ``touchdown_force`` with the sole moving down, or above ``contact_force_min`` once the
    phase has reached θ* (a gentle, late landing).  Lighter touches are scuffs.
    """

    def __init__(self, touchdown_force: float, contact_force_min: float, min_step_fraction: float,
                 lift_height: float):
        self.touchdown_force = touchdown_force  # N
        self.contact_force_min = contact_force_min  # N
        self.min_step_fraction = min_step_fraction
        self.lift_height = lift_height  # m
        self.new_step()

    def new_step(self) -> None:
        self.lifted = False
        self.surface_time: float | None = None  # when S (eq. 3) was first reached in this step

    def __call__(self, t: float, z_sw: float, force: float, fraction: float, zdot: Callable[[], float]) -> bool:
        """Whether the step that began at time t (s) ended in a touchdown: swing sole height z_sw (m),
        its normal contact force (N), the phase fraction (θ - θ_0) / step length, and ż_sw (m/s) as a
        function (evaluated only when the rule needs it)."""
        if not self.lifted and force == 0.0 and z_sw > self.lift_height:
            self.lifted = True
        if not self.lifted:
            return False
        if self.surface_time is None and z_sw <= 0.0 and on_switching_surface(z_sw, zdot()):
            self.surface_time = t
        return fraction > self.min_step_fraction and (
            (force > self.touchdown_force and zdot() < 0.0) or (force > self.contact_force_min and fraction >= 1.0))
