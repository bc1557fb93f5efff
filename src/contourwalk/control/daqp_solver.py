"""DAQP's C API for compiled code: ``daqp_quadprog`` of the daqp wheel's extension module, callable
from Numba's nopython code and, with ``NUMBA_DISABLE_JIT=1``, from Python through ctypes (the route
contourwalk.model.mjapi takes to libmujoco).

A QP  min 0.5 xᵀHx + fᵀx  s.t.  blower <= A x <= bupper  lives in a :class:`Problem`: its arrays
(H row-major, A row-major, the first ``ms`` bounds simple bounds on x, as daqp.solve takes them),
the solution and multipliers, and the two C structs DAQPProblem and DAQPResult as byte buffers that
point at them (the arrays never move).  A builder fills the arrays in compiled code and calls
:func:`solve`; the contact QP is one (contourwalk.control.wrench_qp), the double-support QP (the
wrench split between the feet, contourwalk.control.two_foot_qp) another: each makes its Problems with
:func:`problem` and calls :func:`solve`.

The structs' layout (DAQP 0.11's types.h and api.h) is checked at import against the Python
bindings' own ``daqp.solve`` (compiled with the real header) on probe problems: a daqp whose layout
differs raises ImportError naming its version instead of computing anything wrong.  (A layout so
different that its pointers move could crash the probe rather than fail it; the check is by
version first.)
"""

from __future__ import annotations

import ctypes
import importlib.metadata
from pathlib import Path
from typing import NamedTuple

import daqp
import numba
import numpy as np
from numba import njit, types

VERSION = importlib.metadata.version("daqp")
LAYOUT_CHECKED = ("0.11.0",)  # the versions whose headers the offsets below were read from
LIBRARY = Path(daqp.__file__).resolve()
INF = 1e30  # DAQP_INF: a bound at or beyond it is absent

# byte offsets: DAQPProblem {int n, m, ms; double *H, *f, *A, *bupper, *blower; int *sense,
# *break_points; int nh, problem_type} (80 bytes); DAQPResult {double *x, *lam; double fval,
# soft_slack; int exitflag, iter, nodes; double solve_time, setup_time} (64 bytes)
PROBLEM_INTS = {"n": 0, "m": 1, "ms": 2, "nh": 18, "problem_type": 19}  # (int32 index)
PROBLEM_POINTERS = {"H": 2, "f": 3, "A": 4, "bupper": 5, "blower": 6, "sense": 7, "break_points": 8}  # (int64 index)
RESULT_POINTERS = {"x": 0, "lam": 1}
RESULT_FVAL, RESULT_EXITFLAG, RESULT_ITERATIONS = 2, 8, 9  # (float64 index; int32 indices)
STRUCT_WORDS = 32  # 256 bytes per struct buffer, zero beyond the known fields


class BindingError(ImportError):
    def __init__(self, what: str):
        super().__init__(f"contourwalk: cannot bind daqp {VERSION}'s C API for the compiled loop: {what}")


def _bind():
    if numba.config.DISABLE_JIT:  # plain Python: ctypes into the same library
        f = ctypes.CDLL(str(LIBRARY)).daqp_quadprog
        f.restype, f.argtypes = None, [ctypes.c_size_t] * 3
        return f
    import llvmlite.binding as llvm

    llvm.load_library_permanently(str(LIBRARY))  # the symbol, resolved by name: the compiled code caches
    return types.ExternalFunction("daqp_quadprog", types.void(types.uintp, types.uintp, types.uintp))


daqp_quadprog = _bind()  # (result, problem, settings): settings 0 = DAQP's defaults, as daqp.solve's


class Problem(NamedTuple):
    """A dense QP for :func:`solve`: min 0.5 xᵀHx + fᵀx, blower <= [x[:ms]; A x] <= bupper."""

    H: np.ndarray  # (n, n)
    f: np.ndarray  # (n,)
    A: np.ndarray  # (m - ms, n)
    bupper: np.ndarray  # (m,)
    blower: np.ndarray  # (m,)
    sense: np.ndarray  # (m,) int32: 0 inequality, 5 equality, ... (daqp.solve's sense)
    x: np.ndarray  # (n,) the solution
    lam: np.ndarray  # (m,) the multipliers
    problem: np.ndarray  # DAQPProblem's bytes (int64 words)
    result: np.ndarray  # DAQPResult's bytes (int64 words)


def problem(n: int, m: int, ms: int = 0) -> Problem:
    """Arrays for a QP in n variables with m bounds (the first ms of them simple bounds on x),
    with the C structs pointing at them; every bound starts absent (±INF), every sense 0."""
    qp = Problem(np.zeros((n, n)), np.zeros(n), np.zeros((m - ms, n)), np.full(m, INF), np.full(m, -INF),
                 np.zeros(m, dtype=np.int32), np.zeros(n), np.zeros(m), np.zeros(STRUCT_WORDS, dtype=np.int64),
                 np.zeros(STRUCT_WORDS, dtype=np.int64))
    ints = qp.problem.view(np.int32)
    ints[PROBLEM_INTS["n"]], ints[PROBLEM_INTS["m"]], ints[PROBLEM_INTS["ms"]] = n, m, ms
    for name, k in PROBLEM_POINTERS.items():
        if name != "break_points":
            qp.problem[k] = getattr(qp, name).ctypes.data if getattr(qp, name).size else 0
    qp.result[RESULT_POINTERS["x"]] = qp.x.ctypes.data if n else 0
    qp.result[RESULT_POINTERS["lam"]] = qp.lam.ctypes.data if m else 0
    return qp


@njit(cache=True)
def solve(qp):
    """Solve ``qp`` (its arrays as filled); DAQP's exit flag (1: optimal; < 1: failed), x in qp.x."""
    daqp_quadprog(qp.result.ctypes.data, qp.problem.ctypes.data, 0)
    return qp.result.view(np.int32)[RESULT_EXITFLAG]


def objective(qp: Problem) -> float:
    """The optimal cost of the last :func:`solve`."""
    return float(qp.result.view(np.float64)[RESULT_FVAL])


def iterations(qp: Problem) -> int:
    return int(qp.result.view(np.int32)[RESULT_ITERATIONS])


# ---------------------------------------------------------------------- the layout check
def _probes():
    """Small QPs with known answers that use every field of the structs that :func:`solve` relies on:
    a dense H, f, a constraint row of A, simple bounds (ms > 0), an equality (sense)."""
    H = np.array([[2.0, 0.5], [0.5, 1.0]])
    f = np.array([-1.0, -2.0])
    yield H, f, np.array([[1.0, 1.0]]), np.array([1.0]), np.array([-INF]), np.zeros(1, np.int32)
    yield H, f, np.array([[1.0, 1.0]]), np.array([0.2, INF, 1.0]), np.array([-INF, -INF, -INF]), np.zeros(3, np.int32)
    yield (H, f, np.array([[1.0, -1.0], [1.0, 1.0]]), np.array([0.1, 0.5]), np.array([0.1, -INF]),
           np.array([5, 0], np.int32))


def check_layout() -> None:
    """Raise BindingError unless :func:`solve` gives daqp.solve's x, multipliers, cost, exit flag and
    iteration count on every probe."""
    for H, f, A, bu, bl, sense in _probes():
        x_ref, fval_ref, flag_ref, info = daqp.solve(H, f, A, bu, bl, sense)
        qp = problem(H.shape[0], bu.shape[0], bu.shape[0] - A.shape[0])
        for name, value in (("H", H), ("f", f), ("A", A), ("bupper", bu), ("blower", bl), ("sense", sense)):
            getattr(qp, name)[...] = value
        qp.result.view(np.float64)[RESULT_FVAL] = np.nan
        flag = solve(qp)
        if not (flag == flag_ref == 1 and np.array_equal(qp.x, x_ref) and np.array_equal(qp.lam, info["lam"])
                and objective(qp) == fval_ref and iterations(qp) == info["iterations"]):
            raise BindingError(f"DAQPProblem/DAQPResult do not match the layout of daqp {', '.join(LAYOUT_CHECKED)} "
                               f"(probe: exit flag {flag} against {flag_ref}, x {qp.x.tolist()} against {x_ref.tolist()})")


check_layout()
