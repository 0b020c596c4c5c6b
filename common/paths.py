"""Where the shipped configs are: the one place that resolves them.

The sample configs ship inside the package (``sample_configs``, package data) and are read
through :mod:`importlib.resources`, so an installed wheel finds them wherever it is run from.
``$STROKELAB_CONFIGS`` points elsewhere (a folder of the same layout); a path the user gives
for one config always wins over both.
"""

from __future__ import annotations

import functools
import os
from importlib import resources
from pathlib import Path

from common.errors import StrokelabError


def sample_configs_dir() -> Path:
    """``$STROKELAB_CONFIGS``, or the ``sample_configs`` shipped with strokelab."""
    env = os.environ.get("STROKELAB_CONFIGS")
    if env:
        path = Path(env)
        if not path.is_dir():
            raise StrokelabError(f"STROKELAB_CONFIGS={env}: no such folder; unset it to use "
                                 "the shipped sample configs")
        return path
    return _shipped()


@functools.cache
def _shipped() -> Path:
    root = resources.files("sample_configs")
    path = Path(str(root))
    if not (path / "swimmer.yaml").is_file():  # e.g. installed as a zip: not supported
        raise StrokelabError(f"the shipped sample configs are not readable at {root}; "
                             "reinstall strokelab from its wheel")
    return path
