"""Errors that strokelab's simulation reports to its users (the CLI prints them, no traceback)."""

from __future__ import annotations

from common.errors import ConfigError, StrokelabError

__all__ = ["ConfigError", "SimulationDiverged", "StrokelabError"]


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
