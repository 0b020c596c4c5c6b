"""The body config: what it holds, and the errors bad files get (file, line, field)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from common import configio
from sim.body import build_body
from sim.config import SwimmerConfig, WaterConfig
from sim.errors import ConfigError

SKELETON = ["head", "neck", "l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_wrist",
            "r_wrist", "l_hand", "r_hand", "l_hip", "r_hip", "l_knee", "r_knee", "l_ankle",
            "r_ankle", "l_toe", "r_toe"]

# Table 3.1 of the thesis, in degrees: the joint set `thesis` must be exactly this.
TABLE_3_1 = {
    "waist": {"flexion": (-45, 90), "lateral": (-70, 70), "rotation": (-50, 50)},
    "neck": {"flexion": (-50, 90), "lateral": (-60, 60), "rotation": (-80, 80)},
    "shoulder": {"flexion": (-90, 90), "abduction": (-80, 160)},
    "elbow": {"flexion": (0, 120)},
    "wrist": {"flexion": (-45, 45), "pronation": (-90, 90)},
    "hip": {"flexion": (-20, 120), "abduction": (-20, 20)},
    "knee": {"flexion": (0, 165)},
    "ankle": {"plantarflexion": (-30, 100)},
}


def test_body_is_the_elite_swimmer(body):
    assert len(body.segments) == 15
    assert body.mass_kg == pytest.approx(88.0)
    assert sorted(k.name for k in body.keypoints) == sorted(SKELETON)
    # arm span: fingertip to fingertip with the arms out sideways, about height + 10 cm
    hand = next(k for k in body.keypoints if k.name == "l_hand")
    shoulder = body.standing_origin_m("l_upper_arm")
    reach = np.linalg.norm(body.standing_origin_m("l_hand") + hand.pos_m - shoulder)
    span = 2 * (shoulder[1] + reach)
    assert 1.93 + 0.05 <= span <= 1.93 + 0.15
    # every box holds about the volume its mass and density give (the look matches buoyancy);
    # the torso's box keeps the thesis' size (between its volumes with the thesis' lungs,
    # 610-710 kg/m^3: its drag faces and look); with the human lungs (810-885) it holds
    # 1.19-1.30 times its buoyant volume (docs/physics.md)
    human = SwimmerConfig.load().lungs.presets["human"]
    inhaled, exhaled = human.inhaled_density_kg_m3, human.exhaled_density_kg_m3
    for seg in body.segments:
        if seg.name == "torso":
            assert seg.mass_kg / 710 < seg.box_volume_m3 < seg.mass_kg / 610
            assert 1.15 < seg.box_volume_m3 / (seg.mass_kg / inhaled) < seg.box_volume_m3 / (
                seg.mass_kg / exhaled) < 1.35
        else:
            assert seg.box_volume_m3 == pytest.approx(seg.volume_m3, rel=0.12), seg.name


def test_thesis_joint_set_is_table_3_1(swimmer_cfg):
    body = build_body(swimmer_cfg, "thesis")
    got = {d.name: tuple(round(math.degrees(x)) for x in d.range_rad) for d in body.dofs}
    want = {}
    for joint, dofs in TABLE_3_1.items():
        for dof, r in dofs.items():
            names = [f"{s}_{joint}_{dof}" for s in "lr"] if joint not in ("waist", "neck") \
                else [f"{joint}_{dof}"]
            want.update(dict.fromkeys(names, r))
    assert got == want
    assert len(body.dofs) == 24  # 13 joints (thesis 3.2.2)


def test_default_joint_set_adds_humeral_and_hip_rotation(body, swimmer_cfg):
    assert body.joint_set == swimmer_cfg.joint_set == "human"
    names = {d.name for d in body.dofs}
    thesis = {d.name for d in build_body(swimmer_cfg, "thesis").dofs}
    assert names - thesis == {"l_shoulder_rotation", "r_shoulder_rotation",
                              "l_hip_rotation", "r_hip_rotation"}


def test_right_side_mirrors_left(body):
    for left in body.segments:
        if not left.name.startswith("l_"):
            continue
        right = body.segment("r_" + left.name[2:])
        assert right.origin_m == pytest.approx((left.origin_m[0], -left.origin_m[1],
                                                left.origin_m[2]))
        for dl, dr in zip(left.dofs, right.dofs, strict=True):
            assert dr.axis == pytest.approx((-dl.axis[0], dl.axis[1], -dl.axis[2]))
            assert dr.range_rad == dl.range_rad


@pytest.mark.parametrize(("old", "new", "message"), [
    ("mass_kg: 88.0", "mass_kg: -88.0", "mass_kg: Input should be greater than 0 (got -88.0)"),
    ("    mass_fraction: 0.362", "    mass_fraction: -0.362",
     "segments.torso.mass_fraction: Input should be greater than 0 (got -0.362)"),
    ("    elbow: {flexion: [0, 150]}", "    elbw: {flexion: [0, 150]}",
     "joint_sets.human.elbw: unknown joint 'elbw'; known: waist, neck, shoulder, elbow, wrist, "
     "hip, knee, ankle"),
    ("    knee: {flexion: [0, 140]}", "    knee: {flexion: [140, 0]}",
     "joint_sets.human.knee.flexion: lower limit 140.0 is not below upper limit 0.0"),
    ("    parent: calf", "    parent: shin",
     "segments.foot.parent: unknown segment 'shin'"),
    ("  kp_nm_per_rad_per_kg: 300", "  kp_nm_per_rad_per_kg: 300\n  kd: 3",
     "control.kd: unknown field 'kd'"),
    ("mass_kg: 88.0", "mass_kg: .inf", "mass_kg: Input should be a finite number"),
    ("    dofs: {flexion: [0, -1, 0]}\n  wrist:", "    dofs: {flexion: [0, 0, 0]}\n  wrist:",
     "joints.elbow.dofs: Value error, the axis of 'flexion' is zero"),
    ("  torso:\n    parent: pelvis", "  torso:\n    parent: head",
     "segments.torso.parent: segments form a cycle: torso -> head -> torso"),
    ("height_m: 1.93", "height_m: 1.80",
     "height_m: the segments stand 1.930 m tall, not 1.8 m"),
    ("mass_kg: 88.0", "mass_kg: 88.0\nmass_kg: 90.0",
     "mass_kg: duplicate key (first on line"),
])
def test_bad_swimmer_config_names_file_line_and_field(edited_config, old, new, message):
    path, line = edited_config("swimmer.yaml", old, new)
    with pytest.raises(ConfigError) as e:
        SwimmerConfig.load(path)
    text = str(e.value)
    assert text.startswith(f"{path}:"), text
    assert message in text
    got_line = int(text.split(":")[1])
    # the offending key's own line (for an added key: the line after the edit)
    assert got_line in (line, line + 1), text


def test_invalid_yaml_names_the_line(edited_config):
    path, _ = edited_config("water.yaml", "  depth_m: 2.0", "  depth_m: [2.0")
    with pytest.raises(ConfigError, match=rf"{path}:\d+: invalid YAML"):
        WaterConfig.load(path)


def test_voxels_must_be_a_whole_number(edited_config):
    path, line = edited_config("water.yaml", "voxels_per_axis: 8", "voxels_per_axis: true")
    with pytest.raises(ConfigError, match=rf"{path}:{line}: voxels_per_axis: Input should be "
                                          r"a valid integer"):
        WaterConfig.load(path)


@pytest.mark.parametrize("v", [0, 33])
def test_voxels_outside_range(edited_config, v):
    path, line = edited_config("water.yaml", "voxels_per_axis: 8", f"voxels_per_axis: {v}")
    with pytest.raises(ConfigError, match=rf"{path}:{line}: voxels_per_axis: Input should be"):
        WaterConfig.load(path)
    with pytest.raises(ConfigError, match=rf"--voxels: Input should be .* \(got {v}\)"):
        configio.override(WaterConfig.load(), "--voxels", voxels_per_axis=v)


def test_missing_config_file(tmp_path):
    with pytest.raises(ConfigError, match="no such config file"):
        SwimmerConfig.load(tmp_path / "nope.yaml")
