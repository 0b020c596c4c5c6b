"""Swims: the Trajectory contract, stroke rate, steering, determinism, bad requests."""

from __future__ import annotations

import numpy as np
import pytest

from sim import SwimConfig, Trajectory, simulate
from sim.errors import ConfigError
from sim.trajectory import TrajectoryError


@pytest.fixture(scope="module")
def crawl():
    return simulate(SwimConfig(style="front_crawl", seconds=10.0))


def test_trajectory_holds_the_contract(crawl, body):
    T = len(crawl)
    assert crawl.box_pos.shape == (T, 15, 3) and crawl.box_quat.shape == (T, 15, 4)
    assert crawl.box_half_size.shape == (15, 3)
    assert crawl.keypoints.shape == (T, 18, 3) and len(crawl.keypoint_names) == 18
    assert crawl.joint_angles.shape == (T, len(body.dofs))
    assert set(crawl.key_pose) == set(range(len(crawl.phase_names)))
    assert crawl.cycle[-1] == int(10.0 // crawl.metadata["cycle_duration_s"])
    assert np.all(np.diff(crawl.t) > 0) and np.isfinite(crawl.keypoints).all()
    np.testing.assert_allclose(np.linalg.norm(crawl.box_quat, axis=2), 1.0, atol=1e-9)
    for key in ("style", "cycle_duration_s", "voxels_per_axis", "fluid_model", "breathing",
                "config", "summary"):
        assert key in crawl.metadata


def test_stroke_rate_is_measured_from_the_hands(crawl):
    """60 / cycle_duration within 2%, found in the hand's motion, not the state machine."""
    s = crawl.metadata["summary"]
    expected = 60.0 / crawl.metadata["cycle_duration_s"]
    assert s["stroke_rate_cpm"] == pytest.approx(expected, rel=0.02)


def test_save_and_load_round_trip(crawl, tmp_path):
    path = crawl.save(tmp_path / "crawl.npz")
    back = Trajectory.load(path)
    for name in ("t", "box_pos", "keypoints", "joint_angles", "key_pose", "torso_density"):
        np.testing.assert_array_equal(getattr(back, name), getattr(crawl, name))
    assert back.keypoint_names == crawl.keypoint_names and back.metadata == crawl.metadata
    assert [p.name for p in tmp_path.iterdir()] == ["crawl.npz"]  # no temporary left


def test_loading_something_else_fails_clearly(tmp_path):
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip")
    with pytest.raises(TrajectoryError, match="not a readable trajectory"):
        Trajectory.load(junk)
    other = tmp_path / "other.npz"
    np.savez(other, x=np.zeros(3))
    with pytest.raises(TrajectoryError, match="not a strokelab trajectory"):
        Trajectory.load(other)
    with pytest.raises(TrajectoryError, match="no such trajectory file"):
        Trajectory.load(tmp_path / "missing.npz")


def test_same_config_same_swim():
    a = simulate(SwimConfig(style="butterfly", seconds=3.0))
    b = simulate(SwimConfig(style="butterfly", seconds=3.0))
    np.testing.assert_array_equal(a.joint_angles, b.joint_angles)
    np.testing.assert_array_equal(a.box_pos, b.box_pos)


@pytest.mark.parametrize(("kw", "message"), [
    ({"distance_m": 60.0}, "--distance 60 m is longer than the pool allows"),
    ({"target_m": (10.0, 20.0)}, "target (10, 20) m from the start lies outside the pool"),
    ({"target_m": (-5.0, 0.0)}, "lies outside the pool"),
])
def test_impossible_swims_are_refused(kw, message):
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace(")", r"\)")):
        simulate(SwimConfig(style="front_crawl", **kw))


@pytest.mark.slow
@pytest.mark.parametrize("target", [(25.0, 5.0), (10.0, 10.0)])
def test_front_crawl_steers_to_a_target(target):
    """(25, 5) and (10, 10), the latter 45 degrees off the starting heading: the swimmer turns
    and its head ends within 1 m of the target."""
    traj = simulate(SwimConfig(style="front_crawl", target_m=target))
    goal = np.array(traj.metadata["target_m"])
    miss = float(np.hypot(*(traj.keypoint("head")[-1, :2] - goal)))
    print(f"\ntarget {target}: head ends {miss:.2f} m from it")
    assert traj.metadata["summary"]["reached_target"]
    assert miss <= 1.0


def test_the_cycle_changes_at_the_next_cycle_start():
    """Controller.set_cycle (the live swim's cycle control): the key-poses go on from the next
    cycle's start at the new duration, without a jump in the cycle count."""
    import itertools
    import math

    from sim.body import build_body
    from sim.breathing import load_breathing
    from sim.config import SwimmerConfig, WaterConfig
    from sim.control import Controller
    from sim.style import load_style
    from sim.swim import SwimSettings
    from sim.world import World

    body = build_body(SwimmerConfig.load())
    style = load_style("butterfly", body)
    world = World(body, WaterConfig.load())
    world.place((5.0, 0.0, 0.0))
    breathing = load_breathing("off", style.n_poses, style.pose_duration_s, 610.0, 710.0)
    c = Controller(world, style, breathing, (20.0, 0.0), SwimSettings.load().feedback())
    T, new = style.cycle_duration_s, 0.8 * style.cycle_duration_s
    starts = []  # times at which each cycle began
    for step in range(round(5 * T / world.dt_s)):
        c.update()
        if step == round(1.3 * T / world.dt_s):
            c.set_cycle(new)
        if not starts or c.cycle_index != len(starts) - 1:
            starts.append(world.data.time)
        world.step()
    d = [b - a for a, b in itertools.pairwise(starts)]
    assert d[0] == pytest.approx(T, abs=0.011)  # cycle 1: the old duration, asked in the middle
    assert d[1] == pytest.approx(T, abs=0.011)
    assert all(x == pytest.approx(new, abs=0.011) for x in d[2:]), d
    assert c.cycle_duration_s == new
    with pytest.raises(ValueError, match="a cycle must be a positive duration"):
        c.set_cycle(math.nan)
