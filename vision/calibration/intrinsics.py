"""Camera intrinsics from views of a calibration board.

Pipeline: frames spread over the source -> board detection -> a diverse subset of the views
(farthest-point sampling over where the board sits, how large it looks and how it is tilted)
-> ``cv2.calibrateCamera`` (or ``cv2.fisheye.calibrate``) -> views whose RMS error exceeds
``reject_factor`` x the median (and ``reject_floor_px``) are dropped and the camera calibrated
again, until none is dropped. Errors are reprojection errors in pixels.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from common.progress import Progress, report
from vision.calibration.board import Board, Detection
from vision.calibration.frames import iter_frames
from vision.camera import Camera, Medium
from vision.errors import VisionError

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class IntrinsicsResult:
    """The calibrated camera (pose zero), its overall RMS (px), the RMS of each used view and
    of each rejected view (px, by frame label), the images skipped before calibration (label ->
    why: another image size than most, or unreadable), and how much of the image the corners
    cover (fraction of the image area inside the convex hull of all used corners)."""

    camera: Camera
    rms_px: float
    per_view_rms_px: dict[str, float]
    rejected_rms_px: dict[str, float]
    frames_examined: int
    frames_with_board: int
    coverage: float
    notes: list[str] = field(default_factory=list)
    skipped: dict[str, str] = field(default_factory=dict)

    def summary(self) -> dict:
        """The CLI's JSON: ``rms_px``, ``views_used``, ``views_rejected`` (views not used: their
        error too large, or skipped), ``views_skipped`` (label -> why), ``fx``, ``fy``, ``cx``,
        ``cy``, ``dist``, ``notes`` (warnings, in words)."""
        K = self.camera.K
        return {"rms_px": self.rms_px, "views_used": len(self.per_view_rms_px),
                "views_rejected": len(self.rejected_rms_px) + len(self.skipped),
                "views_skipped": dict(self.skipped), "fx": float(K[0, 0]),
                "fy": float(K[1, 1]), "cx": float(K[0, 2]), "cy": float(K[1, 2]),
                "dist": [float(d) for d in self.camera.dist], "notes": list(self.notes)}


def _descriptor(d: Detection, size: tuple[int, int]) -> np.ndarray:
    """[5] where the board is (centre, fraction of the image), its apparent size and tilt
    (the homography's perspective terms scaled by the board's extent), all dimensionless."""
    w, h = size
    img = d.image_points
    centre = img.mean(axis=0) / (w, h)
    hull = cv2.convexHull(img.astype(np.float32))
    scale = np.sqrt(cv2.contourArea(hull) / (w * h))
    obj = d.object_points[:, :2]
    H, _ = cv2.findHomography(obj, img, 0)
    if H is None or abs(H[2, 2]) < 1e-12:
        tilt = np.zeros(2)
    else:
        extent = np.ptp(obj, axis=0).max()
        tilt = H[2, :2] / H[2, 2] * extent
    return np.concatenate([centre, [scale], tilt])


def select_views(detections: list[Detection], size: tuple[int, int], count: int) -> list[int]:
    """Indices of up to ``count`` views, as different as possible from each other (greedy
    farthest-point sampling in the :func:`_descriptor` space, from the first view on)."""
    if len(detections) <= count:
        return list(range(len(detections)))
    desc = np.array([_descriptor(d, size) for d in detections])
    chosen = [0]
    dist = np.linalg.norm(desc - desc[0], axis=1)
    while len(chosen) < count:
        i = int(np.argmax(dist))
        chosen.append(i)
        dist = np.minimum(dist, np.linalg.norm(desc - desc[i], axis=1))
    return sorted(chosen)


def _calibrate_once(views: list[Detection], size: tuple[int, int], fisheye: bool
                    ) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """(rms px, K [3,3], dist [5] or [4], per-view rms [V] px)."""
    try:
        if not fisheye:
            obj = [v.object_points.astype(np.float32) for v in views]
            img = [v.image_points.astype(np.float32) for v in views]
            rms, K, dist, _, _, _, _, per_view = cv2.calibrateCameraExtended(
                obj, img, size, None, None)
            return float(rms), K, dist.ravel()[:5], per_view.ravel()
        obj = [v.object_points.reshape(-1, 1, 3).astype(np.float64) for v in views]
        img = [v.image_points.reshape(-1, 1, 2).astype(np.float64) for v in views]
        flags = cv2.fisheye.CALIB_RECOMPUTE_EXTRINSIC | cv2.fisheye.CALIB_FIX_SKEW
        criteria = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 200, 1e-9)
        rms, K, D, rvecs, tvecs = cv2.fisheye.calibrate(
            obj, img, size, np.eye(3), np.zeros(4), flags=flags, criteria=criteria)
        per_view = []
        for o, i, r, t in zip(obj, img, rvecs, tvecs, strict=True):
            p, _ = cv2.fisheye.projectPoints(o, r, t, K, D)
            per_view.append(np.sqrt(np.mean(np.sum((p - i) ** 2, axis=-1))))
        return float(rms), K, D.ravel()[:4], np.array(per_view)
    except cv2.error as e:
        model = "fisheye" if fisheye else "pinhole"
        raise VisionError(f"the {model} calibration failed on {len(views)} views "
                          f"({e.err or e}); use more views with the board tilted and in "
                          "different parts of the image") from None


def calibrate_views(labels: list[str], views: list[Detection], size: tuple[int, int],
                    board: Board, fisheye: bool = False
                    ) -> tuple[float, np.ndarray, np.ndarray, dict[str, float], dict[str, float]]:
    """Calibrate, drop views with large errors, recalibrate until none is dropped.

    Returns (rms px, K [3,3], dist, per-view rms of the used views, rms of the rejected ones)."""
    s = board.config.calibration
    if len(views) < s.min_views:
        raise VisionError(f"the board was found in {len(views)} views; calibration needs at "
                          f"least {s.min_views} (calibration.min_views in {board.source}): "
                          "film the board from more angles")
    used = list(range(len(views)))
    rejected: dict[str, float] = {}
    while True:
        rms, K, dist, per_view = _calibrate_once([views[i] for i in used], size, fisheye)
        limit = max(s.reject_factor * float(np.median(per_view)), s.reject_floor_px)
        bad = [k for k, e in enumerate(per_view) if e > limit]
        if not bad or len(used) - len(bad) < s.min_views:
            if bad:
                log.warning("%d views have errors over %.2f px but dropping them would leave "
                            "fewer than %d views; kept", len(bad), limit, s.min_views)
            break
        for k in bad:
            rejected[labels[used[k]]] = float(per_view[k])
            log.info("rejected %s: %.2f px > %.2f px", labels[used[k]], per_view[k], limit)
        used = [i for k, i in enumerate(used) if k not in set(bad)]
    per = {labels[i]: float(e) for i, e in zip(used, per_view, strict=True)}
    return rms, K, dist, per, rejected


def _coverage(views: list[Detection], size: tuple[int, int]) -> float:
    pts = np.concatenate([v.image_points for v in views]).astype(np.float32)
    return float(cv2.contourArea(cv2.convexHull(pts)) / (size[0] * size[1]))


def _majority_size(source: Path, examined: dict[tuple[int, int], list[str]],
                   skipped: dict[str, str]) -> tuple[tuple[int, int], list[str]]:
    """The image size most of the frames have, and notes on the others (put in ``skipped``);
    an error when two sizes are equally common."""
    ranked = sorted(examined.items(), key=lambda kv: -len(kv[1]))
    (size, labels), others = ranked[0], ranked[1:]
    notes = []
    if others and len(others[0][1]) == len(labels):
        (w1, h1), (w2, h2) = size, others[0][0]
        raise VisionError(f"{source}: as many images are {w1}x{h1} as {w2}x{h2} ({len(labels)} "
                          "each); calibrate one camera resolution at a time (put the others "
                          "in another folder)")
    for (w, h), odd in others:
        for label in odd:
            skipped[label] = f"{w}x{h}, not the {size[0]}x{size[1]} of the others"
    stray = [lbl for (_, odd) in others for lbl in odd]
    if stray:
        msg = (f"skipped {len(stray)} image{'s' if len(stray) > 1 else ''} of another size "
               f"than the {size[0]}x{size[1]} of the other {len(labels)}: {', '.join(stray)}")
        log.warning(msg)
        notes.append(msg)
    unreadable = [lbl for lbl, why in skipped.items() if why.startswith("not readable")]
    if unreadable:
        msg = (f"skipped {len(unreadable)} unreadable image"
               f"{'s' if len(unreadable) > 1 else ''}: {', '.join(unreadable)}")
        notes.append(msg)
    return size, notes


def calibrate_intrinsics(source: Path, board: Board, *, fisheye: bool = False,
                         name: str | None = None, medium: Medium | None = None,
                         progress: Progress | None = None) -> IntrinsicsResult:
    """Intrinsics of the camera that filmed ``source`` (a video file or a folder of images).

    ``name`` defaults to the source's stem; ``medium`` to the Camera's default. ``progress``
    (:mod:`common.progress`) hears stage ``"detect"`` in frames examined (of at most the
    board's ``candidate_frames``), then ``"calibrate"`` (0 of 1, 1 of 1)."""
    source = Path(source)
    s = board.config.calibration
    skipped: dict[str, str] = {}
    by_size: dict[tuple[int, int], list[str]] = {}  # image size -> labels examined
    found_by_size: dict[tuple[int, int], list[tuple[str, Detection]]] = {}
    report(progress, "detect", 0, s.candidate_frames)
    for i, (label, image) in enumerate(iter_frames(source, s.candidate_frames, skipped)):
        report(progress, "detect", i, s.candidate_frames)
        h, w = image.shape[:2]
        by_size.setdefault((w, h), []).append(label)
        d = board.detect(image)
        if d is not None:
            found_by_size.setdefault((w, h), []).append((label, d))
    if not by_size:
        raise VisionError(f"{source}: no frame could be read")
    size, notes = _majority_size(source, by_size, skipped)
    labels = [lbl for lbl, _ in found_by_size.get(size, [])]
    found = [d for _, d in found_by_size.get(size, [])]
    examined = len(by_size[size])
    if not found:
        raise VisionError(board.not_found_message(f"{source} ({examined} frames examined)"))
    log.info("board found in %d of %d frames", len(found), examined)
    report(progress, "detect", s.candidate_frames, s.candidate_frames)
    report(progress, "calibrate", 0, 1)
    keep = select_views(found, size, s.max_views)
    labels = [labels[i] for i in keep]
    views = [found[i] for i in keep]
    rms, K, dist, per_view, rejected = calibrate_views(labels, views, size, board, fisheye)
    used = [views[labels.index(lbl)] for lbl in per_view]
    coverage = _coverage(used, size)
    if coverage < s.coverage_warning:
        msg = (f"the board's corners cover {coverage:.0%} of the image (under "
               f"{s.coverage_warning:.0%}): distortion near the edges is extrapolated; film "
               "the board in the corners of the image too")
        log.warning(msg)
        notes.append(msg)
    report(progress, "calibrate", 1, 1)
    kwargs = {} if medium is None else {"medium": medium}
    cam = Camera(name=name or source.stem, size=size, K=K, dist=dist, fisheye=fisheye,
                 **kwargs)
    return IntrinsicsResult(camera=cam, rms_px=rms, per_view_rms_px=per_view,
                            rejected_rms_px=rejected, frames_examined=examined,
                            frames_with_board=len(found), coverage=coverage, notes=notes,
                            skipped=skipped)
