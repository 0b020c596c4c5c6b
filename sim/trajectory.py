"""The Trajectory (DESIGN.md data contract): a simulated swim, as written by ``sim`` and read by
everything downstream (rendering, comparison, web).

Shapes: T samples, B segments (boxes), K keypoints, J joint degrees of freedom, P key-poses.
Positions are in the pool frame (m); box poses are those of the boxes themselves (their centres
and orientations), so a renderer needs nothing but this file.
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from common.files import atomic_path
from sim.errors import StrokelabError

FORMAT = "strokelab.trajectory/1"
_ARRAYS = ("t", "box_pos", "box_quat", "box_half_size", "keypoints", "joint_angles",
           "key_pose", "cycle", "torso_density")
_NAMES = ("box_names", "keypoint_names", "joint_names", "phase_names")


class TrajectoryError(StrokelabError):
    """A file that is not a readable strokelab Trajectory."""


@dataclass
class Trajectory:
    """A simulated swim.

    - ``t [T]`` (s); ``box_pos [T,B,3]`` (m), ``box_quat [T,B,4]`` (w, x, y, z) of each
      segment's box; ``box_half_size [B,3]`` (m); ``box_names [B]``;
    - ``keypoints [T,K,3]`` (m), the skeleton sites; ``keypoint_names [K]``;
    - ``joint_angles [T,J]`` (rad); ``joint_names [J]``;
    - ``key_pose [T]`` state-machine pose index, ``cycle [T]`` stroke cycle index,
      ``phase_names [P]`` the phase of each key-pose; ``torso_density [T]`` (kg/m^3);
    - ``metadata``: style, cycle duration, voxels per axis, fluid model, breathing, start,
      target, the configs used, and the swim's summary.
    """

    t: np.ndarray
    box_names: list[str]
    box_pos: np.ndarray
    box_quat: np.ndarray
    box_half_size: np.ndarray
    keypoint_names: list[str]
    keypoints: np.ndarray
    joint_names: list[str]
    joint_angles: np.ndarray
    key_pose: np.ndarray
    cycle: np.ndarray
    phase_names: list[str]
    torso_density: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.t)

    def keypoint(self, name: str) -> np.ndarray:
        """[T,3] positions of one keypoint."""
        return self.keypoints[:, self.keypoint_names.index(name)]

    def joint(self, name: str) -> np.ndarray:
        """[T] angle (rad) of one joint degree of freedom."""
        return self.joint_angles[:, self.joint_names.index(name)]

    def phase(self) -> list[str]:
        """[T] phase name at each sample."""
        return [self.phase_names[i] for i in self.key_pose]

    def save(self, path: Path) -> Path:
        """Write ``.npz`` atomically (temporary file, then rename)."""
        path = Path(path)
        if path.suffix != ".npz":
            raise TrajectoryError(f"{path}: a trajectory file ends in .npz")
        arrays = {k: getattr(self, k) for k in _ARRAYS}
        arrays.update({k: np.array(getattr(self, k), dtype=str) for k in _NAMES})
        arrays["format"] = np.array(FORMAT)
        arrays["metadata"] = np.array(json.dumps(self.metadata))
        try:
            with atomic_path(path) as tmp, open(tmp, "wb") as f:
                np.savez_compressed(f, **arrays)
        except OSError as e:
            raise TrajectoryError(f"cannot write {path}: {e}") from None
        return path

    @classmethod
    def load(cls, path: Path) -> Trajectory:
        """Read a file written by :meth:`save`; anything else gets a clear error."""
        path = Path(path)
        if not path.is_file():
            raise TrajectoryError(f"{path}: no such trajectory file")
        try:
            with np.load(path, allow_pickle=False) as z:
                if "format" not in z.files or str(z["format"]) != FORMAT:
                    raise TrajectoryError(f"{path}: not a strokelab trajectory (no "
                                          f"'{FORMAT}' format mark)")
                missing = [k for k in (*_ARRAYS, *_NAMES, "metadata") if k not in z.files]
                if missing:
                    raise TrajectoryError(f"{path}: trajectory lacks {', '.join(missing)}")
                kw = {k: z[k] for k in _ARRAYS}
                kw.update({k: [str(x) for x in z[k]] for k in _NAMES})
                kw["metadata"] = json.loads(str(z["metadata"]))
        except TrajectoryError:
            raise
        except (OSError, EOFError, ValueError, zipfile.BadZipFile, json.JSONDecodeError) as e:
            raise TrajectoryError(f"{path}: not a readable trajectory ({e})") from None
        return cls(**kw)
