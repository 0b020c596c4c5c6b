"""The swimmer's body as concrete data: segments, joints and keypoints in SI units.

:func:`build_body` expands a :class:`~sim.config.SwimmerConfig` (bilateral entries mirrored,
degrees to radians, the chosen joint set applied) into a :class:`Body`, from which the MJCF is
generated (:mod:`sim.mjcf`) and the water tables are made (:mod:`sim.voxels`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sim.ball import check_axes
from sim.config import SegmentConfig, SwimmerConfig

SIDES = ("l", "r")


@dataclass(frozen=True)
class Dof:
    """One hinge: MJCF joint name, unit axis in the segment frame, range in radians."""

    name: str
    axis: tuple[float, float, float]
    range_rad: tuple[float, float]


@dataclass(frozen=True)
class Segment:
    """One rigid box. Frames are parallel to the standing frame in the standing pose.

    ``origin_m`` is the segment frame's origin in the standing frame (the joint to the parent,
    or the box centre for the root); ``center_m`` the box centre in the segment frame;
    ``half_size_m`` the box half extents [3].
    """

    name: str
    parent: str | None
    joint: str | None
    origin_m: tuple[float, float, float]
    center_m: tuple[float, float, float]
    half_size_m: tuple[float, float, float]
    mass_kg: float
    density_kg_m3: float
    drag_coefficient: float
    dofs: tuple[Dof, ...] = ()
    torque_limit_nm: float = 0.0
    armature_kg_m2: float = 0.0
    # one ball joint whose orientation the DOFs (three orthogonal axes) decompose, in order
    ball: bool = False
    joint_name: str = ""  # the MJCF name of the joint (``l_shoulder``); its DOFs' prefix

    @property
    def volume_m3(self) -> float:
        """Volume m / rho that buoyancy uses (the box's look may differ slightly)."""
        return self.mass_kg / self.density_kg_m3

    @property
    def box_volume_m3(self) -> float:
        return 8.0 * math.prod(self.half_size_m)


@dataclass(frozen=True)
class Keypoint:
    name: str
    segment: str
    pos_m: tuple[float, float, float]  # in the segment frame


@dataclass(frozen=True)
class Body:
    """Segments in tree order (parents first), keypoints, PD gains per kg of distal mass."""

    segments: tuple[Segment, ...]
    keypoints: tuple[Keypoint, ...] = ()
    kp_per_kg: float = 0.0
    kv_per_kg: float = 0.0
    lungs: tuple[str, float, float] | None = None  # segment, inhaled and exhaled kg/m^3
    joint_set: str = ""
    lungs_preset: str = ""  # the swimmer config's lungs preset the lungs' densities are from
    _by_name: dict[str, Segment] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        self._by_name.update({s.name: s for s in self.segments})

    def segment(self, name: str) -> Segment:
        return self._by_name[name]

    @property
    def root(self) -> Segment:
        return self.segments[0]

    @property
    def mass_kg(self) -> float:
        return sum(s.mass_kg for s in self.segments)

    @property
    def volume_m3(self) -> float:
        return sum(s.volume_m3 for s in self.segments)

    @property
    def dofs(self) -> tuple[Dof, ...]:
        return tuple(d for s in self.segments for d in s.dofs)

    def children(self, name: str) -> tuple[Segment, ...]:
        return tuple(s for s in self.segments if s.parent == name)

    def distal_mass_kg(self, name: str) -> float:
        """Mass of the segment and everything hanging on it (what its joint has to move)."""
        return self.segment(name).mass_kg + sum(
            self.distal_mass_kg(c.name) for c in self.children(name)
        )

    def standing_origin_m(self, name: str) -> np.ndarray:
        """Segment frame origin in the standing frame."""
        seg = self.segment(name)
        if seg.parent is None:
            return np.asarray(seg.origin_m)
        return self.standing_origin_m(seg.parent) + np.asarray(seg.origin_m)


def _mirror_point(p: tuple[float, float, float]) -> tuple[float, float, float]:
    return (p[0], -p[1], p[2])


def _mirror_axis(a: tuple[float, float, float]) -> tuple[float, float, float]:
    # A rotation axis is an axial vector: reflecting y -> -y maps it to (-x, y, -z).
    return (-a[0], a[1], -a[2])


def _names(name: str, bilateral: bool) -> list[tuple[str, str | None]]:
    return [(f"{s}_{name}", s) for s in SIDES] if bilateral else [(name, None)]


def build_body(cfg: SwimmerConfig, joint_set: str | None = None) -> Body:
    """Expand the config: mirror bilateral entries, apply the joint set, convert units."""
    set_name = joint_set or cfg.joint_set
    ranges = cfg.joint_sets.get(set_name, {})
    total = cfg.mass_kg
    segments: list[Segment] = []
    standing_origin: dict[str, tuple[float, float, float]] = {}

    for base, sc in _tree_order(cfg.segments):
        for name, side in _names(base, sc.bilateral):
            pt = _mirror_point if side == "r" else (lambda p: p)
            ax = _mirror_axis if side == "r" else (lambda a: a)
            origin_standing = pt(sc.joint_m) if sc.parent is not None else pt(sc.center_m)
            standing_origin[name] = origin_standing
            center = tuple(np.subtract(pt(sc.center_m), origin_standing))
            if sc.parent is None:
                parent, origin_rel = None, origin_standing
            else:
                parent = f"{side}_{sc.parent}" if cfg.segments[sc.parent].bilateral else sc.parent
                origin_rel = tuple(np.subtract(origin_standing, standing_origin[parent]))
            dofs: list[Dof] = []
            torque = armature = 0.0
            ball = False
            if sc.joint is not None:
                jc = cfg.joints[sc.joint]
                torque, armature = jc.torque_limit_nm, jc.armature_kg_m2
                joint_name = f"{side}_{sc.joint}" if side else sc.joint
                for dof, axis in jc.dofs.items():
                    if dof not in ranges.get(sc.joint, {}):
                        continue
                    lo, hi = ranges[sc.joint][dof]
                    a = np.asarray(ax(axis), dtype=float)
                    a = tuple(a / np.linalg.norm(a))
                    dofs.append(Dof(f"{joint_name}_{dof}", a,
                                    (math.radians(lo), math.radians(hi))))
                ball = jc.ball and len(dofs) == 3 == len(jc.dofs)
                if ball:
                    check_axes([d.axis for d in dofs])
            segments.append(Segment(
                name=name, parent=parent, joint=sc.joint,
                origin_m=tuple(float(x) for x in origin_rel),
                center_m=tuple(float(x) for x in center),
                half_size_m=tuple(0.5 * x for x in sc.size_m),
                mass_kg=sc.mass_fraction * total,
                density_kg_m3=(sc.density_kg_m3 if sc.density_kg_m3 is not None
                               else cfg.lungs_density().inhaled_density_kg_m3),
                drag_coefficient=sc.drag_coefficient,
                dofs=tuple(dofs), torque_limit_nm=torque, armature_kg_m2=armature,
                ball=ball, joint_name=joint_name if sc.joint is not None else "",
            ))

    keypoints = []
    for base, kc in cfg.keypoints.items():
        for name, side in _names(base, kc.bilateral):
            seg = f"{side}_{kc.segment}" if side else kc.segment
            p = _mirror_point(kc.pos_m) if side == "r" else kc.pos_m
            keypoints.append(Keypoint(name, seg, tuple(
                float(x) for x in np.subtract(p, standing_origin[seg]))))

    lungs = None
    if cfg.lungs is not None:
        d = cfg.lungs_density()
        lungs = (cfg.lungs.segment, d.inhaled_density_kg_m3, d.exhaled_density_kg_m3)
    return Body(
        segments=tuple(segments), keypoints=tuple(keypoints),
        kp_per_kg=cfg.control.kp_nm_per_rad_per_kg, kv_per_kg=cfg.control.kv_nms_per_rad_per_kg,
        lungs=lungs, joint_set=set_name, lungs_preset=cfg.lungs_preset or "",
    )


def _tree_order(segments: dict[str, SegmentConfig]) -> list[tuple[str, SegmentConfig]]:
    """Segments with every parent before its children (config order kept otherwise)."""
    done: list[str] = []
    pending = list(segments)
    while pending:
        progressed = False
        for name in list(pending):
            parent = segments[name].parent
            if parent is None or parent in done:
                done.append(name)
                pending.remove(name)
                progressed = True
        if not progressed:
            raise ValueError(f"segments form a cycle: {pending}")
    return [(n, segments[n]) for n in done]

