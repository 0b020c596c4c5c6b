"""Stroke cycles from keypoints: the period from the hands' motion, cycle boundaries at an
event, stroke rate per cycle."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from app.analysis.signals import fill_short_gaps, point
from common.errors import StrokelabError


def _autocorrelation(x: np.ndarray, max_lag: int) -> np.ndarray:
    """[max_lag + 1] normalised autocorrelation of ``x`` over the pairs where both samples are
    known (gaps and a swimmer leaving the view only shorten the sums); NaN at a lag ``k`` with
    fewer than ``k`` such pairs (less than one period's worth of evidence for that period)."""
    ok = np.isfinite(x)
    v = np.where(ok, x - np.nanmean(x), 0.0)
    m = ok.astype(float)
    var = (v * v).sum() / max(m.sum(), 1.0)
    out = np.zeros(max_lag + 1)
    for k in range(max_lag + 1):
        n = (m[: len(x) - k] * m[k:]).sum()
        out[k] = (v[: len(x) - k] * v[k:]).sum() / n / var if n >= max(k, 1) and var > 0 \
            else np.nan
    return out


def human_cycle_range_s() -> tuple[float, float]:
    """The human range of a stroke cycle (s): ``cycle_range_s`` of ``sample_configs/swim.yaml``,
    the same range the simulation accepts."""
    from sim.swim import SwimSettings

    lo, hi = SwimSettings.load().cycle_range_s
    return float(lo), float(hi)


def stroke_period(t: np.ndarray, points: np.ndarray, names: tuple[str, ...] | list[str],
                  range_s: tuple[float, float] | None = None) -> float:
    """The stroke period (s) from swimmer-frame points [T,K,2] at uniform-ish times ``t`` [T]:
    the first strong peak, within ``range_s`` (default :func:`human_cycle_range_s`), of the
    autocorrelation of each hand's position
    ahead of its shoulder (the two hands' autocorrelations averaged: in alternating strokes
    they run half a cycle apart, each with the full period), refined by a parabola."""
    names = tuple(names)
    range_s = range_s or human_cycle_range_s()
    t = np.asarray(t, dtype=float)
    dt = float(np.median(np.diff(t)))
    lo, hi = (int(np.floor(r / dt)) for r in range_s)
    hi = min(hi + 1, len(t) - 2)
    if hi <= lo + 2:
        raise StrokelabError(f"{t[-1] - t[0]:.1f} s of motion is too short to find a stroke "
                             f"period of {range_s[0]:g}-{range_s[1]:g} s; film at least two "
                             "full cycles")
    acs, known_s = [], 0.0
    for side in "lr":
        ahead = (point(points, names, f"{side}_wrist")[:, 0]
                 - point(points, names, f"{side}_shoulder")[:, 0])
        ahead = fill_short_gaps(ahead, t, 0.25)
        known = int(np.isfinite(ahead).sum())
        known_s = max(known_s, known * dt)
        if known > 2 * lo:  # two of the shortest cycles, at least
            acs.append(_autocorrelation(ahead, hi + 1))
    if not acs:
        raise StrokelabError(f"a hand and its shoulder are seen together for {known_s:.1f} s "
                             f"at most; the stroke period needs at least "
                             f"{2 * range_s[0]:g} s of them (two cycles): film the swimmer "
                             "longer, or from where the arms are in view")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # lags neither hand can measure
        ac = np.nanmean(acs, axis=0)
    with np.errstate(invalid="ignore"):
        cand = [k for k in range(max(lo, 1), hi + 1)
                if ac[k] >= ac[k - 1] and ac[k] >= ac[k + 1] and np.isfinite(ac[k])]
    if not cand:
        raise StrokelabError("no repeating stroke found in the hands' motion")
    best = max(ac[k] for k in cand)
    if best < 0.2:
        raise StrokelabError(f"no clear stroke rhythm in the hands' motion (autocorrelation "
                             f"{best:.2f}); is the swimmer in view for two full cycles?")
    k = next(k for k in cand if ac[k] >= 0.85 * best)  # the first, not a multiple
    half = [j for j in cand if abs(j - k / 2) <= max(2, 0.1 * k) and ac[j] >= 0.5 * best]
    if half:  # a strong peak at half the lag: that lag was two cycles
        k = max(half, key=lambda j: ac[j])
    a, b, c = ac[k - 1], ac[k], ac[k + 1]
    den = a - 2 * b + c
    shift = 0.5 * (a - c) / den if den != 0 else 0.0
    return float((k + shift) * dt)


@dataclass(frozen=True)
class Cycles:
    """Complete cycles: cycle ``i`` runs from ``starts_s[i]`` to ``ends_s[i]`` (s), cut at
    ``event``; consecutive cycles share a boundary unless an event was missed between them."""

    starts_s: np.ndarray
    ends_s: np.ndarray
    event: str

    @property
    def count(self) -> int:
        return len(self.starts_s)

    @property
    def durations_s(self) -> np.ndarray:
        return self.ends_s - self.starts_s

    @property
    def rate_cpm(self) -> np.ndarray:
        """[C] stroke rate of each cycle (cycles/min)."""
        return 60.0 / self.durations_s

    def index(self, t: np.ndarray) -> np.ndarray:
        """[T] the cycle of each time (0-based), -1 outside every cycle."""
        t = np.asarray(t, dtype=float)
        i = np.searchsorted(self.starts_s, t, side="right") - 1
        inside = (i >= 0) & (t < self.ends_s[np.clip(i, 0, max(self.count - 1, 0))]) \
            if self.count else np.zeros(len(t), bool)
        return np.where(inside, i, -1)

    def fraction(self, t: np.ndarray) -> np.ndarray:
        """[T] how far through its cycle each time is (0..1), NaN outside every cycle."""
        t = np.asarray(t, dtype=float)
        i = self.index(t)
        out = np.full(len(t), np.nan)
        ok = i >= 0
        out[ok] = (t[ok] - self.starts_s[i[ok]]) / self.durations_s[i[ok]]
        return out


def cycles_at(event_times: np.ndarray, event: str, period_s: float) -> Cycles:
    """Cycles between successive ``event_times``. Two events closer than half a period (a
    double detection) keep the first; two more than 1.5 periods apart (an event missed in a
    gap, or the swimmer out of view) bound no cycle."""
    times = np.sort(np.asarray(event_times, dtype=float))
    kept: list[float] = []
    for x in times:
        if kept and x - kept[-1] < 0.5 * period_s:
            continue
        kept.append(x)
    k = np.array(kept)
    d = np.diff(k)
    ok = d <= 1.5 * period_s
    return Cycles(k[:-1][ok], k[1:][ok], event)
