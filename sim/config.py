"""Config schemas of the simulation: the swimmer's body, the water, named poses.

Every default lives in the YAML files of ``sample_configs/``; the schemas here only say what is
allowed, so a value is never defined in two places. Degrees appear only in these files; the
rest of :mod:`sim` works in SI units and radians.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal, get_args

from pydantic import Field, StrictInt, field_validator

from common import configio
from common.configio import Invalid, Strict
from common.paths import sample_configs_dir

Positive = Annotated[float, Field(gt=0)]
Vec3 = tuple[float, float, float]
PositiveVec3 = tuple[Positive, Positive, Positive]

# The drag laws' names, in one place: the schema's Literal is built from the tuple (the CLI's
# choices read FLUID_MODELS too).
FLUID_MODELS = ("surface", "thesis")
FluidModel = Literal[FLUID_MODELS]
VOXELS_MIN, VOXELS_MAX = 1, 32
assert get_args(FluidModel) == FLUID_MODELS





# --------------------------------------------------------------------------------------------
# Swimmer body
# --------------------------------------------------------------------------------------------


class SegmentConfig(Strict):
    """One rigid box segment, in the standing pose (x anterior, y left, z up, metres)."""

    parent: str | None = None
    joint: str | None = None
    joint_m: Vec3 | None = None
    bilateral: bool = False
    mass_fraction: Positive
    # the lungs' segment leaves it out: its density is the lungs preset's (inhaled to exhaled)
    density_kg_m3: Positive | None = None
    size_m: PositiveVec3
    center_m: Vec3
    drag_coefficient: Annotated[float, Field(ge=0)]


class KeypointConfig(Strict):
    segment: str
    pos_m: Vec3
    bilateral: bool = False


class JointConfig(Strict):
    torque_limit_nm: Positive
    armature_kg_m2: Annotated[float, Field(ge=0)]
    dofs: dict[str, Vec3] = Field(min_length=1)
    # where the joint set gives the joint all three of its DOFs: one ball joint, driven by a PD
    # on its orientation (no gimbal pole); its DOFs are then the Euler angles of that
    # orientation, in the order listed (targets and the Trajectory's angles)
    ball: bool = False

    @field_validator("dofs")
    @classmethod
    def _axes_not_zero(cls, dofs: dict[str, Vec3]) -> dict[str, Vec3]:
        for name, axis in dofs.items():
            if sum(a * a for a in axis) < 1e-12:
                raise ValueError(f"the axis of {name!r} is zero; give a direction like [0, 1, 0]")
        return dofs


class LungsDensity(Strict):
    """The lungs' segment's density with the lungs full and emptied to a normal breath out."""

    inhaled_density_kg_m3: Positive
    exhaled_density_kg_m3: Positive


class LungsConfig(Strict):
    segment: str
    presets: dict[str, LungsDensity] = Field(min_length=1)


class ControlConfig(Strict):
    kp_nm_per_rad_per_kg: Positive
    kv_nms_per_rad_per_kg: Annotated[float, Field(ge=0)]


class SwimmerConfig(Strict):
    """``sample_configs/swimmer.yaml``: segments, joints, joint sets, keypoints, gains."""

    height_m: Positive
    mass_kg: Positive
    joint_set: str
    # which of `lungs.presets` sets the lungs' segment's density (the body's float)
    lungs_preset: str | None = None
    segments: dict[str, SegmentConfig] = Field(min_length=1)
    lungs: LungsConfig | None = None
    keypoints: dict[str, KeypointConfig] = Field(default_factory=dict)
    joints: dict[str, JointConfig] = Field(default_factory=dict)
    joint_sets: dict[str, dict[str, dict[str, tuple[float, float]]]] = Field(default_factory=dict)
    control: ControlConfig

    def scaled(self, height_m: float) -> SwimmerConfig:
        """The same swimmer grown or shrunk to ``height_m``: every length (segment sizes and
        centres, joint and keypoint positions) times f = height_m / height, the mass times
        f^3 (the same densities, so the same buoyancy per volume and the same float)."""
        f = height_m / self.height_m
        d = self.model_dump()
        for seg in d["segments"].values():
            seg["size_m"] = [v * f for v in seg["size_m"]]
            seg["center_m"] = [v * f for v in seg["center_m"]]
            if seg["joint_m"] is not None:
                seg["joint_m"] = [v * f for v in seg["joint_m"]]
        for kp in d["keypoints"].values():
            kp["pos_m"] = [v * f for v in kp["pos_m"]]
        d["height_m"] = height_m
        d["mass_kg"] = self.mass_kg * f ** 3
        new = type(self).model_validate(d)
        new.check()
        return new

    def check(self) -> None:
        """Cross-field checks: references, one root, mass fractions, ordered limits."""
        roots = [n for n, s in self.segments.items() if s.parent is None]
        if len(roots) != 1:
            raise Invalid(("segments",), f"exactly one segment needs no parent (found {roots})")
        for name, seg in self.segments.items():
            loc = ("segments", name)
            if seg.parent is None:
                if seg.joint is not None or seg.joint_m is not None:
                    raise Invalid((*loc, "joint"), "the root segment has no joint")
                continue
            if seg.parent not in self.segments:
                raise Invalid((*loc, "parent"), _unknown("segment", seg.parent, self.segments))
            if seg.bilateral is False and self.segments[seg.parent].bilateral:
                raise Invalid((*loc, "parent"), "a central segment cannot hang on a bilateral one")
            if seg.joint is None or seg.joint_m is None:
                raise Invalid(loc, "a segment with a parent needs `joint` and `joint_m`")
            if seg.joint not in self.joints:
                raise Invalid((*loc, "joint"), _unknown("joint", seg.joint, self.joints))
        for name in self.segments:  # every chain of parents must end at the root
            seen, at = [name], self.segments[name].parent
            while at is not None:
                if at in seen:
                    raise Invalid(("segments", name, "parent"),
                                  f"segments form a cycle: {' -> '.join([*seen, at])}")
                seen.append(at)
                at = self.segments[at].parent
        tops = [s.center_m[2] + s.size_m[2] / 2 for s in self.segments.values()]
        bottoms = [s.center_m[2] - s.size_m[2] / 2 for s in self.segments.values()]
        if abs(max(tops) - min(bottoms) - self.height_m) > 0.01:
            raise Invalid(("height_m",),
                          f"the segments stand {max(tops) - min(bottoms):.3f} m tall, not "
                          f"{self.height_m} m (head top minus soles, standing pose)")
        total = sum(s.mass_fraction * (2 if s.bilateral else 1) for s in self.segments.values())
        if abs(total - 1.0) > 1e-3:
            raise Invalid(
                ("segments",),
                f"mass fractions (bilateral ones counted twice) sum to {total:.4f}, not 1",
            )
        for name, kp in self.keypoints.items():
            if kp.segment not in self.segments:
                raise Invalid(("keypoints", name, "segment"),
                              _unknown("segment", kp.segment, self.segments))
            if kp.bilateral != self.segments[kp.segment].bilateral:
                raise Invalid(("keypoints", name, "bilateral"),
                              f"must match segment {kp.segment!r} (bilateral: "
                              f"{self.segments[kp.segment].bilateral})")
        lungs_segment = self.lungs.segment if self.lungs is not None else None
        for name, seg in self.segments.items():
            if name == lungs_segment and seg.density_kg_m3 is not None:
                raise Invalid(("segments", name, "density_kg_m3"),
                              "the lungs' segment takes its density from lungs.presets; "
                              "remove density_kg_m3 here")
            if name != lungs_segment and seg.density_kg_m3 is None:
                raise Invalid(("segments", name), "density_kg_m3 is missing")
        if self.lungs is not None:
            if self.lungs.segment not in self.segments:
                raise Invalid(("lungs", "segment"),
                              _unknown("segment", self.lungs.segment, self.segments))
            for preset, d in self.lungs.presets.items():
                if d.exhaled_density_kg_m3 < d.inhaled_density_kg_m3:
                    raise Invalid(("lungs", "presets", preset, "exhaled_density_kg_m3"),
                                  "exhaled lungs must be denser than inhaled "
                                  f"({d.inhaled_density_kg_m3:g} kg/m^3)")
            if self.lungs_preset is None:
                raise Invalid(("lungs_preset",), "missing: name one of lungs.presets ("
                              f"{', '.join(self.lungs.presets)})")
            if self.lungs_preset not in self.lungs.presets:
                raise Invalid(("lungs_preset",),
                              _unknown("lungs preset", self.lungs_preset, self.lungs.presets))
        elif self.lungs_preset is not None:
            raise Invalid(("lungs_preset",), "there is no `lungs` section to take it from")
        if self.joint_set not in self.joint_sets:
            raise Invalid(("joint_set",), _unknown("joint set", self.joint_set, self.joint_sets))
        used = {s.joint for s in self.segments.values() if s.joint is not None}
        for set_name, ranges in self.joint_sets.items():
            for joint, dofs in ranges.items():
                loc = ("joint_sets", set_name, joint)
                if joint not in self.joints:
                    raise Invalid(loc, _unknown("joint", joint, self.joints))
                for dof, (lo, hi) in dofs.items():
                    if dof not in self.joints[joint].dofs:
                        raise Invalid((*loc, dof),
                                      _unknown(f"degree of freedom of {joint}", dof,
                                               self.joints[joint].dofs))
                    if not lo < hi:
                        raise Invalid((*loc, dof),
                                      f"lower limit {lo} is not below upper limit {hi}")
            for joint in sorted(used - ranges.keys()):
                raise Invalid(("joint_sets", set_name),
                              f"no ranges for joint {joint!r}; list its degrees of freedom")

    @classmethod
    def load(cls, path: Path | None = None) -> SwimmerConfig:
        return configio.load(cls, path or sample_configs_dir() / "swimmer.yaml")

    def lungs_density(self) -> LungsDensity | None:
        """The lungs' segment's inhaled and exhaled density (kg/m^3) of the chosen preset."""
        return None if self.lungs is None else self.lungs.presets[self.lungs_preset]


def _unknown(kind: str, name: object, known: object) -> str:
    return f"unknown {kind} {name!r}; known: {', '.join(map(str, known))}"


# --------------------------------------------------------------------------------------------
# Water
# --------------------------------------------------------------------------------------------


class PoolConfig(Strict):
    length_m: Positive
    width_m: Positive
    depth_m: Positive


class ThesisDragConfig(Strict):
    drag_coefficient: Annotated[float, Field(ge=0)]


class SurfaceDragConfig(Strict):
    skin_friction_coefficient: Annotated[float, Field(ge=0)]
    cover_tolerance_m: Annotated[float, Field(ge=0)]


class WaterConfig(Strict):
    """``sample_configs/water.yaml``: water, pool, drag model, resolution, time step."""

    water_density_kg_m3: Positive
    gravity_m_s2: Positive
    pool: PoolConfig
    voxels_per_axis: Annotated[StrictInt, Field(ge=VOXELS_MIN, le=VOXELS_MAX)]
    fluid_model: FluidModel
    thesis_drag: ThesisDragConfig
    surface_drag: SurfaceDragConfig
    timestep_s: Annotated[float, Field(gt=0, le=0.05)]

    @classmethod
    def load(cls, path: Path | None = None) -> WaterConfig:
        return configio.load(cls, path or sample_configs_dir() / "water.yaml")


# --------------------------------------------------------------------------------------------
# Poses
# --------------------------------------------------------------------------------------------


class PosesConfig(Strict):
    """``sample_configs/poses.yaml``: named poses, joint targets in degrees by joint name."""

    poses: dict[str, dict[str, float]]
