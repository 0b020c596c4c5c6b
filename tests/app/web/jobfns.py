"""Module-level functions for the executor's tests (a spawned worker imports them by name)."""

from __future__ import annotations

import time
from pathlib import Path

from common.errors import StrokelabError


def count(n: int, progress=None) -> int:
    for i in range(n):
        progress("count", i + 1, n)
    return n * 2


def slow(marker: str, progress=None) -> None:
    """Writes ``marker`` while it runs; removes it on the way out (as the pipelines clean up
    on SIGTERM)."""
    path = Path(marker)
    path.write_text("running")
    try:
        for i in range(600):
            progress("sleep", i, 600)
            time.sleep(0.1)
    finally:
        path.unlink(missing_ok=True)


def bad_input(progress=None) -> None:
    raise StrokelabError("the clip has no swimmer in it")


def bug(progress=None) -> None:
    raise ZeroDivisionError("division by zero")
