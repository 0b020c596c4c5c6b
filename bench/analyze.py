"""Cost of the comparison (app.pipeline.analyze) on a 60 s 1280x720 clip: the analysis stages
as a ratio to the clip's duration, each stage's share, and the videos' writing speed
(``make bench``).

The clip. A fixed camera beside a 50 m pool sees a swimmer for a few seconds (the deck camera
sees about 7 m of the lane; a 60 s crawl covers about 80 m), so the clip is a swim in a flume:
the front crawl simulated for ``--seconds`` (60) in a 200 m pool (a water config written to a
temporary folder), its steady forward progress then taken out of the trajectory but for a creep
of ``--creep`` (0.05 m/s, so that the heading stays defined; the intra-cycle surges and every
limb's motion are the simulation's), rendered through the sample deck camera at 1280x720 and
30 fps with at_camera (app.pipeline.render.run_render, not timed). The observed track is the
render's truth (every keypoint projected exactly; scores 1 where seen, 0 where hidden or out of
frame), given as ``tracks``: pose inference is excluded. Speed and stroke length come out as the
creep, not a pool swimmer's; everything else is a swimmer in view for the whole minute.

Timed: ``analyze(video, "front_crawl", out, tracks=..., camera=...)``, videos on, with an empty
reference cache (``STROKELAB_CACHE`` in a temporary folder) on the first run, so the reference is
simulated ('swim', listed apart: a cached reference skips it); later runs find it cached. Each
stage from the progress callback's stage changes (app.pipeline.analyze STAGES); the three videos
and the key frames by wrapping app.report.video's functions for the run (start to the encoder's
flush); 'inputs' until the first stage (loading and checking them); 'other' the rest (the
per-frame table, frames.csv and errors.csv). Importing analyze's modules (torch, kornia) is done
before and not counted.
The analysis is everything but the videos; its ratio to the clip's duration with and without
'swim'. Best of ``--repeats`` per stage ('swim' from the first run). Targets (issue 10): the
analysis <= 1.0 x the clip's duration; each video >= 15 fps. Writes
``bench/results/analyze.json``.

    python bench/analyze.py [--seconds 60] [--creep 0.05] [--repeats 2]
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from record import write_results
from steal import StealMeter

from common.paths import sample_configs_dir

RESULTS = Path(__file__).resolve().parent / "results" / "analyze.json"
TARGET_RATIO = 1.0
TARGET_FPS = 15.0
SIZE = (1280, 720)
FPS = 30.0
CAMERA = sample_configs_dir() / "cameras" / "deck.toml"
POOL_M = 200.0
ANALYSIS = ("events", "placement", "compare", "report")
IMPORTS = ("app.pipeline.analyze", "app.analysis.angles", "app.analysis.compare",
           "app.analysis.placement", "app.analysis.view", "app.report.html", "app.report.video",
           "app.report.report", "app.report.tables", "sim.swim")
VIDEOS = {"reference video": "render_reference_video", "side by side": "side_by_side_video",
          "overlay": "overlay_video"}


def make_clip(folder: Path, seconds: float, creep: float) -> dict:
    """The flume clip (module docstring): observed.mp4, its truth track and camera."""
    from app.pipeline.render import run_render
    from sim.swim import SwimConfig, simulate

    water = yaml.safe_load((sample_configs_dir() / "water.yaml").read_text())
    water["pool"]["length_m"] = POOL_M
    (folder / "water.yaml").write_text(yaml.safe_dump(water, sort_keys=False))
    tr = simulate(SwimConfig(style="front_crawl", seconds=seconds, water=folder / "water.yaml"))
    stop = tr.metadata.get("summary", {}).get("stop_reason")
    ih = [tr.keypoint_names.index(n) for n in ("l_hip", "r_hip")]
    hip_x = tr.keypoints[:, ih, 0].mean(axis=1)
    speed = float(np.polyfit(tr.t, hip_x, 1)[0])
    shift = (speed - creep) * (tr.t - tr.t[0])
    bp, kp = tr.box_pos.copy(), tr.keypoints.copy()
    bp[..., 0] -= shift[:, None]
    kp[..., 0] -= shift[:, None]
    dataclasses.replace(tr, box_pos=bp, keypoints=kp).save(folder / "flume.npz")
    r = run_render(folder / "flume.npz", CAMERA, folder / "observed.mp4", size=SIZE, fps=FPS,
                   at_camera=True)
    return {"video": folder / "observed.mp4", "tracks": Path(r["truth"]),
            "camera": Path(r["camera"]), "frames": r["frames"],
            "duration_s": r["frames"] / FPS, "swim_speed_mps": speed, "stop_reason": stop,
            "visible_fraction": r["visible_fraction"], "render_fps": r["render_fps"]}


class StageClock:
    """Wall time per stage from ``progress(stage, done, total)``: the time from one callback to
    the next goes to the earlier one's stage unless that was its last step (done == total);
    then to the later one's if it continues a stage (done > 0: the events around the nested
    'swim'), else to no stage. Video writers and key frames are timed by wrappers."""

    def __init__(self) -> None:
        self.calls: list[tuple[float, str, float, float | None]] = []
        self.wrapped: dict[str, float] = {}

    def __call__(self, stage: str, done: float, total: float | None) -> None:
        self.calls.append((time.perf_counter(), stage, done, total))

    def wrap(self, name: str, fn):
        def timed(*a, **k):
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                self.wrapped[name] = self.wrapped.get(name, 0.0) + time.perf_counter() - t0
        return timed

    def stages(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for (t0, s0, d0, n0), (t1, s1, d1, _) in zip(self.calls, self.calls[1:], strict=False):
            if s0 in VIDEOS or s1 in VIDEOS:
                continue  # the wrappers time the videos
            final = n0 is not None and d0 >= n0
            owner = s0 if not final else (s1 if d1 > 0 else None)
            if owner is not None:
                out[owner] = out.get(owner, 0.0) + t1 - t0
        return out


def run_once(clip: dict, out: Path) -> tuple[dict[str, float], float, object]:
    """One analyze run: (seconds per stage, total seconds, the report)."""
    from app.pipeline.analyze import analyze
    from app.report import video as rv

    clock = StageClock()
    saved = {f: getattr(rv, f) for f in (*VIDEOS.values(), "key_frames")}
    for stage, f in VIDEOS.items():
        setattr(rv, f, clock.wrap(stage, saved[f]))
    rv.key_frames = clock.wrap("key frames", saved["key_frames"])
    try:
        t0 = time.perf_counter()
        rep = analyze(clip["video"], "front_crawl", out, tracks=clip["tracks"],
                      camera=clip["camera"], progress=clock)
        total = time.perf_counter() - t0
    finally:
        for f, fn in saved.items():
            setattr(rv, f, fn)
    stages = clock.stages()
    stages.update(clock.wrapped)
    stages["inputs"] = clock.calls[0][0] - t0  # loading and checking them, before 'events'
    named = sum(v for k, v in stages.items())
    stages["other"] = total - named
    return stages, total, rep


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="the clip's length")
    ap.add_argument("--creep", type=float, default=0.05,
                    help="m/s of forward progress left in the flume swim")
    ap.add_argument("--repeats", type=int, default=2, help="best of this many runs per stage")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="strokelab_bench_") as tmp:
        d = Path(tmp)
        os.environ["STROKELAB_CACHE"] = str(d / "cache")  # the first run simulates 'swim'
        t0 = time.perf_counter()
        clip = make_clip(d, args.seconds, args.creep)
        make_s = time.perf_counter() - t0
        T, dur = clip["frames"], clip["duration_s"]
        t0 = time.perf_counter()
        for m in IMPORTS:  # what analyze imports lazily, once per process: not counted
            importlib.import_module(m)
        import_s = time.perf_counter() - t0
        runs = []
        with StealMeter() as meter:
            for i in range(args.repeats):
                runs.append(run_once(clip, d / f"out{i}"))
        rep = runs[-1][2]
    keys = ("swim", "inputs", *ANALYSIS, "key frames", "other", *VIDEOS)
    best = {k: min(r[0].get(k, np.inf) for r in runs) for k in keys}
    best["swim"] = runs[0][0].get("swim", 0.0)  # cached in later runs
    analysis = {k: best[k] for k in ("swim", "inputs", *ANALYSIS, "key frames", "other")}
    total = sum(analysis.values())
    no_swim = total - best["swim"]
    ratio, ratio_cached = total / dur, no_swim / dur
    videos = [{"video": k, "s": best[k], "fps": T / best[k]} for k in VIDEOS]
    slowest = min(v["fps"] for v in videos)
    ratio_met, fps_met = ratio <= TARGET_RATIO, slowest >= TARGET_FPS
    print(f"strokelab analyze bench: a {dur:g} s {SIZE[0]}x{SIZE[1]} {FPS:g} fps clip ({T} "
          f"frames): the front crawl simulated {args.seconds:g} s in a {POOL_M:g} m pool, its "
          f"progress taken out but {args.creep:g} m/s (a flume), through the deck camera; "
          f"tracks = the render's truth (no pose inference); best of {args.repeats}, "
          f"{os.cpu_count()} cores")
    seen = 100 * clip["visible_fraction"]
    print(f"(the clip: made in {make_s:.0f} s, keypoints visible in {seen:.0f}% "
          f"of frame x keypoint, the swim's own speed {clip['swim_speed_mps']:.2f} m/s, "
          f"stopped by {clip['stop_reason']}; found {rep.metrics['cycles']} cycles at "
          f"{rep.metrics['stroke_rate_cpm']} /min, {len(rep.faults)} faults)")
    for f in rep.faults:  # the swimmer is the reference's own style: each is worth a look
        print(f"  fault: {f.text}")
    print(f"{'analysis stage':26} {'s':>7} {'x clip':>7} {'share':>6}")
    for k, v in analysis.items():
        note = "  (the reference simulated; cached runs skip it)" if k == "swim" else ""
        print(f"{k:26} {v:7.2f} {v / dur:7.3f} {100 * v / total:5.1f}%{note}")
    print(f"{'analysis':26} {total:7.2f} {ratio:7.3f}   target <= {TARGET_RATIO:g}: "
          f"{'met' if ratio_met else 'NOT met'}")
    print(f"{'analysis, reference cached':26} {no_swim:7.2f} {ratio_cached:7.3f}")
    print(f"{'video':26} {'s':>7} {'fps':>7}")
    for v in videos:
        print(f"{v['video']:26} {v['s']:7.2f} {v['fps']:7.1f}")
    print(f"slowest video: {slowest:.1f} fps, target >= {TARGET_FPS:g} at "
          f"{SIZE[0]}x{SIZE[1]}: {'met' if fps_met else 'NOT met'} (the side by side is "
          f"written at its own layout size from the {SIZE[0]}x{SIZE[1]} input)")
    print(f"(not counted: importing analyze's modules (torch, kornia...) once per process, "
          f"{import_s:.1f} s; 'other' is the per-frame table, frames.csv, errors.csv and the "
          f"steps between stages)")
    print(meter.line())
    write_results(
        RESULTS, f"python bench/analyze.py --seconds {args.seconds:g} --creep {args.creep:g} "
                 f"--repeats {args.repeats}",
        clip={"duration_s": dur, "frames": T, "size": list(SIZE), "fps": FPS,
                 "what": f"front crawl simulated {args.seconds:g} s in a {POOL_M:g} m pool, "
                         f"forward progress removed but {args.creep:g} m/s (a flume), "
                         "rendered through sample camera deck at_camera; tracks = the render's "
                         "truth track",
                 "swim_speed_mps": clip["swim_speed_mps"], "stop_reason": clip["stop_reason"],
                 "visible_fraction": clip["visible_fraction"]},
        found={"cycles": rep.metrics["cycles"], "stroke_rate_cpm":
                  rep.metrics["stroke_rate_cpm"], "faults": len(rep.faults),
                  "fault_texts": [f.text for f in rep.faults]},
        analysis_s=analysis, analysis_total_s=total, analysis_ratio=ratio,
        analysis_ratio_reference_cached=ratio_cached,
        analysis_share={k: v / total for k, v in analysis.items()},
        videos=videos, imports_s_not_counted=import_s, runs_total_s=[r[1] for r in runs],
        target_ratio=TARGET_RATIO, target_fps_1280x720=TARGET_FPS,
        ratio_target_met=ratio_met, fps_target_met=fps_met,
        cpu_steal_fraction=meter.fraction)


if __name__ == "__main__":
    main()
