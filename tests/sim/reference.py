"""Reference computations made another way than the kernels (exact geometry, brute force)."""

from __future__ import annotations

import itertools

import numpy as np
from scipy.spatial import ConvexHull


def box_corners(center_w: np.ndarray, R: np.ndarray, half: np.ndarray) -> np.ndarray:
    """The 8 corners [8,3] of a box with centre ``center_w`` (world), rotation R, half sizes."""
    signs = np.array(list(itertools.product((-1, 1), repeat=3)), dtype=float)
    return center_w + (signs * half) @ R.T


def submerged_volume(corners: np.ndarray, water_z: float = 0.0) -> float:
    """Exact volume of a box (its 8 corners) below the plane z = water_z, by clipping it into a
    convex polytope: the corners below plus the crossings of the plane with the segments between
    corners above and below. (Every such segment lies in the convex box, so crossings of face or
    space diagonals fall inside the section and leave the hull as the edges make it.)"""
    below = corners[:, 2] <= water_z
    if below.all():
        return float(ConvexHull(corners).volume)
    if not below.any():
        return 0.0
    pts = list(corners[below])
    for i, j in itertools.combinations(range(8), 2):
        if below[i] == below[j]:
            continue
        zi, zj = corners[i, 2] - water_z, corners[j, 2] - water_z
        t = zi / (zi - zj)
        pts.append(corners[i] + t * (corners[j] - corners[i]))
    pts = np.array(pts)
    try:
        return float(ConvexHull(pts).volume)
    except Exception:  # degenerate sliver (all points on the plane)
        return 0.0
