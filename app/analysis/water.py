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


def on_planes_m(pixels: np.ndarray, camera, planes_y_m: np.ndarray) -> np.ndarray:
    """[T,K,3] each keypoint in the pool (m): where its pixel's ray (refracted at the surface
    for an air camera) meets the vertical plane it moves in, y = ``planes_y_m``: [K] one per
    keypoint (:func:`side_planes_y_m`), or [T,K] one per frame and keypoint (the placed
    reference's own keypoints', :func:`reference_planes_y_m`). A hand off the lane's centre
    line has its own plane, so a camera above the water does not see it sink or rise with its
    distance from that line, nor move along the lane with it (perspective). NaN where
    unknown."""
    p = np.asarray(pixels, dtype=float)
    T, K = p.shape[:2]
    planes = np.asarray(planes_y_m, dtype=float)
    planes = np.broadcast_to(planes, (T, K)) if planes.ndim == 1 else planes
    out = np.full((T, K, 3), np.nan)
    for k in range(K):
        ok = np.isfinite(p[:, k]).all(axis=1) & np.isfinite(planes[:, k])
        if ok.any():
            out[ok, k] = camera.backproject_to_y(p[ok, k], planes[ok, k])
    return out


def height_m(pixels: np.ndarray, camera, planes_y_m: np.ndarray) -> np.ndarray:
    """[T,K] each keypoint's height above the water (m), on the planes of
    :func:`on_planes_m`."""
    return on_planes_m(pixels, camera, planes_y_m)[..., 2]


def reference_planes_y_m(placed_keypoints_m: np.ndarray, fallback_y_m: np.ndarray
                         ) -> np.ndarray:
    """[T,K] the plane each observed keypoint moves in, frame by frame: the pool y of the
    placed reference's same keypoint ``placed_keypoints_m [T,K,3]`` (in the track's keypoint
    order), ``fallback_y_m [K]`` where the reference is not placed. Through a camera high
    above the water, a hand 0.4 m off its side plane reads 0.2 m too high or too low: enough
    to miss every hand exit of the crawl through the deck camera."""
    y = np.asarray(placed_keypoints_m, dtype=float)[..., 1]
    return np.where(np.isfinite(y), y, np.asarray(fallback_y_m, dtype=float)[None, :])
