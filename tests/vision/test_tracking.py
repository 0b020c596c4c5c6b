"""vision.tracking: one swimmer kept among several people, gaps filled, left/right swaps repaired,
zero-lag smoothing, and the Track2D JSON file."""

from __future__ import annotations

import json

import numpy as np
import pytest

from common.errors import ConfigError
from vision.errors import VisionError
from vision.keypoints import SKELETON
from vision.person import PersonPose
from vision.smoothing import butterworth
from vision.track2d import Track2D
from vision.tracking import SwimmerTracker, TrackingConfig, build_track, side_pairs

FPS = 30.0
K = len(SKELETON)
IDX = {n: i for i, n in enumerate(SKELETON)}
# A swimmer seen from the side, head to toes along x, left side 20 px above the right.
BODY_X = np.array([0, 15, 30, 30, 60, 60, 90, 90, 100, 100, 70, 70, 110, 110, 150, 150, 160, 160],
                  float)
BODY_Y = np.array([0, 0] + [-20, 20] * 8, float)


def truth(T: int, v=(120.0, 0.0), start=(300.0, 400.0), accel=(0.0, 0.0)) -> np.ndarray:
    """[T,K,2] px of the swimmer moving at v px/s (plus accel px/s^2)."""
    t = np.arange(T)[:, None] / FPS
    x = start[0] + BODY_X[None] + v[0] * t + 0.5 * accel[0] * t**2
    y = start[1] + BODY_Y[None] + v[1] * t + 0.5 * accel[1] * t**2
    return np.stack([x, y], axis=-1)


def pose(kp: np.ndarray, score=0.9, kp_score=0.8) -> PersonPose:
    lo, hi = np.nanmin(kp, 0), np.nanmax(kp, 0)
    return PersonPose(kp.copy(), np.full(K, kp_score), (*lo, *hi), score)


def config(**changes) -> TrackingConfig:
    """The shipped config with sections replaced: config(gaps={"max_frames": 5})."""
    c = TrackingConfig.load()
    return c.model_copy(update={k: getattr(c, k).model_copy(update=v) if isinstance(v, dict)
                                else v for k, v in changes.items()})


def times(T: int) -> np.ndarray:
    return np.arange(T) / FPS


def test_shipped_config_loads_and_bad_values_name_the_line(edited_config):
    c = TrackingConfig.load()
    assert c.gaps.interpolation in ("linear", "cubic") and c.smoothing.filter == "butterworth"
    path, line = edited_config("tracking.yaml", "max_frames: 10", "max_frames: -1")
    with pytest.raises(ConfigError, match=rf"tracking.yaml:{line}: gaps.max_frames: "):
        TrackingConfig.load(path)


def test_side_pairs_cover_every_left_right_name():
    pairs = side_pairs(SKELETON)
    assert len(pairs) == 8
    assert all(SKELETON[r] == "r_" + SKELETON[lft][2:] for lft, r in pairs)


def test_fills_a_five_frame_gap_on_the_true_motion():
    T = 40
    true = truth(T)
    frames = [[pose(true[i])] for i in range(T)]
    for i in range(12, 17):  # the swimmer is missed in 5 frames
        frames[i] = []
    frames[25][0].scores[IDX["l_wrist"]] = 0.05  # one keypoint missed in one frame
    for cfg in (config(smoothing={"filter": "none"}), config()):
        track, rep = build_track(frames, times(T), names=SKELETON, config=cfg)
        assert rep.gaps_filled == K + 1 and rep.points_filled == 5 * K + 1
        assert rep.gaps_left == 0 and rep.frames_seen == T - 5
        assert np.abs(track.keypoints - true).max() < 1.0
        assert track.interpolated[12:17].all() and track.interpolated.sum() == 5 * K + 1
        assert (track.scores[12:17] == 0.8).all()  # the lower score of the gap's ends


def test_gap_longer_than_the_limit_stays_missing():
    T = 40
    true = truth(T)
    frames = [[pose(true[i])] if not 10 <= i < 22 else [] for i in range(T)]
    track, rep = build_track(frames, times(T), names=SKELETON,
                             config=config(gaps={"max_frames": 10}))
    assert rep.gaps_filled == 0 and rep.gaps_left == K
    assert np.isnan(track.keypoints[10:22]).all() and (track.scores[10:22] == 0).all()
    assert rep.reacquired == 1  # lost for 12 frames, then taken again
    assert np.abs(track.keypoints[22:] - true[22:]).max() < 1.0
    _, rep = build_track(frames, times(T), names=SKELETON, config=config(gaps={"max_frames": 12}))
    assert rep.gaps_filled == K and rep.reacquired == 0


def test_cubic_interpolation_follows_curved_motion():
    T = 40
    true = truth(T, v=(60.0, -150.0), accel=(0.0, 400.0))
    frames = [[pose(true[i])] if not 15 <= i < 21 else [] for i in range(T)]
    cfg = dict(smoothing={"filter": "none"})
    cubic, _ = build_track(frames, times(T), names=SKELETON,
                           config=config(gaps={"interpolation": "cubic", "max_frames": 10}, **cfg))
    linear, _ = build_track(frames, times(T), names=SKELETON,
                            config=config(gaps={"interpolation": "linear", "max_frames": 10},
                                          **cfg))
    assert np.abs(cubic.keypoints - true).max() < 0.01
    assert np.abs(linear.keypoints - true)[15:21].max() > 1.0  # a chord of the parabola


def test_repairs_injected_left_right_swaps():
    T = 40
    true = truth(T)
    frames = [[pose(true[i])] for i in range(T)]
    pairs = [(IDX["l_wrist"], IDX["r_wrist"]), (IDX["l_knee"], IDX["r_knee"])]
    for i in range(20, 25):  # the model mislabels the wrists and the knees in 5 frames
        kp = frames[i][0].keypoints
        for a, b in pairs:
            kp[[a, b]] = kp[[b, a]]
    frames[30][0].keypoints[list(IDX[n] for n in SKELETON if n[:2] in ("l_", "r_"))] = \
        true[30][[IDX["r_" + n[2:]] if n.startswith("l_") else IDX["l_" + n[2:]]
                  for n in SKELETON if n[:2] in ("l_", "r_")]]  # a whole-body flip
    track, rep = build_track(frames, times(T), names=SKELETON,
                             config=config(smoothing={"filter": "none"}))
    assert rep.swaps_repaired == 5 * 2 + 8
    assert np.abs(track.keypoints - true).max() < 1e-9
    _, rep = build_track([[pose(true[i])] for i in range(T)], times(T), names=SKELETON)
    assert rep.swaps_repaired == 0


def test_crossing_wrists_are_not_swapped():
    """In a side view the wrists really pass each other: slow enough motion is kept."""
    T = 40
    true = truth(T)
    lw, rw = IDX["l_wrist"], IDX["r_wrist"]
    y = np.linspace(-40, 40, T)  # the left wrist sweeps across the right one (~2 px/frame)
    true[:, lw, 1] = true[:, rw, 1] + y
    track, rep = build_track([[pose(true[i])] for i in range(T)], times(T), names=SKELETON,
                             config=config(smoothing={"filter": "none"}))
    assert rep.swaps_repaired == 0
    np.testing.assert_allclose(track.keypoints, true)


def test_keeps_the_swimmer_when_a_second_person_appears():
    T = 40
    true = truth(T)
    other = truth(T, v=(-60.0, 10.0), start=(900.0, 300.0)) * 1.4 - 150  # larger, nearer
    frames = [[pose(true[i], score=0.7)] for i in range(T)]
    for i in range(10, T):  # a coach walks in, more confident and larger than the swimmer
        frames[i].insert(0, pose(other[i], score=0.95))
    track, rep = build_track(frames, times(T), names=SKELETON,
                             config=config(smoothing={"filter": "none"}))
    assert rep.frames_seen == T and rep.reacquired == 0
    np.testing.assert_allclose(track.keypoints, true)
    # At the start, with both in view, the most confident is taken.
    both = [[pose(true[i], score=0.6), pose(other[i], score=0.9)] for i in range(T)]
    track, _ = build_track(both, times(T), names=SKELETON,
                           config=config(smoothing={"filter": "none"}))
    np.testing.assert_allclose(track.keypoints, other)


def test_crop_box_is_the_padded_keypoint_extent():
    tr = SwimmerTracker(SKELETON, config(selection={"box_padding": 0.25, "max_jump": 0.5}),
                        image_size=(640, 480))
    assert tr.box() is None  # nothing seen yet: the whole frame
    true = truth(2)
    tr.add(0.0, [pose(true[0])])
    x0, y0, x1, y1 = tr.box()
    assert (x0, x1) == pytest.approx((300 - 40, min(640, 460 + 40)))
    assert (y0, y1) == pytest.approx((380 - 10, 420 + 10))
    tr.add(1 / FPS, [])
    assert tr.box() is None  # not seen in the last frame


def test_smoothing_reduces_jitter_and_keeps_a_clean_line():
    T = 90
    t = times(T)
    line = np.stack([200 + 150 * t, 300 - 40 * t], axis=-1)  # 5 px/frame
    kept = butterworth(line, FPS, 6.0, 2)
    assert np.abs(kept - line).max() < 0.5  # no lag, no bias at the ends
    noise = np.random.default_rng(3).normal(0, 2.0, line.shape)
    smooth = butterworth(line + noise, FPS, 6.0, 2)
    rms_raw = np.sqrt(np.mean(noise**2))
    rms_smooth = np.sqrt(np.mean((smooth - line) ** 2))
    assert rms_smooth < 0.75 * rms_raw  # white noise: ~sqrt(6 Hz / 15 Hz)
    jitter = lambda x: np.abs(np.diff(x, 2, axis=0)).mean()  # noqa: E731
    assert jitter(smooth) < 0.2 * jitter(line + noise)
    gappy = line + noise
    gappy[40:45] = np.nan  # runs are filtered apart; NaN stays NaN
    out = butterworth(gappy, FPS, 6.0, 2)
    assert np.isnan(out[40:45]).all() and np.isfinite(out[:40]).all()
    with pytest.raises(VisionError, match=r"cutoff_hz = 20 Hz must lie between 0 and half the "
                                          r"frame rate \(15 Hz at 30 fps\)"):
        butterworth(line, FPS, 20.0, 2)


def test_tracking_smooths_a_noisy_swimmer():
    T = 60
    true = truth(T)
    rng = np.random.default_rng(7)
    frames = [[pose(true[i] + rng.normal(0, 1.5, (K, 2)))] for i in range(T)]
    raw, _ = build_track(frames, times(T), names=SKELETON,
                         config=config(smoothing={"filter": "none"}))
    smooth, _ = build_track(frames, times(T), names=SKELETON)
    err = lambda tr: np.sqrt(np.mean((tr.keypoints - true) ** 2))  # noqa: E731
    # white noise through the zero-lag filter (forward and back: |H|^4) keeps the root of the
    # mean of |H|^4 over 0..fps/2 of its rms: 0.77 at the shipped 10 Hz and 30 fps, 0.62 at 6
    from scipy.signal import butter, sosfreqz

    s = TrackingConfig.load().smoothing
    _, h = sosfreqz(butter(s.order, s.cutoff_hz, fs=FPS, output="sos"), worN=4096, fs=FPS)
    kept = float(np.sqrt(np.mean(np.abs(h) ** 4)))
    assert kept < 0.85 and err(smooth) < 1.05 * kept * err(raw), (kept, err(smooth), err(raw))


def test_track2d_json_round_trip(tmp_path):
    T = 12
    true = truth(T)
    frames = [[pose(true[i])] if i != 5 else [] for i in range(T)]
    frames[8][0].keypoints[IDX["l_toe"]] = np.nan  # a layout without toes
    track, _ = build_track(frames, times(T), names=SKELETON, source="clip.mp4",
                           model="tiny-hrnet", camera="side_window")
    path = tmp_path / "tracks.json"
    track.save(path)
    back = Track2D.load(path)
    assert back.names == SKELETON and back.source == "clip.mp4"
    assert (back.model, back.camera) == ("tiny-hrnet", "side_window")
    np.testing.assert_allclose(back.t, track.t)
    np.testing.assert_allclose(back.keypoints, track.keypoints, atol=1e-4, equal_nan=True)
    np.testing.assert_allclose(back.scores, track.scores, atol=1e-5)
    assert (back.interpolated == track.interpolated).all() and back.interpolated[5].all()
    assert json.loads(path.read_text())["format"] == "strokelab.track2d"
    assert "NaN" not in path.read_text()  # strict JSON: missing points are null


def test_track2d_load_errors(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(VisionError, match=r"bad.json:1: not JSON"):
        Track2D.load(bad)
    bad.write_text(json.dumps({"t": [0.0]}))
    with pytest.raises(VisionError, match="not a strokelab track file"):
        Track2D.load(bad)
    d = Track2D(times(2), truth(2), np.ones((2, K)), SKELETON).to_dict()
    d["scores"] = [[1.0] * 3] * 2
    bad.write_text(json.dumps(d))
    with pytest.raises(VisionError, match=r"bad.json: scores are \(2, 3\); they must be "
                                          r"\(2, 18\)"):
        Track2D.load(bad)
    with pytest.raises(VisionError, match="no such track file"):
        Track2D.load(tmp_path / "none.json")
    with pytest.raises(VisionError, match="a pose has keypoints"):
        build_track([[PersonPose(np.zeros((17, 2)), np.ones(17), (0, 0, 1, 1), 1.0)]], [0.0],
                    names=SKELETON)


def test_low_frame_rate_is_left_unsmoothed():
    T = 20
    true = truth(T)
    noisy = true + np.random.default_rng(1).normal(0, 1.0, true.shape)
    t = np.arange(T) / 10.0  # 10 fps: nothing above 5 Hz is sampled, below cutoff_hz (10 Hz)
    track, rep = build_track([[pose(noisy[i])] for i in range(T)], t, names=SKELETON)
    assert not rep.smoothed
    np.testing.assert_allclose(track.keypoints, noisy)
    _, rep = build_track([[pose(noisy[i])] for i in range(T)], times(T), names=SKELETON)
    assert rep.smoothed
