"""What every command prints: one JSON object (``--json``) or a human summary, and a progress
bar on a terminal.

JSON output never holds a non-finite number (``NaN`` is not JSON): undefined figures are
``null``, and the human summary says why.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable, Iterable, Mapping
from typing import Any, TypeVar

import typer

from common.jsonsafe import json_safe
from common.progress import Progress

T = TypeVar("T")


def emit(summary: Mapping[str, Any], keys: Iterable[str] | None, as_json: bool,
         human: Callable[[Mapping[str, Any]], str]) -> None:
    """Print ``summary``: with ``as_json`` exactly ``keys`` (all, for None) as one JSON object,
    else ``human(summary)``."""
    if as_json:
        keys = summary.keys() if keys is None else keys
        typer.echo(json.dumps({k: json_safe(summary[k]) for k in keys}, allow_nan=False))
    else:
        typer.echo(human(summary))


def fmt(value: float | None, spec: str, undefined: str = "n/a") -> str:
    """``format(value, spec)``, or ``undefined`` for None and non-finite values."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return undefined
    return format(value, spec)


def with_progress(label: str, job: Callable[[Progress | None], T], quiet: bool = False) -> T:
    """``job(progress)`` with its ``progress(stage, done, total)`` drawn as a bar on a terminal
    (the stage named beside ``label``); ``job(None)`` without a terminal or when ``quiet``
    (e.g. for ``--json``)."""
    if quiet or not sys.stderr.isatty():
        return job(None)
    from rich.progress import BarColumn, TextColumn, TimeRemainingColumn
    from rich.progress import Progress as Bar

    with Bar(TextColumn("{task.description}"), BarColumn(), TimeRemainingColumn(),
             transient=True) as bar:
        task = bar.add_task(label, total=None)

        def progress(stage: str, done: float, total: float | None) -> None:
            bar.update(task, description=f"{label}: {stage}", completed=done, total=total)

        return job(progress)
