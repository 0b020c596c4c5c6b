"""What a camera can measure: how far each angle's plane turns away from the image plane.

An angle between two directions lies in the plane they span. Seen face on (the plane square to
the line of sight) the image shows it as it is; turned edge on it collapses (a frontal camera
cannot see an elbow bend in the sagittal plane). From the placed reference in 3D, for every
frame: the plane's normal n = u x v, the line of sight d from the camera to the angle's vertex,
and the tilt arccos|n . d| (0 face on, 90 edge on); an angle whose median tilt exceeds
``fault.max_plane_tilt_deg`` is marked unmeasurable, not judged.
"""

from __future__ import annotations

import numpy as np

from app.analysis.config import AnalysisConfig, AngleDef
from app.analysis.signals import point


def _direction3(points: np.ndarray, names: tuple[str, ...], d, heading: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """[T,3] a direction and [T,3] the point it starts at (its vertex)."""
    if d == "water":
        return heading, None
    tail, head = point(points, names, d[0]), point(points, names, d[1])
    return head - tail, tail


def plane_tilt_deg(keypoints_m: np.ndarray, names: tuple[str, ...] | list[str], a: AngleDef,
                   camera_position_m: np.ndarray) -> np.ndarray:
    """[T] the tilt (degrees) of angle ``a``'s plane against the image plane, from 3D pool
    points [T,K,3] seen from ``camera_position_m`` [3]; NaN where the two directions are
    (nearly) parallel and span no plane."""
    names = tuple(names)
    p = np.asarray(keypoints_m, dtype=float)
    hips = point(p, names, ["l_hip", "r_hip"])
    fwd = point(p, names, ["l_shoulder", "r_shoulder"]) - hips
    heading = fwd * np.array([1.0, 1.0, 0.0])
    u, tail_u = _direction3(p, names, a.from_, heading)
    v, tail_v = _direction3(p, names, a.to, heading)
    vertex = tail_v if tail_v is not None else tail_u
    n = np.cross(u, v)
    nn = np.linalg.norm(n, axis=1)
    su = np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1)
    sight = vertex - np.asarray(camera_position_m, dtype=float)
    sight /= np.linalg.norm(sight, axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.abs(np.einsum("ij,ij->i", n, sight)) / nn
        tilt = np.degrees(np.arccos(np.clip(c, 0.0, 1.0)))
    tilt[~(nn > 0.05 * su)] = np.nan  # within ~3 degrees of straight: no plane to speak of
    return tilt


def measurability(keypoints_m: np.ndarray, names, config: AnalysisConfig,
                  camera_position_m: np.ndarray) -> dict[str, tuple[bool, float | None]]:
    """Per angle: (measurable, median tilt in degrees or None)."""
    out = {}
    for name, a in config.angles.items():
        tilt = plane_tilt_deg(keypoints_m, names, a, camera_position_m)
        ok = np.isfinite(tilt)
        med = float(np.median(tilt[ok])) if ok.any() else None
        out[name] = (med is None or med <= config.fault.max_plane_tilt_deg, med)
    return out


def hidden_keypoints(traj, camera, margin_m: float = 0.01) -> np.ndarray:
    """[T,K] True where a keypoint of the placed reference ``traj`` (a Trajectory in the pool
    frame) is hidden from ``camera`` behind one of its own boxes: the line of sight (from
    where the ray leaves the water, for an air camera and an underwater point) passes through
    a box other than the two nearest the keypoint, shrunk by ``margin_m``. The observed
    swimmer, placed the same way, hides the same points: a pose model's answer there is a
    guess, so angles are not measured from them."""
    import mujoco

    kp = np.asarray(traj.keypoints, dtype=float)
    T, K, _ = kp.shape
    half = np.asarray(traj.box_half_size, dtype=float) - margin_m  # [B,3]
    hidden = np.zeros((T, K), dtype=bool)
    R = np.empty(9)
    eye = camera.position_m
    for i in range(T):
        if not np.isfinite(kp[i]).all():
            continue
        start = camera.refraction_points(kp[i])  # [K,3] where each sight line leaves water
        start = np.where((kp[i][:, 2:] < 0) & (camera.medium == "air"), start, eye)
        centres = traj.box_pos[i]
        d_own = np.linalg.norm(kp[i][:, None, :] - centres[None], axis=2)  # [K,B]
        own = np.argsort(d_own, axis=1)[:, :2]  # the segment a keypoint sits on, and its neighbour
        for b in range(len(centres)):
            mujoco.mju_quat2Mat(R, traj.box_quat[i, b])
            Rb = R.reshape(3, 3)
            o = (start - centres[b]) @ Rb  # [K,3] in the box frame
            d = (kp[i] - centres[b]) @ Rb - o
            with np.errstate(divide="ignore", invalid="ignore"):
                t1 = (-half[b] - o) / d
                t2 = (half[b] - o) / d
            lo = np.nanmax(np.minimum(t1, t2), axis=1)
            hi = np.nanmin(np.maximum(t1, t2), axis=1)
            through = (lo < hi) & (hi > 0) & (lo < 1)
            through &= ~(own == b).any(axis=1)
            hidden[i] |= through
    return hidden


def seen_share(hidden: np.ndarray, names: tuple[str, ...] | list[str], a: AngleDef,
               frames: np.ndarray) -> float:
    """The share of ``frames`` [T] (bool) in which angle ``a``'s points are seen: every point
    it names that is one keypoint, and at least one of those it averages (a hip centre is seen
    when one hip is). ``hidden`` [T,K] from :func:`hidden_keypoints`."""
    names = tuple(names)
    ok = np.ones(len(hidden), dtype=bool)
    dirs = [a.to] if a.from_ == "water" else [a.from_, a.to]
    for d in dirs:
        for p in d:
            if isinstance(p, str):
                ok &= ~hidden[:, names.index(p)]
            else:
                ok &= (~hidden[:, [names.index(n) for n in p]]).any(axis=1)
    return float(ok[frames].mean()) if frames.any() else 0.0
