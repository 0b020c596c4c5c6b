"""One swimmer's 2D joint track (:class:`vision.track2d.Track2D`) from per-frame pose
detections.

:class:`SwimmerTracker` takes each frame's people (:class:`vision.person.PersonPose`:
``keypoints [K,2]`` px, ``scores [K]`` 0..1, ``box`` (x0, y0, x1, y1) px and ``score``) as the
video is read, and :meth:`SwimmerTracker.finish` turns them into a :class:`Track2D`.
:func:`build_track` does both for a whole list. The steps, with their parameters in
``sample_configs/tracking.yaml`` (:class:`TrackingConfig`):

1. **Selection** of one swimmer per frame. The swimmer is followed: the person whose keypoints
   lie nearest the swimmer's last ones (median distance over shared keypoints, else keypoint
   centroids, else box centres), within ``selection.max_jump`` box diagonals per frame since it
   was last seen. At the start, and after the swimmer was lost for more than ``gaps.max_frames``,
   the most confident person is taken (the largest box among equals).
   :meth:`SwimmerTracker.box` gives the next frame's crop for top-down models: the keypoint
   extent grown by ``selection.box_padding`` on each side.
2. **Left/right swaps** (pose models often mislabel sides): for each ``l_*``/``r_*`` pair seen
   in both this and an earlier frame, the distances of the two points to their last positions
   when kept and when swapped are compared; labels are swapped when that is nearer by more
   than ``swaps.margin`` box diagonals.
3. **Gaps**: keypoints scored below ``min_keypoint_score`` count as not seen. Runs of up to
   ``gaps.max_frames`` missing frames between two seen ones are interpolated in time (linear, or
   a cubic spline through all of the keypoint's samples); an interpolated point gets the lower
   score of its two ends and is marked in ``Track2D.interpolated``. Longer gaps, and the track's
   ends, stay NaN with score 0.
4. **Smoothing**: the zero-lag Butterworth low-pass of :mod:`vision.smoothing`
   (``smoothing.cutoff_hz``, ``smoothing.order``), or none. A video whose frame rate is at most
   twice the cutoff holds no faster motion to remove and is left as it is (with a warning).

Scores are the model's, for every point it saw.
"""

from __future__ import annotations

import itertools
import logging
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from common import configio
from common.configio import Strict
from common.paths import sample_configs_dir
from vision.errors import VisionError
from vision.person import PersonPose
from vision.smoothing import butterworth
from vision.track2d import Track2D

log = logging.getLogger(__name__)

Fraction = Annotated[float, Field(ge=0, le=1)]


# --------------------------------------------------------------------------------------------
# Config
# --------------------------------------------------------------------------------------------


class SelectionConfig(Strict):
    max_jump: Annotated[float, Field(gt=0)]
    box_padding: Annotated[float, Field(ge=0)]


class GapsConfig(Strict):
    max_frames: Annotated[int, Field(ge=0)]
    interpolation: Literal["linear", "cubic"]


class SwapsConfig(Strict):
    margin: Annotated[float, Field(ge=0)]


class SmoothingConfig(Strict):
    filter: Literal["butterworth", "none"]
    cutoff_hz: Annotated[float, Field(gt=0)]
    order: Annotated[int, Field(ge=1, le=8)]


class TrackingConfig(Strict):
    """The parameters of :mod:`vision.tracking` (``sample_configs/tracking.yaml``)."""

    min_keypoint_score: Fraction
    min_person_score: Fraction
    selection: SelectionConfig
    gaps: GapsConfig
    swaps: SwapsConfig
    smoothing: SmoothingConfig

    @classmethod
    def load(cls, path: Path | None = None) -> TrackingConfig:
        """Read a tracking config; ``None`` = the shipped ``sample_configs/tracking.yaml``."""
        if path is None:
            path = sample_configs_dir() / "tracking.yaml"
        return configio.load(cls, path)


# --------------------------------------------------------------------------------------------
# Tracking
# --------------------------------------------------------------------------------------------


@dataclass
class TrackReport:
    """What tracking did: ``frames``; ``frames_seen`` with the swimmer selected; ``gaps_filled``
    (runs of missing frames of one keypoint that were interpolated) covering ``points_filled``
    samples; ``gaps_left`` too long to fill; ``swaps_repaired`` (frame, pair) label swaps;
    ``reacquired`` times the swimmer was lost and taken again; ``mean_score`` over seen points;
    ``smoothed`` False when the filter was off or the frame rate too low for its cutoff."""

    frames: int = 0
    frames_seen: int = 0
    gaps_filled: int = 0
    points_filled: int = 0
    gaps_left: int = 0
    swaps_repaired: int = 0
    reacquired: int = 0
    mean_score: float = 0.0
    smoothed: bool = False

    def to_dict(self) -> dict:
        return asdict(self)


def side_pairs(names: Sequence[str]) -> list[tuple[int, int]]:
    """Index pairs (left, right) of the names ``l_X``/``r_X`` that both exist."""
    idx = {n: i for i, n in enumerate(names)}
    return [(i, idx["r_" + n[2:]]) for n, i in idx.items()
            if n.startswith("l_") and "r_" + n[2:] in idx]


def _box_diag(box) -> float:
    x0, y0, x1, y1 = (float(v) for v in box)
    return math.hypot(x1 - x0, y1 - y0)


@dataclass
class _Seen:
    """The swimmer's last observation."""

    frame: int
    keypoints: np.ndarray  # [K,2], NaN where not seen
    diag: float
    box: tuple[float, float, float, float]


@dataclass
class SwimmerTracker:
    """Online part of tracking (selection and swap repair), one :meth:`add` per frame; then
    :meth:`finish` (gaps, smoothing) gives the Track2D. ``image_size`` (w, h) px clips boxes."""

    names: tuple[str, ...]
    config: TrackingConfig
    image_size: tuple[int, int] | None = None
    _t: list[float] = field(default_factory=list)
    _kp: list[np.ndarray] = field(default_factory=list)
    _sc: list[np.ndarray] = field(default_factory=list)
    _last: _Seen | None = None
    _last_pos: np.ndarray | None = None  # [K,2] each keypoint's last repaired position
    _last_frame: np.ndarray | None = None  # [K] frame of it
    report: TrackReport = field(default_factory=TrackReport)

    def __post_init__(self) -> None:
        self.names = tuple(self.names)
        K = len(self.names)
        self._pairs = side_pairs(self.names)
        self._last_pos = np.full((K, 2), np.nan)
        self._last_frame = np.full(K, -(10**9))

    # -- selection ---------------------------------------------------------------------------

    def _valid(self, p: PersonPose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        K = len(self.names)
        kp = np.asarray(p.keypoints, dtype=float)
        sc = np.asarray(p.scores, dtype=float)
        if kp.shape != (K, 2) or sc.shape != (K,):
            raise VisionError(f"a pose has keypoints {kp.shape} and scores {sc.shape}; the "
                              f"tracker takes ({K}, 2) and ({K},) in the order of "
                              f"{', '.join(self.names[:3])}, ...")
        ok = np.isfinite(kp).all(axis=1) & (sc >= self.config.min_keypoint_score)
        return kp, sc, ok

    def _distance(self, kp: np.ndarray, ok: np.ndarray, box) -> float:
        last = self._last
        assert last is not None
        prev_ok = np.isfinite(last.keypoints).all(axis=1)
        both = ok & prev_ok
        if both.sum() >= 3:
            return float(np.median(np.linalg.norm(kp[both] - last.keypoints[both], axis=1)))
        if ok.any() and prev_ok.any():
            return float(np.linalg.norm(kp[ok].mean(0) - last.keypoints[prev_ok].mean(0)))
        c = np.array([(box[0] + box[2]) / 2, (box[1] + box[3]) / 2])
        c0 = np.array([(last.box[0] + last.box[2]) / 2, (last.box[1] + last.box[3]) / 2])
        return float(np.linalg.norm(c - c0))

    def _select(self, people: Sequence[PersonPose], frame: int):
        cands = []
        for p in people:
            if float(p.score) < self.config.min_person_score:
                continue
            kp, sc, ok = self._valid(p)
            if not ok.any():
                continue
            cands.append((p, kp, sc, ok))
        if not cands:
            return None
        last = self._last
        if last is not None and frame - last.frame <= self.config.gaps.max_frames + 1:
            gate = self.config.selection.max_jump * last.diag * (frame - last.frame)
            dist = [self._distance(kp, ok, p.box) for p, kp, _, ok in cands]
            best = int(np.argmin(dist))
            if dist[best] <= gate:
                return cands[best]
            return None
        if last is not None:
            self.report.reacquired += 1
        return max(cands, key=lambda c: (float(c[0].score), _box_area(c[0].box)))

    # -- swaps -------------------------------------------------------------------------------

    def _repair_swaps(self, kp: np.ndarray, sc: np.ndarray, ok: np.ndarray, frame: int,
                      diag: float) -> None:
        recent = frame - self._last_frame <= self.config.gaps.max_frames + 1
        margin = self.config.swaps.margin * diag
        for li, ri in self._pairs:
            if not (ok[li] and ok[ri] and recent[li] and recent[ri]):
                continue
            pl, pr = self._last_pos[li], self._last_pos[ri]
            keep = np.linalg.norm(kp[li] - pl) + np.linalg.norm(kp[ri] - pr)
            swap = np.linalg.norm(kp[li] - pr) + np.linalg.norm(kp[ri] - pl)
            if keep - swap > margin:
                kp[[li, ri]] = kp[[ri, li]]
                sc[[li, ri]] = sc[[ri, li]]
                self.report.swaps_repaired += 1

    # -- per frame ---------------------------------------------------------------------------

    def add(self, t_s: float, people: Sequence[PersonPose]) -> PersonPose | None:
        """Take one frame's detections (time ``t_s`` s); return the person chosen as the
        swimmer, or None."""
        frame = len(self._t)
        K = len(self.names)
        self._t.append(float(t_s))
        chosen = self._select(people, frame)
        if chosen is None:
            self._kp.append(np.full((K, 2), np.nan))
            self._sc.append(np.zeros(K))
            return None
        person, kp, sc, ok = chosen
        kp, sc = kp.copy(), sc.copy()
        diag = _box_diag(_extent(kp, ok, person.box))
        self._repair_swaps(kp, sc, ok, frame, diag)
        kp[~ok] = np.nan
        self._kp.append(kp)
        self._sc.append(np.where(ok, sc, 0.0))
        self._last_pos[ok] = kp[ok]
        self._last_frame[ok] = frame
        self._last = _Seen(frame, kp, diag, tuple(float(v) for v in person.box))
        self.report.frames_seen += 1
        return person

    def box(self) -> tuple[float, float, float, float] | None:
        """The crop box (x0, y0, x1, y1) px for the next frame: the last frame's keypoint extent
        grown by ``selection.box_padding`` of its size on each side; None (the whole frame) when
        the swimmer was not seen in the last frame."""
        last = self._last
        if last is None or last.frame != len(self._t) - 1:
            return None
        ok = np.isfinite(last.keypoints).all(axis=1)
        x0, y0, x1, y1 = _extent(last.keypoints, ok, last.box)
        pad = self.config.selection.box_padding
        w, h = x1 - x0, y1 - y0
        x0, x1 = x0 - pad * w, x1 + pad * w
        y0, y1 = y0 - pad * h, y1 + pad * h
        if self.image_size is not None:
            W, H = self.image_size
            x0, x1 = max(0.0, x0), min(float(W), x1)
            y0, y1 = max(0.0, y0), min(float(H), y1)
        return (float(x0), float(y0), float(x1), float(y1))

    # -- the whole track ---------------------------------------------------------------------

    def finish(self, source: str = "", model: str = "", camera: str | None = None,
               ) -> tuple[Track2D, TrackReport]:
        """Fill gaps, smooth, and return the Track2D with the :class:`TrackReport`."""
        K = len(self.names)
        t = np.asarray(self._t, dtype=float)
        T = len(t)
        kp = np.stack(self._kp) if T else np.zeros((0, K, 2))
        sc = np.stack(self._sc) if T else np.zeros((0, K))
        rep = self.report
        rep.frames = T
        seen = np.isfinite(kp).all(axis=2)
        rep.mean_score = float(sc[seen].mean()) if seen.any() else 0.0
        interp = np.zeros((T, K), dtype=bool)
        if T and not np.all(np.diff(t) > 0):
            raise VisionError("tracking: frame times must increase; the video's timestamps "
                              "are broken (re-encode it)")
        g = self.config.gaps
        for k in range(K):
            filled, left = fill_gaps(t, kp[:, k], sc[:, k], seen[:, k], g.max_frames,
                                     g.interpolation)
            interp[filled, k] = True
            rep.gaps_filled += int(np.count_nonzero(np.diff(np.concatenate(
                [[0], filled.astype(np.int8)])) == 1))
            rep.points_filled += int(filled.sum())
            rep.gaps_left += left
        s = self.config.smoothing
        if s.filter == "butterworth" and T >= 2:
            fps = 1.0 / float(np.median(np.diff(t)))
            if s.cutoff_hz < fps / 2:
                kp = butterworth(kp, fps, s.cutoff_hz, s.order)
                rep.smoothed = True
            else:  # nothing above the cutoff can be sampled: the low-pass is the identity
                log.warning("track not smoothed: at %.3g fps no motion faster than %.3g Hz is "
                            "seen, below smoothing.cutoff_hz = %g Hz", fps, fps / 2, s.cutoff_hz)
        return Track2D(t, kp, sc, self.names, source, model, camera, interp), rep


def _box_area(box) -> float:
    x0, y0, x1, y1 = (float(v) for v in box)
    return max(0.0, x1 - x0) * max(0.0, y1 - y0)


def _extent(kp: np.ndarray, ok: np.ndarray, box) -> tuple[float, float, float, float]:
    """Keypoint extent (x0, y0, x1, y1); the detection box when fewer than 2 points are seen or
    they span less than a tenth of it (and at least 1 px)."""
    box = tuple(float(v) for v in box)
    if ok.sum() >= 2:
        lo, hi = kp[ok].min(0), kp[ok].max(0)
        if (hi - lo).max() > max(1.0, 0.1 * max(box[2] - box[0], box[3] - box[1])):
            return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
    return box


def fill_gaps(t: np.ndarray, xy: np.ndarray, score: np.ndarray, seen: np.ndarray,
              max_frames: int, method: str) -> tuple[np.ndarray, int]:
    """Interpolate, in place, the runs of up to ``max_frames`` unseen samples of one keypoint
    that have seen samples on both sides. ``t`` [T] s, ``xy`` [T,2] px, ``score`` [T], ``seen``
    [T] bool. A filled sample's score is the lower of its two ends'. Returns the mask [T] of
    filled samples and the number of gaps left unfilled (too long; the ends don't count)."""
    T = len(t)
    filled = np.zeros(T, dtype=bool)
    idx = np.flatnonzero(seen)
    if len(idx) < 2:
        return filled, 0
    left = 0
    for a, b in itertools.pairwise(idx):
        n = b - a - 1
        if n == 0:
            continue
        if n > max_frames:
            left += 1
            continue
        filled[a + 1:b] = True
        score[a + 1:b] = min(score[a], score[b])
    if not filled.any():
        return filled, left
    if method == "cubic" and len(idx) >= 4:
        from scipy.interpolate import CubicSpline

        xy[filled] = CubicSpline(t[idx], xy[idx], axis=0)(t[filled])
    else:
        for c in range(2):
            xy[filled, c] = np.interp(t[filled], t[idx], xy[idx, c])
    return filled, left


def build_track(frames_results: Sequence[Sequence[PersonPose]], t: Sequence[float] | np.ndarray,
                *, names: Sequence[str] | None = None, config: TrackingConfig | None = None,
                source: str = "", model: str = "", camera: str | None = None,
                image_size: tuple[int, int] | None = None) -> tuple[Track2D, TrackReport]:
    """One swimmer's Track2D from per-frame lists of detections (``frames_results[i]`` the
    people of frame i at time ``t[i]`` s). ``names`` default to ``vision.keypoints.skeleton()``,
    ``config`` to ``sample_configs/tracking.yaml``. Returns the track and a report of what was
    done (gaps filled, swaps repaired, ...)."""
    if names is None:
        from vision.keypoints import skeleton

        names = skeleton()
    t = np.asarray(t, dtype=float)
    if len(t) != len(frames_results):
        raise VisionError(f"build_track: {len(frames_results)} frames of detections but "
                          f"{len(t)} times")
    tracker = SwimmerTracker(tuple(names), config or TrackingConfig.load(), image_size)
    for ti, people in zip(t, frames_results, strict=True):
        tracker.add(float(ti), people)
    track, report = tracker.finish(source, model, camera)
    log.info("track: %d frames, swimmer in %d, %d gaps filled, %d swaps repaired",
             report.frames, report.frames_seen, report.gaps_filled, report.swaps_repaired)
    return track, report
