"""The command line: outputs, exact JSON keys, and clear errors for bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import mujoco
import pytest

from app.cli import main

FLOAT_KEYS = {"draft_m", "equilibrium_height_m", "roll_deg", "pitch_deg", "realtime_factor",
              "voxels_per_axis", "fluid_model"}


def test_float_json_has_exactly_the_keys(capsys):
    assert main(["float", "--seconds", "2", "--voxels", "4", "--fluid", "thesis", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == FLOAT_KEYS
    assert out["voxels_per_axis"] == 4 and out["fluid_model"] == "thesis"
    assert 0.1 < out["draft_m"] < 1.0
    assert out["realtime_factor"] > 0


def test_float_human_summary(capsys):
    assert main(["float", "--seconds", "1"]) == 0
    line = capsys.readouterr().out.strip()
    assert line.startswith("float (surface drag, 8 voxels/axis, 1 s): draft ")
    assert "x real time" in line


def test_model_writes_mjcf_that_mujoco_loads(tmp_path, capsys):
    out = tmp_path / "swimmer.xml"
    assert main(["model", "--out", str(out)]) == 0
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.body("l_forearm").id > 0 and m.site("r_toe").id >= 0
    assert m.nu == 28  # one servo per degree of freedom of the default joint set
    assert main(["model", "--out", str(out), "--joint-set", "thesis"]) == 0
    assert mujoco.MjModel.from_xml_path(str(out)).nu == 24


def test_model_into_missing_folder_fails_cleanly(tmp_path, capsys):
    out = tmp_path / "no" / "swimmer.xml"
    assert main(["model", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"strokelab: error: --out {out}: no such folder")
    assert not out.exists() and not out.parent.exists()


def test_unknown_joint_set(capsys):
    assert main(["model", "--out", "x.xml", "--joint-set", "robot"]) == 2
    assert "--joint-set: unknown joint set 'robot'; known: thesis, human" in \
        capsys.readouterr().err


def test_bad_config_reports_file_and_line(tmp_path, capsys, edited_config):
    path, line = edited_config("swimmer.yaml", "mass_kg: 88.0", "mass_kg: -1")
    assert main(["float", "--swimmer", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:{line}: mass_kg: Input should be greater than 0" in err


@pytest.mark.parametrize(("args", "message"), [
    (["float", "--voxels", "33"], "--voxels: Input should be less than or equal to 32"),
    (["float", "--voxels", "0"], "--voxels: Input should be greater than or equal to 1"),
])
def test_bad_options(capsys, args, message):
    assert main(args) == 2
    assert message in capsys.readouterr().err


def test_console_script_usage_error_has_no_traceback():
    r = subprocess.run([sys.executable, "-m", "app", "float", "--fluid", "water"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert "Invalid value for '--fluid'" in r.stderr
    assert "Traceback" not in r.stderr


SIMULATE_KEYS = {"style", "distance_m", "time_s", "reached_target", "stop_reason",
                 "mean_speed_mps",
                 "speed_cv", "stroke_rate_cpm", "stroke_length_m", "cycles", "max_roll_deg",
                 "servo_work_j", "distance_per_kj", "realtime_factor", "voxels_per_axis",
                 "fluid_model", "breathing", "joint_set", "lungs_preset"}


def test_simulate_json_has_exactly_the_keys_and_writes_the_trajectory(tmp_path, capsys):
    out = tmp_path / "run.npz"
    assert main(["simulate", "--style", "front_crawl", "--seconds", "3", "--voxels", "6",
                 "--breathing", "off", "--out", str(out), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert set(s) == SIMULATE_KEYS
    assert s["voxels_per_axis"] == 6 and s["breathing"] == "off"
    from sim.trajectory import Trajectory

    assert Trajectory.load(out).metadata["summary"]["time_s"] == pytest.approx(s["time_s"])


@pytest.mark.parametrize(("args", "message"), [
    (["simulate", "--style", "frog"], "unknown style 'frog'; available: backstroke"),
    (["simulate", "--style", "front_crawl", "--cycle", "0"], "--cycle: Input should be greater "
                                                             "than 0"),
    (["simulate", "--style", "front_crawl", "--target", "ten,5"], "--target takes X,Y"),
    (["simulate", "--style", "front_crawl", "--distance", "80"], "longer than the pool"),
    (["simulate", "--style", "front_crawl", "--out", "run.txt"],
     "--out run.txt: the file must end in .npz (like run.npz)"),
])
def test_simulate_bad_input(capsys, args, message):
    assert main(args) == 2
    assert message in capsys.readouterr().err


def test_track_on_a_non_video_exits_2_through_main(tmp_path, capsys):
    text = tmp_path / "notes.mp4"
    text.write_text("not a video")
    out = tmp_path / "t.json"
    assert main(["track", str(text), "--model", str(tmp_path / "m.onnx"), "--out",
                 str(out)]) == 2
    assert capsys.readouterr().err.startswith("strokelab: error: ")
    assert not out.exists()


def test_simulate_names_an_unknown_lungs_preset_and_a_joint_set_a_style_cannot_use(capsys):
    assert main(["simulate", "--style", "butterfly", "--lungs", "nope", "--distance", "5"]) == 2
    assert capsys.readouterr().err.strip() == (
        "strokelab: error: --lungs: unknown lungs preset 'nope'; known: human, thesis")
    assert main(["simulate", "--style", "butterfly", "--joint-set", "thesis"]) == 2
    err = capsys.readouterr().err
    assert "ball_joints.0: shoulder is a ball joint only with its three DOFs" in err, err
    assert "joint set 'thesis' gives flexion, abduction" in err and "Traceback" not in err


def test_a_style_asks_for_its_own_lungs_and_joint_set(capsys):
    assert main(["simulate", "--style", "thesis/front_crawl", "--seconds", "2", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert (s["joint_set"], s["lungs_preset"]) == ("thesis", "thesis")
    assert main(["simulate", "--style", "thesis/front_crawl", "--seconds", "2", "--lungs",
                 "human", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["lungs_preset"] == "human"
