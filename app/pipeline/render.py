"""Rendering (``strokelab render``): a simulated swim as synthetic footage with exact ground
truth, or calibration-board views.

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

import logging
import time
from pathlib import Path

import numpy as np

from common.errors import StrokelabError
from common.files import check_writable
from common.progress import Progress, report

log = logging.getLogger(__name__)

SUMMARY_KEYS = ("frames", "fps", "size", "video", "truth", "camera", "visible_fraction",
                "offset_m", "render_fps", "total_s")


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


def video_camera(camera_path: Path, camera_name: str | None = None,
                 size: tuple[int, int] | None = None):
    """The camera a video is rendered through: loaded, scaled to ``size`` (default: its own)
    and checked for what the renderer and the MP4 writer can take, before any work."""
    from vision.camera import load_camera
    from vision.render import check_size
    from vision.render.optics import scaled_camera

    camera = load_camera(camera_path, camera_name)
    check_size(size, camera)  # within the GL framebuffer and the memory budget
    camera = scaled_camera(camera, size)
    w, h = (int(v) for v in camera.size)
    if w % 2 or h % 2:
        raise StrokelabError(f"a {w}x{h} px video: H.264 in yuv420p (what browsers play) needs "
                             f"an even width and height; give --size {w + w % 2}x{h + h % 2}")
    return camera


def run_render(trajectory: Path, camera_path: Path, out: Path, *, camera_name: str | None = None,
               markers: bool = False, fps: float = 30.0, size: tuple[int, int] | None = None,
               at_camera: bool = False, config: Path | None = None,
               progress: Progress | None = None) -> dict:
    """Render ``trajectory`` through the camera to ``out`` and its sidecars; the summary
    (SUMMARY_KEYS). Reports stage ``"render"`` in frames."""
    from vision.camera import save_cameras
    from vision.keypoints import SKELETON
    from vision.markers import load_palette
    from vision.pool import load_pool
    from vision.render import Renderer, load_render_config
    from vision.track2d import Track2D
    from vision.video import Mp4Writer

    start = time.perf_counter()
    out = check_writable(Path(out), suffix=".mp4", example="video.mp4")
    if not (np.isfinite(fps) and 1 <= fps <= 240):
        raise StrokelabError(f"--fps {fps:g}: give a frame rate from 1 to 240")
    cfg = load_render_config(config)
    pool = load_pool(cfg.pool)
    camera = video_camera(camera_path, camera_name, size)
    motion = motion_from_trajectory(trajectory, pool, cfg, camera if at_camera else None)
    times = np.arange(motion.t[0], motion.t[-1] + 1e-9, 1.0 / fps)
    truth_path, camera_out = sidecar_paths(out)
    palette = load_palette() if markers else None
    kps = np.full((len(times), len(SKELETON), 2), np.nan)
    vis = np.zeros((len(times), len(SKELETON)))
    render_s = 0.0
    with Renderer(camera, motion, pool, cfg, markers=palette) as r, \
            Mp4Writer(out, fps, camera.size) as video:
        report(progress, "render", 0, len(times))
        for i, t in enumerate(times):
            t0 = time.perf_counter()
            frame = r.render(t)
            render_s += time.perf_counter() - t0
            video.write(frame.image)
            kps[i], vis[i] = frame.keypoints_px, frame.visible
            report(progress, "render", i + 1, len(times))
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


