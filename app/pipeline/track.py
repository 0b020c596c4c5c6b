"""Tracking (``strokelab track``): a swimmer's 2D joint track from a video and the user's ONNX
pose model.

Each frame is decoded (:mod:`vision.video`), the pose model runs on it with the previous frame's
swimmer box (padded) as its crop (the whole frame when there is none yet), and
:mod:`vision.tracking` keeps one swimmer, repairs left/right swaps, fills short gaps and
smooths; the Track2D is written as JSON. Printed: ``frames``, ``fps`` (the video's),
``keypoints`` (how many of the skeleton's keypoints the track has positions for),
``mean_score`` (over the points the model saw), ``gaps_filled``, ``swaps_repaired``,
``inference_ms_per_frame`` (onnxruntime's run alone) and ``total_s`` (the whole command).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from common.errors import StrokelabError
from common.files import check_writable
from common.progress import Progress, report

SUMMARY_KEYS = ("frames", "fps", "keypoints", "mean_score", "gaps_filled", "swaps_repaired",
                "inference_ms_per_frame", "total_s")


def run_track(video: Path, model: Path, out: Path, *, card: Path | None = None,
              camera: Path | None = None, camera_name: str | None = None,
              config: Path | None = None, progress: Progress | None = None) -> dict:
    """Track the swimmer of ``video`` and write ``out``; returns the summary (SUMMARY_KEYS).
    Reports stage ``"track"`` in frames (total None when the video does not say how many
    frames it has)."""
    from vision.camera import load_camera
    from vision.keypoints import SKELETON
    from vision.pose import load_model
    from vision.tracking import SwimmerTracker, TrackingConfig
    from vision.video import open_video

    start = time.perf_counter()
    check_writable(out, suffix=".json", example="tracks.json")
    cfg = TrackingConfig.load(config)
    reader = open_video(video, prefetch=2)  # decode the next frames while the model runs
    try:
        info = reader.info
        cam = None
        if camera is not None:
            cam = load_camera(camera, camera_name)
            if tuple(int(v) for v in cam.size) != info.size:
                raise StrokelabError(
                    f"--camera {camera}: camera {cam.name!r} is calibrated for "
                    f"{cam.size[0]}x{cam.size[1]} px but {video} is {info.size[0]}x"
                    f"{info.size[1]} px; calibrate the camera at the video's resolution")
        pose = load_model(model, card)
        report(progress, "track", 0, info.frame_count or None)
        tracker = SwimmerTracker(SKELETON, cfg, image_size=info.size)
        infer_ms: list[float] = []
        for frame in reader:
            people = pose(frame, box=tracker.box())  # the adapter converts only its crop
            infer_ms.append(float(pose.timings_ms.get("infer", 0.0)))
            tracker.add(frame.t_s, people)
            report(progress, "track", frame.index + 1, info.frame_count or None)
    finally:
        reader.close()
    track, rep = tracker.finish(str(video), pose.name, cam.name if cam is not None else None)
    if rep.frames_seen == 0:
        raise StrokelabError(f"{video}: the pose model {pose.name} found no person in any of "
                             f"the {rep.frames} frames; check that the model card (--card) "
                             f"describes the model, and that the swimmer is in view")
    track.save(out)
    seen = np.isfinite(track.keypoints).all(axis=2)
    return {"frames": rep.frames, "fps": round(info.fps, 3),
            "keypoints": int(seen.any(axis=0).sum()), "mean_score": round(rep.mean_score, 4),
            "gaps_filled": rep.gaps_filled, "swaps_repaired": rep.swaps_repaired,
            "inference_ms_per_frame": round(float(np.mean(infer_ms)), 3),
            "total_s": round(time.perf_counter() - start, 3)}


