"""Sweeps (issue 13): the values, the checks before any run, results.csv written as runs
finish, resumed after an interruption, the same rows on the local pool and on a local Ray, and
clear errors for bad input."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from app.cli import main
from app.cli.swim import SUMMARY_KEYS
from app.experiments.runs import COLUMNS, PARAM_COLUMNS, WALL_COLUMNS
from app.experiments.sweep import SweepSpec, comparable, parse_values, read_rows, run_sweep
from common.errors import StrokelabError

DIST_M = 8.0  # short swims: a sweep's figures, not a stroke's quality, are under test


# --- values and checks -------------------------------------------------------------------------


def test_values_and_ranges():
    assert parse_values("cycle", None, "1.2:1.45:0.05") == (1.2, 1.25, 1.3, 1.35, 1.4, 1.45)
    assert parse_values("cycle", None, "1.0:1.0:0.1") == (1.0,)
    assert parse_values("voxels", "4, 6,8", None) == (4, 6, 8)
    assert parse_values("voxels", None, "4:10:2") == (4, 6, 8, 10)
    assert parse_values("breathing", "off,butterfly_every_2nd", None) == \
        ("off", "butterfly_every_2nd")


@pytest.mark.parametrize(("kind", "values", "range_", "message"), [
    ("cycle", None, "1.6:1.2:0.1", "--range 1.6:1.2:0.1: inverted, the end 1.2 is below the "
                                   "start 1.6; give A:B:STEP with A <= B"),
    ("cycle", None, "1.2:1.6:0", "--range 1.2:1.6:0: the step 0 must be above 0"),
    ("cycle", None, "1.2:1.6", "--range '1.2:1.6': give A:B:STEP, like 1.2:1.6:0.05"),
    ("cycle", "1.2,,1.3", None, "--values '1.2,,1.3': an empty value; give them separated by "
                                "commas, like 1.2,1.3,1.4"),
    ("cycle", "1.2,fast", None, "--values: 'fast' is not a number"),
    ("voxels", "4,6.5", None, "--values: voxels per axis are whole numbers (got 6.5)"),
    ("cycle", "1.2,1.2", None, "--values: 1.2 given twice; each value is one run"),
    ("cycle", None, None, "give the values to sweep: --values A,B,C or --range A:B:STEP, one "
                          "of them"),
    ("breathing", None, "1:2:1", "--range: breathing patterns are names; give them with "
                                 "--values every_stroke,off,..."),
    ("gait", "1", None, "sweep 'gait': choose one of voxels, cycle, breathing"),
])
def test_bad_values_say_what_to_give(kind, values, range_, message):
    with pytest.raises(StrokelabError) as e:
        parse_values(kind, values, range_)
    assert str(e.value) == message


@pytest.mark.parametrize(("spec", "message"), [
    (SweepSpec("cycle", "butterfly", (1.0, 9.0)),
     "cycle 9.0: --cycle 9 s is outside the human range of 0.6-4 s for a stroke cycle "
     "(cycle_range_s in sample_configs/swim.yaml)"),
    (SweepSpec("voxels", "butterfly", (8, 0)), "voxels 0: "),
    (SweepSpec("breathing", "butterfly", ("off", "every_breath")),
     "breathing every_breath: unknown breathing pattern 'every_breath'; available: off, "),
    (SweepSpec("cycle", "no_such_style", (1.0,)), "cycle 1.0: "),
])
def test_a_value_simulate_refuses_stops_the_sweep_before_any_run(tmp_path, spec, message):
    with pytest.raises(StrokelabError) as e:
        run_sweep(spec, tmp_path / "out")
    assert str(e.value).startswith(message)
    assert not (tmp_path / "out").exists()


def test_every_figure_of_simulate_json_is_a_column():
    assert set(SUMMARY_KEYS) <= set(COLUMNS)
    assert not set(PARAM_COLUMNS) & set(WALL_COLUMNS)


# --- running -----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cycle_local(tmp_path_factory):
    out = tmp_path_factory.mktemp("cycle_local")
    spec = SweepSpec("cycle", "butterfly", (0.9, 1.0, 1.1, 1.2, 1.3, 1.4), distance_m=DIST_M)
    return spec, run_sweep(spec, out, backend="local", workers=2)


@pytest.mark.slow
def test_a_cycle_sweep_writes_its_rows_plots_and_page(cycle_local):
    spec, result = cycle_local
    rows = read_rows(result.out / "results.csv")
    assert [int(r["run"]) for r in rows] == list(range(6))
    assert [float(r["cycle_duration_s"]) for r in rows] == list(spec.values)
    assert all(r["status"] == "ok" and r["reached_target"] == "true" for r in rows)
    # longer cycles: fewer strokes a minute, each swum with the same key-poses
    rates = [float(r["stroke_rate_cpm"]) for r in rows]
    assert rates == sorted(rates, reverse=True)
    for r in rows:
        assert float(r["stroke_rate_cpm"]) == pytest.approx(60 / float(r["value"]), rel=0.05)
        assert float(r["time_to_goal_s"]) == float(r["time_s"])
        assert float(r["steps_per_s"]) > 0
    s = json.loads((result.out / "summary.json").read_text())
    best = min(rows, key=lambda r: float(r["time_to_goal_s"]))
    assert s["best_value"] == float(best["value"])
    assert s["thesis_best_cycle_s"] == [1.45, 1.55]
    page = (result.out / "index.html").read_text()
    assert page.count("data:image/png;base64,") == 2 and "http" not in page.replace(
        "results.csv", "")
    for png in ("time.png", "speed.png"):
        assert (result.out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_the_same_sweep_on_a_local_ray_gives_the_same_rows(cycle_local, tmp_path):
    spec, local = cycle_local
    ray = run_sweep(spec, tmp_path / "ray", backend="ray", workers=2)
    a = comparable(read_rows(local.out / "results.csv"))
    b = comparable(read_rows(ray.out / "results.csv"))
    assert a == b


@pytest.mark.slow
def test_a_voxel_sweep_local_and_on_ray(tmp_path):
    spec = SweepSpec("voxels", "front_crawl", (4, 6, 8, 10), distance_m=DIST_M)
    local = run_sweep(spec, tmp_path / "local", backend="local", workers=2)
    ray = run_sweep(spec, tmp_path / "ray", backend="ray", workers=2)
    rows = read_rows(local.out / "results.csv")
    assert [int(r["voxels_per_axis"]) for r in rows] == [4, 6, 8, 10]
    assert comparable(rows) == comparable(read_rows(ray.out / "results.csv"))
    assert local.summary["thesis"] == {"speed_plateau": 8, "realtime_max": 10}
    # the rate is measured (its size is the bench's business: bench/fluid.py, bench/sweep.py)
    assert all(float(r["steps_per_s"]) > 0 for r in rows)
    assert (local.out / "realtime.png").exists()


@pytest.mark.slow
def test_done_runs_are_kept_and_another_sweep_is_not_mixed_in(cycle_local, tmp_path):
    spec, result = cycle_local
    again = run_sweep(spec, result.out)  # all there: nothing runs again
    assert again.resumed == 6 and again.rows == result.rows
    other = SweepSpec("cycle", "butterfly", (1.0, 1.1), distance_m=DIST_M)
    with pytest.raises(StrokelabError, match=r"it holds a cycle sweep of butterfly with other "
                                             r"settings \(see its sweep.json\); give another "
                                             r"folder, or the same options to resume it"):
        run_sweep(other, result.out)


@pytest.mark.slow
def test_an_interrupted_sweep_keeps_its_rows_and_resumes(tmp_path):
    out = tmp_path / "sweep"
    cmd = [sys.executable, "-m", "app", "sweep", "cycle", "--style", "butterfly", "--range",
           "0.9:1.4:0.1", "--distance", str(DIST_M), "--workers", "1", "--out", str(out)]
    env = {**os.environ, "PYOPENGL_PLATFORM": "egl"}
    p = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, env=env,
                         cwd=Path(__file__).resolve().parents[2])
    csv_path = out / "results.csv"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and p.poll() is None:
        if csv_path.exists() and len(csv_path.read_text().splitlines()) >= 3:  # 2 rows
            break
        time.sleep(0.1)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    kept = read_rows(csv_path)
    assert 2 <= len(kept) < 6
    assert f"sweep interrupted: {len(kept)} of 6 runs kept in {csv_path}; run the same " \
           "command to resume" in err
    r = subprocess.run([*cmd, "--json"], capture_output=True, text=True, env=env, timeout=600,
                       cwd=Path(__file__).resolve().parents[2])
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["resumed"] == len(kept)
    rows = read_rows(csv_path)
    assert [int(x["run"]) for x in rows] == list(range(6))
    assert rows[:len(kept)] == kept  # the kept rows as they were


def test_an_unreachable_ray_address_fails_at_once(tmp_path):
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    t = time.monotonic()
    with pytest.raises(StrokelabError, match=rf"--address 127.0.0.1:{port}: no Ray cluster "
                                             r"answers there \(.*\); start one with `ray start "
                                             rf"--head --port {port}`"):
        run_sweep(SweepSpec("cycle", "butterfly", (1.0,), distance_m=DIST_M),
                  tmp_path / "out", backend="ray", address=f"127.0.0.1:{port}")
    assert time.monotonic() - t < 10


def test_cli_errors_are_one_line(tmp_path, capsys):
    assert main(["sweep", "cycle", "--style", "butterfly", "--range", "2:1:0.1",
                 "--out", str(tmp_path / "o")]) == 2
    assert capsys.readouterr().err.strip() == (
        "strokelab: error: --range 2:1:0.1: inverted, the end 1 is below the start 2; give "
        "A:B:STEP with A <= B")
    assert main(["sweep", "cycle", "--style", "butterfly", "--values", "1.0", "--cycle", "1.1",
                 "--out", str(tmp_path / "o")]) == 2
    assert "--cycle: it is what this sweep varies" in capsys.readouterr().err
    assert main(["sweep", "cycle", "--style", "butterfly", "--values", "1.0", "--address",
                 "x:1", "--out", str(tmp_path / "o")]) == 2
    assert capsys.readouterr().err.strip() == (
        "strokelab: error: --address: only with --backend ray (the Ray cluster to join)")


def test_the_long_water_is_the_pool_made_longer_and_nothing_else():
    from common.paths import sample_configs_dir
    from sim.config import WaterConfig

    base = WaterConfig.load(sample_configs_dir() / "water.yaml")
    long = WaterConfig.load(sample_configs_dir() / "water_long.yaml")
    assert long.pool.length_m >= 2.0 + 100.0 + 1.0  # the start, 100 m, the wall margin
    assert long.model_copy(update={"pool": base.pool}) == base


@pytest.mark.slow
def test_a_sweep_in_the_long_water_swims_100_m(tmp_path):
    from common.paths import sample_configs_dir

    spec = SweepSpec("breathing", "butterfly", ("off",), distance_m=100.0,
                     water=str(sample_configs_dir() / "water_long.yaml"))
    r = run_sweep(spec, tmp_path / "o", workers=1)
    row = r.rows[0]
    assert row["status"] == "ok" and row["reached_target"] == "true", row
    assert float(row["distance_m"]) > 95.0
    with pytest.raises(StrokelabError, match="breathing off: "):
        run_sweep(SweepSpec("breathing", "butterfly", ("off",), distance_m=100.0),
                  tmp_path / "short")


def test_the_thesis_set_covers_chapter_5_and_simulate_accepts_every_run(tmp_path):
    from app.experiments.sweep import check
    from app.experiments.thesis import experiments

    exps = experiments(tmp_path)
    assert {e.figure for e in exps} == {"5.1-5.2", "5.3", "5.4", "5.5", "5.6",
                                        "5.3 (adaptive gains)"}
    assert {e.spec.fluid_model for e in exps} == {"surface", "thesis"}
    assert len({e.folder for e in exps}) == len(exps)
    # the thesis' own swimmer: its drag law, joint set and lungs, with its styles
    own = [e.spec for e in exps if e.folder.startswith("thesis_swimmer/")]
    assert {(s.fluid_model, s.joint_set, s.lungs_preset) for s in own} == {
        ("thesis", "thesis", "thesis")}
    assert {s.style for s in own if s.kind == "cycle"} == {
        "thesis/butterfly", "thesis/front_crawl", "thesis/backstroke"}
    for e in exps:
        check(e.spec)  # raises with the value simulate would refuse
    cyc = [e.spec for e in exps if e.spec.kind == "cycle" and "adaptive" not in e.folder
           and e.spec.joint_set is None]
    assert {(s.style, s.distance_m) for s in cyc} == {
        (f"thesis_float/{st}", d) for st in ("butterfly", "front_crawl", "backstroke")
        for d in (25.0, 50.0)}
    # today's joints with the styles tuned at the thesis' lungs (docs/experiments.md's swimmer)
    assert {s.lungs_preset for s in cyc} == {"thesis"}
    assert all(s.voxels_per_axis == 9 for s in cyc)  # the thesis' resolution for these


def test_sweep_thesis_takes_no_style_or_values(tmp_path, capsys):
    assert main(["sweep", "thesis", "--style", "butterfly", "--out", str(tmp_path / "o")]) == 2
    assert capsys.readouterr().err.strip() == (
        "strokelab: error: --style: sweep thesis runs the thesis' own set; leave them out")
    assert main(["sweep", "cycle", "--values", "1", "--out", str(tmp_path / "o")]) == 2
    assert "--style: give the style to sweep" in capsys.readouterr().err
