"""``analyze`` end to end on footage the project renders itself: a swimmer with a known
technique fault (a style edited at run time from the shipped one), filmed through a sample
camera, tracked with the marker pose model, compared with the unmodified reference. The
injected fault must rank first, in the right phase, with the right sign and size; a clean
swimmer must be clean; cycles and stroke rate must match the simulation's."""

from __future__ import annotations

import json
from pathlib import Path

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
    path = tmp_path / f"{Path(style).name}_{joint}_{delta_deg:+g}.yaml"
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


# Injected faults: (style, the style file's joint, degrees added, in the key-poses of these
# phases, the angle that must rank first (either side), its words). In alternating styles the
# right arm mirrors the left's targets, so an l_ edit reaches both arms.
FAULTS = {
    "crawl_head_lifted": ("front_crawl", "neck_flexion", -25.0, None, "head", "lifted"),
    # the pull filmed from the deck: the crawl tuned at the thesis' float (thesis_float/), which
    # rolls its shoulders about 20 degrees and pulls near the image plane; the shipped one's pull
    # is not seen from there (below)
    "crawl_elbow_bent_in_the_pull": ("thesis_float/front_crawl", "l_elbow_flexion", 40.0,
                                     {"pull", "push"}, "elbow", "more bent"),
    "shipped_crawl_elbow_bent_in_the_pull": ("front_crawl", "l_elbow_flexion", 40.0,
                                             {"pull", "push"}, "elbow", "more bent"),
    "fly_elbow_bent_in_the_pull": ("butterfly", "elbow_flexion", 40.0, {"pull", "push"},
                                   "elbow", "more bent"),
}
_cases: dict[str, tuple] = {}


def _fault_case(name: str, tmp_path_factory):
    """(folder, the tracked analysis, the faulty swim, the direct measure): the faulty style
    simulated, rendered, tracked with the marker model and analysed; and the same analysis on
    the exact projection of the faulty swim (the difference measured directly between the two
    trajectories' projected angles, cut into phases by the same detector). Once per module."""
    if name not in _cases:
        style, joint, delta, phases, _, _ = FAULTS[name]
        tmp = tmp_path_factory.mktemp(name)
        edited = edited_style(tmp, style, joint, delta, phases)
        video, cam, model, swim = footage(tmp, edited)
        videos = name == "crawl_head_lifted"  # every output, once
        rep = analyze(video, style, tmp / "out", model=model, camera=cam, videos=videos)
        direct = analyze(video, style, tmp / "direct", camera=cam, videos=False,
                         tracks=exact_tracks(tmp, video, cam))
        _cases[name] = (tmp, rep, swim, direct)
    return _cases[name]


# The butterfly re-posed for issue 11 pulls with its elbows flexed ~90 already: 40 degrees more
# in its pull and push key-poses is not reached under the water's load (the elbow in the pull
# phase moves < 1 degree, in the push 9), and the exact projection (the direct measure) finds
# no elbow fault over its tolerance, only the trunk's 10 degrees in the entry; a straighter
# pull (-40 or -60 in catch and pull: the elbow 30-40 degrees straighter) hides the push and
# exit events from the deck camera. Strict: it fails the suite once the fly's fault is found.
FLY_FAULT_HIDDEN = pytest.mark.xfail(strict=True, reason="issue 11: the re-posed butterfly's "
                                     "injected elbow fault is not found from the deck camera")
# The shipped crawl (tuned at the human float) rolls its shoulders 45 degrees each way and pulls
# under its body: 40 degrees more elbow in its pull and push key-poses is realised as +7 in the
# pull and +33 in the push in 3D, in a plane about 50 degrees from the deck camera's image, and
# neither the tracked footage nor its exact projection (the direct measure) shows an elbow fault
# over the tolerance. The pull of a rolling crawl wants an underwater camera (the side window),
# whose tracked footage does not yet give the stroke's cycles (its hands leave the view above
# the surface). Strict: it fails the suite once the fault is found.
CRAWL_PULL_HIDDEN = pytest.mark.xfail(strict=True, reason="issue 11: the shipped crawl's pull "
                                      "fault is not seen from the deck camera")
_MARKS = {"fly_elbow_bent_in_the_pull": FLY_FAULT_HIDDEN,
          "shipped_crawl_elbow_bent_in_the_pull": CRAWL_PULL_HIDDEN}
_PARAMS = [pytest.param(n, marks=_MARKS[n]) if n in _MARKS else n for n in FAULTS]


@pytest.fixture(scope="module", params=_PARAMS)
def fault(request, tmp_path_factory):
    return request.param, _fault_case(request.param, tmp_path_factory)


@pytest.fixture(scope="module")
def filmed(tmp_path_factory):
    """The shipped crawl with its head lifted 25 degrees, with all its outputs."""
    return _fault_case("crawl_head_lifted", tmp_path_factory)


def _direct(direct, joint: str, phase: str):
    """The direct measure's fault for ``joint`` in any of ``phase``'s parts, or None."""
    truth = {(f.joint, p): f for f in direct.faults for p in f.phase.split("+")}
    return next((truth[(joint, p)] for p in phase.split("+") if (joint, p) in truth), None)


@pytest.mark.slow
def test_the_injected_fault_ranks_first(fault):
    """The injected fault ranks first: on the edited angle, with the right sign and words, in
    a phase where the direct measure finds it, which ranks the same angle first."""
    name, (_, rep, _, direct) = fault
    _, _, _, phases, angle, words = FAULTS[name]
    assert rep.faults, rep.warnings
    top = rep.faults[0]
    if phases is not None:  # in (one of) the phases whose key-poses were edited
        assert phases & set(top.phase.split("+")), top
    assert top.joint in (angle, f"l_{angle}", f"r_{angle}"), [f.text for f in rep.faults]
    assert words in top.text, top.text
    assert direct.faults and direct.faults[0].joint == top.joint, [f.text for f in direct.faults]
    want = _direct(direct, top.joint, top.phase)
    assert want is not None, (top, direct.faults)
    assert np.sign(top.diff_deg) == np.sign(want.diff_deg)


@pytest.mark.slow
def test_the_fault_is_as_large_as_the_direct_measure(fault):
    """Within 5 degrees or 25% (the larger) of the same difference measured directly."""
    _, (_, rep, _, direct) = fault
    top = rep.faults[0]
    want = _direct(direct, top.joint, top.phase)
    assert abs(top.diff_deg - want.diff_deg) <= max(5.0, 0.25 * abs(want.diff_deg)), (top, want)


@pytest.mark.slow
def test_every_output_is_written_and_reads_back(filmed):
    tmp, rep, _, _ = filmed
    for name in ("report.json", "errors.csv", "frames.csv", "report.html", "reference.mp4",
                 "side_by_side.mp4", "overlay.mp4"):
        assert (tmp / "out" / name).is_file(), name
    back = Report.load(tmp / "out" / "report.json")
    assert back.faults[0].text == rep.faults[0].text and back.style == "front_crawl"


def true_events(swim):
    """The events of the simulated swim itself: the same detector on its 3D keypoints seen
    from the side, with their true heights above the water."""
    from app.analysis.angles import sagittal_frame
    from app.analysis.cycles import stroke_period
    from app.analysis.events import detect_events

    names = tuple(swim.keypoint_names)
    pts = sagittal_frame(swim.keypoints, names)
    return detect_events(swim.t, pts, names, stroke_period(swim.t, pts, names),
                         height=swim.keypoints[..., 2])


@pytest.mark.slow
def test_cycles_and_rate_match_the_simulation(filmed):
    """Cycles counted exactly, each boundary within one frame of the swim's own event, the
    mean stroke rate within 2% of the simulated cycle's, speed within 10% of the hips'."""
    _, rep, swim, _ = filmed
    truth_cpm = 60.0 / swim.metadata["cycle_duration_s"]
    assert rep.metrics["stroke_rate_cpm"] == pytest.approx(truth_cpm, rel=0.02)
    frame_s = 1.0 / rep.metrics["fps"]
    true = true_events(swim)[rep.metrics["cycle_event"]]
    bounds = np.array(sorted({c.start_s for c in rep.cycles} | {c.end_s for c in rep.cycles}))
    err = np.array([np.min(np.abs(true - b)) for b in bounds])
    assert err.max() <= frame_s, (rep.metrics["cycle_event"], bounds, true)
    inside = true[(true >= bounds[0] - frame_s) & (true <= bounds[-1] + frame_s)]
    assert rep.metrics["cycles"] == len(inside) - 1 >= 3, (bounds, inside)
    assert rep.metrics["stroke_length_m"] is not None  # calibrated camera
    hips = 0.5 * (swim.keypoint("l_hip") + swim.keypoint("r_hip"))[:, 0]
    speeds = [(hips[b] - hips[a]) / (swim.t[b] - swim.t[a]) for a, b in
              (np.searchsorted(swim.t, [c.start_s, c.end_s]) for c in rep.cycles)]
    assert rep.metrics["speed_mps"] == pytest.approx(float(np.mean(speeds)), rel=0.1)


@pytest.mark.slow
def test_the_rate_holds_with_keypoints_dropped_and_noisy_scores(filmed, tmp_path):
    """A fifth of the keypoints lost and the scores jittered: the stroke rate within 5%."""
    import dataclasses

    from vision.track2d import Track2D

    tmp, _, swim, _ = filmed
    track = Track2D.load(tmp / "out" / "tracks.json")
    rng = np.random.default_rng(7)
    drop = rng.random(track.scores.shape) < 0.2
    scores = np.clip(track.scores + rng.normal(0.0, 0.15, track.scores.shape), 0.05, 1.0)
    noisy = dataclasses.replace(
        track, keypoints=np.where(drop[..., None], np.nan, track.keypoints),
        scores=np.where(drop | (track.scores == 0), 0.0, scores),
        interpolated=track.interpolated & ~drop)
    rep = analyze(tmp / "swim.mp4", "front_crawl", tmp_path / "o", camera=tmp / "swim.camera.toml",
                  tracks=noisy.save(tmp_path / "noisy.tracks.json"), videos=False)
    truth_cpm = 60.0 / swim.metadata["cycle_duration_s"]
    assert rep.metrics["stroke_rate_cpm"] == pytest.approx(truth_cpm, rel=0.05)
    assert rep.metrics["cycles"] >= 3


@pytest.mark.slow
def test_footage_of_another_stroke_is_named(filmed, tmp_path):
    """The crawl's footage analysed as butterfly: the warning says what it looks like."""
    tmp, _, _, _ = filmed
    rep = analyze(tmp / "swim.mp4", "butterfly", tmp_path / "o", camera=tmp / "swim.camera.toml",
                  tracks=tmp / "out" / "tracks.json", videos=False)
    assert any("this footage looks like front crawl or backstroke, not butterfly" in w
               for w in rep.warnings), rep.warnings


@pytest.mark.slow
def test_a_clean_swimmer_is_clean(tmp_path):
    video, cam, model, _ = footage(tmp_path, "front_crawl", seconds=11.0)
    rep = analyze(video, "front_crawl", tmp_path / "out", model=model, camera=cam,
                  videos=False)
    assert rep.faults == [], [f.text for f in rep.faults]


@pytest.mark.slow
def test_the_cli_prints_exactly_its_keys(filmed, tmp_path):
    tmp, _, _, _ = filmed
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
def test_without_a_calibration_it_runs_in_the_image_plane_and_says_so(filmed, tmp_path):
    tmp, _, _, _ = filmed
    rep = analyze(tmp / "swim.mp4", "front_crawl", tmp_path / "o",
                  tracks=tmp / "out" / "tracks.json", videos=False)
    assert rep.warnings[0].startswith("no calibrated camera: angles are measured in the image "
                                      "plane only")
    assert rep.inputs["camera"] == {"calibrated": False}
    assert rep.metrics["stroke_length_m"] is None and rep.metrics["speed_mps"] is None
    assert rep.metrics["cycles"] >= 2
    assert "entry" not in rep.phases  # no water line: entry and exit merge away


def test_faults_rank_by_size_and_consistency_not_by_tolerance():
    """The tolerance decides what is a fault, the size in degrees times the share of cycles
    its rank: a 32-degree elbow (tolerance 20) before a 17-degree trunk (tolerance 10); a
    fault in half the cycles after a smaller one in all of them; within tolerance none."""
    from app.analysis.compare import find_faults
    from app.analysis.config import AnalysisConfig
    from app.analysis.phases import PhaseCut, PhasePlan
    from app.report.report import PhaseSummary

    config = AnalysisConfig.load()
    assert (config.angles["trunk"].tolerance_deg, config.angles["r_elbow"].tolerance_deg,
            config.angles["l_hip"].tolerance_deg) == (10, 20, 15)

    def row(joint, diff, flagged, cycles=4):
        return PhaseSummary("pull", joint, 10.0 + diff, 2.0, 10.0, diff, cycles, flagged, 30,
                            0.9, True)

    summary = [row("trunk", -17.0, 4), row("r_elbow", 32.0, 4), row("l_hip", 20.0, 4),
               row("l_knee", 36.0, 2), row("r_knee", 14.0, 4)]
    t = np.arange(0.0, 4.0, 0.1)
    plan = PhasePlan(("pull",), ("sweep_start",), ())
    cuts = {"l": PhaseCut(plan, np.array([[0.0], [1.0], [2.0], [3.0]]),
                          np.array([1.0, 2.0, 3.0, 3.99]))}
    angles = {n: np.full(len(t), 10.0) for n in config.angles}
    faults = find_faults(summary, config, t, np.arange(len(t)), angles, angles,
                         {n: np.ones(len(t)) for n in config.angles}, cuts)
    assert [f.joint for f in faults] == ["r_elbow", "l_hip", "l_knee", "trunk"]
    assert [f.rank for f in faults] == [1, 2, 3, 4]


def test_phase_shares_of_the_cycle_for_symmetry():
    """Each phase's mean share of its cycle, over the cycles where both its bounds were
    found: what metrics.symmetry compares between the arms."""
    from app.analysis.phases import PhaseCut, PhasePlan

    plan = PhasePlan(("pull", "push", "recovery"), ("sweep_start", "under_shoulder", "exit"),
                     ())
    cut = PhaseCut(plan, np.array([[0.0, 0.3, 0.6], [1.0, 1.2, 1.7], [2.0, np.nan, 2.6]]),
                   np.array([1.0, 2.0, 3.0]))
    np.testing.assert_allclose(cut.phase_shares(), [0.25, 0.4, (0.4 + 0.3 + 0.4) / 3])


@pytest.mark.slow
def test_a_batch_analyses_every_video_of_a_folder_in_parallel(filmed, tmp_path):
    """``analyze --batch``: two copies of the footage and a broken file, on two workers: the
    copies give the single analysis' faults, the broken one a failed row saying why; run
    again, nothing is analysed twice."""
    import csv
    import shutil

    from app.experiments.batch import analyze_batch

    tmp, rep, _, _ = filmed
    folder = tmp_path / "clips"
    folder.mkdir()
    for name in ("a.mp4", "b.mp4"):
        shutil.copy(tmp / "swim.mp4", folder / name)
    (folder / "broken.mp4").write_bytes(b"not a video at all")
    (folder / "notes.txt").write_text("not a video by its name: not looked at")
    options = {"model": tmp / "marker.onnx", "camera": tmp / "swim.camera.toml",
               "videos": False}
    rows = analyze_batch(folder, "front_crawl", tmp_path / "out", options, workers=2)
    assert [r["video"] for r in rows] == ["a.mp4", "b.mp4", "broken.mp4"]
    for r in rows[:2]:
        assert r["status"] == "ok", r
        assert int(r["faults"]) == len(rep.faults) and r["top_fault"] == rep.faults[0].text
        assert Path(r["report_html"]).exists()
    assert rows[2]["status"] == "failed" and "broken.mp4" in rows[2]["error"]
    with open(tmp_path / "out" / "batch.csv", newline="") as f:
        assert [r["video"] for r in csv.DictReader(f)] == ["a.mp4", "b.mp4", "broken.mp4"]
    t = (tmp_path / "out" / "a" / "report.json").stat().st_mtime_ns
    again = analyze_batch(folder, "front_crawl", tmp_path / "out", options, workers=2)
    assert again[:2] == rows[:2]
    assert (tmp_path / "out" / "a" / "report.json").stat().st_mtime_ns == t
