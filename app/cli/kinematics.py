"""``strokelab kinematics``: the reference strokes against published kinematics (issue 11's
table; :mod:`app.pipeline.stroke_table`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from app.cli.output import with_progress
from common.errors import StrokelabError
from common.files import atomic_write_text
from common.jsonsafe import json_safe


def kinematics(
    style: Annotated[list[str] | None, typer.Option(
        "--style", help="A style to simulate (repeat for more) [default: the four shipped "
                        "styles].")] = None,
    trajectory: Annotated[list[Path] | None, typer.Option(
        "--trajectory", help="A swim simulated before (strokelab simulate --out T.npz), "
                             "instead of simulating (repeat for more).")] = None,
    distance: Annotated[float, typer.Option(
        "--distance", help="Metres each simulated style swims.")] = 25.0,
    out: Annotated[Path | None, typer.Option(
        "--out", help="Also write every figure (per cycle too) to this JSON file.")] = None,
    as_json: Annotated[bool, typer.Option(
        "--json", help="Print the figures as one JSON object instead of the table.")] = False,
) -> None:
    """Measure the reference strokes (elbow at the deepest hand, roll, kicks, knees, volume
    above water, trunk incline, arm phases, index of coordination, glide, recovery, key-pose
    labels against the limbs) over whole cycles after the first 5 m, and print the table
    beside the published ranges."""
    from app.pipeline.stroke_table import STYLES, load_trajectories, simulate_styles, stroke_table

    if style and trajectory:
        raise StrokelabError("give --style or --trajectory, not both")
    if trajectory:
        trajs = load_trajectories(trajectory)
    else:
        trajs = with_progress("kinematics", lambda progress: simulate_styles(
            style or STYLES, distance, progress), quiet=as_json)
    table, dump = stroke_table(trajs)
    data = json_safe({"table": table, "styles": dump})
    if out is not None:
        atomic_write_text(out, json.dumps(data, indent=1, allow_nan=False) + "\n")
    if as_json:
        typer.echo(json.dumps(data, allow_nan=False))
    else:
        typer.echo(table)
