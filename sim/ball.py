"""A ball joint's orientation and the anatomical angles that name it.

A ball joint (the shoulder) moves without a gimbal pole; coaches, style files and the
Trajectory still speak of flexion, abduction and rotation. These are the Euler angles of the
joint's orientation about its DOFs' axes, in order: ``R = Rot(a1, q1) Rot(a2, q2) Rot(a3, q3)``,
intrinsic (each axis in the frame the previous rotations made), which is how MuJoCo composes
three hinges in one body, so a ball joint and the hinge chain it replaces agree angle for angle.

The axes must be three orthogonal coordinate axes of the segment frame, each signed (the body's
joints are; :func:`check_axes`). Quaternions are (w, x, y, z), MuJoCo's order.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence

import numpy as np
from scipy.spatial.transform import Rotation

Axes = Sequence[tuple[float, float, float]]


def check_axes(axes: Axes) -> tuple[tuple[int, float], ...]:
    """Each axis as (coordinate index, sign); ValueError unless three distinct signed
    coordinate axes."""
    out = []
    for a in axes:
        a = np.asarray(a, dtype=float)
        k = int(np.argmax(np.abs(a)))
        if not (np.isclose(abs(a[k]), 1.0) and np.allclose(np.delete(a, k), 0.0)):
            raise ValueError(f"a ball joint's axes must be coordinate axes like [0, 1, 0] "
                             f"(got {a.tolist()})")
        out.append((k, float(np.sign(a[k]))))
    if len(out) != 3 or len({k for k, _ in out}) != 3:
        raise ValueError(f"a ball joint needs three different axes (got {[list(a) for a in axes]})")
    return tuple(out)


def _axis_quat(axis: tuple[float, float, float], angle_rad: float) -> np.ndarray:
    h = 0.5 * angle_rad
    return np.array([math.cos(h), *(math.sin(h) * np.asarray(axis, dtype=float))])


def _mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of two (w, x, y, z) quaternions."""
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def euler_to_quat(axes: Axes, angles_rad: Sequence[float]) -> np.ndarray:
    """The orientation [4] (w, x, y, z) of the angles ``[3]`` about ``axes``, in order."""
    q = _axis_quat(axes[0], angles_rad[0])
    for axis, angle in zip(axes[1:], angles_rad[1:], strict=True):
        q = _mul(q, _axis_quat(axis, angle))
    return q


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def quat_to_euler(axes: Axes, quats: np.ndarray, ranges_rad: Sequence[tuple[float, float]],
                  ) -> np.ndarray:
    """The angles [T,3] (rad) of orientations ``quats`` [T,4] about ``axes``.

    Every orientation has two Euler triples (the second (q1 + pi, pi - q2, q3 + pi) in the
    coordinates' own signs); the one that lies within ``ranges_rad`` (or strays least outside
    them) is given. At the gimbal pole (the middle angle at +-90 degrees) only the sum or
    difference of the outer two is defined; the first is then taken as scipy gives it.
    """
    ks = check_axes(axes)
    seq = "".join("XYZ"[k] for k, _ in ks)  # upper case: intrinsic rotations
    signs = np.array([s for _, s in ks])
    q = np.atleast_2d(np.asarray(quats, dtype=float))
    with warnings.catch_warnings():  # at the pole scipy warns that one angle is not unique
        warnings.simplefilter("ignore", UserWarning)
        phi = Rotation.from_quat(q, scalar_first=True).as_euler(seq)
    alt = np.stack([phi[:, 0] + np.pi, np.pi - phi[:, 1], phi[:, 2] + np.pi], axis=1)
    lo = np.array([r[0] for r in ranges_rad])
    hi = np.array([r[1] for r in ranges_rad])

    def into_range(x: np.ndarray) -> np.ndarray:
        x = _wrap(x)  # [-pi, pi), then a turn up where that brings it into range (180 deg)
        return np.where((x < lo) & (x + 2 * np.pi <= hi + 1e-9), x + 2 * np.pi, x)

    a, b = into_range(phi * signs), into_range(alt * signs)

    def outside(x: np.ndarray) -> np.ndarray:
        return (np.maximum(lo - x, 0) + np.maximum(x - hi, 0)).sum(axis=1)

    pick = outside(b) < outside(a) - 1e-9
    return np.where(pick[:, None], b, a)
