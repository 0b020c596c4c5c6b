"""Frames to calibrate from: a video file (frames spread evenly over its length) or a folder of
images (sorted by name)."""

from __future__ import annotations

import logging
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np

from vision.errors import VisionError
from vision.video import quiet_opencv

log = logging.getLogger(__name__)

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp")


def _spread(n_total: int, n_pick: int) -> list[int]:
    """``n_pick`` indices spread evenly over ``range(n_total)`` (all of them if fewer)."""
    if n_total <= n_pick:
        return list(range(n_total))
    return sorted({round(i) for i in np.linspace(0, n_total - 1, n_pick)})


def iter_frames(source: Path, count: int) -> Iterator[tuple[str, np.ndarray]]:
    """Yield up to ``count`` (label, BGR image [H,W,3] uint8) from ``source``, spread over time.

    Labels name the frame (``frame 120 (4.00 s)``) or the image file, for reports."""
    source = Path(source)
    if source.is_dir():
        yield from _folder_frames(source, count)
    elif source.is_file():
        yield from _video_frames(source, count)
    else:
        raise VisionError(f"{source}: no such video file or image folder")


def _folder_frames(folder: Path, count: int) -> Iterator[tuple[str, np.ndarray]]:
    files = sorted(p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
    if not files:
        raise VisionError(f"{folder}: no images in this folder (looked for "
                          f"{', '.join(IMAGE_SUFFIXES)})")
    for i in _spread(len(files), count):
        image = cv2.imread(str(files[i]), cv2.IMREAD_COLOR)
        if image is None:
            log.warning("%s: not a readable image; skipped", files[i])
            continue
        yield files[i].name, image


def _video_frames(path: Path, count: int) -> Iterator[tuple[str, np.ndarray]]:
    with quiet_opencv():  # FFmpeg's and OpenCV's own complaints: the error below says it
        cap = cv2.VideoCapture(str(path))
    try:
        if not cap.isOpened():
            raise VisionError(f"{path}: not a readable video (give a video file OpenCV can "
                              "open, or a folder of images)")
        fps = cap.get(cv2.CAP_PROP_FPS) or 0.0
        n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT) or 0)
        if n <= 0:  # unknown length: count the frames first (grab does not decode)
            while cap.grab():
                n += 1
            cap.release()
            cap = cv2.VideoCapture(str(path))
        wanted = set(_spread(n, count))
        got = 0
        for index in range(n):
            if not cap.grab():
                break
            if index not in wanted:
                continue
            ok, frame = cap.retrieve()
            if not ok or frame is None:
                continue
            got += 1
            when = f" ({index / fps:.2f} s)" if fps > 0 else ""
            yield f"frame {index}{when}", frame
        if got == 0:
            raise VisionError(f"{path}: no frame could be decoded (truncated or not a video?)")
    finally:
        cap.release()
