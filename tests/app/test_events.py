"""The event detector and the cycle counter on the simulated reference strokes (ground truth:
the state machine's own cycle), seen in 3D from the side and through a calibrated camera: one
detector, the same events either way."""

from __future__ import annotations

import numpy as np
import pytest

from app.analysis.angles import sagittal_frame, swimmer_frame
from app.analysis.cycles import cycles_at, stroke_period
from app.analysis.events import crossings, detect_events
from app.analysis.water import height_m, side_planes_y_m
from common.errors import StrokelabError
from common.paths import sample_configs_dir
from vision.camera import load_camera

STYLES = ("front_crawl", "backstroke", "butterfly", "breaststroke")
ALTERNATING = {"front_crawl", "backstroke"}


@pytest.fixture(scope="module", params=STYLES)
def swim(request):
    from sim import SwimConfig, simulate

    tr = simulate(SwimConfig(style=request.param, seconds=12.0))
    names = tuple(tr.keypoint_names)
    pts = sagittal_frame(tr.keypoints, names)
    period = stroke_period(tr.t, pts, names)
    ev = detect_events(tr.t, pts, names, period, height=tr.keypoints[..., 2])
    return request.param, tr, names, period, ev


def test_the_period_is_the_cycle_of_the_state_machine(swim):
    _, tr, _, period, _ = swim
    assert period == pytest.approx(tr.metadata["cycle_duration_s"], rel=0.02)


def test_each_cycle_holds_one_of_each_arm_event_in_order(swim):
    style, tr, _, period, ev = swim
    c = cycles_at(ev["l_entry"], "l_entry", period)
    assert c.count >= int(12.0 / period) - 3
    steady = c.durations_s[2:]  # after the start from rest; the hand's entry varies a little
    assert steady.mean() == pytest.approx(tr.metadata["cycle_duration_s"], rel=0.03)
    np.testing.assert_allclose(steady, tr.metadata["cycle_duration_s"], rtol=0.08)
    for a, b in zip(c.starts_s, c.ends_s, strict=True):
        for name in ("l_under_shoulder", "l_exit"):
            inside = ev[name][(ev[name] > a) & (ev[name] < b)]
            assert len(inside) == 1, (style, name, a, b, ev[name])
        assert a < ev["l_under_shoulder"][(ev["l_under_shoulder"] > a)][0] < \
            ev["l_exit"][ev["l_exit"] > a][0] < b


def test_the_arms_keep_their_style_timing(swim):
    """Alternating strokes: the right arm enters half a cycle after the left; symmetric
    strokes: together."""
    style, _, _, period, ev = swim
    left, right = ev["l_entry"][2:], ev["r_entry"]
    lag = np.array([(right[right > x] - x).min() / period for x in left if (right > x).any()])
    want = 0.5 if style in ALTERNATING else 0.0
    lag = np.where(lag > 0.75, lag - 1.0, lag)
    np.testing.assert_allclose(lag, want, atol=0.1)


def test_kicks_turn_down_and_up_in_turn(swim):
    _, _, _, _, ev = swim
    down, up = ev["l_kick_down"], ev["l_kick_up"]
    both = sorted([(x, "d") for x in down] + [(x, "u") for x in up])
    kinds = "".join(k for _, k in both)
    assert len(kinds) >= 8 and "dd" not in kinds and "uu" not in kinds


@pytest.mark.parametrize(("style", "events"), [
    ("front_crawl", ("l_sweep_end", "r_sweep_end", "l_under_shoulder", "l_kick_down")),
    ("butterfly", ("l_sweep_end", "r_sweep_end", "l_kick_down", "r_kick_up")),
])
def test_through_a_side_camera_the_same_events(style, events):
    """The swim projected through the sample side-window camera, kept in the middle of its
    view (as a camera that pans with the swimmer): the body-relative events in the image are
    those of the 3D swim, within three samples (a turning point's time is where the hand has
    left it by a share of the trunk length, which perspective scales a little). (Entry and
    exit through the water line carry a perspective bias from the hand's distance off the
    lane's plane: docs/analysis.md.)"""
    from sim import SwimConfig, simulate

    cam = load_camera(sample_configs_dir() / "cameras" / "side_window.toml")
    tr = simulate(SwimConfig(style=style, seconds=10.0))
    names = tuple(tr.keypoint_names)
    hips = tr.keypoints[:, [names.index("l_hip"), names.index("r_hip")], 0].mean(axis=1)
    kp = tr.keypoints + np.array([0.0, -8.75, 0.0])
    kp[..., 0] += (cam.position_m[0] - hips)[:, None]
    px = cam.project(kp.reshape(-1, 3)).reshape(len(kp), -1, 2)
    assert cam.in_frame(px.reshape(-1, 2)).all()
    h = height_m(px, cam, side_planes_y_m(names, -8.75, 1.0)) * 100.0  # cm, like pixels
    pts2 = swimmer_frame(px, names)
    period = stroke_period(tr.t, pts2, names)
    ev2 = detect_events(tr.t, pts2, names, period, height=h)
    pts3 = sagittal_frame(kp, names)
    ev3 = detect_events(tr.t, pts3, names, stroke_period(tr.t, pts3, names),
                        height=kp[..., 2])
    dt = float(np.median(np.diff(tr.t)))
    for name in events:
        # from the second cycle on: the first stroke starts from rest, and a turning point at
        # the record's start stands out by a little more or less than the threshold (the crawl's
        # first right sweep: found in the image, not in 3D)
        a, b = (e[e >= period] for e in (ev3[name], ev2[name]))
        assert len(a) == len(b) and len(a) >= 5, (name, a, b)
        np.testing.assert_allclose(b, a, atol=3 * dt, err_msg=name)


def test_crossings_need_hysteresis_and_dwell():
    t = np.arange(0, 4, 0.01)
    x = np.cos(2 * np.pi * t)  # down through zero at 0.25, 1.25, ...
    x[60:63] = -0.001  # a touch below zero, inside the band: no event
    got = crossings(t, x, band=0.05, downward=True, dwell_s=0.2)
    np.testing.assert_allclose(got, [0.25, 1.25, 2.25, 3.25], atol=1e-3)
    dip = x.copy()
    dip[150:160] = -0.5  # under for 0.1 s in the middle of a high: not an entry
    dip[140:150] = 0.6
    assert len(crossings(t, dip, 0.05, True, dwell_s=0.2)) == 4


def test_the_period_of_a_swimmer_in_view_for_a_few_cycles_only():
    """A side window sees the swimmer for 3.6 s of a 12 s clip: the period is still found
    (every lag needs one period's worth of pairs, not the longest period's)."""
    t = np.arange(0, 12, 1 / 30)
    names = ("l_shoulder", "l_wrist", "r_shoulder", "r_wrist")
    pts = np.zeros((len(t), 4, 2))
    pts[:, 1, 0] = 0.5 * np.cos(2 * np.pi * t / 1.3)
    pts[:, 3, 0] = 0.5 * np.cos(2 * np.pi * (t / 1.3 + 0.5))
    pts[(t < 4.0) | (t > 7.6)] = np.nan
    assert stroke_period(t, pts, names) == pytest.approx(1.3, rel=0.01)
    pts[t > 5.0] = np.nan  # 1 s: not two cycles
    with pytest.raises(StrokelabError, match=r"seen together for 1\.0 s at most; the stroke "
                                             r"period needs at least 1\.2 s"):
        stroke_period(t, pts, names)


def test_the_arms_timing_against_the_reference_names_the_other_strokes(edited_config):
    """Alternating arms against a simultaneous reference (and the reverse) get a warning that
    names the strokes they look like; the same timing on both sides none; a lag between the
    thresholds, or one arm never seen, none either."""
    from app.analysis.config import AnalysisConfig
    from app.analysis.events import Events
    from app.analysis.stroke_kind import arm_lag, mismatch

    check = AnalysisConfig.load().style_check
    left = np.arange(0.0, 10.0, 1.25)
    apart = Events({"l_sweep_end": left, "r_sweep_end": left + 0.6}, period_s=1.25)
    together = Events({"l_sweep_end": left, "r_sweep_end": left + 0.05}, period_s=1.25)
    assert arm_lag(apart, 1.25) == pytest.approx(0.48)
    assert arm_lag(together, 1.25) == pytest.approx(0.04)
    w = mismatch(arm_lag(apart, 1.25), arm_lag(together, 1.25), "butterfly", check)
    assert w == ("the arms move alternately (the right arm 0.48 of a cycle after the left; the "
                 "butterfly reference: 0.04): this footage looks like front crawl or "
                 "backstroke, not butterfly; analyse it with that style")
    assert "looks like butterfly or breaststroke, not front_crawl" in mismatch(
        0.04, 0.48, "front_crawl", check)
    assert mismatch(0.48, 0.5, "front_crawl", check) is None
    assert mismatch(0.25, 0.04, "butterfly", check) is None
    one_arm = Events({"l_sweep_end": left, "r_sweep_end": np.array([])}, period_s=1.25)
    assert arm_lag(one_arm, 1.25) is None and mismatch(None, 0.04, "butterfly", check) is None
    # a near hand hidden under a rolling body for strokes: a left event pairs only with a
    # right one within a period (not 0.09 from one four strokes on), and the other events
    # of the same strokes count too
    hidden = Events({"l_sweep_end": left, "r_sweep_end": left[[0, 4]] + 0.6,
                     "l_under_shoulder": left + 0.3, "r_under_shoulder": left[2:4] + 0.9},
                    period_s=1.25)
    assert arm_lag(hidden, 1.25) == pytest.approx(0.48)
    path, line = edited_config("analysis.yaml", "together_lag: 0.15", "together_lag: 0.4")
    with pytest.raises(StrokelabError, match=rf"analysis.yaml:{line}: style_check.together_lag: "
                                             r"must be below apart_lag \(0.35\)"):
        AnalysisConfig.load(path)
