"""A swim: a style rolled out in the pool toward a target, recorded as a Trajectory.

``simulate(SwimConfig(style="front_crawl", distance_m=25))`` is the Python API of
``strokelab simulate``; it is deterministic for a given config.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import mujoco
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from common import configio
from common.configio import Strict
from sim.body import build_body
from sim.breathing import load_breathing
from sim.config import (
    FluidModel,
    SwimmerConfig,
    WaterConfig,
    sample_configs_dir,
)
from sim.control import Controller, FeedbackGains
from sim.errors import ConfigError
from sim.metrics import summarize
from sim.style import load_style
from sim.trajectory import Trajectory
from sim.world import PRONE_QUAT, World

log = logging.getLogger(__name__)


_NEAR_M = 3.0  # within this distance of the target, moving away again ends the swim


class SwimSettings(Strict):
    """``sample_configs/swim.yaml``."""

    start_m: tuple[float, float]
    reach_radius_m: Annotated[float, Field(gt=0)]
    min_speed_mps: Annotated[float, Field(gt=0)]
    roll_gain: Annotated[float, Field(ge=0)]
    yaw_gain: Annotated[float, Field(ge=0)]
    line_gain_per_m: Annotated[float, Field(ge=0)]
    max_roll_offset_deg: Annotated[float, Field(ge=0, le=90)]
    max_yaw_offset_deg: Annotated[float, Field(ge=0, le=90)]
    record_hz: Annotated[float, Field(gt=0)]

    @classmethod
    def load(cls, path: Path | None = None) -> SwimSettings:
        return configio.load(cls, path or sample_configs_dir() / "swim.yaml")


class SwimConfig(BaseModel):
    """What to swim. Unset fields take the defaults of the config files."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    style: str
    distance_m: Annotated[float, Field(gt=0)] | None = None
    seconds: Annotated[float, Field(gt=0)] | None = None
    cycle_duration_s: Annotated[float, Field(gt=0)] | None = None
    voxels_per_axis: int | None = None
    fluid_model: FluidModel | None = None
    breathing: str | None = None
    target_m: tuple[float, float] | None = None  # relative to the start: ahead, left
    swimmer: Path | None = None
    water: Path | None = None
    settings: Path | None = None


def _start_quat(orientation: str) -> tuple[float, float, float, float]:
    if orientation == "prone":
        return PRONE_QUAT
    # supine: the prone pose turned 180 degrees about the lane axis (x)
    q = np.empty(4)
    mujoco.mju_mulQuat(q, np.array([0.0, 1.0, 0.0, 0.0]), np.array(PRONE_QUAT))
    return tuple(q)


def simulate(config: SwimConfig,
             progress: Callable[[float], None] | None = None) -> Trajectory:
    """Swim ``config.style`` until the target is reached (or ``seconds`` pass); return the
    recorded Trajectory, its summary in ``metadata["summary"]``. ``progress`` gets the done
    fraction from time to time."""
    swimmer_cfg = SwimmerConfig.load(config.swimmer)
    water_cfg = configio.override(WaterConfig.load(config.water), "--voxels",
                                  voxels_per_axis=config.voxels_per_axis)
    water_cfg = configio.override(water_cfg, "--fluid", fluid_model=config.fluid_model)
    settings = SwimSettings.load(config.settings)
    body = build_body(swimmer_cfg)
    style = load_style(config.style, body, config.cycle_duration_s)
    pool = water_cfg.pool
    start = np.array(settings.start_m, dtype=float)

    if config.target_m is not None:
        target_rel = np.array(config.target_m, dtype=float)
    elif config.distance_m is not None:
        target_rel = np.array([config.distance_m, 0.0])
    elif config.seconds is not None:
        target_rel = np.array([pool.length_m - start[0] - 1.0, 0.0])  # just steer down the lane
    else:
        raise ConfigError("give a distance, a target or a number of seconds to swim")
    target = start + target_rel
    room = pool.length_m - start[0]
    if config.distance_m is not None and config.distance_m > room - 1.0:
        raise ConfigError(f"--distance {config.distance_m:g} m is longer than the pool allows "
                          f"({room - 1.0:g} m from the start at x = {start[0]:g} m in a "
                          f"{pool.length_m:g} m pool; set a longer pool in the water config)")
    if not (0.5 <= target[0] <= pool.length_m - 0.5
            and abs(target[1]) <= pool.width_m / 2 - 0.5):
        raise ConfigError(f"target ({target_rel[0]:g}, {target_rel[1]:g}) m from the start "
                          f"lies outside the pool ({pool.length_m:g} x {pool.width_m:g} m, "
                          f"the start at x = {start[0]:g}, y = {start[1]:g} m)")

    world = World(body, water_cfg)
    lungs = body.lungs or (body.root.name, body.root.density_kg_m3, body.root.density_kg_m3)
    breathing = load_breathing(config.breathing or style.breathing, style.n_poses,
                               style.pose_duration_s, lungs[1], lungs[2])
    gains = FeedbackGains(settings.roll_gain, settings.yaw_gain, settings.line_gain_per_m,
                          math.radians(settings.max_roll_offset_deg),
                          math.radians(settings.max_yaw_offset_deg))
    world.place((start[0], start[1], 0.0), _start_quat(style.orientation))
    controller = Controller(world, style, breathing, tuple(target), gains, tuple(start))

    if config.seconds is not None:
        t_end = config.seconds
    else:
        t_end = float(np.linalg.norm(target_rel)) / settings.min_speed_mps
    n_steps = math.ceil(t_end / world.dt_s)
    every = max(1, round(1.0 / (settings.record_hz * world.dt_s)))
    rec = _Recorder(world, n_steps // every + 2)
    d = world.data
    head = d.body("head")
    reached = False
    closest = math.inf
    growing = 0  # steps since the distance to the target last shrank
    wall = time.perf_counter()
    for step in range(n_steps):
        controller.update()
        if step % every == 0:
            rec.sample(controller)
        world.step()
        if config.seconds is None:
            dist = math.hypot(head.xpos[0] - target[0], head.xpos[1] - target[1])
            if dist <= settings.reach_radius_m:
                reached = True
                break
            # near the target and past the closest approach for half a second: missed it
            growing = 0 if dist < closest else growing + 1
            closest = min(closest, dist)
            if closest < _NEAR_M and growing * world.dt_s > 0.5:
                break
        if progress is not None and step % 100 == 0:
            progress(step / n_steps)
    wall = time.perf_counter() - wall
    controller.update()
    rec.sample(controller)
    if config.seconds is not None:
        reached = bool(math.hypot(*(head.xpos[:2] - target)) <= settings.reach_radius_m)
    traj = rec.trajectory(style)
    summary = summarize(traj, style, start=start, reached=reached,
                        realtime_factor=d.time / max(wall, 1e-9))
    summary.update(voxels_per_axis=water_cfg.voxels_per_axis,
                   fluid_model=water_cfg.fluid_model, breathing=breathing.name)
    traj.metadata.update(
        style=style.name, cycle_duration_s=style.cycle_duration_s,
        voxels_per_axis=water_cfg.voxels_per_axis, fluid_model=water_cfg.fluid_model,
        breathing=breathing.name, orientation=style.orientation,
        start_m=start.tolist(), target_m=target.tolist(), timestep_s=world.dt_s,
        config={"swim": config.model_dump(mode="json"),
                "swimmer": swimmer_cfg.model_dump(mode="json"),
                "water": water_cfg.model_dump(mode="json"),
                "settings": settings.model_dump(mode="json")},
        summary=summary)
    if progress is not None:
        progress(1.0)
    log.info("swim: %s", summary)
    return traj


class _Recorder:
    """Samples the world into preallocated arrays."""

    def __init__(self, world: World, capacity: int):
        m = world.model
        self.world = world
        self.geoms = [m.geom(s.name).id for s in world.body.segments]
        self.sites = [m.site(k.name).id for k in world.body.keypoints]
        self.qadr = [m.joint(n).qposadr[0] for n in world.joint_names]
        B, K, J = len(self.geoms), len(self.sites), len(self.qadr)
        self.t = np.empty(capacity)
        self.pos = np.empty((capacity, B, 3))
        self.quat = np.empty((capacity, B, 4))
        self.kp = np.empty((capacity, K, 3))
        self.q = np.empty((capacity, J))
        self.pose = np.empty(capacity, dtype=np.int32)
        self.cycle = np.empty(capacity, dtype=np.int32)
        self.density = np.empty(capacity)
        self.n = 0

    def sample(self, c: Controller) -> None:
        d, i = self.world.data, self.n
        if i >= len(self.t):
            return
        self.t[i] = d.time
        self.pos[i] = d.geom_xpos[self.geoms]
        for j, g in enumerate(self.geoms):
            mujoco.mju_mat2Quat(self.quat[i, j], d.geom_xmat[g])
        self.kp[i] = d.site_xpos[self.sites]
        self.q[i] = d.qpos[self.qadr]
        self.pose[i] = c.pose_index
        self.cycle[i] = c.cycle_index
        self.density[i] = c.density
        self.n += 1

    def trajectory(self, style) -> Trajectory:
        n, body = self.n, self.world.body
        return Trajectory(
            t=self.t[:n].copy(), box_names=[s.name for s in body.segments],
            box_pos=self.pos[:n].copy(), box_quat=self.quat[:n].copy(),
            box_half_size=np.array([s.half_size_m for s in body.segments]),
            keypoint_names=[k.name for k in body.keypoints], keypoints=self.kp[:n].copy(),
            joint_names=self.world.joint_names, joint_angles=self.q[:n].copy(),
            key_pose=self.pose[:n].copy(), cycle=self.cycle[:n].copy(),
            phase_names=list(style.phases), torso_density=self.density[:n].copy())
