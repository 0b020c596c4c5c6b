"""Placement of the reference: a simulated crawl is placed with known offsets (lane, depth,
heading, time) and filmed through the sample cameras (underwater side window; deck camera in
air, through the refracting surface), with pixel noise and dropped points; the fit must give the
offsets back. The differentiable camera matches vision.camera.Camera; the fallback without a
calibration recovers an image-plane similarity; bad input gets clear errors."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import torch

from app.analysis.placement import (
    UNCALIBRATED_WARNING,
    lane_y_m,
    place,
    place_rough,
    resample,
)
from app.analysis.torchcam import TorchCamera
from common.errors import StrokelabError
from common.paths import sample_configs_dir
from vision.camera import load_camera, look_at
from vision.track2d import Track2D

CAMS = sample_configs_dir() / "cameras"
LANE_M, DZ_M, YAW_DEG, SHIFT = -8.75 + 0.3, -0.1, 3.0, 2  # the truth; SHIFT samples of 0.02 s
START = 200  # observed frames from 4 s on: the swim from rest has reached its pace
NOISE_PX, DROP = 1.5, 0.1


@pytest.fixture(scope="module")
def ref():
    from sim import SwimConfig, simulate

    return simulate(SwimConfig(style="front_crawl", seconds=10.0))


def hips(kp: np.ndarray, names: list[str]) -> np.ndarray:
    return kp[:, [names.index("l_hip"), names.index("r_hip")]].mean(axis=1)


def film(ref, cam, direction=1.0, shift=SHIFT, yaw_deg=YAW_DEG, seed=0):
    """The reference placed by hand with the known offsets, swimming past ``cam`` toward
    ``direction`` x, showing the reference ``shift`` samples ahead of the time map (the
    identity): (track, time map, true pool keypoints [N,K,3])."""
    rng = np.random.default_rng(seed)
    names = list(ref.keypoint_names)
    kp = ref.keypoints[START + shift:START + shift + 300]
    n = len(kp)
    hc = hips(kp, names)
    x_path = cam.position_m[0] + direction * (hc[:, 0] - 0.5 * (hc[0, 0] + hc[-1, 0]))
    yaw = math.radians(yaw_deg) + (0.0 if direction > 0 else math.pi)
    c, s = math.cos(yaw), math.sin(yaw)
    q = kp - np.concatenate([hc[:, None, :2], np.zeros((n, 1, 1))], axis=-1)
    truth = np.stack([c * q[..., 0] - s * q[..., 1] + x_path[:, None],
                      s * q[..., 0] + c * q[..., 1] + LANE_M, q[..., 2] + DZ_M], axis=-1)
    px = cam.project(truth.reshape(-1, 3)).reshape(n, -1, 2)
    seen = cam.in_frame(px.reshape(-1, 2)).reshape(n, -1) & (rng.random((n, len(names))) > DROP)
    px = px + rng.normal(0.0, NOISE_PX, px.shape)
    px[~seen] = np.nan
    scores = np.where(seen, rng.uniform(0.6, 1.0, seen.shape), 0.0)
    t = ref.t[START:START + n]
    return Track2D(t, px, scores, tuple(names), camera=cam.name), t.copy(), truth


# --- the differentiable camera --------------------------------------------------------------

LENSES = {"pinhole": {}, "distorted": {"dist": np.array([-0.25, 0.08, 0.001, -0.0015, -0.01])},
          "fisheye": {"fisheye": True, "dist": np.array([0.05, -0.01, 0.002, 0.0])}}


@pytest.mark.parametrize("lens", LENSES)
@pytest.mark.parametrize("name", ["side_window", "deck"])
def test_torch_projection_matches_the_camera(name, lens):
    cam = replace(load_camera(CAMS / f"{name}.toml"), **LENSES[lens])
    rng = np.random.default_rng(1)
    pts = np.c_[rng.uniform(21, 29, 400), rng.uniform(-10.5, -7, 400), rng.uniform(-1.8, 0.6, 400)]
    pts[:5] = cam.position_m + np.array([0.0, -2.0, 0.0])  # behind the camera
    want = cam.project(pts)
    got, front = TorchCamera(cam).project(torch.as_tensor(pts))
    got = np.where(front.numpy()[:, None], got.numpy(), np.nan)
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
    assert np.isnan(want[:5]).all() and np.isfinite(want[5:]).all()
    np.testing.assert_allclose(got[5:], want[5:], atol=1e-6)
    if cam.medium == "air":
        assert (pts[5:, 2] < 0).sum() > 100  # many points were refracted


def test_torch_projection_gradients_are_those_of_the_camera():
    """Through refraction and distortion: the autograd Jacobian equals central differences of
    Camera.project (the implicit-function step gives the exact derivative of the crossing)."""
    cam = replace(load_camera(CAMS / "deck.toml"), **LENSES["distorted"])
    pts = np.array([[24.0, -8.4, -0.3], [26.5, -9.1, -1.2], [25.2, -8.0, 0.2]])
    jac = torch.autograd.functional.jacobian(
        lambda p: TorchCamera(cam).project(p)[0], torch.as_tensor(pts))  # [3,2,3,3]
    h = 1e-6
    for i in range(len(pts)):
        for a in range(3):
            d = np.zeros(3)
            d[a] = h
            num = (cam.project(pts[i] + d) - cam.project(pts[i] - d))[0] / (2 * h)
            np.testing.assert_allclose(jac[i, :, i, a].numpy(), num, rtol=1e-5, atol=1e-4)


# --- resampling -----------------------------------------------------------------------------

def test_resample_interpolates_and_marks_missing_times(ref):
    at = np.array([ref.t[10], 0.5 * (ref.t[20] + ref.t[21]), np.nan, ref.t[-1] + 1.0])
    t_obs = np.array([0.0, 0.04, 0.08, 0.12])
    r = resample(ref, at, t_obs)
    np.testing.assert_array_equal(r.t, t_obs)
    assert r.keypoints.shape == (4, *ref.keypoints.shape[1:])
    np.testing.assert_allclose(r.keypoints[0], ref.keypoints[10])
    np.testing.assert_allclose(r.box_quat[0], ref.box_quat[10])
    np.testing.assert_allclose(r.keypoints[1], 0.5 * (ref.keypoints[20] + ref.keypoints[21]))
    np.testing.assert_allclose(np.linalg.norm(r.box_quat[1], axis=-1), 1.0)
    a, b = ref.box_quat[20], ref.box_quat[21]  # the middle quaternion is halfway: same angle
    ang = lambda p, q: 2 * np.arccos(np.clip(np.abs((p * q).sum(-1)), 0, 1))  # noqa: E731
    np.testing.assert_allclose(ang(a, r.box_quat[1]), ang(b, r.box_quat[1]), atol=1e-9)
    assert np.isnan(r.keypoints[2:]).all() and np.isnan(r.box_quat[2:]).all()
    assert list(r.key_pose[2:]) == [-1, -1]
    assert r.key_pose[0] == ref.key_pose[10]


# --- the calibrated fit ---------------------------------------------------------------------

@pytest.mark.parametrize("direction", [1.0, -1.0])
@pytest.mark.parametrize("name", ["side_window", "deck"])
def test_the_fit_recovers_the_placement(ref, name, direction):
    cam = load_camera(CAMS / f"{name}.toml")
    track, ref_t, truth = film(ref, cam, direction)
    p = place(ref, ref_t, track, cam)
    dt = float(np.median(np.diff(ref.t)))
    got = p.params
    assert p.calibrated and p.warnings == []
    assert got["direction_x"] == direction
    assert got["lane_y_m"] == pytest.approx(LANE_M, abs=0.02)
    assert got["depth_offset_m"] == pytest.approx(DZ_M, abs=0.02)
    assert got["heading_offset_deg"] == pytest.approx(YAW_DEG, abs=0.3)
    assert got["heading_deg"] == pytest.approx(YAW_DEG + (0 if direction > 0 else 180), abs=0.3)
    assert got["time_offset_s"] == pytest.approx(SHIFT * dt, abs=0.25 * dt)
    # the noise alone gives an rms of sqrt(2) * 1.5 = 2.1 px
    assert p.rms_px < 1.25 * math.sqrt(2) * NOISE_PX
    err = np.linalg.norm(p.trajectory.keypoints - truth, axis=-1)
    assert np.nanmedian(err) < 0.005 and np.nanpercentile(err, 95) < 0.02
    np.testing.assert_array_equal(p.trajectory.t, track.t)
    # the pixels are the placed trajectory through the camera
    flat = cam.project(p.trajectory.keypoints.reshape(-1, 3)).reshape(p.pixels.shape)
    np.testing.assert_allclose(p.pixels, flat, atol=1e-9)


@pytest.mark.parametrize(("shift", "yaw_deg"), [(1, 3.0), (15, 10.0)])
def test_larger_offsets_and_frames_without_a_reference_time(ref, shift, yaw_deg):
    """A time offset of 0.02 s (once made the line search hide the swimmer behind the lens),
    0.3 s with 10 degrees; 20 frames without a reference time stay unplaced."""
    cam = load_camera(CAMS / "side_window.toml")
    track, ref_t, _ = film(ref, cam, -1.0, shift=shift, yaw_deg=yaw_deg)
    ref_t[100:120] = np.nan
    p = place(ref, ref_t, track, cam)
    dt = float(np.median(np.diff(ref.t)))
    assert p.params["time_offset_s"] == pytest.approx(shift * dt, abs=0.25 * dt)
    assert p.params["heading_offset_deg"] == pytest.approx(yaw_deg, abs=0.3)
    assert p.params["lane_y_m"] == pytest.approx(LANE_M, abs=0.02)
    assert np.isnan(p.trajectory.keypoints[100:120]).all() and np.isnan(p.pixels[100:120]).all()
    assert np.isfinite(p.trajectory.keypoints[120:200]).all()
    # the noise alone gives sqrt(2) * 1.5 = 2.1 px; the placed hips follow the observed ones'
    # smoothed path along the lane, and the shipped crawl surges (speed cv 0.15): 2.3-2.8 px
    # over seeds 0 and 1 of both cases (every keypoint alike, the time offset exact)
    assert p.rms_px < 1.35 * math.sqrt(2) * NOISE_PX


def test_a_swimmer_pitched_unlike_the_reference_does_not_sink_the_placement(ref):
    """A swimmer whose body is inclined 30 degrees more than the reference's (legs sunk: a
    technique difference the comparison must report, so the placement has no pitch): the fit
    may not trade the difference for a reference sunk out of the water or turned across the
    lane. It stays within the plausible ranges of FitSettings, and finds the lane."""
    from app.analysis.placement import FitSettings

    cam = load_camera(CAMS / "deck.toml")
    track, ref_t, truth = film(ref, cam)
    names = list(ref.keypoint_names)
    hc = hips(truth, names)[:, None, :]
    q = truth - hc
    c, s = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))  # head up, legs down
    pitched = np.stack([c * q[..., 0] - s * q[..., 2], q[..., 1],
                        s * q[..., 0] + c * q[..., 2]], axis=-1) + hc
    px = cam.project(pitched.reshape(-1, 3)).reshape(track.keypoints.shape)
    seen = np.isfinite(track.keypoints).all(-1) & cam.in_frame(px.reshape(-1, 2)).reshape(
        track.scores.shape)
    track = Track2D(track.t, np.where(seen[..., None], px, np.nan),
                    np.where(seen, track.scores, 0.0), track.names, camera=cam.name)
    got = place(ref, ref_t, track, cam).params
    st = FitSettings()
    assert (st.depth_range_m, st.heading_range_deg) == (0.3, 15.0)
    assert abs(got["depth_offset_m"]) <= 0.32
    assert abs(got["body_heading_deg"]) <= 16.0  # (unbounded: 29 degrees across the lane)
    assert got["lane_y_m"] == pytest.approx(LANE_M, abs=0.3)


def test_the_rough_placement_finds_lane_direction_and_progress(ref):
    cam = load_camera(CAMS / "deck.toml")
    track, ref_t, truth = film(ref, cam, direction=-1.0)
    r = place_rough(ref, ref_t, track, cam)
    assert r.params["direction_x"] == -1.0
    # turned round, and the reference's own heading taken out: its body along the lane
    assert r.params["heading_deg"] == pytest.approx(180.0 - r.params["reference_heading_deg"])
    assert r.params["body_heading_deg"] == 0.0
    assert r.params["lane_y_m"] == pytest.approx(LANE_M, abs=0.15)  # depth unknown: 10 cm off
    names = list(ref.keypoint_names)
    x_err = hips(r.trajectory.keypoints, names)[:, 0] - hips(truth, names)[:, 0]
    assert np.nanmedian(np.abs(x_err)) < 0.05


def test_the_lane_at_the_true_hip_depth(ref):
    """Through the nearly level side window, the lane from the hips is exact when the hip depth
    is (and 1 m off when the depth is 10 cm off, which the fit repairs)."""
    cam = load_camera(CAMS / "side_window.toml")
    track, _, truth = film(ref, cam)
    depth = float(np.median(hips(truth, list(ref.keypoint_names))[:, 2]))
    assert lane_y_m(cam, track, depth) == pytest.approx(LANE_M, abs=0.05)


def test_placed_boxes_move_with_the_keypoints(ref):
    cam = load_camera(CAMS / "deck.toml")
    track, ref_t, _ = film(ref, cam, direction=-1.0)
    p = place(ref, ref_t, track, cam)
    yaw = math.radians(p.params["heading_deg"])
    i = len(track) // 2
    src = resample(ref, np.array([ref_t[i] + p.params["time_offset_s"]]))
    got = p.trajectory
    # rigid: box-to-keypoint vectors turned by the heading
    rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0],
                   [0, 0, 1]])
    v_ref = src.box_pos[0] - src.keypoints[0, 0]
    v_got = got.box_pos[i] - got.keypoints[i, 0]
    np.testing.assert_allclose(v_got, v_ref @ rz.T, atol=1e-9)
    w, x, y, z = got.box_quat[i].T  # the boxes' x axes turned the same way
    x_axis = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], -1)
    w, x, y, z = src.box_quat[0].T
    x_ref = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], -1)
    np.testing.assert_allclose(x_axis, x_ref @ rz.T, atol=1e-9)


# --- without a calibration ------------------------------------------------------------------

def test_without_a_camera_an_image_plane_similarity(ref):
    """Observed pixels made from the reference's side view by a known similarity (mirrored:
    the swimmer heads left), 10% dropped, 5% wild: RANSAC keeps the wild ones out."""
    rng = np.random.default_rng(2)
    names = list(ref.keypoint_names)
    kp = ref.keypoints[START:START + 300]
    n, hc = len(kp), hips(kp, names)
    side = np.stack([-(kp[..., 0] - hc[:, None, 0]), -(kp[..., 2] - hc[:, None, 2])], -1)
    rot, scale = math.radians(4.0), 350.0
    m = scale * np.array([[math.cos(rot), -math.sin(rot)], [math.sin(rot), math.cos(rot)]])
    hip_px = np.stack([1500 - 380 * (hc[:, 0] - hc[0, 0]), 600 + 300 * hc[:, 2]], -1)
    px = side @ m.T + hip_px[:, None] + rng.normal(0, NOISE_PX, (n, len(names), 2))
    seen = rng.random((n, len(names))) > DROP
    wild = rng.random((n, len(names))) < 0.05
    px[wild] += rng.uniform(-200, 200, (wild.sum(), 2))
    px[~seen] = np.nan
    track = Track2D(ref.t[START:START + n], px, np.where(seen, 0.9, 0.0), tuple(names))
    p = place(ref, track.t.copy(), track, None)
    assert not p.calibrated and p.trajectory is None
    assert p.warnings == [UNCALIBRATED_WARNING]
    assert p.params["mirrored"] == 1.0
    assert p.params["scale_px_per_m"] == pytest.approx(scale, rel=0.005)
    assert p.params["rotation_deg"] == pytest.approx(4.0, abs=0.1)
    good = seen & ~wild
    r = np.linalg.norm(p.pixels - px, axis=-1)[good]
    assert np.sqrt(np.mean(r**2)) < 1.25 * math.sqrt(2) * NOISE_PX
    assert p.rms_px < 1.25 * math.sqrt(2) * NOISE_PX


def test_without_a_camera_real_perspective_runs_with_its_warning(ref):
    """Footage from the side window analysed as if uncalibrated: the similarity cannot follow
    the perspective (the swimmer 4.7 m away at the edges, 3.8 m in the middle), so the rms is
    tens of pixels, but the fit is upright and the right way round."""
    cam = load_camera(CAMS / "side_window.toml")
    track, ref_t, _ = film(ref, cam, direction=-1.0)
    p = place(ref, ref_t, track, None)
    assert p.params["mirrored"] == 1.0 and abs(p.params["rotation_deg"]) < 2.0
    assert p.rms_px < 40.0 and UNCALIBRATED_WARNING in p.warnings


# --- bad input ------------------------------------------------------------------------------

def test_bad_input_gets_clear_errors(ref):
    cam = load_camera(CAMS / "deck.toml")
    track, ref_t, _ = film(ref, cam)
    with pytest.raises(StrokelabError, match="time map has 10 reference times but the track"):
        place(ref, ref_t[:10], track, cam)
    kp = track.keypoints.copy()
    sc = track.scores.copy()
    names = list(track.names)
    sc[:, names.index("l_hip")] = 0.0
    kp[:, names.index("l_hip")] = np.nan
    no_hips = Track2D(track.t, kp, sc, track.names)
    for camera in (cam, None):
        with pytest.raises(StrokelabError, match=r"hips \(l_hip and r_hip\b.*never seen"):
            place(ref, ref_t, no_hips, camera)
    sky = look_at("sky", cam.size, 60.0, cam.position_m, cam.position_m + np.array([0.0, 3.0, 5.0]),
                  medium="air")
    with pytest.raises(StrokelabError, match="does not see the swimmer"):
        place(ref, ref_t, track, sky)
    with pytest.raises(StrokelabError, match="no reference time for any frame"):
        place(ref, np.full(len(track), np.nan), track, cam)
