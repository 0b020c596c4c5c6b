"""Where the shipped configs are."""

from __future__ import annotations

import os
from pathlib import Path


def sample_configs_dir() -> Path:
    """``$STROKELAB_CONFIGS``, or the repository's ``sample_configs/``."""
    env = os.environ.get("STROKELAB_CONFIGS")
    return Path(env) if env else Path(__file__).resolve().parents[1] / "sample_configs"
