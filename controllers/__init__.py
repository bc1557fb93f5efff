"""Controllers that the simulation loop runs as the biped's brain (see base.Controller)."""

from __future__ import annotations


def make(kind: str, biped, gait, s_d, **kw):
    """A controller by its scenario name: 'contouring' (the paper's) or 'baseline'."""
    if kind == "contouring":
        from .contouring import ContouringController

        return ContouringController(biped, gait, s_d, **kw)
    if kind == "baseline":
        from .baseline import VelocityTrackingController

        return VelocityTrackingController(biped, gait, s_d, **kw)
    raise ValueError(f"unknown controller {kind!r}")
