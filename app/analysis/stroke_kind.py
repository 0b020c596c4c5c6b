"""Whether the swimmer's arms keep the reference's timing: footage of an alternating stroke
(front crawl, backstroke) analysed against a simultaneous one's reference (butterfly,
breaststroke), or the reverse, is said to be, not reported as a list of faults.

The feature is the arms' lag: how far into the cycle the right arm's end of the backward sweep
follows the left's (0 together, 0.5 half a cycle apart), measured by the same event detector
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


def arm_lag(events, period_s: float) -> float | None:
    """The median lag (0..0.5 of the cycle) from each left end of the backward sweep to the
    next right one, in :class:`app.analysis.events.Events`; None with fewer than two each."""
    left, right = events["l_sweep_end"], events["r_sweep_end"]
    if len(left) < 2 or len(right) < 2 or not np.isfinite(period_s) or period_s <= 0:
        return None
    lags = np.array([((right[right > x] - x).min() / period_s) % 1.0 for x in left
                     if (right > x).any()])
    if lags.size == 0:
        return None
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
