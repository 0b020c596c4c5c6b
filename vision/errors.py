"""Errors of the vision pipeline that users see (bad video, camera file, model, board...)."""

from __future__ import annotations

from common.errors import StrokelabError


class VisionError(StrokelabError):
    """Bad input to the vision pipeline; the message says what was found and what is expected."""
