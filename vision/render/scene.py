"""The pool as meshes in the pool frame (x along the lanes from the start wall, y across with
y = 0 on the pool's centre line, z up, water surface z = 0; metres).

Bottom, walls and deck in their colours; on the bottom a dark line along each lane's centre,
2 m short of each end wall, ending in a T bar (FINA FR 2); on each end wall a target line down
each lane's centre with a 0.5 m cross bar 0.3 m under the surface. The water itself is not a
mesh: its fade and its surface are applied per pixel (:mod:`.optics`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vision.errors import VisionError
from vision.pool import PoolConfig
from vision.render.config import RenderConfig

#: Pool planes are cut into cells this big (m) so that an air camera's per-vertex refraction
#: bends them smoothly (their edges are straight lines of the pool, bent only by refraction).
POOL_CELL_M = 0.5
DECK_HEIGHT_M = 0.3   # the deck above the water surface
DECK_WIDTH_M = 6.0
LIFT_M = 0.003        # markings sit this far in front of their plane (no z-fighting)


@dataclass(frozen=True)
class MeshPart:
    """Triangles of one colour: ``vertices [V,3]`` m, ``faces [F,3]``, ``normals [V,3]``,
    ``rgb`` 0-255."""

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    rgb: tuple[int, int, int]


def quad(origin, du, dv, cell_m: float = POOL_CELL_M) -> tuple[np.ndarray, np.ndarray,
                                                               np.ndarray]:
    """The parallelogram ``origin + a du + b dv`` (a, b in 0..1), cut into cells of at most
    ``cell_m``: (vertices, faces, normals); its front (counter-clockwise) faces du x dv."""
    o, du, dv = (np.asarray(v, dtype=float) for v in (origin, du, dv))
    nu = max(1, int(np.ceil(np.linalg.norm(du) / cell_m)))
    nv = max(1, int(np.ceil(np.linalg.norm(dv) / cell_m)))
    a, b = np.meshgrid(np.linspace(0, 1, nu + 1), np.linspace(0, 1, nv + 1), indexing="ij")
    verts = o + a[..., None] * du + b[..., None] * dv
    idx = np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
    p, q, r, s = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), \
        idx[:-1, 1:].ravel()
    faces = np.concatenate([np.stack([p, q, r], 1), np.stack([p, r, s], 1)])
    n = np.cross(du, dv)
    n = n / np.linalg.norm(n)
    verts = verts.reshape(-1, 3)
    return verts, faces, np.broadcast_to(n, verts.shape).copy()


def _merge(quads: list[tuple[np.ndarray, np.ndarray, np.ndarray]], rgb) -> MeshPart:
    verts, faces, normals, base = [], [], [], 0
    for v, f, n in quads:
        verts.append(v)
        faces.append(f + base)
        normals.append(n)
        base += len(v)
    return MeshPart(np.concatenate(verts), np.concatenate(faces), np.concatenate(normals),
                    tuple(int(c) for c in rgb))


def swim_offset_m(pool: PoolConfig, lane: int, keypoints: np.ndarray,
                  camera_x_m: float | None = None) -> np.ndarray:
    """[3] m added to a swim's own frame to place it in the pool: its y = 0 on the centre line
    of ``lane``; with ``camera_x_m``, also slid along the lane so that the body's mean position
    between the first and last of its ``keypoints [T,K,3]`` lies at the camera's x."""
    lanes = pool.lane_centres_y()
    if not 0 <= lane < len(lanes):
        raise VisionError(f"render config: lane {lane} does not exist in pool {pool.name} "
                          f"(lanes 0-{len(lanes) - 1})")
    offset = np.array([0.0, lanes[lane], 0.0])
    if camera_x_m is not None:
        kp = np.asarray(keypoints, dtype=float)
        offset[0] = camera_x_m - 0.5 * (kp[0, :, 0].mean() + kp[-1, :, 0].mean())
    return offset


def pool_meshes(pool: PoolConfig, cfg: RenderConfig) -> list[MeshPart]:
    """The pool's meshes: bottom, walls, deck, bottom lines with their T's, wall targets."""
    L, W, D = pool.length_m, pool.width_m, pool.depth_m
    c = cfg.colors
    y0, y1 = -W / 2, W / 2
    bottom = quad((0, y0, -D), (L, 0, 0), (0, W, 0))
    walls = [quad((0, y0, -D), (0, W, 0), (0, 0, D + DECK_HEIGHT_M)),       # start, faces +x
             quad((L, y1, -D), (0, -W, 0), (0, 0, D + DECK_HEIGHT_M)),      # turn, faces -x
             quad((L, y0, -D), (-L, 0, 0), (0, 0, D + DECK_HEIGHT_M)),      # right, faces +y
             quad((0, y1, -D), (L, 0, 0), (0, 0, D + DECK_HEIGHT_M))]       # left, faces -y
    e, z = DECK_WIDTH_M, DECK_HEIGHT_M
    deck = [quad((-e, y0 - e, z), (L + 2 * e, 0, 0), (0, e, 0), cell_m=4.0),
            quad((-e, y1, z), (L + 2 * e, 0, 0), (0, e, 0), cell_m=4.0),
            quad((-e, y0, z), (e, 0, 0), (0, W, 0), cell_m=4.0),
            quad((L, y0, z), (e, 0, 0), (0, W, 0), cell_m=4.0)]
    w, t = cfg.lane_line_width_m, cfg.lane_t_length_m
    zb = -D + LIFT_M
    lines = []
    for y in pool.lane_centres_y():
        lines.append(quad((2.0, y - w / 2, zb), (L - 4.0, 0, 0), (0, w, 0)))   # along the lane
        for x in (2.0 - w / 2, L - 2.0 - w / 2):                               # the T bars
            lines.append(quad((x, y - t / 2, zb), (w, 0, 0), (0, t, 0)))
        for x, ux in ((LIFT_M, 1.0), (L - LIFT_M, -1.0)):                        # wall targets
            lines.append(quad((x, y - ux * w / 2, -D), (0, ux * w, 0), (0, 0, D)))
            lines.append(quad((x, y - ux * 0.25, -0.3 - w / 2), (0, ux * 0.5, 0), (0, 0, w)))
    return [_merge([bottom], c.floor), _merge(walls, c.wall), _merge(deck, c.deck),
            _merge(lines, c.lane_line)]
