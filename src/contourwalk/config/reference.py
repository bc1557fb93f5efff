"""The key reference ``docs/scenario.md``: every key of every user file, from the schemas
(``python -m contourwalk.config.schema > docs/scenario.md``)."""

from __future__ import annotations

import re
import typing

from pydantic import BaseModel

from contourwalk.config.gait_schema import GaitFamilyFile, GaitFile, OptimizerFile
from contourwalk.config.motion_schema import CONTOUR_FORMS, SD_FORMS
from contourwalk.config.scenario_schema import ScenarioFile
from contourwalk.config.sweep_schema import SweepFile
from contourwalk.config.validation import field_type, submodels


def _limits(field) -> str:
    parts = []
    for m in field.metadata:
        for attr, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
            v = getattr(m, attr, None)
            if v is not None:
                parts.append(f"{sym} {v:g}")
    return ", ".join(parts)


def _default(field) -> str:
    if field.is_required():
        return "**required**"
    v = field.get_default(call_default_factory=True)
    if isinstance(v, BaseModel):
        return ""
    if v is None:
        return "null"
    if v == [] or v == {}:
        return "none"
    if isinstance(v, float):
        return f"{v:g}"
    return f"{list(v) if isinstance(v, tuple) else v}"


def _sections(schema: type[BaseModel], prefix: str = "") -> list[tuple[str, type[BaseModel]]]:
    """(dotted prefix, section) for ``schema`` and every section below it."""
    out = [(prefix, schema)]
    for name, f in schema.model_fields.items():
        for sub in submodels(f.annotation):
            label = f"{prefix}{name}" + (".<path>" if typing.get_origin(f.annotation) is dict else "") + (f" (type: {sub.model_fields['type'].default})" if sub in SD_FORMS.values() or sub in CONTOUR_FORMS.values()
                                         else "")
            out += _sections(sub, f"{label}.")
    return out


def reference_table(schema: type[BaseModel], title: str) -> str:
    lines = [f"## {title}", "", (schema.__doc__ or "").strip().splitlines()[0], ""]
    for prefix, sec in _sections(schema):
        key_prefix = re.sub(r" \(type: \w+\)", "", prefix)
        head = prefix.rstrip(".") or "(top level)"
        doc = (sec.__doc__ or "").strip().splitlines()[0] if sec is not schema and sec.__doc__ else ""
        lines += [f"### `{head}`" + (f": {doc}" if doc else ""), "",
                  "| key | type | default | limits | what |", "|---|---|---|---|---|"]
        for name, f in sec.model_fields.items():
            desc = (f.description or "").replace("|", "\\|")
            sub = submodels(f.annotation)
            if sub and not desc:
                desc = "see below"
            lines.append(f"| `{key_prefix}{name}` | {field_type(f)} | {_default(f)} | {_limits(f)} "
                         f"| {desc} |")
        lines.append("")
    return "\n".join(lines)


FILES = (("Scenario files (`contourwalk run --config`)", ScenarioFile),
         ("Sweep files (`contourwalk sweep --config`)", SweepFile),
         ("Gait optimizer settings (`contourwalk gait optimize --config`)", OptimizerFile),
         ("Gait files (`gait:` of a scenario, `contourwalk gait check`)", GaitFile),
         ("Gait family files (`gait:` of a scenario)", GaitFamilyFile))


def reference() -> str:
    """docs/scenario.md: every key of every user file."""
    head = ("# Keys of the user files\n\n"
            "Generated from `src/contourwalk/config/schema.py` by `python -m contourwalk.config.schema > docs/scenario.md`; "
            "do not edit (a test checks that it is up to date).  Every key is optional unless marked "
            "**required**; an unknown key, a wrong type or a value outside its limits is an error "
            "(`contourwalk: <file>: <key>: <what was expected>`, exit status 2).  Units in the last column.\n")
    return head + "\n" + "\n".join(reference_table(s, t) for t, s in FILES)
