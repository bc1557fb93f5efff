"""The user's entry points: the command line, the Python API, the runner, scenarios, sweeps, compare, the viewer."""
