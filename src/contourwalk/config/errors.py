"""Exceptions of contourwalk.

Every error a user can cause with a file or a value is a :class:`ConfigError`; the command-line
tool prints it as one line (``file: key: what was expected``) and exits with status 2.
"""

from __future__ import annotations


class ContourwalkError(Exception):
    """Base class of the project's exceptions."""


class ConfigError(ContourwalkError):
    """A user file or value is wrong.  ``str()`` is the one-line message the CLI prints."""

    def __init__(self, source: str | None, key: str | None, message: str):
        self.source = source
        self.key = key
        self.message = message
        parts = [p for p in (source, key) if p]
        super().__init__(": ".join(parts + [message]))


class SimulationFault(ContourwalkError):
    """A fault during a run (fall, divergence, singular decoupling matrix...).

    ``reason`` is the machine-readable ``stop_reason`` written to summary.json.
    """

    def __init__(self, reason: str, message: str):
        self.reason = reason
        super().__init__(f"{reason}: {message}")


class ContourwalkWarning(UserWarning):
    """Something the user should know that does not stop a run (``warnings.warn``); the command line prints
    it as one line ``contourwalk: warning: <file>: <key>: <what>``."""
