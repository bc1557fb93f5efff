"""MuJoCo's C API for compiled code: the functions of the ``libmujoco.so`` that the mujoco wheel
ships, callable from Numba's nopython code and, with ``NUMBA_DISABLE_JIT=1``, from Python.

Pointers are passed as integers: ``MjModel._address``, ``MjData._address`` and numpy arrays'
``.ctypes.data``.  :func:`contacts` reads ``d->ncon`` and ``d->contact`` at offsets found and checked
at import against the Python bindings; a MuJoCo whose library or layout does not fit raises
ImportError here, naming its version, instead of computing anything wrong.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import mujoco
import numba
import numpy as np
from numba import njit, types

VERSION = mujoco.__version__


class BindingError(ImportError):
    def __init__(self, what: str):
        super().__init__(f"contourwalk: cannot bind MuJoCo {VERSION}'s C API for the compiled loop: {what}")


def _library() -> Path:
    here = Path(mujoco.__file__).resolve().parent
    libs = sorted(here.glob(f"libmujoco.so.{VERSION}")) or sorted(here.glob("libmujoco.so*"))
    if not libs:
        raise BindingError(f"no libmujoco.so in {here}")
    return libs[0]


LIBRARY = _library()
_lib = ctypes.CDLL(str(LIBRARY))
if _lib.mj_version() != mujoco.mj_version():
    raise BindingError(f"{LIBRARY.name} is version {_lib.mj_version()}, the bindings {mujoco.mj_version()}")

# (name, result, argument types): pointers as uintp; every signature as in MuJoCo 4.0's mujoco.h
P, I = types.uintp, types.intc
_SIGNATURES = {
    "mj_step1": (types.void, (P, P)),
    "mj_step2": (types.void, (P, P)),
    "mj_fwdPosition": (types.void, (P, P)),
    "mj_fwdVelocity": (types.void, (P, P)),
    "mj_rnePostConstraint": (types.void, (P, P)),
    "mj_jacSite": (types.void, (P, P, P, P, I)),  # m, d, jacp (3 x nv), jacr (3 x nv), site
    "mj_jacDot": (types.void, (P, P, P, P, P, I)),  # m, d, jacp, jacr, point (3), body
    "mj_mulM": (types.void, (P, P, P, P)),  # m, d, res (nv), vec (nv)
    "mj_contactForce": (types.void, (P, P, I, P)),  # m, d, contact id, result (6): contact frame
    "mj_applyFT": (types.void, (P, P, P, P, P, I, P)),  # m, d, force (3), torque (3), point (3), body, qfrc (nv)
    "mj_getState": (types.void, (P, P, P, I)),  # m, d, state, signature
    "mju_copy": (types.void, (P, P, I)),  # res, vec, n (doubles)
}
_CTYPES = {types.void: None, P: ctypes.c_size_t, I: ctypes.c_int}


def _bind():
    if numba.config.DISABLE_JIT:  # plain Python: ctypes calls into the same library
        funcs = {}
        for name, (res, args) in _SIGNATURES.items():
            f = getattr(_lib, name)
            f.restype, f.argtypes = _CTYPES[res], [_CTYPES[a] for a in args]
            funcs[name] = f
        return funcs
    import llvmlite.binding as llvm

    llvm.load_library_permanently(str(LIBRARY))  # the symbols, resolved by name: cacheable
    return {name: types.ExternalFunction(name, res(*args)) for name, (res, args) in _SIGNATURES.items()}


_f = _bind()
mj_step1, mj_step2 = _f["mj_step1"], _f["mj_step2"]
mj_fwdPosition, mj_fwdVelocity = _f["mj_fwdPosition"], _f["mj_fwdVelocity"]
mj_rnePostConstraint, mj_jacSite, mj_jacDot = _f["mj_rnePostConstraint"], _f["mj_jacSite"], _f["mj_jacDot"]
mj_mulM, mj_contactForce, mj_getState, mju_copy = _f["mj_mulM"], _f["mj_contactForce"], _f["mj_getState"], _f["mju_copy"]
mj_applyFT = _f["mj_applyFT"]


# ---------------------------------------------------------------------- d->ncon and d->contact
def _probe():
    """A small model and data with contacts (a box on a plane), stepped once."""
    m = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><geom type="plane" size="1 1 .1"/>'
        '<body pos="0 0 .1"><freejoint/><geom type="box" size=".1 .1 .1"/></body></worldbody></mujoco>')
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d)
    return m, d


def _find_layout() -> np.ndarray:
    """Byte offsets [ncon in mjData, contact pointer in mjData, frame, pos, geom in mjContact,
    mjContact's size], from the bindings' own arrays, checked by :func:`check_layout`."""
    _, d = _probe()
    a = d._address
    timer = d.timer.duration
    ncon = timer.ctypes.data - a + len(d.timer) * timer.strides[0]  # (d->ncon follows d->timer in 4.0)
    if d.ncon == 0:
        raise BindingError("the layout probe found no contact")
    c = d.contact
    base = c.dist.ctypes.data
    window = ctypes.string_at(a + ncon, 4096)
    hits = [k for k in range(-ncon % 8, len(window) - 8, 8) if int.from_bytes(window[k:k + 8], "little") == base]
    if not hits:
        raise BindingError("d->contact not found")
    # more than one pointer in mjData may hold the contact array's address (the arena starts there):
    # the one that is d->contact is the one that follows the contacts of other states too
    error = None
    for k in reversed(hits):
        layout = np.array([ncon, ncon + k, c.frame.ctypes.data - base, c.pos.ctypes.data - base,
                           c.geom.ctypes.data - base, c.pos.strides[0]], dtype=np.int64)
        try:
            check_layout(layout)
            return layout
        except BindingError as exc:
            error = exc
    raise error


def check_layout(layout: np.ndarray) -> None:
    """Raise BindingError unless the offsets give the bindings' ncon, geoms, frames and points, with
    no contact and with several."""
    if layout[5] % 8 or layout[2] % 8 or layout[3] % 8 or layout[4] % 4 or layout[0] % 4 or layout[1] % 8:
        raise BindingError(f"unexpected mjData/mjContact layout {layout.tolist()}")
    m, d = _probe()
    buf = np.zeros(layout[5] // 8 + 2)
    for qz in (0.5, 0.1, 0.095):  # no contact, then contacts
        mujoco.mj_resetData(m, d)
        d.qpos[2] = qz
        mujoco.mj_forward(m, d)
        if d.ncon and contact_base(d._address, layout, buf) != d.contact.dist.ctypes.data:  # (before reading there)
            raise BindingError(f"d->contact at {layout[1]} does not match the bindings")
        n, geoms, frames, points = _read_contacts(d._address, layout, buf)
        c = d.contact
        if n != d.ncon or (n and not (np.array_equal(geoms, c.geom) and np.array_equal(frames, c.frame)
                                      and np.array_equal(points, c.pos))):
            raise BindingError(f"d->ncon / d->contact at {layout.tolist()} do not match the bindings")


def _read_contacts(a, layout, buf):
    n = contact_count(a, layout, buf)
    if not 0 <= n <= 1000:
        return -1, None, None, None
    base = contact_base(a, layout, buf)
    geoms, frames, points = np.zeros((n, 2), dtype=np.int32), np.zeros((n, 9)), np.zeros((n, 3))
    for i in range(n):
        rec = contact_record(base, i, layout, buf)
        g = rec.view(np.int32)
        geoms[i] = g[layout[4] // 4], g[layout[4] // 4 + 1]
        frames[i] = rec[layout[2] // 8:layout[2] // 8 + 9]
        points[i] = rec[layout[3] // 8:layout[3] // 8 + 3]
    return n, geoms, frames, points


@njit(cache=True)
def contact_count(d_addr, layout, buf):
    """d->ncon (``buf``: a float64 scratch array of at least 2 + mjContact's size / 8)."""
    lo = layout[0] - layout[0] % 8  # (mju_copy copies whole doubles: the aligned 8 bytes around ncon)
    mju_copy(buf.ctypes.data, d_addr + lo, 1)
    return buf[:1].view(np.int32)[(layout[0] - lo) // 4]


@njit(cache=True)
def contact_base(d_addr, layout, buf):
    """The address d->contact."""
    mju_copy(buf.ctypes.data, d_addr + layout[1], 1)
    return buf[:1].view(np.int64)[0]


@njit(cache=True, inline="always")  # (returns a view: inlined, no reference counted across a call)
def contact_record(base, i, layout, buf):
    """A view of buf holding contact i's bytes (as float64s)."""
    n = layout[5] // 8
    mju_copy(buf.ctypes.data, base + i * layout[5], n)
    return buf[:n]


LAYOUT = _find_layout()
