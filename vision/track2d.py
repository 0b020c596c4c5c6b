"""Track2D, a data contract of DESIGN.md (like sim's Trajectory): one swimmer's 2D keypoints
through a video, with scores, the keypoint names, and the video, model and camera it came from.
Written by ``strokelab track`` (:mod:`vision.tracking`) and by the renderer as ground truth;
read by the comparison. Files are strict JSON with a format mark and a version (NaN as null).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.files import atomic_write_text, read_text
from vision.errors import VisionError

FORMAT = "strokelab.track2d"
VERSION = 1


@dataclass
class Track2D:
    """One swimmer's keypoints through a video (DESIGN.md data contract).

    ``t`` [T] s; ``keypoints`` [T,K,2] px in the video's frames (x right, y down), NaN where
    not seen; ``scores`` [T,K] 0..1, 0 where not seen; ``names`` the K keypoint names;
    ``source`` the video path, ``model`` the pose model's name, ``camera`` the camera's name or
    None; ``interpolated`` [T,K] True where a gap was filled.
    """

    t: np.ndarray
    keypoints: np.ndarray
    scores: np.ndarray
    names: tuple[str, ...]
    source: str = ""
    model: str = ""
    camera: str | None = None
    interpolated: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.t = np.asarray(self.t, dtype=float).reshape(-1)
        self.names = tuple(str(n) for n in self.names)
        T, K = len(self.t), len(self.names)
        self.keypoints = np.asarray(self.keypoints, dtype=float)
        self.scores = np.asarray(self.scores, dtype=float)
        if self.keypoints.shape != (T, K, 2):
            raise VisionError(f"Track2D: keypoints are {self.keypoints.shape}; with {T} times "
                              f"and {K} names they must be ({T}, {K}, 2)")
        if self.scores.shape != (T, K):
            raise VisionError(f"Track2D: scores are {self.scores.shape}; they must be ({T}, {K})")
        if self.interpolated is None:
            self.interpolated = np.zeros((T, K), dtype=bool)
        self.interpolated = np.asarray(self.interpolated, dtype=bool)
        if self.interpolated.shape != (T, K):
            raise VisionError(f"Track2D: interpolated is {self.interpolated.shape}; it must be "
                              f"({T}, {K})")
        if T > 1 and not np.all(np.diff(self.t) > 0):
            raise VisionError("Track2D: the times t must increase")

    def __len__(self) -> int:
        return len(self.t)

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise VisionError(f"Track2D has no keypoint {name!r}; it has "
                              f"{', '.join(self.names)}") from None

    def to_dict(self) -> dict:
        """The JSON layout: a format mark, then the fields; NaN as null."""

        def nan_null(a: np.ndarray) -> list:
            return np.where(np.isfinite(a), a, None).tolist()

        return {"format": FORMAT, "version": VERSION, "names": list(self.names),
                "source": self.source, "model": self.model, "camera": self.camera,
                "t": self.t.tolist(), "keypoints": nan_null(np.round(self.keypoints, 4)),
                "scores": np.round(self.scores, 5).tolist(),
                "interpolated": self.interpolated.astype(int).tolist()}

    def save(self, path: Path) -> Path:
        """Write the track as JSON, atomically."""
        path = Path(path)
        try:
            return atomic_write_text(path, json.dumps(self.to_dict(), separators=(",", ":")))
        except OSError as e:
            raise VisionError(f"cannot write {path}: {e.strerror or e}") from None

    @classmethod
    def from_dict(cls, d: dict, where: str = "Track2D") -> Track2D:
        if not isinstance(d, dict) or d.get("format") != FORMAT:
            raise VisionError(f"{where}: not a strokelab track file (no \"format\": "
                              f"\"{FORMAT}\"); write one with `strokelab track`")
        if d.get("version") != VERSION:
            raise VisionError(f"{where}: track format version {d.get('version')!r}; this "
                              f"strokelab reads version {VERSION}")
        missing = [k for k in ("names", "t", "keypoints", "scores") if k not in d]
        if missing:
            raise VisionError(f"{where}: the track has no {', '.join(missing)}")
        try:
            t = np.asarray(d["t"], dtype=float)
            kp = np.asarray(d["keypoints"], dtype=float)  # null -> nan
            sc = np.asarray(d["scores"], dtype=float)
            interp = d.get("interpolated")
            if len(t) == 0:
                kp = kp.reshape(0, len(d["names"]), 2)
                sc = sc.reshape(0, len(d["names"]))
                interp = None
        except (TypeError, ValueError) as e:
            raise VisionError(f"{where}: the track's arrays are malformed ({e})") from None
        try:
            return cls(t, kp, sc, tuple(d["names"]), str(d.get("source", "")),
                       str(d.get("model", "")), d.get("camera"), interp)
        except VisionError as e:
            raise VisionError(f"{where}: {str(e).removeprefix('Track2D: ')}") from None

    @classmethod
    def load(cls, path: Path) -> Track2D:
        """Read a track JSON written by :meth:`save`."""
        path = Path(path)
        text = read_text(path, "track file", VisionError)
        try:
            data = json.loads(text)
        except json.JSONDecodeError as e:
            raise VisionError(f"{path}:{e.lineno}: not JSON ({e.msg}); a track file is the "
                              f"JSON that `strokelab track` writes") from None
        return cls.from_dict(data, str(path))
