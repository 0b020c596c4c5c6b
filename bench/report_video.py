"""Speed of the comparison's videos (app/report/video.py): frames per second of the
side-by-side, the overlay and the reference render at 1280x720 (``make bench``).

A ``--seconds`` (10) front-crawl swim (sim.simulate) rendered through the sample side-window
camera at 1280x720 and 30 fps is the observed video (app.pipeline.render.run_render, not
timed); its truth track is the observed skeleton and, shifted, the reference's; angles from
app.analysis.angles; the reference is the same swim placed and time-warped onto the observed
frames. Timed end to end, as the comparison runs them: decoding (prefetch threads), scaling,
drawing, and H.264 encoding in the ffmpeg child, all on the machine's cores (2 here); the
output files are written for real. Best of ``--repeats``. Target: >= 15 fps at 1280x720 for
every one of the three (issue 10). Writes ``bench/results/report_video.json``.

    python bench/report_video.py [--seconds 10] [--repeats 2]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import tempfile
import time
from pathlib import Path

import numpy as np
from record import write_results
from steal import StealMeter

from app.analysis.angles import joint_angles, swimmer_frame
from app.analysis.config import AnalysisConfig
from app.pipeline.render import run_render
from app.report.frames import FrameTable
from app.report.video import (
    overlay_video,
    render_reference_video,
    side_by_side_layout,
    side_by_side_video,
)
from common.paths import sample_configs_dir
from sim.swim import SwimConfig, simulate
from vision.camera import load_camera
from vision.track2d import Track2D

RESULTS = Path(__file__).resolve().parent / "results" / "report_video.json"
TARGET_FPS = 15.0
SIZE = (1280, 720)
FPS = 30.0


def footage(folder: Path, seconds: float):
    """(observed.mp4, placed reference Trajectory, camera, FrameTable)."""
    tr = simulate(SwimConfig(style="front_crawl", seconds=seconds))
    tr.save(folder / "crawl.npz")
    s = run_render(folder / "crawl.npz", sample_configs_dir() / "cameras" / "side_window.toml",
                   folder / "observed.mp4", size=SIZE, fps=FPS, at_camera=True)
    truth = Track2D.load(folder / "observed.truth.json")
    camera = load_camera(folder / "observed.camera.toml")
    T = len(truth.t)
    # each observed frame takes the reference sample nearest its time
    idx = np.clip(np.rint(truth.t / (tr.t[1] - tr.t[0])).astype(int), 0, len(tr.t) - 1)
    off = np.array(s["offset_m"])
    placed = dataclasses.replace(
        tr, t=truth.t, box_pos=tr.box_pos[idx] + off, box_quat=tr.box_quat[idx],
        keypoints=tr.keypoints[idx] + off, joint_angles=tr.joint_angles[idx],
        key_pose=tr.key_pose[idx], cycle=tr.cycle[idx], torso_density=tr.torso_density[idx])
    cfg = AnalysisConfig.load()
    names = truth.names
    obs_px, ref_px = truth.keypoints, truth.keypoints + np.array([30.0, -20.0])
    observed = joint_angles(swimmer_frame(obs_px, names), names, cfg)
    reference = {k: v - 15.0 for k, v in observed.items()}  # amber and red joints
    phase = [tr.phase_names[k] for k in tr.key_pose[idx]]
    table = FrameTable(frame=np.arange(T), t=truth.t, cycle=tr.cycle[idx], phase=phase,
                       phase_fraction=np.full(T, 0.5), r_phase=phase[T // 4:] + phase[:T // 4],
                       r_phase_fraction=np.full(T, 0.5), ref_t=tr.t[idx], ref_frame=idx,
                       observed=observed, reference=reference, names=names, obs_px=obs_px,
                       ref_px=ref_px, obs_score=truth.scores)
    return folder / "observed.mp4", placed, camera, table


def best_fps(run, frames: int, repeats: int) -> float:
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - t0)
    return frames / best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        observed, placed, camera, table = footage(d, args.seconds)
        T = len(table)
        (pw, ph), band = side_by_side_layout(SIZE)
        print(f"strokelab report video bench: {T} frames ({args.seconds:g} s at {FPS:g} fps), "
              f"{SIZE[0]}x{SIZE[1]} input, best of {args.repeats}, {os.cpu_count()} cores")
        with StealMeter() as meter:
            rows = [
                {"video": "reference", "size": list(SIZE), "fps": best_fps(
                    lambda: render_reference_video(placed, camera, d / "reference.mp4", FPS),
                    T, args.repeats)},
                {"video": "side_by_side", "size": [2 * pw, ph + band], "fps": best_fps(
                    lambda: side_by_side_video(observed, d / "reference.mp4", table,
                                               d / "side_by_side.mp4"), T, args.repeats)},
                {"video": "overlay", "size": list(SIZE), "fps": best_fps(
                    lambda: overlay_video(observed, table, d / "overlay.mp4"), T,
                    args.repeats)},
            ]
    print(f"{'video':14} {'output':>10} {'fps':>7}")
    for r in rows:
        r["ms_per_frame"] = 1e3 / r["fps"]
        print(f"{r['video']:14} {r['size'][0]:>5}x{r['size'][1]:<4} {r['fps']:7.1f}")
    slowest = min(r["fps"] for r in rows)
    met = slowest >= TARGET_FPS
    print(f"slowest of the three videos: {slowest:.1f} fps, target >= {TARGET_FPS:g}: "
          f"{'met' if met else 'NOT met'}")
    print(meter.line())
    write_results(RESULTS, f"python bench/report_video.py --seconds {args.seconds:g} "
                           f"--repeats {args.repeats}",
                  frames=T, input_size=list(SIZE), input_fps=FPS,
                  cpu_steal_fraction=meter.fraction, rows=rows, target_fps_1280x720=TARGET_FPS,
                  target_met=met)


if __name__ == "__main__":
    main()
