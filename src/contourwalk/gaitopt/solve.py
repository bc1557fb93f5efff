"""The gait optimizer (Sec. VI.A): SLSQP (scipy) over the decision vector of
:class:`~contourwalk.gaitopt.parametrization.Parametrization` from the documented initial guess, with
finite-difference gradients of the cost and all constraints computed in one pass.  Cost: the integral of
squared hinge torque per metre walked at the nominal speed (relative to the initial guess's) plus a
weighted curvature of the pattern."""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from contourwalk.config.gait_schema import OptimizerFile
from contourwalk.control.gait import Gait
from contourwalk.gaitopt.check import Residual, check, smoothness, sway_smoothness
from contourwalk.gaitopt.constraints import Evaluator
from contourwalk.gaitopt.parametrization import Parametrization
from contourwalk.gaitopt.settings import with_settings


@dataclass
class OptimizationResult:
    gait: Gait
    x: np.ndarray
    cost: float
    max_violation: float
    iterations: int
    evaluations: int
    seconds: float
    success: bool
    message: str
    residuals: list[Residual]


class _Problem:
    """Cost and constraints of x, with finite-difference gradients computed in one pass and cached."""

    def __init__(self, cfg: OptimizerFile, evaluator: Evaluator):
        self.cfg, self.evaluator = cfg, evaluator
        self.parametrization = Parametrization(cfg, evaluator.gait_model)
        self.nevals = 0
        self._x = None
        self._gx = None
        self.cost_scale = 1.0

    SLACK = 1e-6  # the optimizer keeps every inequality this far inside its bound

    def evaluate(self, x: np.ndarray):
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            gait = self.parametrization.gait(x)
            cost, g, parts = self.evaluator.constraint_vector(gait)
        self.nevals += 1
        self.last_cost = cost
        f = cost / self.cost_scale + smoothness(gait, self.cfg.smoothness.weights())
        if self.cfg.sway:
            f += self.cfg.sway_smoothness * sway_smoothness(gait)
        if not (np.isfinite(f) and np.all(np.isfinite(g))):  # a singular pose met by a line search
            f = 1e6 if not np.isfinite(f) else f
            g = np.nan_to_num(g, nan=-1e3, posinf=1e3, neginf=-1e3)
        return f, g - self.SLACK, parts

    def _at(self, x):
        if self._x is None or not np.array_equal(x, self._x):
            self._x = x.copy()
            self._val = self.evaluate(x)
            self._val_cost = self.last_cost
            self._gx = None
        return self._val

    def _grad(self, x):
        self._at(x)
        if self._gx is None:
            f0, g0, _ = self._val
            h = self.cfg.solver.fd_step
            n = len(x)
            gf = np.zeros(n)
            gg = np.zeros((len(g0), n))
            for i in range(n):
                xp = x.copy()
                xp[i] += h
                f1, g1, _ = self.evaluate(xp)
                gf[i] = (f1 - f0) / h
                gg[:, i] = (g1 - g0) / h
            self._gx = (gf, gg)
        return self._gx

    def f(self, x):
        return self._at(x)[0]

    def g(self, x):
        return self._at(x)[1]

    def df(self, x):
        return self._grad(x)[0]

    def dg(self, x):
        return self._grad(x)[1]


def optimize(cfg: OptimizerFile, progress=None, x0: np.ndarray | None = None) -> OptimizationResult:
    """SLSQP from the documented initial guess (or ``x0``); ``progress`` gets one line per iteration.
    With ``cfg.continuation`` the speeds listed there come first, each started from the last result
    (the contact constraints' speed window keeps its width)."""
    if cfg.continuation:
        half = 0.5 * (cfg.speeds[1] - cfg.speeds[0])
        for v in cfg.continuation:
            if progress:
                progress(f"gait optimize: continuation at {v} m/s")
            step = with_settings(cfg, continuation=[], nominal_speed=v, speeds=[max(v - half, 0.0), v + half])
            x0 = optimize(step, progress, x0).x
        if progress:
            progress(f"gait optimize: the final speed {cfg.nominal_speed} m/s")
        cfg = with_settings(cfg, continuation=[])
    t0 = time.perf_counter()
    evaluator = Evaluator(cfg)
    problem = _Problem(cfg, evaluator)
    x0 = problem.parametrization.initial() if x0 is None else np.asarray(x0, dtype=float)
    problem.evaluate(x0)
    problem.cost_scale = max(problem.last_cost, 1e-12)
    c0, g0, _ = problem.evaluate(x0)
    problem._x = None
    iterations = [0]

    def worst(g):
        return float(max(0.0, -np.min(g)))

    if progress:
        progress(f"gait optimize: {problem.parametrization.n} variables, {len(g0)} inequality constraints, "
                 f"order {cfg.order}, support {cfg.support}")
        progress(f"cost = J_u / J_u(x0) + S (smoothness weights {list(cfg.smoothness.weights())}), "
                 f"J_u(x0) = {problem.cost_scale:.5g} N^2 m^2 s/m")
        progress(f"{'iter':>4} {'cost':>12} {'J_u':>12} {'worst viol.':>12} {'evals':>6} {'time s':>7}")
        progress(f"{0:>4} {c0:>12.6g} {problem.last_cost:>12.5g} {worst(g0):>12.3g} {problem.nevals:>6} "
                 f"{time.perf_counter() - t0:>7.1f}")

    def callback(xk):
        iterations[0] += 1
        f, g, _ = problem._at(xk)
        if progress:
            progress(f"{iterations[0]:>4} {f:>12.6g} {problem._val_cost:>12.5g} {worst(g + problem.SLACK):>12.3g} "
                     f"{problem.nevals:>6} {time.perf_counter() - t0:>7.1f}")

    solution = minimize(problem.f, x0, jac=problem.df, method="SLSQP", bounds=problem.parametrization.bounds(),
                   constraints=[{"type": "ineq", "fun": problem.g, "jac": problem.dg}],
                   options={"maxiter": cfg.solver.maxiter, "ftol": cfg.solver.ftol}, callback=callback)
    x = solution.x
    gait = problem.parametrization.gait(x)
    f, g, _ = problem.evaluate(x)
    g = g + problem.SLACK
    biped = evaluator.biped
    gait.robot = biped.params.as_dict()
    gait.model_hash = biped.hash()
    gait.name = cfg.name
    if cfg.support == "contact":
        gait.speed = cfg.nominal_speed  # (a gait family's member says the speed it was made for)
    rows = check(gait, cfg, biped)
    gait.margins = {r.name: r.value for r in rows if np.isfinite(r.value)}
    gait.notes = (f"gait optimize: SLSQP, {iterations[0]} iterations, {problem.nevals} evaluations, "
                  f"{time.perf_counter() - t0:.1f} s; cost = integral of |u|^2 per metre at "
                  f"{cfg.nominal_speed} m/s. A1, A2 and A3 are exact but for the theta_rh row, bounded by "
                  f"{cfg.constraints.bounded_max:g} rad/m (not exactly reachable with a downward touchdown velocity, "
                  "docs/gait.md); the swing-tilt rows are reported.")
    secs = time.perf_counter() - t0
    if progress:
        progress(f"done: {solution.message} ({iterations[0]} iterations, {problem.nevals} evaluations, {secs:.1f} s); "
                 f"cost {f:.6g}, J_u {problem.last_cost:.5g}, worst violation {worst(g):.3g}")
    return OptimizationResult(gait, x, f, worst(g), iterations[0], problem.nevals, secs,
                              bool(solution.success), str(solution.message), rows)
