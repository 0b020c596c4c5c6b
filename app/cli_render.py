"""``strokelab render``: a simulated swim as synthetic footage with exact ground truth, or
calibration-board views.

``strokelab render TRAJECTORY --camera cam.toml --out video.mp4`` renders the swim (a
Trajectory ``.npz`` from ``strokelab simulate --out``) through the camera and writes
the MP4 (H.264, yuv420p, index at the front), ``video.truth.json`` (a Track2D of
the 18 keypoints projected by the camera, ``scores`` 1 where visible and 0 where hidden, out of
frame or, for an underwater camera, above the surface) and ``video.camera.toml`` (the camera at
the rendered size), each written atomically (the video first). The swimmer is placed on the
centre line of the render config's lane; ``--at-camera`` also slides the swim along the lane so
that its middle passes the camera (the simulation's start position in the pool is arbitrary).

``strokelab render board --board BOARD.yaml --camera cam.toml --views 20 --out DIR`` renders a
calibration board at varied known poses through the camera's lens: PNG views and
``poses.json``, for ``strokelab calibrate intrinsics DIR``.
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from app.progress import one_line_errors, with_progress
from common.errors import StrokelabError

log = logging.getLogger(__name__)

SUMMARY_KEYS = ("frames", "fps", "size", "video", "truth", "camera", "visible_fraction",
                "offset_m", "render_fps", "total_s")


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


def sidecar_paths(out: Path) -> tuple[Path, Path]:
    """The truth track and camera file written beside ``out`` (``video.mp4`` ->
    ``video.truth.json``, ``video.camera.toml``)."""
    return out.with_suffix(".truth.json"), out.with_suffix(".camera.toml")


def motion_from_trajectory(path: Path, pool, cfg, camera=None):
    """The Trajectory file as a :class:`vision.render.Motion` placed in the render config's
    lane; with ``camera``, slid along the lane so that the swim's middle passes it."""
    from sim.trajectory import Trajectory
    from vision.render import Motion
    from vision.render.scene import swim_offset_m

    tr = Trajectory.load(path)
    offset = swim_offset_m(pool, cfg.lane, tr.keypoints,
                           camera.position_m[0] if camera is not None else None)
    return Motion(tr.t, tr.box_names, tr.box_pos, tr.box_quat, tr.box_half_size,
                  tr.keypoint_names, tr.keypoints, offset)


def run_render(trajectory: Path, camera_path: Path, out: Path, *, camera_name: str | None = None,
               markers: bool = False, fps: float = 30.0, size: tuple[int, int] | None = None,
               at_camera: bool = False, config: Path | None = None, progress=None) -> dict:
    """Render ``trajectory`` through the camera to ``out`` and its sidecars; the summary
    (SUMMARY_KEYS). ``progress(done, total)`` after each frame."""
    from vision.calibration.pool import load_pool
    from vision.camera import load_camera, save_cameras
    from vision.keypoints import SKELETON
    from vision.markers import load_palette
    from vision.render import Renderer, load_render_config
    from vision.render.optics import scaled_camera
    from vision.tracking import Track2D
    from vision.video import Mp4Writer

    start = time.perf_counter()
    out = Path(out)
    if out.suffix.lower() != ".mp4":
        raise StrokelabError(f"--out {out}: the video is written as .mp4")
    if out.is_dir() or not out.parent.exists():
        raise StrokelabError(f"--out {out}: give a file name in an existing folder")
    if not (np.isfinite(fps) and 1 <= fps <= 240):
        raise StrokelabError(f"--fps {fps:g}: give a frame rate from 1 to 240")
    cfg = load_render_config(config)
    pool = load_pool(cfg.pool)
    camera = load_camera(camera_path, camera_name)
    camera = scaled_camera(camera, size)
    if camera.size[0] % 2 or camera.size[1] % 2:
        raise StrokelabError(f"a {camera.size[0]}x{camera.size[1]} px video: H.264 in yuv420p "
                             f"(what browsers play) needs an even width and height; give --size "
                             f"{camera.size[0] + camera.size[0] % 2}x"
                             f"{camera.size[1] + camera.size[1] % 2}")
    motion = motion_from_trajectory(trajectory, pool, cfg, camera if at_camera else None)
    times = np.arange(motion.t[0], motion.t[-1] + 1e-9, 1.0 / fps)
    truth_path, camera_out = sidecar_paths(out)
    palette = load_palette() if markers else None
    kps = np.full((len(times), len(SKELETON), 2), np.nan)
    vis = np.zeros((len(times), len(SKELETON)))
    render_s = 0.0
    with Renderer(camera, motion, pool, cfg, markers=palette) as r, \
            Mp4Writer(out, fps, camera.size) as video:
        if progress is not None:
            progress(0, len(times))
        for i, t in enumerate(times):
            t0 = time.perf_counter()
            frame = r.render(t)
            render_s += time.perf_counter() - t0
            video.write(frame.image)
            kps[i], vis[i] = frame.keypoints_px, frame.visible
            if progress is not None:
                progress(i + 1, len(times))
    if not vis.any():
        log.warning("no keypoint of the swim is visible from camera %s in any frame: the swim "
                    "passes outside its view (--at-camera slides it to where the camera looks)",
                    camera.name)
    truth = Track2D(times - times[0], kps, vis, SKELETON, source=out.name,
                    model="truth (rendered)", camera=camera.name)
    truth.save(truth_path)
    save_cameras(camera_out, [camera], comment=f"The camera {out.name} was rendered through "
                                               f"({camera.size[0]}x{camera.size[1]} px).")
    return {"frames": len(times), "fps": fps, "size": list(camera.size), "video": str(out),
            "truth": str(truth_path), "camera": str(camera_out),
            "visible_fraction": round(float(vis.mean()), 4),
            "offset_m": [round(float(v), 4) for v in motion.offset_m],
            "render_fps": round(len(times) / max(render_s, 1e-9), 1),
            "total_s": round(time.perf_counter() - start, 3)}


def run_render_board(board: Path, camera_path: Path, out: Path, *, views: int = 20,
                     camera_name: str | None = None, size: tuple[int, int] | None = None) -> dict:
    from vision.calibration.board import load_board
    from vision.camera import load_camera
    from vision.render.board import render_board_views
    from vision.render.optics import scaled_camera

    camera = scaled_camera(load_camera(camera_path, camera_name), size)
    rendered = render_board_views(load_board(board), camera, views, Path(out))
    return {"views": len(rendered), "folder": str(out), "size": list(camera.size)}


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
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Render a simulated swim as synthetic footage with ground truth, or board views."""
    with one_line_errors():
        if what == "board":
            if board is None:
                raise StrokelabError("render board: give the board with --board BOARD.yaml")
            s = run_render_board(board, camera, out, views=views, camera_name=camera_name,
                                 size=parse_size(size))
            typer.echo(json.dumps(s) if as_json else
                       f"wrote {s['views']} views of {board.name} and poses.json to {out}")
            return
        s = with_progress(f"rendering {Path(what).name}", lambda progress: run_render(
            Path(what), camera, out, camera_name=camera_name, markers=markers, fps=fps,
            size=parse_size(size), at_camera=at_camera, config=config, progress=progress),
            quiet=as_json)
    if as_json:
        typer.echo(json.dumps({k: s[k] for k in SUMMARY_KEYS}))
        return
    typer.echo(f"{s['frames']} frames {s['size'][0]}x{s['size'][1]} at {s['fps']:g} fps "
               f"({s['render_fps']:.0f} rendered per second), keypoints visible "
               f"{100 * s['visible_fraction']:.0f}% of the time; wrote {s['video']}, "
               f"{s['truth']}, {s['camera']}")
