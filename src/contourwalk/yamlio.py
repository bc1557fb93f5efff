"""Reading and writing the user's YAML files: one-line errors, atomic writes."""

from __future__ import annotations

import math
import os
import tempfile

_UMASK = os.umask(0)
os.umask(_UMASK)


def _publish(tmp: str, path: Path) -> None:
    """Give the temporary file the permissions a plain open() would have, then move it in place."""
    os.chmod(tmp, 0o666 & ~_UMASK)
    os.replace(tmp, path)
from pathlib import Path
from typing import Any

import yaml

from .errors import ConfigError


def load_yaml(path: str | os.PathLike) -> dict:
    """A YAML mapping from ``path``; ConfigError naming the file when missing or malformed."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(str(p), None, "file not found")
    try:
        with open(p, encoding="utf-8") as f:
            data = yaml.safe_load(f)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else None
        problem = getattr(exc, "problem", None) or "malformed YAML"
        raise ConfigError(str(p), where, f"malformed YAML: {problem}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(str(p), None, f"cannot read: {exc}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(str(p), None, f"expected a mapping at the top level, got {type(data).__name__}")
    return data


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically: see :func:`atomic_write_bytes`."""
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_yaml(path: str | os.PathLike, data: Any, header: str = "") -> None:
    text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    atomic_write_text(path, header + text)


class Keys:
    """Typed access to a mapping read from a user file, for one-line errors.

    ``Keys(data, source, prefix).number("kp", default=841, positive=True)`` ... and
    ``done()`` raises on any key that was not read (an unknown key).
    """

    def __init__(self, data: Any, source: str | None, prefix: str = ""):
        if not isinstance(data, dict):
            raise ConfigError(source, prefix.rstrip(".") or None,
                              f"expected a mapping, got {type(data).__name__}")
        self.data, self.source, self.prefix = data, source, prefix
        self.used: set[str] = set()

    def _lookup(self, k: str, default: Any) -> tuple[bool, Any]:
        """(True, the value) when ``k`` is given; (False, ``default``) when not; ``...`` = required."""
        if k in self.data:
            return True, self.raw(k)
        if default is ...:
            self.fail(k, "missing (required)")
        self.used.add(k)
        return False, default

    def key(self, k: str) -> str:
        return f"{self.prefix}{k}"

    def has(self, k: str) -> bool:
        return k in self.data

    def raw(self, k: str, default: Any = None) -> Any:
        self.used.add(k)
        return self.data.get(k, default)

    def fail(self, k: str | None, msg: str):
        raise ConfigError(self.source, self.key(k) if k else (self.prefix.rstrip(".") or None), msg)

    def number(self, k: str, default: Any = ..., *, positive: bool = False, nonneg: bool = False,
               lo: float | None = None, hi: float | None = None, integer: bool = False,
               allow_none: bool = False) -> Any:
        present, v = self._lookup(k, default)
        if not present:
            return v
        if v is None and allow_none:
            return None
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.fail(k, f"expected a number, got {v!r}")
        if integer and int(v) != v:
            self.fail(k, f"expected an integer, got {v!r}")
        if not math.isfinite(v):
            self.fail(k, f"expected a finite number, got {v!r}")
        if positive and v <= 0:
            self.fail(k, f"expected a positive number, got {v!r}")
        if nonneg and v < 0:
            self.fail(k, f"expected a number >= 0, got {v!r}")
        if lo is not None and v < lo:
            self.fail(k, f"expected a number >= {lo}, got {v!r}")
        if hi is not None and v > hi:
            self.fail(k, f"expected a number <= {hi}, got {v!r}")
        return int(v) if integer else float(v)

    def string(self, k: str, default: Any = ..., choices: tuple[str, ...] | None = None) -> Any:
        present, v = self._lookup(k, default)
        if not present:
            return v
        if not isinstance(v, str):
            self.fail(k, f"expected a string, got {v!r}")
        if choices is not None and v not in choices:
            self.fail(k, f"expected one of {', '.join(choices)}, got {v!r}")
        return v

    def boolean(self, k: str, default: Any = ...) -> Any:
        present, v = self._lookup(k, default)
        if not present:
            return v
        if not isinstance(v, bool):
            self.fail(k, f"expected true or false, got {v!r}")
        return v

    def numbers(self, k: str, n: int | None = None, default: Any = ...) -> Any:
        present, v = self._lookup(k, default)
        if not present:
            return v
        if (not isinstance(v, list) or not all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                and math.isfinite(x) for x in v)):
            self.fail(k, f"expected a list of numbers, got {v!r}")
        if n is not None and len(v) != n:
            self.fail(k, f"expected {n} numbers, got {len(v)}")
        return [float(x) for x in v]

    def sub(self, k: str, default: Any = ...) -> Keys:
        if k not in self.data:
            if default is ...:
                self.fail(k, "missing (required)")
            self.used.add(k)
            return Keys({} if default is None else default, self.source, self.key(k) + ".")
        return Keys(self.raw(k), self.source, self.key(k) + ".")

    def done(self) -> None:
        unknown = [k for k in self.data if k not in self.used]
        if unknown:
            self.fail(str(unknown[0]), f"unknown key (expected one of: {', '.join(sorted(self.used)) or 'none'})")


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> None:
    """Write bytes to ``path`` atomically (temporary file in the same folder, then os.replace)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        _publish(tmp, p)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
