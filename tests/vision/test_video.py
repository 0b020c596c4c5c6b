"""vision.video: H.264 MP4 written and read back (frames, times, pixels), what the file holds
(codec, pixel format, moov before mdat, read from the file itself), and clear errors for files
that are not videos or are truncated, with no output left behind by a failed write."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from common.errors import Interrupted
from vision.errors import VisionError
from vision.video import (
    Frame,
    Mp4Writer,
    mp4_boxes,
    open_video,
    probe_mp4,
    video_info,
    write_video,
)

W, H, FPS, N = 96, 64, 25.0, 30


def _frame(i: int) -> np.ndarray:
    """A grey background, a fixed colour bar, and a white disc moving 1.5 px per frame."""
    img = np.full((H, W, 3), 40, np.uint8)
    cv2.rectangle(img, (0, 50), (W - 1, H - 1), (0, 0, 200), -1)  # red in BGR
    cv2.circle(img, (20 + round(1.5 * i), 25), 8, (255, 255, 255), -1, cv2.LINE_AA)
    return img


def _disc_centre(img: np.ndarray) -> np.ndarray:
    g = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)[:48].astype(float) - 40
    g[g < 0] = 0
    ys, xs = np.mgrid[: g.shape[0], : g.shape[1]]
    return np.array([(xs * g).sum(), (ys * g).sum()]) / g.sum()


@pytest.fixture(scope="module")
def video(tmp_path_factory):
    path = tmp_path_factory.mktemp("video") / "moving_disc.mp4"
    write_video(path, (_frame(i) for i in range(N)), FPS)
    return path


def test_reads_back_frames_times_and_pixels(video):
    with open_video(video) as r:
        assert r.info.size == (W, H) and r.info.fps == pytest.approx(FPS)
        assert r.info.frame_count == N
        t, images = r.read_all()
    assert len(images) == N
    np.testing.assert_allclose(t, np.arange(N) / FPS, atol=1e-3)
    for i in (0, 7, N - 1):
        diff = np.abs(images[i].astype(int) - _frame(i).astype(int))
        assert diff.mean() < 2.0, i  # crf 18: visually lossless
        np.testing.assert_allclose(_disc_centre(images[i]), _disc_centre(_frame(i)), atol=0.3)
    assert images[3][58, 40].tolist() == pytest.approx([0, 0, 200], abs=12)


def test_file_is_browser_playable_h264(video):
    info = probe_mp4(video)
    assert (info.codec, info.pix_fmt, info.size) == ("h264", "yuv420p", (W, H))
    assert info.fps == pytest.approx(FPS)
    boxes = mp4_boxes(video)
    assert boxes[0] == "ftyp" and boxes.index("moov") < boxes.index("mdat")
    assert info.faststart and info.browser_playable


def test_odd_size_is_padded_to_even(tmp_path):
    path = tmp_path / "odd.mp4"
    img = np.full((33, 51, 3), 128, np.uint8)
    write_video(path, [img, img, img], 10)
    assert probe_mp4(path).size == (52, 34)
    _, images = open_video(path).read_all()
    assert len(images) == 3 and images[0].shape == (34, 52, 3)
    assert abs(int(images[0][33, 51, 1]) - 128) <= 3  # the padding repeats the edge


def test_truncated_video_is_a_clear_error(video, tmp_path):
    data = video.read_bytes()
    cut = tmp_path / "cut.mp4"
    cut.write_bytes(data[: len(data) // 2])
    r = open_video(cut)  # the index (moov) is at the front, so it opens ...
    assert video_info(cut).frame_count == N
    with pytest.raises(VisionError, match=rf"cut.mp4: the video ends after \d+ of the {N} "
                                          r"frames it declares; the file is truncated"):
        for _ in r:
            pass
    head = tmp_path / "head.mp4"
    head.write_bytes(data[:300])  # ... but not without its index
    with pytest.raises(VisionError, match="cannot read this file as a video"):
        open_video(head)


def test_text_file_named_mp4_is_a_clear_error(tmp_path):
    fake = tmp_path / "clip.mp4"
    fake.write_text("not a video\n" * 50)
    with pytest.raises(VisionError, match=r"clip.mp4: cannot read this file as a video \(not "
                                          r"a video"):
        open_video(fake)
    with pytest.raises(VisionError, match="not an MP4 file"):
        probe_mp4(fake)
    with pytest.raises(VisionError, match="no such video file"):
        open_video(tmp_path / "missing.mp4")


def test_failed_write_leaves_nothing(tmp_path):
    out = tmp_path / "out.mp4"
    with pytest.raises(VisionError, match=r"frame 2 is \(64, 95, 3\) uint8"), \
            Mp4Writer(out, FPS, (W, H)) as w:
        w.write(_frame(0))
        w.write(_frame(1))
        w.write(_frame(2)[:, :95])
    with pytest.raises(RuntimeError, match="boom"), Mp4Writer(out, FPS, (W, H)) as w:
        w.write(_frame(0))
        raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(VisionError, match="no frames"):
        write_video(out, [], FPS)
    assert not out.exists()


def _children() -> set[int]:
    """The pids of this process's children (zombies too: a child not yet reaped is listed)."""
    pids: set[int] = set()
    for task in Path("/proc/self/task").iterdir():
        pids |= {int(p) for p in (task / "children").read_text().split()}
    return pids


def test_any_exception_ends_ffmpeg_and_removes_the_temporary_file(tmp_path):
    before = _children()
    for exc in (RuntimeError("boom"), KeyboardInterrupt(), SystemExit(3), Interrupted(15)):
        with pytest.raises(type(exc)), Mp4Writer(tmp_path / "v.mp4", FPS, (W, H)) as w:
            ffmpeg = w._proc.pid
            assert ffmpeg in _children() - before
            w.write(_frame(0))
            raise exc
        assert list(tmp_path.iterdir()) == [] and _children() == before


_SIGTERM_WRITER = """
import signal, sys, numpy as np
from common.errors import Interrupted
from vision.video import Mp4Writer

def stop(signum, frame):
    raise Interrupted(signum)

signal.signal(signal.SIGTERM, stop)
try:
    with Mp4Writer(sys.argv[1], 25.0, (320, 240)) as w:
        frame = np.zeros((240, 320, 3), np.uint8)
        i = 0
        while True:
            frame[:] = i % 256
            w.write(frame)
            i += 1
            if i == 5:
                print(w._proc.pid, flush=True)
except Interrupted:
    import pathlib
    tasks = pathlib.Path("/proc/self/task").iterdir()
    left = [p for t in tasks for p in (t / "children").read_text().split()]
    print("children", *left, flush=True)
    sys.exit(143)
"""


def test_sigterm_while_writing_leaves_no_file_and_no_ffmpeg(tmp_path):
    """SIGTERM during `render` left `.v.mp4.*.tmp` and a live ffmpeg behind. The CLI turns
    SIGTERM into an exception (common.errors.Interrupted); the writer ends ffmpeg and removes
    its temporary file on it."""
    script = tmp_path / "writer.py"
    script.write_text(_SIGTERM_WRITER)
    out = tmp_path / "out" / "v.mp4"
    out.parent.mkdir()
    root = Path(__file__).resolve().parents[2]
    proc = subprocess.Popen([sys.executable, str(script), str(out)], cwd=root,
                            env={**os.environ, "PYTHONPATH": str(root)},
                            stdout=subprocess.PIPE, text=True)
    try:
        ffmpeg = int(proc.stdout.readline())
        assert list(out.parent.glob(".v.mp4.*.tmp"))  # being written
        proc.send_signal(signal.SIGTERM)
        rest = proc.communicate(timeout=30)[0]
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 143
    assert rest.split() == ["children"]  # ffmpeg ended and reaped before the writer exited
    assert list(out.parent.iterdir()) == []
    with pytest.raises(ProcessLookupError):
        os.kill(ffmpeg, 0)


def test_reader_is_read_once(video):
    r = open_video(video)
    assert sum(1 for _ in r) == N
    with pytest.raises(VisionError, match="read once"):
        iter(r)


def test_prefetching_reader_gives_the_same_frames(video, tmp_path):
    import threading

    t0, images0 = open_video(video).read_all()
    t1, images1 = open_video(video, prefetch=4).read_all()
    np.testing.assert_array_equal(t0, t1)
    assert all(np.array_equal(a, b) for a, b in zip(images0, images1, strict=True))
    before = threading.active_count()
    r = open_video(video, prefetch=2)
    for f in r:
        if f.index == 3:
            break
    r.close()  # stops the decoding thread
    assert threading.active_count() == before
    cut = tmp_path / "cut.mp4"
    data = video.read_bytes()
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(VisionError, match="truncated"):
        open_video(cut, prefetch=3).read_all()


def test_reads_other_containers(tmp_path):
    """Any file OpenCV reads: an MJPEG AVI written by OpenCV, and a raw H.264 stream that does
    not say how many frames it has (times then come from the frame rate)."""
    import imageio_ffmpeg

    avi = tmp_path / "clip.avi"
    w = cv2.VideoWriter(str(avi), cv2.VideoWriter_fourcc(*"MJPG"), 12.0, (W, H))
    for i in range(10):
        w.write(_frame(i))
    w.release()
    with open_video(avi) as r:
        assert (r.info.frame_count, r.info.fps, r.info.fourcc) == (10, 12.0, "MJPG")
        t, images = r.read_all()
    np.testing.assert_allclose(t, np.arange(10) / 12.0, atol=1e-3)
    np.testing.assert_allclose(_disc_centre(images[9]), _disc_centre(_frame(9)), atol=0.3)
    raw = tmp_path / "clip.h264"
    gen = imageio_ffmpeg.write_frames(str(raw), (W, H), pix_fmt_in="bgr24", fps=25,
                                      codec="libx264", macro_block_size=1,
                                      output_params=["-f", "h264"])
    gen.send(None)
    for i in range(8):
        gen.send(_frame(i))
    gen.close()
    with open_video(raw) as r:
        assert r.info.frame_count == 0 and r.info.duration_s is None
        t, images = r.read_all()
    assert len(images) == 8 and np.all(np.diff(t) > 0)


def _colour_disc(size, centre, radius, bgr):
    """Gradients in blue and green, flat red, and one anti-aliased disc."""
    w, h = size
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.stack([60 + 80 * xx / w, 70 + 60 * yy / h, 60 + 0 * xx], axis=2).astype(np.uint8)
    cv2.circle(img, (round(16 * centre[0]), round(16 * centre[1])), round(16 * radius), bgr, -1,
               cv2.LINE_AA, shift=4)
    return img


def _centroid(img, centre, r, channel):
    """Intensity centroid of one channel above its background, in a window around ``centre``."""
    x0, y0 = int(centre[0] - r), int(centre[1] - r)
    sub = img[y0:y0 + 2 * r + 1, x0:x0 + 2 * r + 1, channel].astype(float)
    sub = np.clip(sub - np.median(sub), 0, None)
    yy, xx = np.mgrid[0:sub.shape[0], 0:sub.shape[1]]
    return np.array([(xx * sub).sum() / sub.sum() + x0, (yy * sub).sum() / sub.sum() + y0])


@pytest.mark.parametrize(("A", "size"), [
    (np.array([[2.0, 0, -150.0], [0, 2.0, -60.0]]), (96, 128)),   # zoomed crop
    (np.array([[0.37, 0, 3.2], [0, 0.37, 20.5]]), (97, 75)),       # letterbox, odd size, pad
])
def test_frame_warps_its_yuv_planes_like_its_bgr_image(tmp_path, A, size):
    """Frame.warp on the decoder's 4:2:0 planes gives what warping the converted BGR frame
    gives: the same picture (mean difference under one level), the disc where the map puts it
    (within 0.1 px, bilinear chroma; the BGR path replicates chroma over 2x2 blocks), and the
    pad colour outside the frame."""
    centre = (101.3, 57.6)
    img = _colour_disc((240, 160), centre, 9.0, (40, 40, 230))
    path = write_video(tmp_path / "disc.mp4", [img, img], 25.0, crf=10)
    planes = next(iter(open_video(path)))
    assert planes.yuv is not None and planes.size == (240, 160)
    out = planes.warp(A, size, 114.0)
    assert "image" not in planes.__dict__  # the whole frame was not converted
    ref = cv2.warpAffine(planes.image, A, size, flags=cv2.INTER_LINEAR,
                         borderMode=cv2.BORDER_CONSTANT, borderValue=(114, 114, 114))
    assert out.shape == ref.shape == (size[1], size[0], 3)
    assert np.abs(out.astype(int) - ref).mean() < 1.0
    want = A[:, :2] @ centre + A[:, 2]
    r = int(np.ceil(12 * A[0, 0])) + 2
    np.testing.assert_allclose(_centroid(out, want, r, 2), want, atol=0.1)
    inside = cv2.warpAffine(np.ones((160, 240), np.uint8), A, size) > 0
    if not inside.all():  # the letterbox: grey where the frame is not
        grey = out[cv2.erode((~inside).astype(np.uint8), np.ones((3, 3))) > 0]
        assert np.abs(grey.astype(int) - 114).max() <= 1


def test_frame_holds_planes_or_bgr():
    with pytest.raises(ValueError, match="exactly one of yuv and bgr"):
        Frame(0, 0.0)
    img = _frame(0)
    f = Frame(0, 0.0, bgr=img)
    assert f.size == (W, H) and f.image is img
    np.testing.assert_array_equal(f.warp(np.array([[1.0, 0, 0], [0, 1.0, 0]]), (W, H), 0), img)


def test_rotated_phone_video_is_turned_upright(tmp_path):
    """A phone stores portrait video as landscape frames plus a display rotation: frames come
    out as players show them (the rotation OpenCV also applies), the size as displayed."""
    import imageio_ffmpeg

    img = np.full((H, W, 3), 40, np.uint8)
    img[:10, :20] = 255  # a white block at the top left of the stored frame
    flat = write_video(tmp_path / "flat.mp4", [img, img, img], FPS)
    rotated = tmp_path / "rotated.mp4"
    subprocess_ok = __import__("subprocess").run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-display_rotation", "90", "-i",
         str(flat), "-c", "copy", str(rotated)], check=False)
    assert subprocess_ok.returncode == 0
    with open_video(rotated) as r:
        assert r.info.size == (H, W) and r.info.rotation_deg == 90
        _, images = r.read_all()
    assert images[0].shape == (W, H, 3)
    cap = cv2.VideoCapture(str(rotated))
    ok, shown = cap.read()
    cap.release()
    assert ok and np.abs(images[0].astype(int) - shown).mean() < 1.0
    np.testing.assert_allclose(images[0].astype(int), np.rot90(img).astype(int), atol=12)


def test_audio_only_file_is_a_clear_error(tmp_path):
    import subprocess

    import imageio_ffmpeg

    audio = tmp_path / "whistle.m4a"
    subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-f", "lavfi", "-i",
                    "sine=frequency=1000:duration=0.5", "-c:a", "aac", str(audio)], check=True)
    with pytest.raises(VisionError, match=r"whistle.m4a: this file holds only audio, no video "
                                          r"stream; give a video file"):
        open_video(audio)


def test_plane_colour_map_is_opencvs_bt601_conversion():
    """The matrix Frame.warp applies to warped planes converts like cv2.COLOR_YUV2BGR_I420 (to
    one level, over random limited-range values), so both paths show the same colours."""
    from vision.video import _YUV_TO_BGR

    rng = np.random.default_rng(0)
    y = rng.integers(16, 236, (64, 64), dtype=np.uint8)
    u, v = (rng.integers(16, 241, (32, 32), dtype=np.uint8) for _ in range(2))
    ref = cv2.cvtColor(np.concatenate([y.ravel(), u.ravel(), v.ravel()]).reshape(-1, 64),
                       cv2.COLOR_YUV2BGR_I420)
    def up(c):
        return np.repeat(np.repeat(c, 2, axis=0), 2, axis=1)

    mine = cv2.transform(cv2.merge([y, up(u), up(v)]), _YUV_TO_BGR)
    assert np.abs(mine.astype(int) - ref).max() <= 1


def test_trimmed_and_offset_videos_read_as_players_show_them(tmp_path):
    """A trim by edit list (phones, `ffmpeg -ss ... -c copy`) declares samples it never shows:
    not an error, and the count is what plays; a stream starting at 3 s reads from t = 0."""
    import subprocess

    import imageio_ffmpeg

    ff = imageio_ffmpeg.get_ffmpeg_exe()
    src = write_video(tmp_path / "a.mp4", [_frame(i) for i in range(20)], 25.0)
    trim, late = tmp_path / "trim.mp4", tmp_path / "late.mp4"
    subprocess.run([ff, "-v", "error", "-ss", "0.3", "-i", str(src), "-c", "copy", str(trim)],
                   check=True)
    subprocess.run([ff, "-v", "error", "-i", str(src), "-c", "copy", "-output_ts_offset", "3",
                    str(late)], check=True)
    with open_video(trim) as r:
        t, images = r.read_all()
    assert r.info.frame_count == len(images) == 12
    assert t[0] == 0.0
    with open_video(late) as r:
        t, images = r.read_all()
    assert len(images) == 20
    np.testing.assert_allclose(t, np.arange(20) / 25.0, atol=1e-6)


def test_decoded_planes_are_read_only(video):
    frame = next(iter(open_video(video)))
    with pytest.raises(ValueError, match="read-only"):
        frame.yuv[0][0, 0] = 0


def test_frame_edges_keep_their_colour_in_the_plane_warp(tmp_path):
    """Chroma samples sit half a pixel inside the frame's edge: the plane warp extends them
    rather than fading the outermost pixels toward grey; outside the frame it pads grey."""
    red = np.full((64, 96, 3), (40, 40, 236), np.uint8)
    frame = next(iter(open_video(write_video(tmp_path / "red.mp4", [red, red], 25.0, crf=0))))
    same = frame.warp(np.array([[1.0, 0, 0], [0, 1.0, 0]]), (96, 64), 114.0)
    for y, x in ((0, 0), (0, 95), (63, 0), (63, 95), (0, 40), (30, 0)):
        assert np.abs(same[y, x].astype(int) - (40, 40, 236)).max() <= 2, (y, x)
    shrunk = frame.warp(np.array([[0.5, 0, 20.0], [0, 0.5, 10.0]]), (96, 64), 114.0)
    assert np.abs(shrunk[2, 2].astype(int) - 114).max() <= 1
    assert np.abs(shrunk[12, 22].astype(int) - (40, 40, 236)).max() <= 2
