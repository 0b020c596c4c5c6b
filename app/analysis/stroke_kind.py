"""Whether the swimmer's arms keep the reference's timing: footage of an alternating stroke
(front crawl, backstroke) analysed against a simultaneous one's reference (butterfly,
breaststroke), or the reverse, is said to be, not reported as a list of faults.

The feature is the arms' lag: how far into the cycle the right arm's events follow the left's
(0 together, 0.5 half a cycle apart; pooled over several events), measured by the same event
detector
on the observed track and on the reference through the same camera. The thresholds are data
(``style_check`` in ``sample_configs/analysis.yaml``). The comparison calls :func:`mismatch`
with both lags: a warning only when they fall on different sides, so an edited style keeps its
own timing.

Not told apart (measured, and left): prone from supine, and butterfly from breaststroke. The
hand's recovery height above the shoulder separates them in 3D (crawl 0.31, backstroke 0.81,
butterfly 0.47, breaststroke 0.26 trunk lengths, 95th percentile), but through a camera it
depends on which arm the camera sees and on the pose model's guesses for the far one: on the
deck camera's footage it ranked a butterfly above its own reference by 0.44 trunk lengths.
"""

from __future__ import annotations

import numpy as np

# the arm events whose left-right lags are pooled: each arm's stroke is seen in several of
# them, so a hand the body hides for part of its stroke still gives its lag in the others
LAG_EVENTS = ("sweep_end", "under_shoulder", "sweep_start", "deepest", "entry", "exit")


def arm_lag(events, period_s: float) -> float | None:
    """The median lag (0..0.5 of the cycle) from each left arm event to the next right one
    of the same kind within one period, over the events of :data:`LAG_EVENTS`, in
    :class:`app.analysis.events.Events`; None with fewer than two such pairs. (A right event
    more than a period later is not this stroke's: a hand hidden for strokes would pair
    with one far on and give any lag.)"""
    if not np.isfinite(period_s) or period_s <= 0:
        return None
    lags = []
    for event in LAG_EVENTS:
        left, right = events[f"l_{event}"], events[f"r_{event}"]
        for x in left:
            nxt = right[(right > x) & (right <= x + period_s)]
            if nxt.size:
                lags.append(((nxt.min() - x) / period_s) % 1.0)
    if len(lags) < 2:
        return None
    lags = np.array(lags)
    return float(np.median(np.minimum(lags, 1.0 - lags)))


def together(lag: float | None, check) -> bool | None:
    """True for arms together (lag at most ``check.together_lag``), False alternating (at least
    ``check.apart_lag``), None unknown or in between."""
    if lag is None:
        return None
    return True if lag <= check.together_lag else False if lag >= check.apart_lag else None


def mismatch(observed_lag: float | None, reference_lag: float | None, style_name: str,
             check) -> str | None:
    """A warning naming the strokes the observed arm timing belongs to when the reference's is
    the other; else None. ``check``: :class:`app.analysis.config.StyleCheck`."""
    seen, want = together(observed_lag, check), together(reference_lag, check)
    if seen is None or want is None or seen == want:
        return None
    looks = "butterfly or breaststroke" if seen else "front crawl or backstroke"
    how = "together" if seen else "alternately"
    return (f"the arms move {how} (the right arm {observed_lag:.2f} of a cycle after the left; "
            f"the {style_name} reference: {reference_lag:.2f}): this footage looks like "
            f"{looks}, not {style_name}; analyse it with that style")
