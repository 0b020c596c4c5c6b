"""What a camera can measure: a side view sees the sagittal angles, a frontal view does not;
the body's own boxes hide the far side from a side camera."""

from __future__ import annotations

import numpy as np
import pytest

from app.analysis.config import AnalysisConfig
from app.analysis.view import hidden_keypoints, measurability


@pytest.fixture(scope="module")
def swim():
    from sim import SwimConfig, simulate

    tr = simulate(SwimConfig(style="front_crawl", seconds=6.0))
    # in lane 1, its middle passing the sample side window (x = 25 m)
    shift = np.array([25.0 - float(tr.keypoints[..., 0].mean()), -8.75, 0.0])
    tr.keypoints = tr.keypoints + shift
    tr.box_pos = tr.box_pos + shift
    return tr


def test_a_frontal_camera_cannot_measure_sagittal_angles(swim):
    cfg = AnalysisConfig.load()
    x = float(swim.keypoints[..., 0].mean())
    side = measurability(swim.keypoints, swim.keypoint_names, cfg, np.array([x, -12.55, -0.7]))
    ahead = np.array([float(swim.keypoints[..., 0].max()) + 8.0, -8.75, -0.7])
    front = measurability(swim.keypoints, swim.keypoint_names, cfg, ahead)
    sagittal = ("l_elbow", "r_elbow", "l_knee", "r_knee", "l_hip", "r_hip", "trunk")
    assert all(side[n][0] for n in sagittal), side
    assert not any(front[n][0] for n in sagittal), front
    assert all(front[n][1] > 60.0 for n in sagittal)


def test_a_side_camera_sees_the_near_side_and_not_all_of_the_far(swim):
    from common.paths import sample_configs_dir
    from vision.camera import load_camera

    cam = load_camera(sample_configs_dir() / "cameras" / "side_window.toml")
    names = swim.keypoint_names
    hidden = hidden_keypoints(swim, cam)
    near = hidden[:, names.index("r_hip")].mean()  # the camera is on the swimmer's right
    far = hidden[:, names.index("l_shoulder")].mean()
    assert near < 0.1 < far


def _body(roll_deg: float, head_lift_deg: float) -> tuple[np.ndarray, list[str]]:
    """[1,K,3] a prone body along +x at the surface, rolled ``roll_deg`` about its long axis
    (left side up), the head lifted ``head_lift_deg`` in its sagittal plane."""
    names = ["l_hip", "r_hip", "l_shoulder", "r_shoulder", "neck", "head"]
    r = np.radians(roll_deg)
    left = np.array([0.0, np.cos(r), np.sin(r)])  # the body's left, rolled
    back = np.cross(np.array([1.0, 0.0, 0.0]), left)  # its back (up when not rolled)
    lift = np.radians(head_lift_deg)
    pts = {"l_hip": 0.1 * left, "r_hip": -0.1 * left, "l_shoulder": [0.5, 0, 0] + 0.2 * left,
           "r_shoulder": [0.5, 0, 0] - 0.2 * left, "neck": np.array([0.55, 0.0, 0.0])}
    pts["head"] = pts["neck"] + 0.2 * (np.cos(lift) * np.array([1.0, 0, 0]) + np.sin(lift) * back)
    return np.array([[pts[n] for n in names]], dtype=float), names


@pytest.mark.parametrize("roll_deg", [0.0, 40.0])
def test_a_head_in_line_is_judged_in_the_sagittal_plane(roll_deg):
    """The head in line with the trunk spans no plane of its own: its tilt is the sagittal
    plane's (the camera 5 m to the side: the roll's own angle), not that of the sideways
    wobble of the moment; lifted 30 degrees it spans the same plane itself."""
    from app.analysis.view import plane_tilt_deg

    a = AnalysisConfig.load().angles["head"]
    cam = np.array([0.55, -5.0, 0.0])  # level with the neck, square to the lane
    for lift in (0.0, 30.0):
        kp, names = _body(roll_deg, lift)
        kp[0, names.index("head"), 1] += 0.004  # a sideways wobble of 1 degree
        tilt = plane_tilt_deg(kp, names, a, cam)[0]
        assert tilt == pytest.approx(roll_deg, abs=3.0), (lift, tilt)
