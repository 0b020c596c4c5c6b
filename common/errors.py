"""The base of every error strokelab reports to its users."""

from __future__ import annotations


class StrokelabError(Exception):
    """An error meant for the user: the message says what is wrong and how to fix it. The CLI
    prints it as one line, no traceback."""


class ConfigError(StrokelabError, ValueError):
    """A config file or option is invalid; the message names the file, line and field."""


class Interrupted(BaseException):
    """The process was asked to stop: Ctrl-C (SIGINT) or SIGTERM, as raised by the CLI's signal
    handlers. A BaseException like KeyboardInterrupt, so that no ``except Exception`` swallows
    it while every ``finally`` and ``except BaseException`` cleanup (temporary files removed,
    child processes ended) runs; not a KeyboardInterrupt, so that libraries that turn those into
    exit codes (typer) let it through to the CLI, which prints one line and exits 128 + signal."""

    def __init__(self, signum: int):
        import signal

        self.signum = signum
        super().__init__(signal.Signals(signum).name)

