"""vision.camera: refraction at the water surface against Fermat/Snell computed another way,
projection/back-projection round trips, undistortion, and the calibration.toml files."""

from __future__ import annotations

import tomllib
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np
import pytest
from scipy.optimize import root

from vision.camera import (
    N_AIR,
    N_WATER,
    Camera,
    Plane,
    lane_plane,
    load_camera,
    load_cameras,
    look_at,
    refract,
    save_cameras,
    surface_crossing,
    water_surface,
)
from vision.errors import VisionError

CAMERAS = Path(__file__).resolve().parents[2] / "sample_configs" / "cameras"
PINHOLE_DIST = np.array([-0.25, 0.08, 1e-3, -5e-4, -0.01])  # k1 k2 p1 p2 k3, a real wide lens
FISHEYE_DIST = np.array([0.05, -0.01, 0.002, -0.0005])  # k1..k4


def deck_camera(**kw) -> Camera:
    cam = look_at("deck", (1920, 1080), 60.0, (25.0, -5.75, 3.0), (25.0, 0.0, -0.3), "air")
    return replace(cam, **kw)


def window_camera(**kw) -> Camera:
    cam = look_at("window", (1920, 1080), 70.0, (25.0, -3.8, -0.7), (25.0, 0.0, -0.5), "water")
    return replace(cam, **kw)


def underwater_points() -> np.ndarray:
    rng = np.random.default_rng(4)
    pts = np.column_stack([rng.uniform(15, 35, 40), rng.uniform(-3, 3, 40),
                           rng.uniform(-2.0, -0.01, 40)])
    extra = [[25.0, -5.75, -1.0],    # straight below the lens
             [49.9, 2.0, -0.05],     # far and shallow: a grazing ray
             [25.2, -5.6, -1.9]]     # nearly below, deep
    return np.vstack([pts, extra])


def optical_path(eye, s_xy, p):
    s = np.array([s_xy[0], s_xy[1], 0.0])
    return N_AIR * np.linalg.norm(s - eye) + N_WATER * np.linalg.norm(p - s)


def fermat_root(eye, p):
    """The surface point from the 2D stationarity of the optical path (no vertical plane
    assumed), by scipy's hybrid root finder from the midpoint."""
    def grad(s_xy):
        s = np.array([s_xy[0], s_xy[1], 0.0])
        g = N_AIR * (s - eye) / np.linalg.norm(s - eye) + N_WATER * (s - p) / np.linalg.norm(s - p)
        return g[:2]
    sol = root(grad, 0.5 * (eye[:2] + p[:2]), method="hybr", tol=1e-14)
    assert np.linalg.norm(grad(sol.x)) < 1e-12, sol.message  # stationary to round-off
    return np.array([*sol.x, 0.0])


def test_refraction_matches_brute_force_fermat():
    cam = deck_camera()
    eye = cam.position_m
    pts = underwater_points()
    surf = cam.refraction_points(pts)
    assert np.all(surf[:, 2] == 0.0)
    grid = np.linspace(-1e-3, 1e-3, 41)
    for p, s in zip(pts, surf, strict=True):
        assert np.linalg.norm(s - fermat_root(eye, p)) < 1e-6
        # dense search: no surface point within 1 mm has a shorter optical path
        best = optical_path(eye, s[:2], p)
        dense = min(optical_path(eye, s[:2] + np.array([dx, dy]), p) for dx in grid for dy in grid)
        assert best <= dense + 1e-12
    # the refracted pixel is the straight projection of the brute-force surface point
    brute = np.array([fermat_root(eye, p) for p in pts])
    assert np.allclose(cam.project(pts), cam.project_direct(brute), atol=1e-4, equal_nan=True)
    # and refraction matters: the straight projection is far off
    assert np.nanmax(np.abs(cam.project(pts) - cam.project_direct(pts))) > 50


def test_snell_law_at_the_surface_point():
    cam = deck_camera()
    eye, pts = cam.position_m, underwater_points()
    s = cam.refraction_points(pts)
    a, b = s - eye, pts - s
    sin1 = np.linalg.norm(a[:, :2], axis=1) / np.linalg.norm(a, axis=1)
    sin2 = np.linalg.norm(b[:, :2], axis=1) / np.linalg.norm(b, axis=1)
    assert np.max(np.abs(N_AIR * sin1 - N_WATER * sin2)) < 1e-9
    # in the vertical plane through camera and point, between them
    ha, hb = a[:, :2], (pts - eye)[:, :2]
    assert np.max(np.abs(ha[:, 0] * hb[:, 1] - ha[:, 1] * hb[:, 0])) < 1e-9
    assert np.all(np.sum(ha * hb, axis=1) >= 0)
    assert np.all(np.linalg.norm(ha, axis=1) <= np.linalg.norm(hb, axis=1) + 1e-12)


def test_refract_vector_law():
    rng = np.random.default_rng(1)
    d = np.column_stack([rng.normal(size=(50, 2)), -rng.uniform(0.05, 1, 50)])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    t = refract(d, N_AIR, N_WATER)
    assert np.allclose(np.linalg.norm(t, axis=1), 1.0)
    sin_i = np.linalg.norm(d[:, :2], axis=1)
    sin_t = np.linalg.norm(t[:, :2], axis=1)
    assert np.allclose(N_AIR * sin_i, N_WATER * sin_t, atol=1e-12)
    assert np.all(t[:, 2] < 0)
    # water -> air beyond the critical angle: total internal reflection
    up = np.array([[np.sin(1.0), 0.0, np.cos(1.0)]])  # 57 deg > 48.6 deg
    assert np.isnan(refract(up, N_WATER, N_AIR)).all()


def test_direct_projection_where_no_refraction():
    above = np.array([[24.0, 0.0, 0.3], [26.0, 0.5, 1.0], [25.0, -1.0, 0.0]])
    deck = deck_camera()
    assert np.array_equal(deck.project(above), deck.project_direct(above))
    win = window_camera()
    pts = underwater_points()
    front = win.to_camera(pts)[:, 2] > 0
    assert front.sum() > 10
    assert np.array_equal(win.project(pts[front]), win.project_direct(pts[front]))
    assert np.isnan(win.project(pts[~front])).all()
    behind = np.array([[25.0, -8.0, 4.0]])
    assert np.isnan(deck.project(behind)).all()


def _plane_points(plane: str, medium: str) -> tuple[Plane, np.ndarray]:
    x, u = np.meshgrid(np.linspace(23.0, 27.0, 9), np.linspace(0, 1, 9))
    x, u = x.ravel(), u.ravel()
    if plane == "surface":
        return water_surface(), np.column_stack([x, -2.0 + 4.0 * u, 0 * x])
    z = -1.5 + (2.0 if medium == "air" else 1.45) * u  # air: above and below the water
    return lane_plane(0.0), np.column_stack([x, 0 * x, z])


@pytest.mark.parametrize("medium", ["air", "water"])
@pytest.mark.parametrize("plane_name", ["surface", "lane"])
@pytest.mark.parametrize("lens", ["none", "pinhole", "fisheye"])
def test_project_backproject_round_trip(medium, plane_name, lens):
    kw = {"none": {}, "pinhole": {"dist": PINHOLE_DIST},
          "fisheye": {"dist": FISHEYE_DIST, "fisheye": True}}[lens]
    cam = deck_camera(**kw) if medium == "air" else window_camera(**kw)
    plane, pts = _plane_points(plane_name, medium)
    px = cam.project(pts)
    seen = cam.in_frame(px)
    assert seen.sum() >= 20
    back = cam.backproject(px[seen], plane)
    assert np.max(np.linalg.norm(back - pts[seen], axis=1)) < 1e-6
    assert np.allclose(plane.signed_distance(back), 0.0, atol=1e-9)


@pytest.mark.parametrize("medium", ["air", "water"])
def test_backproject_to_each_points_own_lane_plane(medium):
    """Points on many vertical planes y = y_i, above and under the water, come back from
    their pixels onto their own plane: the same as backproject() one plane at a time."""
    cam = deck_camera() if medium == "air" else window_camera()
    rng = np.random.default_rng(3)
    n = 60
    z = rng.uniform(-1.2, 0.5 if medium == "air" else -0.05, n)
    pts = np.column_stack([rng.uniform(23.0, 27.0, n), rng.uniform(-0.6, 0.6, n), z])
    px = cam.project(pts)
    seen = cam.in_frame(px)
    assert seen.sum() >= 30
    back = cam.backproject_to_y(px[seen], pts[seen, 1])
    assert np.max(np.linalg.norm(back - pts[seen], axis=1)) < 1e-6
    one = np.array([cam.backproject(p[None], lane_plane(y))[0]
                    for p, y in zip(px[seen], pts[seen, 1], strict=True)])
    np.testing.assert_allclose(back, one, atol=1e-12)


def test_backproject_misses_give_nan():
    cam = look_at("level", (1280, 720), 60.0, (0.0, -5.0, 2.0), (10.0, -5.0, 2.0), "air")
    # a level camera: the top image row looks above the horizon and never reaches the water;
    # the bottom row does, and goes on under water to the lane's plane
    px = np.array([[640.0, 0.0], [640.0, 720.0]])
    hit = cam.backproject(px, water_surface())
    assert np.isnan(hit[0]).all() and np.isfinite(hit[1]).all()
    assert np.isnan(cam.backproject(px, lane_plane(-6.0))[0]).all()  # parallel to the plane
    assert np.isnan(cam.backproject(px, Plane((-1.0, 0, 0), (1.0, 0, 0)))).all()  # behind


@pytest.mark.parametrize("fisheye", [False, True])
def test_undistort_inverts_distortion(fisheye):
    cam = deck_camera(dist=FISHEYE_DIST if fisheye else PINHOLE_DIST, fisheye=fisheye)
    u, v = np.meshgrid(np.linspace(0, 1920, 25), np.linspace(0, 1080, 15))
    ideal = np.column_stack([u.ravel(), v.ravel()])
    xy = (ideal - cam.K[:2, 2]) / np.diag(cam.K)[:2]
    obj = np.column_stack([xy, np.ones(len(xy))]).reshape(-1, 1, 3)
    if fisheye:
        distorted = cv2.fisheye.projectPoints(obj, np.zeros(3), np.zeros(3), cam.K,
                                              cam.dist)[0].reshape(-1, 2)
    else:
        distorted = cv2.projectPoints(obj, np.zeros(3), np.zeros(3), cam.K,
                                      cam.dist)[0].reshape(-1, 2)
    assert np.max(np.linalg.norm(distorted - ideal, axis=1)) > 20  # the lens really distorts
    und = cam.undistort_pixels(distorted)
    assert np.max(np.linalg.norm(und - ideal, axis=1)) < 1e-3
    assert np.allclose(cam.undistort_pixels(distorted, normalized=True), xy, atol=1e-6)


def test_calibration_toml_round_trip(tmp_path):
    cams = [window_camera(dist=PINHOLE_DIST), deck_camera(dist=FISHEYE_DIST, fisheye=True)]
    path = save_cameras(tmp_path / "calibration.toml", cams, comment="two cameras\nof a test")
    text = path.read_text()
    assert text.startswith("# two cameras\n# of a test\n")
    doc = tomllib.loads(text)
    assert set(doc) == {"cam_1", "cam_2", "metadata"}
    for key in ("name", "size", "matrix", "distortions", "rotation", "translation", "fisheye"):
        assert key in doc["cam_1"] and key in doc["cam_2"]
    assert doc["cam_1"]["size"] == [1920.0, 1080.0]
    back = load_cameras(path)
    assert [c.name for c in back] == ["window", "deck"]
    for a, b in zip(cams, back, strict=True):
        assert (a.size, a.medium, a.fisheye) == (b.size, b.medium, b.fisheye)
        for attr in ("K", "dist", "rvec", "tvec"):
            assert np.array_equal(getattr(a, attr), getattr(b, attr))
    assert load_camera(path, "deck").fisheye
    with pytest.raises(VisionError, match=r"holds 2 cameras \(window, deck\); say which"):
        load_camera(path)
    with pytest.raises(VisionError, match="no camera 'top'; it has window, deck"):
        load_camera(path, "top")


def test_pose2sim_file_without_k3_or_medium(tmp_path):
    path = tmp_path / "Calib.toml"
    path.write_text('[int_cam01_img]\nname = "int_cam01_img"\nsize = [ 1920.0, 1080.0,]\n'
                    "matrix = [ [ 1400.0, 0.0, 960.0,], [ 0.0, 1400.0, 540.0,], "
                    "[ 0.0, 0.0, 1.0,],]\ndistortions = [ -0.1, 0.02, 0.0, 0.0,]\n"
                    "rotation = [ 1.5, 0.0, 0.0,]\ntranslation = [ -25.0, 0.5, 4.0,]\n"
                    "fisheye = false\n\n[metadata]\nadjusted = false\nerror = 0.0\n")
    cam = load_camera(path)
    assert cam.name == "int_cam01_img" and cam.medium == "water"
    assert np.array_equal(cam.dist, [-0.1, 0.02, 0.0, 0.0, 0.0])


def test_camera_file_errors(tmp_path):
    with pytest.raises(VisionError, match="no such camera file"):
        load_cameras(tmp_path / "missing.toml")
    empty = tmp_path / "empty.toml"
    empty.write_text("[metadata]\nadjusted = false\n")
    with pytest.raises(VisionError, match="no camera in this file"):
        load_cameras(empty)
    good = save_cameras(tmp_path / "good.toml", [deck_camera()]).read_text()
    nomatrix = tmp_path / "nomatrix.toml"
    nomatrix.write_text("\n".join(ln for ln in good.splitlines() if not ln.startswith("matrix")))
    with pytest.raises(VisionError, match=r"camera \[cam_1\] has no 'matrix'"):
        load_cameras(nomatrix)
    zero = tmp_path / "zero.toml"
    zero.write_text(good.replace("size = [1920.0, 1080.0]", "size = [0.0, 1080.0]"))
    with pytest.raises(VisionError, match=r"zero\.toml: camera \[cam_1\]: .*image size must "
                                          r"be positive, got 0x1080"):
        load_cameras(zero)
    garbled = tmp_path / "garbled.toml"
    garbled.write_text("[cam_1\nsize = ")
    with pytest.raises(VisionError, match=r"not a readable calibration\.toml"):
        load_cameras(garbled)


def test_bad_cameras_and_planes():
    with pytest.raises(VisionError, match="distortions must be k1 k2 p1 p2"):
        deck_camera(dist=np.zeros(3))
    with pytest.raises(VisionError, match="fisheye camera takes 4 distortions"):
        deck_camera(dist=PINHOLE_DIST, fisheye=True)
    with pytest.raises(VisionError, match="normal must not be zero"):
        Plane(np.zeros(3), np.zeros(3))
    sunk = look_at("sunk", (1280, 720), 60.0, (0.0, -3.0, -0.5), (5.0, 0.0, -0.5), "air")
    with pytest.raises(VisionError, match=r"is in air but its centre is at z = -0\.500 m"):
        sunk.project(np.array([[5.0, 0.0, -1.0]]))
    with pytest.raises(VisionError, match=r"\[N,3\] array"):
        deck_camera().project(np.zeros((4, 2)))


@pytest.mark.parametrize(("name", "size", "fov", "pos", "target", "medium"), [
    ("side_window", (1920, 1080), 70.0, (25.0, -12.55, -0.70), (25.0, -8.75, -0.50), "water"),
    ("deck", (1280, 720), 60.0, (25.0, -14.5, 3.0), (25.0, -8.75, -0.30), "air"),
])
def test_sample_cameras(name, size, fov, pos, target, medium):
    cam = load_camera(CAMERAS / f"{name}.toml")
    ref = look_at(name, size, fov, pos, target, medium)  # the recipe in the file's header
    assert (cam.name, cam.size, cam.medium) == (name, size, medium)
    assert np.allclose(cam.K, ref.K) and np.allclose(cam.R, ref.R)
    assert np.allclose(cam.position_m, pos, atol=1e-9)
    x = np.linspace(23.0, 27.0, 21)
    y = np.full_like(x, -8.75)  # the filmed lane's centre line (lane 1)
    centre_line = np.column_stack([x, y, np.full_like(x, -0.3)])  # a swimmer's depth
    assert cam.in_frame(cam.project(centre_line)).all()
    if medium == "air":
        surface_line = np.column_stack([x, y, 0 * x])
        assert cam.in_frame(cam.project(surface_line)).all()


def test_surface_crossing_is_reciprocal():
    """Light paths reverse: from an eye under water to a point in air, and back, the ray
    crosses the surface at the same place."""
    rng = np.random.default_rng(7)
    eyes = np.column_stack([rng.uniform(0, 10, 20), rng.uniform(-3, 3, 20),
                            rng.uniform(-2, -0.1, 20)])
    target = np.array([4.0, -1.0, 2.5])
    from_water = np.array([surface_crossing(e, target[None], N_WATER, N_AIR)[0] for e in eyes])
    from_air = surface_crossing(target, eyes, N_AIR, N_WATER)
    assert np.max(np.abs(from_water - from_air)) < 1e-9
