"""Synthetic calibration views: a printed board rendered through a Camera at known poses.

The board's printed sheet (ChArUco: OpenCV's ``generateImage``; checkerboard: black and white
squares, the top-left one black) with a white margin of one square is a texture on a flat quad
in pyrender, seen through the camera's ideal pinhole on the lens' canvas
(:func:`vision.render.optics.canvas_for`) and remapped to the distorted image afterwards, so
the views show the board exactly as the Camera's model (``cv2.projectPoints``) maps it.

Frames and conventions:

- **Board frame**: the :class:`~vision.calibration.board.Board`'s object-point frame (metres,
  z = 0 on the board, x along the columns, y down the rows as printed; origin at the board's
  top-left corner for ChArUco, at the first inner corner for a checkerboard). The quad's
  vertices are the sheet's corners in that frame, and its texture coordinates put each texel
  where the board file says it is: a square edge at texture pixel edge ``k * PX_PER_SQUARE``.
- **Poses**: board -> camera, OpenCV convention (``X_cam = R(rvec) X_board + tvec``, z along
  the optical axis). Rendering uses the camera with an identity pose; the Camera's own pose
  (pool frame) and medium play no part: the board is in front of the lens, in its medium.
- **Texture**: ``PX_PER_SQUARE`` texels per square, sampled with trilinear mip-mapping and
  16x anisotropic filtering (minification: a slanted board stays sharp along the slant) and
  bilinear interpolation (magnification), clamped at the sheet's edge; the sheet's outline
  is anti-aliased by 4x multisampling. pyrender flips a texture's rows on
  upload, so the printed image's top row is texture v = 1.
- **Background**: plain mid grey; the sheet is lit by a gentle linear gradient (85-100 % of
  white across the sheet, different per view), drawn in pyrender's FLAT mode (no other
  lighting, no gamma).

Output: ``view_000.png``... (grey images as 3-channel 8-bit BGR PNG, the camera's size) and
``poses.json`` (each view's file name and board -> camera ``rvec``, ``tvec``; the camera's
intrinsics and the board file), each file written atomically; ``poses.json`` comes last, so a
folder without it holds an unfinished run.
"""

from __future__ import annotations

import json
import logging
import math
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import cv2
import numpy as np

from common.files import atomic_path, atomic_write_text
from vision.calibration.board import Board
from vision.calibration.frames import IMAGE_SUFFIXES
from vision.camera import Camera
from vision.errors import VisionError
from vision.render import optics
from vision.render.gl import gl_camera_pose, intrinsics_camera, offscreen_renderer, pyrender
from vision.render.renderer import check_size

log = logging.getLogger(__name__)

POSES_FILE = "poses.json"
POSES_FORMAT = "strokelab-board-views/1"
PX_PER_SQUARE = 128  # texels per board square (a board fills up to ~130 px per square)
MARGIN_SQUARES = 1  # white margin around the printed board, in squares
BACKGROUND = 128  # grey level of the background (0-255)
MULTISAMPLE = 4  # samples per pixel: anti-aliases the sheet's outline
ANISOTROPY = 16.0  # texture samples along a slant (where the GL offers them)
# GL 4.6 / EXT_texture_filter_anisotropic enums (PyOpenGL 3.1.0, which pyrender pins, has
# only the extension module's names for them)
_GL_TEXTURE_MAX_ANISOTROPY, _GL_MAX_TEXTURE_MAX_ANISOTROPY = 0x84FE, 0x84FF
WIDTH_FRACTION = (0.2, 0.6)  # of the image width the board's squares fill (frontal)
MAX_TILT_DEG = 40.0  # about the board's x and y axes
MAX_ROLL_DEG = 20.0  # about its normal
MAX_OBLIQUITY_DEG = 50.0  # between the board's normal and the line of sight to its centre
CORNER_WIDTH_FRACTION, CORNER_ROLL_DEG = (0.2, 0.35), 5.0  # views in the image's corners
EDGE_MARGIN = 0.01  # of the image width: the sheet keeps at least this far from the edges
SHADE_RANGE = (0.85, 1.0)  # the sheet's brightness varies linearly between these
_ATTEMPTS = 200  # pose draws per view before giving up
_OUTLINE_STEPS = 16  # points per sheet edge checked against the image (edges bend)


@dataclass(frozen=True)
class BoardView:
    """One rendered view: ``path`` (the PNG written) and the board's true pose, board ->
    camera: ``rvec [3]`` (Rodrigues, rad) and ``tvec [3]`` (m)."""

    path: Path
    rvec: np.ndarray
    tvec: np.ndarray

    @property
    def file(self) -> str:
        """The image's file name (within the output folder)."""
        return self.path.name


@dataclass(frozen=True)
class _Sheet:
    """The printed sheet: its extent in the board frame, ``lo [2]`` .. ``hi [2]`` (m; lo the
    top-left corner as printed), the width of the board's squares (m, the margin excluded),
    and its ``image [h,w,3]`` uint8 RGB (None when only the geometry is needed)."""

    lo: np.ndarray
    hi: np.ndarray
    board_width_m: float
    image: np.ndarray | None = None

    @property
    def corners(self) -> np.ndarray:
        """[4,3] the sheet's corners in the board frame (m): top-left, top-right,
        bottom-right, bottom-left as printed."""
        (x0, y0), (x1, y1) = self.lo, self.hi
        return np.array([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]], float)

    @property
    def outline(self) -> np.ndarray:
        """[4 * steps, 3] points along the sheet's edges (m, board frame)."""
        c = self.corners
        s = np.linspace(0.0, 1.0, _OUTLINE_STEPS, endpoint=False)[:, None]
        return np.concatenate([c[i] + s * (c[(i + 1) % 4] - c[i]) for i in range(4)])

    @property
    def centre(self) -> np.ndarray:
        return np.array([*(self.lo + self.hi) / 2, 0.0])


def _sheet_geometry(board: Board) -> _Sheet:
    """The printed sheet's extent in the board frame, without its image."""
    c = board.config
    sq, m = c.square_size_m, MARGIN_SQUARES
    # ChArUco's origin is the board's top-left corner; a checkerboard's its first inner corner
    lo = np.full(2, -(m if c.type == "charuco" else m + 1) * sq)
    hi = lo + np.array([c.columns + 2 * m, c.rows + 2 * m]) * sq
    return _Sheet(lo, hi, c.columns * sq)


def _board_sheet(board: Board, px_per_square: int = PX_PER_SQUARE) -> _Sheet:
    """The board as printed: squares of ``px_per_square`` px, a white margin of
    ``MARGIN_SQUARES`` squares; square edges fall on pixel edges ``k * px_per_square``."""
    c = board.config
    px, m = int(px_per_square), MARGIN_SQUARES
    size = ((c.columns + 2 * m) * px, (c.rows + 2 * m) * px)  # (w, h)
    if c.type == "charuco":
        grey = board.charuco.generateImage(size, marginSize=m * px)
    else:
        rows, cols = np.mgrid[0:c.rows * px, 0:c.columns * px] // px
        grey = np.full((size[1], size[0]), 255, np.uint8)
        grey[m * px:-m * px, m * px:-m * px] = np.where((rows + cols) % 2 == 0, 0, 255)
    if grey.shape != (size[1], size[0]):
        raise VisionError(f"{board.source}: OpenCV drew the board at {grey.shape[1]}x"
                          f"{grey.shape[0]} px, expected {size[0]}x{size[1]}")
    rgb = np.ascontiguousarray(np.repeat(grey[..., None], 3, axis=2))
    return replace(_sheet_geometry(board), image=rgb)


def _rotation(tilt_x_deg: float, tilt_y_deg: float, roll_deg: float) -> np.ndarray:
    """[3,3] board -> camera rotation: rolled about the board's normal, then tilted about the
    camera's x and y axes, from the board facing the camera (R = I: board x right, y down)."""
    ax, ay, az = np.radians([tilt_x_deg, tilt_y_deg, roll_deg])
    rx = cv2.Rodrigues(np.array([ax, 0.0, 0.0]))[0]
    ry = cv2.Rodrigues(np.array([0.0, ay, 0.0]))[0]
    rz = cv2.Rodrigues(np.array([0.0, 0.0, az]))[0]
    return rx @ ry @ rz


_GRID = np.array([(u, v) for v in (0.0, 0.5, 1.0) for u in (0.0, 0.5, 1.0)])
_TILT_SIGNS = np.array([(1, 1), (-1, 1), (1, -1), (-1, -1)], float)


def _anchor(i: int, seed: int, rng: np.random.Generator) -> np.ndarray:
    """[2] where view ``i``'s sheet sits, as fractions of the room left around it (0: touching
    the left/top edge, 1: the right/bottom): the cells of a 3x3 grid (the image's corners
    included) in shuffled rounds of nine views, jittered off the edges' middles."""
    order = np.random.default_rng([seed, 0, i // len(_GRID)]).permutation(len(_GRID))
    a = _GRID[order[i % len(_GRID)]]
    return a + np.where(a == 0.5, rng.uniform(-0.25, 0.25, 2), 0.0)


def _tilt(i: int, rng: np.random.Generator) -> np.ndarray:
    """[2] view ``i``'s tilts about x and y (deg): magnitudes 25-100 % of the maximum, the
    four sign combinations in turn (so the focal length is seen from every side)."""
    return rng.uniform(0.25, 1.0, 2) * MAX_TILT_DEG * _TILT_SIGNS[i % len(_TILT_SIGNS)]


def _facing(camera: Camera, anchor: np.ndarray) -> np.ndarray:
    """[3,3] the rotation that turns the optical axis toward the line of sight to about where
    a sheet at ``anchor`` (fractions, as for :func:`_place`) sits in the image."""
    px = (0.1 + 0.8 * np.asarray(anchor, float)) * np.array(camera.size)
    d = np.append(camera.undistort_pixels(px, normalized=True)[0], 1.0)
    d /= np.linalg.norm(d)
    axis = np.cross([0.0, 0.0, 1.0], d)
    s = np.linalg.norm(axis)
    if s < 1e-12:
        return np.eye(3)
    return cv2.Rodrigues(axis / s * math.atan2(s, d[2]))[0]


def _obliquity_deg(R: np.ndarray, centre: np.ndarray) -> float:
    """The angle (deg) between the board's normal (``R``'s z axis) and the line of sight to
    its ``centre [3]`` (m, camera frame): 0 seen square on."""
    cos = abs(float(R[:, 2] @ centre)) / float(np.linalg.norm(centre))
    return math.degrees(math.acos(min(1.0, cos)))


def _place(sheet: _Sheet, camera: Camera, canvas: optics.Canvas, R: np.ndarray,
           width_fraction: float, anchor: np.ndarray) -> np.ndarray | None:
    """tvec [3] (m) putting the sheet, rotated by ``R``, so its board fills about
    ``width_fraction`` of the image width and its outline's bounding box sits at ``anchor``
    (fractions of the free room) inside the image; None when it does not fit."""
    w, h = camera.size
    K = camera.K
    z = K[0, 0] * sheet.board_width_m / (width_fraction * w)
    outline = sheet.outline @ R.T
    margin = EDGE_MARGIN * w
    t = z * np.linalg.solve(K, [w / 2, h / 2, 1.0]) - R @ sheet.centre
    for _ in range(8):
        cam_pts = outline + t
        if (cam_pts[:, 2] <= 1e-3).any():
            return None
        px = camera.project_direct(cam_pts)
        lo, hi = px.min(axis=0), px.max(axis=0)
        room = np.array([w, h]) - 2 * margin - (hi - lo)
        if (room < 0).any():
            return None
        shift = margin + anchor * room - lo  # px the bounding box must move
        if np.abs(shift).max() < 0.5:
            break
        t = t + np.array([*(shift * t[2] / K[[0, 1], [0, 1]]), 0.0])
    cam_pts = outline + t
    px = camera.project_direct(cam_pts)
    ideal = cam_pts[:, :2] / cam_pts[:, 2:] @ canvas.K[:2, :2].T + canvas.K[:2, 2]
    inside = ((px >= margin * 0.5) & (px <= np.array([w, h]) - 1 - margin * 0.5)).all()
    on_canvas = ((ideal >= 0) & (ideal <= np.array(canvas.size) - 1)).all()
    return t if inside and on_canvas else None


def board_poses(board: Board, camera: Camera, views: int, seed: int = 0
                ) -> list[tuple[np.ndarray, np.ndarray]]:
    """``views`` board -> camera poses (rvec [3] rad, tvec [3] m), varied and reproducible
    from ``seed``: the board's squares fill 20-60 % of the image width, tilted up to
    ``MAX_TILT_DEG`` about both axes and rolled up to ``MAX_ROLL_DEG`` (seen at most
    ``MAX_OBLIQUITY_DEG`` off square: detectors lose steeper boards), the whole sheet inside
    the image, placed over a 3x3 grid of the image that includes its corners (there, boards
    of 20-35 % rolled up to 5 deg, whose corners reach furthest into the image's).
    ``camera``'s pose is not used. View ``i``'s pose depends on ``seed`` and ``i`` only, not on
    ``views``."""
    _check_inputs(board, camera, views, seed)
    cam = camera.with_pose(np.zeros(3), np.zeros(3))
    return _poses(board, cam, optics.canvas_for(cam), int(views), int(seed))


def _poses(board: Board, camera: Camera, canvas: optics.Canvas, views: int, seed: int
           ) -> list[tuple[np.ndarray, np.ndarray]]:
    sheet = _sheet_geometry(board)
    half = _ATTEMPTS // 2
    poses = []
    for i in range(views):
        rng = np.random.default_rng([seed, 1, i])  # view i's pose does not depend on `views`
        anchor, tilt = _anchor(i, seed, rng), _tilt(i, rng)
        corner = bool(np.isin(anchor, (0.0, 1.0)).all())
        # in the image's corners, small boards barely rolled: their corners reach furthest
        max_roll = CORNER_ROLL_DEG if corner else MAX_ROLL_DEG
        f_lo, f_hi = CORNER_WIDTH_FRACTION if corner else WIDTH_FRACTION
        for attempt in range(_ATTEMPTS):
            # tilts, then sizes give way if needed; then (wide lenses, whose corners are seen
            # obliquely) the tilts are taken from facing the lens rather than the image plane
            shrink = 1.0 - 0.7 * (attempt % half) / half
            tx, ty = tilt * shrink
            R = _rotation(tx, ty, rng.uniform(-max_roll, max_roll) * shrink)
            if attempt >= half:
                R = _facing(camera, anchor) @ R
            frac = rng.uniform(f_lo, f_lo + (f_hi - f_lo) * shrink)
            t = _place(sheet, camera, canvas, R, frac, anchor)
            if t is not None and _obliquity_deg(R, R @ sheet.centre + t) <= MAX_OBLIQUITY_DEG:
                poses.append((cv2.Rodrigues(R)[0].ravel(), t))
                break
        else:
            raise VisionError(f"cannot fit the board ({board.describe()}) inside the "
                              f"{camera.size[0]}x{camera.size[1]} image of camera "
                              f"{camera.name!r} at 20-60 % of its width; check the camera's "
                              "intrinsics and the board's size")
    return poses


def _check_inputs(board: Board, camera: Camera, views: int, seed: int) -> None:
    if not isinstance(board, Board):
        raise VisionError(f"expected a calibration Board (vision.calibration.load_board), "
                          f"got {type(board).__name__}")
    K = getattr(camera, "K", None)
    if not isinstance(camera, Camera) or K is None:
        raise VisionError("rendering board views needs a camera with intrinsics (a "
                          "calibration.toml camera with size and matrix), got "
                          f"{type(camera).__name__}")
    if isinstance(views, bool) or not isinstance(views, int | np.integer) or views < 1:
        raise VisionError(f"the number of views must be a whole number of at least 1, "
                          f"got {views!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise VisionError(f"the seed must be a whole number of at least 0, got {seed!r}")


def _prepare_folder(out_dir: Path) -> None:
    """Create ``out_dir`` and check that files can be written in it."""
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out_dir, prefix=".strokelab-probe."):
            pass
    except FileExistsError:
        raise VisionError(f"{out_dir}: exists and is not a folder; give a folder for the "
                          "views") from None
    except OSError as e:
        raise VisionError(f"{out_dir}: cannot write the views there "
                          f"({e.strerror or e})") from None


def _earlier_views(out_dir: Path) -> set[str] | None:
    """The views an earlier run listed in ``out_dir``'s ``poses.json`` (None: no such file);
    a ``poses.json`` of anything else is refused rather than overwritten."""
    previous = out_dir / POSES_FILE
    if not previous.exists():
        return None
    try:
        data = json.loads(previous.read_text(encoding="utf-8"))
        if data.get("format") != POSES_FORMAT:
            raise ValueError(data.get("format"))
        return {Path(v["file"]).name for v in data["views"]}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        raise VisionError(f"{previous}: exists and is not the poses file of earlier rendered "
                          "views; render into another folder") from None


def _clear_earlier_run(out_dir: Path, listed: set[str] | None, keep: set[str]) -> None:
    """Remove an earlier run's ``poses.json`` (rewritten last) and the views it ``listed``
    that this run does not rewrite (``keep``); warn about other images (calibrating the
    folder would read them too)."""
    try:
        if listed is not None:
            (out_dir / POSES_FILE).unlink(missing_ok=True)
            for name in sorted(listed - keep):
                (out_dir / name).unlink(missing_ok=True)
                log.info("removed %s (a view of an earlier run)", out_dir / name)
    except OSError as e:
        raise VisionError(f"{out_dir}: cannot remove the earlier views "
                          f"({e.strerror or e})") from None
    others = sorted(p.name for p in out_dir.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES
                    and p.name not in keep | (listed or set()))
    if others:
        log.warning("%s also holds %d other images (%s...); calibrating the folder reads "
                    "them too", out_dir, len(others), others[0])


def render_board_views(board: Board, camera: Camera, views: int, out_dir: Path,
                       seed: int = 0) -> list[BoardView]:
    """Render ``views`` views of ``board`` through ``camera`` (its intrinsics and lens
    distortion, at its image size; its pose is not used) at varied known poses
    (:func:`board_poses`, reproducible from ``seed``), write them to ``out_dir`` (created) as
    ``view_000.png``... with ``poses.json``, and return them. An earlier run's views in
    ``out_dir`` (listed by its ``poses.json``) are replaced; other images are left, with a
    warning; a ``poses.json`` of anything else is refused. Costs about 0.1 s per 1280x720
    view on llvmpipe, plus 1.7 s to map a distorted lens (:func:`optics.canvas_for`).

    Raises VisionError for a bad board, camera, view count or seed, an unwritable
    ``out_dir`` or a foreign ``poses.json`` in it, a lens too distorted to render, a size beyond
    the memory budget or the GL's limit (:func:`vision.render.check_size`), or a board that
    cannot fit the image."""
    _check_inputs(board, camera, views, seed)
    check_size(None, camera, samples=MULTISAMPLE)  # before the folder or any pixel buffer
    views, seed = int(views), int(seed)
    out_dir = Path(out_dir)
    _prepare_folder(out_dir)
    listed = _earlier_views(out_dir)
    cam = camera.with_pose(np.zeros(3), np.zeros(3))
    canvas = optics.canvas_for(cam)
    poses = _poses(board, cam, canvas, views, seed)
    sheet = _board_sheet(board)
    names = [f"view_{i:03d}.png" for i in range(views)]
    _clear_earlier_run(out_dir, listed, set(names))

    pr = pyrender()
    tex = _anisotropic_texture(pr)(source=sheet.image, source_channels="RGB",
                                   sampler=pr.Sampler(magFilter=pr.GLTF.LINEAR,
                                                      minFilter=pr.GLTF.LINEAR_MIPMAP_LINEAR,
                                                      wrapS=pr.GLTF.CLAMP_TO_EDGE,
                                                      wrapT=pr.GLTF.CLAMP_TO_EDGE))
    material = pr.MetallicRoughnessMaterial(baseColorFactor=[1.0, 1.0, 1.0, 1.0],
                                            baseColorTexture=tex, doubleSided=True)
    corners = sheet.corners
    span = sheet.hi - sheet.lo
    uv = np.empty((4, 2), np.float32)
    uv[:, 0] = (corners[:, 0] - sheet.lo[0]) / span[0]
    uv[:, 1] = 1.0 - (corners[:, 1] - sheet.lo[1]) / span[1]  # rows flipped on upload
    faces = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
    grey = BACKGROUND / 255.0
    scene = pr.Scene(bg_color=[grey, grey, grey, 1.0], ambient_light=[1.0, 1.0, 1.0])
    scene.add(intrinsics_camera(canvas.K, 0.01, 1000.0),
              pose=gl_camera_pose(cam.R, cam.position_m))
    node = None
    gl = offscreen_renderer(*canvas.size, raw=True, samples=MULTISAMPLE)
    out: list[BoardView] = []
    try:
        for i, (name, (rvec, tvec)) in enumerate(zip(names, poses, strict=True)):
            shade = _shading(corners, sheet, np.random.default_rng([seed, 2, i]))
            prim = pr.Primitive(positions=corners.astype(np.float32), indices=faces,
                                texcoord_0=uv, color_0=shade, material=material)
            if node is not None:
                scene.remove_node(node)
            pose = np.eye(4)
            pose[:3, :3] = cv2.Rodrigues(rvec)[0]
            pose[:3, 3] = tvec
            node = scene.add(pr.Mesh([prim]), pose=pose)
            rgb, _ = gl.render(scene, flags=pr.RenderFlags.FLAT)
            image = canvas.to_output(np.ascontiguousarray(rgb[::-1, :, ::-1]))
            path = out_dir / name
            _write_png(path, image)
            out.append(BoardView(path, np.asarray(rvec, float), np.asarray(tvec, float)))
            log.debug("%s: rvec %s, tvec %s m", name, np.round(rvec, 4), np.round(tvec, 4))
    finally:
        gl.delete()
    _write_poses(out_dir / POSES_FILE, board, cam, out, seed)
    log.info("rendered %d views of the %s through camera %r into %s", len(out), board.kind,
             camera.name, out_dir)
    return out


def _anisotropic_texture(pr):
    """pyrender's Texture class, with anisotropic filtering (up to ``ANISOTROPY`` samples)
    set once it is uploaded: a board seen at a slant is minified more across the slant than
    along it, and trilinear filtering alone blurs it along the slant as much as across."""

    class AnisotropicTexture(pr.Texture):
        def _add_to_context(self):
            super()._add_to_context()
            from OpenGL import GL

            n = int(GL.glGetIntegerv(GL.GL_NUM_EXTENSIONS))
            names = {GL.glGetStringi(GL.GL_EXTENSIONS, i) for i in range(n)}
            if not names & {b"GL_EXT_texture_filter_anisotropic",
                            b"GL_ARB_texture_filter_anisotropic"}:
                log.debug("no anisotropic texture filtering in this GL; trilinear only")
                return
            top = float(GL.glGetFloatv(_GL_MAX_TEXTURE_MAX_ANISOTROPY))
            GL.glBindTexture(self.tex_type, self._texid)
            GL.glTexParameterf(self.tex_type, _GL_TEXTURE_MAX_ANISOTROPY, min(ANISOTROPY, top))
            GL.glBindTexture(self.tex_type, 0)

    return AnisotropicTexture


def _shading(corners: np.ndarray, sheet: _Sheet, rng: np.random.Generator) -> np.ndarray:
    """[4,4] RGBA per sheet corner: a brightness linear over the sheet (so the triangles'
    interpolation draws it exactly), from SHADE_RANGE[0] to SHADE_RANGE[1] in a random
    direction."""
    lo, hi = SHADE_RANGE
    angle = rng.uniform(0, 2 * math.pi)
    d = np.array([math.cos(angle), math.sin(angle)])
    s = ((corners[:, :2] - sheet.lo) / (sheet.hi - sheet.lo) - 0.5) @ d  # -0.71..0.71
    s = (s - s.min()) / max(np.ptp(s), 1e-12)
    k = lo + (hi - lo) * s
    out = np.ones((4, 4), np.float32)
    out[:, :3] = k[:, None]
    return out


def _write_png(path: Path, image: np.ndarray) -> None:
    ok, data = cv2.imencode(".png", image)
    if not ok:
        raise VisionError(f"{path}: OpenCV could not encode the image as PNG")
    try:
        with atomic_path(path) as tmp:
            tmp.write_bytes(data.tobytes())
    except OSError as e:
        raise VisionError(f"{path}: cannot write the view ({e.strerror or e})") from None


def _write_poses(path: Path, board: Board, camera: Camera, views: list[BoardView],
                 seed: int) -> None:
    doc = {
        "format": POSES_FORMAT,
        "board": board.source,
        "pose": "board -> camera: X_camera = R(rvec) X_board + tvec (m, OpenCV axes)",
        "seed": int(seed),
        "camera": {"name": camera.name, "size": list(camera.size), "matrix": camera.K.tolist(),
                   "distortions": camera.dist.tolist(), "fisheye": camera.fisheye},
        "views": [{"file": v.file, "rvec": v.rvec.tolist(), "tvec": v.tvec.tolist()}
                  for v in views],
    }
    try:
        atomic_write_text(path, json.dumps(doc, indent=1) + "\n")
    except OSError as e:
        raise VisionError(f"{path}: cannot write the poses ({e.strerror or e})") from None
