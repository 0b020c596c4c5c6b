"""Joint angles from keypoints, one definition for the observed swimmer and the reference.

The angles of ``sample_configs/analysis.yaml`` are measured in the *swimmer frame* of a 2D
view: x' along the swimming direction, y' up. :func:`swimmer_frame` takes image pixels (x
right, y down) there, mirroring the image when the swimmer swims right to left, so that a
camera on either side of the lane gives the same angles; :func:`sagittal_frame` does the same
for 3D pool-frame keypoints seen from the side (the simulation-only report). Angles are
signed, in degrees, and unwrapped in time: a swimming arm turns through the full circle every
cycle, and no series ever jumps by 360 degrees (docs/analysis.md, with the figure).
"""

from __future__ import annotations

import numpy as np

from app.analysis.config import AnalysisConfig, AngleDef
from app.analysis.signals import point
from common.errors import StrokelabError


def in_range_deg(deg: np.ndarray | float, low_deg: float) -> np.ndarray:
    """Angles (degrees) brought into [``low_deg``, ``low_deg`` + 360): where an angle of
    analysis.yaml (``range_deg``) is reported; NaN stays NaN."""
    return (np.asarray(deg, dtype=float) - low_deg) % 360.0 + low_deg


def wrap180(deg: np.ndarray | float) -> np.ndarray:
    """Angles (degrees) brought into [-180, 180)."""
    return in_range_deg(deg, -180.0)


def swimming_sign(forward: np.ndarray) -> float:
    """+1 if the swimmer heads toward +x, -1 toward -x: the sign of the median of ``forward``
    [T] (head x minus hip-centre x), over the frames where it is known."""
    f = forward[np.isfinite(forward)]
    if f.size == 0:
        raise StrokelabError("cannot tell which way the swimmer swims: head and hips are never "
                             "seen together")
    return 1.0 if np.median(f) >= 0 else -1.0


def swimmer_frame(pixels: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """[T,K,2] image pixels (x right, y down) in the swimmer frame (x' forward, y' up): y
    flipped, x mirrored when the swimmer heads left in the image."""
    p = np.asarray(pixels, dtype=float) * np.array([1.0, -1.0])
    forward = (point(p, names, "head") - point(p, names, ["l_hip", "r_hip"]))[:, 0]
    return p * np.array([swimming_sign(forward), 1.0])


def sagittal_frame(points_m: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """[T,K,2] pool-frame keypoints [T,K,3] seen from the side of the lane: (x, z), x
    mirrored when the swimmer heads toward -x (the pool frame's x runs along the lane)."""
    p = np.asarray(points_m, dtype=float)[..., [0, 2]]
    forward = (point(p, names, "head") - point(p, names, ["l_hip", "r_hip"]))[:, 0]
    return p * np.array([swimming_sign(forward), 1.0])


def _direction(points: np.ndarray, names: tuple[str, ...], d) -> np.ndarray:
    if d == "water":
        return np.broadcast_to(np.array([1.0, 0.0]), (len(points), 2))
    return point(points, names, d[1]) - point(points, names, d[0])


def unwrap_deg(deg: np.ndarray) -> np.ndarray:
    """[T] degrees made continuous across ±180 (NaNs kept; gaps bridged by the values
    either side, as :func:`numpy.unwrap` does on the known samples)."""
    out = np.full(len(deg), np.nan)
    ok = np.isfinite(deg)
    if ok.any():
        out[ok] = np.degrees(np.unwrap(np.radians(deg[ok])))
    return out


def angle_series(points: np.ndarray, names: tuple[str, ...], a: AngleDef,
                 supine: bool = False) -> np.ndarray:
    """[T] one angle (degrees) from swimmer-frame points [T,K,2]: the signed rotation from
    ``a.from_`` to ``a.to`` (counter-clockwise positive), times its sign (and -1 for a body
    angle of a supine swimmer), plus its offset; unwrapped in time and shifted by whole turns
    so that its median lies in ``a.range_deg``. NaN where a point is missing."""
    u = _direction(points, names, a.from_)
    v = _direction(points, names, a.to)
    cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    dot = (u * v).sum(axis=1)
    sign = a.sign * (-1.0 if (a.body and supine) else 1.0)
    deg = sign * np.degrees(np.arctan2(cross, dot)) + a.offset_deg
    # a degenerate direction (two points on top of each other) has no angle
    tiny = (np.linalg.norm(u, axis=1) < 1e-9) | (np.linalg.norm(v, axis=1) < 1e-9)
    deg[tiny] = np.nan
    deg = unwrap_deg(deg)
    ok = np.isfinite(deg)
    if ok.any():
        lo = a.range_deg[0]
        turns = np.floor((np.median(deg[ok]) - lo) / 360.0)
        deg -= 360.0 * turns
    return deg


def joint_angles(points: np.ndarray, names: tuple[str, ...] | list[str],
                 config: AnalysisConfig, supine: bool = False) -> dict[str, np.ndarray]:
    """Every angle of ``config``: name -> [T] degrees, from swimmer-frame points [T,K,2]
    (:func:`swimmer_frame` or :func:`sagittal_frame`)."""
    names = tuple(names)
    points = np.asarray(points, dtype=float)
    if points.ndim != 3 or points.shape[1:] != (len(names), 2):
        raise StrokelabError(f"joint angles take points [T, {len(names)}, 2] in the swimmer "
                             f"frame (got {points.shape})")
    return {name: angle_series(points, names, a, supine) for name, a in config.angles.items()}


def circular_mean_deg(deg: np.ndarray) -> float:
    """Mean direction (degrees, in [-180, 180)) of the finite values; NaN if none."""
    d = np.radians(deg[np.isfinite(deg)])
    if d.size == 0:
        return float("nan")
    return float(wrap180(np.degrees(np.arctan2(np.sin(d).mean(), np.cos(d).mean()))))


def circular_std_deg(deg: np.ndarray) -> float:
    """Circular standard deviation (degrees) of the finite values; NaN if none."""
    d = np.radians(deg[np.isfinite(deg)])
    if d.size == 0:
        return float("nan")
    r = min(1.0, float(np.hypot(np.sin(d).mean(), np.cos(d).mean())))
    return float(np.degrees(np.sqrt(-2.0 * np.log(max(r, 1e-12)))))
