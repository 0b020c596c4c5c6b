"""Where the water line is in a calibrated camera's image, and how high keypoints are above it:
the signal of hand entry and exit for the event detector (:mod:`app.analysis.events`)."""

from __future__ import annotations

import numpy as np

from common.errors import StrokelabError


def water_line_px(camera, plane_y_m: float, x_range_m: tuple[float, float],
                  step_m: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """The water line of the vertical plane ``y = plane_y_m`` (the swimmer's lane) as the
    camera sees it: pixel (x [N], y [N]) of the surface points (x, plane_y_m, 0) for x in
    ``x_range_m``, sorted by pixel x, only those in front of the camera and in its image
    (lens distortion included: the line may curve)."""
    xs = np.arange(x_range_m[0], x_range_m[1] + step_m / 2, step_m)
    pts = np.stack([xs, np.full_like(xs, plane_y_m), np.zeros_like(xs)], -1)
    px = camera.project(pts)
    ok = np.isfinite(px).all(axis=1) & camera.in_frame(px)
    if ok.sum() < 2:
        raise StrokelabError(f"camera {camera.name!r} does not see the water line of the lane at "
                             f"y = {plane_y_m:g} m; check its pool calibration")
    px = px[ok]
    order = np.argsort(px[:, 0])
    return px[order, 0], px[order, 1]


def height_above_water_px(pixels: np.ndarray, camera, plane_y_m: float,
                          x_range_m: tuple[float, float]) -> np.ndarray:
    """[T,K] how far each keypoint pixel [T,K,2] lies above the water line in the image (px,
    positive above; y runs down): the line's y at the keypoint's x minus its y. NaN where the
    keypoint is unknown or beyond the line's ends."""
    lx, ly = water_line_px(camera, plane_y_m, x_range_m)
    p = np.asarray(pixels, dtype=float)
    line = np.interp(p[..., 0], lx, ly, left=np.nan, right=np.nan)
    return line - p[..., 1]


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
