"""The ``strokelab`` command line. Errors are printed as one clear message, never a traceback."""

from __future__ import annotations

import json
import logging
import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from common import configio
from common.files import atomic_write_text
from sim.body import build_body
from sim.config import SwimmerConfig, WaterConfig
from sim.errors import StrokelabError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  rich_markup_mode=None,  # help texts say "[default: ...]" literally
                  help="strokelab: a physics-based reference swimmer and motion analysis for "
                       "swimming coaches and researchers.")
log = logging.getLogger("strokelab")


def _register_subcommands() -> None:
    from app.cli_calibrate import calibrate_app
    from app.cli_demo import demo
    from app.cli_render import render
    from app.cli_track import track

    app.add_typer(calibrate_app, name="calibrate")
    app.command()(track)
    app.command()(render)
    app.command()(demo)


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


class ModelKind(StrEnum):
    swimmer = "swimmer"
    marker_pose = "marker-pose"


@app.command()
def model(
    what: Annotated[ModelKind, typer.Argument(
        help="swimmer: the swimmer and pool as MJCF; marker-pose: the ONNX pose model that "
             "finds rendered markers, with its model card (.yaml) beside it.")]
    = ModelKind.swimmer,
    out: Annotated[Path, typer.Option(
        "--out", help="Where to write the MJCF (swimmer) or the .onnx (marker-pose).")] = ...,
    swimmer: SwimmerOpt = None,
    water: WaterOpt = None,
    joint_set: Annotated[str | None, typer.Option(
        "--joint-set", help="Joint set of the swimmer config [default: its joint_set].")] = None,
    markers: Annotated[Path | None, typer.Option(
        "--markers", help="marker-pose: the marker palette [default: "
                          "sample_configs/markers.yaml].")] = None,
) -> None:
    """Write a model: the swimmer and pool as MJCF, to open in MuJoCo's own tools (default), or
    the marker pose model (strokelab model marker-pose --out marker.onnx)."""
    if what is ModelKind.marker_pose:
        given = [f for f, v in (("--swimmer", swimmer), ("--water", water),
                                ("--joint-set", joint_set)) if v is not None]
        if given:
            raise StrokelabError(f"{', '.join(given)}: only for the swimmer model, not "
                                 "marker-pose")
        from vision.pose.marker_model import write_marker_model

        onnx_path, card_path = write_marker_model(out, markers)
        typer.echo(f"wrote {onnx_path} (marker pose model) and {card_path} (its model card)")
        return
    if markers is not None:
        raise StrokelabError("--markers: only for the marker-pose model")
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


SUMMARY_KEYS = ("style", "distance_m", "time_s", "reached_target", "mean_speed_mps", "speed_cv",
                "stroke_rate_cpm", "stroke_length_m", "cycles", "max_roll_deg",
                "realtime_factor", "voxels_per_axis", "fluid_model", "breathing")


def _parse_target(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise StrokelabError(f"--target takes X,Y in metres from the start (ahead, left), "
                             f"like 25,5 (got {text!r})") from None
    return x, y


@app.command()
def simulate(
    style: Annotated[str, typer.Option("--style", help="Style name (sample_configs/styles/) "
                                                       "or a style YAML file.")],
    distance: Annotated[float | None, typer.Option("--distance", help="Metres to swim down "
                                                                      "the lane.")] = None,
    seconds: Annotated[float | None, typer.Option("--seconds", help="Swim for this long "
                                                                    "instead.")] = None,
    cycle: Annotated[float | None, typer.Option("--cycle", help="Cycle duration (s) "
                                                                "[default: the style's].")] = None,
    voxels: VoxelsOpt = None,
    fluid: FluidOpt = None,
    breathing: Annotated[str | None, typer.Option(
        "--breathing", help="Pattern of sample_configs/breathing.yaml, off, or a pattern "
                            "YAML [default: the style's].")] = None,
    target: Annotated[str | None, typer.Option(
        "--target", help="X,Y on the water (m) from the start: ahead, left.")] = None,
    out: Annotated[Path | None, typer.Option("--out", help="Write the Trajectory (.npz).")]
    = None,
    swimmer: SwimmerOpt = None,
    water: WaterOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Swim a style toward a target and report speed, stroke rate and roll."""
    import pydantic
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from sim.swim import SwimConfig
    from sim.swim import simulate as run

    if distance is None and seconds is None and target is None:
        distance = 25.0
    try:
        config = SwimConfig(style=style, distance_m=distance, seconds=seconds,
                            cycle_duration_s=cycle, voxels_per_axis=voxels,
                            fluid_model=fluid.value if fluid else None, breathing=breathing,
                            target_m=_parse_target(target), swimmer=swimmer, water=water)
    except pydantic.ValidationError as e:
        first = e.errors()[0]
        flag = {"distance_m": "--distance", "seconds": "--seconds",
                "cycle_duration_s": "--cycle"}.get(str(first["loc"][0]), str(first["loc"][0]))
        raise StrokelabError(f"{flag}: {first['msg']} (got {first.get('input')!r})") from None
    if out is not None and out.suffix != ".npz":
        raise StrokelabError(f"--out {out}: a trajectory file ends in .npz")
    if out is not None and not out.parent.exists():
        raise StrokelabError(f"--out {out}: no such folder {out.parent}")
    if as_json or not sys.stderr.isatty():
        traj = run(config)
    else:
        with Progress(TextColumn(f"swimming {style}"), BarColumn(), TimeRemainingColumn(),
                      transient=True) as bar:
            task = bar.add_task("swim", total=1.0)
            traj = run(config, progress=lambda f: bar.update(task, completed=f))
    if out is not None:
        traj.save(out)
    s = traj.metadata["summary"]
    if as_json:
        typer.echo(json.dumps({k: s[k] for k in SUMMARY_KEYS}))
        return
    typer.echo(
        f"{s['style']}: {s['distance_m']:.1f} m in {s['time_s']:.1f} s "
        f"({'reached' if s['reached_target'] else 'did not reach'} the target), "
        f"{s['mean_speed_mps']:.2f} m/s (cv {s['speed_cv']:.2f}), "
        f"{s['stroke_rate_cpm']:.1f} cycles/min, {s['stroke_length_m']:.2f} m/cycle, "
        f"max roll {s['max_roll_deg']:.0f} deg, {s['realtime_factor']:.0f}x real time"
        + (f"; wrote {out}" if out else ""))


_register_subcommands()


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit code (0 ok, 2 bad input, 130 interrupted)."""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        rc = app(args=argv, standalone_mode=False)
        if isinstance(rc, int) and rc:  # a command's typer.Exit(code), returned, not raised
            return rc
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
