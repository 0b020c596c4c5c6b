"""``strokelab demo``: simulate, render, track and check (:mod:`app.pipeline.demo`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from app.cli.options import JsonOpt, parse_size
from app.cli.output import emit, fmt, with_progress
from app.pipeline.demo import SUMMARY_KEYS, fault_text, run_demo

_FILES = (("trajectory", "trajectory"), ("video", "video"), ("truth", "ground truth"),
          ("camera", "camera"), ("model", "marker pose model"), ("track", "2D track"))


def demo(
    out: Annotated[Path, typer.Option("--out", help="Folder for everything it writes.")]
    = Path("out/demo"),
    distance: Annotated[float, typer.Option("--distance", help="Metres of front crawl.")]
    = 15.0,
    size: Annotated[str, typer.Option("--size", help="WIDTHxHEIGHT of the video.")]
    = "1280x720",
    as_json: JsonOpt = False,
) -> None:
    """Simulate, render, track and check: the whole pipeline on synthetic footage."""
    wh = parse_size(size)
    s = with_progress("demo", lambda progress: run_demo(out, distance, wh, progress=progress),
                      quiet=as_json)
    emit(s, SUMMARY_KEYS, as_json, _demo_lines)


def _demo_lines(s) -> str:
    lines = [f"{label:18} {s[key]}" for key, label in _FILES]
    lines.append(f"tracked {s['tracked_keypoints']} of {s['visible_keypoints']} visible "
                 f"keypoints over {s['frames']} frames: median error "
                 f"{fmt(s['median_error_px'], '.2f')} px, 95th percentile "
                 f"{fmt(s['p95_error_px'], '.2f')} px")
    lines.append(f"the swimmer against the reference (its {fault_text()}), faults largest "
                 "first:")
    lines += [f"  {i}. {text}" for i, text in enumerate(s["faults"], start=1)] or ["  none"]
    lines.append(f"the known fault {'comes first' if s['fault_found'] else 'was NOT found first'}"
                 f"; report: {s['report_html']} ({s['total_s']:.0f} s in all)")
    return "\n".join(lines)
