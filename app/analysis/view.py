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
