"""Keypoint signals the event detector and the cycle counter read, from swimmer-frame points
(:mod:`app.analysis.angles`): how far a hand is ahead of its shoulder, how high it is, a kick's
beat. Lengths are in the points' own unit (pixels or metres); the trunk length gives the scale
that makes thresholds unit-free."""

from __future__ import annotations

import numpy as np
from scipy.signal import savgol_filter

from common.errors import StrokelabError


def fill_short_gaps(x: np.ndarray, t: np.ndarray, max_gap_s: float) -> np.ndarray:
    """[T] ``x`` with runs of NaN no longer than ``max_gap_s`` filled linearly (for detection
    only; the data keeps its gaps). Longer gaps, and NaN at the ends, stay NaN."""
    x = np.array(x, dtype=float)
    bad = ~np.isfinite(x)
    if not bad.any() or bad.all():
        return x
    good = np.flatnonzero(~bad)
    filled = np.interp(t, t[good], x[good])
    # the runs of NaN: fill those that are short and lie between known samples
    edges = np.flatnonzero(np.diff(np.r_[0, bad.astype(np.int8), 0]))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        if a == 0 or b == len(x):
            continue
        if t[b] - t[a - 1] <= max_gap_s + 1e-9:
            x[a:b] = filled[a:b]
    return x


def smooth(x: np.ndarray, t: np.ndarray, window_s: float) -> np.ndarray:
    """[T] Savitzky-Golay smoothing (quadratic, ``window_s`` wide) of each finite run; runs too
    short to smooth are left as they are."""
    out = np.array(x, dtype=float)
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    n = round(window_s / dt) | 1
    if n < 5:
        return out
    ok = np.isfinite(out)
    edges = np.flatnonzero(np.diff(np.r_[0, ok.astype(np.int8), 0]))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        if b - a > n:
            out[a:b] = savgol_filter(out[a:b], n, 2)
    return out


def point(points: np.ndarray, names: tuple[str, ...], name: str | list[str]) -> np.ndarray:
    """[T,D] a keypoint, or the mean of several, of those known in each frame (from the side
    the hip centre is where the near hip is when the far one is hidden); NaN where none is."""
    if isinstance(name, str):
        return points[:, names.index(name)]
    sel = points[:, [names.index(n) for n in name]]
    known = np.isfinite(sel).all(axis=2, keepdims=True)
    n = known.sum(axis=1)
    with np.errstate(invalid="ignore"):
        return np.where(n > 0, np.where(known, sel, 0.0).sum(axis=1) / n, np.nan)


def trunk_length(points: np.ndarray, names: tuple[str, ...]) -> float:
    """Median distance from the hip centre to the shoulder centre: the scale of thresholds."""
    d = np.linalg.norm(point(points, names, ["l_shoulder", "r_shoulder"])
                       - point(points, names, ["l_hip", "r_hip"]), axis=1)
    d = d[np.isfinite(d)]
    if d.size == 0 or np.median(d) <= 0:
        raise StrokelabError("the trunk is never seen (shoulders and hips together): cannot "
                             "measure strokes")
    return float(np.median(d))
