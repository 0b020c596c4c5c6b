"""The comparison's videos (issue 10, section 6): ``reference.mp4``, ``side_by_side.mp4`` and
``overlay.mp4``; docs/videos.md shows what each looks like and what it costs.

- :func:`render_reference_video`: the placed, time-warped reference swimmer rendered through
  the observed video's camera, one frame per observed frame (the empty pool where no
  reference frame is matched);
- :func:`side_by_side_video`: the observed video beside the reference video, with a text band
  below them: the cycle, each arm's phase and key angles observed against reference;
- :func:`overlay_video`: the observed video with the reference skeleton as a translucent
  ghost and the observed skeleton over it, each joint coloured by the error of the angle at
  it (green within its tolerance, amber up to twice, red beyond);
- :func:`render_skeleton_video`: without a calibrated camera, the reference as its skeleton
  (placed in the image plane) on plain water, in place of ``reference.mp4``;
- :func:`key_frames`: JPEGs of the observed and reference frames at the faults' key frames,
  for the HTML report.

The videos all write browser-playable H.264 yuv420p through :class:`vision.video.Mp4Writer` at the
observed video's frame rate, one frame per row of the :class:`~app.report.frames.FrameTable`;
the file appears whole or not at all (an error, Ctrl-C or SIGTERM mid-way leaves nothing, and
ends the ffmpeg child and the decoding threads). Input that does not fit (a video whose frame
count or size differs from the table's, an unwritable output, unknown angle names) is refused
with a :class:`~common.errors.StrokelabError` before any frame is drawn. Progress is reported
per frame under the stages ``"reference video"``, ``"side by side"`` and ``"overlay"``.

Decoding runs in prefetch threads (PyAV releases the GIL) and encoding in the ffmpeg child, so
on two cores drawing, decoding and encoding overlap; frames are scaled on their YUV planes
(:meth:`vision.video.Frame.warp`), converting only the scaled image to BGR.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Sequence
from pathlib import Path

import cv2
import numpy as np

from app.analysis.angles import in_range_deg
from app.report import draw
from app.report.frames import FrameTable
from common.errors import StrokelabError
from common.files import check_writable
from common.progress import Progress, report

log = logging.getLogger(__name__)

#: The angles the side-by-side shows by default (those the table has).
KEY_ANGLES = ("l_elbow", "r_elbow", "l_knee", "r_knee")
#: The side-by-side's default largest output width (px): two 1280x720 videos become
#: 1920x540 panels (plus the text band); smaller videos are not enlarged.
MAX_WIDTH = 1920
#: Frames decoded ahead of the drawing, per input video.
PREFETCH = 4
#: Observed keypoints (score > 0) lying this share of the frame beyond its edges count as
#: outside it; more than OUTSIDE_SHARE of them outside says the table belongs to another size.
EDGE_MARGIN = 0.05
OUTSIDE_SHARE = 0.10
#: x264 settings of the three videos (Mp4Writer's crf / preset).
CRF, PRESET = 20, "veryfast"


# --------------------------------------------------------------------------------------------
# Checks, before any work
# --------------------------------------------------------------------------------------------


def _output(out: Path) -> Path:
    return check_writable(Path(out), flag="output video", suffix=".mp4", example="video.mp4")


def _video_info(path: Path, role: str):
    from vision.video import video_info

    path = Path(path)
    if not path.is_file():
        raise StrokelabError(f"{role} video {path}: no such file")
    return video_info(path)


def _check_video_fits(info, frames: FrameTable, role: str) -> None:
    """The video ``info`` declares the table's frame count (when it declares one), and the
    table's observed keypoints fit its frame."""
    T = len(frames)
    if info.frame_count and info.frame_count != T:
        raise StrokelabError(f"{role} video {info.path} has {info.frame_count} frames but the "
                             f"frame table has {T} rows: they come from different videos")
    if role != "observed":
        return
    w, h = info.size
    p, s = np.asarray(frames.obs_px, float), np.nan_to_num(np.asarray(frames.obs_score, float))
    ok = np.isfinite(p).all(axis=-1) & (s > 0)
    if ok.sum() >= 10:
        mx, my = EDGE_MARGIN * w, EDGE_MARGIN * h
        x, y = p[..., 0][ok], p[..., 1][ok]
        outside = 1.0 - float(np.mean((x >= -mx) & (x <= w - 1 + mx) & (y >= -my)
                                      & (y <= h - 1 + my)))
        if outside > OUTSIDE_SHARE:
            raise StrokelabError(f"observed video {info.path} is {w}x{h} px but {outside:.0%} "
                                 f"of the frame table's observed keypoints lie outside it: "
                                 f"the table was made from a video of another size")


def _check_table(frames: FrameTable) -> None:
    T = len(frames)
    if T == 0:
        raise StrokelabError("the frame table has no rows: there is no frame to draw")
    if not np.array_equal(np.asarray(frames.frame), np.arange(T)):
        raise StrokelabError(f"the frame table's frame numbers are not 0..{T - 1} in order: "
                             f"the videos take one row per observed frame, from the first")


def _frames_exactly(reader, T: int, role: str) -> Iterator:
    """The first ``T`` frames of ``reader``; an error if it holds fewer or more (a video
    whose header did not say its frame count)."""
    it = iter(reader)
    for i in range(T):
        try:
            yield next(it)
        except StopIteration:
            raise StrokelabError(f"{role} video {reader.info.path} ends after {i} frames but "
                                 f"the frame table has {T} rows: they come from different "
                                 f"videos") from None
    if next(it, None) is not None:
        raise StrokelabError(f"{role} video {reader.info.path} has more than the frame "
                             f"table's {T} frames: they come from different videos")


def _scale_affine(sx: float, sy: float) -> np.ndarray:
    """[2,3] frame px -> output px for scales ``sx``, ``sy`` (OpenCV pixel centres: the
    frames' outer edges map onto each other)."""
    return np.array([[sx, 0.0, 0.5 * sx - 0.5], [0.0, sy, 0.5 * sy - 0.5]])


def _scaled(frame, size: tuple[int, int]) -> np.ndarray:
    """The frame at ``size`` (w, h) px, [h,w,3] uint8 BGR (its own image when no scaling)."""
    if frame.size == tuple(size):
        return frame.image
    A = _scale_affine(size[0] / frame.size[0], size[1] / frame.size[1])
    return frame.warp(A, size, 0.0)


# --------------------------------------------------------------------------------------------
# reference.mp4
# --------------------------------------------------------------------------------------------


def _parked_rows(placed) -> np.ndarray:
    """[T] bool: the rows of ``placed`` with any unknown box pose or keypoint."""
    T = len(placed.t)
    bad = ~np.isfinite(np.asarray(placed.box_pos, float).reshape(T, -1)).all(axis=1)
    bad |= ~np.isfinite(np.asarray(placed.box_quat, float).reshape(T, -1)).all(axis=1)
    bad |= ~np.isfinite(np.asarray(placed.keypoints, float).reshape(T, -1)).all(axis=1)
    return bad


def render_reference_video(placed, camera, out: Path, fps: float,
                           size: tuple[int, int] | None = None,
                           progress: Progress | None = None, *,
                           render_config: Path | None = None) -> Path:
    """Render the reference swimmer through ``camera`` to ``out``, one frame per sample.

    ``placed``: a :class:`sim.trajectory.Trajectory` already placed in the pool (pool frame,
    m; no further offset is added) and time-warped: its ``t [T]`` are the observed frames'
    times (s, increasing), frame i shows its row i. Rows with NaN (no matched reference frame)
    show the empty pool. ``camera``: the observed video's :class:`vision.camera.Camera`;
    ``size`` (w, h) px, default the camera's (even: H.264 yuv420p). ``fps``: the observed
    video's frame rate. No markers. Returns ``out``; progress stage ``"reference video"``.
    """
    from vision.pool import load_pool
    from vision.render import Motion, Renderer, check_size, load_render_config
    from vision.render.optics import scaled_camera
    from vision.video import Mp4Writer

    out = _output(out)
    if not (np.isfinite(fps) and fps > 0):
        raise StrokelabError(f"reference video: the frame rate must be > 0 fps (got {fps!r})")
    t = np.asarray(placed.t, dtype=float)
    T = len(t)
    if T == 0:
        raise StrokelabError("reference video: the placed reference has no samples")
    if not np.isfinite(t).all() or (T > 1 and not np.all(np.diff(t) > 0)):
        raise StrokelabError("reference video: the placed reference's times t must be the "
                             "observed frames' times, finite and increasing")
    cfg = load_render_config(render_config)
    check_size(size, camera, cfg)
    cam = scaled_camera(camera, size)
    w, h = (int(v) for v in cam.size)
    if w % 2 or h % 2:
        raise StrokelabError(f"reference video: {w}x{h} px; H.264 in yuv420p needs an even "
                             f"width and height (the observed video's size is even)")
    parked = _parked_rows(placed)
    box_pos = np.array(placed.box_pos, dtype=float)
    box_quat = np.array(placed.box_quat, dtype=float)
    keypoints = np.array(placed.keypoints, dtype=float)
    # Unmatched rows: the swimmer 10 km above the camera, beyond the GL far plane (200 m) and
    # above the water (no refraction): the frame shows the empty pool. Rendered once, reused.
    far = cam.position_m + np.array([0.0, 0.0, 1.0e4])
    box_pos[parked] = far
    box_quat[parked] = (1.0, 0.0, 0.0, 0.0)
    keypoints[parked] = far
    motion = Motion(t, placed.box_names, box_pos, box_quat, placed.box_half_size,
                    placed.keypoint_names, keypoints)
    pool = load_pool(cfg.pool)
    if parked.all():
        log.warning("reference video: no observed frame has a matched reference frame; the "
                    "video shows the empty pool")
    empty = None
    with Renderer(cam, motion, pool, cfg) as r, \
            Mp4Writer(out, fps, (w, h), crf=CRF, preset=PRESET) as video:
        report(progress, "reference video", 0, T)
        for i in range(T):
            if parked[i]:
                if empty is None:
                    empty = r.render(t[i]).image
                image = empty
            else:
                image = r.render(t[i]).image  # exactly row i: Motion.at interpolates nothing
            video.write(image)
            report(progress, "reference video", i + 1, T)
    return out


# --------------------------------------------------------------------------------------------
# side_by_side.mp4
# --------------------------------------------------------------------------------------------


def angle_label(name: str) -> str:
    """``l_elbow`` -> ``L elbow``, ``trunk`` -> ``Trunk``."""
    side, _, rest = name.partition("_")
    if side in ("l", "r") and rest:
        return f"{side.upper()} {rest.replace('_', ' ')}"
    return name.replace("_", " ").capitalize()


def side_by_side_layout(size: tuple[int, int], max_width: int = MAX_WIDTH
                        ) -> tuple[tuple[int, int], int]:
    """For observed (and reference) frames of ``size`` (w, h) px: each panel's (w, h) px and
    the text band's height px. Both panels side by side fit ``max_width``, are never larger
    than the input, and have even dimensions; the band is about a fifth of the panel's
    height (at least 64 px)."""
    w, h = (int(v) for v in size)
    s = min(1.0, max_width / (2.0 * w))
    pw, ph = max(2, round(w * s / 2) * 2), max(2, round(h * s / 2) * 2)
    band = max(64, round(ph * 0.21 / 2) * 2)
    return (pw, ph), band


class _Band:
    """The text band under the side-by-side (width ``W``, height ``H`` px): the cycle and
    phases, then per key angle its name and error (coloured by the tolerance) over
    ``observed vs ref reference``."""

    def __init__(self, W: int, H: int, angles: Sequence[str], tol: dict[str, float],
                 low_deg: dict[str, float] | None = None):
        self.W, self.H = W, H
        self.angles, self.tol = list(angles), tol
        # where each angle is reported, [low, low + 360) (analysis.yaml range_deg): the
        # series are unwrapped in time, so an arm that turns through the image's full circle
        # (a rolling crawl's elbow seen from the deck) runs on past it
        self.low = low_deg or {}
        self.scale = H / 120.0  # 1.0 at a 120 px band (1920-wide output)
        self.thick = max(1, round(2 * self.scale))
        self.pad = max(6, round(16 * self.scale))
        n = max(1, len(self.angles))
        self.col0 = int(W * 0.22) if self.angles else W
        self.col_w = (W - self.col0) / n
        self.rows = [round(H * f) for f in (0.34, 0.62, 0.88)]
        self.image = np.empty((H, W, 3), np.uint8)

    def draw(self, frames: FrameTable, i: int) -> np.ndarray:
        img = self.image
        img[:] = draw.PANEL
        s, th, pad = self.scale, self.thick, self.pad
        c = int(frames.cycle[i])
        left, right = frames.phase[i], frames.r_phase[i]
        draw.put_text(img, f"cycle {c + 1}" if c >= 0 else "no full cycle", (pad, self.rows[0]),
                      0.85 * s, draw.GREY_TEXT, th)
        if left and right and right != left:
            draw.put_text(img, f"L arm: {left}", (pad, self.rows[1]), 0.8 * s, draw.NEUTRAL, th)
            draw.put_text(img, f"R arm: {right}", (pad, self.rows[2]), 0.8 * s, draw.NEUTRAL,
                          th)
        elif left or right:
            draw.put_text(img, left or right, (pad, self.rows[1] + round(8 * s)), 1.15 * s,
                          draw.NEUTRAL, th + 1)
        for k, name in enumerate(self.angles):
            x = int(self.col0 + k * self.col_w) + pad
            obs, ref = float(frames.observed[name][i]), float(frames.reference[name][i])
            err = float(frames.error(name)[i])
            end = draw.put_text(img, angle_label(name), (x, self.rows[0]), 0.85 * s,
                                draw.GREY_TEXT, th)
            if np.isfinite(err):
                cls = int(draw.error_classes(err, self.tol.get(name, np.inf)))
                color = tuple(int(v) for v in draw.CLASS_COLORS[cls])
                draw.put_text(img, f"{round(err):+d}°", (end + round(14 * s), self.rows[0]),
                              0.85 * s, color, th + 1)
            if name in self.low:
                obs, ref = (float(in_range_deg(v, self.low[name])) for v in (obs, ref))
            o = f"{round(obs)}°" if np.isfinite(obs) else "--"  # round(): no "-0"
            r = f"{round(ref)}°" if np.isfinite(ref) else "--"
            draw.put_text(img, f"{o} vs ref {r}", (x, self.rows[1] + round(10 * s)), 0.85 * s,
                          draw.NEUTRAL, th)
        return img


def _caption(img: np.ndarray, text: str, scale: float) -> None:
    """A small label at the top-left corner of a panel, on a translucent backing."""
    th = max(1, round(2 * scale))
    w, h = draw.text_size(text, 0.7 * scale, th)
    pad = max(4, round(8 * scale))
    draw.darken(img, 0, 0, w + 2 * pad, h + 2 * pad, alpha=0.55)
    draw.put_text(img, text, (pad, h + pad), 0.7 * scale, draw.NEUTRAL, th)


def _tolerances(frames: FrameTable, tolerance_deg: dict[str, float] | None, config
                ) -> dict[str, float]:
    """Per angle of the table, its tolerance (degrees): ``tolerance_deg`` over the config's."""
    tol = {n: a.tolerance_deg for n, a in config.angles.items() if n in frames.observed}
    for name, v in (tolerance_deg or {}).items():
        if name not in frames.observed:
            raise StrokelabError(f"tolerance for {name!r}: the frame table has no such angle; "
                                 f"it has {', '.join(frames.angle_names)}")
        if not (np.isfinite(v) and v > 0):
            raise StrokelabError(f"tolerance for {name!r}: {v!r} degrees; give a number > 0")
        tol[name] = float(v)
    return tol


def side_by_side_video(observed: Path, reference: Path, frames: FrameTable, out: Path, *,
                       angles: Sequence[str] | None = None,
                       tolerance_deg: dict[str, float] | None = None,
                       max_width: int = MAX_WIDTH, config=None,
                       progress: Progress | None = None) -> Path:
    """The observed video (left) beside the reference video (right), both scaled to the same
    panel size (:func:`side_by_side_layout`: at most ``max_width`` px wide together, never
    enlarged), with a text band below: the cycle (1-based), the left arm's phase (and the
    right arm's when it differs), and per angle of ``angles`` (default :data:`KEY_ANGLES`)
    observed against reference in degrees and their difference, coloured by its tolerance
    (``tolerance_deg`` over analysis.yaml's, as :func:`overlay_video`).

    ``observed`` and ``reference`` (:func:`render_reference_video`) must have the same size
    and one frame per row of ``frames``. Writes ``out`` at the observed video's fps and
    returns it; progress stage ``"side by side"``.
    """
    from app.analysis.config import AnalysisConfig
    from vision.video import Mp4Writer, open_video

    out = _output(out)
    _check_table(frames)
    config = config or AnalysisConfig.load()
    obs_info = _video_info(observed, "observed")
    ref_info = _video_info(reference, "reference")
    _check_video_fits(obs_info, frames, "observed")
    _check_video_fits(ref_info, frames, "reference")
    if ref_info.size != obs_info.size:
        raise StrokelabError(f"reference video {reference} is {ref_info.size[0]}x"
                             f"{ref_info.size[1]} px but the observed video is "
                             f"{obs_info.size[0]}x{obs_info.size[1]}: render the reference "
                             f"through the observed video's camera at its size")
    if angles is None:
        angles = [a for a in KEY_ANGLES if a in frames.observed]
    unknown = [a for a in angles if a not in frames.observed]
    if unknown:
        raise StrokelabError(f"angle {unknown[0]!r}: the frame table has no such angle; it has "
                             f"{', '.join(frames.angle_names)}")
    if max_width < 4:
        raise StrokelabError(f"max_width {max_width}: give at least 4 px")
    tol = _tolerances(frames, tolerance_deg, config)
    (pw, ph), bh = side_by_side_layout(obs_info.size, max_width)
    W, H = 2 * pw, ph + bh
    band = _Band(W, bh, angles, tol, {n: a.range_deg[0] for n, a in config.angles.items()})
    cap_scale = max(0.5, ph / 540.0)
    canvas = np.empty((H, W, 3), np.uint8)
    T = len(frames)
    with open_video(observed, prefetch=PREFETCH) as ro, \
            open_video(reference, prefetch=PREFETCH) as rr, \
            Mp4Writer(out, obs_info.fps, (W, H), crf=CRF, preset=PRESET) as video:
        report(progress, "side by side", 0, T)
        pairs = zip(_frames_exactly(ro, T, "observed"), _frames_exactly(rr, T, "reference"),
                    strict=True)
        for i, (fo, fr) in enumerate(pairs):
            canvas[:ph, :pw] = _scaled(fo, (pw, ph))
            canvas[:ph, pw:] = _scaled(fr, (pw, ph))
            _caption(canvas[:ph, :pw], "SWIMMER", cap_scale)
            _caption(canvas[:ph, pw:], "REFERENCE", cap_scale)
            canvas[ph:] = band.draw(frames, i)
            video.write(canvas)
            report(progress, "side by side", i + 1, T)
    return out


# --------------------------------------------------------------------------------------------
# overlay.mp4
# --------------------------------------------------------------------------------------------


def joint_colors(frames: FrameTable, tol: dict[str, float], marks: dict[str, draw.Mark]
                 ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Per frame and keypoint the joint's colour ``[T,K,3]`` uint8 BGR (:data:`draw.NEUTRAL`
    where no angle has its vertex; the worst class where several do), and per segment angle
    (the trunk) its class ``[T]`` (:func:`draw.error_classes`)."""
    T, K = len(frames), len(frames.names)
    cls = np.full((T, K), -1, np.int8)
    seg: dict[str, np.ndarray] = {}
    for name, mark in marks.items():
        if name not in tol:
            continue
        c = draw.error_classes(frames.error(name), tol[name])
        if mark.vertex is None:
            seg[name] = c
            continue
        cur = cls[:, mark.vertex]
        take = (cur < 0) | ((c != 3) & ((cur == 3) | (c > cur)))
        cls[:, mark.vertex] = np.where(take, c, cur)
    colors = np.empty((T, K, 3), np.uint8)
    colors[:] = draw.NEUTRAL
    known = cls >= 0
    colors[known] = draw.CLASS_COLORS[cls[known]]
    return colors, seg


LEGEND_KEYS = (("within tolerance", draw.GREEN), ("up to 2×", draw.AMBER),
               ("beyond", draw.RED))


def _legend(img: np.ndarray, frames: FrameTable, i: int, sizes: draw.Sizes) -> None:
    """Top-left, on a translucent panel: the cycle and phase, what the ghost is, what the
    joint colours mean."""
    s = max(0.45, img.shape[0] / 720.0)
    th = max(1, round(2 * s))
    pad, row, gap = round(10 * s), round(30 * s), round(16 * s)
    c = int(frames.cycle[i])
    left, right = frames.phase[i], frames.r_phase[i]
    phase = left if right in ("", left) else f"L {left}, R {right}"
    head = f"{f'cycle {c + 1}' if c >= 0 else 'no full cycle'}  {phase}".strip()
    dot = 2 * sizes.joint + round(6 * s)
    keys_w = sum(dot + draw.text_size(k, 0.6 * s, th)[0] + gap for k, _ in LEGEND_KEYS)
    width = max(keys_w, draw.text_size(head, 0.7 * s, th)[0] + pad) + pad
    draw.darken(img, 0, 0, width, 3 * row + pad, alpha=0.55)
    draw.put_text(img, head, (pad, row - round(6 * s)), 0.7 * s, draw.NEUTRAL, th)
    y = 2 * row - round(6 * s)
    mid = y - round(7 * s)
    cv2.line(img, (pad, mid), (pad + round(36 * s), mid), draw.GHOST, sizes.ghost, cv2.LINE_AA)
    draw.put_text(img, "reference (ghost)", (pad + round(46 * s), y), 0.6 * s, draw.NEUTRAL, th)
    y, x = 3 * row - round(6 * s), pad
    for label, color in LEGEND_KEYS:
        cv2.circle(img, (x + sizes.joint, y - round(7 * s)), sizes.joint, color, -1,
                   cv2.LINE_AA)
        x = draw.put_text(img, label, (x + dot, y), 0.6 * s, draw.NEUTRAL, th) + gap


def overlay_video(observed: Path, frames: FrameTable, out: Path,
                  tolerance_deg: dict[str, float] | None = None, *, config=None,
                  legend: bool = True, min_score: float = 0.3,
                  progress: Progress | None = None) -> Path:
    """The observed video with the reference skeleton (``frames.ref_px``) as a translucent
    ghost (:data:`draw.GHOST`) and the observed skeleton (``frames.obs_px``) over it: white
    bones, and at each angle's vertex (:func:`draw.angle_marks`: ``l_elbow`` at the left
    elbow, ``head`` at the neck) a disc coloured by ``|frames.error(angle)|`` against its
    tolerance: green within, amber up to twice, red beyond, grey unknown; the trunk's error
    colours the line from the hip centre to the shoulder centre. Keypoints scored below
    ``min_score`` are drawn as rings. Tolerances (degrees) are analysis.yaml's (``config``:
    an :class:`~app.analysis.config.AnalysisConfig`, default the shipped one), overridden by
    ``tolerance_deg``. ``legend`` draws a key at the top left.

    Writes ``out`` (the observed video's size and fps, one frame per row of ``frames``) and
    returns it; progress stage ``"overlay"``.
    """
    from app.analysis.config import AnalysisConfig
    from vision.video import Mp4Writer, open_video

    out = _output(out)
    _check_table(frames)
    config = config or AnalysisConfig.load()
    info = _video_info(observed, "observed")
    _check_video_fits(info, frames, "observed")
    tol = _tolerances(frames, tolerance_deg, config)
    names = tuple(frames.names)
    marks = draw.angle_marks(config, names)
    bones = draw.bone_index(names)
    colors, seg_cls = joint_colors(frames, tol, marks)
    obs = np.asarray(frames.obs_px, float)
    ref = np.asarray(frames.ref_px, float)
    score = np.asarray(frames.obs_score, float)
    w, h = info.size
    sizes = draw.Sizes.for_height(h)
    T = len(frames)
    with open_video(observed, prefetch=PREFETCH) as reader, \
            Mp4Writer(out, info.fps, (w, h), crf=CRF, preset=PRESET) as video:
        report(progress, "overlay", 0, T)
        for i, frame in enumerate(_frames_exactly(reader, T, "observed")):
            img = frame.image
            if not img.flags.writeable:
                img = img.copy()
            draw.draw_ghost(img, ref[i], bones, sizes)
            segments = [(*marks[n].segment(obs[i]),
                         tuple(int(v) for v in draw.CLASS_COLORS[c[i]]))
                        for n, c in seg_cls.items()]
            draw.draw_skeleton(img, obs[i], bones, sizes, colors[i], score[i], min_score,
                               segments)
            if legend:
                _legend(img, frames, i, sizes)
            video.write(img)
            report(progress, "overlay", i + 1, T)
    return out


# --------------------------------------------------------------------------------------------
# Without a calibrated camera: the reference as a skeleton; key frames for the HTML report
# --------------------------------------------------------------------------------------------

#: The skeleton-only reference video's background (BGR): pool water.
SKELETON_BACKGROUND = (200, 170, 120)


def render_skeleton_video(frames: FrameTable, observed: Path, out: Path,
                          progress: Progress | None = None) -> Path:
    """The reference without a camera to render it through (an uncalibrated comparison): its
    skeleton as placed in the image (``frames.ref_px``, the image-plane fit) drawn on plain
    water, at the observed video's size and fps, one frame per row of ``frames``. Takes the
    place of :func:`render_reference_video` beside the observed video in the side-by-side.
    Returns ``out``; progress stage ``"reference video"``."""
    from vision.video import Mp4Writer

    out = _output(out)
    _check_table(frames)
    info = _video_info(observed, "observed")
    _check_video_fits(info, frames, "observed")
    w, h = info.size
    sizes = draw.Sizes.for_height(h)
    bones = draw.bone_index(tuple(frames.names))
    ref = np.asarray(frames.ref_px, float)
    white = np.empty((len(frames.names), 3), np.uint8)
    white[:] = draw.NEUTRAL
    background = np.empty((h, w, 3), np.uint8)
    background[:] = SKELETON_BACKGROUND
    T = len(frames)
    with Mp4Writer(out, info.fps, (w, h), crf=CRF, preset=PRESET) as video:
        report(progress, "reference video", 0, T)
        for i in range(T):
            img = background.copy()
            draw.draw_skeleton(img, ref[i], bones, sizes, white)
            video.write(img)
            report(progress, "reference video", i + 1, T)
    return out


def key_frames(observed: Path, reference: Path, frame_numbers: Sequence[int], *,
               width: int = 640, quality: int = 85) -> dict[int, tuple[bytes, bytes]]:
    """JPEG images of the observed and the reference video at each of ``frame_numbers``
    (0-based observed frames; the reference video's frame i is matched to observed frame i),
    scaled to ``width`` px wide (never enlarged): {frame: (observed JPEG, reference JPEG)},
    for the HTML report's faults. Both videos are decoded once, up to the last frame asked."""
    wanted = sorted({int(k) for k in frame_numbers})
    if not wanted:
        return {}
    infos = [_video_info(observed, "observed"), _video_info(reference, "reference")]
    for info in infos:
        if wanted[0] < 0 or (info.frame_count and wanted[-1] >= info.frame_count):
            raise StrokelabError(f"key frames {wanted[0]}..{wanted[-1]}: video {info.path} "
                                 f"has frames 0..{info.frame_count - 1}")
    from vision.video import open_video

    pictures: list[dict[int, bytes]] = []
    for path, info in zip((observed, reference), infos, strict=True):
        got: dict[int, bytes] = {}
        w, h = info.size
        size = (w, h) if w <= width else (width // 2 * 2, max(2, round(h * width / w / 2) * 2))
        with open_video(path, prefetch=PREFETCH) as r:
            for frame in r:
                if frame.index in wanted:
                    ok, buf = cv2.imencode(".jpg", _scaled(frame, size),
                                           [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
                    if not ok:
                        raise StrokelabError(f"{path}: frame {frame.index} does not encode "
                                             f"as JPEG")
                    got[frame.index] = buf.tobytes()
                if frame.index >= wanted[-1]:
                    break
        pictures.append(got)
    return {k: (pictures[0][k], pictures[1][k]) for k in wanted
            if k in pictures[0] and k in pictures[1]}
