"""``strokelab demo``: the whole pipeline on synthetic footage, with its accuracy measured.

1. simulate ``--distance`` m of front crawl (``strokelab simulate``);
2. render it from the sample underwater side-window camera with coloured markers, the swim
   slid along its lane so that its middle passes the camera (``strokelab render``);
3. build the marker pose model (``strokelab model marker-pose``);
4. track the video with it (``strokelab track``);
5. compare the track with the render's ground truth on the keypoints visible in each frame:
   median and 95th-percentile pixel error.

Prints where each file is. Everything goes to ``--out`` (default ``out/demo``).
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from app.progress import one_line_errors
from common.errors import StrokelabError
from common.paths import sample_configs_dir

SUMMARY_KEYS = ("trajectory", "video", "truth", "camera", "model", "track", "frames",
                "visible_keypoints", "tracked_keypoints", "median_error_px", "p95_error_px",
                "total_s")


def track_errors(track, truth) -> dict:
    """Pixel errors of ``track`` against ``truth`` (Track2Ds of the same video, frame for frame)
    over the keypoints the truth calls visible (score 1) and the track has: ``n`` visible,
    ``tracked``, ``median_px``, ``p95_px`` (NaN when none)."""
    if len(track) != len(truth):
        raise StrokelabError(f"the track has {len(track)} frames, the truth {len(truth)}")
    order = [track.names.index(n) for n in truth.names]
    kp = track.keypoints[:, order]
    visible = truth.scores > 0.5
    have = visible & np.isfinite(kp).all(axis=2)
    err = np.linalg.norm(kp - truth.keypoints, axis=2)[have]
    return {"n": int(visible.sum()), "tracked": int(have.sum()),
            "median_px": float(np.median(err)) if err.size else float("nan"),
            "p95_px": float(np.percentile(err, 95)) if err.size else float("nan")}


def run_demo(out_dir: Path, distance_m: float = 15.0, size: tuple[int, int] = (1280, 720),
             fps: float = 30.0, log=lambda msg: None) -> dict:
    """Run the five steps into ``out_dir``; the summary (SUMMARY_KEYS)."""
    from app.cli_render import run_render
    from app.cli_track import run_track
    from sim.swim import SwimConfig, simulate
    from vision.pose.marker_model import write_marker_model
    from vision.tracking import Track2D

    start = time.perf_counter()
    out_dir = Path(out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise StrokelabError(f"--out {out_dir}: cannot create the folder ({e.strerror or e})"
                             ) from None
    traj = out_dir / "front_crawl.npz"
    log(f"simulating {distance_m:g} m of front crawl")
    simulate(SwimConfig(style="front_crawl", distance_m=distance_m)).save(traj)
    video = out_dir / "front_crawl_side_window.mp4"
    log("rendering it from the underwater side window, with markers")
    r = run_render(traj, sample_configs_dir() / "cameras" / "side_window.toml", video,
                   markers=True, fps=fps, size=size, at_camera=True)
    model, _card = write_marker_model(out_dir / "marker_pose.onnx")
    tracks = out_dir / "front_crawl_side_window.tracks.json"
    log("tracking it with the marker pose model")
    run_track(video, model, tracks, camera=Path(r["camera"]))
    err = track_errors(Track2D.load(tracks), Track2D.load(Path(r["truth"])))
    return {"trajectory": str(traj), "video": str(video), "truth": r["truth"],
            "camera": r["camera"], "model": str(model), "track": str(tracks),
            "frames": r["frames"], "visible_keypoints": err["n"],
            "tracked_keypoints": err["tracked"],
            "median_error_px": round(err["median_px"], 3),
            "p95_error_px": round(err["p95_px"], 3),
            "total_s": round(time.perf_counter() - start, 1)}


def demo(
    out: Annotated[Path, typer.Option("--out", help="Folder for everything it writes.")]
    = Path("out/demo"),
    distance: Annotated[float, typer.Option("--distance", min=1.0,
                                            help="Metres of front crawl.")] = 15.0,
    size: Annotated[str, typer.Option("--size", help="WIDTHxHEIGHT of the video.")]
    = "1280x720",
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Simulate, render, track and check: the whole pipeline on synthetic footage."""
    from app.cli_render import parse_size

    with one_line_errors():
        s = run_demo(out, distance, parse_size(size),
                     log=(lambda m: None) if as_json else (lambda m: typer.echo(f"... {m}")))
    if as_json:
        typer.echo(json.dumps({k: s[k] for k in SUMMARY_KEYS}))
        return
    for key, label in (("trajectory", "trajectory"), ("video", "video"),
                       ("truth", "ground truth"), ("camera", "camera"),
                       ("model", "marker pose model"), ("track", "2D track")):
        typer.echo(f"{label:18} {s[key]}")
    typer.echo(f"tracked {s['tracked_keypoints']} of {s['visible_keypoints']} visible keypoints "
               f"over {s['frames']} frames: median error {s['median_error_px']:.2f} px, "
               f"95th percentile {s['p95_error_px']:.2f} px ({s['total_s']:.0f} s in all)")
