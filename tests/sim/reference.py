"""Reference computations made another way than the kernels (exact geometry, brute force)."""

from __future__ import annotations

import numpy as np

# exact box clipping lives with the kinematics measures (the body's volume above water), which
# app ships; the physics tests use the same code
from app.analysis.kinematics import box_corners, submerged_volume  # noqa: F401


def surface_drag_brute_force(center_w, R, half, v, vel_origin, omega, origin, com, open_,
                             rho, cd, cf):
    """The surface law patch by patch in world coordinates, with plain numpy: returns the
    pressure and friction wrenches [2, 6] (force, torque about ``com``). ``vel_origin`` is the
    velocity of the point ``origin`` of the body, ``omega`` its angular velocity (world);
    ``open_ [6,v,v]`` marks wetted patches."""
    out = np.zeros((2, 6))
    grid = (2 * np.arange(v) + 1) / v - 1.0
    for face in range(6):
        a, s = face // 2, 1.0 if face % 2 == 0 else -1.0
        b, c = (a + 1) % 3, (a + 2) % 3
        n_local = np.zeros(3)
        n_local[a] = s
        n = R @ n_local
        area = 4 * half[b] * half[c] / v**2
        # vertical half extent of a patch: its two in-plane half sizes projected on z
        hz = abs(R[2, b]) * half[b] / v + abs(R[2, c]) * half[c] / v
        for i in range(v):
            for j in range(v):
                p_local = np.zeros(3)
                p_local[a] = s * half[a]
                p_local[b] = half[b] * grid[i]
                p_local[c] = half[c] * grid[j]
                p = center_w + R @ p_local
                k = (1.0 if p[2] < 0 else 0.0) if hz < 1e-9 else np.clip(0.5 - p[2] / (2 * hz),
                                                                          0, 1)
                k *= open_[face, i, j]
                u = vel_origin + np.cross(omega, p - origin)
                un = n @ u
                fp = -n * 0.5 * rho * cd * area * max(un, 0.0) ** 2 * k
                ut = u - un * n
                ff = -0.5 * rho * cf * area * np.linalg.norm(ut) * ut * k
                for term, f in enumerate((fp, ff)):
                    out[term, :3] += f
                    out[term, 3:] += np.cross(p - com, f)
    return out
