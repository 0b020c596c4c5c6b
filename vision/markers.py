"""The marker palette (``sample_configs/markers.yaml``): the coloured spheres the renderer draws at
the 18 skeleton keypoints, and what the marker pose model (:mod:`vision.pose.marker_model`)
looks for. Kept apart from the model so the renderer imports it without onnx.

- ``radius_m``: sphere radius, m;
- ``pull_m``: how far each sphere is moved toward the camera along its keypoint's ray, m;
- ``colors_rgb``: one colour per skeleton name, RGB 0-255, every name of
  :func:`vision.keypoints.skeleton` once.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
from pydantic import Field, StrictInt

from common import configio
from common.configio import Invalid, Strict
from common.paths import sample_configs_dir
from vision.keypoints import skeleton

Channel = Annotated[StrictInt, Field(ge=0, le=255)]
Positive = Annotated[float, Field(gt=0)]


class MarkerPalette(Strict):
    """Marker sizes (m) and colours (RGB 0-255 per skeleton name); see the module docstring."""

    radius_m: Positive
    pull_m: Positive
    colors_rgb: dict[str, tuple[Channel, Channel, Channel]]

    def check(self) -> None:
        names = skeleton()
        if self.radius_m >= self.pull_m:
            raise Invalid(("radius_m",), f"{self.radius_m} m is not smaller than pull_m "
                          f"({self.pull_m} m): a marker pulled toward the lens must stay in "
                          "front of its own keypoint's body part")
        for name in self.colors_rgb:
            if name not in names:
                raise Invalid(("colors_rgb", name), f"{name!r} is not a skeleton name; the names "
                              f"are {', '.join(names)}")
        missing = [n for n in names if n not in self.colors_rgb]
        if missing:
            raise Invalid(("colors_rgb",), f"no colour for {', '.join(missing)} (every skeleton "
                          "keypoint needs a marker colour)")
        seen: dict[tuple[int, int, int], str] = {}
        for name in names:
            c = self.colors_rgb[name]
            if c in seen:
                raise Invalid(("colors_rgb", name), f"the same colour as {seen[c]} "
                              f"({list(c)}); markers need distinct colours")
            seen[c] = name

    @property
    def rgb(self) -> np.ndarray:
        """``[18,3]`` uint8 RGB 0-255, one row per keypoint in skeleton order."""
        return np.array([self.colors_rgb[n] for n in skeleton()], dtype=np.uint8)


def default_palette_path() -> Path:
    return sample_configs_dir() / "markers.yaml"


def load_palette(path: Path | str | None = None) -> MarkerPalette:
    """The marker palette (default ``sample_configs/markers.yaml``), validated; errors name the
    file, line and field (:class:`common.errors.ConfigError`)."""
    return configio.load(MarkerPalette, Path(path) if path else default_palette_path())
