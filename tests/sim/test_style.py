"""Style files: loading, alternation of the arms, and the errors bad ones get."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim.errors import ConfigError
from sim.style import available_styles, load_style, styles_dir

STYLES = ["backstroke", "breaststroke", "butterfly", "front_crawl"]


def test_the_four_styles_load(body):
    assert available_styles() == STYLES
    for name in STYLES:
        style = load_style(name, body)
        assert style.n_poses >= 6
        # every DOF on exactly one clock
        on_clocks = sorted(n for c in style.clocks for n in c.dofs)
        assert on_clocks == sorted(d.name for d in body.dofs)
        assert sum(style.shares) == pytest.approx(1.0)
        assert style.orientation == ("supine" if name == "backstroke" else "prone")


def test_alternating_arms_are_half_a_cycle_apart(body):
    """Whatever the key-poses' shares: the right limbs hold at t what the left held at
    t - cycle / 2."""
    for name in ("front_crawl", "backstroke"):
        style = load_style(name, body)
        T = style.cycle_duration_s
        for t in np.linspace(T, 3 * T, 97) + 1.23e-3:  # off the key-poses' boundaries
            now, before = style.targets_at(t), style.targets_at(t - T / 2)
            for dof, value in now.items():
                if dof.startswith("r_"):
                    assert value == before["l_" + dof[2:]], (name, t, dof)


def test_symmetric_styles_move_both_sides_together(body):
    for name in ("butterfly", "breaststroke"):
        style = load_style(name, body)
        for t in np.linspace(0, 2 * style.cycle_duration_s, 97):
            targets = style.targets_at(t)
            for dof, value in targets.items():
                if dof.startswith("l_"):
                    assert targets["r_" + dof[2:]] == value


def test_unknown_style_lists_the_available_ones(body):
    with pytest.raises(ConfigError, match="unknown style 'frog'; available: backstroke, "
                                          "breaststroke, butterfly, front_crawl"):
        load_style("frog", body)


def _edited_style(tmp_path, old, new, name="front_crawl"):
    text = (styles_dir() / f"{name}.yaml").read_text()
    assert text.count(old) >= 1
    line = text[: text.index(old)].count("\n") + 1
    path = tmp_path / "style.yaml"
    path.write_text(text.replace(old, new, 1))
    return path, line


def test_key_pose_with_unknown_joint(tmp_path, body):
    path, line = _edited_style(tmp_path, "l_elbow_flexion: 49.7", "l_elbw_flexion: 49.7")
    with pytest.raises(ConfigError) as e:
        load_style(path, body)
    msg = str(e.value)
    assert msg.startswith(f"{path}:{line}: key_poses.0.targets.l_elbw_flexion: key-pose 0 "
                          f"(entry): unknown joint 'l_elbw_flexion'"), msg


def test_key_pose_outside_joint_limits(tmp_path, body):
    path, line = _edited_style(tmp_path, "l_shoulder_flexion: 5.4", "l_shoulder_flexion: 200")
    with pytest.raises(ConfigError) as e:
        load_style(path, body)
    assert str(e.value).startswith(
        f"{path}:{line}: key_poses.0.targets.l_shoulder_flexion: key-pose 0 (entry): 200.0 "
        f"degrees is outside the limits of l_shoulder_flexion [-60, 180]"), str(e.value)


@pytest.mark.parametrize("cycle", [0.0, -1.0, math.inf])
def test_non_positive_cycle(body, cycle):
    with pytest.raises(ConfigError, match="--cycle must be a positive duration"):
        load_style("front_crawl", body, cycle)


def test_cycle_duration_in_file_must_be_positive(tmp_path, body):
    path, line = _edited_style(tmp_path, "cycle_duration_s: 1.2587", "cycle_duration_s: 0")
    with pytest.raises(ConfigError, match=rf"{path}:{line}: cycle_duration_s: Input should be "
                                          r"greater than 0"):
        load_style(path, body)


def test_right_side_in_alternating_style_is_refused(tmp_path, body):
    path, _ = _edited_style(tmp_path, "l_elbow_flexion: 49.7", "r_elbow_flexion: 49.7")
    with pytest.raises(ConfigError, match="an alternating style gives the left side only"):
        load_style(path, body)


def _shared_style(tmp_path, shares, legs=""):
    """A two-pose symmetric style with the given shares (None: no share key)."""
    poses = "".join(
        f"  - phase: p{i}\n" + (f"    share: {s}\n" if s is not None else "")
        + f"    targets: {{elbow_flexion: {10 * (i + 1)}}}\n"
        for i, s in enumerate(shares))
    path = tmp_path / "shared.yaml"
    path.write_text("orientation: prone\ncycle_duration_s: 1.0\nalternate: false\n"
                    "breathing: butterfly_every_stroke\nkey_poses:\n" + poses + legs)
    return path


def test_each_key_pose_holds_for_its_share(tmp_path, body):
    style = load_style(_shared_style(tmp_path, [0.3, 0.5, 0.2]), body, 2.0)
    assert style.shares == pytest.approx((0.3, 0.5, 0.2))
    # a 2 s cycle: pose 0 in [0, 0.6), pose 1 in [0.6, 1.6), pose 2 in [1.6, 2.0)
    assert [style.pose_index(t) for t in (0.0, 0.59, 0.61, 1.59, 1.61, 1.99, 2.01)] == \
        [0, 0, 1, 1, 2, 2, 0]
    assert load_style(_shared_style(tmp_path, [None, None]), body).shares == (0.5, 0.5)


def test_shares_must_cover_the_cycle(tmp_path, body):
    path = _shared_style(tmp_path, [0.3, 0.5])
    with pytest.raises(ConfigError, match=rf"{path}:7: key_poses.0.share: the key-poses' shares "
                                          r"add up to 0.800; they must add up to 1"):
        load_style(path, body)
    path = _shared_style(tmp_path, [0.3, None])
    with pytest.raises(ConfigError, match=r"give every key-pose a share of the cycle, or none"):
        load_style(path, body)


def test_legs_keep_their_own_time(tmp_path, body):
    legs = ("legs:\n  per_cycle: 3\n  key_poses:\n"
            "    - {phase: down, targets: {knee_flexion: 30}}\n"
            "    - {phase: up, targets: {knee_flexion: 5}}\n")
    style = load_style(_shared_style(tmp_path, [0.25, 0.75], legs), body, 1.2)
    knee = [math.degrees(style.targets_at(t)["l_knee_flexion"]) for t in
            np.arange(12) * 0.1 + 0.05]
    assert knee == pytest.approx([30, 30, 5, 5] * 3)  # three kicks a cycle, 0.2 s each beat
    bad = legs.replace("knee_flexion: 30", "elbow_flexion: 30")
    with pytest.raises(ConfigError, match="legs: key-poses drive hip, knee, ankle only"):
        load_style(_shared_style(tmp_path, [0.25, 0.75], bad), body)


def test_a_key_pose_may_hold_the_body_rolled(tmp_path, body):
    """``body_roll`` (degrees, left side up) is the pelvis roll balance holds in that key-pose;
    none given is flat, and the legs' key-poses may not give one."""
    path = _shared_style(tmp_path, [0.5, 0.5])
    text = path.read_text().replace("    share: 0.5\n", "    share: 0.5\n    body_roll: 20\n", 1)
    path.write_text(text)
    style = load_style(path, body)
    assert style.body_roll_rad == pytest.approx((math.radians(20), 0.0))
    legs = ("legs:\n  per_cycle: 2\n  key_poses:\n"
            "    - {phase: down, body_roll: 5, targets: {knee_flexion: 30}}\n"
            "    - {phase: up, targets: {knee_flexion: 5}}\n")
    with pytest.raises(ConfigError, match="the body's roll belongs to the stroke's key-poses"):
        load_style(_shared_style(tmp_path, [0.5, 0.5], legs), body)


def test_a_style_posed_for_a_ball_shoulder_gets_one(tmp_path, swimmer_cfg):
    """``ball_joints`` names the joints a style's key-poses were posed for as ball joints: its
    body has them, whatever swimmer.yaml says; a joint the joint set cannot make one is refused
    at its line."""
    from sim.style import body_for_style

    path = _shared_style(tmp_path, [0.5, 0.5])
    path.write_text(path.read_text() + "ball_joints: [shoulder]\n")
    assert {s.joint_name for s in body_for_style(swimmer_cfg, path).segments if s.ball} == \
        {"l_shoulder", "r_shoulder"}
    plain = _shared_style(tmp_path / "..", [0.5, 0.5])  # no ball_joints: swimmer.yaml's
    assert any(s.ball for s in body_for_style(swimmer_cfg, plain).segments) == \
        swimmer_cfg.joints["shoulder"].ball
    with pytest.raises(ConfigError, match=r":12: ball_joints.0: shoulder is a ball joint only "
                                          r"with its three DOFs .* joint set 'thesis' gives "
                                          r"flexion, abduction"):
        body_for_style(swimmer_cfg, path, "thesis")
    path.write_text(path.read_text().replace("[shoulder]", "[elbow_x]"))
    with pytest.raises(ConfigError, match=r"ball_joints\.0: unknown joint 'elbow_x'"):
        body_for_style(swimmer_cfg, path)


def test_adaptive_gains_follow_the_cycle(tmp_path, swimmer_cfg):
    """Switched on in the style file, every servo's gain scale is (reference / cycle) **
    exponent: stronger for a shorter cycle, weaker for a longer one, 1 at the reference."""
    import yaml

    from sim.style import body_for_style

    src = styles_dir() / "butterfly.yaml"
    data = yaml.safe_load(src.read_text())
    plain = tmp_path / "plain.yaml"
    plain.write_text(yaml.safe_dump(data, sort_keys=False))
    data["adaptive_gains"] = {"reference_cycle_s": 1.0, "exponent": 1.5}
    adaptive = tmp_path / "adaptive.yaml"
    adaptive.write_text(yaml.safe_dump(data, sort_keys=False))
    body = body_for_style(swimmer_cfg, adaptive)
    for cycle in (0.8, 1.0, 1.6):
        a = load_style(adaptive, body, cycle).gain_scale
        p = load_style(plain, body, cycle).gain_scale
        assert a.keys() == p.keys()
        for k in a:
            assert a[k] == pytest.approx(p[k] * (1.0 / cycle) ** 1.5)
    data["adaptive_gains"] = {"reference_cycle_s": 1.0, "exponent": 0}
    adaptive.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(ConfigError, match=r"adaptive_gains.exponent: .*greater than 0"):
        load_style(adaptive, body)


@pytest.mark.slow
def test_adaptive_gains_change_a_short_cycle_s_swim(tmp_path):
    import yaml

    from sim import SwimConfig, simulate

    data = yaml.safe_load((styles_dir() / "butterfly.yaml").read_text())
    data["adaptive_gains"] = {"reference_cycle_s": 1.0, "exponent": 1.0}
    adaptive = tmp_path / "adaptive.yaml"
    adaptive.write_text(yaml.safe_dump(data, sort_keys=False))
    runs = {}
    for name, style in (("plain", "butterfly"), ("adaptive", str(adaptive))):
        for cycle in (0.8, 1.0):
            s = simulate(SwimConfig(style=style, distance_m=10.0, cycle_duration_s=cycle))
            runs[name, cycle] = s.metadata["summary"]
    # at the reference cycle the same swim; away from it, another (stronger servos)
    assert runs["adaptive", 1.0]["mean_speed_mps"] == runs["plain", 1.0]["mean_speed_mps"]
    assert runs["adaptive", 0.8]["mean_speed_mps"] != runs["plain", 0.8]["mean_speed_mps"]
    assert runs["adaptive", 0.8]["servo_work_j"] != runs["plain", 0.8]["servo_work_j"]
