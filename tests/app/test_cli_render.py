"""``strokelab render``: a short simulated swim rendered to a browser-playable MP4, a truth
track that matches the trajectory's keypoints projected independently, the camera file beside
it; bad input (missing or foreign trajectory, a camera without intrinsics, a zero size) gives
exit code 2, one clear line and no output."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from app.pipeline.render import SUMMARY_KEYS
from common.paths import sample_configs_dir
from tests.app.cli_runner import command_runner
from vision.camera import load_camera
from vision.keypoints import SKELETON
from vision.track2d import Track2D
from vision.video import probe_mp4

SIDE = sample_configs_dir() / "cameras" / "side_window.toml"


@pytest.fixture(scope="module")
def run():
    return command_runner("render")


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory):
    from sim.swim import SwimConfig, simulate

    path = tmp_path_factory.mktemp("swim") / "crawl.npz"
    simulate(SwimConfig(style="front_crawl", seconds=1.0)).save(path)
    return path


def test_render_writes_video_truth_and_camera(run, trajectory, tmp_path):
    from sim.trajectory import Trajectory

    out = tmp_path / "swim.mp4"
    res = run(trajectory, "--camera", SIDE, "--size", "480x270", "--fps", "10", "--at-camera",
              "--markers", "--out", out, "--json")
    assert res.exit_code == 0, res.output
    s = json.loads(res.output)
    assert tuple(s) == SUMMARY_KEYS
    assert s["frames"] == 11 and s["size"] == [480, 270]  # 0 to 1 s inclusive at 10 fps
    info = probe_mp4(out)
    assert (info.codec, info.pix_fmt, info.size, info.faststart) == ("h264", "yuv420p",
                                                                    (480, 270), True)
    cam = load_camera(tmp_path / "swim.camera.toml")
    assert cam.size == (480, 270)
    truth = Track2D.load(tmp_path / "swim.truth.json")
    assert truth.names == SKELETON and len(truth) == 11
    assert set(np.unique(truth.scores)) <= {0.0, 1.0} and truth.scores.any()
    # independently: the recorded sites, interpolated to the frame times, moved by the
    # reported offset, projected with OpenCV (the side window's rays are straight)
    tr = Trajectory.load(trajectory)
    idx = [tr.keypoint_names.index(n) for n in SKELETON]
    t = tr.t[0] + truth.t
    for i in (0, 5, 10):
        p = np.stack([[np.interp(t[i], tr.t, tr.keypoints[:, k, c]) for c in range(3)]
                      for k in idx]) + np.array(s["offset_m"])
        ref, _ = cv2.projectPoints(p, cam.rvec, cam.tvec, cam.K, cam.dist)
        np.testing.assert_allclose(truth.keypoints[i], ref.reshape(-1, 2), atol=0.05)


def test_bad_input_is_one_clear_line_and_no_output(run, trajectory, tmp_path):
    out = tmp_path / "v.mp4"
    res = run(tmp_path / "missing.npz", "--camera", SIDE, "--out", out)
    assert res.exit_code == 2 and "missing.npz: no such trajectory file" in res.output
    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, x=np.zeros(3))
    res = run(foreign, "--camera", SIDE, "--out", out)
    assert res.exit_code == 2 and "not a strokelab trajectory" in res.output
    bad_cam = tmp_path / "cam.toml"
    bad_cam.write_text('[cam_1]\nname = "x"\nsize = [640, 480]\n')
    res = run(trajectory, "--camera", bad_cam, "--out", out)
    assert res.exit_code == 2 and "has no 'matrix'" in res.output
    res = run(trajectory, "--camera", SIDE, "--size", "0x720", "--out", out)
    assert res.exit_code == 2 and "--size 0x720: an image size of zero" in res.output
    res = run(trajectory, "--camera", SIDE, "--out", tmp_path / "v.avi")
    assert res.exit_code == 2 and "the file must end in .mp4" in res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cam.toml", "foreign.npz"]


def test_render_board_views_calibrate_back(run, tmp_path):
    """`render board` writes views that `calibrate intrinsics` turns back into the camera."""
    from vision.calibration import calibrate_intrinsics, load_board

    board = sample_configs_dir() / "boards" / "checkerboard_10x7.yaml"
    res = run("board", "--board", board, "--camera", SIDE, "--size", "960x540", "--views",
              "12", "--out", tmp_path / "views", "--json")
    assert res.exit_code == 0, res.output
    assert json.loads(res.output) == {"views": 12, "folder": str(tmp_path / "views"),
                                      "size": [960, 540]}
    cal = calibrate_intrinsics(tmp_path / "views", load_board(board))
    fx = load_camera(SIDE).K[0, 0] * 0.5
    assert abs(cal.camera.K[0, 0] / fx - 1) < 0.005 and cal.rms_px < 0.5
    res = run("board", "--camera", SIDE, "--out", tmp_path / "v2")
    assert res.exit_code == 2 and "give the board with --board" in res.output


def test_odd_size_and_a_water_camera_above_water_are_refused(run, trajectory, tmp_path):
    from dataclasses import replace

    from vision.camera import save_cameras

    res = run(trajectory, "--camera", SIDE, "--size", "641x361", "--out", tmp_path / "v.mp4")
    assert res.exit_code == 2 and "needs an even width and height; give --size 642x362" in \
        res.output
    deck = load_camera(sample_configs_dir() / "cameras" / "deck.toml")
    wet = tmp_path / "wet.toml"
    save_cameras(wet, [replace(deck, medium="water")])
    res = run(trajectory, "--camera", wet, "--out", tmp_path / "v.mp4")
    assert res.exit_code == 2 and "is in water but its centre is at z = 3.000 m" in res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["wet.toml"]
