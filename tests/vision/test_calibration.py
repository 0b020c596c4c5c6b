"""Calibration against ground truth: board views rendered through a known, distorted camera
(every output pixel's undistorted ray intersected with the board plane and the board texture
sampled there), and pool landmarks projected by a known camera."""

from __future__ import annotations

import json
import logging
import shutil
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from app.cli.calibrate import calibrate_app
from common.errors import ConfigError
from common.paths import sample_configs_dir
from vision.calibration import (
    calibrate_intrinsics,
    load_board,
    load_landmarks,
    solve_pool_pose,
)
from vision.calibration.board import Detection
from vision.calibration.intrinsics import calibrate_views, select_views
from vision.calibration.pool import load_pnp_settings
from vision.camera import Camera, load_camera, look_at, save_cameras
from vision.errors import VisionError
from vision.pool import load_pool

CONFIGS = sample_configs_dir()
BOARDS = CONFIGS / "boards"
CAMERAS = CONFIGS / "cameras"
SUMMARY_KEYS = {"rms_px", "rms_all_px", "landmarks_used", "landmarks_left_out",
                "camera_position_m", "rvec", "tvec"}
W, H = 960, 720
K_TRUE = np.array([[820.0, 0.0, 487.0], [0.0, 815.0, 353.0], [0.0, 0.0, 1.0]])
DIST_TRUE = np.array([-0.28, 0.11, 0.0008, -0.0006, -0.02])
FISHEYE_D = np.array([0.05, -0.02, 0.01, -0.003])
PX = 40  # texture pixels per board square
N_VIEWS = 12


# --- rendering ------------------------------------------------------------------------------

def _texture(board) -> tuple[np.ndarray, np.ndarray]:
    """The board as printed ([h,w] uint8, one square of white margin) and the texture pixel
    (continuous, pixel centres at integers) of the board frame's origin."""
    c = board.config
    size = (c.columns * PX + 2 * PX, c.rows * PX + 2 * PX)
    if c.type == "charuco":
        return board.charuco.generateImage(size, marginSize=PX), np.array([PX, PX]) - 0.5
    squares = np.add.outer(np.arange(c.rows * PX) // PX, np.arange(c.columns * PX) // PX) % 2
    img = np.full((size[1], size[0]), 255, np.uint8)
    img[PX:-PX, PX:-PX] = np.where(squares == 0, 0, 255)
    return img, np.array([2 * PX, 2 * PX]) - 0.5  # origin: the first inner corner


def _rays(K: np.ndarray, dist: np.ndarray, fisheye: bool) -> np.ndarray:
    """[H,W,2] the undistorted normalised ray (x/z, y/z) of every pixel."""
    u, v = np.meshgrid(np.arange(W, dtype=float), np.arange(H, dtype=float))
    px = np.stack([u.ravel(), v.ravel()], 1).reshape(-1, 1, 2)
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 50, 1e-12)
    if fisheye:
        n = cv2.fisheye.undistortPoints(px, K, dist, criteria=crit)
    else:
        n = cv2.undistortPoints(px, K, dist, None, None, None, crit)
    return n.reshape(H, W, 2)


def _render(texture, origin, square_m, R, t, rays) -> np.ndarray:
    """The board at pose (R, t) (board -> camera) seen through the camera of ``rays``."""
    Hinv = np.linalg.inv(np.column_stack([R[:, 0], R[:, 1], t]))
    xyw = np.concatenate([rays, np.ones((H, W, 1))], axis=2) @ Hinv.T
    mapx = (xyw[..., 0] / xyw[..., 2] / square_m * PX + origin[0]).astype(np.float32)
    mapy = (xyw[..., 1] / xyw[..., 2] / square_m * PX + origin[1]).astype(np.float32)
    img = cv2.remap(texture, mapx, mapy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                    borderValue=150)
    return cv2.GaussianBlur(img, (3, 3), 0.6)


def _poses(board, K, dist, fisheye, rng) -> list[tuple[np.ndarray, np.ndarray]]:
    """N_VIEWS board poses, tilted up to 40 deg, centred over a 3x3 grid of the image, whole
    board (with its white margin) inside the image."""
    c = board.config
    sq = c.square_size_m
    lo = np.array([-sq, -sq]) * (2 if c.type == "checkerboard" else 1)  # board frame of the
    hi = lo + np.array([c.columns + 2, c.rows + 2]) * sq                # printed sheet
    sheet = np.array([[lo[0], lo[1], 0], [hi[0], lo[1], 0], [lo[0], hi[1], 0], [hi[0], hi[1], 0]])
    centre = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0])
    targets = [(u, v) for v in (0.25, 0.5, 0.75) for u in (0.22, 0.5, 0.78)]
    out = []
    while len(out) < N_VIEWS:
        rvec = np.radians([rng.uniform(-40, 40), rng.uniform(-40, 40), rng.uniform(-20, 20)])
        R = cv2.Rodrigues(rvec)[0]
        u, v = targets[len(out) % len(targets)] + rng.uniform(-0.06, 0.06, 2)
        ray = np.linalg.inv(K) @ [u * W, v * H, 1.0]
        t = rng.uniform(1.3, 1.9) * (hi[0] - lo[0]) * ray - R @ centre
        if fisheye:
            p = cv2.fisheye.projectPoints(sheet.reshape(-1, 1, 3), rvec, t, K, dist)[0]
        else:
            p = cv2.projectPoints(sheet, rvec, t, K, dist)[0]
        p = p.reshape(-1, 2)
        if (p.min(0) > 5).all() and (p[:, 0] < W - 5).all() and (p[:, 1] < H - 5).all():
            out.append((R, t))
    return out


def _render_views(board, folder: Path, fisheye: bool = False, seed: int = 1) -> Path:
    K, dist = K_TRUE, FISHEYE_D if fisheye else DIST_TRUE
    folder.mkdir(parents=True, exist_ok=True)
    tex, origin = _texture(board)
    rays = _rays(K, dist, fisheye)
    noise = np.random.default_rng(seed + 100)
    for i, (R, t) in enumerate(_poses(board, K, dist, fisheye, np.random.default_rng(seed))):
        img = _render(tex, origin, board.config.square_size_m, R, t, rays).astype(float)
        img = np.clip(img + noise.normal(0, 2.0, img.shape), 0, 255).astype(np.uint8)
        cv2.imwrite(str(folder / f"view_{i:02d}.png"), img)
    return folder


@pytest.fixture(scope="session")
def views_dir(tmp_path_factory):
    """Folders of rendered views, one per board file, made once."""
    made: dict[str, Path] = {}

    def get(board_file: str, fisheye: bool = False) -> Path:
        key = f"{board_file}-{fisheye}"
        if key not in made:
            board = load_board(BOARDS / board_file)
            made[key] = _render_views(board, tmp_path_factory.mktemp(key), fisheye)
        return made[key]

    return get


def _edited_board(tmp_path: Path, board_file: str, old: str, new: str) -> tuple[Path, int]:
    text = (BOARDS / board_file).read_text()
    assert text.count(old) == 1
    path = tmp_path / board_file
    path.write_text(text.replace(old, new))
    return path, text[: text.index(old)].count("\n") + 1


# --- intrinsics -----------------------------------------------------------------------------

@pytest.mark.parametrize("board_file", ["checkerboard_10x7.yaml", "charuco_7x5.yaml"])
def test_intrinsics_recover_the_known_camera(board_file, views_dir):
    board = load_board(BOARDS / board_file)
    r = calibrate_intrinsics(views_dir(board_file), board, name="test")
    K = r.camera.K
    assert abs(K[0, 0] / K_TRUE[0, 0] - 1) < 0.005
    assert abs(K[1, 1] / K_TRUE[1, 1] - 1) < 0.005
    assert abs(K[0, 2] - K_TRUE[0, 2]) < 3 and abs(K[1, 2] - K_TRUE[1, 2]) < 3
    assert r.rms_px < 0.5
    assert len(r.per_view_rms_px) + len(r.rejected_rms_px) == N_VIEWS
    assert len(r.per_view_rms_px) >= N_VIEWS - 1
    assert max(r.per_view_rms_px.values()) < 0.5
    # the lens found maps rays to pixels like the true one over the image (the distortion
    # there reaches ~100 px; edges are extrapolated from fewer corners)
    rays = np.array([[x, y, 1.0] for x in np.linspace(-0.55, 0.55, 9)
                     for y in np.linspace(-0.42, 0.42, 7)])
    true = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K_TRUE, DIST_TRUE)[0]
    found = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K, r.camera.dist)[0]
    assert np.linalg.norm(true - found, axis=-1).max() < 2.0


def test_fisheye_intrinsics(views_dir):
    board = load_board(BOARDS / "charuco_7x5.yaml")
    r = calibrate_intrinsics(views_dir("charuco_7x5.yaml", fisheye=True), board, fisheye=True)
    assert r.camera.fisheye and r.camera.dist.shape == (4,)
    assert abs(r.camera.K[0, 0] / K_TRUE[0, 0] - 1) < 0.005
    assert abs(r.camera.K[1, 1] / K_TRUE[1, 1] - 1) < 0.005
    assert r.rms_px < 0.5


def test_video_source_picks_a_capped_diverse_subset(views_dir, tmp_path):
    folder = views_dir("charuco_7x5.yaml")
    video = tmp_path / "board.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"FFV1"), 10, (W, H))
    assert writer.isOpened()
    for f in sorted(folder.glob("*.png")):
        img = cv2.imread(str(f))
        for _ in range(2):  # each pose held for two frames, then a frame without the board
            writer.write(img)
        writer.write(np.full_like(img, 150))
    writer.release()
    path, _ = _edited_board(tmp_path, "charuco_7x5.yaml", "max_views: 30", "max_views: 8")
    r = calibrate_intrinsics(video, load_board(path))
    assert r.frames_examined == 3 * N_VIEWS  # candidate_frames (150) exceeds the video
    assert r.frames_with_board == 2 * N_VIEWS
    assert len(r.per_view_rms_px) + len(r.rejected_rms_px) == 8
    assert all(label.startswith("frame ") for label in r.per_view_rms_px)
    assert abs(r.camera.K[0, 0] / K_TRUE[0, 0] - 1) < 0.005 and r.rms_px < 0.5


def test_selection_skips_repeated_poses():
    rng = np.random.default_rng(3)
    obj = np.array([[x, y, 0.0] for y in range(4) for x in range(5)]) * 0.03
    distinct = []
    for _ in range(5):
        rvec, t = rng.uniform(-0.5, 0.5, 3), np.array([*rng.uniform(-0.1, 0.1, 2), 0.5])
        img = cv2.projectPoints(obj, rvec, t, K_TRUE, None)[0].reshape(-1, 2)
        distinct.append(Detection(obj, img))
    views = [d for d in distinct for _ in range(3)]  # every pose three times
    chosen = select_views(views, (W, H), 5)
    assert sorted(i // 3 for i in chosen) == [0, 1, 2, 3, 4]


def test_views_with_large_errors_are_rejected(views_dir):
    board = load_board(BOARDS / "charuco_7x5.yaml")
    labels, views = [], []
    for f in sorted(views_dir("charuco_7x5.yaml").glob("*.png")):
        d = board.detect(cv2.imread(str(f)))
        labels.append(f.name)
        views.append(d)
    bad = views[4]
    rng = np.random.default_rng(0)
    views[4] = Detection(bad.object_points,
                         bad.image_points + rng.normal(0, 4, bad.image_points.shape))
    rms, K, _, per_view, rejected = calibrate_views(labels, views, (W, H), board)
    assert list(rejected) == [labels[4]] and rejected[labels[4]] > 2.0
    assert labels[4] not in per_view and rms < 0.5
    assert abs(K[0, 0] / K_TRUE[0, 0] - 1) < 0.005


def test_low_coverage_warns(views_dir, tmp_path, caplog):
    path, _ = _edited_board(tmp_path, "charuco_7x5.yaml", "coverage_warning: 0.5",
                            "coverage_warning: 0.99")
    with caplog.at_level(logging.WARNING):
        r = calibrate_intrinsics(views_dir("charuco_7x5.yaml"), load_board(path))
    assert r.coverage < 0.99 and r.notes
    assert any("cover" in rec.message and "of the image" in rec.message for rec in caplog.records)


@pytest.mark.parametrize("board_file", ["checkerboard_10x7.yaml", "charuco_7x5.yaml"])
def test_no_board_found_says_what_to_check(board_file, tmp_path):
    for i in range(3):
        cv2.imwrite(str(tmp_path / f"blank_{i}.png"), np.full((H, W, 3), 200, np.uint8))
    board = load_board(BOARDS / board_file)
    with pytest.raises(VisionError, match=r"no \w+ board found in any frame") as e:
        calibrate_intrinsics(tmp_path, board)
    assert "check rows (" in str(e.value) and "columns (" in str(e.value)
    if board.kind == "charuco":
        assert "dictionary (DICT_5X5_100)" in str(e.value)


def test_unreadable_images_are_named(tmp_path):
    """Zero-byte images said "no board found (0 frames examined)"."""
    board = load_board(BOARDS / "charuco_7x5.yaml")
    for i in range(5):
        (tmp_path / f"view_{i:02d}.png").write_bytes(b"")
    (tmp_path / "view_02.png").write_text("not a PNG")
    with pytest.raises(VisionError) as e:
        calibrate_intrinsics(tmp_path, board)
    assert str(e.value) == (
        f"{tmp_path}: no image could be read: view_00.png (an empty file), view_01.png (an "
        "empty file), view_02.png (not an image OpenCV decodes) and 2 more; give image files a "
        "viewer opens (PNG, JPEG, ...)")


def test_a_stray_image_of_another_size_is_skipped(views_dir, tmp_path):
    """One photo of another size among the board views was a hard error; the majority size is
    calibrated and the others listed as skipped (and unreadable ones too)."""
    board = load_board(BOARDS / "charuco_7x5.yaml")
    folder = tmp_path / "views"
    shutil.copytree(views_dir("charuco_7x5.yaml"), folder)
    alone = calibrate_intrinsics(folder, board)
    first = sorted(folder.iterdir())[0]
    stray = cv2.resize(cv2.imread(str(first)), (640, 480))
    cv2.imwrite(str(folder / "phone.png"), stray)
    (folder / "empty.png").write_bytes(b"")
    r = calibrate_intrinsics(folder, board)
    assert r.skipped == {"empty.png": "not readable: an empty file",
                         "phone.png": f"640x480, not the {W}x{H} of the others"}
    assert r.camera.size == (W, H) and np.allclose(r.camera.K, alone.camera.K)
    s = r.summary()
    assert s["views_rejected"] == len(alone.rejected_rms_px) + 2
    assert s["views_skipped"] == r.skipped
    assert s["notes"][:2] == [
        f"skipped 1 image of another size than the {W}x{H} of the other {N_VIEWS}: phone.png",
        "skipped 1 unreadable image: empty.png"]
    # as many of one size as of another: no majority to calibrate
    two = tmp_path / "two"
    two.mkdir()
    for i, src in enumerate(sorted(folder.glob("view_*.png"))[:2]):
        shutil.copy(src, two / f"a{i}.png")
        cv2.imwrite(str(two / f"b{i}.png"), stray)
    with pytest.raises(VisionError, match=rf"as many images are {W}x{H} as 640x480 \(2 each\); "
                                          "calibrate one camera resolution at a time"):
        calibrate_intrinsics(two, board)


def test_unknown_dictionary_names_file_and_line(tmp_path):
    path, line = _edited_board(tmp_path, "charuco_7x5.yaml", "dictionary: DICT_5X5_100",
                               "dictionary: DICT_5X5_99")
    with pytest.raises(ConfigError) as e:
        load_board(path)
    msg = str(e.value)
    assert msg.startswith(f"{path}:{line}: dictionary:")
    assert "unknown ArUco dictionary 'DICT_5X5_99'" in msg and "DICT_5X5_100" in msg


def test_checkerboard_rejects_marker_fields(tmp_path):
    path, line = _edited_board(tmp_path, "checkerboard_10x7.yaml", "square_size_m: 0.030",
                               "square_size_m: 0.030\ndictionary: DICT_4X4_50")
    with pytest.raises(ConfigError, match=rf":{line + 1}: dictionary: a checkerboard has no "):
        load_board(path)


def test_unreadable_source(tmp_path):
    board = load_board(BOARDS / "charuco_7x5.yaml")
    bad = tmp_path / "clip.mp4"
    bad.write_bytes(b"not a video at all")
    with pytest.raises(VisionError, match=r"clip\.mp4: cannot read this file as a video"):
        calibrate_intrinsics(bad, board)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(VisionError, match="no images in this folder"):
        calibrate_intrinsics(empty, board)
    with pytest.raises(VisionError, match="no such video file or image folder"):
        calibrate_intrinsics(tmp_path / "missing.mp4", board)


# --- pool extrinsics ------------------------------------------------------------------------

def _visible(cam: Camera, pool, select) -> tuple[list[str], np.ndarray, np.ndarray]:
    names = [n for n in pool.landmarks if select(pool.landmarks[n])]
    P = np.array([pool.landmarks[n] for n in names])
    depth = (P @ cam.R.T + cam.tvec)[:, 2]
    px = cam.project_direct(P)
    ok = (depth > 0.5) & (px >= 0).all(1) & (px[:, 0] < cam.size[0]) & (px[:, 1] < cam.size[1])
    return [n for n, k in zip(names, ok, strict=True) if k], P[ok], px[ok]


UNDERWATER = ("long_course_50m", (0.4, -12.0, -0.8), (30.0, 2.0, -1.6), "water",
              lambda p: p[2] < 0)
ABOVE = ("short_course_25m", (12.5, -17.0, 6.0), (12.5, 0.0, 0.0), "air", lambda p: p[2] >= 0)


@pytest.mark.parametrize(("pool_name", "pos", "target", "medium", "select"), [UNDERWATER, ABOVE])
def test_pool_pnp_recovers_the_camera_position(pool_name, pos, target, medium, select):
    pool = load_pool(pool_name)
    true = replace(look_at("cam", (1280, 720), 80, pos, target, medium=medium),
                   dist=np.array([-0.12, 0.03, 0.0005, -0.0003, 0.0]))
    names, P, px = _visible(true, pool, select)
    assert len(names) >= 12
    noisy = px + np.random.default_rng(0).normal(0, 0.3, px.shape)
    start = replace(true, rvec=np.zeros(3), tvec=np.zeros(3))
    r = solve_pool_pose(start, P, noisy, names)
    assert np.linalg.norm(r.camera.position_m - np.array(pos)) < 0.02
    assert r.rms_px < 0.5 and not r.outliers and r.rms_all_px == r.rms_px
    assert set(r.summary()) == SUMMARY_KEYS


def test_pool_pnp_leaves_out_a_misclicked_landmark():
    pool_name, pos, target, medium, select = UNDERWATER
    pool = load_pool(pool_name)
    true = look_at("cam", (1280, 720), 80, pos, target, medium=medium)
    names, P, px = _visible(true, pool, select)
    noisy = px + np.random.default_rng(1).normal(0, 0.3, px.shape)
    noisy[3] += (60.0, -45.0)
    r = solve_pool_pose(true.with_pose(np.zeros(3), np.zeros(3)), P, noisy, names)
    assert r.outliers == [names[3]] and r.errors_px[names[3]] > 50
    assert np.linalg.norm(r.camera.position_m - np.array(pos)) < 0.02
    s = r.summary()
    assert s["landmarks_used"] == len(names) - 1 and s["landmarks_left_out"] == [names[3]]
    errors = np.array(list(r.errors_px.values()))
    assert s["rms_all_px"] == pytest.approx(np.sqrt(np.mean(errors ** 2)))
    assert s["rms_all_px"] > 50 / np.sqrt(len(names)) > s["rms_px"]


def _deck_camera_posed(pos, target) -> Camera:
    """The sample deck camera (its intrinsics and size) moved to ``pos`` looking at ``target``."""
    deck = load_camera(CAMERAS / "deck.toml")
    posed = look_at("deck", deck.size, 60.0, pos, target, medium="air")
    assert np.allclose(posed.K, deck.K)  # the sample camera is a 60 degree lens
    return replace(deck, rvec=posed.rvec, tvec=posed.tvec)


def test_pool_pnp_refuses_a_pose_most_landmarks_disagree_with():
    # 32 surface landmarks of the short-course pool seen by the sample deck camera, their pixels
    # swapped pairwise: 15 still fit a camera 15 m along the pool (the pool repeats itself every
    # 15 m of lane rope) with RMS 0.00 px; that was written as the camera, exit 0.
    pool = load_pool("short_course_25m")
    true = _deck_camera_posed((12.5, -30.0, 10.0), (12.5, 0.0, 0.0))
    names, P, px = _visible(true, pool, lambda p: p[2] >= 0)
    names, P, px = names[:32], P[:32], px[:32]
    assert len(names) == 32
    swapped = px.reshape(16, 2, 2)[:, ::-1].reshape(32, 2)
    with pytest.raises(VisionError) as e:
        solve_pool_pose(true.with_pose(np.zeros(3), np.zeros(3)), P, swapped, names)
    disagree = ["corner_start_left", "corner_turn_left", "rope1_start", "rope1_15m_turn",
                "rope2_start", "rope2_15m_turn", "rope3_start", "rope3_15m_turn", "rope4_start",
                "rope4_15m_turn", "rope5_start", "rope5_15m_turn", "rope6_start",
                "rope6_15m_turn", "rope7_start", "rope7_15m_turn", "rope8_start"]
    assert set(disagree) <= set(names)
    assert str(e.value) == (
        "pool calibration: only 15 of the 32 landmarks fit one camera pose within 8 px, under "
        "the 60% required (pool.min_inlier_share in calibration.yaml); the 17 that disagree: "
        f"{', '.join(disagree)}. Check their names and pixels (two landmarks' pixels swapped, "
        "a mark clicked for another, a landmarks file of another camera) and fix or remove "
        "them: with so many in disagreement, the pose the others fit cannot be trusted")
    # the same landmarks unswapped calibrate the camera
    r = solve_pool_pose(true.with_pose(np.zeros(3), np.zeros(3)), P, px, names)
    assert np.linalg.norm(r.camera.position_m - true.position_m) < 1e-3 and not r.outliers


def test_pool_pnp_share_comes_from_the_calibration_config(tmp_path):
    # 9 of 10 kept (90%): an error when the config asks for 95%
    pool = load_pool("short_course_25m")
    true = _deck_camera_posed((12.5, -30.0, 10.0), (12.5, 0.0, 0.0))
    names, P, px = _visible(true, pool, lambda p: p[2] >= 0)
    names, P, px = names[:10], P[:10], px[:10].copy()
    px[3] += (40.0, 30.0)
    cfg = tmp_path / "calibration.yaml"
    cfg.write_text((CONFIGS / "calibration.yaml").read_text().replace(
        "min_inlier_share: 0.6", "min_inlier_share: 0.95"))
    start = true.with_pose(np.zeros(3), np.zeros(3))
    r = solve_pool_pose(start, P, px, names)
    assert r.outliers == [names[3]]
    with pytest.raises(VisionError, match=rf"only 9 of the 10 landmarks fit one camera pose "
                                          rf"within 8 px, under the 95% required .* the 1 that "
                                          rf"disagree: {names[3]}\. "):
        solve_pool_pose(start, P, px, names, load_pnp_settings(cfg))


def test_pool_pnp_refuses_a_pose_resting_on_one_landmark():
    # 8 points within 5 cm of one line along lane 1 and one point off it whose pixel is 80 px
    # wrong: the camera turns about the line to fit that pixel too (2.2 m from the truth,
    # RMS 0.58 px, exit 0 before)
    cam = look_at("cam", (1280, 720), 80, (25.0, -18.0, 6.0), (25.0, 0.0, 0.0), medium="air")
    P = np.array([[x, -8.75 + (0.05 if i % 2 else -0.05), 0.0]
                  for i, x in enumerate(np.linspace(18, 32, 8))] + [[25.0, 3.75, 0.0]])
    names = [f"p{i}" for i in range(len(P))]
    px = cam.project_direct(P) + np.random.default_rng(0).normal(0, 0.3, (len(P), 2))
    px[-1] += (0.0, 80.0)
    with pytest.raises(VisionError) as e:
        solve_pool_pose(cam.with_pose(np.zeros(3), np.zeros(3)), P, px, names)
    assert str(e.value) == (
        "pool calibration: the pose rests on p8 alone: the other 8 landmarks it fits lie "
        "nearly on one line in the pool (their spread across it is 1.1% of their spread along "
        "it, under pool.min_line_spread = 5% in calibration.yaml), so the camera can turn about "
        "that line to fit any pixel of p8 and an error in it goes unseen; add landmarks off the "
        "line (another lane's line end, a wall corner)")
    # all of them nearly on the line (5 cm off it over 14 m): refused too
    with pytest.raises(VisionError, match=r"the 8 landmarks that fit one pose \(p0, .*p7\) lie "
                                          r"nearly on one line in the pool \(their spread "
                                          r"across it is 1\.1% "):
        solve_pool_pose(cam.with_pose(np.zeros(3), np.zeros(3)), P[:-1], px[:-1], names[:-1])


def test_pool_pnp_needs_four_landmarks():
    pool = load_pool("long_course_50m")
    cam = look_at("cam", (1280, 720), 80, *UNDERWATER[1:4])
    names, P, px = _visible(cam, pool, UNDERWATER[4])
    with pytest.raises(VisionError, match=r"needs at least 4 landmarks .* got 3 "):
        solve_pool_pose(cam, P[:3], px[:3], names[:3])


def test_pool_pnp_rejects_collinear_landmarks():
    pool = load_pool("long_course_50m")
    cam = look_at("cam", (1280, 720), 80, (25.0, -18.0, 6.0), (25.0, 0.0, 0.0), medium="air")
    P = np.array([[x, -1.25, 0.0] for x in (15.0, 20.0, 25.0, 30.0, 35.0)])
    names = [f"point {i}" for i in range(len(P))]
    px = cam.project_direct(P)
    with pytest.raises(VisionError, match="lie on one line in the pool"):
        solve_pool_pose(cam, P, px, names)
    # non-collinear in the pool but seen edge-on: the camera sits in the plane of the points
    edge_on = look_at("cam", (1280, 720), 80, (-5.0, 0.0, 0.0), (25.0, 0.0, 0.0), medium="air")
    names = ["rope3_15m_start", "rope6_15m_start", "rope3_15m_turn", "rope6_15m_turn"]
    P = np.array([pool.landmarks[n] for n in names])
    with pytest.raises(VisionError, match="lie on one image line"):
        solve_pool_pose(edge_on, P, edge_on.project_direct(P), names)


@pytest.mark.parametrize(("pos", "target", "fov", "select"), [
    ((25.0, -18.0, 6.0), (25.0, 0.0, -1.0), 80, lambda p: True),  # surface points start it
    ((4.0, -13.0, 3.0), (4.0, 0.0, -2.0), 60, lambda p: p[2] < 0),  # underwater ones only
])
def test_pool_pnp_through_the_water_surface(pos, target, fov, select):
    pool = load_pool("long_course_50m")
    true = look_at("cam", (1280, 720), fov, pos, target, medium="air")
    names, P, _ = _visible(true, pool, select)
    px = true.project(P)  # refracted at z = 0
    inside = true.in_frame(px)
    names, P = [n for n, k in zip(names, inside, strict=True) if k], P[inside]
    assert (P[:, 2] < 0).sum() >= 6
    px = px[inside] + np.random.default_rng(2).normal(0, 0.3, (len(P), 2))
    r = solve_pool_pose(true.with_pose(np.zeros(3), np.zeros(3)), P, px, names)
    assert r.refracted and not r.outliers and r.rms_px < 0.6
    assert np.linalg.norm(r.camera.position_m - np.array(pos)) < 0.02


def _write_landmarks(tmp_path: Path, points: list[dict]) -> Path:
    path = tmp_path / "landmarks.yaml"
    path.write_text(yaml.safe_dump({"pool": "long_course_50m", "points": points},
                                   sort_keys=False))
    return path


def test_landmarks_file_resolves_names_and_explicit_points(tmp_path):
    path = _write_landmarks(tmp_path, [
        {"landmark": "corner_start_right", "pixel": [10.0, 20.0]},
        {"pool_m": [25.0, 0.0, 0.0], "pixel": [30.0, 40.0]},
    ])
    lm = load_landmarks(path)
    assert lm.pool_m.tolist() == [[0.0, -12.5, 0.0], [25.0, 0.0, 0.0]]
    assert lm.pixels.tolist() == [[10.0, 20.0], [30.0, 40.0]]


def test_landmarks_file_unknown_name_names_the_line(tmp_path):
    path = _write_landmarks(tmp_path, [
        {"landmark": "corner_start_right", "pixel": [10.0, 20.0]},
        {"landmark": "lane3_t_strat_left", "pixel": [30.0, 40.0]},
    ])
    line = path.read_text().splitlines().index("- landmark: lane3_t_strat_left") + 1
    with pytest.raises(ConfigError, match=rf"landmarks.yaml:{line}: points.1.landmark: pool "
                                          r"'long_course_50m' has no landmark 'lane3_t_strat_left'"
                                          r"; did you mean lane3_t_start_left"):
        load_landmarks(path)


# --- CLI --------------------------------------------------------------------------------------

def test_cli_intrinsics_json(views_dir, tmp_path):
    out = tmp_path / "cam.toml"
    res = CliRunner().invoke(calibrate_app, [
        "intrinsics", str(views_dir("charuco_7x5.yaml")), "--board",
        str(BOARDS / "charuco_7x5.yaml"), "--out", str(out), "--medium", "air", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert set(data) == {"rms_px", "views_used", "views_rejected", "views_skipped", "fx", "fy",
                         "cx", "cy", "dist", "notes"}
    assert data["views_skipped"] == {}
    cam = load_camera(out)
    assert cam.medium == "air" and cam.size == (W, H)
    assert data["fx"] == pytest.approx(cam.K[0, 0]) and len(data["dist"]) == 5
    assert abs(data["fy"] / K_TRUE[1, 1] - 1) < 0.005 and data["rms_px"] < 0.5


def test_cli_pool_json(tmp_path):
    pool = load_pool("short_course_25m")
    pos = (12.5, -17.0, 6.0)
    true = look_at("side", (1280, 720), 80, pos, (12.5, 0.0, 0.0), medium="air")
    names, _, px = _visible(true, pool, lambda p: p[2] >= 0)
    other = look_at("other", (640, 480), 60, (0, 0, 3), (10, 0, 0))
    cam_file = tmp_path / "cams.toml"
    save_cameras(cam_file, [true.with_pose(np.zeros(3), np.array([0, 0, 1.0])), other])
    points = [{"landmark": n, "pixel": [float(u), float(v)]}
              for n, (u, v) in zip(names, px, strict=True)]
    lm = tmp_path / "landmarks.yaml"
    lm.write_text(yaml.safe_dump({"pool": "short_course_25m", "points": points}))
    res = CliRunner().invoke(calibrate_app, [
        "pool", "--camera", str(cam_file), "--name", "side", "--points", str(lm),
        "--out", str(cam_file), "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert set(data) == SUMMARY_KEYS and data["landmarks_left_out"] == []
    assert data["landmarks_used"] == len(names) and data["rms_all_px"] == data["rms_px"]
    assert np.allclose(data["camera_position_m"], pos, atol=0.01)
    side = load_camera(cam_file, "side")
    assert np.allclose(side.position_m, pos, atol=0.01)
    assert np.allclose(load_camera(cam_file, "other").tvec, other.tvec)  # the other camera kept


def test_cli_pool_too_few_points(tmp_path):
    cam_file = tmp_path / "cam.toml"
    save_cameras(cam_file, [look_at("c", (1280, 720), 80, (25, -18, 6), (25, 0, 0))])
    lm = _write_landmarks(tmp_path, [{"landmark": n, "pixel": [100.0 + 50 * i, 200.0 + 7 * i]}
                                     for i, n in enumerate(["corner_start_right",
                                                            "corner_turn_right", "rope1_start"])])
    res = CliRunner().invoke(calibrate_app, ["pool", "--camera", str(cam_file), "--points",
                                             str(lm), "--out", str(tmp_path / "o.toml")])
    assert isinstance(res.exception, VisionError)
    assert "needs at least 4 landmarks" in str(res.exception)
    assert not (tmp_path / "o.toml").exists()


def test_shipped_configs_load():
    for f in BOARDS.glob("*.yaml"):
        load_board(f)
    for name in ("long_course_50m", "short_course_25m"):
        pool = load_pool(name)
        assert pool.landmarks["corner_turn_left"] == (pool.length_m, pool.width_m / 2, 0.0)


def test_pool_file_with_the_old_pnp_section_says_where_it_went(tmp_path):
    path = tmp_path / "pool.yaml"
    text = (CONFIGS / "pools" / "short_course_25m.yaml").read_text()
    path.write_text(text.replace("landmarks:\n", "pnp:\n  warn_rms_px: 3.0\nlandmarks:\n", 1))
    line = path.read_text().splitlines().index("pnp:") + 1
    with pytest.raises(ConfigError) as e:
        load_pool(path)
    assert str(e.value) == (f"{path}:{line}: pnp: the PnP settings moved to calibration.yaml (its "
                            "`pool:` section, in sample_configs/); remove `pnp:` from the pool "
                            "file")
