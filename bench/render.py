"""Rendering speed: frames per second of vision.render at 640x480 and 1280x720 (``make bench``).

A 4 s front-crawl swim (sim.simulate) placed in lane 1 and slid to pass the camera, rendered
through the sample cameras (underwater side window; deck camera in air, whose refraction moves
every underwater vertex each frame) with and without markers. Timed per frame: posing the
swimmer, rendering (pyrender FLAT on EGL, llvmpipe), reading the framebuffer, the water's
shading, the lens remap and the truth's depth test; not the MP4 encoding (a separate ffmpeg
process, which on two cores competes with rendering: ``strokelab render`` reports its own
rate). Best of ``--repeats`` passes over ``--frames`` frames. Target: >= 20 fps at 1280x720.
Writes ``bench/results/render.json``.

    python bench/render.py [--frames 60] [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np
from record import write_results
from steal import StealMeter

from common.paths import sample_configs_dir
from sim.swim import SwimConfig, simulate
from vision.camera import load_camera
from vision.markers import load_palette
from vision.pool import load_pool
from vision.render import Motion, Renderer, load_render_config
from vision.render.scene import swim_offset_m

RESULTS = Path(__file__).resolve().parent / "results" / "render.json"
TARGET_FPS = 20.0
SIZES = ((640, 480), (1280, 720))


def measure(tr, name: str, pool, cfg, palette, size: tuple[int, int], args) -> dict:
    """Best-of-repeats frames per second of one camera, marker setting and size."""
    camera = load_camera(sample_configs_dir() / "cameras" / f"{name}.toml")
    offset = swim_offset_m(pool, cfg.lane, tr.keypoints, camera.position_m[0])
    motion = Motion(tr.t, tr.box_names, tr.box_pos, tr.box_quat, tr.box_half_size,
                    tr.keypoint_names, tr.keypoints, offset)
    times = np.linspace(0.5, 3.5, args.frames)
    with Renderer(camera, motion, pool, cfg, size=size, markers=palette) as r:
        r.render(times[0])  # warm: GL buffers, numba kernels
        best = np.inf
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            for t in times:
                r.render(t)
            best = min(best, time.perf_counter() - t0)
    fps = args.frames / best
    print(f"{name:12} {'yes' if palette else 'no':>7} {size[0]:>4}x{size[1]:<4} {fps:7.1f}")
    return {"camera": name, "markers": palette is not None, "size": list(size), "fps": fps,
            "ms_per_frame": 1e3 / fps}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    tr = simulate(SwimConfig(style="front_crawl", seconds=4.0))
    cfg = load_render_config()
    pool = load_pool(cfg.pool)
    palette = load_palette()
    print(f"strokelab render bench: frames per second, best of {args.repeats} x {args.frames} "
          f"frames, {os.cpu_count()} cores, multisample {cfg.multisample}")
    print(f"{'camera':12} {'markers':>7} {'size':>9} {'fps':>7}")
    with StealMeter() as meter:
        rows = [measure(tr, name, pool, cfg, palette if markers else None, size, args)
                for name in ("side_window", "deck") for markers in (False, True)
                for size in SIZES]
    hd = [r["fps"] for r in rows if r["size"] == [1280, 720]]
    met = min(hd) >= TARGET_FPS
    print(f"slowest at 1280x720: {min(hd):.1f} fps, target >= {TARGET_FPS:g}: "
          f"{'met' if met else 'NOT met'}")
    print(meter.line())
    write_results(RESULTS,
                  f"python bench/render.py --frames {args.frames} --repeats {args.repeats}",
                  multisample=cfg.multisample, cpu_steal_fraction=meter.fraction, rows=rows,
                  target_fps_1280x720=TARGET_FPS, target_met=met)


if __name__ == "__main__":
    main()
