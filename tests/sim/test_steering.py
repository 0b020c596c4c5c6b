"""Steering (issue 9): every style holds the line from the start to the target over the pool's
length, and styles a user edits either hold it or stop early with the reason."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from common import configio
from sim import SwimConfig, simulate
from sim.body import build_body
from sim.config import SwimmerConfig
from sim.style import LEG_JOINTS, style_path

STYLES = ("front_crawl", "backstroke", "butterfly", "breaststroke")


def off_line(traj) -> tuple[np.ndarray, np.ndarray]:
    """[T] distance of the head along the start->target line and [T] off it (> 0 left)."""
    start = np.array(traj.metadata["start_m"])
    line = np.array(traj.metadata["target_m"]) - start
    unit = line / np.linalg.norm(line)
    rel = traj.keypoint("head")[:, :2] - start
    return rel @ unit, unit[0] * rel[:, 1] - unit[1] * rel[:, 0]


def max_off_line(traj) -> float:
    along, off = off_line(traj)
    return float(np.max(np.abs(off[along > 2.0])))  # after the first couple of metres


@pytest.mark.slow
@pytest.mark.parametrize("distance", [25.0, 45.0])
@pytest.mark.parametrize("style", STYLES)
def test_every_style_holds_the_line(style, distance):
    """Within 1 m of the line all the way (the weave was +-2.7 m, and the crawl flipped at the
    far wall after 40 m) and at the end."""
    traj = simulate(SwimConfig(style=style, distance_m=distance))
    s = traj.metadata["summary"]
    _, off = off_line(traj)
    print(f"\n{style} {distance:g} m: {s['stop_reason']}, max {max_off_line(traj):.2f} m "
          f"off the line, {off[-1]:+.2f} at the end, roll {s['max_roll_deg']:.0f}")
    assert s["stop_reason"] == "reached" and s["reached_target"]
    assert max_off_line(traj) <= 1.0 and abs(off[-1]) <= 1.0


_BODY = build_body(SwimmerConfig.load())
_RANGE = {d.name: tuple(math.degrees(x) for x in d.range_rad) for d in _BODY.dofs}

# per style: (joint, change in degrees, the key-poses changed or None for all)
EDITS = {
    "front_crawl": [("knee_flexion", 40, None), ("hip_flexion", 30, None),
                    ("elbow_flexion", 40, ("catch", "pull", "push")),
                    ("ankle_plantarflexion", -40, None),
                    ("shoulder_abduction", 30, ("catch", "pull", "push"))],
    "backstroke": [("hip_flexion", 30, None), ("knee_flexion", 40, None),
                   ("elbow_flexion", 40, ("pull", "push")), ("ankle_plantarflexion", -40, None),
                   ("shoulder_abduction", -30, ("entry", "catch"))],
    "butterfly": [("knee_flexion", 40, None), ("hip_flexion", 30, None),
                  ("elbow_flexion", 40, ("pull", "push")), ("ankle_plantarflexion", -40, None),
                  ("waist_flexion", 20, None)],
    "breaststroke": [("knee_flexion", 40, ("kick", "outsweep")), ("hip_flexion", 30, None),
                     ("elbow_flexion", -40, ("insweep",)), ("ankle_plantarflexion", 40, None),
                     ("shoulder_abduction", 30, ("outsweep",))],
}


def edited_style(tmp_path, style: str, joint: str, delta: float, poses) -> str:
    """The shipped style with one joint's target changed in some or all key-poses (kept in
    the joint's range), written to tmp_path."""
    data, _ = configio.read_yaml(style_path(style))
    name = ("l_" if data["alternate"] else "") + joint
    lo, hi = _RANGE.get(joint) or _RANGE["l_" + joint]
    # a style whose legs have their own clock (legs:) takes leg targets there only
    legs = data.get("legs") and joint.split("_", 1)[0] in LEG_JOINTS
    for pose in (data["legs"] if legs else data)["key_poses"]:
        if poses is None or pose["phase"] in poses:
            pose["targets"][name] = min(hi, max(lo, pose["targets"].get(name, 0.0) + delta))
    path = tmp_path / f"{style}_{joint}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


@pytest.mark.slow
@pytest.mark.parametrize("style", STYLES)
def test_edited_styles_hold_the_line_or_stop_saying_why(style, tmp_path):
    results = []
    for joint, delta, poses in EDITS[style]:
        traj = simulate(SwimConfig(style=edited_style(tmp_path, style, joint, delta, poses),
                                   distance_m=25.0))
        s = traj.metadata["summary"]
        along, off = off_line(traj)
        results.append(s["stop_reason"])
        print(f"\n{style} {joint} {delta:+g} {poses or 'all'}: {s['stop_reason']} at "
              f"{s['time_s']:.1f} s, {along[-1]:.1f} m along, max "
              f"{np.max(np.abs(off[along > 2.0]), initial=0.0):.2f} m off, roll "
              f"{s['max_roll_deg']:.0f}: {s['stop_detail']}")
        if s["stop_reason"] == "reached":
            assert max_off_line(traj) <= 1.0 and abs(off[-1]) <= 1.0
        else:
            # stopped early, with the reason; never swimming on to the time limit far off,
            # never swimming on after a flip
            assert s["stop_reason"] in ("flipped", "wall", "missed") and s["stop_detail"]
            assert not s["reached_target"]
            assert s["time_s"] < 25.0 / 0.25
            if s["stop_reason"] == "flipped":
                assert s["max_roll_deg"] < 130.0
    assert results.count("reached") >= 4  # most edits genuinely get there
