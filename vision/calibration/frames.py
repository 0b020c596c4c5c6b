"""Frames to calibrate from: a video file (frames spread evenly over its length) or a folder of
images (sorted by name)."""

from __future__ import annotations

import logging
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np

from vision.errors import VisionError
from vision.video import open_video, video_info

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
    """Every frame is decoded (H.264 cannot skip ahead cheaply), but only the picked ones are
    converted to BGR."""
    n = video_info(path).frame_count
    if n <= 0:  # a raw stream: count its frames first
        with open_video(path) as r:
            n = sum(1 for _ in r)
    wanted = set(_spread(n, count))
    got = 0
    with open_video(path) as r:
        for frame in r:
            if frame.index in wanted:
                got += 1
                yield f"frame {frame.index} ({frame.t_s:.2f} s)", frame.image
    if got == 0:
        raise VisionError(f"{path}: no frame could be decoded (truncated or not a video?)")
