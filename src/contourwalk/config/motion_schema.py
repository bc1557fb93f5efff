"""The desired motion of a scenario: s_d(t), the desired position along the contour (Sec. III.1, VI.B), and the
desired contour Γ_d itself (issue 18, docs/contours.md).  Each is a section with forms, told apart by its
``type`` key (:func:`type_tag`)."""

from __future__ import annotations

import itertools
from typing import Annotated, Literal

import numpy as np
from pydantic import Discriminator, Field, Tag, field_validator, model_validator

from contourwalk.config.validation import Section, fail


# ---------------------------------------------------------------------- s_d(t)
class PaperSd(Section):
    """s_d(t) = A e^(-b (t + c)) + v t + d (Sec. VI.B)."""

    type: Literal["paper"] = "paper"
    A: float = Field(2.3, description="m")
    b: float = Field(0.3, ge=0, description="1/s")
    c: float = Field(0.5, description="s")
    v: float = Field(0.6, description="final speed (m/s)")
    d: float = Field(-2.2, description="m")


class ConstantSd(Section):
    """s_d(t) = s0 + v t."""

    type: Literal["constant"] = "constant"
    v: float = Field(0.4, description="m/s")
    s0: float = Field(0.0, description="m")


class PeriodicSd(Section):
    """ṡ_d(t) = v + amplitude sin(2π t / period), s_d(0) = s0."""

    type: Literal["periodic"] = "periodic"
    v: float = Field(0.4, description="mean speed (m/s)")
    amplitude: float = Field(0.1, description="m/s")
    period: float = Field(4.0, gt=0, description="s")
    s0: float = Field(0.0, description="m")


class PiecewiseSd(Section):
    """ṡ_d = v_i from t_i on, each change a linear ramp of ``blend`` s; s_d(0) = s0."""

    type: Literal["piecewise"] = "piecewise"
    speeds: list[Annotated[list[float], Field(min_length=2, max_length=2)]] = Field(
        ..., min_length=1, description="[[t_0, v_0], [t_1, v_1], ...] (s, m/s); t_0 = 0, increasing")
    blend: float = Field(0.5, ge=0, description="ramp length (s); at most the shortest segment")
    s0: float = Field(0.0, description="m")

    @field_validator("speeds", mode="before")
    @classmethod
    def _table(cls, v):
        ok = isinstance(v, list) and v and all(isinstance(p, list) and len(p) == 2 and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and np.isfinite(x) for x in p) for p in v)
        if not ok:
            fail(f"expected a list of [t, v] pairs (s, m/s), got {v!r}")
        ts = [p[0] for p in v]
        if ts[0] != 0:
            fail(f"expected the first pair to start at t = 0, got {ts[0]!r}")
        if any(b <= a for a, b in itertools.pairwise(ts)):
            fail(f"expected increasing times, got {ts}")
        return [[float(x) for x in p] for p in v]

    @model_validator(mode="after")
    def _blend(self):
        gaps = [b[0] - a[0] for a, b in itertools.pairwise(self.speeds)]
        if gaps and self.blend > min(gaps):
            fail(f"expected at most the shortest segment ({min(gaps):g} s), got {self.blend:g}", "blend")
        return self


SD_FORMS = {"paper": PaperSd, "constant": ConstantSd, "periodic": PeriodicSd, "piecewise": PiecewiseSd}


def type_tag(default: str):
    """The discriminator of a section with forms: its ``type`` key (``default`` where it is left out)."""
    def tag(v):
        if isinstance(v, dict):
            t = v.get("type", default)
            return t if isinstance(t, str) else repr(t)
        return getattr(v, "type", None)
    return tag


_sd_tag = type_tag("paper")


SdSection = Annotated[Annotated[PaperSd, Tag("paper")] | Annotated[ConstantSd, Tag("constant")]
                      | Annotated[PeriodicSd, Tag("periodic")] | Annotated[PiecewiseSd, Tag("piecewise")],
                      Discriminator(_sd_tag)]


# ---------------------------------------------------------------------- the contour (issue 18)
MIN_RADIUS = 0.5  # m: the tightest curvature accepted (docs/contours.md, "How tight a turn")
Radius = Annotated[float, Field(description="m; at least MIN_RADIUS")]


def _radius(v, key: str = "radius"):
    if not v >= MIN_RADIUS:
        fail(f"expected a radius of at least {MIN_RADIUS} m (the robot cannot follow a tighter turn with its "
             f"0.25 m step, docs/contours.md), got {v!r}", key)
    return v


class LineContour(Section):
    """The X_w axis: the paper's contour (eq. 5), r_c = y_h, r_m = x_h."""

    type: Literal["line"] = "line"


class CircleContour(Section):
    """A circle from the origin tangent to +X_w, centre (0, +R) turning left, (0, -R) right."""

    type: Literal["circle"] = "circle"
    radius: float = Field(..., gt=0, description=f"R (m), at least {MIN_RADIUS}")
    turn: Literal["left", "right"] = "left"

    @model_validator(mode="after")
    def _tight(self):
        _radius(self.radius)
        return self


class ArcContour(Section):
    """An arc from the origin tangent to +X_w, then the straight line on along its end tangent."""

    type: Literal["arc"] = "arc"
    radius: float = Field(..., gt=0, description=f"m, at least {MIN_RADIUS}")
    angle: float = Field(..., gt=0, le=2 * np.pi, description="the arc's angle (rad)")
    turn: Literal["left", "right"] = "left"

    @model_validator(mode="after")
    def _tight(self):
        _radius(self.radius)
        return self


class WaypointsContour(Section):
    """Straight segments through ``points`` joined by arcs of radius ``fillet``; the last segment goes on.
    The path starts where the robot does: points[0] = [0, 0], points[1] on the +X_w axis."""

    type: Literal["waypoints"] = "waypoints"
    points: list[Annotated[list[float], Field(min_length=2, max_length=2)]] = Field(
        ..., min_length=2, description="[[x, y], ...] (m)")
    fillet: float = Field(..., gt=0, description=f"the joining arcs' radius (m), at least {MIN_RADIUS}")

    @model_validator(mode="after")
    def _shape(self):
        p = self.points
        if p[0] != [0.0, 0.0] or not (p[1][0] > 0 and p[1][1] == 0):
            fail("expected the path to start where the robot does: points[0] = [0, 0] and points[1] = [x > 0, 0]",
                 "points")
        _radius(self.fillet, "fillet")
        return self


CONTOUR_FORMS = {"line": LineContour, "circle": CircleContour, "arc": ArcContour, "waypoints": WaypointsContour}


_contour_tag = type_tag("line")


ContourSection = Annotated[Annotated[LineContour, Tag("line")] | Annotated[CircleContour, Tag("circle")]
                           | Annotated[ArcContour, Tag("arc")] | Annotated[WaypointsContour, Tag("waypoints")],
                           Discriminator(_contour_tag)]
