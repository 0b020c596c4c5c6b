"""Swimming styles: key-poses with phase names, cycle duration, gain scales (thesis 3.4.1).

A style file (``sample_configs/styles/<name>.yaml``) lists key-poses as joint targets in degrees
by joint name. In an alternating style (front crawl, backstroke) the key-poses give the left
limbs and the trunk; the right limbs follow the same poses half a cycle later, so with six poses
the right arm at pose i takes the left arm's targets of pose i + 3. Symmetric styles (butterfly,
breaststroke) name joints without side, which sets both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from common import configio
from common.configio import Invalid, Strict
from sim.body import Body
from sim.config import sample_configs_dir
from sim.errors import ConfigError
from sim.pose import resolve_targets

Orientation = Literal["prone", "supine"]


class KeyPoseConfig(Strict):
    phase: str = Field(min_length=1)
    targets: dict[str, float]


class AnalysisPhaseConfig(Strict):
    """A phase of the comparison: it starts at a kinematic event of the arm (the vocabulary is
    the analysis' event detector's, app/analysis/events.py; sim only carries it)."""

    name: str = Field(min_length=1)
    starts: str = Field(min_length=1)


class StyleConfig(Strict):
    """One style file."""

    orientation: Orientation
    cycle_duration_s: Annotated[float, Field(gt=0)]
    alternate: bool
    breathing: str
    gain_scale: dict[str, Annotated[float, Field(gt=0)]] = Field(default_factory=dict)
    key_poses: list[KeyPoseConfig] = Field(min_length=2)
    analysis_phases: list[AnalysisPhaseConfig] = Field(default_factory=list)

    def check(self) -> None:
        if self.alternate and len(self.key_poses) % 2:
            raise Invalid(("key_poses",), "an alternating style needs an even number of "
                                          f"key-poses (got {len(self.key_poses)})")
        for i, pose in enumerate(self.key_poses):
            if self.alternate:
                for name in pose.targets:
                    if name.startswith("r_"):
                        raise Invalid(("key_poses", i, "targets", name),
                                      "an alternating style gives the left side only; the "
                                      "right follows half a cycle later")


@dataclass(frozen=True)
class Style:
    """A style resolved onto a body: per key-pose, a target in radians for every DOF."""

    name: str
    orientation: Orientation
    cycle_duration_s: float
    phases: tuple[str, ...]
    targets: tuple[dict[str, float], ...]
    gain_scale: dict[str, float]  # per DOF, multiplies kp and kv
    breathing: str
    source: str
    # the comparison's phases: (name, the arm event that starts it), in cycle order
    analysis_phases: tuple[tuple[str, str], ...] = ()
    alternate: bool = False  # the right limbs follow the left half a cycle later

    @property
    def n_poses(self) -> int:
        return len(self.phases)

    @property
    def pose_duration_s(self) -> float:
        return self.cycle_duration_s / self.n_poses


def styles_dir() -> Path:
    return sample_configs_dir() / "styles"


def available_styles() -> list[str]:
    return sorted(p.stem for p in styles_dir().glob("*.yaml"))


def style_path(name_or_path: str | Path) -> Path:
    """A style by name (``front_crawl``) or by path to a YAML file."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        if not p.exists():
            raise ConfigError(f"{p}: no such style file")
        return p
    path = styles_dir() / f"{name_or_path}.yaml"
    if not path.exists():
        raise ConfigError(f"unknown style {str(name_or_path)!r}; available: "
                          f"{', '.join(available_styles())}")
    return path


def load_style(name_or_path: str | Path, body: Body,
               cycle_duration_s: float | None = None) -> Style:
    """Read a style and resolve its key-poses onto ``body`` (errors name file, line, key-pose
    and joint). ``cycle_duration_s`` overrides the style's own."""
    path = style_path(name_or_path)
    data, source = configio.read_yaml(path)
    cfg = configio.validate(StyleConfig, data, source)
    if cycle_duration_s is not None and not (math.isfinite(cycle_duration_s)
                                             and cycle_duration_s > 0):
        raise ConfigError(f"--cycle must be a positive duration in seconds "
                          f"(got {cycle_duration_s})")
    joints = {s.joint for s in body.segments if s.joint}
    for joint in cfg.gain_scale:
        if joint not in joints:
            raise source.error(("gain_scale", joint),
                               f"unknown joint {joint!r}; known: {', '.join(sorted(joints))}")
    gains = {d.name: cfg.gain_scale.get(s.joint, 1.0) for s in body.segments for d in s.dofs}
    per_pose: list[dict[str, float]] = []
    for i, pose in enumerate(cfg.key_poses):
        try:
            per_pose.append(resolve_targets(body, pose.targets, ("key_poses", i, "targets")))
        except Invalid as e:
            raise source.error(e.loc, f"key-pose {i} ({pose.phase}): {e.message}") from None
    n = len(per_pose)
    if cfg.alternate:
        # the right limbs take the left's targets half a cycle later
        shifted = []
        for i in range(n):
            later = per_pose[(i + n // 2) % n]
            pose = dict(per_pose[i])
            for name in pose:
                if name.startswith("r_"):
                    pose[name] = later["l_" + name[2:]]
            shifted.append(pose)
        per_pose = shifted
    return Style(
        name=path.stem, orientation=cfg.orientation,
        cycle_duration_s=cycle_duration_s or cfg.cycle_duration_s,
        phases=tuple(p.phase for p in cfg.key_poses), targets=tuple(per_pose),
        gain_scale=gains, breathing=cfg.breathing, source=str(path),
        analysis_phases=tuple((p.name, p.starts) for p in cfg.analysis_phases),
        alternate=cfg.alternate)
