"""Kinematic events of a stroke, found by one detector on any keypoints: the observed track's
(2D, pixels) and the reference's (projected through the same camera, or 3D seen from the side).

The state machine's key-pose labels lag the limbs (DESIGN.md), so phases are cut at events of
the limbs themselves. Per arm (``l_`` and ``r_`` prefixed):

- ``entry`` / ``exit``: the hand goes under the water for the stroke (the last time before it
  passes the shoulder) / comes out after it (the first time after passing the shoulder); a hand
  must stay in (out) for a share of the period. They need the hand's height above the water
  line: without a calibrated camera these two are not found;
- ``sweep_start``: the hand leaves its most forward point ahead of its shoulder (has moved 8% of
  the trunk length back from it): the backward sweep begins; ``sweep_end``: it leaves its most
  backward point;
- ``under_shoulder`` / ``past_hip``: the hand passes its shoulder / its hip moving backward;
- ``deepest``: the hand leaves its lowest point below its shoulder.

Per leg: ``kick_down`` / ``kick_up``: the ankle's lowest / highest point against the hip (the
turning points of the kick).

Crossings use a hysteresis band (a share of the trunk length) so that noise does not make
events; turning points must stand out (prominence, a share of the trunk length) and lie at
least half a stroke period apart (a quarter for kicks). Times are interpolated between
samples.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.signal import find_peaks

from app.analysis.signals import fill_short_gaps, point, smooth, trunk_length

ARM_EVENTS = ("entry", "sweep_start", "deepest", "under_shoulder", "past_hip", "sweep_end",
              "exit")
LEG_EVENTS = ("kick_down", "kick_up")
_EVENT_WORDS = {"entry": "{hand} entry", "exit": "{hand} exit",
                "sweep_start": "start of the {hand}'s backward sweep",
                "sweep_end": "end of the {hand}'s backward sweep",
                "deepest": "{hand}'s deepest point",
                "under_shoulder": "{hand} passing the shoulder",
                "past_hip": "{hand} passing the hip", "kick_down": "{leg}'s downbeat",
                "kick_up": "{leg}'s upbeat"}


def event_words(name: str) -> str:
    """A sided event's name in words for the coach: ``l_entry`` -> ``left hand entry``,
    ``r_sweep_end`` -> ``end of the right hand's backward sweep``."""
    side, _, event = name.partition("_")
    if side not in ("l", "r") or event not in _EVENT_WORDS:
        raise ValueError(f"unknown event {name!r}: events are l_/r_ + one of "
                         + ", ".join(_EVENT_WORDS))
    s = "left" if side == "l" else "right"
    return _EVENT_WORDS[event].format(hand=f"{s} hand", leg=f"{s} leg")


@dataclass(frozen=True)
class DetectorSettings:
    """Thresholds as shares of the trunk length, and time constants (s)."""

    band: float = 0.04  # hysteresis of crossings
    prominence: float = 0.25  # of an arm's turning points
    kick_prominence: float = 0.04  # of a kick's turning points
    smooth_s: float = 0.08  # Savitzky-Golay window of the signals
    max_gap_s: float = 0.25  # gaps filled for detection only
    dwell: float = 0.15  # share of the period a hand stays in (out of) the water after entry (exit)
    depart: float = 0.08  # how far a hand leaves its turning point before the sweep event


@dataclass
class Events:
    """Event times (s) by name (``l_entry``, ``r_kick_down``, ...), each sorted; and the stroke
    period the detector used."""

    times: dict[str, np.ndarray] = field(default_factory=dict)
    period_s: float = float("nan")

    def __getitem__(self, name: str) -> np.ndarray:
        return self.times.get(name, np.zeros(0))

    def count(self, name: str) -> int:
        return len(self[name])


def crossings(t: np.ndarray, x: np.ndarray, band: float, downward: bool,
              dwell_s: float = 0.0) -> np.ndarray:
    """Times where ``x`` [T] crosses zero (downward or upward), with hysteresis: it must go from
    beyond +band to beyond -band (or back) and stay on the new side, never back past zero, for
    ``dwell_s`` (a hand that dips into the water for a moment has not entered it). A NaN
    resets what is known. The time is the zero of the line between the samples either side of
    the last sign change."""
    x = np.asarray(x, dtype=float) if downward else -np.asarray(x, dtype=float)
    out = []
    state = 0  # +1 above the band, -1 below, 0 unknown
    for i in range(len(x)):
        v = x[i]
        if not np.isfinite(v):
            state = 0
            continue
        if v > band:
            state = 1
        elif v < -band:
            if state == 1:
                j = i
                while j > 0 and np.isfinite(x[j - 1]) and x[j - 1] < 0:
                    j -= 1
                a, b = x[j - 1], x[j]  # a >= 0 > b
                tc = t[j - 1] + (t[j] - t[j - 1]) * a / (a - b) if a != b else t[j]
                end = int(np.searchsorted(t, tc + dwell_s))
                if end < len(t) and not np.any(x[j:end] >= 0):
                    out.append(tc)
                else:
                    continue  # back across at once: not a crossing; the state stays
            state = -1
    return np.array(out)


def turning_points(t: np.ndarray, x: np.ndarray, prominence: float,
                   min_distance_s: float, depart: float = 0.0) -> np.ndarray:
    """Times of the maxima of ``x`` [T] that stand out by ``prominence`` and lie at least
    ``min_distance_s`` apart, per finite run. With ``depart`` > 0 the time is when ``x`` has
    fallen ``depart`` below the maximum after it (the hand has started back: a hand that
    glides at its most forward point has no sharp maximum, but leaves it at a clear time);
    without, the maximum itself, refined by a parabola through three samples."""
    dt = float(np.median(np.diff(t)))
    out = []
    ok = np.isfinite(x)
    edges = np.flatnonzero(np.diff(np.r_[0, ok.astype(np.int8), 0]))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        seg = x[a:b]
        if len(seg) < 3:
            continue
        peaks, _ = find_peaks(seg, prominence=prominence,
                              distance=max(1, int(min_distance_s / dt)))
        for p in peaks:
            if depart > 0:
                below = np.flatnonzero(seg[p:] < seg[p] - depart)
                if below.size == 0:
                    continue  # the run ends before the hand leaves its turning point
                j = p + int(below[0])
                y0, y1 = seg[j - 1] - (seg[p] - depart), seg[j] - (seg[p] - depart)
                out.append(t[a + j - 1] + dt * y0 / (y0 - y1) if y0 != y1 else t[a + j])
            elif 0 < p < len(seg) - 1:
                y0, y1, y2 = seg[p - 1], seg[p], seg[p + 1]
                den = y0 - 2 * y1 + y2
                shift = 0.5 * (y0 - y2) / den if den != 0 else 0.0
                out.append(t[a + p] + shift * dt)
    return np.array(out)


def _last_before(times: np.ndarray, anchors: np.ndarray) -> np.ndarray:
    """For each anchor, the last of ``times`` before it and after the anchor before (the entry
    of a stroke is the last time the hand goes under before it passes the shoulder: a hand
    that dips in during the recovery and comes out again has not entered). No anchors:
    ``times``."""
    if len(anchors) == 0:
        return times
    out = []
    for prev, a in zip(np.r_[-np.inf, anchors[:-1]], anchors, strict=True):
        inside = times[(times > prev) & (times < a)]
        if inside.size:
            out.append(inside[-1])
    return np.array(out)


def _first_after(times: np.ndarray, anchors: np.ndarray) -> np.ndarray:
    """For each anchor, the first of ``times`` after it and before the next anchor (the exit
    of a stroke is the first time the hand comes out after passing the shoulder). No anchors:
    ``times``."""
    if len(anchors) == 0:
        return times
    out = []
    for a, nxt in zip(anchors, np.r_[anchors[1:], np.inf], strict=True):
        inside = times[(times > a) & (times < nxt)]
        if inside.size:
            out.append(inside[0])
    return np.array(out)


def _either(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """[T,2] ``a``, with ``b`` where ``a`` is unknown."""
    return np.where(np.isfinite(a), a, b)


def _hand(points: np.ndarray, names: tuple[str, ...], side: str) -> np.ndarray:
    """[T,2] the hand; where it is not tracked, the wrist plus the hand's offset from it
    (interpolated in time between the frames that see both: a hand seen every other frame
    would otherwise jump by the hand's length between the two and make crossings that are
    not there), or the wrist alone where no frame sees both."""
    wrist = point(points, names, f"{side}_wrist")
    if f"{side}_hand" not in names:
        return wrist
    hand = point(points, names, f"{side}_hand")
    both = np.isfinite(hand).all(axis=1) & np.isfinite(wrist).all(axis=1)
    if not both.any():
        return np.where(np.isfinite(hand), hand, wrist)
    k = np.arange(len(hand))
    offset = np.stack([np.interp(k, k[both], (hand - wrist)[both, c]) for c in range(2)], 1)
    return np.where(np.isfinite(hand), hand, wrist + offset)


def detect_events(t: np.ndarray, points: np.ndarray, names: tuple[str, ...] | list[str],
                  period_s: float, height: np.ndarray | None = None,
                  settings: DetectorSettings | None = None) -> Events:
    """The events of the module docstring, from swimmer-frame points [T,K,2] (x' forward, y'
    up; raw, not gap-filled or smoothed) at times ``t`` [T] s, given the stroke period (s, see
    :func:`app.analysis.cycles.stroke_period`). ``height`` [T,K]: each keypoint's height above
    the water line in the points' unit (None: unknown, so no entry or exit)."""
    s = settings or DetectorSettings()
    names = tuple(names)
    t = np.asarray(t, dtype=float)
    points = np.asarray(points, dtype=float)
    scale = trunk_length(points, names)

    def prep(x: np.ndarray) -> np.ndarray:
        return smooth(fill_short_gaps(x, t, s.max_gap_s), t, s.smooth_s)

    ev = Events(period_s=float(period_s))
    other = {"l": "r", "r": "l"}
    for side in "lr":
        hand = _hand(points, names, side)
        # the far shoulder and hip hide behind the body from a side camera: the near ones
        # stand in (seen from the side they nearly coincide)
        shoulder = _either(point(points, names, f"{side}_shoulder"),
                           point(points, names, f"{other[side]}_shoulder"))
        hip = _either(point(points, names, f"{side}_hip"),
                      point(points, names, f"{other[side]}_hip"))
        ahead = prep(hand[:, 0] - shoulder[:, 0])
        ahead_hip = prep(hand[:, 0] - hip[:, 0])
        below = prep(shoulder[:, 1] - hand[:, 1])
        far = s.prominence * scale
        leave = s.depart * scale
        ev.times[f"{side}_sweep_start"] = turning_points(t, ahead, far, 0.5 * period_s, leave)
        ev.times[f"{side}_sweep_end"] = turning_points(t, -ahead, far, 0.5 * period_s, leave)
        ev.times[f"{side}_deepest"] = turning_points(t, below, far, 0.5 * period_s, leave)
        ev.times[f"{side}_under_shoulder"] = crossings(t, ahead, s.band * scale, True)
        ev.times[f"{side}_past_hip"] = crossings(t, ahead_hip, s.band * scale, True)
        if height is not None:
            h_idx = [names.index(f"{side}_hand")] if f"{side}_hand" in names else []
            h_idx = h_idx or [names.index(f"{side}_wrist")]
            h = prep(np.asarray(height, dtype=float)[:, h_idx[0]])
            dwell = s.dwell * period_s
            pulls = ev.times[f"{side}_under_shoulder"]
            ev.times[f"{side}_entry"] = _last_before(
                crossings(t, h, s.band * scale, True, dwell), pulls)
            ev.times[f"{side}_exit"] = _first_after(
                crossings(t, h, s.band * scale, False, dwell), pulls)
        ankle = point(points, names, f"{side}_ankle")
        beat = prep(ankle[:, 1] - hip[:, 1])
        kick = s.kick_prominence * scale
        ev.times[f"{side}_kick_up"] = turning_points(t, beat, kick, 0.15 * period_s)
        ev.times[f"{side}_kick_down"] = turning_points(t, -beat, kick, 0.15 * period_s)
    return ev
