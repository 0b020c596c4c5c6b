"""The reference strokes over 25 m (surface drag, v = 8, default cycles): each reaches the
target without flipping, at a human swimmer's speed (DESIGN.md; issue 3)."""

from __future__ import annotations

import pytest

from sim import SwimConfig, simulate

# style: (minimum mean speed in m/s; elite swimmers reach about 2.0, 1.9, 1.9 and 1.7)
THRESHOLDS = {"front_crawl": 1.0, "backstroke": 0.9, "breaststroke": 0.7}


@pytest.fixture(scope="module")
def summaries():
    return {style: simulate(SwimConfig(style=style, distance_m=25.0)).metadata["summary"]
            for style in THRESHOLDS}


@pytest.mark.slow
@pytest.mark.parametrize("style", sorted(THRESHOLDS))
def test_style_swims_25_m(summaries, style):
    s = summaries[style]
    print(f"\n{style}: {s}")
    assert s["reached_target"]
    assert s["max_roll_deg"] < 90.0  # prone stays prone, supine stays supine
    assert s["mean_speed_mps"] >= THRESHOLDS[style]
    assert s["stroke_rate_cpm"] > 0
