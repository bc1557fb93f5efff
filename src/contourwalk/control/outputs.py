"""The paper's output functions (Sec. III), each with its value, Jacobian and drift.

Every quantity here is a scalar function h(q) of the configuration; ``evaluate(kin)`` returns
``(h, dh/dq, d)`` where ``d = dh/dq' q̈ ... `` is the *drift*: the part of ḧ that does not
depend on q̈, so that ḧ = (dh/dq) q̈ + d.  Jacobians are rows over MuJoCo's nv = 17 velocity
coordinates (see :mod:`contourwalk.model.biped`).

h_c(q) of eq. (8): [q9, theta_r,h, theta_p,h, x_h2sw, y_h2sw, z_sw, z_h] is
:func:`pattern_quantities`; the phase theta = x̄_h; the full output y = h(t, q) of eq. (11) plus
the swing-foot level outputs (MuJoCo's feet have mass, see README) is :class:`OutputFunction`.
"""

from __future__ import annotations

import numpy as np

from contourwalk.control.bezier import Bezier
from contourwalk.model.biped import PAPER, Biped, other
from contourwalk.model.kinematics import Kinematics


class Quantity:
    """A scalar function of q: value, Jacobian row (nv,), drift (so that ḧ = J q̈ + drift)."""

    name = "quantity"

    def evaluate(self, kin: Kinematics) -> tuple[float, np.ndarray, float]:
        raise NotImplementedError


class PointCoordinate(Quantity):
    """Coordinate ``axis`` (0 = x, 1 = y, 2 = z) of a point, optionally minus another point's."""

    def __init__(self, point: str, axis: int, minus: str | None = None, name: str = ""):
        self.point, self.axis, self.minus = point, axis, minus
        self.name = name or f"{point}[{axis}]"

    def evaluate(self, kin):
        a = kin.points[self.point]
        i = self.axis
        if self.minus is None:
            return float(a.p[i]), a.J[i], float(a.drift[i])
        b = kin.points[self.minus]
        return float(a.p[i] - b.p[i]), a.J[i] - b.J[i], float(a.drift[i] - b.drift[i])


class JointAngle(Quantity):
    """A hinge angle (rad): its qpos, a unit Jacobian row, zero drift."""

    def __init__(self, biped: Biped, joint: str):
        self.name = joint
        self.qadr = biped.qadr[joint]
        self.row = np.zeros(biped.nv)
        self.row[biped.dof[joint]] = 1.0
        self._qpos = None

    def bind(self, data) -> None:
        self._qpos = data.qpos

    def evaluate(self, kin):
        return float(self._qpos[self.qadr]), self.row, 0.0


class HipRollAngle(Quantity):
    """theta_r,h: angle from the horizontal plane to the vector H_st -> H_sw (rad).

    theta = asin(dz / w) with dz = z(H_sw) - z(H_st) and w the (constant) hip width.
    """

    name = "theta_rh"

    def __init__(self, stance: str):
        self.st, self.sw = f"hip_{stance}", f"hip_{other(stance)}"
        self.w = PAPER["w"]

    def evaluate(self, kin):
        a, b = kin.points[self.sw], kin.points[self.st]
        dz = a.p[2] - b.p[2]
        Jz = a.J[2] - b.J[2]
        dzdot = a.v[2] - b.v[2]
        r = dz / self.w
        c = np.sqrt(1.0 - r * r)
        g = 1.0 / (self.w * c)  # d theta / d dz
        h = r / (self.w**2 * c**3)  # d2 theta / d dz2
        return float(np.arcsin(r)), g * Jz, float(g * (a.drift[2] - b.drift[2]) + h * dzdot**2)


class TrunkPitchAngle(Quantity):
    """theta_p,h: angle from the Z_w axis to the trunk link H -> trunk top (rad), signed.

    theta = atan2(dx, dz) of d = p(trunk top) - p(H): positive when the trunk leans forward.
    """

    name = "theta_ph"

    def evaluate(self, kin):
        a, b = kin.points["trunk_top"], kin.points["hip"]
        dx, dz = a.p[0] - b.p[0], a.p[2] - b.p[2]
        r2 = dx * dx + dz * dz
        gx, gz = dz / r2, -dx / r2
        hxx, hzz, hxz = -2 * dx * dz / r2**2, 2 * dx * dz / r2**2, (dx * dx - dz * dz) / r2**2
        vx, vz = a.v[0] - b.v[0], a.v[2] - b.v[2]
        J = gx * (a.J[0] - b.J[0]) + gz * (a.J[2] - b.J[2])
        drift = (gx * (a.drift[0] - b.drift[0]) + gz * (a.drift[2] - b.drift[2])
                 + hxx * vx * vx + 2 * hxz * vx * vz + hzz * vz * vz)
        return float(np.arctan2(dx, dz)), J, float(drift)


class FootTilt(Quantity):
    """Component ``axis`` (0 = x, 1 = y) of the foot's sole normal n = R e_z in the world (-).

    n_x = n_y = 0 is a level foot.  ṅ = ω × n, n̈ = α × n + ω × (ω × n).
    """

    def __init__(self, side: str, axis: int):
        self.frame, self.axis = f"foot_{side}", axis
        self.name = f"n{'xy'[axis]}_{side}"

    def evaluate(self, kin):
        fr = kin.frames[self.frame]
        n = fr.R[:, 2]
        # rows of -[n]x Jr: (ω × n)_i
        i = self.axis
        j, k = (i + 1) % 3, (i + 2) % 3
        J = fr.Jr[j] * n[k] - fr.Jr[k] * n[j]
        w = fr.w
        # ω × (ω × n) = ω (ω·n) - n (ω·ω), component i
        wn = w[0] * n[0] + w[1] * n[1] + w[2] * n[2]
        ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
        drift = (fr.drift[j] * n[k] - fr.drift[k] * n[j]) + w[i] * wn - n[i] * ww
        return float(n[i]), J, float(drift)


def pattern_quantities(biped: Biped, stance: str) -> list[Quantity]:
    """h_c(q) of eq. (8) for the given stance leg, in the paper's order."""
    sw = other(stance)
    return [
        JointAngle(biped, "trunk"),  # q9
        HipRollAngle(stance),  # theta_r,h
        TrunkPitchAngle(),  # theta_p,h
        PointCoordinate(f"sole_{sw}", 0, minus="hip", name="x_h2sw"),
        PointCoordinate(f"sole_{sw}", 1, minus="hip", name="y_h2sw"),
        PointCoordinate(f"sole_{sw}", 2, name="z_sw"),
        PointCoordinate("hip", 2, name="z_h"),
    ]




class OutputFunction:
    """y = h(t, q) of eq. (11), plus the swing foot's two tilt outputs (11 outputs in all).

    y   = [x_h - s_d(t), y_h - sigma(theta), h_c(q) - phi(theta), n_x,sw, n_y,sw]
    sigma: the gait's lateral sway (m); sigma = 0 is the paper's contour error y_h.
    theta = x̄_h = x_h - x_st (phase, m), with (x_st, y_st) the stance foot position of the step.
    ``evaluate`` returns (y, ẏ, J, drift) with ÿ = J q̈ + drift (the terms of eq. 12:
    drift = d/dq(dh/dq q̇) q̇ + ∂²h/∂t²).
    """

    n = 11

    def __init__(self, biped: Biped, gait_phi: dict[str, Bezier], sway: dict[str, Bezier] | None = None):
        """gait_phi: {'L': Bezier, 'R': Bezier}, the 7 walking-pattern rows for each stance;
        sway: the same for the hip's lateral sway sigma(theta) (one row), None for sigma = 0."""
        self.biped = biped
        self.set_pattern(gait_phi, sway)
        self._h_c = {s: pattern_quantities(biped, s) for s in ("L", "R")}
        self._tilt = {s: [FootTilt(other(s), 0), FootTilt(other(s), 1)] for s in ("L", "R")}
        self._xh = PointCoordinate("hip", 0, name="x_h")
        self._yh = PointCoordinate("hip", 1, name="y_h")
        nv = biped.nv
        self.y = np.zeros(self.n)
        self.ydot = np.zeros(self.n)
        self.J = np.zeros((self.n, nv))
        self.drift = np.zeros(self.n)
        self.theta = 0.0
        self.theta_dot = 0.0

    def set_pattern(self, gait_phi: dict[str, Bezier], sway: dict[str, Bezier] | None = None) -> None:
        """Track another walking pattern (a gait family's blend for the coming step)."""
        self.phi = gait_phi
        self.sway = sway

    def bind(self, data) -> None:
        for qs in self._h_c.values():
            for q in qs:
                if isinstance(q, JointAngle):
                    q.bind(data)

    def evaluate(self, kin: Kinematics, stance: str, x_st: float, t: float,
                 s_d: tuple[float, float, float]):
        """Outputs at time t (s) with s_d = (s_d(t), ṡ_d(t), s̈_d(t)) in m, m/s, m/s²."""
        qd = kin.qvel
        y, yd, J, dr = self.y, self.ydot, self.J, self.drift
        xh, Jx, dx = self._xh.evaluate(kin)
        yh, Jy, dy = self._yh.evaluate(kin)
        y[0], J[0], dr[0] = xh - s_d[0], Jx, dx - s_d[2]
        yd[0] = Jx @ qd - s_d[1]
        # phase theta = x̄_h = x_h - x_st
        theta = xh - x_st
        thd = Jx @ qd
        self.theta, self.theta_dot = theta, thd
        if self.sway is None:
            y[1], J[1], dr[1] = yh, Jy, dy
        else:  # contour error about the sway: y_h - sigma(theta)
            sg, dsg, ddsg = (float(x[0]) for x in self.sway[stance].extended(theta))
            y[1], J[1], dr[1] = yh - sg, Jy - dsg * Jx, dy - dsg * dx - ddsg * thd * thd
        yd[1] = J[1] @ qd
        phi, dphi, ddphi = self.phi[stance].extended(theta)  # C¹ beyond the step's ends
        for i, q in enumerate(self._h_c[stance]):
            v, Jq, dq = q.evaluate(kin)
            r = 2 + i
            y[r] = v - phi[i]
            J[r] = Jq - dphi[i] * Jx
            yd[r] = J[r] @ qd
            dr[r] = dq - dphi[i] * dx - ddphi[i] * thd * thd
        for i, q in enumerate(self._tilt[stance]):
            v, Jq, dq = q.evaluate(kin)
            r = 9 + i
            y[r], J[r], dr[r] = v, Jq, dq
            yd[r] = Jq @ qd
        return y, yd, J, dr
