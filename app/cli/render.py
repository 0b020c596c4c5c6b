"""``strokelab render``: a simulated swim as synthetic footage with exact ground truth, or
calibration-board views (:mod:`app.pipeline.render`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from app.cli.options import JsonOpt, parse_size
from app.cli.output import emit, with_progress
from app.pipeline.render import SUMMARY_KEYS, run_render, run_render_board
from common.errors import StrokelabError

BOARD_KEYS = ("views", "folder", "size")


def render(
    what: Annotated[str, typer.Argument(
        metavar="TRAJECTORY|board", help="A trajectory .npz to render, or `board` to render "
        "calibration-board views.")],
    camera: Annotated[Path, typer.Option("--camera", help="The camera (calibration.toml).")],
    out: Annotated[Path, typer.Option("--out", help="The video (.mp4), or the folder for "
                                      "board views.")],
    camera_name: Annotated[str | None, typer.Option(
        "--camera-name", help="Which camera of the --camera file.")] = None,
    markers: Annotated[bool, typer.Option("--markers", help="Draw coloured markers at the 18 "
                                          "keypoints (sample_configs/markers.yaml).")] = False,
    fps: Annotated[float, typer.Option("--fps", help="Frames per second.")] = 30.0,
    size: Annotated[str | None, typer.Option(
        "--size", help="WIDTHxHEIGHT px [default: the camera's].")] = None,
    at_camera: Annotated[bool, typer.Option(
        "--at-camera", help="Slide the swim along its lane so its middle passes the camera.")]
    = False,
    config: Annotated[Path | None, typer.Option(
        "--config", help="Render config [default: sample_configs/render.yaml].")] = None,
    board: Annotated[Path | None, typer.Option("--board", help="(board) The board YAML.")]
    = None,
    views: Annotated[int, typer.Option("--views", help="(board) How many views.")] = 20,
    as_json: JsonOpt = False,
) -> None:
    """Render a simulated swim as synthetic footage with ground truth, or board views."""
    if what == "board":
        if board is None:
            raise StrokelabError("render board: give the board with --board BOARD.yaml")
        s = run_render_board(board, camera, out, views=views, camera_name=camera_name,
                             size=parse_size(size))
        emit(s, BOARD_KEYS, as_json, lambda s: f"wrote {s['views']} views of {board.name} and "
                                               f"poses.json to {out}")
        return
    s = with_progress(f"rendering {Path(what).name}", lambda progress: run_render(
        Path(what), camera, out, camera_name=camera_name, markers=markers, fps=fps,
        size=parse_size(size), at_camera=at_camera, config=config, progress=progress),
        quiet=as_json)
    emit(s, SUMMARY_KEYS, as_json, lambda s: (
        f"{s['frames']} frames {s['size'][0]}x{s['size'][1]} at {s['fps']:g} fps "
        f"({s['render_fps']:.0f} rendered per second), keypoints visible "
        f"{100 * s['visible_fraction']:.0f}% of the time; wrote {s['video']}, "
        f"{s['truth']}, {s['camera']}"))
