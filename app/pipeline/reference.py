"""The reference swim a comparison measures against: a Trajectory the user gives, or the
style simulated at the swimmer's own cycle duration (a reference at another tempo is not a fair
comparison) and height, once: simulations are cached by the hash of everything that makes
them, under ``$STROKELAB_CACHE`` (default ``$XDG_CACHE_HOME/strokelab``, else
``~/.cache/strokelab``)."""

from __future__ import annotations

import hashlib
import json
import logging
import os
from pathlib import Path

from common.errors import StrokelabError
from common.progress import Progress

log = logging.getLogger(__name__)

CYCLES = 8  # simulated cycles: two to settle after the start, the rest to choose from


def cache_dir() -> Path:
    env = os.environ.get("STROKELAB_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "strokelab"


def _config_hash(style_path: Path, cycle_s: float, height_m: float | None,
                 seconds: float) -> str:
    from importlib.metadata import PackageNotFoundError, version

    from sim.config import SwimmerConfig, WaterConfig
    from sim.swim import SwimSettings

    try:
        ver = version("strokelab")
    except PackageNotFoundError:
        ver = "checkout"
    key = {"style": style_path.read_text(encoding="utf-8"), "cycle_s": round(cycle_s, 3),
           "height_m": height_m, "seconds": seconds, "version": ver,
           "swimmer": SwimmerConfig.load().model_dump(mode="json"),
           "water": WaterConfig.load().model_dump(mode="json"),
           "settings": SwimSettings.load().model_dump(mode="json")}
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:20]


def simulated_reference(style: str, cycle_s: float, height_m: float | None = None,
                        progress: Progress | None = None):
    """(Trajectory, path of its cached file): ``style`` swum for CYCLES cycles of ``cycle_s``
    by a body of ``height_m`` (default the swimmer config's), from the cache when it was made
    before."""
    from sim.style import style_path
    from sim.swim import SwimConfig, simulate
    from sim.trajectory import Trajectory, TrajectoryError

    path = style_path(style)
    seconds = round(CYCLES * cycle_s + 0.5, 2)
    key = _config_hash(path, cycle_s, height_m, seconds)
    cached = cache_dir() / "references" / f"{path.stem}-{key}.npz"
    if cached.is_file():
        try:
            return Trajectory.load(cached), cached
        except TrajectoryError:
            log.warning("cached reference %s is unreadable; simulating it again", cached)
    config = SwimConfig(style=str(path), seconds=seconds, cycle_duration_s=round(cycle_s, 3),
                        height_m=height_m)
    try:
        traj = simulate(config, progress=progress)
    except StrokelabError as e:
        raise StrokelabError(f"the reference for style {path.stem} cannot be simulated at a "
                             f"{cycle_s:.2f} s cycle: {e}") from None
    try:
        cached.parent.mkdir(parents=True, exist_ok=True)
        traj.save(cached)
    except (OSError, StrokelabError) as e:
        log.warning("cannot cache the reference in %s (%s); it will be simulated again next "
                    "time", cached.parent, e)
    return traj, cached
