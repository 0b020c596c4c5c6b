"""Running one CLI command function alone, as the ``strokelab`` app would, for its tests."""

from __future__ import annotations

import typer
from typer.testing import CliRunner


def command_runner(command, name: str):
    """``run(*args)`` invoking ``command`` as ``strokelab NAME args...``; returns the result."""
    app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
    app.command(name=name)(command)
    app.command(name="noop")(lambda: None)  # two commands: NAME stays a subcommand
    runner = CliRunner()
    return lambda *args: runner.invoke(app, [name, *map(str, args)])
