"""The swimmer as the renderer sees it: boxes and named keypoints over time.

Built from a Trajectory's arrays (``app`` reads the file; ``vision`` never imports ``sim``).
Between recorded samples, positions are interpolated linearly and orientations by normalised
linear interpolation of the quaternions (the samples are 10 ms apart: nlerp and slerp differ by
far less than a pixel).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from common.rotations import quat_to_matrix
from vision.errors import VisionError


@dataclass(frozen=True)
class Pose:
    """The swimmer at one instant, pool frame: box centres ``pos [B,3]`` m, rotations
    ``rot [B,3,3]`` (box frame -> pool), ``keypoints [K,3]`` m."""

    pos: np.ndarray
    rot: np.ndarray
    keypoints: np.ndarray


@dataclass(frozen=True)
class Motion:
    """``t [T]`` s; boxes ``box_names [B]``, ``box_pos [T,B,3]`` m, ``box_quat [T,B,4]``
    (w, x, y, z), ``box_half_size [B,3]`` m; ``keypoint_names [K]``, ``keypoints [T,K,3]`` m;
    all in the trajectory's frame, placed in the pool by adding ``offset_m [3]``."""

    t: np.ndarray
    box_names: tuple[str, ...]
    box_pos: np.ndarray
    box_quat: np.ndarray
    box_half_size: np.ndarray
    keypoint_names: tuple[str, ...]
    keypoints: np.ndarray
    offset_m: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        T, B, K = len(t), len(self.box_names), len(self.keypoint_names)
        shapes = {"box_pos": (T, B, 3), "box_quat": (T, B, 4), "box_half_size": (B, 3),
                  "keypoints": (T, K, 3), "offset_m": (3,)}
        for name, shape in shapes.items():
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != shape:
                raise VisionError(f"motion: {name} is {a.shape}, expected {shape}")
            if not np.isfinite(a).all():
                raise VisionError(f"motion: {name} holds NaN or infinite values")
            object.__setattr__(self, name, a)
        if T == 0 or (T > 1 and not np.all(np.diff(t) > 0)):
            raise VisionError("motion: the times t must be given and increase")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "box_names", tuple(self.box_names))
        object.__setattr__(self, "keypoint_names", tuple(self.keypoint_names))

    @property
    def duration_s(self) -> float:
        return float(self.t[-1] - self.t[0])

    def at(self, t_s: float) -> Pose:
        """The pose at ``t_s`` (clamped to the recorded span), in the pool frame."""
        t = self.t
        if len(t) == 1 or t_s <= t[0]:
            i, w = 0, 0.0
        elif t_s >= t[-1]:
            i, w = len(t) - 2, 1.0
        else:
            i = int(np.searchsorted(t, t_s, side="right")) - 1
            w = (t_s - t[i]) / (t[i + 1] - t[i])
        j = min(i + 1, len(t) - 1)
        pos = (1 - w) * self.box_pos[i] + w * self.box_pos[j] + self.offset_m
        q0, q1 = self.box_quat[i], self.box_quat[j]
        q1 = np.where((np.sum(q0 * q1, axis=1) < 0)[:, None], -q1, q1)  # the shorter way
        rot = quat_to_matrix((1 - w) * q0 + w * q1)
        kp = (1 - w) * self.keypoints[i] + w * self.keypoints[j] + self.offset_m
        return Pose(pos, rot, kp)


def box_surface(half_size: np.ndarray, cell_m: float) -> tuple[np.ndarray, np.ndarray,
                                                                  np.ndarray]:
    """A box's surface as triangles, each face cut into cells no larger than ``cell_m``:
    (vertices ``[V,3]`` m in the box frame, faces ``[F,3]`` vertex indices, counter-clockwise
    seen from outside, normals ``[V,3]`` per vertex, flat per face)."""
    h = np.asarray(half_size, dtype=float)
    verts, faces, normals = [], [], []
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        nu = max(1, int(np.ceil(2 * h[u] / cell_m)))
        nv = max(1, int(np.ceil(2 * h[v] / cell_m)))
        gu, gv = np.meshgrid(np.linspace(-h[u], h[u], nu + 1), np.linspace(-h[v], h[v], nv + 1),
                             indexing="ij")
        for sign in (1.0, -1.0):
            p = np.zeros((nu + 1, nv + 1, 3))
            p[..., axis], p[..., u], p[..., v] = sign * h[axis], gu, gv
            base = sum(len(x) for x in verts)
            idx = base + np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
            a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
            c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
            tri = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
            if sign < 0:  # (u, v, axis) is right-handed: flip the winding on the - face
                tri = tri[:, ::-1]
            verts.append(p.reshape(-1, 3))
            faces.append(tri)
            n = np.zeros(3)
            n[axis] = sign
            normals.append(np.broadcast_to(n, (len(verts[-1]), 3)))
    return np.concatenate(verts), np.concatenate(faces), np.concatenate(normals)
