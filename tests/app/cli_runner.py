"""Running the ``strokelab`` CLI in this process, as the console script would, for tests."""

from __future__ import annotations

import contextlib
import io
from dataclasses import dataclass

from app.cli import main


@dataclass(frozen=True)
class Result:
    exit_code: int
    stdout: str
    stderr: str

    @property
    def output(self) -> str:
        return self.stdout + self.stderr


def run_cli(*args) -> Result:
    """``strokelab ARGS...`` through :func:`app.cli.main`; its exit code and what it printed."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in args])
    return Result(code, out.getvalue(), err.getvalue())


def command_runner(name: str):
    """``run(*args)``: ``strokelab NAME args...`` (see :func:`run_cli`)."""
    return lambda *args: run_cli(name, *args)
