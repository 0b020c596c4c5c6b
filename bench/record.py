"""How every bench writes its figures: ``bench/results/NAME.json``, atomically, after the
command that made them and the machine it ran on."""

from __future__ import annotations

import json
import os
import platform
from pathlib import Path

from common.files import atomic_write_text


def write_results(path: Path, command: str, **figures) -> None:
    """Write ``{"command", "machine", "cpus", **figures}`` as indented JSON to ``path`` (its
    folder made if needed, the old file kept until the new one is whole) and say so."""
    data = {"command": command, "machine": platform.machine(), "cpus": os.cpu_count(),
            **figures}
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps(data, indent=2) + "\n")
    print(f"wrote {path}")
