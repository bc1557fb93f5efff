"""contourwalk: straight-line contouring control of a 3-D biped in MuJoCo."""

__version__ = "0.1.0"
