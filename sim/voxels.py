"""Geometry tables of the water model: boxes, buoyant volumes and covered face patches.

Voxel and patch centres are not stored: the kernels generate them from each box and
``voxels_per_axis`` (v). Face f of a box is the face with outward normal s * e_a, a = f // 2,
s = +1 for even f and -1 for odd f; its v x v patches are indexed along the face's in-plane
axes ((a + 1) % 3, (a + 2) % 3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.body import Body


@dataclass(frozen=True)
class WaterTables:
    """Per-segment arrays in segment order (S = number of segments)."""

    names: tuple[str, ...]
    center: np.ndarray  # [S,3] box centre in the segment frame (m)
    half: np.ndarray  # [S,3] box half extents (m)
    volume: np.ndarray  # [S] buoyant volume m / rho (m^3)
    mass: np.ndarray  # [S] (kg)
    cd: np.ndarray  # [S] flat-plate drag coefficient
    covered: np.ndarray  # [S,6,v,v] bool

    @property
    def open_(self) -> np.ndarray:
        """[S,6,v,v] 1.0 for wetted patches, 0.0 for covered ones (the kernels' weights)."""
        return (~self.covered).astype(np.float64)


def patch_centers(center: np.ndarray, half: np.ndarray, v: int) -> np.ndarray:
    """Patch centres [6,v,v,3] of one box in its own frame, faces and order as the kernels."""
    out = np.empty((6, v, v, 3))
    grid = (2 * np.arange(v) + 1) / v - 1.0  # -1..1, patch centres
    for face in range(6):
        a, s = face // 2, 1.0 if face % 2 == 0 else -1.0
        bx, cx = (a + 1) % 3, (a + 2) % 3
        out[face, :, :, a] = center[a] + s * half[a]
        out[face, :, :, bx] = center[bx] + half[bx] * grid[:, None]
        out[face, :, :, cx] = center[cx] + half[cx] * grid[None, :]
    return out


def covered_patches(body: Body, v: int, tolerance_m: float) -> np.ndarray:
    """[S,6,v,v] mask of patches covered by a jointed neighbour, decided in the standing pose.

    A patch is covered when its centre lies inside the box of its parent or a child segment
    (grown by ``tolerance_m``) and within reach of the joint between them: no farther from the
    joint than the half diagonal of the child's cross-section (its two smaller half extents).
    So the pelvis top under the torso, the knee's end faces and the neck's base are covered,
    while an arm hanging beside the torso is not.
    """
    n = len(body.segments)
    mask = np.zeros((n, 6, v, v), dtype=np.bool_)
    origin = {s.name: body.standing_origin_m(s.name) for s in body.segments}
    for i, seg in enumerate(body.segments):
        pts = patch_centers(np.asarray(seg.center_m), np.asarray(seg.half_size_m), v)
        pts = pts + origin[seg.name]  # standing frame (frames are parallel there)
        neighbours = [(body.segment(seg.parent), seg)] if seg.parent else []
        neighbours += [(child, child) for child in body.children(seg.name)]
        for other, child in neighbours:
            lo = origin[other.name] + np.asarray(other.center_m) - other.half_size_m
            hi = origin[other.name] + np.asarray(other.center_m) + other.half_size_m
            inside = np.all((pts >= lo - tolerance_m) & (pts <= hi + tolerance_m), axis=-1)
            reach = np.linalg.norm(sorted(child.half_size_m)[:2]) + tolerance_m
            near = np.linalg.norm(pts - origin[child.name], axis=-1) <= reach
            mask[i] |= inside & near
    return mask


def build_tables(body: Body, v: int, cover_tolerance_m: float) -> WaterTables:
    segs = body.segments
    return WaterTables(
        names=tuple(s.name for s in segs),
        center=np.array([s.center_m for s in segs], dtype=np.float64),
        half=np.array([s.half_size_m for s in segs], dtype=np.float64),
        volume=np.array([s.volume_m3 for s in segs], dtype=np.float64),
        mass=np.array([s.mass_kg for s in segs], dtype=np.float64),
        cd=np.array([s.drag_coefficient for s in segs], dtype=np.float64),
        covered=covered_patches(body, v, cover_tolerance_m),
    )
