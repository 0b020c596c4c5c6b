"""Frames of the pool and the swimmer through a Camera, with depth and keypoint truth.

One :class:`Renderer` per camera and swim: the pool's meshes are built once (refracted once
for an air camera), the swimmer's boxes every frame (posed, then refracted per vertex). The
GL camera is the Camera's ideal pinhole on the lens' canvas (:mod:`.optics`): pyrender's
``IntrinsicsCamera`` with OpenCV's ``K``, its pose the inverse of the Camera's, with the y and
z axes flipped (OpenGL cameras look down -z with y up; OpenCV's down +z with y down).

Truth per frame: each keypoint's pixel from :meth:`Camera.project` (distortion and refraction
included) and whether it is visible: inside the image, in front of the lens, not seen through
the surface from below (an underwater camera sees the world above as a bright blur), and not
hidden: nothing lies more than the palette's ``pull_m`` in front of it along its ray (keypoints
sit inside the body, at joint centres). Markers are spheres drawn ``pull_m`` toward the lens
along that ray, so a marker shows, centred on its pixel, when its keypoint is visible (unless a
surface lies within the sphere's own radius in front of it: then it shows in part).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from vision.camera import Camera
from vision.errors import VisionError
from vision.keypoints import skeleton
from vision.markers import load_palette
from vision.pool import PoolConfig
from vision.render import optics
from vision.render.config import RenderConfig
from vision.render.gl import (
    gl_camera_pose,
    intrinsics_camera,
    max_size_px,
    offscreen_renderer,
    pyrender,
)
from vision.render.motion import Motion, box_surface
from vision.render.scene import pool_meshes

log = logging.getLogger(__name__)

#: pyrender's FLAT mode draws each vertex's colour as it is (no lighting, no gamma): the
#: lighting is computed here per vertex (:func:`lit_colours`), and markers show their palette
#: colour exactly. Its lit shader costs four times as much on llvmpipe (208 against 49 ms for a
#: 1280x720 pool frame).
#: Beyond pull_m and a marker's radius, how much nearer than its keypoint a surface may be
#: before the keypoint counts as hidden (m): the depth buffer's resolution, and the sphere's
#: facets.
VISIBILITY_MARGIN_M = 0.025
ZFAR_M = 200.0  # the GL far plane: beyond any pool
#: Memory one frame takes per canvas pixel (bytes): the framebuffer as read, the shading pass,
#: the water view's per-pixel rays, the output image and depth, the lens remap. Measured
#: (peak RSS, both sample cameras, markers, no multisampling): 2560x1440 and 3840x2160 differ by
#: 90 bytes per added pixel, over ~110 MB of fixed cost. Each multisample adds a colour and a
#: depth sample (4 + 4 bytes).
BYTES_PER_CANVAS_PX = 90
BYTES_PER_SAMPLE_PX = 8


def check_size(size: tuple[int, int] | None, camera: Camera | None = None,
               cfg: RenderConfig | None = None, *, samples: int | None = None
               ) -> tuple[int, int]:
    """Check, before anything is allocated or simulated, that frames of ``size`` (w, h) px
    (default: the camera's own) can be rendered: through ``camera`` (its lens may need a larger
    canvas), within ``cfg.memory_budget_mb`` (default: the shipped render.yaml) with
    ``samples`` per pixel (default ``cfg.multisample``), and within this OpenGL's largest
    framebuffer (:func:`vision.render.gl.max_size_px`, queried once per process). Returns the
    size; raises :class:`VisionError` naming the limit."""
    if size is None:
        if camera is None:
            raise VisionError("check_size needs a size or a camera")
        size = camera.size
    try:
        w, h = (int(v) for v in size)
    except (TypeError, ValueError):
        raise VisionError(f"an image size is (width, height) in px, got {size!r}") from None
    if w < 1 or h < 1:
        raise VisionError(f"cannot render {w}x{h} px: width and height must be at least 1 px")
    if cfg is None:
        from vision.render.config import load_render_config

        cfg = load_render_config()
    samples = cfg.multisample if samples is None else int(samples)
    through = ""
    cw, ch = w, h
    if camera is not None:
        through = f" through camera {camera.name!r}"
        cw, ch = optics.canvas_size(optics.scaled_camera(camera, (w, h)))
    need = cw * ch * (BYTES_PER_CANVAS_PX + BYTES_PER_SAMPLE_PX * samples)
    budget = cfg.memory_budget_mb * 2**20
    if need > budget:
        scale = np.sqrt(budget / need)
        sw, sh = max(2, int(w * scale) // 2 * 2), max(2, int(h * scale) // 2 * 2)
        canvas = "its" if (cw, ch) == (w, h) else "the lens's"
        raise VisionError(
            f"cannot render {w}x{h} px{through}: a frame would take about {need / 2**30:.1f} GB "
            f"of memory ({BYTES_PER_CANVAS_PX + BYTES_PER_SAMPLE_PX * samples} bytes per pixel "
            f"of {canvas} {cw}x{ch} px canvas), over the budget of "
            f"{cfg.memory_budget_mb} MB (memory_budget_mb in render.yaml); choose a smaller "
            f"size, at most about {sw}x{sh} at this aspect, or raise the budget")
    limit = max_size_px()
    if max(cw, ch) > limit:
        scale = min(limit / cw, limit / ch)
        sw, sh = int(w * scale) // 2 * 2, int(h * scale) // 2 * 2
        lens = "" if (cw, ch) == (w, h) else f" (its lens needs a {cw}x{ch} px canvas)"
        raise VisionError(
            f"cannot render {w}x{h} px{through}{lens}: OpenGL here draws at most {limit} px on "
            f"a side (GL_MAX_RENDERBUFFER_SIZE, GL_MAX_VIEWPORT_DIMS); choose a size within "
            f"{sw}x{sh}")
    return (w, h)


@dataclass(frozen=True)
class RenderedFrame:
    """One frame: ``image`` [H,W,3] uint8 BGR; ``depth_m`` [H,W] float32 distance along the
    optical axis to what each pixel shows (0: nothing; for an air camera, underwater depths are
    along the bent ray); ``keypoints_px`` [18,2] px (NaN behind the lens), ``visible`` [18]."""

    t_s: float
    image: np.ndarray
    depth_m: np.ndarray
    keypoints_px: np.ndarray
    visible: np.ndarray


def lit_colours(rgb, normals: np.ndarray, cfg: RenderConfig) -> np.ndarray:
    """[V,4] RGBA 0..1 per vertex: ``rgb`` (0-255) lit by the config's light through the
    vertex ``normals [V,3]`` (both sides of a surface lit alike: pool planes are seen from
    inside, box faces from outside)."""
    e = np.deg2rad(cfg.light.elevation_deg)
    to_light = np.array([0.0, -np.cos(e), np.sin(e)])
    a = cfg.light.ambient
    k = a + (1 - a) * np.abs(np.asarray(normals, dtype=float) @ to_light)
    out = np.ones((len(k), 4))
    out[:, :3] = np.clip(k[:, None] * np.asarray(rgb, dtype=float) / 255.0, 0, 1)
    return out.astype(np.float32)


def near_plane_m(camera: Camera, pool: PoolConfig, default_m: float = 0.05) -> float:
    """The GL near plane: ``default_m``, or for a camera behind a pool wall (an underwater
    window) just beyond the wall where the image's corner rays cross it, so the wall is cut
    away where the camera looks through it (the window)."""
    c = camera.position_m
    L, W = pool.length_m, pool.width_m
    walls = [(0, 0.0, c[0] < 0), (0, L, c[0] > L), (1, -W / 2, c[1] < -W / 2),
             (1, W / 2, c[1] > W / 2)]
    behind = [(axis, at) for axis, at, is_behind in walls if is_behind]
    if not behind or camera.medium == "air":  # in air it looks over the walls from the deck
        return default_m
    w, h = camera.size
    corners = np.array([[0, 0], [w - 1, 0], [0, h - 1], [w - 1, h - 1], [w / 2, h / 2]], float)
    _, d = camera.rays(corners)
    axis_dir = camera.R[2]  # the optical axis in the pool frame
    near = default_m
    for axis, at in behind:
        with np.errstate(divide="ignore"):
            t = (at - c[axis]) / d[:, axis]
        if not (np.all(t > 0) and np.all(np.isfinite(t))):
            raise VisionError(f"camera {camera.name!r} stands behind a pool wall but does not "
                              "look through it; place it in the pool or facing the wall")
        near = max(near, float(np.max(t * (d @ axis_dir))) + 0.02)
    if near > 1.0:
        raise VisionError(f"camera {camera.name!r} is {near:.2f} m behind the pool wall it "
                          "looks through (along its corner rays); an underwater window camera "
                          "sits within a metre of the glass")
    return near


def _box_colour(name: str, cfg: RenderConfig) -> tuple[int, int, int]:
    if name == "head":
        return cfg.colors.cap
    if name == "pelvis":
        return cfg.colors.suit
    return cfg.colors.skin


class Renderer:
    """Render ``motion`` in ``pool`` through ``camera`` at ``size`` (w, h) px (default the
    camera's). ``markers``: a palette (:class:`vision.markers.MarkerPalette`) to draw
    coloured markers at the 18 keypoints, or None; its ``pull_m`` sets the visibility test even
    without markers (0.15 m when there is none)."""

    def __init__(self, camera: Camera, motion: Motion, pool: PoolConfig, cfg: RenderConfig,
                 size: tuple[int, int] | None = None, markers=None):
        self.camera = optics.scaled_camera(camera, size)
        self.motion, self.pool, self.cfg = motion, pool, cfg
        # pull_m and radius_m (the truth's visibility test) from the palette drawn, else the
        # sample palette's (sample_configs/markers.yaml, their one source)
        sizes = markers if markers is not None else load_palette()
        self.pull_m, self.radius_m = float(sizes.pull_m), float(sizes.radius_m)
        names = skeleton()
        missing = [n for n in names if n not in motion.keypoint_names]
        if missing:
            raise VisionError(f"the motion has no keypoints {', '.join(missing)}; a strokelab "
                              f"trajectory records all 18 skeleton names")
        self._kp_index = np.array([motion.keypoint_names.index(n) for n in names])
        if self.camera.medium == "air":
            self.camera._eye_above_water()  # a clear error for an air camera under water
        elif self.camera.position_m[2] >= 0:
            raise VisionError(f"camera {self.camera.name!r} is in water but its centre is at "
                              f"z = {self.camera.position_m[2]:.3f} m, above the surface: set "
                              "medium = \"air\" or fix its pose")
        self._znear = near_plane_m(self.camera, pool)  # checked before any EGL context exists
        check_size(None, self.camera, cfg)  # before anything is allocated per pixel
        self.canvas = optics.canvas_for(self.camera)
        self.water = optics.water_view(self.camera, self.canvas, cfg)
        self._pr = pyrender()
        self._gl = offscreen_renderer(*self.canvas.size, raw=True, samples=cfg.multisample)
        self._scene = self._build_scene()
        # What moves is drawn as one primitive a frame (pyrender's per-primitive overhead in
        # Python is ~0.7 ms): every box's cells, then every marker's sphere.
        templates = [box_surface(h, cfg.refraction_cell_m) for h in motion.box_half_size]
        self._box_verts = [t[0] for t in templates]
        self._box_normals = [t[2] for t in templates]
        self._box_rgb = np.concatenate([np.broadcast_to(_box_colour(n, cfg), (len(t[0]), 3))
                                        for n, t in zip(motion.box_names, templates,
                                                        strict=True)])
        starts = np.cumsum([0] + [len(t[0]) for t in templates])
        self._box_faces = np.concatenate([t[1] + s for t, s in zip(templates, starts,
                                                                   strict=False)])
        self._sphere = None
        if markers is not None:  # 18 spheres, their faces counted from the first one's start
            sv, sf, _ = _icosphere(float(markers.radius_m))
            self._sphere = sv
            self._marker_faces = np.concatenate([sf + k * len(sv) for k in range(len(names))])
            rgb = np.repeat(np.array([markers.colors_rgb[n] for n in names], float) / 255.0,
                            len(sv), axis=0)
            self._marker_rgba = np.concatenate([rgb, np.ones((len(rgb), 1))], axis=1).astype(
                np.float32)
        self._material = self._white()
        self._moving_node = None

    def close(self) -> None:
        if self._gl is not None:
            self._gl.delete()
            self._gl = None

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- scene ---------------------------------------------------------------------------

    def _white(self):
        return self._pr.MetallicRoughnessMaterial(baseColorFactor=[1.0, 1.0, 1.0, 1.0],
                                                  doubleSided=True)

    def _build_scene(self):
        pr = self._pr
        scene = pr.Scene(bg_color=[0.0, 0.0, 0.0, 1.0])
        parts = pool_meshes(self.pool, self.cfg)
        starts = np.cumsum([0] + [len(p.vertices) for p in parts])
        verts, faces, colours = self._refracted(
            np.concatenate([p.vertices for p in parts]),
            np.concatenate([p.faces + s for p, s in zip(parts, starts, strict=False)]),
            np.concatenate([lit_colours(p.rgb, p.normals, self.cfg) for p in parts]))
        scene.add(pr.Mesh([pr.Primitive(positions=verts, indices=faces, color_0=colours,
                                        material=self._white())]))
        scene.add(intrinsics_camera(self.canvas.K, self._znear, ZFAR_M),
                  pose=gl_camera_pose(self.camera.R, self.camera.position_m))
        return scene

    def _refracted(self, vertices: np.ndarray, faces: np.ndarray, colours: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Triangles as the straight-ray pinhole must draw them: for an air camera cut at the
        surface (:func:`optics.split_at_surface`) and moved to their apparent positions.
        float32 vertices, uint32 faces, float32 RGBA colours."""
        if self.camera.medium == "air":
            vertices, faces, colours = optics.split_at_surface(vertices, faces, colours)
            vertices = optics.apparent_points(self.camera, vertices)
        return (np.asarray(vertices, np.float32), np.asarray(faces, np.uint32),
                np.asarray(colours, np.float32))

    def _pose_moving(self, pose, marker_centres: np.ndarray | None) -> None:
        """The swimmer's boxes at ``pose`` and the markers at ``marker_centres [18,3]`` (pool
        frame, already where the straight-ray pinhole must draw them) as one primitive."""
        verts = np.concatenate([v @ pose.rot[b].T + pose.pos[b]
                                for b, v in enumerate(self._box_verts)])
        normals = np.concatenate([n @ pose.rot[b].T for b, n in enumerate(self._box_normals)])
        positions, faces, colours = self._refracted(
            verts, self._box_faces, lit_colours(self._box_rgb, normals, self.cfg))
        if self._sphere is not None:  # the markers: placed already, not cut
            faces = np.concatenate([faces, (self._marker_faces + len(positions)).astype(
                np.uint32)])
            positions = np.concatenate([positions, (self._sphere[None] + marker_centres[:, None])
                                        .reshape(-1, 3).astype(np.float32)])
            colours = np.concatenate([colours, self._marker_rgba])
        prim = self._pr.Primitive(positions=positions, indices=faces, color_0=colours,
                                  material=self._material)
        if self._moving_node is not None:
            self._scene.remove_node(self._moving_node)
        self._moving_node = self._scene.add(self._pr.Mesh([prim]))

    # --- frames --------------------------------------------------------------------------

    def keypoints_at(self, t_s: float) -> np.ndarray:
        """[18,3] pool-frame keypoints (m) in skeleton order at ``t_s``."""
        return self.motion.at(t_s).keypoints[self._kp_index]

    def render(self, t_s: float) -> RenderedFrame:
        """The frame at ``t_s`` s of the motion."""
        if self._gl is None:
            raise VisionError("this Renderer is closed")
        pose = self.motion.at(t_s)
        kp = pose.keypoints[self._kp_index]
        cam = self.camera
        apparent = optics.apparent_points(cam, kp)
        eye = cam.position_m
        to_kp = apparent - eye
        dist = np.linalg.norm(to_kp, axis=1)
        pulled = eye + to_kp * (1 - self.pull_m / np.maximum(dist, 1e-9))[:, None]
        self._pose_moving(pose, pulled)
        raw_rgb, raw_depth = self._gl.render(self._scene, flags=self._pr.RenderFlags.FLAT)
        shaded, depth = optics.shade(raw_rgb, raw_depth, self.water, self._znear, ZFAR_M)
        px = cam.project(kp)
        visible = self._visible(kp, px, apparent, dist, depth)
        return RenderedFrame(float(t_s), self.canvas.to_output(shaded),
                             self.canvas.to_output(depth, nearest=True), px, visible)

    def _visible(self, kp: np.ndarray, px: np.ndarray, apparent: np.ndarray, dist: np.ndarray,
                 depth: np.ndarray) -> np.ndarray:
        """[18] bool from the keypoints ``kp [18,3]``, their pixels ``px [18,2]``, apparent
        positions, distances from the lens (m) and the canvas depth [h,w] (m)."""
        cam = self.camera
        ok = cam.in_frame(px)
        if cam.medium == "water":
            ok &= kp[:, 2] < 0  # above the surface: seen (refracted, blurred) through it
        xyz = cam.to_camera(apparent)
        z = xyz[:, 2]
        ok &= z > 0
        K = self.canvas.K
        with np.errstate(invalid="ignore", divide="ignore"):
            cu = K[0, 0] * xyz[:, 0] / z + K[0, 2]
            cv = K[1, 1] * xyz[:, 1] / z + K[1, 2]
        h, w = depth.shape
        reach = self.pull_m + self.radius_m + VISIBILITY_MARGIN_M
        for k in np.flatnonzero(ok):
            i, j = int(np.rint(cv[k])), int(np.rint(cu[k]))
            if not (0 <= i < h and 0 <= j < w):
                ok[k] = False
                continue
            # Hidden when what the pixel shows lies more than pull_m (+ a marker's radius and
            # a margin) in front of the keypoint along its ray; depth z scales with distance
            # along the ray, so compare z against z_k (1 - reach / distance_k).
            d = depth[i, j]
            ok[k] = d == 0 or d >= z[k] * (1 - reach / max(dist[k], 1e-9))
        return ok


def _icosphere(radius: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A sphere mesh: (vertices [V,3] m, faces [F,3], normals [V,3])."""
    import trimesh

    s = trimesh.creation.icosphere(subdivisions=2, radius=radius)
    v = np.asarray(s.vertices, dtype=np.float32)
    return v, np.asarray(s.faces, dtype=np.uint32), v / np.linalg.norm(v, axis=1,
                                                                      keepdims=True)
