"""The water acting on a MuJoCo model: buoyancy and drag applied every step via ``xfrc_applied``.

:class:`Water` binds the kernels of :mod:`sim.fluid` to a model's bodies by name and keeps the
last per-segment breakdown (buoyancy, pressure, friction) for plots and debugging.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from sim import fluid
from sim.body import Body
from sim.config import WaterConfig
from sim.voxels import WaterTables, build_tables

_MODEL_CODE = {"surface": 0, "thesis": 1}


@dataclass(frozen=True)
class Breakdown:
    """Water wrenches of one instant: ``wrench [S,3,6]`` per segment and term
    (``fluid.TERMS``: buoyancy, pressure, friction), force [N] then torque about the segment's
    COM [N m], world frame."""

    names: tuple[str, ...]
    wrench: np.ndarray

    def force(self, segment: str | None = None, term: str | None = None) -> np.ndarray:
        """Force [3] (N) on a segment (or all) from a term (or all)."""
        return self._select(segment, term)[..., :3].reshape(-1, 3).sum(axis=0)

    def torque(self, segment: str, term: str | None = None) -> np.ndarray:
        """Torque [3] (N m) about the segment's COM."""
        return self._select(segment, term)[..., 3:].reshape(-1, 3).sum(axis=0)

    def _select(self, segment: str | None, term: str | None) -> np.ndarray:
        w = self.wrench
        if segment is not None:
            w = w[self.names.index(segment)]
        if term is not None:
            w = w[..., fluid.TERMS.index(term), :]
        return w


class Water:
    """Buoyancy and drag of the pool's water on the segments of ``body`` in ``model``."""

    def __init__(self, model: mujoco.MjModel, body: Body, cfg: WaterConfig):
        self.cfg = cfg
        self.fluid_model = cfg.fluid_model
        self.voxels_per_axis = cfg.voxels_per_axis
        self.tables: WaterTables = build_tables(body, cfg.voxels_per_axis,
                                                cfg.surface_drag.cover_tolerance_m)
        self.body_id = np.array([model.body(n).id for n in self.tables.names], dtype=np.int64)
        self.root_id = model.body_rootid[self.body_id].astype(np.int64)
        self.volume = self.tables.volume.copy()  # mutable: breathing changes it
        self.wrench = np.zeros((len(self.body_id), len(fluid.TERMS), 6))
        self._open = self.tables.open_
        # Effective translational mass and rotational inertia of each segment in the
        # articulated body (MuJoCo's body_invweight0, at the model's reference pose).
        inv = model.body_invweight0[self.body_id]
        self.mass_eff = 1.0 / np.maximum(inv[:, 0], 1e-12)
        self.inertia_eff = 1.0 / np.maximum(inv[:, 1], 1e-12)
        self.drag_scale = np.ones(len(self.body_id))  # 1: drag not limited this step
        # Step over which drag may not remove more than a segment's kinetic energy (see
        # fluid._limit_drag); 0 switches the limit off, to look at the drag laws alone.
        self.limit_dt_s = float(model.opt.timestep)
        self._code = _MODEL_CODE[cfg.fluid_model]

    def set_density(self, segment: str, density_kg_m3: float) -> None:
        """Change a segment's density (the lungs): its buoyant volume, not its look."""
        i = self.tables.names.index(segment)
        self.volume[i] = self.tables.mass[i] / density_kg_m3

    def apply(self, data: mujoco.MjData) -> int:
        """Wrenches for the kinematics in ``data`` (after mj_step1 or mj_forward): the breakdown
        into ``self.wrench``, the sums into ``data.xfrc_applied``. Returns -1, or the index of a
        segment whose wrench is not finite."""
        t = self.tables
        return fluid.water_wrenches(
            self._code, self.voxels_per_axis, data.xpos, data.xmat, data.xipos, data.cvel,
            data.subtree_com, self.body_id, self.root_id, t.center, t.half, self.volume, t.cd,
            self._open, self.cfg.water_density_kg_m3, self.cfg.gravity_m_s2,
            self.cfg.thesis_drag.drag_coefficient, self.cfg.surface_drag.skin_friction_coefficient,
            self.mass_eff, self.inertia_eff, self.limit_dt_s, self.wrench, self.drag_scale,
            data.xfrc_applied)

    def breakdown(self) -> Breakdown:
        return Breakdown(self.tables.names, self.wrench.copy())
