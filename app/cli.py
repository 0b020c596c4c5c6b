"""The ``strokelab`` command line. Errors are printed as one clear message, never a traceback."""

from __future__ import annotations

import json
import logging
import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from app.files import atomic_write_text
from sim import configio
from sim.body import build_body
from sim.config import SwimmerConfig, WaterConfig
from sim.errors import StrokelabError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="strokelab: a physics-based reference swimmer and motion analysis for "
                       "swimming coaches and researchers.")
log = logging.getLogger("strokelab")


class Fluid(StrEnum):
    surface = "surface"
    thesis = "thesis"


SwimmerOpt = Annotated[Path | None, typer.Option(
    "--swimmer", help="Swimmer body config [default: sample_configs/swimmer.yaml].")]
WaterOpt = Annotated[Path | None, typer.Option(
    "--water", help="Water and pool config [default: sample_configs/water.yaml].")]
VoxelsOpt = Annotated[int | None, typer.Option(
    "--voxels", help="Voxels per axis, 1-32 [default: from the water config].")]
FluidOpt = Annotated[Fluid | None, typer.Option(
    "--fluid", help="Drag model [default: from the water config].")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object.")]


def _configs(swimmer: Path | None, water: Path | None, voxels: int | None,
             fluid: Fluid | None) -> tuple[SwimmerConfig, WaterConfig]:
    s = SwimmerConfig.load(swimmer)
    w = WaterConfig.load(water)
    w = configio.override(w, "--voxels", voxels_per_axis=voxels)
    w = configio.override(w, "--fluid", fluid_model=fluid.value if fluid else None)
    return s, w


@app.command()
def model(
    out: Annotated[Path, typer.Option("--out", help="Where to write the MJCF.")],
    swimmer: SwimmerOpt = None,
    water: WaterOpt = None,
    joint_set: Annotated[str | None, typer.Option(
        "--joint-set", help="Joint set of the swimmer config [default: its joint_set].")] = None,
) -> None:
    """Write the swimmer and pool as MJCF, to open in MuJoCo's own tools."""
    from sim.mjcf import to_xml

    s, w = _configs(swimmer, water, None, None)
    if joint_set is not None:
        s = configio.override(s, "--joint-set", joint_set=joint_set)
    try:
        atomic_write_text(out, to_xml(build_body(s), w))
    except OSError as e:
        raise StrokelabError(f"cannot write {out}: {e.strerror or e}") from None
    typer.echo(f"wrote {out}")


@app.command(name="float")
def float_(
    seconds: Annotated[float, typer.Option("--seconds", min=0.05,
                                           help="Simulated seconds.")] = 10.0,
    voxels: VoxelsOpt = None,
    fluid: FluidOpt = None,
    swimmer: SwimmerOpt = None,
    water: WaterOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Drop the relaxed swimmer into the pool and report where it floats."""
    from sim.floating import float_swimmer

    s, w = _configs(swimmer, water, voxels, fluid)
    r = float_swimmer(build_body(s), w, seconds)
    if as_json:
        typer.echo(json.dumps(r.to_dict()))
        return
    typer.echo(
        f"float ({r.fluid_model} drag, {r.voxels_per_axis} voxels/axis, {seconds:g} s): "
        f"draft {r.draft_m:.3f} m, centre of mass at {r.equilibrium_height_m:+.3f} m, "
        f"roll {r.roll_deg:+.1f} deg, pitch {r.pitch_deg:+.1f} deg (head up +), "
        f"{r.realtime_factor:.0f}x real time")


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit code (0 ok, 2 bad input, 130 interrupted)."""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        app(args=argv, standalone_mode=False)
    except (StrokelabError, FileNotFoundError) as e:
        typer.echo(f"strokelab: error: {e}", err=True)
        return 2
    except typer.Exit as e:
        return e.exit_code
    except (typer.Abort, KeyboardInterrupt):
        typer.echo("strokelab: interrupted", err=True)
        return 130
    except typer.TyperException as e:  # usage errors: bad option values, unknown commands
        show = getattr(e, "show", None)
        if show is None:
            raise
        show()
        return int(getattr(e, "exit_code", 2))
    return 0


if __name__ == "__main__":
    sys.exit(main())


def run() -> None:
    """Console-script entry point."""
    sys.exit(main())
