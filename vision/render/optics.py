"""What a camera sees of the pool beyond straight pinhole rays.

- **Image size**: a camera rendered at another size has its intrinsics scaled (pixel centres
  kept: ``u' = s (u + 0.5) - 0.5``).
- **Refraction** (air cameras): a rasteriser draws straight rays, so each underwater vertex
  ``P`` is moved to its apparent position ``P'``: on the straight line from the lens through
  the point ``S`` where ``P``'s refracted ray leaves the water (:meth:`Camera.refraction_points`),
  at the distance travelled along the bent ray, ``|S - C| + |P - S|``. ``P'`` projects exactly
  where :meth:`Camera.project` puts ``P``, and depth order along each ray is kept, so the depth
  test stays right. Triangles between vertices are bent only piecewise, hence cells (config
  ``refraction_cell_m``).
- **Lens distortion**: the scene is rendered through the ideal pinhole on a canvas large enough
  for every distorted pixel, then remapped: output pixel ``u`` takes the canvas colour at the
  ideal pixel of ``u`` (:meth:`Camera.undistort_pixels`, exact to 1e-6 px).
- **Water** (per pixel, from the depth the renderer returns): under water, light fades as
  ``exp(-path / attenuation)`` toward the water's colour over the path that runs in water;
  seen from under water the surface is a bright, mostly opaque sheet over whatever lies above
  it; seen from above, the surface reflects a little sky over what lies beneath.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import cv2
import numba
import numpy as np

from vision.camera import Camera
from vision.errors import VisionError
from vision.render.config import RenderConfig

MAX_CANVAS_SCALE = 2.0  # a lens whose ideal image needs a larger canvas is refused
#: "Never" as a distance (m): where a ray hits nothing, or never reaches the surface. Finite,
#: because the shading kernel is compiled with fastmath (which may assume no infinities).
_NOTHING = np.float32(1e30)


def scaled_camera(camera: Camera, size: tuple[int, int] | None) -> Camera:
    """``camera`` at image ``size`` (w, h) px: intrinsics scaled per axis, pose kept."""
    if size is None or tuple(size) == tuple(camera.size):
        return camera
    w, h = (int(v) for v in size)
    if w <= 0 or h <= 0:
        raise VisionError(f"image size must be positive, got {w}x{h}")
    sx, sy = w / camera.size[0], h / camera.size[1]
    K = camera.K.copy()
    K[0, 0], K[0, 1], K[1, 1] = K[0, 0] * sx, K[0, 1] * sx, K[1, 1] * sy
    K[0, 2], K[1, 2] = sx * (K[0, 2] + 0.5) - 0.5, sy * (K[1, 2] + 0.5) - 0.5
    return replace(camera, size=(w, h), K=K)


def apparent_points(camera: Camera, points_m: np.ndarray) -> np.ndarray:
    """[N,3] pool points -> [N,3] where a straight-ray pinhole must draw them to show what
    ``camera`` sees: moved for underwater points of an air camera, unchanged otherwise."""
    p = np.asarray(points_m, dtype=float).reshape(-1, 3)
    if camera.medium != "air":
        return p
    under = p[:, 2] < 0
    if not under.any():
        return p
    c = camera.position_m
    s = camera.refraction_points(p[under])
    to_s = s - c
    d_air = np.linalg.norm(to_s, axis=1)
    d_water = np.linalg.norm(p[under] - s, axis=1)
    out = p.copy()
    out[under] = c + to_s * ((d_air + d_water) / d_air)[:, None]
    return out


def split_at_surface(vertices: np.ndarray, faces: np.ndarray, *attrs: np.ndarray
                     ) -> tuple[np.ndarray, ...]:
    """Triangles ``faces [F,3]`` over ``vertices [V,3]`` (m) cut along the water surface z = 0,
    so that none has vertices on both sides: refraction bends each side separately, and a
    triangle bent only at its corners would cut straight across the kink at the surface.

    A crossing triangle (a, b, c), a alone on its side, becomes (a, p, q), (p, b, c), (p, c, q)
    with p, q on z = 0 along a-b and a-c (winding kept). Per-vertex ``attrs`` ([V,k] each:
    normals, colours) are interpolated to the new vertices. Each crossing point is computed
    from its edge's lower-indexed end, so neighbours share it exactly (no cracks). Returns
    (vertices, faces, *attrs)."""
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces)
    below = v[:, 2] < 0
    side = below[f]  # [F,3]
    n_below = side.sum(axis=1)
    cross = (n_below == 1) | (n_below == 2)
    if not cross.any():
        return (v, f, *attrs)
    fc = f[cross]
    sc = side[cross]
    # the lone vertex: the one below when one is below, the one above when two are
    lone = np.where((n_below[cross] == 1)[:, None], sc, ~sc).argmax(axis=1)
    k = np.arange(len(fc))
    a, b, c = fc[k, lone], fc[k, (lone + 1) % 3], fc[k, (lone + 2) % 3]

    def crossing(i, j):
        lo, hi = np.minimum(i, j), np.maximum(i, j)
        t = v[lo, 2] / (v[lo, 2] - v[hi, 2])  # where z reaches 0 from the lower index
        return lo, hi, t

    n0 = len(v)
    lo_p, hi_p, tp = crossing(a, b)
    lo_q, hi_q, tq = crossing(a, c)
    lo = np.concatenate([lo_p, lo_q])
    hi = np.concatenate([hi_p, hi_q])
    t = np.concatenate([tp, tq])[:, None]
    new_v = v[lo] + t * (v[hi] - v[lo])
    new_v[:, 2] = 0.0
    p = n0 + k
    q = n0 + len(fc) + k
    new_f = np.concatenate([np.stack([a, p, q], 1), np.stack([p, b, c], 1),
                            np.stack([p, c, q], 1)])
    out_attrs = [np.concatenate([x, x[lo] + t * (x[hi] - x[lo])]) for x in
                 (np.asarray(x, dtype=float) for x in attrs)]
    return (np.concatenate([v, new_v]), np.concatenate([f[~cross], new_f]), *out_attrs)


@dataclass(frozen=True)
class Canvas:
    """The ideal-pinhole image the scene is rendered into: ``size`` (w, h), intrinsics ``K``;
    ``map_x``, ``map_y`` [H,W] float32 (the output image's size) the canvas pixel each output
    pixel shows, or None when the lens has no distortion (canvas = output)."""

    size: tuple[int, int]
    K: np.ndarray
    map_x: np.ndarray | None
    map_y: np.ndarray | None

    def to_output(self, canvas_image: np.ndarray, nearest: bool = False) -> np.ndarray:
        """A canvas image [h,w,...] -> the camera's distorted image."""
        if self.map_x is None:
            return canvas_image
        return cv2.remap(canvas_image, self.map_x, self.map_y,
                         cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR,
                         borderMode=cv2.BORDER_REPLICATE)


def canvas_for(camera: Camera) -> Canvas:
    """The canvas that covers every pixel of ``camera``'s (distorted) image."""
    if not np.any(camera.dist):
        return Canvas(camera.size, camera.K, None, None)
    w, h = camera.size
    u, v = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    ideal = camera.undistort_pixels(np.stack([u.ravel(), v.ravel()], axis=1))
    if not np.isfinite(ideal).all():
        raise VisionError(f"camera {camera.name!r}: its distortion cannot be undone over the "
                          "whole image; check the distortion coefficients")
    lo = np.floor(ideal.min(axis=0)) - 2
    hi = np.ceil(ideal.max(axis=0)) + 2
    cw, ch = (hi - lo + 1).astype(int)
    if cw > MAX_CANVAS_SCALE * w or ch > MAX_CANVAS_SCALE * h:
        raise VisionError(f"camera {camera.name!r}: its lens distortion is too strong to render "
                          f"(its ideal image would be {cw}x{ch} px for a {w}x{h} image)")
    K = camera.K.copy()
    K[0, 2] -= lo[0]
    K[1, 2] -= lo[1]
    map_x = (ideal[:, 0] - lo[0]).reshape(h, w).astype(np.float32)
    map_y = (ideal[:, 1] - lo[1]).reshape(h, w).astype(np.float32)
    return Canvas((int(cw), int(ch)), K, map_x, map_y)


def canvas_size(camera: Camera) -> tuple[int, int]:
    """The (w, h) px of :func:`canvas_for`'s canvas, estimated from the image's border alone
    (cheap at any size; a lens's ideal image is widest along the border), before allocating
    anything per pixel."""
    w, h = camera.size
    if not np.any(camera.dist):
        return (int(w), int(h))
    n = 64  # points per edge
    u, v = np.linspace(0, w - 1, n), np.linspace(0, h - 1, n)
    border = np.concatenate([np.stack([u, np.zeros(n)], 1), np.stack([u, np.full(n, h - 1)], 1),
                             np.stack([np.zeros(n), v], 1), np.stack([np.full(n, w - 1), v], 1)])
    ideal = camera.undistort_pixels(border)
    if not np.isfinite(ideal).all():
        raise VisionError(f"camera {camera.name!r}: its distortion cannot be undone over the "
                          "whole image; check the distortion coefficients")
    cw, ch = (np.ceil(ideal.max(axis=0)) - np.floor(ideal.min(axis=0)) + 5).astype(int)
    return (max(int(cw), int(w)), max(int(ch), int(h)))


@dataclass(frozen=True)
class WaterView:
    """Per canvas pixel: ``ray_norm [h,w]`` (distance along the ray per metre of depth z) and
    ``t_surface [h,w]`` (m along the ray to the water surface; 1e30 where it never gets there),
    and the shading constants."""

    ray_norm: np.ndarray
    t_surface: np.ndarray
    under_water: bool
    water_rgb: np.ndarray
    sky_rgb: np.ndarray
    surface_rgb: np.ndarray
    attenuation_m: float
    surface_opacity: float
    reflectance: float


def water_view(camera: Camera, canvas: Canvas, cfg: RenderConfig) -> WaterView:
    w, h = canvas.size
    u, v = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    Kinv = np.linalg.inv(canvas.K)
    xy1 = np.stack([u, v, np.ones_like(u)], axis=-1) @ Kinv.T  # z = 1 in the camera frame
    norm = np.linalg.norm(xy1, axis=-1)
    d = (xy1 @ camera.R) / norm[..., None]  # unit directions in the pool frame
    cz = camera.position_m[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -cz / d[..., 2]
    t = np.where(np.isfinite(t) & (t > 0), t, _NOTHING)  # finite: the kernel uses fastmath
    c = cfg.colors
    return WaterView(norm.astype(np.float32), t.astype(np.float32), bool(cz < 0),
                     np.array(c.water, np.float32), np.array(c.sky, np.float32),
                     np.array(c.surface_below, np.float32), cfg.water.attenuation_m,
                     cfg.water.surface_below_opacity, cfg.water.surface_reflectance)


#: exp(-x) tabulated for the water's fade: x = path / attenuation in [0, FADE_MAX] on
#: FADE_STEPS intervals, linearly interpolated (error < 1e-5; np.exp per pixel cost 13 ms of a
#: 1280x720 frame). Beyond FADE_MAX the light is gone (exp(-16) = 1e-7).
FADE_MAX, FADE_STEPS = 16.0, 4096
_FADE = np.exp(-np.linspace(0.0, FADE_MAX, FADE_STEPS + 1)).astype(np.float32)


def shade(raw_rgb: np.ndarray, raw_depth: np.ndarray, view: WaterView, znear: float,
          zfar: float) -> tuple[np.ndarray, np.ndarray]:
    """The GL framebuffer as read (``raw_rgb [h,w,3]`` uint8 RGB, ``raw_depth [h,w]`` float32
    0..1, bottom row first) -> (image [h,w,3] uint8 BGR with the water applied, depth [h,w]
    float32 m along the optical axis, 0 where nothing was hit), top row first."""
    h, w = raw_depth.shape
    out = np.empty((h, w, 3), np.uint8)
    depth = np.empty((h, w), np.float32)
    _shade(raw_rgb, raw_depth, np.float32(znear), np.float32(zfar), view.ray_norm,
           view.t_surface, view.under_water, view.water_rgb, view.sky_rgb, view.surface_rgb,
           np.float32(1.0 / view.attenuation_m), np.float32(view.surface_opacity),
           np.float32(view.reflectance), _FADE, np.float32(FADE_STEPS / FADE_MAX), out, depth)
    return out, depth


@numba.njit(cache=True, nogil=True, parallel=True, fastmath=True)
def _shade(rgb, raw_depth, n, f, ray_norm, t_surf, under_water, water, sky, surface, inv_att,
           opacity, reflect, fade, fade_scale, out, depth):
    h, w = raw_depth.shape
    one = np.float32(1.0)
    for i in numba.prange(h):
        src = h - 1 - i  # OpenGL's rows run bottom to top
        for j in range(w):
            d = raw_depth[src, j]
            # the depth buffer's value -> distance along the optical axis (perspective
            # projection with near n and far f); 1 is the cleared value: nothing there
            if d >= one:
                z = np.float32(0.0)
                dist = _NOTHING
            else:
                z = np.float32(2.0) * n * f / (f + n - (np.float32(2.0) * d - one) * (f - n))
                dist = z * ray_norm[i, j]  # along the ray to what was hit
            depth[i, j] = z
            hit = z > 0
            ts = t_surf[i, j]
            through = ts < dist  # the ray meets the surface before what it hits
            if under_water:
                path = ts if through else dist
            else:
                path = dist - ts if through else np.float32(0.0)
            x = path * inv_att * fade_scale  # the fade, from the table
            if x >= fade.size - 1:
                a = np.float32(0.0)
            else:
                m = int(x)
                a = fade[m] + (x - m) * (fade[m + 1] - fade[m])
            for k in range(3):
                c = np.float32(rgb[src, j, k])
                if under_water:
                    if through:  # what lies above, blurred by the surface
                        c = surface[k] if not hit else opacity * surface[k] + (one - opacity) * c
                    val = a * c + (one - a) * water[k]
                elif through:  # the water's fade, and a little sky reflected
                    val = (one - reflect) * (a * c + (one - a) * water[k]) + reflect * sky[k]
                else:
                    val = c if hit else sky[k]
                out[i, j, 2 - k] = np.uint8(min(np.float32(255.0),
                                                max(np.float32(0.0), val + np.float32(0.5))))
