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
