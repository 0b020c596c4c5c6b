"""Joint targets by name: named poses (``sample_configs/poses.yaml``) resolved onto a body.

A target name without side (``shoulder_flexion``) sets both sides; a sided one
(``l_shoulder_flexion``) overrides it. Degrees in, radians out.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

from common.configio import Invalid, Source, read_yaml, validate
from sim.body import SIDES, Body
from sim.config import PosesConfig, sample_configs_dir
from sim.errors import ConfigError


def resolve_targets(body: Body, targets_deg: Mapping[str, float],
                    where: tuple[str | int, ...] = ()) -> dict[str, float]:
    """Targets (degrees) by DOF name -> radians for every DOF of ``body`` (unnamed ones 0).

    Raises :class:`~sim.configio.Invalid` at ``where + (name,)`` for a name that is no joint of
    this body, or a value outside the joint's limits in the body's joint set.
    """
    dofs = {d.name: d for d in body.dofs}
    out = dict.fromkeys(dofs, 0.0)
    # unsided names first, so that sided ones override them
    for name in sorted(targets_deg, key=lambda n: n[:2] in {f"{s}_" for s in SIDES}):
        value = targets_deg[name]
        names = [name] if name in dofs else [f"{s}_{name}" for s in SIDES if f"{s}_{name}" in dofs]
        if not names:
            known = sorted({n.split("_", 1)[1] if n[:2] in ("l_", "r_") else n for n in dofs})
            raise Invalid((*where, name),
                          f"unknown joint {name!r} in joint set {body.joint_set!r}; "
                          f"known: {', '.join(known)}")
        for n in names:
            lo, hi = dofs[n].range_rad
            rad = math.radians(value)
            if not lo - 1e-9 <= rad <= hi + 1e-9:
                raise Invalid((*where, name),
                              f"{value} degrees is outside the limits of {n} "
                              f"[{math.degrees(lo):g}, {math.degrees(hi):g}] "
                              f"in joint set {body.joint_set!r}")
            out[n] = rad
    return out


def load_pose(body: Body, name: str, path: Path | None = None) -> dict[str, float]:
    """The named pose of ``poses.yaml`` as radians for every DOF of ``body``; errors name the
    file and line (an unknown pose lists the known ones)."""
    data, source = read_yaml(path or sample_configs_dir() / "poses.yaml")
    poses = validate(PosesConfig, {"poses": data or {}},
                     Source(source.name, {("poses", *k): v for k, v in source.lines.items()}))
    if name not in poses.poses:
        raise ConfigError(f"{source.name}: unknown pose {name!r}; known: "
                          f"{', '.join(poses.poses)}")
    try:
        return resolve_targets(body, poses.poses[name], ("poses", name))
    except Invalid as e:
        raise Source(source.name, {("poses", *k): v for k, v in source.lines.items()}).error(
            e.loc, e.message) from None
