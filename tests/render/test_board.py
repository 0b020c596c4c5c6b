"""vision.render.board: calibration views rendered with pyrender recover the camera they were
rendered through, and the board's corners sit where the returned poses put them.

Both sample boards, 20 views each, through a 1280x720 camera with real distortion (fx 1000,
k1 -0.25, k2 0.08, p1 0.001, p2 -0.0005: the corners 120 px from where a pinhole puts them) and
through the sample side window camera (1920x1080, fx 1371, no distortion); then
``calibrate_intrinsics`` on the folder, as a user would. The corner check compares the
corners the board's own detector finds with its object points projected at the true pose:
it fails if the texture, the quad's corners or the pose convention are off by anything."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from common.paths import sample_configs_dir
from vision.calibration import calibrate_intrinsics, load_board
from vision.camera import Camera, load_camera
from vision.errors import VisionError
from vision.render.board import POSES_FILE, render_board_views

VIEWS = 20
BOARDS = ["charuco_7x5", "checkerboard_10x7"]


def _camera(name: str) -> Camera:
    if name == "distorted":
        K = np.array([[1000.0, 0.0, 640.0], [0.0, 1000.0, 360.0], [0.0, 0.0, 1.0]])
        return Camera("distorted", (1280, 720), K, dist=[-0.25, 0.08, 0.001, -0.0005, 0.0])
    return load_camera(sample_configs_dir() / "cameras" / f"{name}.toml")


def _board(name: str):
    return load_board(sample_configs_dir() / "boards" / f"{name}.yaml")


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    """(board, camera, views, folder) for a board and camera name, rendered once."""
    made = {}

    def get(board_name: str, camera_name: str):
        key = (board_name, camera_name)
        if key not in made:
            board, camera = _board(board_name), _camera(camera_name)
            out = tmp_path_factory.mktemp(f"{board_name}-{camera_name}")
            made[key] = board, camera, render_board_views(board, camera, VIEWS, out), out
        return made[key]

    return get


@pytest.mark.parametrize("camera_name", ["distorted", "side_window"])
@pytest.mark.parametrize("board_name", BOARDS)
def test_calibration_recovers_the_camera(rendered, board_name, camera_name):
    board, camera, _, out = rendered(board_name, camera_name)
    r = calibrate_intrinsics(out, board)
    K, K0 = r.camera.K, camera.K
    fx, fy = K[0, 0] / K0[0, 0] - 1, K[1, 1] / K0[1, 1] - 1
    dc = K[:2, 2] - K0[:2, 2]
    print(f"\n{board_name} through {camera_name}: fx {fx:+.3%}, fy {fy:+.3%}, cx {dc[0]:+.2f} "
          f"px, cy {dc[1]:+.2f} px, RMS {r.rms_px:.3f} px, {r.frames_with_board}/{VIEWS} "
          f"views found, corners cover {r.coverage:.0%}, dist {np.round(r.camera.dist, 4)}")
    assert r.camera.size == camera.size
    assert r.frames_with_board == VIEWS
    assert abs(fx) < 0.005 and abs(fy) < 0.005
    assert np.abs(dc).max() < 3.0
    assert r.rms_px < 0.5
    assert r.coverage > 0.5  # the views reach into the image's corners
    # the lens found maps rays to pixels like the true one (ChArUco, with fewer corners and
    # none near the edges, fits the distorted lens least well: 1.7 px); the outer tenth of the
    # image, beyond the outermost corners, is extrapolated
    w, h = camera.size
    grid = np.array([[u, v] for u in np.linspace(0.1, 0.9, 9) * w
                     for v in np.linspace(0.1, 0.9, 7) * h])
    rays = np.hstack([camera.undistort_pixels(grid, normalized=True), np.ones((len(grid), 1))])
    found = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K, r.camera.dist)[0]
    lens_px = np.linalg.norm(found.reshape(-1, 2) - grid, axis=1).max()
    print(f"lens: within {lens_px:.2f} px of the true one over the middle 80 % of the image")
    assert lens_px < 2.0


@pytest.mark.parametrize("board_name", BOARDS)
def test_corners_sit_where_the_poses_put_them(rendered, board_name):
    board, camera, views, out = rendered(board_name, "distorted")
    doc = json.loads((out / POSES_FILE).read_text())
    assert [v["file"] for v in doc["views"]] == [v.file for v in views]
    assert sorted(p.name for p in out.glob("*.png")) == [v.file for v in views]
    means = []
    for i, v in enumerate(views):
        assert np.allclose(doc["views"][i]["rvec"], v.rvec)
        assert np.allclose(doc["views"][i]["tvec"], v.tvec)
        image = cv2.imread(str(v.path))
        assert image.shape == (camera.size[1], camera.size[0], 3)
        d = board.detect(image)
        assert d is not None, v.file
        truth = cv2.projectPoints(d.object_points, v.rvec, v.tvec, camera.K, camera.dist)[0]
        err = np.linalg.norm(truth.reshape(-1, 2) - d.image_points, axis=1)
        if i == 0:
            assert err.max() < 0.5, f"{v.file}: corners {err.max():.2f} px off their truth"
        means.append(err.mean())
        assert err.mean() < 0.25, f"{v.file}: corners {err.mean():.2f} px off on average"
    print(f"\n{board_name}: detected corners off the posed board by {np.mean(means):.3f} px on "
          f"average (worst view {np.max(means):.3f} px)")


def test_both_checkerboard_detectors_list_corners_in_the_same_order(rendered):
    """Board reverses the fallback (sector-based) detector's corners: on rendered views the
    reversed list is the main detector's, corner for corner, so a pose from either is the
    rendered one (without the reversal it comes out turned by 180 degrees)."""
    board, _, views, _ = rendered("checkerboard_10x7", "distorted")
    c = board.config
    pattern = (c.columns - 1, c.rows - 1)
    for v in views[:5]:
        gray = cv2.cvtColor(cv2.imread(str(v.path)), cv2.COLOR_BGR2GRAY)
        found, main = cv2.findChessboardCorners(gray, pattern)
        found_sb, sb = cv2.findChessboardCornersSB(gray, pattern)
        assert found and found_sb, v.file
        gap = np.linalg.norm(sb.reshape(-1, 2)[::-1] - main.reshape(-1, 2), axis=1)
        assert gap.max() < 1.0, v.file


def test_rerun_replaces_the_earlier_views(tmp_path):
    board = _board("checkerboard_10x7")
    camera = Camera("small", (320, 240), [[300.0, 0, 160], [0, 300.0, 120], [0, 0, 1]])
    first = render_board_views(board, camera, 3, tmp_path / "views", seed=5)
    again = render_board_views(board, camera, 2, tmp_path / "views", seed=5)
    assert [v.file for v in again] == ["view_000.png", "view_001.png"]
    assert sorted(p.name for p in (tmp_path / "views").iterdir()) == [
        "poses.json", "view_000.png", "view_001.png"]
    for a, b in zip(first, again, strict=False):  # the same seed gives the same poses
        assert np.array_equal(a.rvec, b.rvec) and np.array_equal(a.tvec, b.tvec)


def test_bad_input_is_refused(tmp_path):
    board, camera = _board("charuco_7x5"), _camera("side_window")
    with pytest.raises(VisionError, match="number of views must be a whole number of at "
                                          "least 1, got 0"):
        render_board_views(board, camera, 0, tmp_path / "a")
    with pytest.raises(VisionError, match="needs a camera with intrinsics"):
        render_board_views(board, None, 20, tmp_path / "a")
    with pytest.raises(VisionError, match="expected a calibration Board"):
        render_board_views("charuco_7x5.yaml", camera, 20, tmp_path / "a")
    (tmp_path / "file").write_text("")
    with pytest.raises(VisionError, match="file: exists and is not a folder"):
        render_board_views(board, camera, 20, tmp_path / "file")
    with pytest.raises(VisionError, match="cannot write the views there"):
        render_board_views(board, camera, 20, tmp_path / "file" / "views")
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "poses.json").write_text('{"other": "data"}')
    with pytest.raises(VisionError, match=r"poses\.json: exists and is not the poses file"):
        render_board_views(board, camera, 20, tmp_path / "c")
    assert (tmp_path / "c" / "poses.json").read_text() == '{"other": "data"}'
    letterbox = Camera("letterbox", (1000, 100), [[500.0, 0, 500], [0, 500.0, 50], [0, 0, 1]])
    with pytest.raises(VisionError, match="cannot fit the board"):  # too low at 20 % wide
        render_board_views(board, letterbox, 20, tmp_path / "b")
    assert not (tmp_path / "a").exists()
