"""The base of every error strokelab reports to its users."""

from __future__ import annotations


class StrokelabError(Exception):
    """An error meant for the user: the message says what is wrong and how to fix it. The CLI
    prints it as one line, no traceback."""


class ConfigError(StrokelabError, ValueError):
    """A config file or option is invalid; the message names the file, line and field."""
