"""Sweep files: many runs of a base scenario (``contourwalk sweep``, docs/robustness.md)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from contourwalk.config.validation import MAX_DURATION, PlainName, Section, fail


class SuccessSection(Section):
    """A run succeeds when it completes and, over its last ``window`` s, stays within both bounds."""

    contour_error: float = Field(0.02, gt=0, description="max |y_h| (m)")
    position_error: float = Field(0.05, gt=0, description="max |x_h - s_d| (m)")
    window: float = Field(1.0, gt=0, description="s")
    feet_gap: float | None = Field(None, description="the smallest distance the two feet may come to over the "
                                   "run (m; negative: interpenetrating, which the model lets them); none: "
                                   "not checked (docs/ground.md)")


class PlotSection(Section):
    """The axes of success.png (default: the first two parameters)."""

    x: str | None = None
    y: str | None = None


class ParameterSpec(Section):
    """How one parameter varies: one of values, linspace (grid) or values, uniform, integers (random)."""

    values: list[Any] | None = Field(None, min_length=1, description="grid or random (a random choice)")
    linspace: Annotated[list[float], Field(min_length=3, max_length=3)] | None = Field(
        None, description="grid: [lo, hi, n]")
    uniform: Annotated[list[float], Field(min_length=2, max_length=2)] | None = Field(
        None, description="random: [lo, hi]")
    integers: Annotated[list[float], Field(min_length=2, max_length=2)] | None = Field(
        None, description="random: lo <= k < hi")


class SweepFile(Section):
    """A sweep: many runs of a base scenario over a grid or a seeded random sample of its keys."""

    name: PlainName = Field(None, description="runs/sweeps/<name>/ (default: the file's name)")
    base: str = Field(..., description="the base scenario: a shipped scenario's name or a file "
                                       "(relative to the sweep file)")
    duration: float | None = Field(None, gt=0, le=MAX_DURATION, description="overrides the scenario's (s)")
    set: dict[str, Any] = Field(default_factory=dict, description="fixed changes to the base, by dotted key path")
    sample: Literal["grid", "random"] = Field("grid", description="grid: every combination; random: `samples` draws")
    samples: int | None = Field(None, ge=1, le=1_000_000, description="random only")
    seed: int = Field(0, ge=0, description="random only")
    parameters: dict[str, ParameterSpec] = Field(..., description="dotted key path into the scenario -> how it "
                                                                  "varies")
    success: SuccessSection = Field(default_factory=SuccessSection)
    plot: PlotSection = Field(default_factory=PlotSection)

    @model_validator(mode="after")
    def _consistent(self):
        if self.sample == "random" and self.samples is None:
            fail("missing (required for sample: random)", "samples")
        if self.sample == "grid" and self.samples is not None:
            fail("only for sample: random (a grid runs every combination)", "samples")
        if not self.parameters:
            fail("expected at least one parameter (a dotted key path into the scenario)", "parameters")
        for path, spec in self.parameters.items():
            if not path or any(not part for part in path.split(".")):
                fail("expected a dotted key path such as disturbances.push.magnitude", f"parameters.{path}")
            given = [k for k in ("values", "linspace", "uniform", "integers") if getattr(spec, k) is not None]
            allowed = ("values", "linspace") if self.sample == "grid" else ("values", "uniform", "integers")
            if len(given) != 1 or given[0] not in allowed:
                fail("expected values: [...] or linspace: [lo, hi, n] for a grid" if self.sample == "grid" else
                     "expected one of uniform: [lo, hi], integers: [lo, hi], values: [...] for a random sample",
                     f"parameters.{path}")
            if spec.linspace is not None:
                n = spec.linspace[2]
                if n < 1 or int(n) != n:
                    fail(f"expected [lo, hi, n] with n a positive integer, got n = {n:g}",
                         f"parameters.{path}.linspace")
            for kind in ("uniform", "integers"):
                r = getattr(spec, kind)
                if r is not None:
                    lo, hi = r
                    if hi < lo or (kind == "integers" and (hi <= lo or int(lo) != lo or int(hi) != hi)):
                        fail(f"expected lo < hi{' (integers)' if kind == 'integers' else ''}, got [{lo:g}, {hi:g}]",
                             f"parameters.{path}.{kind}")
        for a in (self.plot.x, self.plot.y):
            if a is not None and a not in self.parameters:
                fail(f"expected one of the parameters ({', '.join(self.parameters)}), got {a!r}", "plot")
        return self
