"""``strokelab track``: one swimmer's 2D joint track from a video and an ONNX pose model
(:mod:`app.pipeline.track`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from app.cli.options import JsonOpt
from app.cli.output import emit, with_progress
from app.pipeline.track import SUMMARY_KEYS, run_track


def track(
    video: Annotated[Path, typer.Argument(
        help="The video to track (any video FFmpeg decodes; read through PyAV).")],
    model: Annotated[Path, typer.Option("--model", help="The ONNX pose model.")],
    out: Annotated[Path, typer.Option("--out", help="Track file to write (.json).")],
    card: Annotated[Path | None, typer.Option(
        "--card", help="Model card YAML [default: the .yaml beside the model, if any].")] = None,
    camera: Annotated[Path | None, typer.Option(
        "--camera", help="The video's camera (calibration.toml); its name goes in the track.")]
    = None,
    camera_name: Annotated[str | None, typer.Option(
        "--camera-name", help="Which camera of the --camera file.")] = None,
    config: Annotated[Path | None, typer.Option(
        "--config", help="Tracking config [default: sample_configs/tracking.yaml].")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Track one swimmer's joints through a video with an ONNX pose model."""
    s = with_progress(f"tracking {video.name}", lambda progress: run_track(
        video, model, out, card=card, camera=camera, camera_name=camera_name, config=config,
        progress=progress), quiet=as_json)
    emit(s, SUMMARY_KEYS, as_json, lambda s: (
        f"{video.name}: {s['frames']} frames at {s['fps']:g} fps, {s['keypoints']} "
        f"keypoints, mean score {s['mean_score']:.2f}, {s['gaps_filled']} gaps filled, "
        f"{s['swaps_repaired']} swaps repaired, inference {s['inference_ms_per_frame']:.1f}"
        f" ms/frame, {s['total_s']:.1f} s; wrote {out}"))
