"""Options and parsers shared by the commands."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from common.errors import StrokelabError
from sim.config import FLUID_MODELS

JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object.")]
SwimmerOpt = Annotated[Path | None, typer.Option(
    "--swimmer", help="Swimmer body config [default: sample_configs/swimmer.yaml].")]
WaterOpt = Annotated[Path | None, typer.Option(
    "--water", help="Water and pool config [default: sample_configs/water.yaml].")]
VoxelsOpt = Annotated[int | None, typer.Option(
    "--voxels", help="Voxels per axis, 1-32 [default: from the water config].")]
JointSetOpt = Annotated[str | None, typer.Option(
    "--joint-set", help="Joint set of the swimmer config: human or thesis (Table 3.1) "
                        "[default: its joint_set].")]
LungsOpt = Annotated[str | None, typer.Option(
    "--lungs", help="Lungs preset of the swimmer config (how the body floats): human or "
                    "thesis (610/710 kg/m^3) [default: its lungs_preset].")]


def parse_size(text: str | None) -> tuple[int, int] | None:
    """``"1280x720"`` -> (1280, 720); a clear error otherwise."""
    if text is None:
        return None
    parts = text.lower().split("x")
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise StrokelabError(f"--size {text!r}: give WIDTHxHEIGHT in pixels, like 1280x720"
                             ) from None
    if w <= 0 or h <= 0:
        raise StrokelabError(f"--size {text}: an image size of zero or less; give WIDTHxHEIGHT "
                             f"in pixels, like 1280x720")
    return w, h



# The drag models' names come from their one source, sim.config.FLUID_MODELS.
Fluid = StrEnum("Fluid", {name: name for name in FLUID_MODELS})
FluidOpt = Annotated[Fluid | None, typer.Option(
    "--fluid", help="Drag model [default: from the water config].")]


# Where independent runs go (sweep, optimize, analyze --batch: app.experiments.backends).
BackendOpt = Annotated[str, typer.Option(
    "--backend", help="local (processes on this machine) or ray (a cluster, or a local Ray "
                      "started and stopped for the command).")]
WorkersOpt = Annotated[int | None, typer.Option(
    "--workers", help="Runs at once [default: one per core].")]
AddressOpt = Annotated[str | None, typer.Option(
    "--address", help="With --backend ray: the running cluster to join (HOST:PORT, "
                      "ray://HOST:PORT or auto) [default: a local Ray, started and stopped "
                      "for the command].")]
