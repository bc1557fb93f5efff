"""Desired position trajectories s_d(t) along the contour (Sec. III.1, VI.B), from a scenario file.

Four forms (keys and defaults: contourwalk.config.schema, docs/scenario.md), none of which runs user code:

- ``paper``: s_d(t) = A e^(-b (t + c)) + v t + d, with the paper's A = 2.3 m, b = 0.3 1/s,
  c = 0.5 s, v = 0.6 m/s, d = -2.2 m (Sec. VI.B) as defaults;
- ``constant``: s_d(t) = s0 + v t;
- ``periodic``: ṡ_d(t) = v + a sin(2π t / T), so s_d = s0 + v t + a T/(2π) (1 - cos(2π t/T));
- ``piecewise``: a speed profile ``speeds: [[t_0, v_0], [t_1, v_1], ...]`` (from t_i on, ṡ_d = v_i)
  whose changes are linear ramps of ``blend`` seconds (starting at t_i), s_d(0) = ``s0``.  With
  ``blend: 0`` ṡ_d jumps, s_d is not C¹, and the file is refused.

On load s_d is checked over the run on a fine grid of [0, duration]: finite, monotonically
increasing (ṡ_d > 0), and C¹ (s_d and ṡ_d change between grid points by no more than their
derivatives allow, and ṡ_d is the derivative of s_d).
"""

from __future__ import annotations

import math

import numpy as np

from contourwalk.config.errors import ConfigError
from contourwalk.config.schema import ConstantSd, PaperSd, PeriodicSd, PiecewiseSd

_PAPERSD, _CONSTANTSD, _PERIODICSD = PaperSd(), ConstantSd(), PeriodicSd()  # the defaults


class Trajectory:
    """s_d(t): ``traj(t)`` returns (s_d, ṡ_d, s̈_d) in m, m/s, m/s²."""

    kind = "trajectory"

    def __call__(self, t: float) -> tuple[float, float, float]:
        raise NotImplementedError

    def params(self) -> dict:
        raise NotImplementedError

    def table(self, times: np.ndarray) -> np.ndarray:
        """(n, 3): [s_d, ṡ_d, s̈_d] at each of ``times`` (s), as ``traj(t)`` gives them."""
        return np.array([self(t) for t in np.asarray(times, float).tolist()], dtype=float).reshape(-1, 3)

    def check(self, duration: float, source: str | None = None, key: str = "s_d") -> None:
        ts = np.linspace(0.0, duration, max(200, int(duration * 200)) + 1)
        vals = np.array([self(float(t)) for t in ts])
        if not np.all(np.isfinite(vals)):
            raise ConfigError(source, key, "s_d(t) is not finite over the run")
        if np.min(vals[:, 1]) <= 0.0:
            i = int(np.argmin(vals[:, 1]))
            raise ConfigError(source, key, f"s_d must be monotonically increasing: ṡ_d({ts[i]:.2f} s) = "
                                           f"{vals[i, 1]:.4g} m/s <= 0")
        # C¹: between neighbouring grid points ṡ_d may change by at most what s̈_d allows, and the
        # change of s_d must match the trapezoid of ṡ_d (ṡ_d is the derivative of s_d)
        h = np.diff(ts)
        s, v, a = vals[:, 0], vals[:, 1], vals[:, 2]
        amax = np.maximum(np.abs(a[:-1]), np.abs(a[1:]))
        dv = np.abs(np.diff(v))
        jump = dv > 1.05 * amax * h + 1e-9 * (1.0 + np.abs(v[1:]))
        if np.any(jump):
            i = int(np.argmax(jump))
            raise ConfigError(source, key, f"s_d must be continuously differentiable (C¹): ṡ_d jumps from "
                                           f"{v[i]:.4g} to {v[i + 1]:.4g} m/s near t = {ts[i + 1]:.3f} s")
        ds = np.diff(s) - 0.5 * (v[:-1] + v[1:]) * h
        bad = np.abs(ds) > amax * h * h + 1e-9 * (1.0 + np.abs(s[1:]))
        if np.any(bad):
            i = int(np.argmax(bad))
            raise ConfigError(source, key, f"s_d must be continuously differentiable (C¹): s_d and ṡ_d "
                                           f"disagree near t = {ts[i + 1]:.3f} s")


class PaperTrajectory(Trajectory):
    kind = "paper"

    def __init__(self, A=_PAPERSD.A, b=_PAPERSD.b, c=_PAPERSD.c, v=_PAPERSD.v, d=_PAPERSD.d):
        self.A, self.b, self.c, self.v, self.d = A, b, c, v, d

    def __call__(self, t):
        e = self.A * math.exp(-self.b * (t + self.c))
        return e + self.v * t + self.d, -self.b * e + self.v, self.b * self.b * e

    def table(self, times):
        t = np.asarray(times, float)
        e = self.A * np.exp(-self.b * (t + self.c))
        return np.stack([e + self.v * t + self.d, -self.b * e + self.v, self.b * self.b * e], axis=1)

    def params(self):
        return {"type": "paper", "A": self.A, "b": self.b, "c": self.c, "v": self.v, "d": self.d}


class ConstantSpeed(Trajectory):
    kind = "constant"

    def __init__(self, v=_CONSTANTSD.v, s0=_CONSTANTSD.s0):
        self.v, self.s0 = v, s0

    def __call__(self, t):
        return self.s0 + self.v * t, self.v, 0.0

    def table(self, times):
        t = np.asarray(times, float)
        return np.stack([self.s0 + self.v * t, np.full_like(t, self.v), np.zeros_like(t)], axis=1)

    def params(self):
        return {"type": "constant", "v": self.v, "s0": self.s0}


class PeriodicSpeed(Trajectory):
    kind = "periodic"

    def __init__(self, v=_PERIODICSD.v, amplitude=_PERIODICSD.amplitude, period=_PERIODICSD.period,
                 s0=_PERIODICSD.s0):
        self.v, self.a, self.T, self.s0 = v, amplitude, period, s0

    def __call__(self, t):
        w = 2 * math.pi / self.T
        return (self.s0 + self.v * t + self.a / w * (1 - math.cos(w * t)),
                self.v + self.a * math.sin(w * t), self.a * w * math.cos(w * t))

    def params(self):
        return {"type": "periodic", "v": self.v, "amplitude": self.a, "period": self.T, "s0": self.s0}


class PiecewiseSpeed(Trajectory):
    """ṡ_d(t) = v_i from t_i on, each change a linear ramp of ``blend`` s starting at t_i."""

    kind = "piecewise"

    def __init__(self, speeds, blend=PiecewiseSd.model_fields["blend"].default,
                 s0=PiecewiseSd.model_fields["s0"].default):
        self.speeds = [(float(t), float(v)) for t, v in speeds]
        self.blend = float(blend)
        self.s0 = float(s0)
        # s_d at the start of each segment [t_i, t_{i+1})
        self._s = [self.s0]
        for i in range(1, len(self.speeds)):
            self._s.append(self._s[-1] + self._integral(i - 1, self.speeds[i][0]))

    def _ramp(self, i, tau):
        """(∫ ṡ_d, ṡ_d, s̈_d) at tau s into segment i."""
        vi = self.speeds[i][1]
        vp = self.speeds[i - 1][1] if i > 0 else vi
        b = self.blend
        if i == 0 or b == 0.0 or vp == vi:
            return vi * tau, vi, 0.0
        if tau < b:
            acc = (vi - vp) / b
            return vp * tau + 0.5 * acc * tau * tau, vp + acc * tau, acc
        return 0.5 * (vp + vi) * b + vi * (tau - b), vi, 0.0

    def _integral(self, i, t):
        """∫ ṡ_d from t_i to t (t_i <= t <= t_{i+1})."""
        return self._ramp(i, t - self.speeds[i][0])[0]

    def __call__(self, t):
        i = 0
        while i + 1 < len(self.speeds) and t >= self.speeds[i + 1][0]:
            i += 1
        ds, v, a = self._ramp(i, t - self.speeds[i][0])
        return self._s[i] + ds, v, a

    def params(self):
        return {"type": "piecewise", "speeds": [list(p) for p in self.speeds], "blend": self.blend,
                "s0": self.s0}


def trajectory_from_section(section, duration: float, source: str | None = None) -> Trajectory:
    """s_d from a validated ``s_d`` section (contourwalk.config.schema), checked over [0, duration]."""
    kw = section.model_dump(exclude={"type"})
    tr = {"paper": PaperTrajectory, "constant": ConstantSpeed, "periodic": PeriodicSpeed,
          "piecewise": PiecewiseSpeed}[section.type](**kw)
    tr.check(duration, source, "s_d")
    return tr
