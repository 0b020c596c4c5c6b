"""The reference strokes over 25 m (surface drag, v = 8, default cycles): each reaches the
target without flipping, at a human swimmer's speed (DESIGN.md; issue 3)."""

from __future__ import annotations

import pytest

from sim import SwimConfig, simulate
from sim.body import build_body
from sim.config import SwimmerConfig
from sim.style import load_style

# style: (minimum mean speed in m/s; elite swimmers reach about 2.0, 1.9, 1.9 and 1.7)
THRESHOLDS = {"front_crawl": 1.0, "backstroke": 0.9, "butterfly": 0.9, "breaststroke": 0.7}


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
    # the stroke rate found in the hands' motion is the state machine's 60 / cycle
    cycle = load_style(style, build_body(SwimmerConfig.load())).cycle_duration_s
    assert s["stroke_rate_cpm"] == pytest.approx(60.0 / cycle, rel=0.02)


@pytest.mark.slow
def test_speed_varies_less_in_crawl_and_backstroke(summaries):
    """Craig & Pendergast (1979): intra-cycle speed varies about 15-20% in crawl and
    backstroke, 45-50% in butterfly and breaststroke."""
    # Measured at 25 m (the shipped styles, the human float): speed_cv crawl 0.151, backstroke
    # 0.118, butterfly 0.164, breaststroke 0.538: it holds, but the butterfly only just (its
    # published 45-50% is far from its 16%).
    cv = {s: summaries[s]["speed_cv"] for s in summaries}
    print(f"\nspeed cv: {cv}")
    assert max(cv["front_crawl"], cv["backstroke"]) < min(cv["butterfly"], cv["breaststroke"])
