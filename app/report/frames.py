"""The per-frame table of a comparison (``frames.csv``): for each observed frame, its cycle,
phase and phase fraction, the reference frame matched to it, every angle observed and
reference, and both skeletons in pixels. What the side-by-side and overlay videos draw and
what the web app's synchronised players and plot cursor need."""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass

import numpy as np

from common.errors import StrokelabError
from common.files import atomic_write_text


@dataclass
class FrameTable:
    """T observed frames, K keypoints (``names``), angles by name.

    - ``frame [T]`` int, the observed video's frame numbers; ``t [T]`` s;
    - ``cycle [T]`` int, -1 outside every complete cycle;
    - ``phase [T]`` str ("" outside), ``phase_fraction [T]`` 0..1 (NaN outside): the phase of
      the left arm, which the trunk and legs follow; ``r_phase``, ``r_phase_fraction``: the
      right arm's (the same as the left's in symmetric styles);
    - ``ref_t [T]`` s in the reference Trajectory's own time, ``ref_frame [T]`` int the nearest
      of its samples (-1 where nothing is matched);
    - ``observed [name] [T]``, ``reference [name] [T]`` angles in degrees (NaN unknown);
    - ``obs_px [T,K,2]``, ``ref_px [T,K,2]`` pixels of the observed and the placed reference
      skeleton (NaN unknown), ``obs_score [T,K]`` the observed keypoints' scores.
    """

    frame: np.ndarray
    t: np.ndarray
    cycle: np.ndarray
    phase: list[str]
    phase_fraction: np.ndarray
    r_phase: list[str]
    r_phase_fraction: np.ndarray
    ref_t: np.ndarray
    ref_frame: np.ndarray
    observed: dict[str, np.ndarray]
    reference: dict[str, np.ndarray]
    names: tuple[str, ...]
    obs_px: np.ndarray
    ref_px: np.ndarray
    obs_score: np.ndarray

    def __post_init__(self) -> None:
        T, K = len(self.t), len(self.names)
        for name, a in (("frame", self.frame), ("cycle", self.cycle), ("ref_t", self.ref_t),
                        ("ref_frame", self.ref_frame), ("phase", self.phase),
                        ("phase_fraction", self.phase_fraction), ("r_phase", self.r_phase),
                        ("r_phase_fraction", self.r_phase_fraction)):
            if len(a) != T:
                raise StrokelabError(f"FrameTable: {name} has {len(a)} rows, t has {T}")
        for side in (self.observed, self.reference):
            for name, a in side.items():
                if np.shape(a) != (T,):
                    raise StrokelabError(f"FrameTable: angle {name} is {np.shape(a)}, not ({T},)")
        if set(self.observed) != set(self.reference):
            raise StrokelabError("FrameTable: the observed and reference angles differ")
        for name, a in (("obs_px", self.obs_px), ("ref_px", self.ref_px)):
            if np.shape(a) != (T, K, 2):
                raise StrokelabError(f"FrameTable: {name} is {np.shape(a)}, not ({T}, {K}, 2)")
        if np.shape(self.obs_score) != (T, K):
            raise StrokelabError(f"FrameTable: obs_score is {np.shape(self.obs_score)}")

    def __len__(self) -> int:
        return len(self.t)

    @property
    def angle_names(self) -> list[str]:
        return list(self.observed)

    def error(self, name: str) -> np.ndarray:
        """[T] observed minus reference (degrees, wrapped to [-180, 180))."""
        return (self.observed[name] - self.reference[name] + 180.0) % 360.0 - 180.0

    def to_csv(self) -> str:
        """frames.csv: one row per frame; empty cells where a value is unknown."""
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        angles = self.angle_names
        w.writerow(["frame", "t_s", "cycle", "phase", "phase_fraction", "r_phase",
                    "r_phase_fraction", "ref_t_s", "ref_frame",
                    *(f"{a}_{side}_deg" for a in angles for side in ("obs", "ref"))])

        def num(x: float, digits: int) -> str:
            return "" if not math.isfinite(float(x)) else f"{float(x):.{digits}f}"

        for i in range(len(self)):
            w.writerow([int(self.frame[i]), num(self.t[i], 4), int(self.cycle[i]),
                        self.phase[i], num(self.phase_fraction[i], 4), self.r_phase[i],
                        num(self.r_phase_fraction[i], 4), num(self.ref_t[i], 4),
                        int(self.ref_frame[i]),
                        *(num(getattr(self, side)[a][i], 2) for a in angles
                          for side in ("observed", "reference"))])
        return out.getvalue()

    def save_csv(self, path) -> None:
        atomic_write_text(path, self.to_csv())
