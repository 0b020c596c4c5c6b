"""report.html and errors.csv from a Report and a FrameTable the test builds itself.

The data are synthetic but consistent: a simulated front-crawl swim seen from the side is the
reference; the "observed" swimmer is the same swim with a known fault injected (the left elbow
+35 degrees through the pull and the push) and a little noise. Cycles and phases come from the
project's own event detector; the per-phase table, summary and faults are aggregated here the
way the comparison defines them (circular means per cycle x phase, a fault beyond the tolerance
in at least half the cycles). The head is declared unmeasurable from this view.
"""

from __future__ import annotations

import base64
import csv
import dataclasses
import html
import io
import re
import shutil
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from app.analysis.angles import (
    circular_mean_deg,
    circular_std_deg,
    joint_angles,
    sagittal_frame,
)
from app.analysis.config import AnalysisConfig
from app.analysis.cycles import cycles_at, stroke_period
from app.analysis.events import detect_events
from app.report.frames import FrameTable
from app.report.html import angle_label, write_html
from app.report.report import AngleInfo, CycleRow, Fault, PhaseRow, PhaseSummary, Report
from app.report.tables import ERRORS_COLUMNS, write_errors_csv

PHASES = ["entry", "catch", "pull", "push", "exit", "recovery"]
# the event that starts each phase (the exit phase: the hand leaving, 8 % of a cycle)
STARTS = [("entry", "entry"), ("sweep_start", "catch"), ("under_shoulder", "pull"),
          ("past_hip", "push"), ("exit", "exit")]
FAULT_JOINT, FAULT_PHASES, FAULT_DEG = "l_elbow", ("pull", "push"), 35.0
UNMEASURABLE = "head"


def _labels(t: np.ndarray, ev, side: str, period: float) -> list[str]:
    marks = []
    for event, phase in STARTS:
        marks += [(x, phase) for x in ev[f"{side}_{event}"]]
        if event == "exit":
            marks += [(x + 0.08 * period, "recovery") for x in ev[f"{side}_{event}"]]
    marks.sort()
    times = np.array([m[0] for m in marks])
    idx = np.searchsorted(times, t, side="right") - 1
    return [marks[i][1] if i >= 0 else "" for i in idx]


def _px(points_m: np.ndarray) -> np.ndarray:
    """[T,K,2] side-view pixels of a 640 x 360 image that follows the swimmer."""
    x = points_m[..., 0] - np.nanmean(points_m[..., 0], axis=1, keepdims=True)
    return np.stack([320 + 140 * x, 150 - 140 * points_m[..., 2]], axis=-1)


def _jpeg(obs: np.ndarray, ref: np.ndarray, names: tuple[str, ...], colour) -> bytes:
    img = np.full((360, 640, 3), (235, 215, 180), np.uint8)  # pool water, BGR
    cv2.line(img, (0, 150), (640, 150), (120, 90, 40), 2)
    bones = [("head", "neck"), ("neck", "l_shoulder"), ("l_shoulder", "l_elbow"),
             ("l_elbow", "l_wrist"), ("l_shoulder", "l_hip"), ("l_hip", "l_knee"),
             ("l_knee", "l_ankle"), ("l_ankle", "l_toe"), ("r_shoulder", "r_elbow"),
             ("r_elbow", "r_wrist"), ("r_hip", "r_knee"), ("r_knee", "r_ankle")]
    for pts, c in ((ref, (0, 94, 213)), (obs, colour)):
        for a, b in bones:
            pa, pb = pts[names.index(a)], pts[names.index(b)]
            cv2.line(img, tuple(int(v) for v in pa), tuple(int(v) for v in pb), c, 4,
                     cv2.LINE_AA)
    ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, 80])
    assert ok
    return buf.tobytes()


def build(seconds: float = 14.0, seed: int = 0, style: str = "front_crawl"):
    from sim import SwimConfig, simulate

    tr = simulate(SwimConfig(style=style, seconds=seconds))
    names = tuple(tr.keypoint_names)
    pts = sagittal_frame(tr.keypoints, names)
    cfg = AnalysisConfig.load()
    reference = joint_angles(pts, names, cfg, supine=style == "backstroke")
    period = stroke_period(tr.t, pts, names)
    ev = detect_events(tr.t, pts, names, period, height=tr.keypoints[..., 2])
    cyc = cycles_at(ev["l_entry"], "l_entry", period)
    t = np.asarray(tr.t, float)
    T = len(t)
    cycle = cyc.index(t)
    left = [p if c >= 0 else "" for p, c in zip(_labels(t, ev, "l", period), cycle, strict=True)]
    right = [p if c >= 0 else "" for p, c in zip(_labels(t, ev, "r", period), cycle,
                                                 strict=True)]
    rng = np.random.default_rng(seed)
    observed = {k: v + rng.normal(0, 2.0, T) for k, v in reference.items()}
    faulty = np.array([p in FAULT_PHASES for p in left])
    observed[FAULT_JOINT] = observed[FAULT_JOINT] + FAULT_DEG * faulty
    px = _px(tr.keypoints)
    score = np.full((T, len(names)), 0.9)
    frames = FrameTable(
        frame=np.arange(T), t=t, cycle=cycle, phase=left,
        phase_fraction=np.where(cycle >= 0, 0.5, np.nan), r_phase=right,
        r_phase_fraction=np.where(cycle >= 0, 0.5, np.nan), ref_t=t.copy(),
        ref_frame=np.arange(T), observed=observed, reference=dict(reference), names=names,
        obs_px=px, ref_px=px.copy(), obs_score=score)

    angles = {n: AngleInfo(a.tolerance_deg, n != UNMEASURABLE,
                           72.0 if n == UNMEASURABLE else 8.0, a.range_deg, a.arm)
              for n, a in cfg.angles.items()}
    table, summary, faults = [], [], []
    for name in angles:
        labels = right if angles[name].arm == "r" else left
        lab = np.array(labels)
        err = frames.error(name)
        for p in PHASES:
            per = []
            for c in range(cyc.count):
                m = (cycle == c) & (lab == p)
                if not m.any():
                    continue
                row = PhaseRow(c, p, name, circular_mean_deg(observed[name][m]),
                               circular_mean_deg(reference[name][m]),
                               circular_mean_deg(err[m]), int(m.sum()), 0.9)
                table.append(row)
                per.append(row)
            if not per:
                continue
            diffs = np.array([r.diff_deg for r in per])
            flagged = int((np.abs(diffs) > angles[name].tolerance_deg).sum())
            s = PhaseSummary(p, name, circular_mean_deg(np.array([r.observed_deg for r in per])),
                             circular_std_deg(np.array([r.observed_deg for r in per])),
                             circular_mean_deg(np.array([r.reference_deg for r in per])),
                             circular_mean_deg(diffs), len(per), flagged,
                             sum(r.frames for r in per), 0.9, angles[name].measurable)
            summary.append(s)
            if s.measurable and flagged >= 0.5 * len(per):
                m = (cycle >= 0) & (lab == p)
                k = int(np.flatnonzero(m)[np.argmax(np.abs(err[m]))])
                word = "more bent" if s.diff_deg > 0 else "straighter"
                faults.append(Fault(
                    0, name, p, s.observed_mean_deg, s.reference_deg, s.diff_deg,
                    angles[name].tolerance_deg, flagged, len(per),
                    f"{angle_label(name)} {abs(s.diff_deg):.0f}° {word} than the reference "
                    f"during the {p}, in {flagged} of {len(per)} cycles", k, float(t[k])))
    faults.sort(key=lambda f: -abs(f.diff_deg) * f.cycles_flagged / f.cycles)
    faults = [dataclasses.replace(f, rank=i + 1) for i, f in enumerate(faults)]
    cycles = [CycleRow(i, float(a), float(b), int(np.searchsorted(t, a)),
                       int(np.searchsorted(t, b)), 60.0 / (b - a))
              for i, (a, b) in enumerate(zip(cyc.starts_s, cyc.ends_s, strict=True))]
    report = Report(
        style=style,
        inputs={"video": {"path": "/pool/lane4_side.mp4", "sha256": "ab" * 32},
                "tracks": None, "style": {"path": "front_crawl.yaml", "sha256": "cd" * 32},
                "camera": {"path": "side_window.toml", "sha256": "ef" * 32,
                           "calibrated": False},
                "model": {"path": "marker.onnx", "sha256": "01" * 32},
                "reference": {"path": None, "simulated": True, "cycle_s": 1.3},
                "height_m": 1.93},
        metrics={"frames": T, "fps": 1.0 / float(np.median(np.diff(t))),
                 "duration_s": float(t[-1] - t[0]), "cycles": len(cycles),
                 "stroke_rate_cpm": float(np.mean([c.rate_cpm for c in cycles])),
                 "stroke_length_m": None, "speed_mps": None, "speed_cv": None,
                 "kicks_per_cycle": 8.0, "symmetry": None, "breaths": 3},
        cycles=cycles, phases=PHASES, angles=angles, table=table, summary=summary,
        faults=faults,
        warnings=["The camera is not calibrated: angles are measured in the image plane only, "
                  "and stroke length and speed are not measured.",
                  "Head: not measurable from this view (its plane is 72° from the image plane)."],
        outputs={"json": "report.json", "errors": "errors.csv", "frames": "frames.csv"})
    key_frames = {}
    for f in faults:
        k = f.key_frame
        key_frames[k] = (_jpeg(px[k], px[k], names, (178, 114, 0)),
                         _jpeg(px[k], px[k], names, (0, 94, 213)))
    return report, frames, key_frames


@pytest.fixture(scope="module")
def data():
    return build()


@pytest.fixture(scope="module")
def video(tmp_path_factory):
    from vision.video import Mp4Writer

    path = tmp_path_factory.mktemp("vid") / "side_by_side.mp4"
    with Mp4Writer(path, 25.0, (160, 90)) as w:
        for i in range(25):
            img = np.zeros((90, 160, 3), np.uint8)
            cv2.circle(img, (10 + 5 * i, 45), 8, (0, 200, 255), -1)
            w.write(img)
    return path


@pytest.fixture(scope="module")
def written(data, video, tmp_path_factory):
    report, frames, key_frames = data
    out = tmp_path_factory.mktemp("out")
    shutil.copy(video, out / "side_by_side.mp4")
    shutil.copy(video, out / "overlay.mp4")
    t0 = time.perf_counter()
    path = write_html(report, frames, out, key_frames=key_frames,
                      videos={"side_by_side": out / "side_by_side.mp4",
                              "overlay": out / "overlay.mp4"}, max_video_mb=60.0)
    elapsed = time.perf_counter() - t0
    return path, elapsed


def test_the_data_are_what_the_test_says(data):
    report, _, key_frames = data
    assert len(report.cycles) >= 8
    assert report.faults and report.faults[0].joint == FAULT_JOINT
    assert {f.phase for f in report.faults if f.joint == FAULT_JOINT} == set(FAULT_PHASES)
    assert report.faults[0].diff_deg == pytest.approx(FAULT_DEG, abs=3.0)
    assert set(key_frames) == {f.key_frame for f in report.faults}


def test_errors_csv_has_one_row_per_table_row(data, tmp_path):
    report, _, _ = data
    path = write_errors_csv(report, tmp_path / "errors.csv")
    rows = list(csv.reader(io.StringIO(path.read_text())))
    assert tuple(rows[0]) == ERRORS_COLUMNS
    assert rows[0][:10] == ["cycle", "phase", "joint", "observed_deg", "reference_deg",
                            "diff_deg", "frames", "confidence", "tolerance_deg", "flagged"]
    body = rows[1:]
    assert len(body) == len(report.table)
    for r, row in zip(report.table, body, strict=True):
        d = dict(zip(ERRORS_COLUMNS, row, strict=True))
        assert (int(d["cycle"]), d["phase"], d["joint"]) == (r.cycle, r.phase, r.joint)
        assert float(d["diff_deg"]) == pytest.approx(r.diff_deg, abs=0.006)
        tol = report.angles[r.joint].tolerance_deg
        assert float(d["tolerance_deg"]) == tol
        if r.joint == UNMEASURABLE:
            assert (d["flagged"], d["measurable"]) == ("", "false")
        else:
            assert d["flagged"] == ("true" if abs(r.diff_deg) > tol else "false")
    assert any(d == "true" for d in (row[9] for row in body))
    assert not list(tmp_path.glob(".*.tmp"))


def test_errors_csv_leaves_unknown_cells_empty(data, tmp_path):
    report, _, _ = data
    r0 = report.table[0]
    gap = PhaseRow(r0.cycle, r0.phase, r0.joint, None, r0.reference_deg, None, 0, 0.0)
    text = write_errors_csv(dataclasses.replace(report, table=[gap]),
                            tmp_path / "e.csv").read_text()
    row = dict(zip(ERRORS_COLUMNS, text.splitlines()[1].split(","), strict=True))
    assert row["observed_deg"] == row["diff_deg"] == row["flagged"] == ""
    assert row["reference_deg"] != ""


def _without_data_uris(text: str) -> str:
    return re.sub(r"data:[\w/+.-]+;base64,[A-Za-z0-9+/=]+", "data:", text)


def test_the_page_holds_everything_and_loads_nothing(data, written):
    report, _, key_frames = data
    path, _ = written
    text = path.read_text()
    bare = _without_data_uris(text)
    # nothing to load from the network: no http(s) or protocol-relative src/href/url() at all
    assert not re.search(r"""(src|href)\s*=\s*["']?\s*(https?:|//)""", bare, re.I)
    assert not re.search(r"url\(\s*['\"]?\s*(https?:|//)", bare, re.I)
    assert "http://" not in bare and "https://" not in bare
    assert "<script" not in text.lower() and "@import" not in text
    # the fault sentences, and their key frames as images
    for f in report.faults:
        assert html.escape(f.text) in text
    imgs = re.findall(r'<img [^>]*src="data:image/jpeg;base64,([A-Za-z0-9+/=]+)"', text)
    assert len(imgs) == 2 * len(report.faults)
    for obs, _ in key_frames.values():
        assert base64.b64encode(obs).decode() in imgs
    # one SVG plot per measurable angle (and the stroke rate), the unmeasurable one marked
    measurable = [n for n, a in report.angles.items() if a.measurable]
    assert len(re.findall(r'<figure class="plotbox" id="angle-', text)) == len(measurable)
    assert len(re.findall(r"<svg\b", text)) == len(measurable) + 1
    for n in measurable:
        assert f'id="angle-{n}"' in text
    block = re.search(rf'id="angle-{UNMEASURABLE}">(.*?)</div>', text, re.S).group(1)
    assert "not measurable from this view" in block and "<svg" not in block
    assert text.count("not measurable from this view") >= 2  # the plot box and the table row
    # no two elements share an id (several SVGs on one page)
    ids = re.findall(r'\bid="([^"]+)"', text)
    assert len(ids) == len(set(ids))
    # the summary: uncalibrated, so no stroke length; the warnings come first
    assert "no calibrated camera" in text
    assert text.index('id="warnings"') < text.index('id="summary"')
    assert text.count('src="data:video/mp4;base64,') == 2
    assert not list(path.parent.glob(".*.tmp"))


def test_plots_are_fast(written):
    _, elapsed = written
    assert elapsed < 5.0, f"report.html took {elapsed:.2f} s"


def test_a_large_video_is_linked_not_embedded(data, video, tmp_path):
    report, frames, key_frames = data
    shutil.copy(video, tmp_path / "side_by_side.mp4")
    path = write_html(report, frames, tmp_path, key_frames=key_frames,
                      videos={"side_by_side": tmp_path / "side_by_side.mp4"}, max_video_mb=1e-4)
    text = path.read_text()
    assert 'src="side_by_side.mp4"' in text and "too large to embed" in text
    assert "data:video/mp4" not in text


class Offline:
    """A page with every request that is not file: or data: aborted, and what went wrong
    recorded: requests blocked or failed, console errors (a CSP refusal is one), page errors."""

    def __init__(self, browser, path: Path, width: int = 1024, height: int = 1366):
        self.blocked, self.failed, self.errors = [], [], []
        self.page = browser.new_page(viewport={"width": width, "height": height})
        self.page.route("**/*", self._route)
        self.page.on("requestfailed", lambda r: self.failed.append(r.url))
        self.page.on("console", lambda m: self.errors.append(m.text)
                     if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(path.as_uri(), wait_until="load")
        self.page.wait_for_function(
            "() => [...document.querySelectorAll('video')].every(v => v.readyState >= 1 "
            "|| v.error)", timeout=10_000)

    def _route(self, r):
        if r.request.url.startswith(("file:", "data:")):
            r.continue_()
        else:
            self.blocked.append(r.request.url)
            r.abort()

    def videos(self):
        return self.page.eval_on_selector_all(
            "video", "els => els.map(v => [v.readyState, v.error && v.error.code, v.videoWidth])")

    def clean(self) -> bool:
        return not (self.blocked or self.failed or self.errors)


def test_the_page_opens_offline_in_a_headless_browser(data, written, browser, tmp_path):
    path, _ = written
    page = Offline(browser, path)
    sizes = page.page.eval_on_selector_all(
        "svg.plot", "els => els.map(e => [e.getBoundingClientRect().width, "
                    "e.getBoundingClientRect().height])")
    imgs = page.page.eval_on_selector_all("img", "els => els.map(e => [e.complete, "
                                                 "e.naturalWidth])")
    vids = page.videos()
    page.page.screenshot(path=str(tmp_path / "report.png"), full_page=True)
    page.page.set_viewport_size({"width": 768, "height": 1024})
    page.page.screenshot(path=str(tmp_path / "report_portrait.png"))
    page.page.close()
    shots = Path("/tmp/strokelab_report_shots")
    shots.mkdir(exist_ok=True)
    for f in tmp_path.glob("*.png"):
        shutil.copy(f, shots / f.name)
    assert page.clean(), (page.blocked, page.failed, page.errors)
    measurable = sum(a.measurable for a in data[0].angles.values())
    assert len(sizes) == measurable + 1  # the angles and the stroke rate
    assert all(w > 100 and h > 50 for w, h in sizes), sizes
    assert imgs and all(ok and w > 0 for ok, w in imgs), imgs
    assert vids and all(err is None and w == 160 for _, err, w in vids), vids


def test_a_linked_video_plays_and_a_network_load_would_be_caught(data, video, browser,
                                                                  tmp_path):
    """A video over the limit plays from the file beside the page; and the check is real: the
    same page with one image from the network is refused by the page's CSP and reported."""
    report, frames, key_frames = data
    shutil.copy(video, tmp_path / "side_by_side.mp4")
    path = write_html(report, frames, tmp_path, key_frames=key_frames,
                      videos={"side_by_side": tmp_path / "side_by_side.mp4"}, max_video_mb=1e-4)
    page = Offline(browser, path, 768, 1024)
    assert page.clean(), (page.blocked, page.failed, page.errors)
    assert [w for _, err, w in page.videos() if err is None] == [160]
    bad = tmp_path / "bad.html"
    bad.write_text(path.read_text().replace(
        "<main>", '<main><img src="https://example.com/pool.png">', 1))
    page = Offline(browser, bad, 768, 1024)
    assert any("Content Security Policy" in e for e in page.errors), page.errors


def test_a_report_read_back_from_json_makes_the_same_page(data, tmp_path):
    report, frames, key_frames = data
    again = Report.load(report.save(tmp_path / "report.json"))
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = write_html(report, frames, tmp_path / "a", key_frames=key_frames).read_text()
    b = write_html(again, frames, tmp_path / "b", key_frames=key_frames).read_text()
    assert a == b


def test_a_report_with_nothing_to_show_still_makes_a_page(data, tmp_path):
    """No complete cycle, no fault, a missing key frame, markup in the texts: the page says so
    and escapes what it is given."""
    report, frames, _ = data
    empty = dataclasses.replace(
        report, cycles=[], table=[], summary=[], faults=[],
        warnings=["<script>alert(1)</script> fewer than two cycles"],
        metrics={**report.metrics, "stroke_rate_cpm": None, "cycles": 0})
    none = dataclasses.replace(frames, cycle=np.full(len(frames), -1),
                               phase=[""] * len(frames), r_phase=[""] * len(frames))
    text = write_html(empty, none, tmp_path).read_text()
    assert "<script>" not in text and "&lt;script&gt;" in text
    assert "No fault" in text and "<svg" in text  # the (empty) stroke-rate plot
    assert text.count("No samples of this angle") == sum(a.measurable
                                                         for a in report.angles.values())
    one = dataclasses.replace(report, faults=report.faults[:1])
    text = write_html(one, frames, tmp_path, key_frames={}).read_text()
    assert "No key frame image" in text and "<img" not in text


def test_left_right_symmetry_and_breaths_are_shown_or_said_not_measured(data, tmp_path):
    """The summary names the phase whose share of the cycle differs most between the arms;
    without symmetry or breaths it says "not measured", never leaves the figure out."""
    from app.report.html import render_html

    report, frames, _ = data
    sym = {"pull": {"left_pct": 22.0, "right_pct": 23.1},
           "push": {"left_pct": 14.2, "right_pct": 19.8},
           "recovery": {"left_pct": None, "right_pct": 40.0}}
    both = dataclasses.replace(report, metrics={**report.metrics, "symmetry": sym,
                                                "breaths": None})
    text = render_html(both, frames, tmp_path)
    assert "14 / 20 %" in text and "of the cycle in the push, where the arms differ most" in text
    assert "breathing is not detected yet" in text
    none = dataclasses.replace(report, metrics={**report.metrics, "symmetry": None})
    assert "needs each arm&#x27;s phases from its own events" in render_html(none, frames,
                                                                            tmp_path)
