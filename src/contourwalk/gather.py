"""Copy chosen elements of MjData's arrays into one row with a single call.

The control loop logs, at every physics step, a few dozen numbers spread over MjData's arrays (site
and body positions, rotations, velocities, the stance foot's ``cfrc_ext``, ...).  Read one array at a
time, each read is a Python -> C call (~0.5-1 µs inside the loop); gathered, it is one ``np.take``.

MuJoCo allocates MjData's fixed-size arrays (``qpos`` ... ``cfrc_ext``) in one buffer, and the Python
bindings' arrays are views of it that never move.  :class:`Gather` makes one float64 view over the
span of the arrays it is given, turns each requested element into an index into that view (from the
arrays' own addresses, so it assumes no ordering of MuJoCo's fields), checks the span lies within
MjData's buffer size and that a first gather equals the direct reads, and then copies all of them with
one fancy index ``view[index]``.  Where any of that does not hold (another MuJoCo layout), it falls
back to copying the fields one by one: the same numbers, slower.
"""

from __future__ import annotations

import ctypes

import mujoco
import numpy as np


class Gather:
    """``g(out)`` writes the requested elements, in request order, into the float64 array ``out``.

    ``fields``: ``{name: (array, flat indices)}`` with arrays that are (views of) MjData's float64
    arrays.  ``g.cols[name]`` is the slice of ``out`` that holds ``name``; ``g.size`` the row length.
    """

    def __init__(self, data: mujoco.MjData, fields: dict[str, tuple[np.ndarray, list[int]]]):
        self.cols: dict[str, slice] = {}
        self._fields = []
        col = 0
        for name, (arr, idx) in fields.items():
            idx = [int(i) for i in idx]
            self.cols[name] = slice(col, col + len(idx))
            self._fields.append((arr.reshape(-1), np.array(idx, dtype=np.intp), self.cols[name]))
            col += len(idx)
        self.size = col
        self._data = data  # the view below points into data's memory: keep data alive
        self.view, self.index = self._one_view(data)
        self.fast = self.view is not None
        if self.fast:
            check, direct = np.empty(self.size), np.empty(self.size)
            self(check)
            self._slow(direct)
            if not np.array_equal(check, direct, equal_nan=True):
                self.fast, self.view, self.index = False, None, None

    def _one_view(self, data):
        arrays = [a for a, _, _ in self._fields]
        if not arrays or any(a.dtype != np.float64 or not a.flags.c_contiguous for a in arrays):
            return None, None
        addrs = [a.ctypes.data for a in arrays]
        base = min(addrs)
        end = max(p + a.nbytes for p, a in zip(addrs, arrays))
        if any((p - base) % 8 for p in addrs) or end - base > int(getattr(data, "nbuffer", 0)):
            return None, None
        view = np.ctypeslib.as_array((ctypes.c_double * ((end - base) // 8)).from_address(base))
        index = np.concatenate([(p - base) // 8 + idx for p, (_, idx, _) in zip(addrs, self._fields)])
        return view, index.astype(np.intp)

    def _slow(self, out: np.ndarray) -> None:
        for arr, idx, sl in self._fields:
            out[sl] = arr[idx]

    def __call__(self, out: np.ndarray) -> None:
        if self.fast:
            np.copyto(out, self.view[self.index])  # (faster than np.take(..., out=out) at this size)
        else:
            self._slow(out)
