"""Numba options of the compiled loop's entry points (``flow.advance``, ``kinematics``, ``outputs``,
``stance_solve``): the cache, and Numba's reference counting off (docs/kernel.md, "No reference counting in
the loop").

``_nrt`` is a private Numba option (numba/numba#1204: not an official one).  Where a Numba release no longer
knows it, the loop compiles with reference counting, as before 23 December: the same results, about 1.4 x the
controller's cost per step, and no import error.
"""

from __future__ import annotations


def nrt_option_known() -> bool:
    """Whether this Numba knows the ``_nrt`` target option."""
    try:
        from numba.core.cpu import CPUTargetOptions
    except ImportError:
        return False
    return hasattr(CPUTargetOptions, "_nrt")


def loop_options(known: bool | None = None) -> dict:
    """``njit`` keywords for the loop's entry points: ``cache=True`` and, where Numba knows it, ``_nrt=False``."""
    known = nrt_option_known() if known is None else known
    return {"cache": True, "_nrt": False} if known else {"cache": True}


LOOP = loop_options()
