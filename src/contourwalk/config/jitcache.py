"""Numba's on-disk cache made safe to edit beside.

Numba (``@njit(cache=True)``) keys a cached function by its own source file's timestamp only.  The loop's entry
points (``flow.advance``, ``kernel.control_entry``, ...) inline functions of other files (outputs.py,
dynamics.py, ...) and freeze module constants (``config.names.Output``, ``hybrid.events``) into their code, so
after an edit of one of those files a cached entry point in another file would go on running the old code, with
no warning (measured: a different touchdown time, 3.504 s against 3.455 s, from a cache written while outputs.py
was temporarily changed).

:func:`invalidate_stale` runs once per process, when the first of the subpackages that hold compiled code
(``model``, ``control``, ``hybrid``) is imported, before any compiled function is loaded: it hashes
every package source that Numba compiles or that such a source imports from the package (transitively; not the
pydantic schemas of the user files), and when
the hash differs from the one stored with the cache it deletes the package's cache files (``*.nbi``, ``*.nbc``),
so that they are compiled again from the sources as they are.  Unchanged sources keep the cache (about 2 ms).
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

from contourwalk.config.atomic import atomic_write

PACKAGE = Path(__file__).resolve().parents[1]  # src/contourwalk
STAMP = "numba-sources.sha256"  # in the package's top __pycache__
_IMPORT = re.compile(r"^[ \t]*(?:from[ \t]+(contourwalk(?:\.\w+)*)[ \t]+import[ \t]+(\([^)]*\)|[\w \t,]+)"
                     r"|import[ \t]+(contourwalk(?:\.\w+)+))", re.MULTILINE)


_SCHEMA = re.compile(r"^[ \t]*(?:from|import)[ \t]+pydantic", re.MULTILINE)  # a schema module: no compiled code's constants


def _module_file(root: Path, dotted: str) -> Path | None:
    parts = dotted.split(".")[1:]
    base = root.joinpath(*parts)
    for f in (base.with_suffix(".py"), base / "__init__.py"):
        if f.is_file():
            return f
    return None


def compiled_sources(root: Path = PACKAGE) -> list[Path]:
    """The package's .py files that contain Numba code, and the package modules they import (transitively), but
    not the pydantic schema modules (the user files' schemas: Python only; else every new scenario key would
    recompile the loop)."""
    return sorted(_compiled_texts(root))


def _compiled_texts(root: Path) -> dict[Path, bytes]:
    """compiled_sources' files and their contents, each package file read once."""
    texts = {f: f.read_bytes() for f in root.rglob("*.py")}
    todo = [f for f, raw in texts.items() if f.name != "jitcache.py" and b"njit" in raw]
    seen: dict[Path, bytes] = {}
    while todo:
        f = todo.pop()
        text = texts[f].decode("utf-8", errors="replace")
        if f in seen or (_SCHEMA.search(text) and "njit" not in text):
            continue
        seen[f] = texts[f]
        for m in _IMPORT.finditer(text):
            names = [m.group(3)] if m.group(3) else [m.group(1)] + [f"{m.group(1)}.{n.strip()}" for n in
                                                                     re.split(r"[\s,()]+", m.group(2)) if n.strip()]
            for dotted in names:
                g = _module_file(root, dotted)
                if g is not None and g not in seen and g in texts:
                    todo.append(g)
    return seen


def sources_hash(root: Path = PACKAGE) -> str:
    h = hashlib.sha256()
    texts = _compiled_texts(root)
    for f in sorted(texts):
        h.update(str(f.relative_to(root)).encode())
        h.update(b"\0")
        h.update(texts[f])
    return h.hexdigest()


_checked = False


def check_once() -> None:
    """:func:`invalidate_stale` for this package, the first time it is called in a process."""
    global _checked
    if not _checked:
        _checked = True
        invalidate_stale()


def invalidate_stale(root: Path = PACKAGE) -> int:
    """Delete the package's Numba cache files when its compiled sources changed since they were written; the
    number of files deleted.  A read-only installation is left as it is."""
    try:
        digest = sources_hash(root)
        stamp = root / "__pycache__" / STAMP
        if stamp.is_file() and stamp.read_text().strip() == digest:
            return 0
        gone = 0
        for pattern in ("*.nbi", "*.nbc"):
            for f in root.rglob(pattern):
                f.unlink(missing_ok=True)
                gone += 1
        atomic_write(stamp, digest + "\n")
        return gone
    except OSError:
        return 0
