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


def iter_frames(source: Path, count: int, skipped: dict[str, str] | None = None
                ) -> Iterator[tuple[str, np.ndarray]]:
    """Yield up to ``count`` (label, BGR image [H,W,3] uint8) from ``source``, spread over time.

    Labels name the frame (``frame 120 (4.00 s)``) or the image file, for reports. Images of a
    folder that cannot be read (empty, not images) are skipped, their labels and why put in
    ``skipped``; when none can be read it is an error naming a few of them."""
    source = Path(source)
    if source.is_dir():
        yield from _folder_frames(source, count, {} if skipped is None else skipped)
    elif source.is_file():
        yield from _video_frames(source, count)
    else:
        raise VisionError(f"{source}: no such video file or image folder")


def _read_image(path: Path) -> tuple[np.ndarray | None, str]:
    """(BGR image, '') or (None, why it cannot be read)."""
    try:
        data = path.read_bytes()
    except OSError as e:
        return None, f"cannot be read ({e.strerror or e})"
    if not data:
        return None, "an empty file"
    image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
    if image is None:
        return None, "not an image OpenCV decodes"
    return image, ""


def _folder_frames(folder: Path, count: int, skipped: dict[str, str]
                   ) -> Iterator[tuple[str, np.ndarray]]:
    files = sorted(p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
    if not files:
        raise VisionError(f"{folder}: no images in this folder (looked for "
                          f"{', '.join(IMAGE_SUFFIXES)})")
    picked = _spread(len(files), count)
    unreadable: dict[str, str] = {}
    for i in picked:
        image, why = _read_image(files[i])
        if image is None:
            log.warning("%s: %s; skipped", files[i], why)
            unreadable[files[i].name] = why
            skipped[files[i].name] = f"not readable: {why}"
            continue
        yield files[i].name, image
    if len(unreadable) == len(picked):
        shown = [f"{name} ({why})" for name, why in list(unreadable.items())[:3]]
        more = f" and {len(unreadable) - 3} more" if len(unreadable) > 3 else ""
        raise VisionError(f"{folder}: no image could be read: {', '.join(shown)}{more}; give "
                          "image files a viewer opens (PNG, JPEG, ...)")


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
