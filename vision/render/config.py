"""The render config (``sample_configs/render.yaml``): pool, lane, colours, water, light."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, StrictInt

from common import configio
from common.configio import Strict
from common.paths import sample_configs_dir

RGB = tuple[Annotated[int, Field(ge=0, le=255)], Annotated[int, Field(ge=0, le=255)],
            Annotated[int, Field(ge=0, le=255)]]
Positive = Annotated[float, Field(gt=0)]
Fraction = Annotated[float, Field(ge=0, le=1)]


class Colors(Strict):
    floor: RGB
    lane_line: RGB
    wall: RGB
    deck: RGB
    skin: RGB
    suit: RGB
    cap: RGB
    water: RGB
    sky: RGB
    surface_below: RGB


class WaterLook(Strict):
    attenuation_m: Positive
    surface_below_opacity: Fraction
    surface_reflectance: Fraction


class Light(Strict):
    elevation_deg: Annotated[float, Field(gt=0, le=90)]
    ambient: Fraction


class RenderConfig(Strict):
    """See ``sample_configs/render.yaml`` for the meaning of each field."""

    pool: str
    lane: Annotated[StrictInt, Field(ge=0)]
    colors: Colors
    lane_line_width_m: Positive
    lane_t_length_m: Positive
    water: WaterLook
    light: Light
    multisample: Literal[0, 2, 4, 8]
    refraction_cell_m: Positive
    memory_budget_mb: Annotated[StrictInt, Field(ge=64)]


def default_render_config_path() -> Path:
    return sample_configs_dir() / "render.yaml"


def load_render_config(path: Path | None = None) -> RenderConfig:
    """The render config (default ``sample_configs/render.yaml``), validated with file:line
    errors."""
    return configio.load(RenderConfig, Path(path) if path else default_render_config_path())
