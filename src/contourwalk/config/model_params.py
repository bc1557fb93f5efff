"""The ``model`` section of a scenario or optimizer file: the plant's parameters (ModelParams)."""

from __future__ import annotations

import dataclasses
import inspect
import re
import typing
from typing import Annotated, Any

from pydantic import Field, create_model

from contourwalk.config.validation import Section
from contourwalk.model.biped import ModelParams

MIN_TIMESTEP = 5e-5  # s: below this a run of seconds takes hours


def _param_comments() -> dict[str, str]:
    """The comment after each field of ModelParams (its description here)."""
    try:
        src = inspect.getsource(ModelParams)
    except (OSError, TypeError):
        return {}
    return {m.group(1): m.group(2).strip() for m in re.finditer(r"^\s+(\w+): [^=\n]+=[^#\n]*#\s*(.*)$", src, re.MULTILINE)}


# constraints of ModelParams fields beyond "a finite number"; ModelParams.validate checks the rest
_MODEL_LIMITS = {
    "foot_inset": {"ge": 0.0},
    "foot_forward": {"ge": 0.0, "le": 0.05},
    "timestep": {"ge": MIN_TIMESTEP},
}
_MODEL_UNITS = {"foot_length": "m", "foot_width": "m", "foot_thickness": "m", "foot_inset": "m",
                "foot_forward": "m", "foot_mass": "kg", "timestep": "s", "gravity": "m/s²"}


def _model_section() -> type[Section]:
    hints = typing.get_type_hints(ModelParams)
    defaults = ModelParams()
    comments = _param_comments()
    fields: dict[str, Any] = {}
    for f in dataclasses.fields(ModelParams):
        hint = hints[f.name]
        default = getattr(defaults, f.name)
        desc = comments.get(f.name, "")
        unit = _MODEL_UNITS.get(f.name)
        if unit:
            desc = f"{desc} ({unit})" if desc else unit
        if typing.get_origin(hint) is tuple:
            args = typing.get_args(hint)
            n = None if Ellipsis in args else len(args)
            lo, hi = (n, n) if n else (3, 5)
            ann = Annotated[list[float], Field(min_length=lo, max_length=hi)]
            fields[f.name] = (ann, Field(list(default), description=desc))
        elif hint in (float, int):
            lim = _MODEL_LIMITS.get(f.name, {"gt": 0.0})
            fields[f.name] = (float, Field(float(default), description=desc, **lim))
        else:
            fields[f.name] = (hint, Field(default, description=desc))
    return create_model("ModelSection", __base__=Section, __doc__="ModelParams: the plant (contourwalk.model.biped).",
                        **fields)


ModelSection = _model_section()
