"""How high keypoints are above the water, seen through a calibrated camera: the signal of hand
entry and exit for the event detector (:mod:`app.analysis.events`)."""

from __future__ import annotations

import numpy as np


def side_planes_y_m(names: tuple[str, ...] | list[str], lane_y_m: float, heading_x: float,
                    half_width_m: float = 0.2) -> np.ndarray:
    """[K] the lateral plane (pool y, m) each keypoint moves in: the lane's centre line for
    the head and neck, ``half_width_m`` to the swimmer's left for ``l_`` keypoints and to the
    right for ``r_`` ones (the swimmer heading +x when ``heading_x`` > 0: its left is +y)."""
    left = half_width_m * (1.0 if heading_x > 0 else -1.0)
    return np.array([lane_y_m + (left if n.startswith("l_") else -left if n.startswith("r_")
                                 else 0.0) for n in names])


def height_m(pixels: np.ndarray, camera, planes_y_m: np.ndarray) -> np.ndarray:
    """[T,K] each keypoint's height above the water (m): where its pixel's ray (refracted at
    the surface for an air camera) meets the vertical plane y = ``planes_y_m[k]`` [K] it moves
    in. A hand off the lane's centre line has its own plane, so a camera above the water does
    not see it sink or rise with its distance from that line. NaN where unknown."""
    from vision.camera import Plane

    p = np.asarray(pixels, dtype=float)
    out = np.full(p.shape[:2], np.nan)
    for k, y in enumerate(planes_y_m):
        ok = np.isfinite(p[:, k]).all(axis=1)
        if ok.any():
            out[ok, k] = camera.backproject(p[ok, k], Plane.lane_plane(float(y)))[:, 2]
    return out
