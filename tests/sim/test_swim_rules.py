"""How a swim starts and stops (issue 9): the requests refused, the stop rules and their
reasons, a summary with only finite numbers."""

from __future__ import annotations

import json
import re

import pydantic
import pytest
import yaml

from sim import SwimConfig, simulate
from sim.config import sample_configs_dir
from sim.errors import ConfigError
from sim.swim import STOP_REASONS

SUMMARY_KEYS = {"style", "distance_m", "time_s", "reached_target", "mean_speed_mps", "speed_cv",
                "stroke_rate_cpm", "stroke_length_m", "cycles", "max_roll_deg",
                "realtime_factor", "voxels_per_axis", "fluid_model", "breathing", "stop_reason",
                "stop_detail", "notes", "servo_work_j", "distance_per_kj"}


def _settings(tmp_path, **changes):
    """swim.yaml with some keys changed, written to tmp_path."""
    data = yaml.safe_load((sample_configs_dir() / "swim.yaml").read_text())
    data.update(changes)
    path = tmp_path / "swim.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.mark.parametrize(("kw", "both"), [
    ({"distance_m": 5.0, "seconds": 2.0}, "a distance of 5 m and a time of 2 s"),
    ({"distance_m": 5.0, "target_m": (10.0, 1.0)}, "a distance of 5 m and a target at (10, 1) m"),
    ({"target_m": (10.0, 1.0), "seconds": 3.0}, "a target at (10, 1) m and a time of 3 s"),
])
def test_conflicting_goals_are_refused(kw, both):
    with pytest.raises(pydantic.ValidationError,
                       match=r"give either a distance, a target or seconds, not both") as e:
        SwimConfig(style="front_crawl", **kw)
    assert both in str(e.value)


@pytest.mark.parametrize("kw", [{"distance_m": 1.0}, {"distance_m": 2.0},
                                {"target_m": (1.0, 1.0)}])
def test_too_short_swims_are_refused_with_the_minimum(kw, body):
    # the reach radius + min_cycles cycles at the short-swim speed (swim.yaml), the crawl's
    # own cycle: 1 m + 2 x 1.2587 s x 0.6 m/s = 2.51 m for the shipped crawl
    from sim.style import load_style
    from sim.swim import SwimSettings

    st = SwimSettings.load()
    cycle = load_style("front_crawl", body).cycle_duration_s
    shortest = st.reach_radius_m + st.min_cycles * cycle * st.short_swim_speed_mps
    assert 2.0 < shortest < 3.0  # every kw above is shorter
    with pytest.raises(ConfigError, match=re.escape(
            f"is too short: front_crawl needs at least {shortest:.1f} m to swim "
            f"{st.min_cycles} stroke cycles (reach radius {st.reach_radius_m:g} m + "
            f"{st.min_cycles} x {cycle:g} s x {st.short_swim_speed_mps:g} m/s")):
        simulate(SwimConfig(style="front_crawl", **kw))


def test_a_target_at_the_start_is_refused():
    with pytest.raises(ConfigError, match=r"target \(0, 0\) m is the start itself"):
        simulate(SwimConfig(style="front_crawl", target_m=(0.0, 0.0)))


@pytest.mark.parametrize("cycle", [0.001, 0.3, 5.0, 1e6])
def test_cycles_outside_the_human_range_are_refused(cycle):
    with pytest.raises(ConfigError, match=re.escape(f"--cycle {cycle:g} s is outside the human "
                                                    "range of 0.6-4 s for a stroke cycle")):
        simulate(SwimConfig(style="front_crawl", distance_m=10.0, cycle_duration_s=cycle))


def test_a_short_swim_is_not_stopped_by_the_start():
    """3 m: the head starts 2.4 m from the target and first moves back (the start from rest);
    the "moving away" rule used to end it after 0.5 s."""
    s = simulate(SwimConfig(style="front_crawl", distance_m=3.0)).metadata["summary"]
    print(f"\n3 m: {s['stop_reason']} in {s['time_s']:.1f} s ({s['stop_detail']})")
    assert s["stop_reason"] == "reached" and s["reached_target"]
    assert s["time_s"] > 2.0


def test_the_summary_is_finite_json_with_notes():
    """A swim too short for a stroke rate: None, with the reason in notes; never NaN."""
    s = simulate(SwimConfig(style="front_crawl", seconds=0.3)).metadata["summary"]
    assert SUMMARY_KEYS <= set(s)
    json.dumps(s, allow_nan=False)
    assert s["stroke_rate_cpm"] is None and s["stroke_length_m"] is None
    assert any("stroke rate" in n for n in s["notes"])
    assert s["stop_reason"] == "time_limit" and "0.3 s asked for" in s["stop_detail"]


def test_stroke_rate_agrees_with_cycles_over_time():
    s = simulate(SwimConfig(style="breaststroke", distance_m=10.0)).metadata["summary"]
    counted = 60.0 * s["cycles"] / s["time_s"]
    assert s["stroke_rate_cpm"] == pytest.approx(counted, rel=0.15)
    s = simulate(SwimConfig(style="front_crawl", seconds=8.0,
                            cycle_duration_s=1.0)).metadata["summary"]
    assert s["stroke_rate_cpm"] == pytest.approx(60.0 * s["cycles"] / s["time_s"], rel=0.15)
    assert s["stroke_rate_cpm"] == pytest.approx(60.0, rel=0.03)


def test_a_roll_past_the_limit_stops_the_swim(tmp_path):
    """The crawl rolls ~45 degrees by design: with a 30-degree limit it counts as flipped."""
    settings = _settings(tmp_path, flip_deg={"prone": 30, "supine": 100})
    s = simulate(SwimConfig(style="front_crawl", distance_m=20.0,
                            settings=settings)).metadata["summary"]
    assert s["stop_reason"] == "flipped" and not s["reached_target"]
    assert "from prone (limit 30)" in s["stop_detail"]
    assert s["time_s"] < 5.0 and s["max_roll_deg"] < 35.0


def test_a_wall_stops_the_swim(tmp_path):
    water = yaml.safe_load((sample_configs_dir() / "water.yaml").read_text())
    water["pool"]["length_m"] = 8.0
    path = tmp_path / "water.yaml"
    path.write_text(yaml.safe_dump(water))
    s = simulate(SwimConfig(style="backstroke", seconds=30.0, water=path)).metadata["summary"]
    print(f"\n{s['stop_detail']}")
    assert s["stop_reason"] == "wall" and "far wall" in s["stop_detail"]
    assert s["time_s"] < 15.0


def test_running_out_of_time_is_a_stated_reason(tmp_path):
    settings = _settings(tmp_path, min_speed_mps=5.0)  # 10 m in 2 s: nobody is that fast
    s = simulate(SwimConfig(style="front_crawl", distance_m=10.0,
                            settings=settings)).metadata["summary"]
    assert s["stop_reason"] == "time_limit" and not s["reached_target"]
    assert "did not reach the target in 2 s" in s["stop_detail"]
    assert set(STOP_REASONS) == {"reached", "missed", "wall", "flipped", "time_limit"}


def test_straying_from_the_line_is_a_miss(tmp_path):
    """Without steering (no pattern turns fast enough to be used) the crawl drifts off."""
    data = yaml.safe_load((sample_configs_dir() / "swim.yaml").read_text())
    data["steering"]["min_turn_rate_deg_s"] = 1000.0
    data["max_off_line_m"] = 0.3
    path = tmp_path / "swim.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    traj = simulate(SwimConfig(style="front_crawl", distance_m=40.0, settings=path))
    s = traj.metadata["summary"]
    assert traj.metadata["steering"]["used"] == []
    assert s["stop_reason"] == "missed" and "strayed" in s["stop_detail"]
    assert not s["reached_target"]
