"""``strokelab report``: the simulation-only report (app/pipeline/simreport.py,
app/report/simhtml.py, app/cli/report.py).

One 25 m front crawl (the command's default swim) is simulated once; the report is made from its
Trajectory file with a small video, and checked against the simulation's own summary, the
style's phases, a headless browser with the network blocked, and the CLI's contract."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from app.pipeline.simreport import FORMAT, MAIN_JOINTS, SUMMARY_KEYS, SimReport, measure
from tests.app.cli_runner import run_cli

STYLE = "front_crawl"


@pytest.fixture(scope="module")
def swim(tmp_path_factory):
    from sim import SwimConfig, simulate

    traj = simulate(SwimConfig(style=STYLE, distance_m=25.0))
    path = tmp_path_factory.mktemp("swim") / "crawl.npz"
    traj.save(path)
    return traj, path


@pytest.fixture(scope="module")
def made(swim, tmp_path_factory):
    """The CLI's --json run on the swim's file: (summary printed, folder)."""
    _, path = swim
    out = tmp_path_factory.mktemp("rep") / "out"
    r = run_cli("report", "--trajectory", path, "--out", out, "--size", "320x180", "--json")
    assert r.exit_code == 0, r.output
    return json.loads(r.stdout), out


def _style(name: str = STYLE):
    from sim.body import build_body
    from sim.config import SwimmerConfig
    from sim.style import load_style

    return load_style(name, build_body(SwimmerConfig.load()))


def test_the_figures_are_the_simulations_own(swim):
    traj, _ = swim
    from sim.metrics import hip_xy

    rep, _ = measure(traj, _style())
    s = traj.metadata["summary"]
    # the speed is the hips' along the lane over the report's steady cycles (the first two
    # left out), the summary's over the cycles after the first: the crawl is still speeding up
    # from rest in its second and third cycles (0.71 and 1.13 m/s, then 1.26-1.31 m/s), so the
    # report's is the higher (1.298 against the summary's 1.256 at 25 m). Taken again from the
    # trajectory over the report's own window:
    a, b = rep.steady["from_s"], rep.steady["to_s"]
    xy = hip_xy(traj)
    at = [np.array([np.interp(x, traj.t, xy[:, k]) for k in range(2)]) for x in (a, b)]
    assert rep.mean_speed_mps == pytest.approx(np.linalg.norm(at[1] - at[0]) / (b - a),
                                               rel=0.002)
    assert s["mean_speed_mps"] < rep.mean_speed_mps < 1.05 * s["mean_speed_mps"]
    assert rep.stroke_rate_cpm == pytest.approx(s["stroke_rate_cpm"], rel=0.02)
    assert rep.stroke_length_m == pytest.approx(rep.mean_speed_mps * 60.0 / rep.stroke_rate_cpm,
                                                rel=0.002)
    assert rep.distance_m == pytest.approx(s["distance_m"], abs=0.01)
    assert rep.cycle_s == traj.metadata["cycle_duration_s"]
    assert rep.period_s == pytest.approx(rep.cycle_s, rel=0.01)
    # the per-cycle figures make the means; roll no more than the whole swim's
    assert np.mean([c.rate_cpm for c in rep.cycles]) == pytest.approx(rep.stroke_rate_cpm,
                                                                      rel=0.005)
    assert rep.roll["pelvis"]["max_deg"] <= s["max_roll_deg"] + 0.1
    assert 0.0 < rep.speed_cv < 0.5 and rep.min_speed_mps < rep.mean_speed_mps
    assert rep.steady["cycles"] >= 8 and rep.steady["skipped"] == 2


def test_the_table_has_every_phase_of_the_style(swim):
    traj, _ = swim
    style = _style()
    rep, _ = measure(traj, style)
    phases = [name for name, _ in style.analysis_phases]
    assert rep.phases == phases
    cells = {(r.joint, r.phase): r for r in rep.table}
    for dof, _ in MAIN_JOINTS:
        for side in "lr":
            for p in phases:
                r = cells[(f"{side}_{dof}", p)]
                assert r.min_deg <= r.mean_deg <= r.max_deg and r.cycles >= 8
    # the right arm takes its own phases, the right leg the left arm's
    assert cells[("r_elbow_flexion", "pull")].arm == "r"
    assert cells[("r_knee_flexion", "pull")].arm == "l"
    # and the values are the trajectory's joint angles in degrees: the left shoulder is
    # overhead at the entry and back by the hip in the push. The crawl's shoulder is a ball
    # joint whose angles are the Euler angles of the upper arm (sim/ball.py: flexion, then
    # abduction, then rotation): the arm overhead is abduction near 150 with flexion near 0
    # (the entry's targets 5.4 / 152.7 / -67.9; measured 7 / 133 at 25 m), the arm by the hip
    # both near 0 (measured 11 / -11 in the push)
    assert cells[("l_shoulder_abduction", "entry")].mean_deg > 120
    assert abs(cells[("l_shoulder_flexion", "entry")].mean_deg) < 30
    assert cells[("l_shoulder_flexion", "push")].mean_deg < 30
    assert cells[("l_shoulder_abduction", "push")].mean_deg < 30


def test_the_json_summary_and_the_files(made):
    s, out = made
    assert tuple(s) == SUMMARY_KEYS
    assert sorted(p.name for p in out.iterdir()) == ["reference.mp4", "sim_report.html",
                                                     "sim_report.json"]
    rep = SimReport.load(out / "sim_report.json")
    d = json.loads((out / "sim_report.json").read_text())
    assert d["format"] == FORMAT
    assert s["report_html"] == str(out / "sim_report.html")
    assert s["mean_speed_mps"] == rep.mean_speed_mps and s["style"] == STYLE
    assert len(rep.key_frames) == len(rep.phases)
    from vision.video import video_info

    info = video_info(out / "reference.mp4")
    assert tuple(info.size) == (320, 180) and info.frame_count > 60


def _without_data_uris(text: str) -> str:
    return re.sub(r"data:[\w/+.-]+;base64,[A-Za-z0-9+/=]+", "data:", text)


def test_the_page_holds_everything(made):
    _, out = made
    text = (out / "sim_report.html").read_text()
    bare = _without_data_uris(text)
    assert "http://" not in bare and "https://" not in bare and "<script" not in text.lower()
    # speed against time and through the cycle, stroke rate, roll, one plot per main joint
    assert len(re.findall(r"<svg\b", text)) == 4 + len(MAIN_JOINTS)
    rep = SimReport.load(out / "sim_report.json")
    imgs = re.findall(r'<img [^>]*src="data:image/jpeg;base64,', text)
    assert len(imgs) == 2 * len(rep.phases)
    assert text.count('src="data:video/mp4;base64,') == 1
    ids = re.findall(r'\bid="([^"]+)"', text)
    assert len(ids) == len(set(ids))
    for p in rep.phases:
        assert f"<th>{p}</th>" in text


def test_the_page_opens_offline_in_a_headless_browser(made, browser, tmp_path):
    _, out = made
    blocked, failed, errors = [], [], []
    page = browser.new_page(viewport={"width": 1024, "height": 1366})

    def route(r):
        if r.request.url.startswith(("file:", "data:")):
            r.continue_()
        else:
            blocked.append(r.request.url)
            r.abort()

    page.route("**/*", route)
    page.on("requestfailed", lambda r: failed.append(r.url))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto((out / "sim_report.html").as_uri(), wait_until="load")
    page.wait_for_function("() => [...document.querySelectorAll('video')].every(v => "
                           "v.readyState >= 1 || v.error)", timeout=10_000)
    sizes = page.eval_on_selector_all("svg.plot", "els => els.map(e => [e.getBoundingClientRect()"
                                                  ".width, e.getBoundingClientRect().height])")
    imgs = page.eval_on_selector_all("img", "els => els.map(e => [e.complete, e.naturalWidth])")
    vids = page.eval_on_selector_all("video", "els => els.map(v => [v.error && v.error.code, "
                                              "v.videoWidth])")
    shots = Path("/tmp/strokelab_report_shots")
    shots.mkdir(exist_ok=True)
    page.screenshot(path=str(shots / "sim_report.png"), full_page=True)
    page.close()
    assert not (blocked or failed or errors), (blocked, failed, errors)
    assert len(sizes) == 4 + len(MAIN_JOINTS)
    assert all(w > 100 and h > 50 for w, h in sizes), sizes
    assert imgs and all(ok and w == 640 for ok, w in imgs), imgs
    assert vids == [[None, 320]]


def test_bad_input_gives_one_line_and_writes_nothing(swim, tmp_path):
    _, path = swim
    out = tmp_path / "out"

    def error(*args) -> str:
        r = run_cli("report", *args)
        assert r.exit_code == 2, r.output
        assert r.stdout == "" and r.stderr.count("\n") == 1, r.output
        return r.stderr.strip()

    assert error("--style", STYLE, "--trajectory", path, "--out", out) == (
        "strokelab: error: give --style S or --trajectory T.npz, not both")
    assert error("--out", out) == ("strokelab: error: give --style S (a style to simulate) or "
                                   "--trajectory T.npz (a swim simulated before)")
    assert error("--trajectory", path, "--cycle", "1.2", "--out", out) == (
        "strokelab: error: --cycle: only with --style; a --trajectory was swum with its own")
    bad = tmp_path / "bad.npz"
    bad.write_text("not a trajectory")
    assert error("--trajectory", bad, "--out", out) == (
        f"strokelab: error: --trajectory {bad}: not a strokelab trajectory (not an .npz file; "
        "strokelab simulate --out T.npz writes one)")
    assert error("--trajectory", tmp_path / "none.npz", "--out", out) == (
        f"strokelab: error: --trajectory {tmp_path / 'none.npz'}: no such trajectory file")
    file = tmp_path / "file.txt"
    file.write_text("x")
    assert error("--trajectory", path, "--out", file / "sub") == (
        f"strokelab: error: --out {file / 'sub'}: {file} is a file; give a folder")
    assert error("--trajectory", path, "--out", file) == (
        f"strokelab: error: --out {file}: is a file; give a folder")
    assert error("--style", "no_such_style", "--out", out).startswith(
        "strokelab: error: unknown style 'no_such_style'; available: ")
    assert not out.exists()


def test_a_swim_too_short_leaves_no_folder(tmp_path):
    """Fewer than two cycles after the start from rest: the message says how long to swim, and
    the folder the run made is gone."""
    from sim import SwimConfig, simulate

    short = tmp_path / "short.npz"
    simulate(SwimConfig(style=STYLE, seconds=4.0)).save(short)
    out = tmp_path / "out"
    r = run_cli("report", "--trajectory", short, "--out", out)
    assert r.exit_code == 2, r.output
    assert re.fullmatch(r"strokelab: error: \d complete stroke cycles? found in 4\.0 s of swim; "
                        r"the report needs at least 2 after the start from rest: swim for at "
                        r"least \d+ s\n", r.stderr), r.stderr
    assert not out.exists()


@pytest.mark.slow
def test_the_style_is_simulated_and_reported(tmp_path):
    """The command's own swim (--style, 25 m), at another cycle, with its default video."""
    out = tmp_path / "out"
    r = run_cli("report", "--style", "backstroke", "--cycle", "1.4", "--out", out, "--json")
    assert r.exit_code == 0, r.output
    s = json.loads(r.stdout)
    assert s["style"] == "backstroke" and s["cycle_s"] == 1.4
    assert s["stroke_rate_cpm"] == pytest.approx(60 / 1.4, rel=0.02)
    rep = SimReport.load(out / "sim_report.json")
    assert rep.phases == [n for n, _ in _style("backstroke").analysis_phases]
    shutil.rmtree(out)
