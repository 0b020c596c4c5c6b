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
"""

from __future__ import annotations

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
        w, h = self.size
        if not (w > 0 and h > 0):
            raise VisionError(f"camera {self.name!r}: image size must be positive, got {w}x{h}")
        K = np.asarray(self.K, dtype=float)
        if K.shape != (3, 3) or not np.isfinite(K).all() or K[0, 0] <= 0 or K[1, 1] <= 0:
            raise VisionError(f"camera {self.name!r}: intrinsics must be a 3x3 matrix with "
                              f"positive focal lengths, got {K.tolist()}")
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "dist", np.asarray(self.dist, dtype=float).ravel())
        object.__setattr__(self, "rvec", np.asarray(self.rvec, dtype=float).ravel())
        object.__setattr__(self, "tvec", np.asarray(self.tvec, dtype=float).ravel())
        if self.medium not in ("air", "water"):
            raise VisionError(f"camera {self.name!r}: medium must be 'air' or 'water', "
                              f"got {self.medium!r}")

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

    def project_direct(self, points_m: np.ndarray) -> np.ndarray:
        """[N,3] pool points -> [N,2] pixels, straight rays (no refraction), with distortion."""
        pts = np.asarray(points_m, dtype=float).reshape(-1, 1, 3)
        if self.fisheye:
            px, _ = cv2.fisheye.projectPoints(pts, self.rvec, self.tvec, self.K, self.dist[:4])
        else:
            px, _ = cv2.projectPoints(pts, self.rvec, self.tvec, self.K, self.dist)
        return px.reshape(-1, 2)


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


def save_cameras(path: Path, cameras: list[Camera]) -> Path:
    """Write cameras in the Pose2Sim/Anipose layout, atomically."""
    doc: dict = {}
    for i, c in enumerate(cameras, 1):
        doc[f"cam_{i}"] = {
            "name": c.name, "size": [float(c.size[0]), float(c.size[1])],
            "matrix": c.K.tolist(), "distortions": c.dist.tolist(),
            "rotation": c.rvec.tolist(), "translation": c.tvec.tolist(),
            "fisheye": c.fisheye, "medium": c.medium,
        }
    doc["metadata"] = {"adjusted": False, "error": 0.0}
    with atomic_path(path) as tmp:
        tmp.write_bytes(tomli_w.dumps(doc).encode("utf-8"))
    return Path(path)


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
