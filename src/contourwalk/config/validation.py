"""The user files' sections and their errors: :class:`Section` (pydantic v2, ``extra="forbid"``, strict
types) and :func:`validate`, which turns pydantic's errors into the one-line
:class:`~contourwalk.config.errors.ConfigError` ``file: key: what was expected``."""

from __future__ import annotations

import re
import types
import typing
from typing import Annotated, Any, Literal

import annotated_types as at
from pydantic import AfterValidator, BaseModel, ConfigDict, ValidationError, model_validator
from pydantic_core import PydanticCustomError

from contourwalk.config.errors import ConfigError


def fail(message: str, key: str | None = None):
    """Raise a validation error with our own message; ``key`` (dotted) is appended to the location."""
    raise PydanticCustomError("contourwalk", "{message}", {"message": message, "key": key})


class Section(BaseModel):
    """A mapping of a user file: unknown keys are refused, listing the keys this section has."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=False)

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data):
        if isinstance(data, dict):
            known = list(cls.model_fields)
            for k in data:
                if k not in known:
                    raise PydanticCustomError("unknown_key", "unknown key (expected one of: {expected})",
                                              {"key": str(k), "expected": ", ".join(known)})
        return data


def settings_of(value, section: type[Section]):
    """The settings of a ``bool | section`` key: true gives ``section``'s defaults, false (or null) None, else the
    settings as written."""
    return section() if value is True else (value or None)


def _plain_name(v):
    if v is not None and (not v or any(c in v for c in "/\\") or v.startswith(".")):
        fail(f"expected a plain name usable as a folder name, got {v!r}")
    return v


PlainName = Annotated[str | None, AfterValidator(_plain_name)]  # a folder name (runs/<name>/)
MAX_DURATION = 3600.0  # s: the longest run (a scenario's duration, a push's, a sweep's)


def submodels(ann) -> list[type[BaseModel]]:
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return [ann]
    return [m for a in typing.get_args(ann) for m in submodels(a)]



def type_name(ann) -> str:
    """A type as the key reference and the errors name it: number, list of numbers, 3-5 numbers..."""
    origin, args = typing.get_origin(ann), typing.get_args(ann)
    if origin is Annotated:
        extra = [m for m in args[1:] if hasattr(m, "json_schema_extra") and m.json_schema_extra]
        if extra:
            return extra[0].json_schema_extra["doc_type"]
        inner = type_name(args[0])
        lens = [m for m in args[1:] if hasattr(m, "metadata")]
        n = [x for f in lens for x in f.metadata if isinstance(x, (at.MinLen, at.MaxLen))]
        lo = next((x.min_length for x in n if isinstance(x, at.MinLen)), None)
        hi = next((x.max_length for x in n if isinstance(x, at.MaxLen)), None)
        if lo is not None and lo == hi and inner.startswith("list of"):
            return f"{lo} numbers" if "number" in inner else f"list of {lo}"
        if lo is not None and hi is not None and inner.startswith("list of"):
            return f"{lo}-{hi} numbers"
        return inner
    if origin in (typing.Union, types.UnionType):
        names = [type_name(a) for a in args if a is not type(None)]
        s = " or ".join(names)
        return f"{s} or null" if type(None) in args else s
    if origin is Literal:
        return " \\| ".join(str(a) for a in args)
    if origin in (list, tuple):  # (tuple[float, ...]: the model parameters)
        inner = type_name(args[0]) if args else "any"
        return f"list of [{inner}]" if inner.endswith("s") else f"list of {inner}s"
    if origin is dict:
        return "mapping"
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return "mapping"
    return {float: "number", int: "integer", str: "string", bool: "true/false"}.get(ann, "value")


def field_type(field) -> str:
    """What a field takes, in words (its type's name, with a list's length)."""
    extra = field.json_schema_extra
    if isinstance(extra, dict) and "doc_type" in extra:
        return str(extra["doc_type"])
    sub = submodels(field.annotation)
    if len(sub) > 1 and all("type" in m.model_fields for m in sub):  # a mapping whose `type` says its form
        return "mapping (type: " + " \\| ".join(str(m.model_fields["type"].default) for m in sub) + ")"
    name = type_name(field.annotation)
    lo = next((m.min_length for m in field.metadata if isinstance(m, at.MinLen)), None)
    hi = next((m.max_length for m in field.metadata if isinstance(m, at.MaxLen)), None)
    if name == "list of numbers" and lo is not None and hi is not None:
        return f"{lo} numbers" if lo == hi else f"{lo}-{hi} numbers"
    return name


# ---------------------------------------------------------------------- errors
def _choices(expected: str) -> str:
    return ", ".join(re.findall(r"'([^']*)'", expected)) or expected


# pydantic's error types as our messages ({input} is the value given; the rest is pydantic's ctx)
_MESSAGES = {
    "unknown_key": "unknown key (expected one of: {expected})",
    "missing": "missing (required)",
    "finite_number": "expected a finite number, got {input!r}",
    "greater_than_equal": "expected a number >= {ge:g}, got {input!r}",
    "less_than_equal": "expected a number <= {le:g}, got {input!r}",
    "less_than": "expected a number < {lt:g}, got {input!r}",
    "string_type": "expected a string, got {input!r}",
    "list_type": "expected a list, got {input!r}",
    "too_short": "expected at least {min_length} items, got {actual_length}",
    "too_long": "expected at most {max_length} items, got {actual_length}",
}


def _message(err: dict) -> str:
    t, v, ctx = err["type"], err.get("input"), err.get("ctx") or {}
    if t == "contourwalk":
        return ctx["message"]
    if t in _MESSAGES:
        return _MESSAGES[t].format(input=v, **ctx)
    if t == "union_tag_invalid":
        return f"expected one of {_choices(ctx['expected_tags'])}, got {ctx['tag']!r}"
    if t.startswith(("float", "int")):
        return f"expected an integer, got {v!r}" if t.startswith("int") and isinstance(v, float) else \
            f"expected a number, got {v!r}"
    if t == "greater_than":
        return f"expected a positive number, got {v!r}" if ctx["gt"] == 0 else \
            f"expected a number > {ctx['gt']:g}, got {v!r}"
    if t == "literal_error":
        kind = "" if isinstance(v, str) else "a string, "
        return f"expected {kind}one of {_choices(ctx['expected'])}, got {v!r}"
    if t in ("model_type", "dict_type", "model_attributes_type"):
        return f"expected a mapping, got {type(v).__name__}"
    return err["msg"]


def _key(loc: tuple, data, err_type: str = "") -> tuple[list[str], int | None]:
    """pydantic's location as the user's dotted key, and where in ``loc`` the first union tag was (None: none).
    Dropped: union members' tags (``bool``, ``PaperSd``, ``paper``...) and the index of a single mapping given
    where a list is allowed."""
    out, node, cut = [], data, None
    for i, part in enumerate(loc):
        if isinstance(part, int):
            if isinstance(node, list):
                out.append(str(part))
                node = node[part] if part < len(node) else None
            continue  # a single mapping for a list (push:)
        if isinstance(node, dict) and part in node:
            out.append(str(part))
            node = node[part]
        elif i == len(loc) - 1 and err_type == "missing":
            out.append(str(part))
        elif cut is None:
            cut = i  # a union member's tag
    return out, cut


def field_at(parts: list[str], schema: type[BaseModel]):
    """The field of a dotted key's parts (``["disturbances", "push", "0", "magnitude"]``) in ``schema``; None
    when the key is not in it (list indices are skipped; a union's members are searched in turn)."""
    node: Any = schema
    field = None
    for part in parts:
        if part.isdigit():
            continue
        models = [node] if isinstance(node, type) and issubclass(node, BaseModel) else submodels(node)
        field = next((m.model_fields[part] for m in models if part in m.model_fields), None)
        if field is None:
            return None
        node = field.annotation
    return field


def config_error(exc: ValidationError, data, source: str | None, prefix: str = "",
                 schema: type[BaseModel] | None = None) -> ConfigError:
    """The first of pydantic's errors as our one-line ConfigError.  A value that several types are allowed
    for (a union) gets the error of the member it came closest to, or "expected <the types>"."""
    errors = exc.errors(include_url=False)
    err = errors[0]
    parts, cut = _key(err["loc"], data, err["type"])
    message = None
    if cut is not None:
        group = [e for e in errors if tuple(e["loc"][:cut]) == tuple(err["loc"][:cut])]
        # a member that took the value's type and refused something in it, rather than a wrong type
        inside = [e for e in group if len(e["loc"]) > cut + 1 or not e["type"].endswith(("_type", "_required"))]
        if inside or len(group) == 1:
            err = max(inside or group, key=lambda e: len(e["loc"]))
            parts, _ = _key(err["loc"], data, err["type"])
        else:  # every member refused the value itself
            field = field_at(parts, schema) if schema is not None else None
            kinds = field_type(field) if field is not None else "another value"
            message = f"expected {kinds}, got {err.get('input')!r}"
    extra = (err.get("ctx") or {}).get("key") or ("type" if err["type"] == "union_tag_invalid" else None)
    if extra:
        parts.append(str(extra))
    key = ".".join(p for p in [prefix.rstrip(".")] + parts if p) or None
    return ConfigError(source, key, message or _message(err))


def validate(schema: type[BaseModel], data, source: str | None, prefix: str = ""):
    """``schema`` from a mapping read from a user file; ConfigError naming the file and key."""
    if not isinstance(data, dict):
        raise ConfigError(source, prefix.rstrip(".") or None, f"expected a mapping, got {type(data).__name__}")
    try:
        return schema.model_validate(data)
    except ValidationError as exc:
        raise config_error(exc, data, source, prefix, schema) from None
