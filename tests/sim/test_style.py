"""Style files: loading, alternation of the arms, and the errors bad ones get."""

from __future__ import annotations

import math

import pytest

from sim.errors import ConfigError
from sim.style import available_styles, load_style, styles_dir

STYLES = ["backstroke", "breaststroke", "butterfly", "front_crawl"]


def test_the_four_styles_load(body):
    assert available_styles() == STYLES
    for name in STYLES:
        style = load_style(name, body)
        assert style.n_poses >= 6
        assert all(set(t) == {d.name for d in body.dofs} for t in style.targets)
        assert style.orientation == ("supine" if name == "backstroke" else "prone")


def test_alternating_arms_are_half_a_cycle_apart(body):
    style = load_style("front_crawl", body)
    n = style.n_poses
    for i in range(n):
        later = style.targets[(i + n // 2) % n]
        for dof, value in style.targets[i].items():
            if dof.startswith("r_"):
                assert value == later["l_" + dof[2:]], (i, dof)


def test_symmetric_styles_move_both_sides_together(body):
    for name in ("butterfly", "breaststroke"):
        for targets in load_style(name, body).targets:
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
    path, line = _edited_style(tmp_path, "l_elbow_flexion: 5", "l_elbw_flexion: 5")
    with pytest.raises(ConfigError) as e:
        load_style(path, body)
    msg = str(e.value)
    assert msg.startswith(f"{path}:{line}: key_poses.0.targets.l_elbw_flexion: key-pose 0 "
                          f"(entry): unknown joint 'l_elbw_flexion'"), msg


def test_key_pose_outside_joint_limits(tmp_path, body):
    path, line = _edited_style(tmp_path, "l_shoulder_flexion: 170", "l_shoulder_flexion: 200")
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
    path, line = _edited_style(tmp_path, "cycle_duration_s: 1.3", "cycle_duration_s: 0")
    with pytest.raises(ConfigError, match=rf"{path}:{line}: cycle_duration_s: Input should be "
                                          r"greater than 0"):
        load_style(path, body)


def test_right_side_in_alternating_style_is_refused(tmp_path, body):
    path, _ = _edited_style(tmp_path, "l_elbow_flexion: 5", "r_elbow_flexion: 5")
    with pytest.raises(ConfigError, match="an alternating style gives the left side only"):
        load_style(path, body)
