"""Pool extrinsics: a camera's pose in the pool frame from image points of known landmarks.

A pool file (``sample_configs/pools/*.yaml``) names landmarks (wall corners, lane-line ends,
T-marks, wall targets, lane-rope marks) with pool coordinates (m). A landmarks file gives the
pixel of each landmark seen in one camera's image::

    pool: long_course_50m          # a file of sample_configs/pools/, or a path from this file
    points:
      - landmark: corner_start_right
        pixel: [412.5, 688.0]
      - pool_m: [25.0, -1.25, 0.0]   # or any point by its pool coordinates
        pixel: [1210.0, 540.5]

The pose comes from ``cv2.solvePnPRansac`` on undistorted pixels, refined by Levenberg-Marquardt
(``cv2.solvePnPRefineLM``) on the inliers; for a camera in air whose landmarks include
underwater ones, it is refined again through the refracting projection ``Camera.project``.
The settings are the ``pool:`` section of ``sample_configs/calibration.yaml``: a pose that fits
fewer than ``min_inlier_share`` of the landmarks, or only landmarks nearly on one line, is an
error naming the landmarks that disagree; the RMS error is reported over the landmarks used
and over all of them. The pool's geometry is :mod:`vision.pool`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from difflib import get_close_matches
from pathlib import Path
from typing import Annotated

import cv2
import numpy as np
from pydantic import Field, StrictInt

from common import configio
from common.configio import Invalid, Strict
from common.paths import sample_configs_dir
from vision.camera import N_WATER, Camera
from vision.errors import VisionError
from vision.pool import MIN_LANDMARKS, PoolConfig, load_pool

log = logging.getLogger(__name__)

Positive = Annotated[float, Field(gt=0)]
Share = Annotated[float, Field(gt=0, le=1)]

MIN_POINTS = MIN_LANDMARKS
COLLINEAR_TOLERANCE_M = 0.01  # landmarks within 1 cm (rms) of one line count as collinear
COLLINEAR_TOLERANCE_PX = 1.0  # and pixels within 1 px of one image line
CONFIG_NAME = "calibration.yaml"


class PnPSettings(Strict):
    """The ``pool:`` section of ``sample_configs/calibration.yaml`` (see that file)."""

    ransac_threshold_px: Positive
    ransac_iterations: Annotated[StrictInt, Field(ge=1)]
    ransac_confidence: Annotated[float, Field(gt=0, lt=1)]
    warn_rms_px: Positive
    min_inlier_share: Share
    min_line_spread: Annotated[float, Field(ge=0, lt=1)]


class CalibrationConfig(Strict):
    """``sample_configs/calibration.yaml``."""

    pool: PnPSettings


def default_calibration_config_path() -> Path:
    return sample_configs_dir() / CONFIG_NAME


def load_pnp_settings(path: Path | None = None) -> PnPSettings:
    """The pool PnP settings (default: the ``pool:`` section of the shipped
    ``calibration.yaml``), validated with file:line errors."""
    return configio.load(CalibrationConfig,
                         Path(path) if path else default_calibration_config_path()).pool


class PointConfig(Strict):
    """One image point: a named landmark of the pool, or explicit pool coordinates (m)."""

    landmark: str | None = None
    pool_m: tuple[float, float, float] | None = None
    pixel: tuple[float, float]

    def check_at(self, loc: tuple) -> None:
        """Exactly one of ``landmark`` and ``pool_m``; ``loc`` locates this point in its file."""
        if (self.landmark is None) == (self.pool_m is None):
            raise Invalid(loc, "give either `landmark` (a name from the pool file) or `pool_m` "
                               "([x, y, z] in metres), not both or neither")


class LandmarksConfig(Strict):
    pool: str
    points: list[PointConfig]

    def check(self) -> None:
        for i, p in enumerate(self.points):
            p.check_at(("points", i))


@dataclass(frozen=True)
class Landmarks:
    """Correspondences: ``names [N]``, ``pool_m [N,3]`` (m), ``pixels [N,2]`` (px)."""

    names: list[str]
    pool_m: np.ndarray
    pixels: np.ndarray
    pool: PoolConfig
    source: str


def load_landmarks(path: Path) -> Landmarks:
    """Read a landmarks YAML and resolve landmark names through the pool file it names."""
    path = Path(path)
    data, source = configio.read_yaml(path)
    cfg = configio.validate(LandmarksConfig, data, source)
    pool = load_pool(cfg.pool, relative_to=path)
    names, pts, pixels = [], [], []
    for i, p in enumerate(cfg.points):
        if p.landmark is not None:
            if p.landmark not in pool.landmarks:
                near = get_close_matches(p.landmark, list(pool.landmarks), n=3)
                hint = f"; did you mean {', '.join(near)}?" if near else ""
                raise source.error(("points", i, "landmark"),
                                   f"pool {pool.name!r} has no landmark {p.landmark!r}{hint}")
            if p.landmark in names:
                raise source.error(("points", i, "landmark"),
                                   f"{p.landmark!r} is given twice")
            names.append(p.landmark)
            pts.append(pool.landmarks[p.landmark])
        else:
            names.append(f"point {i + 1} {list(p.pool_m)}")
            pts.append(p.pool_m)
        pixels.append(p.pixel)
    return Landmarks(names, np.array(pts, float).reshape(-1, 3),
                     np.array(pixels, float).reshape(-1, 2), pool, str(path))


def _finite_or_none(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None


@dataclass(frozen=True)
class PoolPoseResult:
    """The posed camera; ``rms_px`` the RMS reprojection error over the landmarks the pose was
    fitted to, ``rms_all_px`` over every given landmark (inf when one projects behind the
    camera); ``errors_px`` every landmark's error (px, by name; inf behind the camera) and
    ``outliers`` the names RANSAC left out."""

    camera: Camera
    rms_px: float
    errors_px: dict[str, float]
    outliers: list[str] = field(default_factory=list)
    refracted: bool = False
    rms_all_px: float = 0.0

    @property
    def landmarks_used(self) -> int:
        return len(self.errors_px) - len(self.outliers)

    def summary(self) -> dict:
        """The CLI's JSON: ``rms_px`` (over the landmarks used), ``rms_all_px`` (over all given;
        null when one lies behind the camera), ``landmarks_used`` (count),
        ``landmarks_left_out`` (names), ``camera_position_m``, ``rvec``, ``tvec``."""
        return {"rms_px": self.rms_px, "rms_all_px": _finite_or_none(self.rms_all_px),
                "landmarks_used": self.landmarks_used,
                "landmarks_left_out": list(self.outliers),
                "camera_position_m": [float(v) for v in self.camera.position_m],
                "rvec": [float(v) for v in self.camera.rvec],
                "tvec": [float(v) for v in self.camera.tvec]}


def _line_spread(points: np.ndarray) -> float:
    """The RMS spread of ``points [N,D]`` across their best-fitting line as a share of their
    spread along it (0: on one line)."""
    s = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
    return float(np.sqrt(np.sum(s[1:] ** 2)) / s[0]) if s[0] > 0 else 0.0


def _off_line_rms(points: np.ndarray) -> float:
    """RMS distance of ``points [N,D]`` from their best-fitting line."""
    centred = points - points.mean(axis=0)
    s = np.linalg.svd(centred, compute_uv=False)
    return float(np.sqrt(np.sum(s[1:] ** 2) / len(points)))


def check_correspondences(camera: Camera, pool_m: np.ndarray, pixels: np.ndarray,
                          names: list[str], where: str) -> None:
    """Clear errors for inputs PnP cannot solve: too few, repeated or collinear points, pixels
    outside the image."""
    n = len(pool_m)
    if n < MIN_POINTS:
        raise VisionError(f"{where}: the camera pose needs at least {MIN_POINTS} landmarks "
                          f"with known pool coordinates, got {n} ({', '.join(names) or 'none'}); "
                          "add more, spread over the image")
    for i in range(n):
        for j in range(i + 1, n):
            if np.linalg.norm(pool_m[i] - pool_m[j]) < 1e-6:
                raise VisionError(f"{where}: {names[i]} and {names[j]} are the same pool point")
            if np.linalg.norm(pixels[i] - pixels[j]) < 0.5:
                raise VisionError(f"{where}: {names[i]} and {names[j]} are at the same pixel")
    off = _off_line_rms(pool_m)
    if off < COLLINEAR_TOLERANCE_M:
        raise VisionError(f"{where}: the {n} landmarks ({', '.join(names)}) lie on one line in "
                          f"the pool (rms {off * 100:.1f} cm off it), so the camera could turn "
                          "about that line; add landmarks off the line (another lane's line "
                          "end, a wall corner)")
    off_px = _off_line_rms(pixels)
    if off_px < COLLINEAR_TOLERANCE_PX:
        raise VisionError(f"{where}: the {n} image points lie on one image line (rms "
                          f"{off_px:.2f} px off it): the camera sees the landmarks edge-on; add "
                          "landmarks off that line")
    w, h = camera.size
    for name, (u, v) in zip(names, pixels, strict=True):
        if not (0 <= u < w and 0 <= v < h):
            raise VisionError(f"{where}: the pixel ({u:g}, {v:g}) of {name} lies outside the "
                              f"{w}x{h} image of camera {camera.name!r}")


def _ideal_pixels(camera: Camera, pixels: np.ndarray) -> np.ndarray:
    """[N,2] pixels with the lens distortion removed (same K)."""
    px = pixels.reshape(-1, 1, 2).astype(np.float64)
    criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-12)
    if camera.fisheye:
        out = cv2.fisheye.undistortPoints(px, camera.K, camera.dist[:4], P=camera.K,
                                          criteria=criteria)
    else:
        out = cv2.undistortPoints(px, camera.K, camera.dist, None, None, camera.K, criteria)
    return out.reshape(-1, 2)


def _refine_refracted(camera: Camera, pool_m: np.ndarray, pixels: np.ndarray) -> Camera:
    """Least-squares refinement of the pose through ``Camera.project`` (refraction at z = 0)."""
    from scipy.optimize import least_squares

    def residual(p: np.ndarray) -> np.ndarray:
        r = (camera.with_pose(p[:3], p[3:]).project(pool_m) - pixels).ravel()
        return np.where(np.isfinite(r), r, 1e4)  # behind the camera: NaN

    fit = least_squares(residual, np.concatenate([camera.rvec, camera.tvec]), method="lm",
                        x_scale="jac")
    return camera.with_pose(fit.x[:3], fit.x[3:])


def _project(camera: Camera, pool_m: np.ndarray, refracted: bool) -> np.ndarray:
    return camera.project(pool_m) if refracted else camera.project_direct(pool_m)


def _check_kept(keep: np.ndarray, names: list[str], pool_m: np.ndarray, pixels: np.ndarray,
                pnp: PnPSettings, where: str) -> None:
    """Errors for a pose fitted to too few of the landmarks, or to a degenerate set of them."""
    n, k = len(names), len(keep)
    kept = set(keep.tolist())
    outliers = [names[i] for i in range(n) if i not in kept]
    if k < pnp.min_inlier_share * n:
        raise VisionError(
            f"{where}: only {k} of the {n} landmarks fit one camera pose within "
            f"{pnp.ransac_threshold_px:g} px, under the {pnp.min_inlier_share:.0%} required "
            f"(pool.min_inlier_share in {CONFIG_NAME}); the {n - k} that disagree: "
            f"{', '.join(outliers)}. Check their names and pixels (two landmarks' pixels "
            "swapped, a mark clicked for another, a landmarks file of another camera) and fix "
            "or remove them: with so many in disagreement, the pose the others fit cannot be "
            "trusted")
    others = (f"; the others disagree with that pose ({', '.join(outliers)}): check them, or "
              if outliers else "; ")
    for points, what, why, hint in (
            (pool_m, "in the pool", "the camera could turn about that line",
             "add landmarks off the line (another lane's line end, a wall corner)"),
            (pixels, "in the image", "the camera sees them nearly edge-on",
             "add landmarks off that image line")):
        spread, alone = _least_spread(points[keep], pnp.min_line_spread)
        if spread >= pnp.min_line_spread:
            continue
        limit = (f"(their spread across it is {spread:.1%} of their spread along it, under "
                 f"pool.min_line_spread = {pnp.min_line_spread:.0%} in {CONFIG_NAME})")
        if alone is None:
            raise VisionError(
                f"{where}: the {k} landmarks that fit one pose "
                f"({', '.join(names[i] for i in keep)}) lie nearly on one line {what} {limit}: "
                f"{why}{others}{hint}")
        lone = names[keep[alone]]
        raise VisionError(
            f"{where}: the pose rests on {lone} alone: the other {k - 1} landmarks it fits lie "
            f"nearly on one line {what} {limit}, so the camera can turn about that line to fit "
            f"any pixel of {lone} and an error in it goes unseen{others}{hint}")


def _least_spread(points: np.ndarray, limit: float) -> tuple[float, int | None]:
    """The :func:`_line_spread` of ``points [N,D]`` with None when it is under ``limit``; else
    the least spread of the sets that leave out one point, and that point's index."""
    spread, alone = _line_spread(points), None
    if spread >= limit and len(points) > 3:
        for i in range(len(points)):
            s = _line_spread(np.delete(points, i, axis=0))
            if s < spread:
                spread, alone = s, i
    return spread, alone


def solve_pool_pose(camera: Camera, pool_m: np.ndarray, pixels: np.ndarray, names: list[str],
                    pnp: PnPSettings | None = None, where: str = "pool calibration"
                    ) -> PoolPoseResult:
    """Pose of ``camera`` (its intrinsics kept) from ``pool_m [N,3]`` (m) seen at
    ``pixels [N,2]`` (px); ``pnp`` defaults to the shipped :func:`load_pnp_settings`.

    Raises :class:`VisionError` when no pose fits 4 landmarks, when the pose RANSAC finds fits
    fewer than ``pnp.min_inlier_share`` of them, or when the ones it fits lie nearly on one
    line (in the pool or in the image); the message names the landmarks that disagree."""
    pnp = pnp if pnp is not None else load_pnp_settings()
    pool_m = np.asarray(pool_m, float).reshape(-1, 3)
    pixels = np.asarray(pixels, float).reshape(-1, 2)
    check_correspondences(camera, pool_m, pixels, names, where)
    ideal = _ideal_pixels(camera, pixels)
    refracted = camera.medium == "air" and bool((pool_m[:, 2] < 0).any())
    straight, subset = pool_m.copy(), np.arange(len(pool_m))
    if refracted:
        surface = np.flatnonzero(pool_m[:, 2] >= 0)
        if (len(surface) >= MIN_POINTS and _off_line_rms(pool_m[surface]) >= COLLINEAR_TOLERANCE_M
                and _off_line_rms(pixels[surface]) >= COLLINEAR_TOLERANCE_PX):
            subset = surface  # straight rays are exact for these: start from them alone
        else:  # an underwater point seen from above appears near its apparent depth z / n
            straight[straight[:, 2] < 0, 2] /= N_WATER  # (exact looking straight down)
    ok, rvec, tvec, inliers = cv2.solvePnPRansac(
        straight[subset], ideal[subset], camera.K, None, iterationsCount=pnp.ransac_iterations,
        reprojectionError=pnp.ransac_threshold_px, confidence=pnp.ransac_confidence)
    if not ok or inliers is None or len(inliers) < MIN_POINTS:
        found = 0 if inliers is None else len(inliers)
        raise VisionError(f"{where}: no camera pose fits {MIN_POINTS} or more of the "
                          f"{len(subset)} landmarks within {pnp.ransac_threshold_px:g} px "
                          f"(best: {found}); check the landmark names against the image and "
                          "the camera's intrinsics")
    keep = np.sort(subset[inliers.ravel()])
    if camera.fisheye:
        rvec, tvec = cv2.solvePnPRefineLM(straight[keep], ideal[keep], camera.K, None, rvec,
                                          tvec)
    else:
        rvec, tvec = cv2.solvePnPRefineLM(straight[keep], pixels[keep], camera.K, camera.dist,
                                          rvec, tvec)
    posed = camera.with_pose(rvec.ravel(), tvec.ravel())
    if refracted:
        try:
            for _ in range(5):  # refit through the surface; admit every point that now fits
                posed = _refine_refracted(posed, pool_m[keep], pixels[keep])
                err = np.linalg.norm(posed.project(pool_m) - pixels, axis=1)
                now = np.flatnonzero(err <= pnp.ransac_threshold_px)
                if len(now) < MIN_POINTS or np.array_equal(now, keep):
                    break
                keep = now
        except VisionError as e:
            raise VisionError(f"{where}: the fit through the water surface failed ({e}); give "
                              f"at least {MIN_POINTS} landmarks at the surface (lane-rope "
                              "ends, wall corners), spread over the image") from None
    _check_kept(keep, names, pool_m, pixels, pnp, where)
    kept = set(keep.tolist())
    outliers = [names[i] for i in range(len(names)) if i not in kept]
    err = np.linalg.norm(_project(posed, pool_m, refracted) - pixels, axis=1)
    err = np.where(np.isfinite(err), err, np.inf)  # behind the camera
    rms = float(np.sqrt(np.mean(err[keep] ** 2)))
    rms_all = float(np.sqrt(np.mean(err ** 2)))
    depth = (pool_m[keep] @ posed.R.T + posed.tvec)[:, 2]
    if (depth <= 0).any() or not np.isfinite(rms):
        raise VisionError(f"{where}: the best pose puts landmarks behind the camera; check the "
                          "landmark names and pixels")
    if outliers:
        log.warning("%s: left out %d of %d landmarks that do not fit (> %.1f px): %s; RMS "
                    "%.2f px over the %d used, %.2f px over all", where, len(outliers),
                    len(names), pnp.ransac_threshold_px, ", ".join(outliers), rms,
                    len(keep), rms_all)
    if rms > pnp.warn_rms_px:
        log.warning("%s: reprojection RMS %.2f px exceeds %.1f px; check the landmarks and the "
                    "intrinsics", where, rms, pnp.warn_rms_px)
    return PoolPoseResult(camera=posed, rms_px=rms,
                          errors_px={n: float(e) for n, e in zip(names, err, strict=True)},
                          outliers=outliers, refracted=refracted, rms_all_px=rms_all)


def calibrate_pool(camera: Camera, landmarks: Landmarks, pnp: PnPSettings | None = None
                   ) -> PoolPoseResult:
    """:func:`solve_pool_pose` for a loaded landmarks file; ``pnp`` defaults to the shipped
    settings (``calibration.yaml``)."""
    return solve_pool_pose(camera, landmarks.pool_m, landmarks.pixels, landmarks.names,
                           pnp, where=landmarks.source)
