"""Reading and writing the user's YAML files: one-line errors; duplicate keys and empty files refused."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import yaml

from contourwalk.config.atomic import atomic_write
from contourwalk.config.errors import ConfigError


class _Loader(yaml.SafeLoader):
    """SafeLoader that refuses duplicate keys and reads 1e-3 as a number (YAML 1.1 wants 1.0e-3)."""

    def construct_mapping(self, node, deep=False):
        seen: dict = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise _Duplicate(key, key_node.start_mark.line + 1, seen[key])
            seen[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep)


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"), list("-+0123456789"))


class _Duplicate(Exception):
    def __init__(self, key, line, first):
        self.key, self.line, self.first = key, line, first


def parse_yaml(text: str, source: str | None = None) -> dict:
    """A YAML mapping from ``text``; ConfigError naming ``source`` when malformed, empty or not a mapping."""
    try:
        data = yaml.load(text, Loader=_Loader)
    except _Duplicate as d:
        raise ConfigError(source, str(d.key), f"duplicate key (line {d.line}; first on line {d.first})") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else None
        problem = getattr(exc, "problem", None) or "malformed YAML"
        raise ConfigError(source, where, f"malformed YAML: {problem}") from None
    if data is None:
        raise ConfigError(source, None, "the file is empty (expected a mapping of keys; docs/scenario.md)")
    if not isinstance(data, dict):
        raise ConfigError(source, None, f"expected a mapping at the top level, got {type(data).__name__}")
    return data


def load_yaml(path: str | os.PathLike) -> dict:
    """A YAML mapping from ``path``; ConfigError naming the file when missing, malformed or empty."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(str(p), None, "file not found")
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(str(p), None, f"cannot read: {exc}") from None
    return parse_yaml(text, str(p))


def atomic_write_yaml(path: str | os.PathLike, data: Any, header: str = "") -> None:
    text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    atomic_write(path, header + text)
