"""Errors that strokelab's simulation reports to its users (the CLI prints them, no traceback)."""

from __future__ import annotations


class StrokelabError(Exception):
    """Base of every error meant for the user: the message says what is wrong and how to fix it."""


class ConfigError(StrokelabError, ValueError):
    """A config file or option is invalid; the message names the file, line and field."""


class SimulationDiverged(StrokelabError, RuntimeError):
    """The simulated state went non-finite (or MuJoCo found it unstable) at ``step`` in ``body``."""

    def __init__(self, step: int, time_s: float, body: str, detail: str):
        self.step = step
        self.time_s = time_s
        self.body = body
        super().__init__(
            f"simulation diverged at step {step} (t = {time_s:.3f} s) in body {body!r}: {detail}. "
            "Try a smaller timestep_s in the water config or lower PD gains."
        )
