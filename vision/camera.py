"""The Camera (DESIGN.md data contract): a pinhole with OpenCV distortion, posed in the pool frame.

Pool frame: x along the lane, y across, z up, water surface z = 0 (metres). A camera maps a pool
point X to camera coordinates ``R @ X + t`` (``rvec`` is R as a Rodrigues vector), then to pixels
with ``K`` and the distortion ``dist`` = (k1, k2, p1, p2, k3) (or fisheye k1..k4). ``medium`` is
where the lens sits: ``air`` or ``water``.

Files: the Pose2Sim/Anipose ``calibration.toml`` layout, one table per camera::

    [cam_1]
    name = "side_window"
    size = [1920.0, 1080.0]
    matrix = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]
    distortions = [k1, k2, p1, p2]     # Pose2Sim writes four; a fifth (k3) is kept if present
    rotation = [rx, ry, rz]
    translation = [tx, ty, tz]
    fisheye = false
    medium = "water"                   # strokelab's addition; other tools ignore it

Refraction: a camera in ``air`` sees underwater points (z < 0) along a ray that bends at the
flat water surface z = 0 (Snell, ``N_WATER`` = 1.333, ``N_AIR`` = 1.0). ``project`` finds the
surface point where the ray bends (Fermat's principle in the vertical plane through camera and
point, a monotone Newton solve vectorised over N points) and projects that point. A camera in
``water`` (behind a flat wall window) is calibrated in water, so it projects straight.
``backproject`` inverts this onto a ``Plane`` (the water surface, a lane's vertical plane).
"""

from __future__ import annotations

import logging
import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import cv2
import numpy as np
import tomli_w

from common.files import atomic_path
from vision.errors import VisionError

Medium = Literal["air", "water"]

log = logging.getLogger(__name__)

N_AIR = 1.0
N_WATER = 1.333
_UNDISTORT_ITERS = 8  # Newton refinements after OpenCV's undistortion (each: 3 projections)


@dataclass(frozen=True)
class Camera:
    """Intrinsics ``K [3,3]`` (px), distortion ``dist [5]`` (or [4] fisheye), pose ``rvec [3]``,
    ``tvec [3]`` (m) from the pool frame, image ``size`` (width, height) px."""

    name: str
    size: tuple[int, int]
    K: np.ndarray
    dist: np.ndarray = field(default_factory=lambda: np.zeros(5))
    rvec: np.ndarray = field(default_factory=lambda: np.zeros(3))
    tvec: np.ndarray = field(default_factory=lambda: np.zeros(3))
    medium: Medium = "water"
    fisheye: bool = False

    def __post_init__(self) -> None:
        size = tuple(self.size)
        if len(size) != 2:
            raise VisionError(f"camera {self.name!r}: size must be [width, height] in pixels, "
                              f"got {list(size)}")
        w, h = size
        if not (w > 0 and h > 0):
            raise VisionError(f"camera {self.name!r}: image size must be positive, got {w}x{h}")
        object.__setattr__(self, "size", (int(w), int(h)))
        K = np.asarray(self.K, dtype=float)
        if K.shape != (3, 3) or not np.isfinite(K).all() or K[0, 0] <= 0 or K[1, 1] <= 0:
            raise VisionError(f"camera {self.name!r}: intrinsics must be a 3x3 matrix with "
                              f"positive focal lengths, got {K.tolist()}")
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "dist", self._checked_dist())
        for attr in ("rvec", "tvec"):
            v = np.asarray(getattr(self, attr), dtype=float).ravel()
            if v.shape != (3,) or not np.isfinite(v).all():
                raise VisionError(f"camera {self.name!r}: {attr} must be 3 finite numbers, "
                                  f"got {v.tolist()}")
            object.__setattr__(self, attr, v)
        if self.medium not in ("air", "water"):
            raise VisionError(f"camera {self.name!r}: medium must be 'air' or 'water', "
                              f"got {self.medium!r}")

    def _checked_dist(self) -> np.ndarray:
        """[5] k1 k2 p1 p2 k3 (four given: k3 = 0), or [4] k1..k4 for a fisheye."""
        d = np.asarray(self.dist, dtype=float).ravel()
        if not np.isfinite(d).all():
            raise VisionError(f"camera {self.name!r}: distortions must be finite, "
                              f"got {d.tolist()}")
        if self.fisheye:
            if d.size == 5 and d[4] == 0.0:
                d = d[:4]
            if d.size != 4:
                raise VisionError(f"camera {self.name!r}: a fisheye camera takes 4 "
                                  f"distortions (k1..k4), got {d.size}")
            return d
        if d.size == 4:
            d = np.append(d, 0.0)
        if d.size != 5:
            raise VisionError(f"camera {self.name!r}: distortions must be k1 k2 p1 p2 [k3] "
                              f"(4 or 5 numbers), got {d.size}")
        return d

    @property
    def R(self) -> np.ndarray:
        """[3,3] rotation, pool frame -> camera frame."""
        return cv2.Rodrigues(self.rvec)[0]

    @property
    def position_m(self) -> np.ndarray:
        """[3] the optical centre in the pool frame."""
        return -self.R.T @ self.tvec

    def with_pose(self, rvec: np.ndarray, tvec: np.ndarray) -> Camera:
        return replace(self, rvec=np.asarray(rvec, float), tvec=np.asarray(tvec, float))

    def to_camera(self, points_m: np.ndarray) -> np.ndarray:
        """[N,3] pool points (m) -> [N,3] camera coordinates (m; z along the optical axis)."""
        return _as_points(points_m) @ self.R.T + self.tvec

    def project_direct(self, points_m: np.ndarray) -> np.ndarray:
        """[N,3] pool points -> [N,2] pixels, straight rays (no refraction), with distortion."""
        pts = np.asarray(points_m, dtype=float).reshape(-1, 1, 3)
        if pts.shape[0] == 0:
            return np.zeros((0, 2))
        if self.fisheye:
            px, _ = cv2.fisheye.projectPoints(pts, self.rvec, self.tvec, self.K, self.dist[:4])
        else:
            px, _ = cv2.projectPoints(pts, self.rvec, self.tvec, self.K, self.dist)
        return px.reshape(-1, 2)

    def refraction_points(self, points_m: np.ndarray, n_water: float = N_WATER) -> np.ndarray:
        """[N,3] pool points -> [N,3] where each one's ray to the lens leaves the water: on
        z = 0 for underwater points (z < 0) seen by an ``air`` camera, the point itself
        otherwise (points above water, and every point for a ``water`` camera)."""
        pts = _as_points(points_m)
        out = pts.copy()
        if self.medium == "air":
            under = pts[:, 2] < 0
            if under.any():
                out[under] = surface_crossing(self._eye_above_water(), pts[under],
                                              N_AIR, n_water)
        return out

    def project(self, points_m: np.ndarray, n_water: float = N_WATER) -> np.ndarray:
        """[N,3] pool points (m) -> [N,2] pixels with distortion; an ``air`` camera sees
        underwater points refracted at z = 0 (Snell, ``n_water``). Points behind the camera
        get NaN."""
        target = self.refraction_points(points_m, n_water)
        px = self.project_direct(target)
        px[self.to_camera(target)[:, 2] <= 0] = np.nan
        return px

    def in_frame(self, pixels: np.ndarray) -> np.ndarray:
        """[N,2] pixels -> [N] bool: inside the image (NaN is outside)."""
        px = _as_pixels(pixels)
        w, h = self.size
        with np.errstate(invalid="ignore"):
            return ((px[:, 0] >= 0) & (px[:, 0] <= w) & (px[:, 1] >= 0) & (px[:, 1] <= h))

    def _distort_normalized(self, xy: np.ndarray) -> np.ndarray:
        """[N,2] ideal normalised coordinates (x/z, y/z) -> [N,2] distorted pixels: exactly the
        model ``project_direct`` uses (OpenCV's), so the two invert each other."""
        pts = np.concatenate([xy, np.ones((len(xy), 1))], axis=1).reshape(-1, 1, 3)
        zero = np.zeros(3)
        if self.fisheye:
            px, _ = cv2.fisheye.projectPoints(pts, zero, zero, self.K, self.dist[:4])
        else:
            px, _ = cv2.projectPoints(pts, zero, zero, self.K, self.dist)
        return px.reshape(-1, 2)

    def undistort_pixels(self, pixels: np.ndarray, normalized: bool = False) -> np.ndarray:
        """[N,2] distorted pixels -> [N,2] ideal pixels (distortion removed, same ``K``), or
        with ``normalized`` the normalised coordinates (x/z, y/z) of the ray in the camera
        frame. OpenCV's ``undistortPoints`` (``cv2.fisheye`` for a fisheye) starts it; Newton
        steps on the forward model polish it to well under 1e-6 px."""
        px = _as_pixels(pixels)
        if len(px) == 0:
            return np.zeros((0, 2))
        crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-14)
        src = px.reshape(-1, 1, 2)
        if self.fisheye:
            xy = cv2.fisheye.undistortPoints(src, self.K, self.dist[:4], criteria=crit)
        else:
            xy = cv2.undistortPoints(src, self.K, self.dist, criteria=crit)
        xy = xy.reshape(-1, 2).astype(float)
        step = 1e-7
        for _ in range(_UNDISTORT_ITERS):
            f0 = self._distort_normalized(xy)
            res = f0 - px
            if not (np.abs(res) > 1e-10).any():
                break
            jx = (self._distort_normalized(xy + np.array([step, 0.0])) - f0) / step
            jy = (self._distort_normalized(xy + np.array([0.0, step])) - f0) / step
            det = jx[:, 0] * jy[:, 1] - jy[:, 0] * jx[:, 1]
            with np.errstate(divide="ignore", invalid="ignore"):
                dx = (jy[:, 1] * res[:, 0] - jy[:, 0] * res[:, 1]) / det
                dy = (jx[:, 0] * res[:, 1] - jx[:, 1] * res[:, 0]) / det
            xy = xy - np.stack([dx, dy], axis=1)
        if normalized:
            return xy
        return xy @ self.K[:2, :2].T + self.K[:2, 2]

    def rays(self, pixels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """[N,2] pixels -> (origin [3] m, directions [N,3] unit) of the viewing rays in the pool
        frame, straight from the lens (before any refraction)."""
        xy = self.undistort_pixels(pixels, normalized=True)
        d = np.concatenate([xy, np.ones((len(xy), 1))], axis=1) @ self.R
        return self.position_m, d / np.linalg.norm(d, axis=1, keepdims=True)

    def backproject(self, pixels: np.ndarray, plane: Plane,
                    n_water: float = N_WATER) -> np.ndarray:
        """[N,2] pixels -> [N,3] pool points (m) where each pixel's ray meets ``plane``. For an
        ``air`` camera a ray that reaches the water before the plane refracts at z = 0 and
        goes on under water. NaN where the ray never meets the plane (parallel, behind)."""
        return self._backproject(pixels, lambda o, d, rows: _ray_plane(o, d, plane), n_water)

    def backproject_to_y(self, pixels: np.ndarray, y_m: np.ndarray,
                         n_water: float = N_WATER) -> np.ndarray:
        """[N,2] pixels -> [N,3] pool points (m) where each pixel's ray meets its own vertical
        plane y = ``y_m[i]`` [N] (refracted at the surface as in :meth:`backproject`): points
        each known to move in a plane of their own, such as a swimmer's hands."""
        y = np.asarray(y_m, dtype=float).reshape(-1)

        def t_of(o, d, rows):
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (y[rows] - o[:, 1]) / d[:, 1]
            return np.where((np.abs(d[:, 1]) > 1e-12) & (t > 0), t, np.nan)

        return self._backproject(pixels, t_of, n_water)

    def _backproject(self, pixels: np.ndarray, t_of, n_water: float) -> np.ndarray:
        """The rays of ``pixels`` to where ``t_of(origins [M,3], directions [M,3], rows [M])``
        says (ray parameters [M], NaN for none), the part under water refracted at z = 0."""
        origin, d = self.rays(pixels)
        o = np.broadcast_to(origin, d.shape)
        rows = np.arange(len(d))
        if self.medium == "water":
            return o + t_of(o, d, rows)[:, None] * d
        self._eye_above_water()
        t_plane = t_of(o, d, rows)
        with np.errstate(divide="ignore", invalid="ignore"):
            t_surf = np.where(d[:, 2] < 0, -origin[2] / d[:, 2], np.inf)
        in_air = np.isfinite(t_plane) & (t_plane <= t_surf * (1 + 1e-12))
        out = np.where(in_air[:, None], o + t_plane[:, None] * d, np.nan)
        down = ~in_air & (d[:, 2] < 0)
        if down.any():
            s = o[down] + t_surf[down, None] * d[down]
            s[:, 2] = 0.0
            d2 = refract(d[down], N_AIR, n_water)
            out[down] = s + t_of(s, d2, rows[down])[:, None] * d2
        return out

    def _eye_above_water(self) -> np.ndarray:
        pos = self.position_m
        if pos[2] <= 0:
            raise VisionError(f"camera {self.name!r} is in air but its centre is at "
                              f"z = {pos[2]:.3f} m, at or below the water surface: set "
                              "medium = \"water\" or fix its pose")
        return pos


@dataclass(frozen=True)
class Plane:
    """A plane in the pool frame through ``point [3]`` (m) with unit ``normal [3]``."""

    point: np.ndarray
    normal: np.ndarray

    def __post_init__(self) -> None:
        p = np.asarray(self.point, dtype=float).ravel()
        n = np.asarray(self.normal, dtype=float).ravel()
        if p.shape != (3,) or n.shape != (3,) or not (np.isfinite(p).all()
                                                     and np.isfinite(n).all()):
            raise VisionError(f"plane: point and normal must be 3 finite numbers each, got "
                              f"{p.tolist()} and {n.tolist()}")
        norm = np.linalg.norm(n)
        if norm < 1e-12:
            raise VisionError("plane: the normal must not be zero")
        object.__setattr__(self, "point", p)
        object.__setattr__(self, "normal", n / norm)

    @classmethod
    def water_surface(cls) -> Plane:
        """The water surface z = 0."""
        return cls(np.zeros(3), np.array([0.0, 0.0, 1.0]))

    @classmethod
    def lane_plane(cls, y_m: float = 0.0) -> Plane:
        """The vertical plane y = ``y_m`` (m) along a lane (0: the filmed lane's centre)."""
        return cls(np.array([0.0, float(y_m), 0.0]), np.array([0.0, 1.0, 0.0]))

    def signed_distance(self, points_m: np.ndarray) -> np.ndarray:
        """[N,3] points -> [N] distance (m) along the normal."""
        return (_as_points(points_m) - self.point) @ self.normal


def water_surface() -> Plane:
    """The water surface z = 0."""
    return Plane.water_surface()


def lane_plane(y_m: float = 0.0) -> Plane:
    """The vertical plane y = ``y_m`` (m)."""
    return Plane.lane_plane(y_m)


def _as_points(points_m) -> np.ndarray:
    pts = np.asarray(points_m, dtype=float)
    if pts.ndim == 1 and pts.size == 3:
        pts = pts[None]
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise VisionError(f"expected points as an [N,3] array (m), got shape {pts.shape}")
    return pts


def _as_pixels(pixels) -> np.ndarray:
    px = np.asarray(pixels, dtype=float)
    if px.ndim == 1 and px.size == 2:
        px = px[None]
    if px.ndim == 3 and px.shape[1] == 1:
        px = px[:, 0]
    if px.ndim != 2 or px.shape[1] != 2:
        raise VisionError(f"expected pixels as an [N,2] array, got shape {px.shape}")
    return px


def _ray_plane(o: np.ndarray, d: np.ndarray, plane: Plane) -> np.ndarray:
    """Ray parameters [N] where rays ``o + t d`` ([N,3] each) meet ``plane``; NaN when parallel
    or behind (t <= 0)."""
    denom = d @ plane.normal
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((plane.point - o) @ plane.normal) / denom
    return np.where((np.abs(denom) > 1e-12) & (t > 0), t, np.nan)


def refract(d: np.ndarray, n1: float, n2: float) -> np.ndarray:
    """[N,3] unit directions crossing the horizontal surface z = 0 from index ``n1`` into
    ``n2`` -> [N,3] unit refracted directions (vector Snell's law); NaN on total internal
    reflection."""
    d = np.asarray(d, dtype=float).reshape(-1, 3)
    n = np.zeros_like(d)
    n[:, 2] = np.where(d[:, 2] < 0, 1.0, -1.0)  # the normal on the incoming side
    eta = n1 / n2
    cos_i = -np.sum(d * n, axis=1)
    k = 1.0 - eta**2 * (1.0 - cos_i**2)
    with np.errstate(invalid="ignore"):
        t = eta * d + (eta * cos_i - np.sqrt(k))[:, None] * n
    t[k < 0] = np.nan
    return t


def surface_crossing(eye_m: np.ndarray, points_m: np.ndarray, n_eye: float = N_AIR,
                     n_point: float = N_WATER, tol: float = 1e-12,
                     max_iter: int = 100) -> np.ndarray:
    """Where light from each of ``points_m`` [N,3] (m, on one side of z = 0, index ``n_point``)
    crosses the surface z = 0 on its way to ``eye_m`` [3] (the other side, index ``n_eye``):
    [N,3] points with z = 0.

    Fermat: the crossing lies in the vertical plane through eye and point; with h_a, h_b the
    heights off the surface on the side of lower index n_a and of higher index n_b, and D the
    horizontal distance, the unknown t = tan(angle on the n_a side) solves

        F(t) = h_a t + h_b k t / sqrt(1 + (1 - k²) t²) - D = 0,   k = n_a / n_b <= 1

    (Snell's law: the second term is h_b tan(angle on the n_b side)). F is increasing and
    concave for t >= 0, so Newton's method started where F < 0 climbs monotonically to the one
    root, quadratically, with no overshoot: 3-6 iterations for pool geometry, until a step
    moves the crossing by less than ``tol`` (1 + D) m."""
    eye = np.asarray(eye_m, dtype=float).ravel()
    pts = _as_points(points_m)
    if eye.shape != (3,) or eye[2] == 0 or (np.sign(pts[:, 2]) != -np.sign(eye[2])).any():
        raise VisionError("surface_crossing: the eye and every point must lie on opposite "
                          "sides of the water surface z = 0, off it")
    u = pts[:, :2] - eye[:2]
    D = np.linalg.norm(u, axis=1)
    eye_low = n_eye <= n_point  # is the eye on the side of lower index?
    h_a = np.full_like(D, abs(eye[2])) if eye_low else np.abs(pts[:, 2])
    h_b = np.abs(pts[:, 2]) if eye_low else np.full_like(D, abs(eye[2]))
    k = min(n_eye, n_point) / max(n_eye, n_point)
    c = 1.0 - k * k
    g_max = k / np.sqrt(c) if c > 0 else np.inf
    with np.errstate(invalid="ignore"):
        t = np.maximum(0.0, (D - h_b * g_max) / h_a) if c > 0 else np.zeros_like(D)
    for it in range(max_iter):  # noqa: B007 (reported below)
        q = 1.0 + c * t * t
        F = h_a * t + h_b * k * t / np.sqrt(q) - D
        step = F / (h_a + h_b * k / q**1.5)
        t = t - step
        done = np.abs(step) * h_a <= tol * (1.0 + D)
        if done.all():
            break
    else:
        log.warning("surface_crossing: %d of %d points did not converge in %d iterations",
                    int((~done).sum()), len(D), max_iter)
    log.debug("surface_crossing: %d points in %d iterations", len(D), it + 1)
    r = h_a * t if eye_low else D - h_a * t  # horizontal distance from the eye's foot
    with np.errstate(divide="ignore", invalid="ignore"):
        unit = np.where(D[:, None] > 0, u / D[:, None], 0.0)
    out = np.zeros_like(pts)
    out[:, :2] = eye[:2] + r[:, None] * unit
    return out


def _camera_from_table(key: str, t: dict, path: Path) -> Camera:
    try:
        size = tuple(round(float(v)) for v in t["size"])
        K = np.array(t["matrix"], dtype=float)
        dist = np.array(t.get("distortions", [0.0, 0.0, 0.0, 0.0]), dtype=float)
        if not t.get("fisheye", False) and dist.size == 4:
            dist = np.append(dist, 0.0)
        return Camera(name=str(t.get("name", key)), size=size, K=K, dist=dist,
                      rvec=np.array(t.get("rotation", [0.0, 0.0, 0.0]), dtype=float),
                      tvec=np.array(t.get("translation", [0.0, 0.0, 0.0]), dtype=float),
                      medium=t.get("medium", "water"), fisheye=bool(t.get("fisheye", False)))
    except KeyError as e:
        raise VisionError(f"{path}: camera [{key}] has no {e.args[0]!r} (a calibration.toml "
                          "camera needs size and matrix)") from None
    except VisionError as e:
        raise VisionError(f"{path}: camera [{key}]: {e}") from None
    except (TypeError, ValueError) as e:
        raise VisionError(f"{path}: camera [{key}] is malformed: {e}") from None


def load_cameras(path: Path) -> list[Camera]:
    """All cameras of a Pose2Sim/Anipose ``calibration.toml`` (tables holding a ``matrix``)."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise VisionError(f"{path}: no such camera file") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError, OSError) as e:
        raise VisionError(f"{path}: not a readable calibration.toml ({e})") from None
    cams = [_camera_from_table(k, v, path) for k, v in data.items()
            if isinstance(v, dict) and k != "metadata"]
    if not cams:
        raise VisionError(f"{path}: no camera in this file (expected tables like [cam_1] with "
                          "size, matrix, distortions, rotation, translation)")
    return cams


def load_camera(path: Path, name: str | None = None) -> Camera:
    """One camera: the only one in the file, or the one called ``name``."""
    cams = load_cameras(path)
    if name is None:
        if len(cams) > 1:
            raise VisionError(f"{path}: holds {len(cams)} cameras "
                              f"({', '.join(c.name for c in cams)}); say which")
        return cams[0]
    for c in cams:
        if c.name == name:
            return c
    raise VisionError(f"{path}: no camera {name!r}; it has {', '.join(c.name for c in cams)}")


def save_cameras(path: Path, cameras: list[Camera], comment: str | None = None) -> Path:
    """Write cameras in the Pose2Sim/Anipose layout, atomically; ``comment`` (lines of text)
    goes on top as TOML ``#`` comments."""
    cameras = list(cameras)
    if not cameras:
        raise VisionError(f"{path}: no cameras to save")
    names = [c.name for c in cameras]
    if len(set(names)) != len(names):
        raise VisionError(f"{path}: camera names must be unique (load_camera picks by name), "
                          f"got {', '.join(names)}")
    doc: dict = {}
    for i, c in enumerate(cameras, 1):
        doc[f"cam_{i}"] = {
            "name": c.name, "size": [float(c.size[0]), float(c.size[1])],
            "matrix": c.K.tolist(), "distortions": c.dist.tolist(),
            "rotation": c.rvec.tolist(), "translation": c.tvec.tolist(),
            "fisheye": c.fisheye, "medium": c.medium,
        }
    doc["metadata"] = {"adjusted": False, "error": 0.0}
    head = ""
    if comment:
        head = "".join(f"# {line}".rstrip() + "\n" for line in comment.splitlines()) + "\n"
    with atomic_path(path) as tmp:
        tmp.write_bytes((head + _dumps_compact(doc)).encode("utf-8"))
    return Path(path)


def _toml_value(v) -> str:
    """One TOML value with arrays inline, the way Pose2Sim writes them."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(float(v))
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return tomli_w.dumps({"v": v}).split(" = ", 1)[1].rstrip("\n")  # strings, escaped


def _dumps_compact(doc: dict) -> str:
    """``{table: {key: value}}`` -> TOML text, one line per key."""
    out = []
    for table, body in doc.items():
        out.append(f"[{table}]")
        out += [f"{k} = {_toml_value(v)}" for k, v in body.items()]
        out.append("")
    return "\n".join(out)


def look_at(name: str, size: tuple[int, int], fov_deg: float, position_m, target_m,
            medium: Medium = "water", up=(0.0, 0.0, 1.0)) -> Camera:
    """A distortion-free camera at ``position_m`` looking at ``target_m`` with horizontal field
    of view ``fov_deg``: for sample cameras and synthetic tests."""
    pos, tgt = np.asarray(position_m, float), np.asarray(target_m, float)
    z = tgt - pos
    z /= np.linalg.norm(z)
    x = np.cross(z, np.asarray(up, float))
    if np.linalg.norm(x) < 1e-9:
        raise VisionError("look_at: the view direction is parallel to 'up'")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.stack([x, y, z])  # rows: camera axes in the pool frame (OpenCV: x right, y down)
    f = 0.5 * size[0] / math.tan(math.radians(fov_deg) / 2)
    K = np.array([[f, 0, size[0] / 2], [0, f, size[1] / 2], [0, 0, 1.0]])
    return Camera(name=name, size=size, K=K, rvec=cv2.Rodrigues(R)[0].ravel(),
                  tvec=-R @ pos, medium=medium)
