"""Joint angles: a stick figure built by forward kinematics from known angles gives them back,
from either side of the pool and prone or supine; a turning arm never jumps by 360 degrees;
a definition naming an unknown keypoint is a config error with its line."""

from __future__ import annotations

import numpy as np
import pytest

from app.analysis.angles import (
    circular_mean_deg,
    joint_angles,
    sagittal_frame,
    swimmer_frame,
    wrap180,
)
from app.analysis.config import AnalysisConfig
from common.errors import ConfigError
from vision.keypoints import SKELETON

CFG = AnalysisConfig.load()


def _rot(v: np.ndarray, deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def figure(angles: dict[str, float], supine: bool = False) -> np.ndarray:
    """[K,2] a swimmer-frame stick figure (x' forward, y' up) with the given angles, built by
    forward kinematics from the definitions' own words, not from the code under test."""
    body = -1.0 if supine else 1.0  # a body angle turns the other way for a supine swimmer
    p = {}
    trunk = _rot(np.array([1.0, 0.0]), angles["trunk"])
    hip_c, sh_c = np.zeros(2), 0.5 * trunk
    down = -trunk  # shoulder centre -> hip centre
    for side, dy in (("l", 0.02), ("r", -0.02)):
        p[f"{side}_shoulder"] = sh_c + np.array([0.0, dy])
        p[f"{side}_hip"] = hip_c + np.array([0.0, dy])
    for side in "lr":
        arm = _rot(down, body * angles[f"{side}_shoulder"])
        p[f"{side}_elbow"] = p[f"{side}_shoulder"] + 0.3 * arm
        fore = _rot(arm, body * angles[f"{side}_elbow"])
        p[f"{side}_wrist"] = p[f"{side}_elbow"] + 0.28 * fore
        p[f"{side}_hand"] = p[f"{side}_wrist"] + 0.08 * fore
        thigh = _rot(down, body * angles[f"{side}_hip"])
        p[f"{side}_knee"] = p[f"{side}_hip"] + 0.45 * thigh
        shank = _rot(thigh, -body * angles[f"{side}_knee"])
        p[f"{side}_ankle"] = p[f"{side}_knee"] + 0.43 * shank
        foot = _rot(shank, -body * (angles[f"{side}_ankle"] - 90.0))
        p[f"{side}_toe"] = p[f"{side}_ankle"] + 0.2 * foot
    p["neck"] = sh_c
    p["head"] = sh_c + 0.22 * _rot(trunk, body * angles["head"])
    return np.array([p[n] for n in SKELETON])


POSE = {"l_shoulder": 150.0, "r_shoulder": 20.0, "l_elbow": 35.0, "r_elbow": -60.0,
        "l_hip": 12.0, "r_hip": -8.0, "l_knee": 40.0, "r_knee": 5.0, "l_ankle": 60.0,
        "r_ankle": 75.0, "trunk": 6.0, "head": 15.0}


def _pixels(fig: np.ndarray, mirror: bool) -> np.ndarray:
    """The figure as a camera would see it: 400 px/m, y down, from either side of the lane."""
    x = fig[..., 0] * 400.0
    return np.stack([(640.0 - x) if mirror else (640.0 + x), 360.0 - fig[..., 1] * 400.0], -1)


@pytest.mark.parametrize("supine", [False, True])
@pytest.mark.parametrize("mirror", [False, True])
def test_a_figure_of_known_angles_gives_them_back(supine, mirror):
    pixels = _pixels(figure(POSE, supine), mirror)[None]
    got = joint_angles(swimmer_frame(pixels, SKELETON), SKELETON, CFG, supine=supine)
    assert set(got) == set(POSE)
    for name, want in POSE.items():
        assert float(wrap180(got[name][0] - want)) == pytest.approx(0.0, abs=1e-6), name


def test_left_and_right_stay_the_swimmers_own_whichever_side_films():
    a = joint_angles(swimmer_frame(_pixels(figure(POSE), False)[None], SKELETON), SKELETON, CFG)
    b = joint_angles(swimmer_frame(_pixels(figure(POSE), True)[None], SKELETON), SKELETON, CFG)
    assert a["l_elbow"][0] == pytest.approx(35.0) and b["l_elbow"][0] == pytest.approx(35.0)
    assert a["r_elbow"][0] == pytest.approx(-60.0) and b["r_elbow"][0] == pytest.approx(-60.0)


def test_a_turning_arm_never_jumps_and_reports_in_its_range():
    turns = np.linspace(-80.0, 640.0, 300)  # two full turns of the left arm
    frames = [figure({**POSE, "l_shoulder": s}) for s in turns]
    got = joint_angles(swimmer_frame(_pixels(np.array(frames), False), SKELETON), SKELETON,
                       CFG)["l_shoulder"]
    assert np.max(np.abs(np.diff(got))) < 3.0  # the step is 2.4 deg: no 360 jump anywhere
    np.testing.assert_allclose(wrap180(got - turns), 0.0, atol=1e-6)
    lo, hi = CFG.angles["l_shoulder"].range_deg
    assert lo <= np.median(got) < hi


def test_missing_points_give_nan_and_do_not_break_the_unwrap():
    turns = np.linspace(0.0, 400.0, 100)
    pix = _pixels(np.array([figure({**POSE, "l_shoulder": s}) for s in turns]), False)
    pix[40:55, SKELETON.index("l_elbow")] = np.nan
    got = joint_angles(swimmer_frame(pix, SKELETON), SKELETON, CFG)["l_shoulder"]
    assert np.isnan(got[40:55]).all() and np.isfinite(got[:40]).all()
    np.testing.assert_allclose(wrap180(got[55:] - turns[55:]), 0.0, atol=1e-6)
    assert np.all(np.abs(np.diff(got[55:])) < 5.0)


def test_sagittal_frame_of_3d_points_matches_a_side_camera():
    fig = figure(POSE)  # x' forward, y' up: as 3D pool points heading -x at y = 1.5 m
    pts = np.stack([10.0 - fig[:, 0], np.full(len(fig), 1.5), fig[:, 1] - 0.3], -1)[None]
    got = joint_angles(sagittal_frame(pts, SKELETON), SKELETON, CFG)
    for name, want in POSE.items():
        assert float(wrap180(got[name][0] - want)) == pytest.approx(0.0, abs=1e-6), name


def test_circular_mean_across_the_cut():
    assert circular_mean_deg(np.array([170.0, -170.0, np.nan])) == pytest.approx(-180.0)


def test_an_angle_naming_an_unknown_keypoint_is_a_config_error(edited_config):
    path, line = edited_config("analysis.yaml", "to: [l_elbow, l_wrist]",
                               "to: [l_elbow, l_wirst]")
    with pytest.raises(ConfigError, match=rf"analysis.yaml:{line}: angles.l_elbow.to: unknown "
                                          r"keypoint 'l_wirst'"):
        AnalysisConfig.load(path)


def test_an_unwrapped_angle_is_reported_in_its_range():
    """A time series unwrapped through full turns (a rolling crawl's elbow seen from the deck
    ran to -547) is reported in [low, low + 360), as the side-by-side's band shows it."""
    from app.analysis.angles import in_range_deg

    np.testing.assert_allclose(in_range_deg([-396.0, -547.0, 180.0, -180.0], -180.0),
                               [-36.0, 173.0, -180.0, -180.0])
    np.testing.assert_allclose(in_range_deg(450.0, -90.0), 90.0)
    assert np.isnan(in_range_deg(np.nan, -180.0))
