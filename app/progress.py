"""What the long-running commands share: a progress bar on a terminal, and bad input as one
line with exit code 2 (as :func:`app.cli.main` reports it) instead of a traceback."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator
from typing import TypeVar

import typer

from common.errors import StrokelabError

T = TypeVar("T")
Progress = Callable[[int, int | None], None]


@contextlib.contextmanager
def one_line_errors() -> Iterator[None]:
    """A StrokelabError inside becomes ``strokelab: error: ...`` on stderr and exit code 2."""
    try:
        yield
    except StrokelabError as e:
        typer.echo(f"strokelab: error: {e}", err=True)
        raise typer.Exit(2) from None


def with_progress(label: str, job: Callable[[Progress | None], T], quiet: bool = False) -> T:
    """``job(progress)``, with ``progress(done, total)`` driving a bar on a terminal; without a
    terminal (or ``quiet``, e.g. for ``--json``) ``job(None)``."""
    if quiet or not sys.stderr.isatty():
        return job(None)
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        TextColumn,
        TimeRemainingColumn,
    )
    from rich.progress import Progress as Bar

    with Bar(TextColumn(label), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
             transient=True) as bar:
        task = bar.add_task(label, total=None)
        return job(lambda done, total: bar.update(task, completed=done, total=total))
