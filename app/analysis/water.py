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
