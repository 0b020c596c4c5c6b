"""``analyze`` end to end on footage the project renders itself: a swimmer with a known
technique fault (a style edited at run time from the shipped one), filmed through a sample
camera, tracked with the marker pose model, compared with the unmodified reference. The
injected fault must rank first, in the right phase, with the right sign and size; a clean
swimmer must be clean; cycles and stroke rate must match the simulation's."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from app.pipeline.analyze import analyze
from app.report.report import Report
from common.errors import StrokelabError
from common.paths import sample_configs_dir
from tests.app.cli_runner import run_cli

CAMERA = sample_configs_dir() / "cameras" / "deck.toml"


def edited_style(tmp_path, style: str, joint: str, delta_deg: float,
                 phases: set[str] | None = None):
    """The shipped style with ``joint``'s target changed by ``delta_deg`` in the key-poses of
    ``phases`` (all when None), written to ``tmp_path``."""
    src = sample_configs_dir() / "styles" / f"{style}.yaml"
    data = yaml.safe_load(src.read_text())
    for pose in data["key_poses"]:
        if phases is None or pose["phase"] in phases:
            pose["targets"][joint] = pose["targets"].get(joint, 0.0) + delta_deg
    path = tmp_path / f"{style}_{joint}_{delta_deg:+g}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def footage(tmp_path, style, seconds: float = 12.0, size=(640, 360), fps: float = 30.0):
    """(video, its camera file, the marker model, the swim): ``style`` simulated, rendered with
    markers through the deck camera, its middle passing the camera."""
    from app.pipeline.render import run_render
    from sim import SwimConfig, simulate
    from vision.pose.marker_model import write_marker_model

    traj = tmp_path / "swim.npz"
    swim = simulate(SwimConfig(style=str(style), seconds=seconds))
    swim.save(traj)
    video = tmp_path / "swim.mp4"
    r = run_render(traj, CAMERA, video, markers=True, fps=fps, size=size, at_camera=True)
    model, _ = write_marker_model(tmp_path / "marker.onnx")
    return video, r["camera"], model, swim


def exact_tracks(tmp_path, video, camera):
    """The render's ground truth as a perfect pose model would give it: every keypoint in
    the frame, exactly projected (the direct measure of the swim's projected angles)."""
    import dataclasses

    from vision.camera import load_camera
    from vision.track2d import Track2D

    truth = Track2D.load(video.with_suffix(".truth.json"))
    cam = load_camera(camera)
    inside = cam.in_frame(truth.keypoints.reshape(-1, 2)).reshape(truth.scores.shape)
    exact = dataclasses.replace(truth, scores=inside.astype(float),
                                keypoints=np.where(inside[..., None], truth.keypoints, np.nan))
    return exact.save(tmp_path / "exact.tracks.json")


@pytest.fixture(scope="module")
def elbow_fault(tmp_path_factory):
    """A crawl with the elbow bent 40 degrees more in the pull and push key-poses (both arms:
    the right mirrors the left), analysed from its tracked footage and from its exact
    projection."""
    tmp = tmp_path_factory.mktemp("elbow")
    style = edited_style(tmp, "front_crawl", "l_elbow_flexion", 40.0, {"pull", "push"})
    video, cam, model, swim = footage(tmp, style)
    rep = analyze(video, "front_crawl", tmp / "out", model=model, camera=cam)
    direct = analyze(video, "front_crawl", tmp / "direct", camera=cam, videos=False,
                     tracks=exact_tracks(tmp, video, cam))
    return tmp, rep, swim, direct


@pytest.mark.slow
def test_an_elbow_bent_in_the_pull_ranks_first(elbow_fault):
    """The injected fault ranks first, on an elbow, more bent, in a phase where the direct
    measure finds it, and as large as the direct measure within 5 degrees or 25%."""
    tmp, rep, _, direct = elbow_fault
    assert rep.faults, rep.warnings
    top = rep.faults[0]
    assert top.joint in ("l_elbow", "r_elbow") and top.diff_deg > 0, top
    assert top.text.startswith(("Left elbow", "Right elbow")) and "more bent" in top.text
    truth = {(f.joint, p): f for f in direct.faults for p in f.phase.split("+")}
    assert direct.faults[0].joint == top.joint  # the direct measure ranks it first too
    match = [truth[(top.joint, p)] for p in top.phase.split("+") if (top.joint, p) in truth]
    assert match, (top, direct.faults)
    for name in ("report.json", "errors.csv", "frames.csv", "report.html", "reference.mp4",
                 "side_by_side.mp4", "overlay.mp4"):
        assert (tmp / "out" / name).is_file(), name
    back = Report.load(tmp / "out" / "report.json")
    assert back.faults[0].text == top.text and back.style == "front_crawl"


@pytest.mark.slow
def test_the_fault_is_as_large_as_the_direct_measure(elbow_fault):
    """Within 5 degrees or 25% (the larger) of the same difference measured directly."""
    _, rep, _, direct = elbow_fault
    top = rep.faults[0]
    truth = {(f.joint, p): f for f in direct.faults for p in f.phase.split("+")}
    want = next(truth[(top.joint, p)] for p in top.phase.split("+") if (top.joint, p) in truth)
    assert abs(top.diff_deg - want.diff_deg) <= max(5.0, 0.25 * abs(want.diff_deg)), (top, want)


@pytest.mark.slow
def test_cycles_and_rate_match_the_simulation(elbow_fault):
    _, rep, swim, _ = elbow_fault
    truth_cpm = 60.0 / swim.metadata["cycle_duration_s"]
    assert rep.metrics["cycles"] >= 2
    assert rep.metrics["stroke_rate_cpm"] == pytest.approx(truth_cpm, rel=0.05)
    assert rep.metrics["stroke_length_m"] is not None  # calibrated camera
    hips = 0.5 * (swim.keypoint("l_hip") + swim.keypoint("r_hip"))[:, 0]
    true = [(hips[b] - hips[a]) / (swim.t[b] - swim.t[a]) for a, b in
            (np.searchsorted(swim.t, [c.start_s, c.end_s]) for c in rep.cycles)]
    assert rep.metrics["speed_mps"] == pytest.approx(float(np.mean(true)), rel=0.1)


@pytest.mark.slow
def test_a_clean_swimmer_is_clean(tmp_path):
    video, cam, model, _ = footage(tmp_path, "front_crawl", seconds=11.0)
    rep = analyze(video, "front_crawl", tmp_path / "out", model=model, camera=cam,
                  videos=False)
    assert rep.faults == [], [f.text for f in rep.faults]


@pytest.mark.slow
def test_the_cli_prints_exactly_its_keys(elbow_fault, tmp_path):
    tmp, _, _, _ = elbow_fault
    r = run_cli("analyze", tmp / "swim.mp4", "--style", "front_crawl", "--tracks",
                tmp / "out" / "tracks.json", "--camera", tmp / "swim.camera.toml",
                "--no-videos", "--out", tmp_path / "o", "--json")
    assert r.exit_code == 0, r.output
    s = json.loads(r.stdout)
    assert list(s) == ["style", "frames", "cycles", "stroke_rate_cpm", "stroke_length_m",
                       "faults", "warnings", "report_html", "report_json"]
    assert set(s["faults"][0]) == {"joint", "phase", "observed_deg", "reference_deg",
                                   "diff_deg", "cycles_flagged", "text"}


def test_model_or_tracks_not_both(tmp_path):
    with pytest.raises(StrokelabError, match=r"give the pose model .* or the tracks"):
        analyze(tmp_path / "v.mp4", "front_crawl", tmp_path / "out")


def test_tracks_of_another_video_are_refused(tmp_path):
    from app.pipeline.analyze import _check_tracks
    from vision.track2d import Track2D
    from vision.video import VideoInfo

    t = np.arange(10) / 30.0
    track = Track2D(t, np.full((10, 18, 2), 100.0), np.ones((10, 18)),
                    tuple(f"k{i}" for i in range(18)))
    info = VideoInfo("v.mp4", (640, 360), 30.0, 12, "avc1")
    with pytest.raises(StrokelabError, match="10 frames, but the video has 12"):
        _check_tracks(track, info, tmp_path / "t.json")
    far = Track2D(t, np.full((10, 18, 2), 1000.0), np.ones((10, 18)),
                  tuple(f"k{i}" for i in range(18)))
    with pytest.raises(StrokelabError, match="beyond the 640x360 px video"):
        _check_tracks(far, VideoInfo("v.mp4", (640, 360), 30.0, 10, "avc1"), tmp_path / "t")


def test_time_map_aligns_phase_fractions():
    from app.analysis.events import Events
    from app.analysis.phases import PhasePlan, cut_phases, time_map

    plan = PhasePlan(("a", "b"), ("sweep_start", "sweep_end"), ())
    obs = Events({"l_sweep_start": np.array([0.0, 1.0, 2.0]),
                  "l_sweep_end": np.array([0.25, 1.25])}, period_s=1.0)
    ref = Events({"l_sweep_start": np.array([0.0, 1.2]), "l_sweep_end": np.array([0.6])},
                 period_s=1.2)
    co, cr = cut_phases(obs, plan), cut_phases(ref, plan)
    assert co.count == 2 and cr.count == 1
    got = time_map(co, cr, 0, np.array([0.0, 0.125, 0.25, 0.625, 1.0, 1.125, 2.5]))
    np.testing.assert_allclose(got[:6], [0.0, 0.3, 0.6, 0.9, 0.0, 0.3])
    assert np.isnan(got[6])


@pytest.mark.slow
def test_without_a_calibration_it_runs_in_the_image_plane_and_says_so(elbow_fault, tmp_path):
    tmp, _, _, _ = elbow_fault
    rep = analyze(tmp / "swim.mp4", "front_crawl", tmp_path / "o",
                  tracks=tmp / "out" / "tracks.json", videos=False)
    assert rep.warnings[0].startswith("no calibrated camera: angles are measured in the image "
                                      "plane only")
    assert rep.inputs["camera"] == {"calibrated": False}
    assert rep.metrics["stroke_length_m"] is None and rep.metrics["speed_mps"] is None
    assert rep.metrics["cycles"] >= 2
    assert "entry" not in rep.phases  # no water line: entry and exit merge away
