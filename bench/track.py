"""Cost of the tracking pipeline per 1080p frame, without the model's inference (``make bench``).

Stages, each timed per frame:

- ``decode``: reading a generated 1920x1080 H.264 MP4 (written by vision.video: moving shapes on
  a textured background) with vision.video's reader, frames kept in the decoder's YUV 4:2:0;
- ``pose preprocess`` and ``pose decode``: a pose adapter's own work around onnxruntime (the
  affine crop of the YUV planes and its conversion to BGR, normalisation and layout of the
  input; the heatmap peak search and the mapping back to the frame), read from
  ``PoseModel.timings_ms`` with a tiny heatmap ONNX model built with onnx.helper (input
  256x192, 17 maps of 64x48) whose inference is excluded;
- ``tracking``: selection among two people, swap repair, gap filling and Butterworth smoothing
  (vision.tracking.build_track) of noisy synthetic 18-keypoint detections.

Target: the sum <= 5 ms per frame. Prints a table, writes ``bench/results/track.json``.

    python bench/track.py [--frames 90] [--track-frames 3000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np
import onnx
from record import write_results
from steal import StealMeter

from vision.keypoints import SKELETON
from vision.person import PersonPose
from vision.pose import load_model
from vision.pose.synthetic import brightness_heatmap_model
from vision.tracking import TrackingConfig, build_track
from vision.video import open_video, write_video

RESULTS = Path(__file__).resolve().parent / "results" / "track.json"
TARGET_MS = 5.0
W, H, FPS = 1920, 1080, 30.0


def make_video(path: Path, frames: int) -> None:
    """A 1080p H.264 clip: a smooth textured background and a moving bright ellipse."""
    rng = np.random.default_rng(0)
    base = cv2.resize(rng.integers(0, 255, (H // 16, W // 16, 3), dtype=np.uint8), (W, H),
                      interpolation=cv2.INTER_CUBIC)

    def frame(i: int) -> np.ndarray:
        img = np.roll(base, 3 * i, axis=1)
        cv2.ellipse(img, (300 + 12 * i, 540), (220, 60), 0, 0, 360, (240, 240, 240), -1)
        return img

    write_video(path, (frame(i) for i in range(frames)), FPS)


def time_decode(path: Path, repeats: int) -> dict[str, float]:
    """Best of ``repeats``, milliseconds per frame once the video is open: reading the clip with
    vision.video (frames kept in YUV), the same plus converting every whole frame to BGR
    (``frame.image``, which the pipeline does not need), and OpenCV's ``VideoCapture.read``
    (decode and BGR) for reference; the one-time cost of opening the file (FFmpeg probes the
    stream and decodes the first frame) in ms; and the frame count."""
    best = {"read": np.inf, "read_bgr": np.inf, "opencv_read_bgr": np.inf, "open_ms": np.inf}
    n = 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        reader = open_video(path)
        best["open_ms"] = min(best["open_ms"], 1e3 * (time.perf_counter() - t0))
        t0 = time.perf_counter()
        n = sum(1 for _ in reader)
        best["read"] = min(best["read"], 1e3 * (time.perf_counter() - t0) / n)
        reader = open_video(path)
        t0 = time.perf_counter()
        for f in reader:
            f.image  # noqa: B018 (the conversion is the point)
        best["read_bgr"] = min(best["read_bgr"], 1e3 * (time.perf_counter() - t0) / n)
        cap = cv2.VideoCapture(str(path), cv2.CAP_FFMPEG)
        cap.read()  # the first frame, as open_video decodes it on opening
        t0 = time.perf_counter()
        got = 1
        while cap.read()[0]:
            got += 1
        best["opencv_read_bgr"] = min(best["opencv_read_bgr"],
                                      1e3 * (time.perf_counter() - t0) / max(got, 1))
        cap.release()
    return {**best, "frames": n}


def time_pose(path: Path, folder: Path) -> dict[str, float]:
    """Median preprocess and decode milliseconds of the heatmap adapter on the clip's frames."""
    model_path = folder / "bench_heatmap.onnx"
    onnx.save(brightness_heatmap_model((192, 256), name="bench_heatmap"), model_path)
    model = load_model(model_path)
    pre, dec, infer = [], [], []
    box = (150.0, 380.0, 950.0, 700.0)
    for f in open_video(path):
        model(f, box=box)  # the frame itself: the adapter warps its YUV planes
        pre.append(model.timings_ms["preprocess"])
        dec.append(model.timings_ms["decode"])
        infer.append(model.timings_ms["infer"])
    return {"preprocess": float(np.median(pre)), "decode": float(np.median(dec)),
            "infer_tiny_model": float(np.median(infer))}


def time_tracking(frames: int, repeats: int) -> float:
    """Milliseconds per frame of build_track on two noisy people, with gaps and a swap (best of
    ``repeats``)."""
    rng = np.random.default_rng(1)
    K = len(SKELETON)
    body = rng.uniform(-150, 150, (K, 2))
    t = np.arange(frames) / FPS
    results = []
    for i in range(frames):
        people = []
        for offset, score in ((np.array([300.0 + 4 * i, 540]), 0.8),
                              (np.array([1500.0, 300]), 0.9)):
            kp = body + offset + rng.normal(0, 2.0, (K, 2))
            sc = rng.uniform(0.2, 1.0, K)
            lo, hi = kp.min(0), kp.max(0)
            people.append(PersonPose(kp, sc, (*lo, *hi), score))
        if i % 50 == 7:
            people = people[1:]  # the swimmer is missed now and then
        results.append(people)
    cfg = TrackingConfig.load()
    build_track(results[:50], t[:50], names=SKELETON, config=cfg)  # warm
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        build_track(results, t, names=SKELETON, config=cfg)
        best = min(best, 1e3 * (time.perf_counter() - t0) / frames)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=300,
                    help="1080p frames to decode (x264 puts a key frame every 250)")
    ap.add_argument("--track-frames", type=int, default=3000, help="frames of detections")
    ap.add_argument("--repeats", type=int, default=3, help="best of this many runs")
    args = ap.parse_args()
    cv2.setNumThreads(os.cpu_count() or 1)
    with StealMeter() as meter, tempfile.TemporaryDirectory(prefix="strokelab_bench_") as d:
        clip = Path(d) / "clip_1080p.mp4"
        make_video(clip, args.frames)
        decode = time_decode(clip, args.repeats)
        pose = time_pose(clip, Path(d))
        track_ms = time_tracking(args.track_frames, args.repeats)
    n = decode["frames"]
    steal = meter.fraction
    stages = {"decode": decode["read"]}
    stages["pose preprocess"] = pose["preprocess"]
    stages["pose decode"] = pose["decode"]
    stages["tracking"] = track_ms
    total = sum(stages.values())
    print(f"strokelab track bench: ms per {W}x{H} frame, model inference excluded "
          f"({n} frames decoded, {args.track_frames} tracked, {os.cpu_count()} cores)")
    print(f"{'stage':18} {'ms':>8}")
    for k, v in stages.items():
        print(f"{k:18} {v:8.3f}")
    print(f"{'total':18} {total:8.3f}   target <= {TARGET_MS:g} ms: "
          f"{'met' if total <= TARGET_MS else 'NOT met'}")
    minute = 60 * FPS
    print(f"(once per video, not counted: opening it, {decode['open_ms']:.0f} ms = "
          f"{decode['open_ms'] / minute:.3f} ms per frame of a one-minute clip)")
    print(f"(for reference, not counted: decode and whole-frame BGR {decode['read_bgr']:.3f} ms; "
          f"OpenCV's VideoCapture.read {decode['opencv_read_bgr']:.3f} ms)")
    print(meter.line())
    print(f"(the tiny model's own inference, not counted: {pose['infer_tiny_model']:.3f} ms)")
    write_results(
        RESULTS, f"python bench/track.py --frames {args.frames} "
                 f"--track-frames {args.track_frames} --repeats {args.repeats}",
        frame_size=[W, H], ms_per_frame=stages, total_ms_per_frame=total,
        reference_ms_per_frame={"decode_and_whole_frame_bgr": decode["read_bgr"],
                                "opencv_videocapture_read": decode["opencv_read_bgr"]},
        target_ms=TARGET_MS, target_met=total <= TARGET_MS,
        open_video_ms_once=decode["open_ms"], cpu_steal_fraction=steal,
        tiny_model_infer_ms=pose["infer_tiny_model"])


if __name__ == "__main__":
    main()
