"""Breathing: the torso density follows the piecewise-linear pattern, and changes buoyancy."""

from __future__ import annotations

import numpy as np
import pytest

from sim.breathing import load_breathing
from sim.config import SwimmerConfig
from sim.errors import ConfigError
from sim.swim import SwimConfig, simulate


def _reference_density(t, pattern, n_poses, pose_s, inhaled, exhaled):
    """The pattern's piecewise-linear function, built from its breakpoints with np.interp."""
    states = np.asarray(t) / pose_s
    slot = pattern.strokes_per_pattern * n_poses / pattern.inhales_per_pattern
    a, b = pattern.inhale_offset_states, pattern.exhale_offset_states
    x = np.array([a - slot, b - slot, a, b, a + slot])
    y = np.array([exhaled, inhaled, exhaled, inhaled, exhaled])
    within = (states - a) % slot + a  # fold into one breath [a, a + slot)
    return np.interp(within, x, y)


@pytest.mark.parametrize("pattern", ["crawl_bilateral", "crawl_every_4th"])
def test_recorded_density_is_the_piecewise_function_at_every_sample(pattern):
    traj = simulate(SwimConfig(style="front_crawl", seconds=12.0, breathing=pattern))
    meta = traj.metadata
    n_poses = len(traj.phase_names)
    pose_s = meta["cycle_duration_s"] / n_poses
    lungs = SwimmerConfig.load().lungs_density()  # the default preset's
    inhaled, exhaled = lungs.inhaled_density_kg_m3, lungs.exhaled_density_kg_m3
    br = load_breathing(pattern, n_poses, pose_s, inhaled, exhaled)
    want = _reference_density(traj.t, br.pattern, n_poses, pose_s, inhaled, exhaled)
    assert traj.torso_density == pytest.approx(want, abs=1e-9)
    assert traj.torso_density.min() == pytest.approx(inhaled, abs=2.0)
    assert traj.torso_density.max() == pytest.approx(exhaled, abs=2.0)


def test_the_thesis_lungs_preset_breathes_610_to_710():
    traj = simulate(SwimConfig(style="front_crawl", seconds=4.0, breathing="crawl_bilateral",
                               lungs_preset="thesis"))
    assert traj.torso_density.min() == pytest.approx(610.0, abs=2.0)
    assert traj.torso_density.max() == pytest.approx(710.0, abs=2.0)
    assert traj.metadata["summary"]["lungs_preset"] == "thesis"


def test_breathing_patterns_change_how_high_the_torso_floats():
    """Lungs mostly empty (a breath every 4th stroke) float the torso lower than full lungs
    (off: the inhaled density throughout), measurably."""
    heights = {}
    for pattern in ("off", "crawl_every_4th"):
        traj = simulate(SwimConfig(style="front_crawl", seconds=12.0, breathing=pattern))
        z = traj.box_pos[:, traj.box_names.index("torso"), 2]
        heights[pattern] = float(z[traj.t > 4.0].mean())
    print(f"\nmean torso height: {heights}")
    assert heights["off"] - heights["crawl_every_4th"] > 0.005


def test_unknown_pattern_lists_the_presets():
    with pytest.raises(ConfigError, match="unknown breathing pattern 'gasp'; available: off, "
                                          "butterfly_every_stroke"):
        load_breathing("gasp", 6, 0.2, 610, 710)
