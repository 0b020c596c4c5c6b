"""The comparison's videos (app/report/video.py) on footage the project renders itself: a 3 s
front-crawl swim through the sample side-window camera at 480x270, its truth track as the
observed skeleton, the same swim placed and time-warped as the reference.

Checked: every output is H.264 yuv420p with the table's frame count and the right size; the
reference video's frames are run_render's frames of the same trajectory (the empty pool where
no reference frame is matched); the side-by-side's panels are the two videos (scaled); in the
overlay the reference joints are tinted by the ghost colour and a joint with a large injected
error is red, one within tolerance green; mismatched input gives its exact message before
anything is written; an interrupt leaves nothing behind."""

from __future__ import annotations

import dataclasses
import signal

import cv2
import numpy as np
import pytest

from app.analysis.angles import joint_angles, swimmer_frame
from app.analysis.config import AnalysisConfig
from app.report import draw
from app.report.frames import FrameTable
from app.report.video import (
    key_frames,
    overlay_video,
    render_reference_video,
    render_skeleton_video,
    side_by_side_layout,
    side_by_side_video,
)
from common.errors import Interrupted, StrokelabError
from common.paths import sample_configs_dir
from vision.video import open_video, probe_mp4, write_video

SIZE = (480, 270)
FPS = 25.0
SHIFT_PX = np.array([22.0, -20.0])  # the reference skeleton, moved off the observed one
PARKED = slice(5, 9)  # reference rows left unmatched (NaN)


def read(path) -> list[np.ndarray]:
    with open_video(path) as r:
        return r.read_all()[1]


def sliced(ft: FrameTable, n: int) -> FrameTable:
    """The table's first ``n`` rows."""
    cut = {f.name: getattr(ft, f.name) for f in dataclasses.fields(ft)}
    for k in ("frame", "t", "cycle", "phase", "phase_fraction", "r_phase", "r_phase_fraction",
              "ref_t", "ref_frame", "obs_px", "ref_px", "obs_score"):
        cut[k] = cut[k][:n]
    cut["observed"] = {k: v[:n] for k, v in ft.observed.items()}
    cut["reference"] = {k: v[:n] for k, v in ft.reference.items()}
    return FrameTable(**cut)


@pytest.fixture(scope="module")
def footage(tmp_path_factory):
    """(folder, observed.mp4, reference.mp4, FrameTable, placed Trajectory, camera)."""
    from app.pipeline.render import run_render
    from sim.swim import SwimConfig, simulate
    from vision.camera import load_camera
    from vision.track2d import Track2D

    d = tmp_path_factory.mktemp("videos")
    tr = simulate(SwimConfig(style="front_crawl", seconds=3.0))
    tr.save(d / "crawl.npz")
    s = run_render(d / "crawl.npz", sample_configs_dir() / "cameras" / "side_window.toml",
                   d / "observed.mp4", size=SIZE, fps=FPS, at_camera=True)
    truth = Track2D.load(d / "observed.truth.json")
    camera = load_camera(d / "observed.camera.toml")
    T = len(truth.t)
    # frame i at the sample of its time (25 fps: every other 20 ms sample), moved as run_render
    # moved it: the placed, time-warped reference of an observed swimmer who is that swim
    idx = np.rint((tr.t[0] + truth.t - tr.t[0]) / (tr.t[1] - tr.t[0])).astype(int)
    np.testing.assert_allclose(tr.t[idx], tr.t[0] + truth.t, atol=1e-9)
    off = np.array(s["offset_m"])
    placed = dataclasses.replace(
        tr, t=truth.t, box_pos=tr.box_pos[idx] + off, box_quat=tr.box_quat[idx],
        keypoints=tr.keypoints[idx] + off, joint_angles=tr.joint_angles[idx],
        key_pose=tr.key_pose[idx], cycle=tr.cycle[idx], torso_density=tr.torso_density[idx])
    placed.box_pos[PARKED] = np.nan
    reference = render_reference_video(placed, camera, d / "reference.mp4", FPS)

    cfg = AnalysisConfig.load()
    names = truth.names
    obs_px = truth.keypoints
    ref_px = obs_px + SHIFT_PX
    observed = joint_angles(swimmer_frame(obs_px, names), names, cfg)
    ref_angles = {k: v.copy() for k, v in observed.items()}
    ref_angles["l_elbow"] -= 50.0  # red: 2.5 x its 20 deg tolerance
    ref_angles["trunk"] += 12.0  # amber: 1.5 x its 8 deg
    phase = [tr.phase_names[k] for k in tr.key_pose[idx]]
    ft = FrameTable(frame=np.arange(T), t=truth.t, cycle=tr.cycle[idx], phase=phase,
                    phase_fraction=np.full(T, 0.5), r_phase=phase[T // 4:] + phase[:T // 4],
                    r_phase_fraction=np.full(T, 0.5), ref_t=tr.t[idx], ref_frame=idx,
                    observed=observed, reference=ref_angles, names=names, obs_px=obs_px,
                    ref_px=ref_px, obs_score=truth.scores)
    return d, d / "observed.mp4", reference, ft, placed, camera


def check_mp4(path, size, frames: int) -> list[np.ndarray]:
    info = probe_mp4(path)
    assert (info.codec, info.pix_fmt, info.size) == ("h264", "yuv420p", tuple(size))
    assert info.faststart and info.fps == pytest.approx(FPS, rel=1e-3)
    images = read(path)
    assert len(images) == frames
    return images


def test_the_reference_video_is_the_render_of_the_same_swim(footage):
    _, observed, reference, ft, _, _ = footage
    obs = read(observed)
    ref = check_mp4(reference, SIZE, len(ft))
    parked = np.zeros(len(ft), bool)
    parked[PARKED] = True
    for i in np.flatnonzero(~parked):
        diff = np.abs(ref[i].astype(int) - obs[i].astype(int))
        assert diff.mean() < 1.0 and np.percentile(diff, 99.9) < 24, (i, diff.mean())
    # unmatched rows: the empty pool, one frame repeated; it differs from the swim only where
    # the swimmer was
    for i in np.flatnonzero(parked)[1:]:
        step = np.abs(ref[i].astype(int) - ref[PARKED.start].astype(int))
        assert step.mean() < 0.1 and np.percentile(step, 99.9) <= 4  # H.264: close, not equal
    i = PARKED.start
    px = ft.obs_px[i]
    lo = np.floor(np.nanmin(px, axis=0) - 40).astype(int)
    hi = np.ceil(np.nanmax(px, axis=0) + 40).astype(int)
    swimmer = np.zeros(ref[i].shape[:2], bool)
    swimmer[max(lo[1], 0):hi[1], max(lo[0], 0):hi[0]] = True
    diff = np.abs(ref[i].astype(int) - obs[i].astype(int)).max(axis=2)
    assert diff[~swimmer].mean() < 1.5 and (diff[~swimmer] > 30).mean() < 0.002, (
        diff[~swimmer].mean(), (diff[~swimmer] > 30).mean())
    assert (diff[swimmer] > 40).mean() > 0.05  # the swimmer is gone


def test_side_by_side_shows_both_videos_and_the_band(footage):
    d, observed, reference, ft, _, _ = footage
    seen = []
    out = side_by_side_video(observed, reference, ft, d / "sbs.mp4",
                             progress=lambda *a: seen.append(a))
    (pw, ph), band = side_by_side_layout(SIZE)
    assert (pw, ph) == SIZE and band == 64  # never enlarged; the band's least height
    images = check_mp4(out, (2 * pw, ph + band), len(ft))
    assert seen[0] == ("side by side", 0, len(ft)) and seen[-1] == ("side by side", len(ft),
                                                                    len(ft))
    obs, ref = read(observed), read(reference)
    below = ph // 4  # under the panels' captions
    for i in (0, 30, len(ft) - 1):
        left = images[i][below:ph, :pw].astype(int)
        right = images[i][below:ph, pw:].astype(int)
        assert np.abs(left - obs[i][below:]).mean() < 1.5
        assert np.abs(right - ref[i][below:]).mean() < 1.5
        assert images[i][ph + 4:, :, :].std() > 5  # text on the band


def test_side_by_side_scales_to_the_width_asked(footage):
    d, observed, reference, ft, _, _ = footage
    out = side_by_side_video(observed, reference, ft, d / "small.mp4", max_width=480)
    (pw, ph), band = side_by_side_layout(SIZE, 480)
    assert (pw, ph) == (240, 136)
    images = check_mp4(out, (480, ph + band), len(ft))
    obs = read(observed)
    want = cv2.resize(obs[40], (pw, ph), interpolation=cv2.INTER_LINEAR)
    assert np.abs(images[40][ph // 4:ph, :pw].astype(int) - want[ph // 4:]).mean() < 3.0
    assert side_by_side_layout((1280, 720)) == ((960, 540), 114)
    assert side_by_side_layout((1921, 1081), 1920)[0] == (960, 540)  # even


def ghost_pixel(ft: FrameTable, i: int, sizes: draw.Sizes) -> tuple[int, int] | None:
    """A reference joint of frame i well inside the image, clear of the observed skeleton
    and of the legend: (x, y) px, or None."""
    obs, ref = ft.obs_px[i], ft.ref_px[i]
    bones = draw.bone_index(ft.names)
    clear = 3 * sizes.joint + 3
    for k in range(len(ft.names)):
        p = ref[k]
        if not (np.isfinite(p).all() and 20 < p[0] < SIZE[0] - 20 and 80 < p[1] < SIZE[1] - 20):
            continue
        a, b = obs[bones[:, 0]], obs[bones[:, 1]]
        ab = b - a
        u = np.clip(((p - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-9), 0, 1)
        dist = np.linalg.norm(a + u[:, None] * ab - p, axis=1)
        if np.nanmin(dist) > clear and np.nanmin(np.linalg.norm(obs - p, axis=1)) > clear:
            return round(float(p[0])), round(float(p[1]))
    return None


def test_overlay_ghost_and_joint_colours(footage):
    d, observed, _, ft, _, _ = footage
    out = overlay_video(observed, ft, d / "overlay.mp4")
    images = check_mp4(out, SIZE, len(ft))
    obs = read(observed)
    sizes = draw.Sizes.for_height(SIZE[1])
    names = ft.names
    tinted = 0
    for i in range(0, len(ft), 5):
        p = ghost_pixel(ft, i, sizes)
        if p is None:
            continue
        x, y = p
        want = 0.45 * obs[i][y, x] + 0.55 * np.array(draw.GHOST)
        assert np.abs(images[i][y, x] - want).max() < 30, (i, p, images[i][y, x], want)
        tinted += 1
    assert tinted >= 5
    sure = ft.obs_score >= 0.3
    red = green = 0
    for i in range(0, len(ft), 3):
        for name, color in (("l_elbow", draw.RED), ("r_elbow", draw.GREEN)):
            k = names.index(name)
            if not sure[i, k] or not np.isfinite(ft.error(name)[i]):
                continue
            x, y = np.rint(ft.obs_px[i, k]).astype(int)
            if not (0 <= x < SIZE[0] and 70 < y < SIZE[1]):
                continue
            got = images[i][y - 1:y + 2, x - 1:x + 2].reshape(-1, 3).mean(axis=0)
            assert np.abs(got - np.array(color)).max() < 45, (name, i, got)
            red += name == "l_elbow"
            green += name == "r_elbow"
    assert red >= 3 and green >= 3


def test_joint_colours_follow_the_tolerances(footage):
    from app.report.video import joint_colors

    _, _, _, ft, _, _ = footage
    cfg = AnalysisConfig.load()
    marks = draw.angle_marks(cfg, ft.names)
    names = ft.names
    assert {n: names[m.vertex] for n, m in marks.items() if m.vertex is not None} == {
        "l_shoulder": "l_shoulder", "r_shoulder": "r_shoulder", "l_elbow": "l_elbow",
        "r_elbow": "r_elbow", "l_hip": "l_hip", "r_hip": "r_hip", "l_knee": "l_knee",
        "r_knee": "r_knee", "l_ankle": "l_ankle", "r_ankle": "r_ankle", "head": "neck"}
    assert marks["trunk"].vertex is None
    assert [names[k] for k in marks["trunk"].tail] == ["l_hip", "r_hip"]
    tol = {n: a.tolerance_deg for n, a in cfg.angles.items()}
    colors, seg = joint_colors(ft, tol, marks)
    ok = np.isfinite(ft.error("l_elbow"))
    assert (colors[ok, names.index("l_elbow")] == draw.RED).all()
    assert (colors[ok, names.index("r_elbow")] == draw.GREEN).all()
    assert (colors[:, names.index("l_wrist")] == draw.NEUTRAL).all()
    assert set(np.unique(seg["trunk"][np.isfinite(ft.error("trunk"))])) == {1}  # amber
    # a looser tolerance turns the elbow amber
    colors, _ = joint_colors(ft, {**tol, "l_elbow": 30.0}, marks)
    assert (colors[ok, names.index("l_elbow")] == draw.AMBER).all()
    e = np.array([0.0, 20.0, 20.5, 40.0, 40.5, -50.0, np.nan])
    assert draw.error_classes(e, 20.0).tolist() == [0, 0, 1, 1, 2, 2, 3]


def test_mismatched_input_is_refused_before_any_work(footage, tmp_path):
    _, observed, reference, ft, placed, camera = footage
    out = tmp_path / "out.mp4"
    T = len(ft)

    def refused(call, message):
        with pytest.raises(StrokelabError) as e:
            call()
        assert str(e.value) == message
        assert sorted(p.name for p in tmp_path.iterdir()) in ([], ["small.mp4"])

    short = sliced(ft, T - 6)
    refused(lambda: overlay_video(observed, short, out),
            f"observed video {observed} has {T} frames but the frame table has {T - 6} rows: "
            f"they come from different videos")
    refused(lambda: side_by_side_video(observed, reference, short, out),
            f"observed video {observed} has {T} frames but the frame table has {T - 6} rows: "
            f"they come from different videos")
    small = tmp_path / "small.mp4"
    write_video(small, [np.zeros((136, 240, 3), np.uint8)] * T, FPS)
    refused(lambda: side_by_side_video(observed, small, ft, out),
            f"reference video {small} is 240x136 px but the observed video is 480x270: render "
            f"the reference through the observed video's camera at its size")
    big = dataclasses.replace(ft, obs_px=ft.obs_px * 4.0, ref_px=ft.ref_px * 4.0)
    with pytest.raises(StrokelabError, match=r"observed video .* is 480x270 px but \d+% of the "
                       r"frame table's observed keypoints lie outside it: the table was made "
                       r"from a video of another size"):
        overlay_video(observed, big, out)
    renumbered = dataclasses.replace(ft, frame=ft.frame + 3)
    refused(lambda: overlay_video(observed, renumbered, out),
            f"the frame table's frame numbers are not 0..{T - 1} in order: the videos take one "
            f"row per observed frame, from the first")
    refused(lambda: overlay_video(observed, ft, out, {"l_elbw": 10.0}),
            "tolerance for 'l_elbw': the frame table has no such angle; it has "
            + ", ".join(ft.angle_names))
    refused(lambda: overlay_video(observed, ft, out, {"l_elbow": 0.0}),
            "tolerance for 'l_elbow': 0.0 degrees; give a number > 0")
    refused(lambda: side_by_side_video(observed, reference, ft, out, angles=["elbow"]),
            "angle 'elbow': the frame table has no such angle; it has "
            + ", ".join(ft.angle_names))
    refused(lambda: overlay_video(tmp_path / "none.mp4", ft, out),
            f"observed video {tmp_path / 'none.mp4'}: no such file")
    refused(lambda: overlay_video(observed, ft, tmp_path / "no" / "o.mp4"),
            f"output video {tmp_path / 'no' / 'o.mp4'}: no such folder {tmp_path / 'no'}")
    refused(lambda: overlay_video(observed, ft, tmp_path / "o.avi"),
            f"output video {tmp_path / 'o.avi'}: the file must end in .mp4 (like video.mp4)")
    backwards = dataclasses.replace(placed, t=placed.t[::-1].copy())
    refused(lambda: render_reference_video(backwards, camera, out, FPS),
            "reference video: the placed reference's times t must be the observed frames' "
            "times, finite and increasing")
    refused(lambda: render_reference_video(placed, camera, out, 0.0),
            "reference video: the frame rate must be > 0 fps (got 0.0)")
    refused(lambda: render_reference_video(placed, camera, out, FPS, size=(481, 270)),
            "reference video: 481x270 px; H.264 in yuv420p needs an even width and height "
            "(the observed video's size is even)")


def test_skeleton_reference_and_key_frames(footage):
    d, observed, reference, ft, _, _ = footage
    out = render_skeleton_video(ft, observed, d / "skeleton.mp4")
    images = check_mp4(out, SIZE, len(ft))
    i, k = 40, ft.names.index("l_hip")
    x, y = np.rint(ft.ref_px[i, k]).astype(int)
    assert np.abs(images[i][y, x].astype(int) - draw.NEUTRAL).max() < 40  # a white joint
    assert np.abs(images[i][5, 5].astype(int) - (200, 170, 120)).max() < 6  # water
    pairs = key_frames(observed, reference, [40, 3, 40], width=240)
    assert set(pairs) == {3, 40}
    obs, ref = read(observed), read(reference)
    for k, (a, b) in pairs.items():
        a, b = (cv2.imdecode(np.frombuffer(x, np.uint8), cv2.IMREAD_COLOR) for x in (a, b))
        assert a.shape == b.shape == (136, 240, 3)
        assert np.abs(a.astype(int) - cv2.resize(obs[k], (240, 136))).mean() < 4
        assert np.abs(b.astype(int) - cv2.resize(ref[k], (240, 136))).mean() < 4
    with pytest.raises(StrokelabError, match=r"key frames 3\.\.500: video .* has frames "
                       r"0\.\.75"):
        key_frames(observed, reference, [3, 500])


@pytest.mark.parametrize("which", ["overlay", "side by side", "reference video"])
def test_an_interrupt_leaves_nothing_behind(footage, tmp_path, which):
    _, observed, reference, ft, placed, camera = footage
    out = tmp_path / "v.mp4"

    def stop(stage, done, total):
        assert stage == which
        if done == 10:
            raise Interrupted(signal.SIGTERM)

    with pytest.raises(Interrupted):
        if which == "overlay":
            overlay_video(observed, ft, out, progress=stop)
        elif which == "side by side":
            side_by_side_video(observed, reference, ft, out, progress=stop)
        else:
            render_reference_video(placed, camera, out, FPS, progress=stop)
    assert list(tmp_path.iterdir()) == []
