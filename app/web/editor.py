"""The key-pose editor (thesis 6.3: coaches changing poses by drag and drop by the pool): a
style file's key-poses edited joint by joint, the posed swimmer seen from the side, a limb
dragged to where it should be, the key-poses' shares of the cycle set, the result saved as a
style file of the athlete's library.

An edit is data on top of a base style (a shipped one or one of the library): ``targets``
{pose index: {joint name (degrees, as style files name them): value}} and ``shares`` [one per
key-pose, or None]. :func:`edited_yaml` writes the base file's data with them, and
:func:`check` reads it back through :func:`sim.style.load_style`, so the joint limits and every
rule of a style file hold (an edit beyond a limit is refused saying which). The side view is
the body's forward kinematics (MuJoCo ``mj_forward``, no stepping) with every joint at its
target at the start of the key-pose (``Style.targets_at``: the right arm half a cycle later in
alternating styles, as it swims).
"""

from __future__ import annotations

import copy
import functools
import math
import tempfile
from pathlib import Path

import numpy as np
import yaml

from common.errors import StrokelabError
from common.files import atomic_write_text

# What dragging a keypoint turns (the joint whose distal segment it ends), in side view.
DRAG = {"l_elbow": "shoulder_flexion", "l_wrist": "elbow_flexion", "l_hand": "wrist_flexion",
        "l_knee": "hip_flexion", "l_ankle": "knee_flexion", "l_toe": "ankle_plantarflexion",
        "head": "neck_flexion", "r_elbow": "shoulder_flexion", "r_wrist": "elbow_flexion",
        "r_hand": "wrist_flexion", "r_knee": "hip_flexion", "r_ankle": "knee_flexion",
        "r_toe": "ankle_plantarflexion"}
BONES = (("head", "neck"), ("neck", "l_shoulder"), ("neck", "r_shoulder"),
         ("l_shoulder", "l_elbow"), ("l_elbow", "l_wrist"), ("l_wrist", "l_hand"),
         ("r_shoulder", "r_elbow"), ("r_elbow", "r_wrist"), ("r_wrist", "r_hand"),
         ("l_shoulder", "l_hip"), ("r_shoulder", "r_hip"), ("l_hip", "r_hip"),
         ("l_hip", "l_knee"), ("l_knee", "l_ankle"), ("l_ankle", "l_toe"),
         ("r_hip", "r_knee"), ("r_knee", "r_ankle"), ("r_ankle", "r_toe"))


@functools.cache
def _body():
    from sim.body import build_body
    from sim.config import SwimmerConfig

    return build_body(SwimmerConfig.load())


def base_data(path: Path) -> dict:
    """A style file's data (YAML)."""
    return yaml.safe_load(Path(path).read_text(encoding="utf-8"))


def apply(data: dict, targets: dict | None, shares: list | None) -> dict:
    """The style data with ``targets`` {pose index: {joint: degrees}} and ``shares`` set."""
    out = copy.deepcopy(data)
    poses = out["key_poses"]
    for key, edits in (targets or {}).items():
        i = int(key)
        if not 0 <= i < len(poses):
            raise StrokelabError(f"key-pose {i}: the style has key-poses 0-{len(poses) - 1}")
        for name, value in edits.items():
            if not (isinstance(value, int | float) and math.isfinite(value)):
                raise StrokelabError(f"key-pose {i}, {name}: give degrees (got {value!r})")
            poses[i]["targets"][str(name)] = round(float(value), 2)
    if shares is not None:
        if len(shares) != len(poses):
            raise StrokelabError(f"shares: give one per key-pose ({len(poses)}), got "
                                 f"{len(shares)}")
        vals = [float(s) for s in shares]
        if not all(math.isfinite(v) and v > 0 for v in vals):
            raise StrokelabError("shares: every key-pose needs a share above 0")
        total = sum(vals)
        for p, v in zip(poses, vals, strict=True):
            p["share"] = round(v / total, 4)
        poses[-1]["share"] = round(1.0 - sum(p["share"] for p in poses[:-1]), 4)
    return out


def edited_yaml(data: dict, comment: str) -> str:
    return f"# {comment}\n" + yaml.safe_dump(data, sort_keys=False, width=100)


def check(data: dict, name: str = "edited"):
    """The :class:`sim.style.Style` of the edited data, through the style file reader; a
    :class:`StrokelabError` saying what breaks a rule (a joint beyond its limits...)."""
    from sim.style import load_style

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{name}.yaml"
        path.write_text(edited_yaml(data, "edit"), encoding="utf-8")
        try:
            return load_style(path, _body())
        except StrokelabError as e:
            raise StrokelabError(str(e).replace(str(path), "the edited style")) from None


def joint_name(data: dict, dof: str, side: str) -> str:
    """How the style files name ``dof`` on ``side``: sided (``l_elbow_flexion``) in an
    alternating style (the left leads; the right follows), else without side."""
    sided = f"{side}_{dof}" if dof.split("_")[0] in ("shoulder", "elbow", "wrist", "hip",
                                                     "knee", "ankle") else dof
    if data.get("alternate"):
        return sided.replace("r_", "l_", 1) if sided.startswith("r_") else sided
    return dof


def limits(dof_names) -> dict[str, list[float]]:
    """The joint limits (degrees) of the body's DOFs, by name."""
    dofs = {d.name: d.range_rad for d in _body().dofs}
    return {n: [round(math.degrees(dofs[n][0]), 1), round(math.degrees(dofs[n][1]), 1)]
            for n in dof_names if n in dofs}


class Poser:
    """The body posed by joint targets: forward kinematics only."""

    def __init__(self):
        import mujoco

        from sim.config import WaterConfig
        from sim.world import PRONE_QUAT, World

        self._mj = mujoco
        self.world = World(_body(), WaterConfig.load())
        self.world.place((0.0, 0.0, 0.0), PRONE_QUAT)
        m = self.world.model
        self.names = [k.name for k in _body().keypoints]
        self.sites = [m.site(n).id for n in self.names]
        self.qadr = {n: m.joint(n).qposadr[0] for n in self.world.joint_names}
        self.q0 = self.world.data.qpos.copy()

    def keypoints(self, q: dict[str, float]) -> np.ndarray:
        """[K,3] m, pool frame, with the joints at ``q`` (rad by DOF name)."""
        d = self.world.data
        d.qpos[:] = self.q0
        for n, v in q.items():
            if n in self.qadr:
                d.qpos[self.qadr[n]] = v
        self._mj.mj_forward(self.world.model, d)
        return d.site_xpos[self.sites].copy()


@functools.cache
def poser() -> Poser:
    return Poser()


def pose_targets(style, index: int) -> dict[str, float]:
    """Every DOF's target (rad) as the controller sets them at the start of key-pose
    ``index``."""
    starts = style.clocks[0].starts
    t = (starts[index] + 1e-6) * style.cycle_duration_s
    return style.targets_at(t)


def side_view(style, index: int, q: dict[str, float] | None = None) -> dict:
    """The key-pose seen from the swimmer's left: {keypoint: [x, z]} m (x along the swim,
    z up, the pelvis at the origin), and the bones to draw."""
    p = poser()
    kp = p.keypoints(q if q is not None else pose_targets(style, index))
    hips = kp[[p.names.index("l_hip"), p.names.index("r_hip")]].mean(axis=0)
    rel = kp - hips
    return {"points": {n: [round(float(rel[i, 0]), 4), round(float(rel[i, 2]), 4)]
                       for i, n in enumerate(p.names)},
            "depth": {n: round(float(rel[i, 1]), 4) for i, n in enumerate(p.names)},
            "bones": BONES}


def drag(style, data: dict, index: int, keypoint: str, to_xz: tuple[float, float]
         ) -> tuple[str, float]:
    """(joint name as the style file names it, degrees): the value of the joint ``keypoint``
    hangs from that brings it nearest ``to_xz`` (side view, m from the pelvis), searched within
    the joint's limits (a drag beyond them stops at the limit)."""
    if keypoint not in DRAG:
        raise StrokelabError(f"{keypoint}: not a point to drag; drag one of "
                             + ", ".join(sorted(DRAG)))
    side = keypoint[0] if keypoint[:2] in ("l_", "r_") else ""
    dof = DRAG[keypoint]
    sided = f"{side}_{dof}" if side else dof
    body_dofs = {d.name: d for d in _body().dofs}
    if sided not in body_dofs:
        raise StrokelabError(f"{keypoint}: this body has no joint {sided}")
    if data.get("alternate") and side == "r":
        raise StrokelabError("in an alternating style the right arm and leg follow the left "
                             "half a cycle later: drag the left ones")
    if data.get("legs") and dof.split("_")[0] in ("hip", "knee", "ankle"):
        raise StrokelabError("this style's legs have their own key-poses (legs:); the editor "
                             "edits the stroke's key-poses")
    p = poser()
    q = pose_targets(style, index)
    moved = [sided] if data.get("alternate") or not side else [f"l_{dof}", f"r_{dof}"]
    lo, hi = body_dofs[sided].range_rad
    k = p.names.index(keypoint)
    il, ir = p.names.index("l_hip"), p.names.index("r_hip")
    goal = np.asarray(to_xz, float)

    def miss(v: float) -> float:
        kp = p.keypoints({**q, **dict.fromkeys(moved, v)})
        rel = kp[k] - 0.5 * (kp[il] + kp[ir])
        return float(np.hypot(rel[0] - goal[0], rel[2] - goal[1]))

    grid = np.linspace(lo, hi, 73)
    best = grid[int(np.argmin([miss(v) for v in grid]))]
    step = (hi - lo) / 72
    fine = np.clip(np.linspace(best - step, best + step, 21), lo, hi)
    best = float(fine[int(np.argmin([miss(v) for v in fine]))])
    name = joint_name(data, dof, side or "l")
    return name, round(math.degrees(best), 1)


def save(folder: Path, id_: str, data: dict, comment: str) -> Path:
    """The edited style as ``folder/<id>.yaml``, atomically."""
    folder.mkdir(parents=True, exist_ok=True)
    return atomic_write_text(folder / f"{id_}.yaml", edited_yaml(data, comment))
