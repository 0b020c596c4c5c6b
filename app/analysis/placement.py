"""The reference where the observed swimmer is: placed in their lane, depth, heading and progress
and projected through the same camera, so both sides of the comparison share one perspective.

Inputs: the reference Trajectory, the time map (for each observed frame, the reference time to
show there; NaN where none), the observed Track2D, and the calibrated Camera or None.

- :func:`resample`: the reference at the mapped times.
- :func:`lane_y_m`: the swimmer's lane, from the observed hip centre back-projected onto the
  horizontal plane at a typical hip depth.
- :func:`place_rough`: the resampled reference per frame without its own hip-centre horizontal
  track, turned to the observed heading (+x or -x) and put with its hip centre on the observed
  hip path (the hip pixels' rays met with the lane's vertical plane, smoothed).
- :func:`place`: the rough placement refined by a robust reprojection fit on CPU torch (a
  differentiable twin of the camera, :mod:`app.analysis.torchcam`) of five numbers: lane offset,
  depth offset, heading offset, along-lane offset and the reference's time offset. Without a
  camera: an image-plane similarity fitted with RANSAC (:func:`place_image_plane`).

docs/analysis.md ("Placement of the reference") says what it fits and how well.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace

import numpy as np
import torch

from app.analysis.signals import smooth
from app.analysis.torchcam import DTYPE, TorchCamera
from common.errors import StrokelabError
from sim.trajectory import Trajectory
from vision.camera import Camera, Plane
from vision.track2d import Track2D

log = logging.getLogger(__name__)

HIPS = ("l_hip", "r_hip")
UNCALIBRATED_WARNING = ("no calibrated camera: the reference is fitted in the image plane only; "
                        "angles are measured in the image plane, lengths and speeds are not "
                        "measured")


@dataclass(frozen=True)
class FitSettings:
    """Settings of the placement fits (units in the names)."""

    path_smooth_s: float = 0.15  # Savitzky-Golay window of the observed hip path
    path_extend_s: float = 0.5  # the path goes on at the mean speed this long beyond the hips
    huber_px: float = 3.0  # the robust loss is quadratic up to this residual, linear beyond
    lbfgs_iterations: int = 60  # per stage (two stages)
    ransac_threshold_trunk: float = 0.15  # image-plane fit: inlier residual, share of the trunk
    ransac_trials: int = 300
    poor_fit_px: float = 8.0  # a warning when the trunk's rms (the placement's own error) is above
    # The body is placed by its trunk (the head turns on the neck: a lifted head is technique
    # too). The limbs are where a swimmer's technique departs from the reference, and at full
    # weight a bent knee or a sitting hip pulls the fit into a wrong depth and heading that
    # shrink the very difference the comparison measures.
    trunk_keypoints: tuple[str, ...] = ("neck", "l_shoulder", "r_shoulder", "l_hip", "r_hip")
    limb_weight: float = 0.25  # a limb point's weight in the fit, against a trunk point's 1
    # Plausible ranges, free inside, steep outside (as costly as every point off by the Huber
    # corner per ``range_soft_*`` beyond): a swimmer in a lane heads along it (15 degrees off
    # crosses a 2.5 m lane in 9 m) and floats near the reference's depth. The heading is the
    # placed body's against the lane (the reference's own, which steers a few degrees either
    # way, is taken out first). The placement has
    # no pitch (a trunk inclined more than the reference's is a difference to report), and
    # without the ranges the fit trades such a difference for a wrong pose: seen from the
    # deck camera a body pitched 20-50 degrees is matched by a reference turned as many
    # degrees across the lane, and at 50 degrees sunk 2.3 m (tests/app/test_placement.py).
    # Inside the ranges nothing biases the fit.
    depth_range_m: float = 0.3
    heading_range_deg: float = 15.0
    range_soft_m: float = 0.02
    range_soft_deg: float = 1.0


@dataclass
class Placement:
    """The placed reference.

    - ``trajectory``: the reference at the observed times ``t [N]`` in the pool frame, placed
      (None without a calibrated camera);
    - ``pixels [N,K,2]``: its keypoints in the image, in the order of the track's names (NaN
      behind the camera, where the time map has no time, or for names the reference lacks);
    - ``params``: the fitted values, units in the names;
    - ``rms_px``: root mean square length of the 2D residuals over the observed points the fit
      used (all of them for the calibrated fit, whose loss is robust; RANSAC's inliers for the
      image-plane fit, whose ``params["rms_all_px"]`` is over all);
    - ``calibrated``: whether a calibrated camera placed it (else an image-plane fit);
    - ``warnings``: sentences for the report.
    """

    trajectory: Trajectory | None
    pixels: np.ndarray
    params: dict[str, float]
    rms_px: float
    calibrated: bool
    warnings: list[str] = field(default_factory=list)


# --- resampling -----------------------------------------------------------------------------

def _interp_index(t_s: np.ndarray, at_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Linear interpolation of samples at ``t_s [T]`` to ``at_s [N]``: (i [N], w [N], ok [N]),
    value = x[i] (1 - w) + x[i + 1] w; ``ok`` False where ``at_s`` is NaN or outside the
    samples."""
    ok = np.isfinite(at_s) & (at_s >= t_s[0]) & (at_s <= t_s[-1])
    a = np.where(ok, at_s, t_s[0])
    i = np.clip(np.searchsorted(t_s, a, side="right") - 1, 0, len(t_s) - 2)
    w = (a - t_s[i]) / (t_s[i + 1] - t_s[i])
    return i, w, ok


def _lerp(x: np.ndarray, i: np.ndarray, w: np.ndarray, ok: np.ndarray) -> np.ndarray:
    wb = w.reshape(-1, *([1] * (x.ndim - 1)))
    out = x[i] * (1.0 - wb) + x[i + 1] * wb
    out[~ok] = np.nan
    return out


def _nlerp_quat(q: np.ndarray, i: np.ndarray, w: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """[T,B,4] unit quaternions -> [N,B,4] normalised lerp on the shorter arc (at 50 Hz within
    a few thousandths of a degree of slerp)."""
    a, b = q[i], q[i + 1]
    b = np.where((a * b).sum(-1, keepdims=True) < 0, -b, b)
    out = a * (1.0 - w[:, None, None]) + b * w[:, None, None]
    out /= np.linalg.norm(out, axis=-1, keepdims=True)
    out[~ok] = np.nan
    return out


def resample(ref: Trajectory, ref_t_s: np.ndarray, t_s: np.ndarray | None = None) -> Trajectory:
    """The reference at the times ``ref_t_s [N]`` (s, on its own clock): positions
    (``box_pos [N,B,3]``, ``keypoints [N,K,3]``), ``joint_angles [N,J]`` and
    ``torso_density [N]`` linearly interpolated, ``box_quat [N,B,4]`` by normalised lerp,
    ``key_pose [N]`` and ``cycle [N]`` from the nearer sample. Rows where ``ref_t_s`` is NaN or
    outside the reference's samples are NaN (-1 for ``key_pose`` and ``cycle``). Its ``t`` is
    ``t_s [N]`` (the observed frames' times) if given, else ``ref_t_s``."""
    ref_t = np.asarray(ref_t_s, dtype=float).reshape(-1)
    t_out = ref_t if t_s is None else np.asarray(t_s, dtype=float).reshape(-1)
    if len(t_out) != len(ref_t):
        raise StrokelabError(f"resample: {len(ref_t)} reference times for {len(t_out)} frames")
    if len(ref) < 2:
        raise StrokelabError("resample: the reference needs at least two samples")
    i, w, ok = _interp_index(np.asarray(ref.t, float), ref_t)
    near = np.where(w < 0.5, i, i + 1)

    def pick(x: np.ndarray) -> np.ndarray:
        return np.where(ok, np.asarray(x)[near], -1)

    meta = dict(ref.metadata)
    meta["resampled"] = {"frames": len(ref_t), "frames_without_reference": int((~ok).sum())}
    return replace(ref, t=t_out, box_pos=_lerp(ref.box_pos, i, w, ok),
                   box_quat=_nlerp_quat(ref.box_quat, i, w, ok),
                   keypoints=_lerp(ref.keypoints, i, w, ok),
                   joint_angles=_lerp(np.asarray(ref.joint_angles, float), i, w, ok),
                   key_pose=pick(ref.key_pose), cycle=pick(ref.cycle),
                   torso_density=_lerp(np.asarray(ref.torso_density, float), i, w, ok),
                   metadata=meta)


# --- the observed swimmer -------------------------------------------------------------------

def _seen(track: Track2D, name: str) -> np.ndarray:
    """[N,2] a keypoint's pixels, NaN where unseen (score 0)."""
    p = track.keypoints[:, track.index(name)].copy()
    p[~(track.scores[:, track.index(name)] > 0)] = np.nan
    return p


def despike(x: np.ndarray, window: int, k_mad: float = 5.0) -> np.ndarray:
    """[N] with NaN where a value lies more than ``k_mad`` robust standard deviations
    (1.4826 MAD of all deviations) off the median of its ``window`` nearest known neighbours
    (itself left out: a pose model's occasional wild point); NaN stays NaN."""
    out = np.array(x, dtype=float)
    idx = np.flatnonzero(np.isfinite(out))
    half = max(1, window // 2)
    if len(idx) < 2 * half + 1:
        return out
    v = np.pad(out[idx], half, mode="reflect", reflect_type="odd")
    near = np.lib.stride_tricks.sliding_window_view(v, 2 * half + 1)
    med = np.median(np.delete(near, half, axis=-1), axis=-1)
    dev = np.abs(out[idx] - med)
    sigma = 1.4826 * np.median(dev)
    out[idx[dev > k_mad * max(sigma, 1e-9)]] = np.nan
    return out


def hip_pixels(track: Track2D, despike_s: float = 0.3) -> np.ndarray:
    """[N,2] the observed hip centre (px), NaN where either hip is unseen or where it jumps off
    its running median over ``despike_s`` (:func:`despike`); an error if the hips are never
    seen together."""
    hip = 0.5 * (_seen(track, HIPS[0]) + _seen(track, HIPS[1]))
    if not np.isfinite(hip).all(axis=1).any():
        raise StrokelabError("the observed swimmer's hips (l_hip and r_hip together) are never "
                             "seen in the track: cannot place the reference")
    if len(track) > 1 and despike_s > 0:
        n = round(despike_s / float(np.median(np.diff(track.t))))
        spikes = ~np.isfinite(np.stack([despike(hip[:, j], n) for j in range(2)], -1))
        hip[spikes.any(axis=1)] = np.nan
    return hip


def lane_y_m(camera: Camera, track: Track2D, depth_m: float) -> float:
    """The swimmer's lane (pool y, m): the median y of the observed hip centre pixels
    back-projected onto the horizontal plane z = ``depth_m`` (a typical hip depth, e.g. the
    reference's median hip z, about -0.2 m). Through a camera nearly level with the swimmer the
    estimate moves by (camera to swimmer distance) / (height difference) times any error in
    ``depth_m``: :func:`place` refines it."""
    hip = hip_pixels(track)
    ok = np.isfinite(hip).all(axis=1)
    plane = Plane(np.array([0.0, 0.0, float(depth_m)]), np.array([0.0, 0.0, 1.0]))
    y = camera.backproject(hip[ok], plane)[:, 1]
    y = y[np.isfinite(y)]
    if y.size == 0:
        raise StrokelabError(f"camera {camera.name!r} does not see the swimmer: no observed hip "
                             f"pixel's ray meets the water at z = {depth_m:g} m in front of it "
                             "(is it the camera that filmed this track?)")
    return float(np.median(y))


def _fill(t_s: np.ndarray, x: np.ndarray, extend_s: float) -> np.ndarray:
    """[N] with interior gaps filled linearly and the ends extended for ``extend_s`` at the
    mean rate (the slope of the straight line fitted to all known samples); NaN beyond."""
    ok = np.isfinite(x)
    if ok.sum() < 2:
        return np.where(ok, x, np.nan)
    ts, xs = t_s[ok], x[ok]
    rate = np.polyfit(ts, xs, 1)[0]
    out = np.interp(t_s, ts, xs)
    out = np.where(t_s < ts[0], xs[0] + rate * (t_s - ts[0]), out)
    out = np.where(t_s > ts[-1], xs[-1] + rate * (t_s - ts[-1]), out)
    return np.where((t_s >= ts[0] - extend_s) & (t_s <= ts[-1] + extend_s), out, np.nan)


def _smooth_path(t_s: np.ndarray, x: np.ndarray, settings: FitSettings) -> np.ndarray:
    """[N] a path with its gaps filled (:func:`_fill`), then smoothed (Savitzky-Golay)."""
    return smooth(_fill(t_s, x, settings.path_extend_s), t_s, settings.path_smooth_s)


@dataclass(frozen=True)
class HipPath:
    """The observed hip centre along the lane: ``x_m [N]`` on the vertical plane
    y = ``lane_y_m``, and ``dx_dy [N]``, how that x moves per metre the plane moves (the hip
    pixel's ray is straight there), both smoothed and gap-filled; ``direction`` +1 (swims
    toward +x) or -1."""

    lane_y_m: float
    x_m: np.ndarray
    dx_dy: np.ndarray
    direction: float


def hip_path(camera: Camera, track: Track2D, lane_m: float,
             settings: FitSettings = FitSettings()) -> HipPath:
    """The observed swimmer's progress along the lane ``y = lane_m`` (see :class:`HipPath`).
    The direction is the sign of the median of head x minus hip x on that plane (a swimmer's
    head leads, also when a camera pans with them); without a head, of the progress."""
    hip = hip_pixels(track)
    x = np.full((2, len(track)), np.nan)
    ok = np.isfinite(hip).all(axis=1)
    for j, y in enumerate((lane_m, lane_m + 1.0)):
        x[j, ok] = camera.backproject(hip[ok], Plane.lane_plane(y))[:, 0]
    if not np.isfinite(x[0]).any():
        raise StrokelabError(f"camera {camera.name!r} does not see the swimmer: no observed hip "
                             f"pixel's ray meets the lane's plane y = {lane_m:.2f} m in front "
                             "of it")
    t = track.t
    x0 = _smooth_path(t, x[0], settings)
    slope = _smooth_path(t, x[1] - x[0], settings)
    head = _seen(track, "head")
    hok = np.isfinite(head).all(axis=1)
    lead = np.full(len(track), np.nan)
    if hok.any():
        lead[hok] = camera.backproject(head[hok], Plane.lane_plane(lane_m))[:, 0] - x[0, hok]
    lead = lead[np.isfinite(lead)]
    if lead.size:
        direction = 1.0 if np.median(lead) >= 0 else -1.0
    else:
        good = np.isfinite(x[0])
        progress = np.polyfit(t[good], x[0, good], 1)[0] if good.sum() > 1 else 0.0
        direction = 1.0 if progress >= 0 else -1.0
    return HipPath(lane_m, x0, slope, direction)


# --- the rigid placement --------------------------------------------------------------------

def _hip_centre(points: np.ndarray, names: list[str]) -> np.ndarray:
    return points[:, [names.index(h) for h in HIPS]].mean(axis=1)


def ref_direction(ref: Trajectory) -> float:
    """+1 if the reference swims toward +x (its head ahead of its hips in x), else -1."""
    names = list(ref.keypoint_names)
    lead = ref.keypoints[:, names.index("head"), 0] - _hip_centre(ref.keypoints, names)[:, 0]
    lead = lead[np.isfinite(lead)]
    return 1.0 if lead.size == 0 or np.median(lead) >= 0 else -1.0


def place_rigid(ref_at: Trajectory, hip_x_m: np.ndarray, lane_m: float, dz_m: float,
                yaw_rad: float) -> Trajectory:
    """Each frame of ``ref_at`` (already at the observed times) moved rigidly: its hip centre's
    horizontal position removed, turned by ``yaw_rad`` about the vertical through the hip
    centre, and put at (``hip_x_m [N]``, ``lane_m``), all heights moved by ``dz_m``. Boxes and
    keypoints alike; box orientations turned by the same yaw."""
    names = list(ref_at.keypoint_names)
    hc = _hip_centre(ref_at.keypoints, names)  # [N,3]
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    shift = np.stack([np.asarray(hip_x_m, float), np.full(len(hc), lane_m),
                      np.full(len(hc), dz_m)], axis=-1)

    def move(p: np.ndarray) -> np.ndarray:
        q = p - np.concatenate([hc[:, None, :2], np.zeros_like(hc[:, None, :1])], axis=-1)
        return q @ rot.T + shift[:, None, :]

    qz = np.array([math.cos(yaw_rad / 2), 0.0, 0.0, math.sin(yaw_rad / 2)])
    meta = dict(ref_at.metadata)
    return replace(ref_at, keypoints=move(ref_at.keypoints), box_pos=move(ref_at.box_pos),
                   box_quat=_quat_mul(qz, ref_at.box_quat), metadata=meta)


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a * b of (w, x, y, z) quaternions, broadcast over leading axes."""
    aw, ax, ay, az = np.moveaxis(np.broadcast_to(a, np.broadcast_shapes(a.shape, b.shape)), -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw],
                    axis=-1)


def _check_inputs(ref: Trajectory, ref_t_s: np.ndarray, track: Track2D) -> np.ndarray:
    ref_t = np.asarray(ref_t_s, dtype=float).reshape(-1)
    if len(ref_t) != len(track):
        raise StrokelabError(f"the time map has {len(ref_t)} reference times but the track has "
                             f"{len(track)} frames: they must come from the same video")
    missing = [h for h in (*HIPS, "head") if h not in ref.keypoint_names]
    if missing:
        raise StrokelabError(f"the reference has no keypoint {', '.join(missing)}")
    if not np.isfinite(ref_t).any():
        raise StrokelabError("the time map gives no reference time for any frame")
    return ref_t


def in_track_order(points: np.ndarray, ref_names, track_names) -> np.ndarray:
    """[N,K_ref,D] the reference's points -> [N,K_track,D] in the track's keypoint order, NaN
    for names the reference lacks."""
    ref_names = list(ref_names)
    out = np.full((points.shape[0], len(track_names), points.shape[2]), np.nan)
    for k, name in enumerate(track_names):
        if name in ref_names:
            out[:, k] = points[:, ref_names.index(name)]
    return out


def _project(camera: Camera, points_m: np.ndarray, track: Track2D,
             ref_names: list[str]) -> np.ndarray:
    """[N,K_ref,3] pool points -> [N,K_track,2] pixels in the track's order (NaN for names the
    reference lacks, behind the camera, or where the points are NaN)."""
    pts = in_track_order(points_m, ref_names, track.names)
    out = np.full((*pts.shape[:2], 2), np.nan)
    ok = np.isfinite(pts).all(axis=2)
    out[ok] = camera.project(pts[ok])
    return out


def _rms(pixels: np.ndarray, track: Track2D, only: tuple[str, ...] | None = None
         ) -> tuple[float, int]:
    """RMS 2D residual length (px) over the observed points with a projected counterpart (of
    the keypoints named in ``only``, all when None), and their count."""
    r = pixels - track.keypoints
    d2 = (r**2).sum(-1)
    use = np.isfinite(d2) & (track.scores > 0)
    if only is not None:
        use &= np.isin(np.asarray(track.names), only)[None, :]
    return (float(np.sqrt(d2[use].mean())) if use.any() else float("nan")), int(use.sum())


def place_rough(ref: Trajectory, ref_t_s: np.ndarray, track: Track2D,
                camera: Camera, settings: FitSettings = FitSettings()) -> Placement:
    """The rough placement for a calibrated camera: lane from :func:`lane_y_m` at the
    reference's median hip depth, progress and direction from :func:`hip_path`, and the
    resampled reference placed there by :func:`place_rigid` (turned 180 degrees about z when
    the observed swimmer goes the other way in x), no depth or time offset."""
    ref_t = _check_inputs(ref, ref_t_s, track)
    names = list(ref.keypoint_names)
    depth = float(np.nanmedian(_hip_centre(ref.keypoints, names)[:, 2]))
    lane = lane_y_m(camera, track, depth)
    path = hip_path(camera, track, lane, settings)
    ref_at = resample(ref, ref_t, track.t)
    # the reference's own heading over the shown frames (a simulated swimmer steers, a few
    # degrees either way from cycle to cycle) is taken out: the placed body heads along the
    # lane, and the fit's heading is the swimmer's against the lane
    own = _body_yaw(ref_at, ref_direction(ref))
    yaw0 = (0.0 if path.direction == ref_direction(ref) else math.pi) - own
    placed = place_rigid(ref_at, path.x_m, lane, 0.0, yaw0)
    px = _project(camera, placed.keypoints, track, names)
    _check_in_view(px, camera)
    rms, _ = _rms(px, track)
    params = {"lane_y_m": lane, "rough_lane_y_m": lane, "hip_depth_m": depth,
              "direction_x": path.direction, "reference_heading_deg": math.degrees(own),
              "heading_deg": math.degrees(yaw0), "heading_offset_deg": -math.degrees(own),
              "body_heading_deg": 0.0, "depth_offset_m": 0.0, "along_offset_m": 0.0,
              "time_offset_s": 0.0}
    return Placement(placed, px, params, rms, True, [])


def _body_yaw(ref_at: Trajectory, direction: float) -> float:
    """The circular mean (rad) over the rows with known keypoints of the body axis's heading
    (hip centre to neck, horizontal) from the reference's swimming direction along x
    (``direction`` +1 or -1)."""
    names = list(ref_at.keypoint_names)
    axis = ref_at.keypoints[:, names.index("neck"), :2] - _hip_centre(ref_at.keypoints,
                                                                      names)[:, :2]
    ok = np.isfinite(axis).all(axis=1)
    if not ok.any():
        return 0.0
    a = np.arctan2(direction * axis[ok, 1], direction * axis[ok, 0])
    return float(np.arctan2(np.sin(a).mean(), np.cos(a).mean()))


def _check_in_view(px: np.ndarray, camera: Camera) -> None:
    if not np.isfinite(px).any():
        raise StrokelabError(f"camera {camera.name!r} does not see the placed reference: every "
                             "keypoint is behind it (is it the camera that filmed this track?)")


# --- the fine fit ---------------------------------------------------------------------------

_SCALES = np.array([0.1, 0.1, 0.05, 0.1, 0.02])  # dy m, dz m, dyaw rad, dx m, dt s: unit steps


def place(ref: Trajectory, ref_t_s: np.ndarray, track: Track2D, camera: Camera | None,
          settings: FitSettings = FitSettings()) -> Placement:
    """The reference placed where the observed swimmer is (see the module's docstring).

    With a calibrated ``camera``: the rough placement, then five parameters (lane offset dy,
    depth offset dz, heading offset dyaw, along-lane offset dx, reference time offset dt)
    fitted by L-BFGS on a score-weighted Huber loss of the reprojection error (px) of the
    reference's keypoints against the observed ones, through the differentiable camera (lens
    distortion, refraction for air cameras); the reference at ``ref_t_s + dt`` by linear
    interpolation of its samples. Without: :func:`place_image_plane`."""
    if camera is None:
        return place_image_plane(ref, ref_t_s, track, settings)
    rough = place_rough(ref, ref_t_s, track, camera, settings)
    ref_t = np.asarray(ref_t_s, dtype=float).reshape(-1)
    names = list(ref.keypoint_names)
    lane = rough.params["lane_y_m"]
    path = hip_path(camera, track, lane, settings)
    yaw0 = math.radians(rough.params["heading_deg"])

    frames = np.flatnonzero(np.isfinite(ref_t) & np.isfinite(path.x_m) & np.isfinite(path.dx_dy))
    pairs = [(k, names.index(n)) for k, n in enumerate(track.names) if n in names]
    k_obs, k_ref = (np.array(v) for v in zip(*pairs, strict=True))
    obs = track.keypoints[frames][:, k_obs]
    wts = np.where(np.isfinite(obs).all(-1), track.scores[frames][:, k_obs], 0.0)
    wts = np.clip(wts, 0.0, None)
    trunk = np.isin(np.asarray(track.names)[k_obs], settings.trunk_keypoints)
    wts = wts * np.where(trunk, 1.0, settings.limb_weight)
    if not (wts > 0).any():
        raise StrokelabError("no observed keypoint falls in a frame the time map covers: "
                             "nothing to fit the placement to")
    model = _Model(ref, ref_t[frames], path, frames, yaw0, TorchCamera(camera), k_ref)
    obs_t = torch.as_tensor(np.nan_to_num(obs), dtype=DTYPE)
    w_t = torch.as_tensor(wts, dtype=DTYPE)
    theta = torch.zeros(5, dtype=DTYPE, requires_grad=True)
    scale = torch.as_tensor(_SCALES, dtype=DTYPE)

    def loss_fn(mask: torch.Tensor) -> torch.Tensor:
        px, front = model(theta * scale * mask)
        r = torch.sqrt(((px - obs_t) ** 2).sum(-1) + 1e-12)
        d = settings.huber_px
        rho = torch.where(r <= d, 0.5 * r * r, d * (r - 0.5 * d))
        # a point moved behind the camera costs as much as one 1000 px off (else a trial step
        # that hides the swimmer behind the lens would look like a perfect fit)
        rho = torch.where(front, rho, torch.full_like(rho, d * (1000.0 - 0.5 * d)))
        # the plausible ranges of depth and heading
        p = theta * scale * mask
        over_z = torch.relu(p[1].abs() - settings.depth_range_m) / settings.range_soft_m
        over_yaw = (torch.relu(p[2].abs() - math.radians(settings.heading_range_deg))
                    / math.radians(settings.range_soft_deg))
        return (w_t * rho).sum() / w_t.sum() + 0.5 * d * d * (over_z ** 2 + over_yaw ** 2)

    # stage 1: the pose in space (dt held at 0); stage 2: all five
    for mask in (torch.tensor([1.0, 1, 1, 1, 0], dtype=DTYPE), torch.ones(5, dtype=DTYPE)):
        opt = torch.optim.LBFGS([theta], lr=1.0, max_iter=settings.lbfgs_iterations,
                                history_size=20, line_search_fn="strong_wolfe",
                                tolerance_grad=1e-10, tolerance_change=1e-14)

        def closure(mask=mask, opt=opt):
            opt.zero_grad()
            loss = loss_fn(mask)
            loss.backward()
            return loss

        opt.step(closure)
    dy, dz, dyaw, dx, dt = (theta.detach().numpy() * _SCALES).tolist()
    if not np.isfinite([dy, dz, dyaw, dx, dt]).all():
        raise StrokelabError(f"the placement fit through camera {camera.name!r} diverged; "
                             "check the calibration and the track")

    ref_at = resample(ref, _clamp_times(ref_t + dt, ref.t), track.t)
    lane_fit = lane + dy
    placed = place_rigid(ref_at, path.x_m + dy * path.dx_dy + dx, lane_fit, dz, yaw0 + dyaw)
    placed.metadata["placement"] = {"camera": camera.name, "lane_y_m": lane_fit,
                                    "time_offset_s": dt}
    px = _project(camera, placed.keypoints, track, names)
    _check_in_view(px, camera)
    rms, used = _rms(px, track)
    trunk_rms, _ = _rms(px, track, settings.trunk_keypoints)
    params = {**rough.params, "lane_y_m": lane_fit, "depth_offset_m": dz,
              "heading_offset_deg": rough.params["heading_offset_deg"] + math.degrees(dyaw),
              "body_heading_deg": math.degrees(dyaw),
              "heading_deg": math.degrees(yaw0 + dyaw), "along_offset_m": dx,
              "time_offset_s": dt, "points_used": float(used), "trunk_rms_px": trunk_rms}
    warnings = []
    # the limbs' residual is the technique difference the comparison measures; the trunk's is
    # the placement's own error
    if trunk_rms > settings.poor_fit_px:
        warnings.append(f"the reference's trunk fits the observed one poorly (rms "
                        f"{trunk_rms:.1f} px through camera {camera.name!r}): check the "
                        "calibration and the track")
    log.info("placement: lane %.3f m, dz %.3f m, heading %+.2f deg from the lane, dx %.3f m, "
             "dt %+.3f s, rms %.2f px over %d points", lane_fit, dz, math.degrees(dyaw), dx, dt,
             rms, used)
    return Placement(placed, px, params, rms, True, warnings)


def _clamp_times(tau: np.ndarray, t_s: np.ndarray) -> np.ndarray:
    """Finite times brought into the reference's span [t0, tN]; NaN stays NaN."""
    return np.where(np.isfinite(tau), np.clip(tau, t_s[0], t_s[-1]), np.nan)


class _Model:
    """The placed reference's keypoints in the image as a function of
    theta = (dy m, dz m, dyaw rad, dx m, dt s): [F,K,2] pixels and [F,K] in front, for the F
    frames the time map covers."""

    def __init__(self, ref: Trajectory, ref_t_s: np.ndarray, path: HipPath, frames: np.ndarray,
                 yaw0: float, cam: TorchCamera, k_ref: np.ndarray):
        names = list(ref.keypoint_names)
        self.t_ref = torch.as_tensor(np.asarray(ref.t, float), dtype=DTYPE)
        self.kp = torch.as_tensor(ref.keypoints, dtype=DTYPE)  # [T,K,3]
        self.hips = [names.index(h) for h in HIPS]
        self.k_ref = torch.as_tensor(k_ref)
        self.ref_t = torch.as_tensor(ref_t_s, dtype=DTYPE)
        self.x0 = torch.as_tensor(path.x_m[frames], dtype=DTYPE)
        self.slope = torch.as_tensor(path.dx_dy[frames], dtype=DTYPE)
        self.lane = path.lane_y_m
        self.yaw0 = yaw0
        self.cam = cam

    def __call__(self, theta: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        dy, dz, dyaw, dx, dt = theta
        tau = torch.clamp(self.ref_t + dt, float(self.t_ref[0]), float(self.t_ref[-1]))
        i = torch.clamp(torch.searchsorted(self.t_ref, tau.detach(), right=True) - 1,
                        0, len(self.t_ref) - 2)
        w = ((tau - self.t_ref[i]) / (self.t_ref[i + 1] - self.t_ref[i]))[:, None, None]
        p = self.kp[i] * (1.0 - w) + self.kp[i + 1] * w  # [F,K,3]
        hc = p[:, self.hips].mean(1)  # [F,3]
        q = p[:, self.k_ref] - torch.cat([hc[:, None, :2], torch.zeros_like(hc[:, None, :1])],
                                         -1)
        yaw = self.yaw0 + dyaw
        c, s = torch.cos(yaw), torch.sin(yaw)
        x = c * q[..., 0] - s * q[..., 1] + (self.x0 + dy * self.slope + dx)[:, None]
        y = s * q[..., 0] + c * q[..., 1] + self.lane + dy
        z = q[..., 2] + dz
        return self.cam.project(torch.stack([x, y, z], -1))


# --- without a calibration ------------------------------------------------------------------

def place_image_plane(ref: Trajectory, ref_t_s: np.ndarray, track: Track2D,
                      settings: FitSettings = FitSettings()) -> Placement:
    """The fallback without a calibrated camera: the reference seen from the side (its (x, z)
    per frame, relative to its hip centre, mirrored to the observed swimming direction in the
    image, z up turned to pixel y down) mapped onto the observed pixels relative to the
    observed hip centre (smoothed) by one similarity (scale px/m, rotation, shift) for the whole
    clip, fitted robustly: scikit-image's RANSAC, then ``estimate_transform("similarity")`` on
    its inliers; then each frame's anchor moves by the median residual of its inliers (at least
    three). No time offset is fitted; ``trajectory`` is None (nothing is placed in the
    pool), and the Placement carries :data:`UNCALIBRATED_WARNING`."""
    from skimage.measure import ransac
    from skimage.transform import SimilarityTransform, estimate_transform

    from app.analysis.angles import swimming_sign
    from app.analysis.signals import trunk_length

    ref_t = _check_inputs(ref, ref_t_s, track)
    names = list(ref.keypoint_names)
    ref_at = resample(ref, ref_t, track.t)
    hip = hip_pixels(track)
    hip_s = np.stack([_smooth_path(track.t, hip[:, j], settings) for j in range(2)], -1)
    head = _seen(track, "head")
    mirror = swimming_sign((head - hip)[:, 0]) * ref_direction(ref)

    side = ref_at.keypoints - _hip_centre(ref_at.keypoints, names)[:, None, :]
    src_all = np.stack([mirror * side[..., 0], -side[..., 2]], -1)  # [N,K_ref,2] m
    k_pairs = [(k, names.index(n)) for k, n in enumerate(track.names) if n in names]
    src = np.full((len(track), len(track.names), 2), np.nan)
    for k, kr in k_pairs:
        src[:, k] = src_all[:, kr]
    dst = track.keypoints - hip_s[:, None, :]
    use = np.isfinite(src).all(-1) & np.isfinite(dst).all(-1) & (track.scores > 0)
    if use.sum() < 3:
        raise StrokelabError(f"only {int(use.sum())} observed keypoints fall in frames the time "
                             "map covers: too few to fit the reference in the image")
    s_pts, d_pts = src[use], dst[use]
    thr = settings.ransac_threshold_trunk * trunk_length(track.keypoints, track.names)
    model, inliers = ransac((s_pts, d_pts), SimilarityTransform, min_samples=2,
                            residual_threshold=thr, max_trials=settings.ransac_trials, rng=0)
    if model is None or inliers is None or inliers.sum() < 3:
        raise StrokelabError("the image-plane fit of the reference found no consistent "
                             "placement (RANSAC): the track may not show a swimmer")
    tf = estimate_transform("similarity", s_pts[inliers], d_pts[inliers])
    # each frame's anchor: the smoothed hip centre, moved by the median residual of that
    # frame's inliers (the hip centre alone is two noisy points; its bob is lost in smoothing)
    ok = np.isfinite(src).all(-1)
    mapped = np.full_like(src, np.nan)
    mapped[ok] = tf(src[ok])
    inl = np.zeros(use.shape, dtype=bool)
    inl[use] = inliers
    res = np.where(inl[..., None], dst - mapped, np.nan)
    counted = inl.sum(axis=1) >= 3
    anchor = hip_s.copy()
    anchor[counted] += np.nanmedian(res[counted], axis=1)
    px = mapped + anchor[:, None, :]
    rms_all, _ = _rms(px, track)
    d = np.linalg.norm(px[inl] - track.keypoints[inl], axis=-1)
    rms, used = float(np.sqrt((d**2).mean())), int(inliers.sum())
    params = {"scale_px_per_m": float(tf.scale), "rotation_deg": math.degrees(tf.rotation),
              "shift_x_px": float(tf.translation[0]), "shift_y_px": float(tf.translation[1]),
              "mirrored": float(mirror < 0), "inlier_share": float(inliers.mean()),
              "time_offset_s": 0.0, "points_used": float(used), "rms_all_px": rms_all}
    log.info("image-plane placement: %.1f px/m, %.2f deg, %.0f%% inliers, rms %.2f px",
             tf.scale, math.degrees(tf.rotation), 100 * inliers.mean(), rms)
    return Placement(None, px, params, rms, False, [UNCALIBRATED_WARNING])
