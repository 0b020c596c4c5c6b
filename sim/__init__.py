"""strokelab.sim: the physics-based reference swimmer (MuJoCo, voxel water, control).

Knows nothing of pixels; ``vision`` and ``sim`` never import each other.

    from sim import simulate, SwimConfig, Trajectory
    traj = simulate(SwimConfig(style="front_crawl", distance_m=25))
    traj.save("crawl.npz"); Trajectory.load("crawl.npz")
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from common.progress import Progress
    from sim.swim import SwimConfig
    from sim.trajectory import Trajectory

__all__ = ["SwimConfig", "Trajectory", "simulate"]


def simulate(config: SwimConfig, progress: Progress | None = None) -> Trajectory:
    """Swim a style (see :func:`sim.swim.simulate`); imported lazily so that ``import sim`` stays
    light."""
    from sim.swim import simulate as _simulate

    return _simulate(config, progress)


def __getattr__(name: str):
    if name == "SwimConfig":
        from sim.swim import SwimConfig

        return SwimConfig
    if name == "Trajectory":
        from sim.trajectory import Trajectory

        return Trajectory
    raise AttributeError(name)
