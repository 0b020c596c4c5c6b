"""Pool geometry: the pool files (``sample_configs/pools/*.yaml``, after FINA FR 2) with the
pool's size, its lanes and its named landmarks, in the pool frame.

The pool frame (DESIGN.md): x along the lanes from the start wall (x = 0), y across with y = 0
on the pool's centre line (+y on the left facing the turn wall), z up, water surface z = 0;
metres. Lanes are numbered from 0 on the right (y < 0) facing the turn wall.

Used by calibration (landmarks for a camera's pose, :mod:`vision.calibration.pool`) and by
rendering (the pool's meshes and where a swim is placed, :mod:`vision.render.scene`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import Field, StrictInt

from common import configio
from common.configio import Invalid, Strict
from common.paths import sample_configs_dir
from vision.errors import VisionError

Positive = Annotated[float, Field(gt=0)]
Vec3 = tuple[float, float, float]

#: A pool file names at least this many landmarks (what a camera pose needs).
MIN_LANDMARKS = 4


class PoolConfig(Strict):
    """A pool file: its size (m), lanes and named landmarks (pool frame, m)."""

    name: str
    length_m: Positive
    width_m: Positive
    depth_m: Positive
    lanes: Annotated[StrictInt, Field(ge=1)]
    lane_width_m: Positive
    landmarks: dict[str, Vec3] = Field(min_length=MIN_LANDMARKS)
    pnp: Any = Field(default=None, exclude=True)  # an older file's section: refused in check()

    def check(self) -> None:
        if self.pnp is not None:
            raise Invalid(("pnp",), "the PnP settings moved to calibration.yaml (its `pool:` "
                                    "section, in sample_configs/); remove `pnp:` from the pool "
                                    "file")
        if self.lanes * self.lane_width_m > self.width_m + 1e-9:
            raise Invalid(("lanes",), f"{self.lanes} lanes of {self.lane_width_m} m do not fit "
                                      f"in a pool {self.width_m} m wide")
        tol = 1e-6
        for name, (x, y, z) in self.landmarks.items():
            if not (-tol <= x <= self.length_m + tol and abs(y) <= self.width_m / 2 + tol
                    and z >= -self.depth_m - tol):
                raise Invalid(("landmarks", name),
                              f"({x}, {y}, {z}) lies outside the pool (x 0..{self.length_m}, "
                              f"y within +-{self.width_m / 2}, z above -{self.depth_m})")

    def lane_centres_y(self) -> np.ndarray:
        """[lanes] y (m) of each lane's centre line, lane 0 on the right (y < 0) facing the turn
        wall, the lanes centred in the pool's width."""
        first = -self.lanes * self.lane_width_m / 2 + self.lane_width_m / 2
        return first + self.lane_width_m * np.arange(self.lanes)


def pools_dir() -> Path:
    """The ``pools`` folder of the shipped configs (:func:`common.paths.sample_configs_dir`)."""
    return sample_configs_dir() / "pools"


def load_pool(ref: str | Path, relative_to: Path | None = None) -> PoolConfig:
    """A pool file by name (``long_course_50m``, from :func:`pools_dir`) or by path (relative to
    ``relative_to``'s folder when given)."""
    ref = str(ref)
    candidates = []
    if relative_to is not None:
        candidates.append(Path(relative_to).parent / ref)
    candidates += [Path(ref), pools_dir() / ref, pools_dir() / f"{ref}.yaml"]
    for path in candidates:
        if path.is_file():
            return configio.load(PoolConfig, path)
    known = sorted(p.stem for p in pools_dir().glob("*.yaml"))
    raise VisionError(f"no pool file {ref!r} (looked beside the landmarks file and in "
                      f"{pools_dir()}, which has {', '.join(known) or 'none'})")
