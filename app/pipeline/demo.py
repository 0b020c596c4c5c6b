"""The demo (``strokelab demo``): the whole pipeline on synthetic footage of a swimmer with a
known technique fault, with its accuracy measured.

1. simulate ``distance_m`` of front crawl by a swimmer who swims with the head lifted 35 degrees
   (the shipped style edited: ``front_crawl_head_lifted.yaml``; a fault the deck camera sees: the
   shipped crawl rolls 45 degrees and pulls under its body, out of that camera's sight);
2. render it from the sample deck camera with coloured markers, the swim slid along its lane
   so that its middle passes the camera (``strokelab render``);
3. build the marker pose model (``strokelab model marker-pose``);
4. track the video with it (``strokelab track``);
5. compare the track with the render's ground truth on the keypoints visible in each frame:
   median and 95th-percentile pixel error;
6. compare the swimmer with the unmodified reference (``strokelab analyze``, into
   ``comparison/``) and check that the known fault comes first.

Every argument is checked before the first step, and a demo that fails or is interrupted
removes what it wrote (and its folder, if it made it).
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import numpy as np

from app.pipeline.outputs import output_folder
from common.errors import StrokelabError
from common.paths import sample_configs_dir
from common.progress import Progress, report

SUMMARY_KEYS = ("trajectory", "video", "truth", "camera", "model", "track", "frames",
                "visible_keypoints", "tracked_keypoints", "median_error_px", "p95_error_px",
                "faults", "fault_found", "report_html", "total_s")
STAGES = ("swim", "render", "model", "track", "check", "events", "placement", "compare",
          "reference video", "side by side", "overlay", "report")
FAULT = ("neck_flexion", -35.0, None)  # the demo swimmer's: joint, deg, key-poses (None: all)
FAULT_ANGLE, FAULT_WORDS = "head", "lifted"  # where the comparison must find it, in its words


def fault_text(fault: tuple[str, float, tuple[str, ...] | None] = FAULT) -> str:
    """A fault (joint, degrees added, key-poses or None for all; the demo's by default) in
    words: the edited joint, by how much, in which key-poses."""
    joint, delta_deg, key_poses = fault
    where = "every key-pose" if key_poses is None else f"the {' and '.join(key_poses)} key-poses"
    return f"{joint} {delta_deg:+g} deg in {where}"


def track_errors(track, truth) -> dict:
    """Pixel errors of ``track`` against ``truth`` (Track2Ds of the same video, frame for frame)
    over the keypoints the truth calls visible (score 1) and the track has: ``n`` visible,
    ``tracked``, ``median_px``, ``p95_px`` (None when none is tracked)."""
    if len(track) != len(truth):
        raise StrokelabError(f"the track has {len(track)} frames, the truth {len(truth)}")
    order = [track.names.index(n) for n in truth.names]
    kp = track.keypoints[:, order]
    visible = truth.scores > 0.5
    have = visible & np.isfinite(kp).all(axis=2)
    err = np.linalg.norm(kp - truth.keypoints, axis=2)[have]
    return {"n": int(visible.sum()), "tracked": int(have.sum()),
            "median_px": float(np.median(err)) if err.size else None,
            "p95_px": float(np.percentile(err, 95)) if err.size else None}


def run_demo(out_dir: Path, distance_m: float = 15.0, size: tuple[int, int] = (1280, 720),
             fps: float = 30.0, progress: Progress | None = None) -> dict:
    """Run the five steps into ``out_dir``; the summary (SUMMARY_KEYS). Reports the stages of
    STAGES, each in its own unit (the swim in simulated seconds, render and track in frames)."""
    from app.pipeline.analyze import analyze
    from app.pipeline.render import run_render, sidecar_paths, video_camera
    from app.pipeline.track import run_track
    from sim.swim import SwimConfig, simulate
    from vision.pose.marker_model import write_marker_model
    from vision.track2d import Track2D

    start = time.perf_counter()
    out_dir = Path(out_dir)
    camera_file = sample_configs_dir() / "cameras" / "deck.toml"
    video_camera(camera_file, size=size)  # a bad --size fails here, before the swim
    SwimConfig(style="front_crawl", distance_m=distance_m)  # and a bad distance
    with output_folder(out_dir, "demo") as written:
        style = out_dir / "front_crawl_head_lifted.yaml"
        traj = out_dir / "front_crawl.npz"
        video = out_dir / "front_crawl_deck.mp4"
        tracks = out_dir / "front_crawl_deck.tracks.json"
        model = out_dir / "marker_pose.onnx"
        comparison = out_dir / "comparison"
        written += [style, traj, video, *sidecar_paths(video), model,
                    model.with_suffix(".yaml"), tracks]
        _edited_style(style, *FAULT)
        simulate(SwimConfig(style=str(style), distance_m=distance_m),
                 progress=progress).save(traj)
        r = run_render(traj, camera_file, video, markers=True, fps=fps, size=size,
                       at_camera=True, progress=progress)
        report(progress, "model", 0, 1)
        write_marker_model(model)
        report(progress, "model", 1, 1)
        run_track(video, model, tracks, camera=Path(r["camera"]), progress=progress)
        report(progress, "check", 0, 1)
        err = track_errors(Track2D.load(tracks), Track2D.load(Path(r["truth"])))
        report(progress, "check", 1, 1)
        if comparison.exists():  # an earlier demo's: this one's replaces it
            shutil.rmtree(comparison)
        written.append(comparison)
        rep = analyze(video, "front_crawl", comparison, tracks=tracks, camera=Path(r["camera"]),
                      progress=progress)
    top = rep.faults[0] if rep.faults else None
    return {"trajectory": str(traj), "video": str(video), "truth": r["truth"],
            "camera": r["camera"], "model": str(model), "track": str(tracks),
            "frames": r["frames"], "visible_keypoints": err["n"],
            "tracked_keypoints": err["tracked"],
            "median_error_px": _round(err["median_px"], 3),
            "p95_error_px": _round(err["p95_px"], 3),
            "faults": [f.text for f in rep.faults],
            "fault_found": bool(top and top.joint == FAULT_ANGLE and FAULT_WORDS in top.text),
            "report_html": str(comparison / rep.outputs["report_html"]),
            "total_s": round(time.perf_counter() - start, 1)}


def _edited_style(out: Path, joint: str, delta_deg: float,
                  key_poses: tuple[str, ...] | None) -> None:
    """The shipped front crawl with ``joint``'s target changed by ``delta_deg`` in the
    key-poses of ``key_poses`` (None: all; the right arm mirrors the left's)."""
    import yaml

    from common.files import atomic_write_text
    from sim.style import style_path

    src = style_path("front_crawl")
    data = yaml.safe_load(src.read_text(encoding="utf-8"))
    for pose in data["key_poses"]:
        if key_poses is None or pose["phase"] in key_poses:
            pose["targets"][joint] = pose["targets"].get(joint, 0.0) + delta_deg
    header = (f"# The demo's swimmer: {src.name} with "
              f"{fault_text((joint, delta_deg, key_poses))} (written by strokelab demo).\n")
    atomic_write_text(out, header + yaml.safe_dump(data, sort_keys=False))


def _round(value: float | None, digits: int) -> float | None:
    return None if value is None else round(value, digits)
