"""Swimming styles: key-poses with phase names and timing, cycle duration, gain scales (thesis
3.4.1).

A style file (``sample_configs/styles/<name>.yaml``) lists key-poses as joint targets in degrees
by joint name, each held for its ``share`` of the cycle (equal shares, the thesis'
``cycle_duration / n_poses``, when no key-pose gives one). Real strokes are not evenly timed:
the crawl's entry and catch take about a third of the cycle, its push a seventh (Chollet et al.
2000).

In an alternating style (front crawl, backstroke) the key-poses give the left limbs and the trunk;
the right limbs follow the same poses on a clock half a cycle behind, so they move as the left did
half a cycle earlier whatever the shares. Symmetric styles (butterfly, breaststroke) name joints
without side, which sets both.

The legs may keep their own time: a ``legs`` section gives their key-poses, repeated
``per_cycle`` times a cycle (a six-beat crawl kick is three kicks of each leg per arm cycle, and
cannot be cut from the arms' uneven key-poses). In an alternating style the right leg again
follows half a leg cycle behind. Without it, the legs take their targets from the key-poses.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from common import configio
from common.configio import Invalid, Strict
from sim.body import Body, build_body
from sim.config import SwimmerConfig, sample_configs_dir
from sim.errors import ConfigError
from sim.pose import resolve_targets

Orientation = Literal["prone", "supine"]
LEG_JOINTS = ("hip", "knee", "ankle")  # the joints a ``legs`` section drives
_SHARE_SUM_TOLERANCE = 1e-3


class KeyPoseConfig(Strict):
    phase: str = Field(min_length=1)
    # the share of the cycle (of the leg cycle, in ``legs``) this key-pose is held for
    share: Annotated[float, Field(gt=0, lt=1)] | None = None
    # the pelvis' roll (degrees, the swimmer's left side up) the balance holds in this key-pose
    # (0: flat; the crawl's hips roll about 20 each way, Psycharakis & Sanders 2010)
    body_roll: Annotated[float, Field(ge=-60, le=60)] | None = None
    targets: dict[str, float]


def _check_shares(poses: list[KeyPoseConfig], where: tuple[str | int, ...]) -> None:
    given = [p.share is not None for p in poses]
    if any(given) and not all(given):
        i = given.index(False)
        raise Invalid((*where, i), "give every key-pose a share of the cycle, or none (equal "
                                   f"shares); key-pose {i} ({poses[i].phase}) has none")
    if all(given):
        total = sum(p.share for p in poses)
        if abs(total - 1.0) > _SHARE_SUM_TOLERANCE:
            raise Invalid((*where, 0, "share"),
                          f"the key-poses' shares add up to {total:.3f}; they must add up to 1 "
                          f"(the whole cycle)")


class LegsConfig(Strict):
    """The legs' own key-poses: hips, knees and ankles only, repeated ``per_cycle`` times."""

    per_cycle: Annotated[int, Field(ge=1, le=8)]
    key_poses: list[KeyPoseConfig] = Field(min_length=2)


class AnalysisPhaseConfig(Strict):
    """A phase of the comparison: it starts at a kinematic event of the arm (the vocabulary is
    the analysis' event detector's, app/analysis/events.py; sim only carries it)."""

    name: str = Field(min_length=1)
    starts: str = Field(min_length=1)


def _is_leg(name: str) -> bool:
    base = name[2:] if name[:2] in ("l_", "r_") else name
    return base.split("_", 1)[0] in LEG_JOINTS


class AdaptiveGainsConfig(Strict):
    """Gains that follow the cycle (the thesis' proposal for its cycle-duration findings, 5.2):
    every servo's kp and damping times ``(reference_cycle_s / cycle) ** exponent``, so that a
    shorter cycle swims with stronger servos and a longer one with weaker."""

    reference_cycle_s: Annotated[float, Field(gt=0)]  # the cycle the gains are right for
    exponent: Annotated[float, Field(gt=0, le=3)] = 1.0


class StyleConfig(Strict):
    """One style file."""

    orientation: Orientation
    cycle_duration_s: Annotated[float, Field(gt=0)]
    alternate: bool
    breathing: str
    gain_scale: dict[str, Annotated[float, Field(gt=0)]] = Field(default_factory=dict)
    adaptive_gains: AdaptiveGainsConfig | None = None  # off unless given
    key_poses: list[KeyPoseConfig] = Field(min_length=2)
    legs: LegsConfig | None = None
    analysis_phases: list[AnalysisPhaseConfig] = Field(default_factory=list)
    # joints this style's key-poses were posed for as ball joints (swimmer.yaml `ball`): the
    # path between key-poses differs from a hinge chain's, so a style tuned on one swims
    # differently on the other; the swimmer config's own choice holds for the joints not named
    ball_joints: list[str] = Field(default_factory=list)
    # the joint set (swimmer.yaml `joint_sets`) the key-poses are posed within, when it is not
    # the swimmer config's own (the thesis' versions of the strokes: `thesis`); a swim's
    # --joint-set still overrides it
    joint_set: str | None = None
    # the lungs preset (swimmer.yaml `lungs.presets`) the style was tuned at, when it is not
    # the swimmer config's own (the float changes how a stroke swims: the styles tuned at the
    # human float); a swim's --lungs still overrides it
    lungs_preset: str | None = None

    def check(self) -> None:
        _check_shares(self.key_poses, ("key_poses",))
        sections = [("key_poses", self.key_poses)]
        if self.legs is not None:
            _check_shares(self.legs.key_poses, ("legs", "key_poses"))
            sections.append(("legs.key_poses", self.legs.key_poses))
            for i, pose in enumerate(self.key_poses):
                for name in pose.targets:
                    if _is_leg(name):
                        raise Invalid(("key_poses", i, "targets", name),
                                      "the legs have their own key-poses (legs:) in this "
                                      "style; give their targets there")
            for i, pose in enumerate(self.legs.key_poses):
                if pose.body_roll is not None:
                    raise Invalid(("legs", "key_poses", i, "body_roll"),
                                  "the body's roll belongs to the stroke's key-poses "
                                  "(key_poses), not the legs'")
                for name in pose.targets:
                    if not _is_leg(name):
                        raise Invalid(("legs", "key_poses", i, "targets", name),
                                      f"legs: key-poses drive {', '.join(LEG_JOINTS)} only; "
                                      "give the other joints in key_poses")
        for where, poses in sections:
            for i, pose in enumerate(poses):
                if not self.alternate:
                    continue
                for name in pose.targets:
                    if name.startswith("r_"):
                        raise Invalid((*where.split("."), i, "targets", name),
                                      "an alternating style gives the left side only; the "
                                      "right follows half a cycle later")


@dataclass(frozen=True)
class Clock:
    """A set of DOFs driven through key-poses on one clock.

    ``starts[i]`` is the fraction of the clock's period at which key-pose ``i`` begins (``starts
    [0] = 0``); the period is the stroke cycle over ``per_cycle``; ``lag`` is the fraction of
    a period the clock runs behind the stroke's (0.5 for the right limbs of an alternating
    style). ``targets[i]`` holds key-pose ``i``'s target (rad) for each of ``dofs``.
    """

    dofs: tuple[str, ...]
    starts: tuple[float, ...]
    targets: tuple[tuple[float, ...], ...]
    per_cycle: int = 1
    lag: float = 0.0

    def pose_index(self, t_s: float, cycle_s: float) -> int:
        """The key-pose this clock holds at time ``t_s``."""
        x = (t_s * self.per_cycle / cycle_s - self.lag) % 1.0
        return int(np.searchsorted(self.starts, x, side="right")) - 1


@dataclass(frozen=True)
class Style:
    """A style resolved onto a body: key-poses on clocks whose targets cover every DOF once.

    ``clocks[0]`` is the stroke's own (the left arm and the trunk, or all the limbs of a
    symmetric style): its key-pose index and ``phases`` are what the Trajectory records.
    """

    name: str
    orientation: Orientation
    cycle_duration_s: float
    phases: tuple[str, ...]
    clocks: tuple[Clock, ...]
    gain_scale: dict[str, float]  # per DOF, multiplies kp and kv
    breathing: str
    source: str
    # the comparison's phases: (name, the arm event that starts it), in cycle order
    analysis_phases: tuple[tuple[str, str], ...] = ()
    alternate: bool = False  # the right limbs follow the left half a cycle later
    # per key-pose of the stroke's clock: the pelvis roll (rad, left side up) balance holds
    body_roll_rad: tuple[float, ...] = ()

    @property
    def n_poses(self) -> int:
        return len(self.phases)

    @property
    def pose_duration_s(self) -> float:
        """The cycle over the number of key-poses: the unit breathing patterns count in
        ("states"), whatever the key-poses' own shares."""
        return self.cycle_duration_s / self.n_poses

    @property
    def shares(self) -> tuple[float, ...]:
        """Each key-pose's share of the cycle (the stroke's own clock)."""
        s = (*self.clocks[0].starts, 1.0)
        return tuple(b - a for a, b in itertools.pairwise(s))

    def pose_index(self, t_s: float) -> int:
        """The key-pose of the stroke's own clock at time ``t_s``."""
        return self.clocks[0].pose_index(t_s, self.cycle_duration_s)

    def targets_at(self, t_s: float) -> dict[str, float]:
        """Every DOF's target (rad) at time ``t_s``, as the controller sets them."""
        out: dict[str, float] = {}
        for c in self.clocks:
            out.update(zip(c.dofs, c.targets[c.pose_index(t_s, self.cycle_duration_s)],
                           strict=True))
        return out


def styles_dir() -> Path:
    return sample_configs_dir() / "styles"


def available_styles() -> list[str]:
    return sorted(p.stem for p in styles_dir().glob("*.yaml"))


def style_stroke(name_or_path: str | Path) -> str:
    """The stroke a style is, by its name or its file's stem: ``front_crawl``,
    ``human_float/front_crawl`` and ``.../front_crawl.yaml`` are all the front crawl."""
    return Path(name_or_path).stem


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


def _starts(poses: list[KeyPoseConfig]) -> tuple[float, ...]:
    if poses[0].share is None:
        return tuple(i / len(poses) for i in range(len(poses)))
    shares = np.array([p.share for p in poses], dtype=float)
    return tuple(float(x) for x in np.concatenate(([0.0], np.cumsum(shares / shares.sum())[:-1])))


def _resolve(body: Body, poses: list[KeyPoseConfig], where: tuple[str, ...], source,
             ) -> list[dict[str, float]]:
    out = []
    for i, pose in enumerate(poses):
        try:
            out.append(resolve_targets(body, pose.targets, (*where, i, "targets")))
        except Invalid as e:
            raise source.error(e.loc, f"key-pose {i} ({pose.phase}): {e.message}") from None
    return out


def _clocks(body: Body, cfg: StyleConfig, source) -> tuple[Clock, ...]:
    """The style's clocks; each DOF of ``body`` on exactly one."""
    dofs = [d.name for d in body.dofs]
    main = _resolve(body, cfg.key_poses, ("key_poses",), source)
    starts = _starts(cfg.key_poses)
    legs = (_resolve(body, cfg.legs.key_poses, ("legs", "key_poses"), source)
            if cfg.legs is not None else None)
    groups: list[tuple[list[str], list[dict[str, float]], tuple[float, ...], int, float]] = []

    def add(names: list[str], poses, st, per_cycle: int) -> None:
        if not names:
            return
        if cfg.alternate:
            right = [n for n in names if n.startswith("r_")]
            left = [n for n in names if not n.startswith("r_")]
            groups.append((left, poses, st, per_cycle, 0.0))
            # the right limbs take the left's targets, half a period behind
            mirrored = [{n: p.get("l_" + n[2:], p[n]) for n in right} for p in poses]
            groups.append((right, mirrored, st, per_cycle, 0.5))
        else:
            groups.append((names, poses, st, per_cycle, 0.0))

    if legs is None:
        add(dofs, main, starts, 1)
    else:
        add([n for n in dofs if not _is_leg(n)], main, starts, 1)
        add([n for n in dofs if _is_leg(n)], legs, _starts(cfg.legs.key_poses),
            cfg.legs.per_cycle)
    return tuple(Clock(dofs=tuple(names), starts=st,
                       targets=tuple(tuple(p[n] for n in names) for p in poses),
                       per_cycle=per_cycle, lag=lag)
                 for names, poses, st, per_cycle, lag in groups)


def body_for_style(swimmer: SwimmerConfig, name_or_path: str | Path,
                   joint_set: str | None = None, lungs_preset: str | None = None) -> Body:
    """The body a style swims with: ``swimmer`` in ``joint_set`` (given: a swim's --joint-set;
    else the style's own ``joint_set``; else the swimmer config's) and with the lungs of
    ``lungs_preset`` (given: a swim's --lungs; else the style's; else the swimmer config's),
    with the joints the style
    names in ``ball_joints`` made ball joints (errors name the file and line: an unknown joint
    set or joint, or one the joint set does not give all three DOFs)."""
    swimmer = configio.override(swimmer, "--joint-set", joint_set=joint_set)
    swimmer = configio.override(swimmer, "--lungs", lungs_preset=lungs_preset)
    path = style_path(name_or_path)
    data, source = configio.read_yaml(path)
    cfg = configio.validate(StyleConfig, data, source)
    if joint_set is None and cfg.joint_set is not None:
        if cfg.joint_set not in swimmer.joint_sets:
            raise source.error(("joint_set",), f"unknown joint set {cfg.joint_set!r}; known: "
                                               f"{', '.join(swimmer.joint_sets)}")
        joint_set = cfg.joint_set
    if lungs_preset is None and cfg.lungs_preset is not None:
        lungs = swimmer.lungs.presets if swimmer.lungs is not None else {}
        if cfg.lungs_preset not in lungs:
            raise source.error(("lungs_preset",), f"unknown lungs preset {cfg.lungs_preset!r}; "
                                                  f"known: {', '.join(lungs) or 'none'}")
        swimmer = swimmer.model_copy(update={"lungs_preset": cfg.lungs_preset})
    if not cfg.ball_joints:
        return build_body(swimmer, joint_set)
    joints = dict(swimmer.joints)
    set_name = joint_set or swimmer.joint_set
    for i, name in enumerate(cfg.ball_joints):
        if name not in joints:
            raise source.error(("ball_joints", i), f"unknown joint {name!r}; known: "
                                                   f"{', '.join(sorted(joints))}")
        given = swimmer.joint_sets.get(set_name, {}).get(name, {})
        if len(joints[name].dofs) != 3 or set(given) != set(joints[name].dofs):
            raise source.error(("ball_joints", i),
                               f"{name} is a ball joint only with its three DOFs "
                               f"({', '.join(joints[name].dofs)}); joint set {set_name!r} "
                               f"gives {', '.join(given) or 'none'}")
        joints[name] = joints[name].model_copy(update={"ball": True})
    return build_body(swimmer.model_copy(update={"joints": joints}), joint_set)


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
    cycle = cycle_duration_s or cfg.cycle_duration_s
    adapt = 1.0
    if cfg.adaptive_gains is not None:
        a = cfg.adaptive_gains
        adapt = (a.reference_cycle_s / cycle) ** a.exponent
    gains = {d.name: adapt * cfg.gain_scale.get(s.joint, 1.0) for s in body.segments
             for d in s.dofs}
    return Style(
        name=path.stem, orientation=cfg.orientation,
        cycle_duration_s=cycle,
        phases=tuple(p.phase for p in cfg.key_poses), clocks=_clocks(body, cfg, source),
        gain_scale=gains, breathing=cfg.breathing, source=str(path),
        analysis_phases=tuple((p.name, p.starts) for p in cfg.analysis_phases),
        alternate=cfg.alternate,
        body_roll_rad=tuple(math.radians(p.body_roll or 0.0) for p in cfg.key_poses))
