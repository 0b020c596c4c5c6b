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

log = logging.getLogger(__name__)

Positive = Annotated[float, Field(gt=0)]
Vec3 = tuple[float, float, float]

MIN_POINTS = 4
COLLINEAR_TOLERANCE_M = 0.01  # landmarks within 1 cm (rms) of one line count as collinear
COLLINEAR_TOLERANCE_PX = 1.0  # and pixels within 1 px of one image line




class PnPSettings(Strict):
    ransac_threshold_px: Positive
    ransac_iterations: Annotated[StrictInt, Field(ge=1)]
    ransac_confidence: Annotated[float, Field(gt=0, lt=1)]
    warn_rms_px: Positive


class PoolConfig(Strict):
    """A pool file: its size (m), lanes, PnP settings and named landmarks (pool frame, m)."""

    name: str
    length_m: Positive
    width_m: Positive
    depth_m: Positive
    lanes: Annotated[StrictInt, Field(ge=1)]
    lane_width_m: Positive
    pnp: PnPSettings
    landmarks: dict[str, Vec3] = Field(min_length=MIN_POINTS)

    def check(self) -> None:
        if self.lanes * self.lane_width_m > self.width_m + 1e-9:
            raise Invalid(("lanes",), f"{self.lanes} lanes of {self.lane_width_m} m do not fit "
                                      f"in a pool {self.width_m} m wide")
        tol = 1e-6
        for name, (x, y, z) in self.landmarks.items():
            if not (-tol <= x <= self.length_m + tol and abs(y) <= self.width_m / 2 + tol
                    and z >= -self.depth_m - tol):
                raise Invalid(("landmarks", name),
                              f"({x}, {y}, {z}) lies outside the pool (x 0..{self.length_m}, "
                              f"y within +-{self.width_m / 2}, z above -{self.depth_m})")


class PointConfig(Strict):
    """One image point: a named landmark of the pool, or explicit pool coordinates (m)."""

    landmark: str | None = None
    pool_m: Vec3 | None = None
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


def pools_dir() -> Path:
    """``$STROKELAB_CONFIGS/pools`` or the repository's ``sample_configs/pools``."""
    return sample_configs_dir() / "pools"


def load_pool(ref: str | Path, relative_to: Path | None = None) -> PoolConfig:
    """A pool file by name (``long_course_50m``, from :func:`pools_dir`) or by path (relative to
    ``relative_to``'s folder when given)."""
    ref = str(ref)
    candidates = []
    if relative_to is not None:
        candidates.append(Path(relative_to).parent / ref)
    candidates += [Path(ref), pools_dir() / ref, pools_dir() / f"{ref}.yaml"]
    for path in candidates:
        if path.is_file():
            return configio.load(PoolConfig, path)
    known = sorted(p.stem for p in pools_dir().glob("*.yaml"))
    raise VisionError(f"no pool file {ref!r} (looked beside the landmarks file and in "
                      f"{pools_dir()}, which has {', '.join(known) or 'none'})")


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


@dataclass(frozen=True)
class PoolPoseResult:
    """The posed camera, RMS reprojection error over the inliers (px), the error of every
    landmark (px, by name) and the names RANSAC rejected."""

    camera: Camera
    rms_px: float
    errors_px: dict[str, float]
    outliers: list[str] = field(default_factory=list)
    refracted: bool = False

    def summary(self) -> dict:
        """The CLI's JSON: rms_px, camera_position_m, rvec, tvec."""
        return {"rms_px": self.rms_px,
                "camera_position_m": [float(v) for v in self.camera.position_m],
                "rvec": [float(v) for v in self.camera.rvec],
                "tvec": [float(v) for v in self.camera.tvec]}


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


def solve_pool_pose(camera: Camera, pool_m: np.ndarray, pixels: np.ndarray, names: list[str],
                    pnp: PnPSettings, where: str = "pool calibration") -> PoolPoseResult:
    """Pose of ``camera`` (its intrinsics kept) from ``pool_m [N,3]`` (m) seen at
    ``pixels [N,2]`` (px)."""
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
                          f"{len(subset)} landmarks within {pnp.ransac_threshold_px} px (best: "
                          f"{found}); check the landmark names against the image and the "
                          "camera's intrinsics")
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
    outliers = [names[i] for i in range(len(names)) if i not in set(keep.tolist())]
    err = np.linalg.norm(_project(posed, pool_m, refracted) - pixels, axis=1)
    rms = float(np.sqrt(np.mean(err[keep] ** 2)))
    depth = (pool_m[keep] @ posed.R.T + posed.tvec)[:, 2]
    if (depth <= 0).any():
        raise VisionError(f"{where}: the best pose puts landmarks behind the camera; check the "
                          "landmark names and pixels")
    if outliers:
        log.warning("%s: left out %d landmarks that do not fit (> %.1f px): %s", where,
                    len(outliers), pnp.ransac_threshold_px, ", ".join(outliers))
    if rms > pnp.warn_rms_px:
        log.warning("%s: reprojection RMS %.2f px exceeds %.1f px; check the landmarks and the "
                    "intrinsics", where, rms, pnp.warn_rms_px)
    return PoolPoseResult(camera=posed, rms_px=rms,
                          errors_px={n: float(e) for n, e in zip(names, err, strict=True)},
                          outliers=outliers, refracted=refracted)


def calibrate_pool(camera: Camera, landmarks: Landmarks) -> PoolPoseResult:
    """:func:`solve_pool_pose` for a loaded landmarks file."""
    return solve_pool_pose(camera, landmarks.pool_m, landmarks.pixels, landmarks.names,
                           landmarks.pool.pnp, where=landmarks.source)
