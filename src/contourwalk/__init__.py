"""contourwalk: straight-line contouring control of a 3-D biped in MuJoCo.

The public API (README, "Python API"): :func:`load` a scenario (file, shipped name, mapping, keyword
overrides), :func:`run` it (a :class:`RunResult`: ``summary``, ``log``, ``figures()``), or get its
:func:`simulation` with your own :class:`Controller`, or step the plant yourself with a :class:`Stepper`.
Imported on first use, so that ``import contourwalk`` does not import MuJoCo (its OpenGL back-end is
chosen then).
"""

from importlib import import_module

__version__ = "0.1.0"

_EXPORTS = {
    "load": "app.api", "run": "app.api", "simulation": "app.api", "Stepper": "app.api",
    "Scenario": "app.scenario", "RunResult": "app.runner", "ConfigError": "config.errors",
    "SimulationFault": "config.errors", "Controller": "controllers.base", "Diagnostics": "controllers.base",
    "ContouringController": "controllers.contouring", "OUTPUT_NAMES": "config.names",
    "ERROR_KEYS": "config.names", "HINGES": "model.biped",
}
__all__ = ["ERROR_KEYS", "HINGES", "OUTPUT_NAMES", "ConfigError", "ContouringController", "Controller",
           "Diagnostics", "RunResult", "Scenario", "SimulationFault", "Stepper", "__version__", "load", "run",
           "simulation"]
assert set(__all__) == {"__version__", *_EXPORTS}


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'contourwalk' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
