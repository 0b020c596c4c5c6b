"""The float experiment: the relaxed swimmer dropped into the pool comes to rest at its waterline.

``strokelab float`` runs it; the physics tests compare its waterline with Archimedes.
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass

import numpy as np

from sim.body import Body
from sim.config import WaterConfig
from sim.pose import load_pose
from sim.world import PRONE_QUAT, World

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FloatResult:
    """Where the swimmer floats, averaged over the last ``average_s`` of the run.

    ``draft_m``: depth of its lowest point below the surface; ``equilibrium_height_m``: height of
    its centre of mass (negative: below the surface); ``roll_deg``, ``pitch_deg``: of the pelvis
    (0, 0 is prone and level; pitch positive head up); ``realtime_factor``: simulated seconds per
    wall-clock second of stepping.
    """

    draft_m: float
    equilibrium_height_m: float
    roll_deg: float
    pitch_deg: float
    realtime_factor: float
    voxels_per_axis: int
    fluid_model: str

    def to_dict(self) -> dict[str, float | int | str]:
        return asdict(self)


def float_swimmer(body: Body, water: WaterConfig, seconds: float, pose: str = "relaxed",
                  average_s: float = 1.0, world: World | None = None) -> FloatResult:
    """Drop ``body`` prone at the surface, hold ``pose`` with the PD servos, simulate ``seconds``.

    Pass ``world`` to inspect the final state afterwards (it must be built from ``body`` and
    ``water``).
    """
    if seconds <= 0:
        raise ValueError(f"seconds must be positive (got {seconds})")
    world = world or World(body, water)
    targets = load_pose(body, pose)
    start = (0.25 * water.pool.length_m, 0.0, 0.0)
    world.place(start, PRONE_QUAT, targets)
    n_steps = max(1, round(seconds / world.dt_s))
    n_avg = min(n_steps, max(1, round(average_s / world.dt_s)))
    samples = np.empty((n_avg, 4))
    wall = time.perf_counter()
    world.step(n_steps - n_avg)
    for i in range(n_avg):
        world.step()
        roll, pitch = world.roll_pitch_deg()
        samples[i] = (-world.lowest_point_m(), world.com_m()[2], roll, pitch)
    wall = time.perf_counter() - wall
    draft, height, roll, pitch = samples.mean(axis=0)
    result = FloatResult(
        draft_m=float(draft), equilibrium_height_m=float(height), roll_deg=float(roll),
        pitch_deg=float(pitch), realtime_factor=float(n_steps * world.dt_s / wall),
        voxels_per_axis=water.voxels_per_axis, fluid_model=water.fluid_model)
    log.info("float: %s", result)
    return result
