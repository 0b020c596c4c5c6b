"""Video in and out: read any video file FFmpeg decodes, frame by frame with timestamps; write
browser-playable H.264 MP4; check what an MP4 file holds.

Reading (:func:`open_video`) decodes with PyAV (FFmpeg's libraries, shipped in its wheel), on
all cores (``thread_type = "AUTO"``). A decoded frame stays in the decoder's pixel format until
someone looks at it: most camera and phone footage is 4:2:0 YUV (``yuv420p``), and converting a
whole 1080p frame to BGR costs as much as decoding it, while a pose model needs only a small
crop. So :class:`Frame` keeps the three planes, converts the whole frame on first use of
``frame.image``, and :meth:`Frame.warp` warps the planes to a model's input and converts only
that (the same BT.601 conversion OpenCV applies, so both paths agree to rounding). Other pixel
formats (full-range ``yuvj420p`` MJPEG, 4:2:2, RGB, grey) and rotated phone videos are converted
to BGR as they are decoded.

Each frame comes with its index and its time in seconds: the presentation time while that
increases, ``index / fps`` otherwise. Display rotation in the file's metadata (phones) is
applied, as players do. A file that does not open, has no video stream, decodes no frame, or
ends before the frame count its header declares (a truncated or damaged file) raises
:class:`~vision.errors.VisionError` saying so.

Writing (:class:`Mp4Writer`, :func:`write_video`) pipes BGR frames to the ffmpeg binary that
imageio-ffmpeg ships (a child process of ours, ended and reaped on any error or interrupt):
libx264, ``yuv420p`` (the pixel format browsers play), ``-movflags
+faststart`` (the ``moov`` index before the ``mdat`` media data, so playback starts before the
whole file has arrived). yuv420p needs even dimensions: an odd width or height is padded by one
replicated edge pixel. The file appears whole or not at all (written to a temporary file beside
it, renamed on success; OpenCV's own ``mp4v`` is not playable in browsers and its ``avc1`` writer
fails on these machines).

:func:`probe_mp4` reads codec, pixel format, size and frame rate from ``ffmpeg -i`` (there is
no ffprobe here) and the order of the top-level MP4 boxes from the file itself.
"""

from __future__ import annotations

import contextlib
import logging
import queue
import re
import struct
import subprocess
import tempfile
import threading
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property
from pathlib import Path

import av
import cv2
import numpy as np

from common.files import atomic_path
from vision.errors import VisionError

log = logging.getLogger(__name__)

#: A truncated file may still decode a frame or two fewer than declared by rounding of the
#: container's duration; fewer than this fraction of the declared frames is an error.
TRUNCATION_TOLERANCE = 0.02

#: Display rotation (degrees counter-clockwise, as FFmpeg's display matrix says) -> cv2.rotate.
_ROTATE = {90: cv2.ROTATE_90_COUNTERCLOCKWISE, 180: cv2.ROTATE_180,
           270: cv2.ROTATE_90_CLOCKWISE}


@dataclass(frozen=True)
class VideoInfo:
    """What a video file declares: ``size`` (width, height) px as displayed (after any rotation),
    ``fps`` frames per second, ``frame_count`` frames (from the container, 0 when it does not
    say; :class:`VideoReader` checks it while reading), ``duration_s`` = frame_count / fps,
    ``fourcc`` the codec tag (``avc1``, ``MJPG``; else FFmpeg's codec name), ``rotation_deg``
    the display rotation applied to every frame (counter-clockwise)."""

    path: str
    size: tuple[int, int]
    fps: float
    frame_count: int
    fourcc: str
    rotation_deg: int = 0

    @property
    def duration_s(self) -> float | None:
        return self.frame_count / self.fps if self.frame_count else None


#: BT.601 limited-range YUV -> BGR as ``cv2.transform`` takes it ([3,4]: rows B, G, R over
#: (Y, U, V, 1)); the coefficients of OpenCV's ``COLOR_YUV2BGR_I420`` (ITU-R BT.601: luma
#: 16..235, chroma 16..240 about 128), so the two conversions agree to one level.
_YUV_TO_BGR = np.array([
    [1.164, 2.018, 0.0, -1.164 * 16 - 2.018 * 128],
    [1.164, -0.391, -0.813, -1.164 * 16 + (0.391 + 0.813) * 128],
    [1.164, 0.0, 1.596, -1.164 * 16 - 1.596 * 128]], dtype=np.float32)

#: Chroma sample c of a 4:2:0 plane sits at luma 2c + 0.5 on both axes (the centre of the 2x2
#: block it covers, as OpenCV's conversion and our writer's swscale take it): [3,3] homogeneous.
_CHROMA_TO_LUMA = np.array([[2.0, 0, 0.5], [0, 2.0, 0.5], [0, 0, 1]])


def _luma_of_grey(value: float) -> float:
    """The Y that :data:`_YUV_TO_BGR` turns, with U = V = 128, into BGR grey ``value``."""
    return 16 + float(np.clip(value, 0, 255)) / 1.164


@dataclass(frozen=True, eq=False)
class Frame:
    """One decoded frame: ``index`` from 0, ``t_s`` its time in seconds, ``size`` (w, h) px;
    ``image`` [H,W,3] uint8 BGR (converted on first use), :meth:`warp` a view of it through an
    affine map without converting the whole frame.

    Made by :class:`VideoReader` from either ``yuv`` (the decoder's Y [H,W], U [H/2,W/2] and
    V [H/2,W/2] uint8 planes, read in place) or ``bgr`` [H,W,3] uint8."""

    index: int
    t_s: float
    yuv: tuple[np.ndarray, np.ndarray, np.ndarray] | None = field(default=None, repr=False)
    bgr: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self):
        if (self.yuv is None) == (self.bgr is None):
            raise ValueError("a Frame holds exactly one of yuv and bgr")

    @property
    def size(self) -> tuple[int, int]:
        shape = self.bgr.shape if self.bgr is not None else self.yuv[0].shape
        return shape[1], shape[0]

    @cached_property
    def image(self) -> np.ndarray:
        """The whole frame [H,W,3] uint8 BGR."""
        if self.bgr is not None:
            return self.bgr
        Y, U, V = self.yuv
        i420 = np.concatenate([Y.ravel(), U.ravel(), V.ravel()]).reshape(-1, Y.shape[1])
        return cv2.cvtColor(i420, cv2.COLOR_YUV2BGR_I420)

    def warp(self, A: np.ndarray, size: tuple[int, int], pad_value: float) -> np.ndarray:
        """The frame seen through the affine ``A [2,3]`` (frame px -> output px, OpenCV pixel
        centres) as a ``size`` (w, h) image [h,w,3] uint8 BGR; bilinear, grey ``pad_value``
        outside the frame. A 4:2:0 frame's planes are warped and only the output converted:
        the pixels of warping ``image``, with chroma interpolated rather than repeated over
        2x2 blocks."""
        w_out, h_out = (int(v) for v in size)
        if self.yuv is None or "image" in self.__dict__:
            return cv2.warpAffine(self.image, A, (w_out, h_out), flags=cv2.INTER_LINEAR,
                                  borderMode=cv2.BORDER_CONSTANT, borderValue=(pad_value,) * 3)
        # Each plane straight to the output size (chroma upsampled bilinearly on the way),
        # then one affine colour map per output pixel. Chroma samples sit half a pixel inside
        # the luma edge, so chroma is extended by its edge value (a constant border would fade
        # the frame's outermost pixels toward grey); outside the frame, the pad is set after.
        y_pad = _luma_of_grey(pad_value)
        A = np.asarray(A, float)
        Ac = A @ _CHROMA_TO_LUMA
        size = (w_out, h_out)
        Y, U, V = self.yuv
        y = cv2.warpAffine(Y, A, size, flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                           borderValue=y_pad)
        u, v = (cv2.warpAffine(c, Ac, size, flags=cv2.INTER_LINEAR,
                               borderMode=cv2.BORDER_REPLICATE) for c in (U, V))
        out = cv2.transform(cv2.merge([y, u, v]), _YUV_TO_BGR)
        bands = _inside_bands(A, self.size, size)
        if bands is not None:  # some of the output lies beyond the frame: grey there
            grey = np.uint8(np.clip(round(pad_value), 0, 255))
            (r0, r1), (c0, c1) = bands
            out[:r0], out[r1:], out[:, :c0], out[:, c1:] = grey, grey, grey, grey
        return out


def _inside_bands(A: np.ndarray, frame_size: tuple[int, int], size: tuple[int, int]
                  ) -> tuple[tuple[int, int], tuple[int, int]] | None:
    """The output rows r0:r1 and columns c0:c1 whose source lies within the frame (its edge
    pixels' outer edges), for ``A`` without rotation or shear (as :mod:`vision.pose.crop`
    makes them); None when the whole output comes from inside the frame."""
    if abs(A[0, 1]) > 1e-12 or abs(A[1, 0]) > 1e-12:
        raise ValueError("Frame.warp takes an affine map without rotation or shear")
    w, h = size
    W, H = frame_size
    # source x of output column j: (j - A[0,2]) / A[0,0]; inside while -0.5 <= x <= W - 0.5
    lo_c, hi_c = sorted(((-0.5) * A[0, 0] + A[0, 2], (W - 0.5) * A[0, 0] + A[0, 2]))
    lo_r, hi_r = sorted(((-0.5) * A[1, 1] + A[1, 2], (H - 0.5) * A[1, 1] + A[1, 2]))
    c0, c1 = max(0, int(np.ceil(lo_c))), min(w, int(np.floor(hi_c)) + 1)
    r0, r1 = max(0, int(np.ceil(lo_r))), min(h, int(np.floor(hi_r)) + 1)
    if (c0, c1, r0, r1) == (0, w, 0, h):
        return None
    return (r0, max(r0, r1)), (c0, max(c0, c1))


#: FFmpeg's AVCOL_RANGE_JPEG: luma 0-255, not the 16-235 the plane path's matrix assumes.
_FULL_RANGE = 2


def _read_only(a: np.ndarray) -> np.ndarray:
    """The decoder's buffers are shared with the frames it predicts from: never written."""
    a.flags.writeable = False
    return a


def _not_a_video(path: Path) -> VisionError:
    return VisionError(f"{path}: cannot read this file as a video (not a video, or damaged or "
                       f"truncated so that its header is missing); give a video file that a "
                       f"player opens, such as .mp4, .mov or .avi")


def _fourcc(stream) -> str:
    tag = stream.codec_context.codec_tag or ""
    return tag if tag.isprintable() and tag.strip() else stream.codec_context.name


class VideoReader:
    """A video opened for reading; iterate it for :class:`Frame` objects (once), or use
    :meth:`read_all`. Close it (or use ``with``) to release the decoder. ``prefetch`` frames are
    decoded ahead in a thread (0: none).

    Raises :class:`VisionError` on open when the file is missing, is not a video, has no video
    stream, declares no frame rate or decodes no first frame; and while iterating when the
    stream ends (or fails to decode) before ``info.frame_count`` frames less
    :data:`TRUNCATION_TOLERANCE`.
    """

    def __init__(self, path: Path, prefetch: int = 0):
        path = Path(path)
        self._prefetch = max(0, int(prefetch))
        if not path.exists():
            raise VisionError(f"{path}: no such video file")
        if path.is_dir():
            raise VisionError(f"{path} is a folder; give a video file")
        try:
            container = av.open(str(path))
        except (av.FFmpegError, UnicodeDecodeError):
            raise _not_a_video(path) from None
        self._container = container
        try:
            if not container.streams.video:
                if container.streams.audio:
                    raise VisionError(f"{path}: this file holds only audio, no video stream; "
                                      f"give a video file")
                raise _not_a_video(path)  # a header cut short, or not a media file
            stream = container.streams.video[0]
            stream.thread_type = "AUTO"  # frame and slice threads, all cores
            rate = stream.average_rate or stream.guessed_rate or stream.base_rate
            fps = float(rate) if rate else 0.0
            count = int(stream.frames or 0)
            if count and stream.duration and stream.time_base and fps > 0:
                # An edit list (a phone's trim, `ffmpeg -ss ... -c copy`) keeps samples it never
                # shows: the frames played are the duration's, not the sample count.
                shown = round(float(stream.duration * stream.time_base) * fps)
                count = min(count, shown) if shown > 0 else count
            if count == 0:  # a raw stream (.h264) or a container without an index
                log.info("%s: the video does not say how many frames it has", path)
            # The first frame tells the size as displayed (phones store a rotation). A file
            # that declares frames but decodes none is truncated: iterating it says so.
            self._packets = container.decode(stream)
            first = self._next_raw()
            if first is None and count == 0:
                raise VisionError(f"{path}: no frame of this video can be decoded; the file "
                                  f"is damaged or truncated (copy or export it again)")
            rotation = round(first.rotation or 0) % 360 if first is not None else 0
            if rotation not in (0, *_ROTATE):
                log.warning("%s: display rotation %d degrees is not a multiple of 90; ignored",
                            path, rotation)
                rotation = 0
            cc = stream.codec_context
            w, h = (first.width, first.height) if first is not None else (cc.width, cc.height)
            if rotation in (90, 270):
                w, h = h, w
            if not (np.isfinite(fps) and fps > 0) or w <= 0 or h <= 0:
                raise VisionError(f"{path}: the video declares {fps:g} fps, {w}x{h} px; it is "
                                  f"damaged or not a video file")
        except BaseException:
            container.close()
            raise
        self.info = VideoInfo(str(path), (w, h), fps, count, _fourcc(stream), rotation)
        self._first = first
        self._source: Iterator[tuple[dict[str, np.ndarray], float | None]] | None = None
        self._started = False
        self._closed = False

    def __enter__(self) -> VideoReader:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        source, self._source = self._source, None
        if source is not None:
            source.close()  # stops and joins a prefetch thread before the decoder goes
        if not self._closed:
            self._closed = True
            self._first = None
            self._container.close()

    def __iter__(self) -> Iterator[Frame]:
        if self._started or self._closed:
            raise VisionError(f"{self.info.path}: a VideoReader is read once; open the video "
                              f"again to read it again")
        self._started = True
        return self._frames()

    def _next_raw(self) -> av.VideoFrame | None:
        """The decoder's next frame; None at the end of the stream or at undecodable data."""
        try:
            return next(self._packets)
        except StopIteration:
            return None
        except av.FFmpegError as e:
            log.debug("%s: decoding stops: %s", self._container.name, e)
            return None

    def _pixels(self, raw: av.VideoFrame) -> dict[str, np.ndarray]:
        """A decoded frame's pixels for :class:`Frame`: 4:2:0 planes kept (``yuv``), anything
        else (or a rotated video) converted to ``bgr`` now."""
        rotation = self.info.rotation_deg
        if (raw.format.name == "yuv420p" and rotation == 0 and raw.color_range != _FULL_RANGE
                and raw.width % 2 == 0 and raw.height % 2 == 0):
            # Views of the decoder's buffers (kept alive by the arrays), rows padded to
            # line_size: no copy.
            return {"yuv": tuple(_read_only(np.frombuffer(p, np.uint8).reshape(
                p.height, p.line_size)[:, :p.width]) for p in raw.planes)}
        bgr = raw.to_ndarray(format="bgr24")
        if rotation:
            bgr = cv2.rotate(bgr, _ROTATE[rotation])
        return {"bgr": np.ascontiguousarray(bgr)}

    def _decoded(self) -> Iterator[tuple[dict[str, np.ndarray], float | None]]:
        """(pixels, presentation time in s or None) until the stream ends."""
        raw, self._first = self._first, None
        while raw is not None:
            yield self._pixels(raw), raw.time
            raw = self._next_raw()

    def _prefetched(self) -> Iterator[tuple[dict[str, np.ndarray], float | None]]:
        """:meth:`_decoded` run ahead in a thread (FFmpeg decodes without holding the GIL)."""
        q: queue.Queue = queue.Queue(maxsize=self._prefetch)
        stop = threading.Event()
        end = object()

        def put(item) -> bool:
            while not stop.is_set():
                try:
                    q.put(item, timeout=0.05)
                    return True
                except queue.Full:
                    continue
            return False

        def produce() -> None:
            try:
                for item in self._decoded():
                    if not put(item):
                        return
                put(end)
            except BaseException as e:  # handed to the reader
                put(e)

        worker = threading.Thread(target=produce, name="video-prefetch", daemon=True)
        worker.start()
        try:
            while (item := q.get()) is not end:
                if isinstance(item, BaseException):
                    raise item
                yield item
        finally:
            stop.set()
            with contextlib.suppress(queue.Empty):
                while True:
                    q.get_nowait()
            worker.join()

    def _frames(self) -> Iterator[Frame]:
        info = self.info
        last_t = -np.inf
        use_pts = True
        index = 0
        t_first = None  # times count from the first frame shown (streams may start at 3 s)
        self._source = self._prefetched() if self._prefetch else self._decoded()
        try:
            for pixels, t in self._source:
                if t is not None and np.isfinite(t):
                    if t_first is None:
                        t_first = t
                    t = t - t_first
                if use_pts and not (t is not None and np.isfinite(t) and t > last_t):
                    if index > 0:
                        log.debug("%s: presentation times stop increasing at frame %d; using "
                                  "index / fps", info.path, index)
                    use_pts = False
                if not use_pts:
                    t = max(index / info.fps, last_t + 1.0 / info.fps)
                last_t = t
                yield Frame(index, float(t), **pixels)
                index += 1
        finally:
            self.close()
        if index < info.frame_count * (1.0 - TRUNCATION_TOLERANCE) - 1:
            raise VisionError(f"{info.path}: the video ends after {index} of the "
                              f"{info.frame_count} frames it declares; the file is truncated "
                              f"or damaged (copy or export it again)")

    def read_all(self) -> tuple[np.ndarray, list[np.ndarray]]:
        """All frames: times ``t`` [T] s and the list of T images [H,W,3] uint8 BGR."""
        frames = list(self)
        return np.array([f.t_s for f in frames]), [f.image for f in frames]


def open_video(path: Path, prefetch: int = 0) -> VideoReader:
    """Open a video file for reading (see :class:`VideoReader`); ``prefetch`` > 0 decodes up to
    that many frames ahead in a background thread, overlapping decoding with the caller's work
    (a pose model, say)."""
    return VideoReader(path, prefetch)


def video_info(path: Path) -> VideoInfo:
    """What a video file declares (size, fps, frame count), without decoding it."""
    with VideoReader(path) as r:
        return r.info


# --------------------------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------------------------


def _end_process(proc: subprocess.Popen, timeout_s: float = 2.0) -> None:
    """Stop a child process now and reap it: SIGTERM, a wait of ``timeout_s``, then SIGKILL."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    with contextlib.suppress(OSError, ValueError):
        proc.stdin.close()  # after the end: a flush into a dead pipe only fails


class Mp4Writer:
    """Write BGR frames [H,W,3] uint8 to a browser-playable H.264 MP4 (see the module docstring).

    ``size`` is (width, height) px; every frame must have it. ``crf`` is x264's constant rate
    factor (0 lossless .. 51 worst; 18 is visually lossless), ``preset`` its speed/size
    trade-off. Use as a context manager: the file appears on a clean exit. On any exception,
    KeyboardInterrupt, SystemExit and the CLI's ``Interrupted`` (SIGTERM) included, the ffmpeg
    child is ended (SIGTERM, 2 s, SIGKILL) and reaped, and its temporary file removed: nothing
    is left behind. ffmpeg runs in its own session, so a Ctrl-C reaches it only through us.
    """

    def __init__(self, path: Path, fps: float, size: tuple[int, int], *, crf: int = 18,
                 preset: str = "veryfast"):
        self.path = Path(path)
        if not (np.isfinite(fps) and fps > 0):
            raise VisionError(f"{self.path}: the frame rate must be > 0 fps (got {fps!r})")
        w, h = (int(v) for v in size)
        if w < 2 or h < 2:
            raise VisionError(f"{self.path}: a video is at least 2x2 px (got {w}x{h})")
        if not 0 <= crf <= 51:
            raise VisionError(f"{self.path}: crf runs from 0 (lossless) to 51 (got {crf})")
        self.fps, self.size = float(fps), (w, h)
        self.out_size = (w + w % 2, h + h % 2)
        if self.out_size != self.size:
            log.info("%s: %dx%d padded to %dx%d (yuv420p needs even dimensions)", self.path,
                     w, h, *self.out_size)
        self._crf, self._preset = crf, preset
        self._atomic = None
        self._proc: subprocess.Popen | None = None
        self._stderr = None
        self.frames_written = 0

    def _command(self, tmp: Path) -> list[str]:
        import imageio_ffmpeg

        rate = Fraction(self.fps).limit_denominator(100000)
        return [imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-nostats", "-loglevel",
                "error", "-y", "-f", "rawvideo", "-vcodec", "rawvideo", "-s",
                f"{self.out_size[0]}x{self.out_size[1]}", "-pix_fmt", "bgr24", "-r", str(rate),
                "-i", "-", "-an", "-vcodec", "libx264", "-pix_fmt", "yuv420p",
                "-crf", str(self._crf), "-preset", self._preset,
                "-sws_flags", "accurate_rnd+full_chroma_int", "-movflags", "+faststart",
                "-f", "mp4", str(tmp)]

    def __enter__(self) -> Mp4Writer:
        atomic = atomic_path(self.path)
        try:
            tmp = atomic.__enter__()
        except OSError as e:
            raise VisionError(f"cannot write {self.path}: {e.strerror or e}") from None
        try:
            self._stderr = tempfile.TemporaryFile()
            self._proc = subprocess.Popen(self._command(tmp), stdin=subprocess.PIPE,
                                          stdout=subprocess.DEVNULL, stderr=self._stderr,
                                          start_new_session=True)
        except BaseException as e:
            self._close_stderr()
            atomic.__exit__(type(e), e, e.__traceback__)  # removes the temporary file
            if isinstance(e, OSError):
                raise VisionError(f"cannot write {self.path}: ffmpeg does not start "
                                  f"({e.strerror or e})") from None
            raise
        self._atomic = atomic
        return self

    def _ffmpeg_said(self) -> str:
        """The last line ffmpeg wrote to its stderr, or ''."""
        if self._stderr is None:
            return ""
        self._stderr.seek(0)
        lines = self._stderr.read().decode("utf-8", "replace").strip().splitlines()
        return lines[-1].strip() if lines else ""

    def _close_stderr(self) -> None:
        stderr, self._stderr = self._stderr, None
        if stderr is not None:
            stderr.close()

    def write(self, image: np.ndarray) -> None:
        """Append one frame [H,W,3] uint8 BGR (or [H,W] gray)."""
        if self._proc is None:
            raise RuntimeError("Mp4Writer.write outside its `with` block")
        image = np.asarray(image)
        if image.ndim == 2:
            image = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
        w, h = self.size
        if image.shape != (h, w, 3) or image.dtype != np.uint8:
            raise VisionError(f"{self.path}: frame {self.frames_written} is "
                              f"{image.shape} {image.dtype}; this video takes ({h}, {w}, 3) "
                              f"uint8 BGR frames")
        if self.out_size != self.size:
            image = cv2.copyMakeBorder(image, 0, self.out_size[1] - h, 0, self.out_size[0] - w,
                                       cv2.BORDER_REPLICATE)
        try:
            self._proc.stdin.write(memoryview(np.ascontiguousarray(image)).cast("B"))
        except (BrokenPipeError, ValueError, OSError):
            _end_process(self._proc)
            said = self._ffmpeg_said()
            raise VisionError(f"cannot write {self.path}: ffmpeg stopped at frame "
                              f"{self.frames_written} (exit {self._proc.returncode}"
                              f"{': ' + said if said else ''})") from None
        self.frames_written += 1

    def __exit__(self, exc_type, exc, tb) -> None:
        proc, self._proc = self._proc, None
        atomic, self._atomic = self._atomic, None
        if proc is None or atomic is None:
            return
        try:
            if exc_type is not None:
                _end_process(proc)
            elif self.frames_written == 0:
                _end_process(proc)
                raise VisionError(f"{self.path}: no frames were written; a video needs at "
                                  f"least one")
            else:
                try:
                    proc.stdin.close()  # ffmpeg finishes the file (its index goes first)
                except OSError:
                    pass
                code = proc.wait()
                if code != 0:
                    said = self._ffmpeg_said()
                    raise VisionError(f"cannot write {self.path}: ffmpeg failed (exit {code}"
                                      f"{': ' + said if said else ''})")
        except BaseException as e:  # an error, or an interrupt while ffmpeg finishes
            _end_process(proc)
            self._close_stderr()
            atomic.__exit__(type(e), e, e.__traceback__)  # removes the temporary file
            raise
        self._close_stderr()
        atomic.__exit__(exc_type, exc, tb)  # renamed into place, or removed on an error


def write_video(path: Path, frames: Iterable[np.ndarray], fps: float, **kw) -> Path:
    """Write frames [H,W,3] uint8 BGR (all one size) to a browser-playable H.264 MP4."""
    it = iter(frames)
    try:
        first = np.asarray(next(it))
    except StopIteration:
        raise VisionError(f"{path}: no frames were given; a video needs at least one") from None
    with Mp4Writer(path, fps, (first.shape[1], first.shape[0]), **kw) as out:
        out.write(first)
        for image in it:
            out.write(image)
    return Path(path)


# --------------------------------------------------------------------------------------------
# Inspecting an MP4
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Mp4Info:
    """What an MP4 file holds: the first video stream's ``codec`` (ffmpeg's name, e.g. 'h264')
    and ``pix_fmt`` (e.g. 'yuv420p'), ``size`` (w, h) px, ``fps``; ``boxes`` the top-level MP4
    box types in file order; ``faststart`` whether 'moov' comes before 'mdat'."""

    codec: str
    pix_fmt: str
    size: tuple[int, int]
    fps: float
    boxes: tuple[str, ...]

    @property
    def faststart(self) -> bool:
        b = self.boxes
        return "moov" in b and "mdat" in b and b.index("moov") < b.index("mdat")

    @property
    def browser_playable(self) -> bool:
        return self.codec == "h264" and self.pix_fmt == "yuv420p" and self.faststart


def mp4_boxes(path: Path) -> tuple[str, ...]:
    """The top-level box (atom) types of an ISO-BMFF (MP4/MOV) file, in file order.

    Each box starts with a 32-bit big-endian size and a 4-character type; size 1 means a
    64-bit size follows, size 0 means the box runs to the end of the file.
    """
    path = Path(path)
    boxes: list[str] = []
    with path.open("rb") as f:
        end = f.seek(0, 2)
        pos = 0
        while pos + 8 <= end:
            f.seek(pos)
            size, kind = struct.unpack(">I4s", f.read(8))
            header = 8
            if size == 1:
                (size,) = struct.unpack(">Q", f.read(8))
                header = 16
            elif size == 0:
                size = end - pos
            name = kind.decode("latin-1")
            if size < header or not name.isprintable():
                raise VisionError(f"{path}: not an MP4 file (bad box at byte {pos})")
            boxes.append(name)
            pos += size
    if not boxes or boxes[0] not in ("ftyp", "styp", "moov", "mdat", "free", "wide", "skip"):
        raise VisionError(f"{path}: not an MP4 file (it starts with {boxes[:1]})")
    return tuple(boxes)


_STREAM = re.compile(r"Stream #\d+:\d+.*?: Video: (?P<codec>\w+)[^,]*, (?P<pix>\w+)"
                     r"(?:\([^)]*\))?, (?P<w>\d+)x(?P<h>\d+)")
_FPS = re.compile(r"([\d.]+) fps")


def probe_mp4(path: Path) -> Mp4Info:
    """Codec, pixel format, size and fps of the first video stream (``ffmpeg -i``) and the
    top-level box order of an MP4 file."""
    import imageio_ffmpeg

    path = Path(path)
    if not path.is_file():
        raise VisionError(f"{path}: no such video file")
    boxes = mp4_boxes(path)
    run = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(path)],
                         capture_output=True, text=True, timeout=60, check=False)
    for line in run.stderr.splitlines():
        m = _STREAM.search(line)
        if m:
            fps = _FPS.search(line)
            return Mp4Info(m["codec"], m["pix"], (int(m["w"]), int(m["h"])),
                           float(fps.group(1)) if fps else float("nan"), boxes)
    raise VisionError(f"{path}: ffmpeg finds no video stream in it")
