"""``strokelab report``: the reference swimmer alone, for teaching
(:mod:`app.pipeline.simreport`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from app.cli.options import JsonOpt, parse_size
from app.cli.output import emit, with_progress
from app.pipeline.simreport import SUMMARY_KEYS


def report(
    out: Annotated[Path, typer.Option("--out", help="Folder for sim_report.html, "
                                                    "sim_report.json and reference.mp4.")],
    style: Annotated[str | None, typer.Option(
        "--style", help="The stroke to simulate: a style name (sample_configs/styles/) or a "
                        "style YAML file.")] = None,
    cycle: Annotated[float | None, typer.Option(
        "--cycle", help="With --style: the cycle duration (s) [default: the style's].")] = None,
    breathing: Annotated[str | None, typer.Option(
        "--breathing", help="With --style: a pattern of sample_configs/breathing.yaml, off, or "
                            "a pattern YAML [default: the style's].")] = None,
    trajectory: Annotated[Path | None, typer.Option(
        "--trajectory", help="A swim simulated before (strokelab simulate --out T.npz), "
                             "instead of --style.")] = None,
    distance: Annotated[float | None, typer.Option(
        "--distance", help="With --style: metres to swim [default: 25].")] = None,
    size: Annotated[str | None, typer.Option(
        "--size", help="The video's WIDTHxHEIGHT px [default: 1280x720].")] = None,
    no_video: Annotated[bool, typer.Option(
        "--no-video", help="Skip reference.mp4 (the page then has no video).")] = False,
    as_json: JsonOpt = False,
) -> None:
    """The reference swimmer alone, for teaching: speed, stroke rate and length, roll, joint
    angles per phase, key frames from two sample cameras, and its video."""
    from app.pipeline.simreport import sim_report

    extra = {"video_size": parse_size(size)} if size is not None else {}
    label = f"reporting {style or (trajectory.name if trajectory else '')}"
    rep = with_progress(label, lambda progress: sim_report(
        out, style=style, trajectory=trajectory, cycle_s=cycle, breathing=breathing,
        distance_m=distance, video=not no_video, progress=progress, **extra), quiet=as_json)
    emit(rep.summary(out), SUMMARY_KEYS, as_json, _line)


def _line(s) -> str:
    return (f"{s['style']}: {s['distance_m']:.1f} m at a {s['cycle_s']:.2f} s cycle, "
            f"{s['mean_speed_mps']:.2f} m/s, {s['stroke_rate_cpm']:.1f} cycles/min, "
            f"{s['stroke_length_m']:.2f} m per cycle, roll up to {s['max_roll_deg']:.0f} deg\n"
            f"report: {s['report_html']}")
