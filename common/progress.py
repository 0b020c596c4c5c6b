"""One progress convention for every long job: ``progress(stage, done, total)``.

``stage`` names what is being done (``"swim"``, ``"render"``, ``"track"``; a pipeline reports
each of its steps under its own name), ``done`` and ``total`` count in the stage's own unit
(frames, simulated seconds), ``total`` is None when it is not known in advance. The CLI draws it
as a bar, the web app sends it as events, the experiments count runs with it. A job that is
given no callback reports nothing.
"""

from __future__ import annotations

from collections.abc import Callable

Progress = Callable[[str, float, float | None], None]


def report(progress: Progress | None, stage: str, done: float, total: float | None) -> None:
    """Call ``progress(stage, done, total)`` if there is a callback."""
    if progress is not None:
        progress(stage, done, total)


def stage(progress: Progress | None, name: str) -> Callable[[float, float | None], None]:
    """``progress`` bound to one stage: ``step(done, total)``; for code that counts one thing."""
    return lambda done, total: report(progress, name, done, total)
