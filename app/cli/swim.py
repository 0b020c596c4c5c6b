"""``strokelab simulate``, ``float`` and ``model``: the swimmer in the water."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from app.cli.options import (
    FluidOpt,
    JointSetOpt,
    JsonOpt,
    LungsOpt,
    SwimmerOpt,
    VoxelsOpt,
    WaterOpt,
)
from app.cli.output import emit, fmt, with_progress
from common import configio
from common.errors import StrokelabError
from common.files import atomic_write_text, check_writable

FLOAT_KEYS = ("draft_m", "equilibrium_height_m", "roll_deg", "pitch_deg", "realtime_factor",
              "voxels_per_axis", "fluid_model")
SUMMARY_KEYS = ("style", "distance_m", "time_s", "reached_target", "stop_reason",
                "mean_speed_mps", "speed_cv", "stroke_rate_cpm", "stroke_length_m", "cycles",
                "max_roll_deg", "servo_work_j", "distance_per_kj", "realtime_factor",
                "voxels_per_axis", "fluid_model", "breathing", "joint_set", "lungs_preset")


def _configs(swimmer: Path | None, water: Path | None, voxels: int | None, fluid):
    from sim.config import SwimmerConfig, WaterConfig

    s = SwimmerConfig.load(swimmer)
    w = WaterConfig.load(water)
    w = configio.override(w, "--voxels", voxels_per_axis=voxels)
    w = configio.override(w, "--fluid", fluid_model=fluid.value if fluid else None)
    return s, w


class ModelKind(StrEnum):
    swimmer = "swimmer"
    marker_pose = "marker-pose"


def model(
    what: Annotated[ModelKind, typer.Argument(
        help="swimmer: the swimmer and pool as MJCF; marker-pose: the ONNX pose model that "
             "finds rendered markers, with its model card (.yaml) beside it.")]
    = ModelKind.swimmer,
    out: Annotated[Path, typer.Option(
        "--out", help="Where to write the MJCF (swimmer) or the .onnx (marker-pose).")] = ...,
    swimmer: SwimmerOpt = None,
    water: WaterOpt = None,
    joint_set: JointSetOpt = None,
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
    from sim.body import build_body
    from sim.mjcf import to_xml

    s, w = _configs(swimmer, water, None, None)
    if joint_set is not None:
        s = configio.override(s, "--joint-set", joint_set=joint_set)
    check_writable(out, suffix=".xml", example="swimmer.xml")
    try:
        atomic_write_text(out, to_xml(build_body(s), w))
    except OSError as e:
        raise StrokelabError(f"cannot write {out}: {e.strerror or e}") from None
    typer.echo(f"wrote {out}")


def float_(
    seconds: Annotated[float, typer.Option("--seconds", min=0.05,
                                           help="Simulated seconds.")] = 10.0,
    voxels: VoxelsOpt = None,
    fluid: FluidOpt = None,
    swimmer: SwimmerOpt = None,
    water: WaterOpt = None,
    lungs: LungsOpt = None,
    pose: Annotated[str, typer.Option(
        "--pose", help="The pose held: a pose of sample_configs/poses.yaml (relaxed, "
                       "streamline, ...).")] = "relaxed",
    as_json: JsonOpt = False,
) -> None:
    """Drop the swimmer into the pool, holding a pose, and report where it floats."""
    from sim.body import build_body
    from sim.floating import float_swimmer

    s, w = _configs(swimmer, water, voxels, fluid)
    s = configio.override(s, "--lungs", lungs_preset=lungs)
    r = float_swimmer(build_body(s), w, seconds, pose=pose)
    emit(r.to_dict(), FLOAT_KEYS, as_json, lambda d: (
        f"float ({d['fluid_model']} drag, {d['voxels_per_axis']} voxels/axis, {seconds:g} s): "
        f"draft {d['draft_m']:.3f} m, centre of mass at {d['equilibrium_height_m']:+.3f} m, "
        f"roll {d['roll_deg']:+.1f} deg, pitch {d['pitch_deg']:+.1f} deg (head up +), "
        f"{d['realtime_factor']:.0f}x real time"))


def _parse_target(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise StrokelabError(f"--target takes X,Y in metres from the start (ahead, left), "
                             f"like 25,5 (got {text!r})") from None
    return x, y


_FLAGS = {"distance_m": "--distance", "seconds": "--seconds", "cycle_duration_s": "--cycle",
          "target_m": "--target", "voxels_per_axis": "--voxels", "breathing": "--breathing",
          "joint_set": "--joint-set", "lungs_preset": "--lungs"}


def simulate(
    style: Annotated[str, typer.Option("--style", help="Style name (sample_configs/styles/) "
                                                       "or a style YAML file.")],
    distance: Annotated[float | None, typer.Option(
        "--distance", help="Metres to swim down the lane [default: 25 when neither --seconds "
                           "nor --target is given].")] = None,
    seconds: Annotated[float | None, typer.Option(
        "--seconds", help="Swim for this long instead.")] = None,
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
    joint_set: JointSetOpt = None,
    lungs: LungsOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Swim a style toward a target and report speed, stroke rate and roll."""
    import pydantic

    from sim.swim import SwimConfig
    from sim.swim import simulate as run

    if distance is None and seconds is None and target is None:
        distance = 25.0
    if out is not None:
        check_writable(out, suffix=".npz", example="run.npz")
    try:
        config = SwimConfig(style=style, distance_m=distance, seconds=seconds,
                            cycle_duration_s=cycle, voxels_per_axis=voxels,
                            fluid_model=fluid.value if fluid else None, breathing=breathing,
                            target_m=_parse_target(target), swimmer=swimmer, water=water,
                            joint_set=joint_set, lungs_preset=lungs)
    except pydantic.ValidationError as e:
        first = e.errors()[0]
        loc = first["loc"]
        msg = first["msg"].removeprefix("Value error, ")
        if not loc:  # a check across options: its message names them
            raise StrokelabError(msg) from None
        flag = _FLAGS.get(str(loc[0]), str(loc[0]))
        raise StrokelabError(f"{flag}: {msg} (got {first.get('input')!r})") from None
    traj = with_progress(f"swimming {style}", lambda progress: run(config, progress),
                         quiet=as_json)
    if out is not None:
        traj.save(out)
    emit(traj.metadata["summary"], SUMMARY_KEYS, as_json,
         lambda s: _swim_line(s) + (f"; wrote {out}" if out else ""))


def _swim_line(s) -> str:
    how = "reached the target" if s["reached_target"] else \
        f"did not reach the target: {s.get('stop_detail') or s['stop_reason']}"
    line = (f"{s['style']}: {s['distance_m']:.1f} m in {s['time_s']:.1f} s ({how}), "
            f"{fmt(s['mean_speed_mps'], '.2f')} m/s (cv {fmt(s['speed_cv'], '.2f')}), "
            f"{fmt(s['stroke_rate_cpm'], '.1f')} cycles/min, "
            f"{fmt(s['stroke_length_m'], '.2f')} m/cycle, "
            f"max roll {fmt(s['max_roll_deg'], '.0f')} deg, "
            f"{fmt(s['realtime_factor'], '.0f')}x real time")
    notes = s.get("notes") or []
    return line + "".join(f"\n  note: {n}" for n in notes)
