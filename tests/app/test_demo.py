"""``strokelab demo`` end to end: a simulated swimmer with a known fault (the head lifted 35
degrees, which the deck camera sees) rendered from the deck camera with markers, tracked with
the marker pose model, recovers the visible ground-truth keypoints within 2 px median and 5 px
at the 95th percentile, and the comparison with the reference puts the known fault first."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.pipeline.demo import SUMMARY_KEYS, run_demo, track_errors
from vision.keypoints import SKELETON
from vision.track2d import Track2D


@pytest.mark.slow
def test_demo_tracks_the_markers_within_the_bar(tmp_path):
    s = run_demo(tmp_path / "demo", distance_m=10.0, size=(1280, 720))
    assert tuple(k for k in SUMMARY_KEYS if k in s) == SUMMARY_KEYS
    for key in ("trajectory", "video", "truth", "camera", "model", "track"):
        assert (tmp_path / "demo").joinpath(s[key].split("/")[-1]).exists(), key
    assert s["fault_found"] and s["faults"][0].startswith("Head") and "lifted" in s["faults"][0], s
    assert (tmp_path / "demo" / "comparison" / "report.html").is_file()
    assert s["visible_keypoints"] > 500
    assert s["tracked_keypoints"] > 0.9 * s["visible_keypoints"]
    assert s["median_error_px"] < 2.0 and s["p95_error_px"] < 5.0, json.dumps(s)


def test_track_errors_counts_only_visible_tracked_points():
    t = np.arange(3) / 30.0
    truth_kp = np.zeros((3, 18, 2))
    vis = np.zeros((3, 18))
    vis[:, :4] = 1.0
    truth = Track2D(t, truth_kp, vis, SKELETON)
    kp = np.full((3, 18, 2), 50.0)  # far off where not visible: must not count
    kp[:, :4] = [3.0, 4.0]  # 5 px off where visible
    kp[0, 0] = np.nan  # one visible point the track lost
    track = Track2D(t, kp, np.ones((3, 18)), SKELETON)
    e = track_errors(track, truth)
    assert (e["n"], e["tracked"]) == (12, 11)
    assert e["median_px"] == pytest.approx(5.0) and e["p95_px"] == pytest.approx(5.0)


def test_the_summary_names_the_fault_the_demo_injects():
    """The human summary says which fault the swimmer has, from the demo's own FAULT (it once
    named an elbow fault after the demo had moved to the head)."""
    from app.cli.demo import _demo_lines
    from app.pipeline.demo import FAULT

    s = {k: "x" for k in SUMMARY_KEYS} | {
        "tracked_keypoints": 9, "visible_keypoints": 10, "frames": 3, "median_error_px": 0.4,
        "p95_error_px": 3.2, "faults": ["Head 23° lifted ..."], "fault_found": True,
        "total_s": 48.0}
    joint, delta, poses = FAULT
    text = _demo_lines(s)
    assert f"its {joint} {delta:+g} deg in " in text and "elbow" not in text
    assert "every key-pose" in text if poses is None else all(p in text for p in poses)
