"""A scenario's disturbances: pushes on the trunk and sensor noise (``disturbances:``, docs/robustness.md)."""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field, field_validator, model_validator

from contourwalk.config.validation import MAX_DURATION, Section, fail

MAX_PUSH = 1e4  # N: a push beyond this is a typo, not an experiment


# ---------------------------------------------------------------------- disturbances
class PushSection(Section):
    """A push on the trunk: ``force`` or ``magnitude`` with ``direction_deg``."""

    force: Annotated[list[float], Field(min_length=3, max_length=3)] | None = Field(
        None, description="[Fx, Fy, Fz] (N, world axes); or give magnitude")
    magnitude: float | None = Field(None, ge=0, le=MAX_PUSH, description="N; with direction_deg, elevation_deg")
    direction_deg: float = Field(0.0, ge=-360.0, le=360.0, description="deg: in the ground plane from +X_w towards "
                                                                       "+Y_w (0 forward, 90 to the left)")
    elevation_deg: float = Field(0.0, ge=-90.0, le=90.0, description="deg: upwards")
    start: float = Field(..., ge=0, description="s")
    duration: float = Field(..., ge=0, le=MAX_DURATION, description="s")

    @model_validator(mode="after")
    def _form(self):
        if self.force is not None and self.magnitude is not None:
            fail("expected either force or magnitude (+ direction_deg), not both", "force")
        if self.force is None and self.magnitude is None:
            fail("expected force: [Fx, Fy, Fz] or magnitude: N with direction_deg")
        if self.force is not None and max(abs(f) for f in self.force) > MAX_PUSH:
            fail(f"expected components of at most {MAX_PUSH:g} N, got {self.force}", "force")
        return self

    def vector(self) -> list[float]:
        """The force (N, world axes)."""
        if self.force is not None:
            return list(self.force)
        az, el = np.radians(self.direction_deg), np.radians(self.elevation_deg)
        m = self.magnitude
        return [float(m * np.cos(el) * np.cos(az)), float(m * np.cos(el) * np.sin(az)), float(m * np.sin(el))]


def _as_list(v):
    return [v] if isinstance(v, dict) else v


class NoiseSection(Section):
    """Sensor noise on what the controller sees."""

    q: float = Field(0.0, ge=0, le=1.0, description="std on q (rad, m)")
    qd: float = Field(0.0, ge=0, le=100.0, description="std on q̇ (rad/s, m/s)")
    seed: int | None = Field(None, ge=0, description="null: the scenario's seed")


class DisturbancesSection(Section):
    """Pushes and noise."""

    push: Annotated[list[PushSection], Field(json_schema_extra={"doc_type": "mapping or list of mappings"})] = Field(
        default_factory=list, description="one push or a list of pushes")
    noise: NoiseSection = Field(default_factory=NoiseSection)

    @field_validator("push", mode="before")
    @classmethod
    def _one_or_many(cls, v):
        return _as_list(v)

    def applied_pushes(self) -> list[dict]:
        """Each push as the loop applies it: ``{"force": [Fx, Fy, Fz] (N, world axes), "start": s, "duration": s}``."""
        return [{"force": p.vector(), "start": p.start, "duration": p.duration} for p in self.push]
