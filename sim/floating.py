"""The float experiment: the relaxed swimmer dropped into the pool comes to rest at its waterline.

``strokelab float`` runs it; the physics tests compare its waterline with Archimedes.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass

import numpy as np

from sim.body import Body
from sim.config import WaterConfig
from sim.errors import ConfigError
from sim.pose import load_pose
from sim.world import PRONE_QUAT, World

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FloatResult:
    """Where the swimmer floats, averaged over the end of the run.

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
                  average_s: float | None = None, world: World | None = None) -> FloatResult:
    """Drop ``body`` prone at the surface, hold ``pose`` with the PD servos, simulate ``seconds``
    and average the measures over the last ``average_s`` (default: the second half).

    Quadratic drag hardly damps small motions (and wave radiation, which damps a floating body
    most, is not modelled), so the swimmer still bobs after 10 s; averaging over the second half
    of a 10 s run lands within about 1% of the draft it settles at after minutes.
    Pass ``world`` to inspect the final state afterwards (built from ``body`` and ``water``).
    """
    if not (math.isfinite(seconds) and seconds > 0):
        raise ConfigError(f"--seconds must be a positive number of seconds (got {seconds})")
    world = world or World(body, water)
    targets = load_pose(body, pose)
    start = (0.25 * water.pool.length_m, 0.0, 0.0)
    world.place(start, PRONE_QUAT, targets)
    n_steps = max(1, round(seconds / world.dt_s))
    average_s = seconds / 2 if average_s is None else average_s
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
