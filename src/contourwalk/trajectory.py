"""Desired position trajectories s_d(t) along the contour (Sec. III.1, VI.B), from a scenario file.

Three forms, none of which runs user code:

- ``paper``: s_d(t) = A e^(-b (t + c)) + v t + d, with the paper's A = 2.3 m, b = 0.3 1/s,
  c = 0.5 s, v = 0.6 m/s, d = -2.2 m (Sec. VI.B) as defaults;
- ``constant``: s_d(t) = s0 + v t;
- ``periodic``: ṡ_d(t) = v + a sin(2π t / T), so s_d = s0 + v t + a T/(2π) (1 - cos(2π t/T)).

On load s_d is checked to be monotonically increasing and C¹ over the run (ṡ_d > 0 on a fine grid
of [0, duration]; the closed forms are C^∞, so C¹ holds by construction).
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ConfigError
from .yamlio import Keys


class Trajectory:
    """s_d(t): ``traj(t)`` returns (s_d, ṡ_d, s̈_d) in m, m/s, m/s²."""

    kind = "trajectory"

    def __call__(self, t: float) -> tuple[float, float, float]:
        raise NotImplementedError

    def params(self) -> dict:
        raise NotImplementedError

    def check(self, duration: float, source: str | None = None, key: str = "s_d") -> None:
        ts = np.linspace(0.0, duration, max(200, int(duration * 200)) + 1)
        vals = np.array([self(float(t)) for t in ts])
        if not np.all(np.isfinite(vals)):
            raise ConfigError(source, key, "s_d(t) is not finite over the run")
        if np.min(vals[:, 1]) <= 0.0:
            i = int(np.argmin(vals[:, 1]))
            raise ConfigError(source, key, f"s_d must be monotonically increasing: ṡ_d({ts[i]:.2f} s) = "
                                           f"{vals[i, 1]:.4g} m/s <= 0")


class PaperTrajectory(Trajectory):
    kind = "paper"

    def __init__(self, A=2.3, b=0.3, c=0.5, v=0.6, d=-2.2):
        self.A, self.b, self.c, self.v, self.d = A, b, c, v, d

    def __call__(self, t):
        e = self.A * math.exp(-self.b * (t + self.c))
        return e + self.v * t + self.d, -self.b * e + self.v, self.b * self.b * e

    def params(self):
        return {"type": "paper", "A": self.A, "b": self.b, "c": self.c, "v": self.v, "d": self.d}


class ConstantSpeed(Trajectory):
    kind = "constant"

    def __init__(self, v=0.4, s0=0.0):
        self.v, self.s0 = v, s0

    def __call__(self, t):
        return self.s0 + self.v * t, self.v, 0.0

    def params(self):
        return {"type": "constant", "v": self.v, "s0": self.s0}


class PeriodicSpeed(Trajectory):
    kind = "periodic"

    def __init__(self, v=0.4, amplitude=0.1, period=4.0, s0=0.0):
        self.v, self.a, self.T, self.s0 = v, amplitude, period, s0

    def __call__(self, t):
        w = 2 * math.pi / self.T
        return (self.s0 + self.v * t + self.a / w * (1 - math.cos(w * t)),
                self.v + self.a * math.sin(w * t), self.a * w * math.cos(w * t))

    def params(self):
        return {"type": "periodic", "v": self.v, "amplitude": self.a, "period": self.T, "s0": self.s0}


def trajectory_from_config(data, source: str | None, duration: float) -> Trajectory:
    """Build and check s_d from the scenario's ``s_d`` mapping."""
    k = Keys(data if data is not None else {"type": "paper"}, source, "s_d.")
    kind = k.string("type", "paper", choices=("paper", "constant", "periodic"))
    if kind == "paper":
        tr = PaperTrajectory(A=k.number("A", 2.3), b=k.number("b", 0.3, nonneg=True), c=k.number("c", 0.5),
                             v=k.number("v", 0.6), d=k.number("d", -2.2))
    elif kind == "constant":
        tr = ConstantSpeed(v=k.number("v", 0.4), s0=k.number("s0", 0.0))
    else:
        tr = PeriodicSpeed(v=k.number("v", 0.4), amplitude=k.number("amplitude", 0.1),
                           period=k.number("period", 4.0, positive=True), s0=k.number("s0", 0.0))
    k.done()
    tr.check(duration, source, "s_d")
    return tr
