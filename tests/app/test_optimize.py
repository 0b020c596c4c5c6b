"""``strokelab optimize`` (issue 13): CMA-ES from a deliberately detuned butterfly (cycle 25% too
long, one key-pose perturbed) improves its objective within 24 swims, and the best style it
writes swims to the value it reported; bad input gets clear errors."""

from __future__ import annotations

import json

import pytest
import yaml

from app.cli import main
from app.experiments.optimize import OptimizeSpec, optimize, parameters
from common.paths import sample_configs_dir

DIST_M = 8.0


def detuned(tmp_path):
    d = yaml.safe_load((sample_configs_dir() / "styles" / "butterfly.yaml").read_text())
    d["cycle_duration_s"] = round(d["cycle_duration_s"] * 1.25, 4)
    pull = next(p for p in d["key_poses"] if p["phase"] == "pull")
    pull["targets"]["shoulder_abduction"] += 25.0
    path = tmp_path / "detuned_fly.yaml"
    path.write_text(yaml.safe_dump(d, sort_keys=False))
    return path


@pytest.mark.slow
def test_cma_es_improves_a_detuned_style_and_its_best_swims_as_reported(tmp_path):
    from sim import SwimConfig, simulate

    spec = OptimizeSpec(str(detuned(tmp_path)), "speed", ("cycle", "poses"), budget=24,
                        distance_m=DIST_M, seed=3, popsize=8)
    r = optimize(spec, tmp_path / "opt", workers=2)
    assert r.start is not None and r.best is not None
    assert r.best > r.start
    assert len(r.evaluations) == 24
    s = simulate(SwimConfig(style=str(r.best_style), distance_m=DIST_M)).metadata["summary"]
    # the very swim it scored (to 1e-9: a fresh process may differ from the worker in the
    # last bit, 1.6159492237129738 against ...730 on one CI run)
    assert s["mean_speed_mps"] == pytest.approx(r.best, rel=1e-9, abs=0)
    rep = json.loads((tmp_path / "opt" / "report.json").read_text())
    assert rep["gain"] == pytest.approx(r.best / r.start - 1)
    assert "cycle_duration_s" in rep["changed"]
    for name in ("evaluations.csv", "convergence.png", "index.html"):
        assert (tmp_path / "opt" / name).stat().st_size > 0


def test_the_parameters_keep_to_the_limits():
    params, _ = parameters(OptimizeSpec("butterfly", params=("cycle", "breathing", "poses")))
    kinds = {p.kind for p in params}
    assert kinds == {"cycle", "breathing", "pose"}
    cyc = next(p for p in params if p.kind == "cycle")
    assert (cyc.lo, cyc.hi) == (0.6, pytest.approx(2 * cyc.start))
    elbow = next(p for p in params if p.joint == "elbow_flexion")
    assert (elbow.lo, elbow.hi) == (0.0, 150.0)  # the human joint set's elbow
    for p in params:
        assert p.value(-3.0) == p.value(0.0) and p.value(7.0) == p.value(1.0)
        if p.kind == "pose":
            assert p.lo <= p.value(p.x0()) <= p.hi
            assert p.value(p.x0()) == pytest.approx(p.start, abs=0.01)
    br = next(p for p in params if p.kind == "breathing")
    assert br.value(br.x0()) == "butterfly_every_stroke" and "off" in br.choices


@pytest.mark.parametrize(("args", "message"), [
    (["--params", "cycle,gait"], "--params cycle,gait: choose from cycle, breathing, poses "
                                 "(comma-separated)"),
    (["--objective", "style"], "--objective 'style': choose one of speed, efficiency"),
    (["--budget", "1"], "--budget 1: give at least 2 evaluations"),
    (["--address", "h:1"], "--address: only with --backend ray (the Ray cluster to join)"),
])
def test_bad_options_say_what_to_give(tmp_path, capsys, args, message):
    assert main(["optimize", "--style", "butterfly", "--out", str(tmp_path / "o"), *args]) == 2
    assert capsys.readouterr().err.strip() == f"strokelab: error: {message}"
    assert not (tmp_path / "o").exists()
