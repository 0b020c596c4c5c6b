"""A swim: a style rolled out in the pool toward a target, recorded as a Trajectory.

``simulate(SwimConfig(style="front_crawl", distance_m=25))`` is the Python API of
``strokelab simulate``; it is deterministic for a given config.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import mujoco
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from common import configio
from common.configio import Invalid, Strict
from common.progress import Progress, report
from sim.breathing import load_breathing
from sim.config import (
    FluidModel,
    SwimmerConfig,
    WaterConfig,
    sample_configs_dir,
)
from sim.control import Controller, Feedback, TurnRates, identify_turn_rates, wrap_angle
from sim.errors import ConfigError
from sim.metrics import summarize
from sim.style import body_for_style, load_style
from sim.trajectory import Trajectory
from sim.world import PRONE_QUAT, World

log = logging.getLogger(__name__)


class SteeringSettings(Strict):
    """``steering`` in ``sample_configs/swim.yaml``."""

    line_gain_per_m: Annotated[float, Field(ge=0)]
    max_line_angle_deg: Annotated[float, Field(gt=0, le=90)]
    heading_gain_per_s: Annotated[float, Field(ge=0)]
    heading_integral_per_s2: Annotated[float, Field(ge=0)]
    patterns: dict[str, dict[str, Annotated[float, Field(ge=-90, le=90)]]]
    identify_settle_s: Annotated[float, Field(ge=0)]
    identify_measure_s: Annotated[float, Field(gt=1)]
    identify_max_roll_fraction: Annotated[float, Field(gt=0, le=1)]
    identify_min_measure_s: Annotated[float, Field(gt=0)]
    identify_scales: list[Annotated[float, Field(gt=0, le=1)]] = Field(min_length=1)
    min_turn_rate_deg_s: Annotated[float, Field(ge=0)]
    lead_deg_s: Annotated[float, Field(ge=0)]
    steer_from_s: Annotated[float, Field(ge=0)]


class FlipSettings(Strict):
    prone: Annotated[float, Field(gt=0, le=180)]
    supine: Annotated[float, Field(gt=0, le=180)]


class SwimSettings(Strict):
    """``sample_configs/swim.yaml`` (each key is documented there)."""

    start_m: tuple[float, float]
    target_wall_margin_m: Annotated[float, Field(ge=0)]
    min_cycles: Annotated[int, Field(ge=1)]
    short_swim_speed_mps: Annotated[float, Field(gt=0)]
    cycle_range_s: tuple[Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)]]
    reach_radius_m: Annotated[float, Field(gt=0)]
    max_off_line_m: Annotated[float, Field(gt=0)]
    max_off_line_turning_m: Annotated[float, Field(gt=0)]
    join_deg: Annotated[float, Field(gt=0, le=90)]
    near_m: Annotated[float, Field(gt=0)]
    miss_progress_m: Annotated[float, Field(ge=0)]
    miss_after_s: Annotated[float, Field(gt=0)]
    wall_margin_m: Annotated[float, Field(ge=0)]
    flip_deg: FlipSettings
    min_speed_mps: Annotated[float, Field(gt=0)]
    roll_gain: Annotated[float, Field(ge=0)]
    max_roll_offset_deg: Annotated[float, Field(ge=0, le=90)]
    steering: SteeringSettings
    record_hz: Annotated[float, Field(gt=0)]

    def check(self) -> None:
        lo, hi = self.cycle_range_s
        if not lo < hi:
            raise Invalid(("cycle_range_s",), f"the shortest cycle {lo:g} s must be below the "
                                              f"longest {hi:g} s")
        if self.near_m <= self.reach_radius_m:
            raise Invalid(("near_m",), f"must exceed reach_radius_m ({self.reach_radius_m:g})")

    @classmethod
    def load(cls, path: Path | None = None) -> SwimSettings:
        return configio.load(cls, path or sample_configs_dir() / "swim.yaml")

    def feedback(self) -> Feedback:
        st = self.steering
        return Feedback(
            roll_gain=self.roll_gain, max_roll_offset_rad=math.radians(self.max_roll_offset_deg),
            heading_gain_per_s=st.heading_gain_per_s,
            heading_integral_per_s2=st.heading_integral_per_s2,
            line_gain_per_m=st.line_gain_per_m,
            max_line_angle_rad=math.radians(st.max_line_angle_deg),
            patterns={name: {dof: math.radians(v) for dof, v in p.items()}
                      for name, p in st.patterns.items()},
            min_turn_rate_rad_s=math.radians(st.min_turn_rate_deg_s),
            lead_rad_s=math.radians(st.lead_deg_s),
            steer_from_s=st.steer_from_s)


class SwimConfig(BaseModel):
    """What to swim. Unset fields take the defaults of the config files. Give one of
    ``distance_m``, ``target_m`` and ``seconds``."""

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
    height_m: Annotated[float, Field(ge=1.0, le=2.4)] | None = None  # the body scaled to it
    joint_set: str | None = None  # of the swimmer config's joint_sets [default: its joint_set]
    lungs_preset: str | None = None  # of its lungs.presets [default: its lungs_preset]

    @model_validator(mode="after")
    def _one_goal(self) -> SwimConfig:
        given = [f"{what} {value}" for what, value in (
            ("a distance of", f"{self.distance_m:g} m" if self.distance_m is not None else None),
            ("a target at", f"({self.target_m[0]:g}, {self.target_m[1]:g}) m"
             if self.target_m is not None else None),
            ("a time of", f"{self.seconds:g} s" if self.seconds is not None else None))
            if value is not None]
        if len(given) > 1:
            raise ValueError("give either a distance, a target or seconds, not both (got "
                             + " and ".join(given) + ")")
        return self


STOP_REASONS = ("reached", "missed", "wall", "flipped", "time_limit")


def _start_quat(orientation: str) -> tuple[float, float, float, float]:
    if orientation == "prone":
        return PRONE_QUAT
    # supine: the prone pose turned 180 degrees about the lane axis (x)
    q = np.empty(4)
    mujoco.mju_mulQuat(q, np.array([0.0, 1.0, 0.0, 0.0]), np.array(PRONE_QUAT))
    return tuple(q)


def _goal(config: SwimConfig, settings: SwimSettings, pool, start: np.ndarray,
          style_name: str, cycle_s: float) -> np.ndarray:
    """The target relative to the start, checked against the pool and the shortest swim."""
    margin = settings.target_wall_margin_m
    if config.target_m is not None:
        target_rel = np.array(config.target_m, dtype=float)
        what = f"target ({target_rel[0]:g}, {target_rel[1]:g}) m"
    elif config.distance_m is not None:
        target_rel = np.array([config.distance_m, 0.0])
        what = f"--distance {config.distance_m:g} m"
    elif config.seconds is not None:
        # just steer down the lane, toward the far end
        return np.array([pool.length_m - margin - start[0], 0.0])
    else:
        raise ConfigError("give a distance, a target or a number of seconds to swim")
    room = pool.length_m - margin - start[0]
    if config.distance_m is not None and config.distance_m > room:
        raise ConfigError(f"{what} is longer than the pool allows ({room:g} m from the start "
                          f"at x = {start[0]:g} m in a {pool.length_m:g} m pool, the target "
                          f"{margin:g} m from the wall; set a longer pool in the water config)")
    target = start + target_rel
    if not (margin <= target[0] <= pool.length_m - margin
            and abs(target[1]) <= pool.width_m / 2 - margin):
        raise ConfigError(f"{what} from the start lies outside the pool "
                          f"({pool.length_m:g} x {pool.width_m:g} m, the start at "
                          f"x = {start[0]:g}, y = {start[1]:g} m, targets {margin:g} m inside "
                          f"the walls)")
    d = float(np.hypot(*target_rel))
    if d < 1e-6:
        raise ConfigError(f"{what} is the start itself; give a target away from it")
    shortest = (settings.reach_radius_m
                + settings.min_cycles * cycle_s * settings.short_swim_speed_mps)
    if d < shortest:
        raise ConfigError(
            f"{what} is too short: {style_name} needs at least {shortest:.1f} m to swim "
            f"{settings.min_cycles} stroke cycles (reach radius {settings.reach_radius_m:g} m "
            f"+ {settings.min_cycles} x {cycle_s:g} s x {settings.short_swim_speed_mps:g} m/s, "
            f"sample_configs/swim.yaml)")
    return target_rel


_TURN_RATES: dict[str, TurnRates] = {}  # identified turn rates by everything they depend on


def _turn_rates(key: str, identify: Callable[[], TurnRates]) -> TurnRates:
    if key not in _TURN_RATES:
        if len(_TURN_RATES) > 64:
            _TURN_RATES.clear()
        _TURN_RATES[key] = identify()
    return _TURN_RATES[key]


@dataclass
class SwimSetup:
    """Everything a swim needs before its first step (shared by :func:`simulate` and the live
    swim of :mod:`sim.live`): the configs, the body, the style (its cycle checked against the
    human range), the breathing pattern, the start and the target relative to it (m, pool
    frame), the measured turn rates, and a fresh world with the swimmer placed at the start."""

    config: SwimConfig
    swimmer_cfg: SwimmerConfig
    water_cfg: WaterConfig
    settings: SwimSettings
    body: object
    style: object
    breathing: object
    feedback: Feedback
    start: np.ndarray
    target_rel: np.ndarray
    flip_deg: float
    rates: TurnRates
    world: World

    def controller(self, target_xy_m: tuple[float, float] | None = None) -> Controller:
        """The controller of :attr:`world`, steering toward ``target_xy_m`` (default the
        config's target)."""
        target = tuple(self.start + self.target_rel) if target_xy_m is None else target_xy_m
        return Controller(self.world, self.style, self.breathing, target, self.feedback,
                          tuple(self.start), turn_rates=self.rates)


def check_swim(config: SwimConfig) -> None:
    """Every check :func:`simulate` makes before its first step (the configs, the style and its
    cycle, the breathing pattern, the target in the pool), without building the world: a
    :class:`~sim.errors.ConfigError` saying what is wrong, at once (a sweep checks all its
    runs before it starts one)."""
    _load_checked(config)


def _load_checked(config: SwimConfig):
    swimmer_cfg = SwimmerConfig.load(config.swimmer)
    if config.height_m is not None:
        swimmer_cfg = swimmer_cfg.scaled(config.height_m)
    water_cfg = configio.override(WaterConfig.load(config.water), "--voxels",
                                  voxels_per_axis=config.voxels_per_axis)
    water_cfg = configio.override(water_cfg, "--fluid", fluid_model=config.fluid_model)
    settings = SwimSettings.load(config.settings)
    body = body_for_style(swimmer_cfg, config.style, config.joint_set, config.lungs_preset)
    style = load_style(config.style, body, config.cycle_duration_s)
    lo, hi = settings.cycle_range_s
    if not lo <= style.cycle_duration_s <= hi:
        where = (f"--cycle {config.cycle_duration_s:g} s" if config.cycle_duration_s is not None
                 else f"{style.source}: cycle_duration_s {style.cycle_duration_s:g} s")
        raise ConfigError(f"{where} is outside the human range of {lo:g}-{hi:g} s for a stroke "
                          f"cycle (cycle_range_s in sample_configs/swim.yaml)")
    dofs = {d.name for d in body.dofs}
    for name, pattern in settings.steering.patterns.items():
        for dof in pattern:
            if dof not in dofs:
                raise ConfigError(f"swim settings: steering.patterns.{name}: unknown joint "
                                  f"{dof!r}; known: {', '.join(sorted(dofs))}")
    pool = water_cfg.pool
    start = np.array(settings.start_m, dtype=float)
    target_rel = _goal(config, settings, pool, start, style.name, style.cycle_duration_s)

    lungs = body.lungs or (body.root.name, body.root.density_kg_m3, body.root.density_kg_m3)
    breathing = load_breathing(config.breathing or style.breathing, style.n_poses,
                               style.pose_duration_s, lungs[1], lungs[2])
    return swimmer_cfg, water_cfg, settings, body, style, start, target_rel, breathing


def setup_swim(config: SwimConfig) -> SwimSetup:
    """Load and check what ``config`` asks for and place the swimmer (see :class:`SwimSetup`);
    measures the style's turn rates once per process (cached)."""
    (swimmer_cfg, water_cfg, settings, body, style, start, target_rel,
     breathing) = _load_checked(config)
    feedback = settings.feedback()
    quat = _start_quat(style.orientation)
    flip_deg = getattr(settings.flip_deg, style.orientation)

    def fresh_world() -> World:
        w = World(body, water_cfg)
        w.place((start[0], start[1], 0.0), quat)
        return w

    key = repr((style, breathing.name, swimmer_cfg.model_dump_json(),
                water_cfg.model_dump_json(), settings.model_dump_json()))
    rates = _turn_rates(key, lambda: identify_turn_rates(
        fresh_world, style, breathing, feedback, tuple(start),
        settings.steering.identify_settle_s, settings.steering.identify_measure_s,
        math.radians(flip_deg * settings.steering.identify_max_roll_fraction),
        tuple(settings.steering.identify_scales), settings.steering.identify_min_measure_s))
    return SwimSetup(config, swimmer_cfg, water_cfg, settings, body, style, breathing,
                     feedback, start, target_rel, flip_deg, rates, fresh_world())


def simulate(config: SwimConfig, progress: Progress | None = None) -> Trajectory:
    """Swim ``config.style`` until the target is reached (or ``seconds`` pass), or until a stop
    rule ends it (``sample_configs/swim.yaml``); return the recorded Trajectory, its summary in
    ``metadata["summary"]`` (with ``stop_reason`` and ``stop_detail``). Reports stage
    ``"swim"`` in simulated seconds (:mod:`common.progress`), up to the time limit."""
    su = setup_swim(config)
    world, style, settings, water_cfg = su.world, su.style, su.settings, su.water_cfg
    start, target_rel, rates, feedback = su.start, su.target_rel, su.rates, su.feedback
    target = start + target_rel
    controller = su.controller()

    if config.seconds is not None:
        t_end = config.seconds
    else:
        t_end = float(np.linalg.norm(target_rel)) / settings.min_speed_mps
    n_steps = math.ceil(t_end / world.dt_s)
    every = max(1, round(1.0 / (settings.record_hz * world.dt_s)))
    rec = _Recorder(world, n_steps // every + 2)
    stops = _StopRules(world, settings, style.orientation, su.flip_deg, start, target,
                       aiming=config.seconds is None)
    stop = None
    work_j = 0.0
    wall = time.perf_counter()
    for step in range(n_steps):
        controller.update()
        if step % every == 0:
            rec.sample(controller)
        stop = stops.check(controller)
        if stop is not None:
            break
        world.step()
        work_j += world.servo_power_w() * world.dt_s  # the servos' work over this step
        if step % 100 == 0:
            report(progress, "swim", step * world.dt_s, n_steps * world.dt_s)
    wall = time.perf_counter() - wall
    if stop is None:
        controller.update()
        stop = stops.check(controller) or stops.time_up(t_end, config.seconds is not None)
    rec.sample(controller)
    reason, detail = stop
    reached = reason == "reached"
    if config.seconds is not None:
        reached = stops.head_distance() <= settings.reach_radius_m
    traj = rec.trajectory(style)
    summary = summarize(traj, style, start=start, reached=reached,
                        realtime_factor=world.data.time / max(wall, 1e-9))
    summary.update(voxels_per_axis=water_cfg.voxels_per_axis,
                   fluid_model=water_cfg.fluid_model, breathing=su.breathing.name,
                   joint_set=su.body.joint_set, lungs_preset=su.body.lungs_preset,
                   stop_reason=reason, stop_detail=detail, servo_work_j=work_j,
                   distance_per_kj=(summary["distance_m"] / (work_j / 1000.0)
                                    if work_j > 0 else None))
    traj.metadata.update(
        style=style.name, cycle_duration_s=style.cycle_duration_s,
        voxels_per_axis=water_cfg.voxels_per_axis, fluid_model=water_cfg.fluid_model,
        breathing=su.breathing.name, orientation=style.orientation,
        start_m=start.tolist(), target_m=target.tolist(), timestep_s=world.dt_s,
        steering={"own_turn_rate_deg_s": math.degrees(rates.own_rad_s),
                  "turn_rates_deg_s": {k: math.degrees(v)
                                       for k, v in rates.rates_rad_s.items()},
                  "scales": dict(rates.scales),
                  "early_turn_rates_deg_s": {k: [math.degrees(r) for r in v]
                                             for k, v in rates.early_rates_rad_s.items()},
                  "used": [k for k, v in rates.rates_rad_s.items()
                           if abs(v) >= feedback.min_turn_rate_rad_s]},
        config={"swim": config.model_dump(mode="json"),
                "swimmer": su.swimmer_cfg.model_dump(mode="json"),
                "water": water_cfg.model_dump(mode="json"),
                "settings": settings.model_dump(mode="json")},
        summary=summary)
    report(progress, "swim", n_steps * world.dt_s, n_steps * world.dt_s)
    log.info("swim: %s", summary)
    return traj


class _StopRules:
    """The rules that end a swim early (``sample_configs/swim.yaml``, "When a swim stops")."""

    def __init__(self, world: World, s: SwimSettings, orientation: str, flip_deg: float,
                 start: np.ndarray, target: np.ndarray, aiming: bool):
        self.world, self.s, self.aiming = world, s, aiming
        self.orientation, self.flip_deg = orientation, flip_deg
        self.target = target
        self.head = world.data.body("head")
        self.sites = [world.model.site(k.name).id for k in world.body.keypoints]
        self.site_names = [k.name for k in world.body.keypoints]
        line = target - start
        self.length = float(np.linalg.norm(line))
        self.unit = line / self.length
        self.start = start
        self.start_dist = self.head_distance()
        self.closest = math.inf
        self.growing_s = 0.0
        # heading along the line yet? From the start, if it lies ahead (within join_deg); a
        # target off the lane's axis needs a turn first
        self.joined = abs(math.atan2(self.unit[1], self.unit[0])) <= math.radians(s.join_deg)
        pool = world.water_cfg.pool
        m = s.wall_margin_m
        self.box = (m, pool.length_m - m, -pool.width_m / 2 + m, pool.width_m / 2 - m)

    def head_distance(self) -> float:
        return math.hypot(self.head.xpos[0] - self.target[0], self.head.xpos[1] - self.target[1])

    def check(self, c: Controller) -> tuple[str, str] | None:
        s, t = self.s, self.world.data.time
        roll = math.degrees(abs(c.roll_off_rad))
        if roll > self.flip_deg:
            return "flipped", (f"rolled over at {t:.1f} s: the pelvis {roll:.0f} deg from "
                               f"{self.orientation} (limit {self.flip_deg:g})")
        xy = self.world.data.site_xpos[self.sites, :2]
        x0, x1, y0, y1 = self.box
        bad = (xy[:, 0] < x0) | (xy[:, 0] > x1) | (xy[:, 1] < y0) | (xy[:, 1] > y1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            x, y = xy[i]
            which = ("start" if x < x0 else "far" if x > x1 else
                     "right" if y < y0 else "left")
            return "wall", (f"the {self.site_names[i]} reached the {which} wall at {t:.1f} s "
                            f"(x = {x:.2f}, y = {y:.2f} m)")
        if not self.aiming:
            return None
        dist = self.head_distance()
        if dist <= s.reach_radius_m:
            return "reached", f"the head came within {s.reach_radius_m:g} m of the target"
        rel = self.head.xpos[:2] - self.start
        along = float(rel @ self.unit)
        off = float(self.unit[0] * rel[1] - self.unit[1] * rel[0])
        if not self.joined:
            heading_off = abs(wrap_angle(c.heading - math.atan2(self.unit[1], self.unit[0])))
            self.joined = (heading_off <= math.radians(s.join_deg)
                           and abs(off) <= s.max_off_line_m / 2
                           and t >= s.steering.identify_settle_s)
        limit = s.max_off_line_m if self.joined else s.max_off_line_turning_m
        if abs(off) > limit:
            return "missed", (f"the head strayed {abs(off):.1f} m to the "
                              f"{'left' if off > 0 else 'right'} of the line to the target "
                              f"at {t:.1f} s (limit {limit:g} m)")
        if along > self.length + s.reach_radius_m:
            return "missed", (f"the head passed the target {abs(off):.1f} m to the "
                              f"{'left' if off > 0 else 'right'} of it at {t:.1f} s")
        armed = dist < s.near_m and dist < self.start_dist - s.miss_progress_m
        if armed:
            self.growing_s = 0.0 if dist < self.closest else self.growing_s + self.world.dt_s
            self.closest = min(self.closest, dist)
            if self.growing_s > s.miss_after_s:
                return "missed", (f"the head passed {self.closest:.2f} m from the target and "
                                  f"moved away for {s.miss_after_s:g} s (reach radius "
                                  f"{s.reach_radius_m:g} m)")
        return None

    def time_up(self, t_end: float, timed: bool) -> tuple[str, str]:
        if timed:
            return "time_limit", f"swam the {t_end:g} s asked for"
        return "time_limit", (f"did not reach the target in {t_end:.0f} s (its distance at "
                              f"{self.s.min_speed_mps:g} m/s); the head ended "
                              f"{self.head_distance():.1f} m from it")


class _Recorder:
    """Samples the world into preallocated arrays."""

    def __init__(self, world: World, capacity: int):
        m = world.model
        self.world = world
        self.geoms = [m.geom(s.name).id for s in world.body.segments]
        self.sites = [m.site(k.name).id for k in world.body.keypoints]
        self.qadr = world.hinge_qpos_adr
        B, K, J = len(self.geoms), len(self.sites), len(self.qadr)
        self.balls = np.empty((capacity, len(world.ball_joints), 4))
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
        if i >= len(self.t) or (i and d.time <= self.t[i - 1]):  # full, or this instant taken
            return
        self.t[i] = d.time
        # (positions are MuJoCo's from the start of the last step, joint angles its end: the
        # angles run one step, 0.01 s, ahead of the keypoints; see docs/swimming.md)
        self.pos[i] = d.geom_xpos[self.geoms]
        for j, g in enumerate(self.geoms):
            mujoco.mju_mat2Quat(self.quat[i, j], d.geom_xmat[g])
        self.kp[i] = d.site_xpos[self.sites]
        self.q[i] = d.qpos[self.qadr]
        self.balls[i] = self.world.ball_quats()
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
            joint_names=self.world.joint_names,
            joint_angles=self.world.angles_from(self.q[:n], self.balls[:n]),
            key_pose=self.pose[:n].copy(), cycle=self.cycle[:n].copy(),
            phase_names=list(style.phases), torso_density=self.density[:n].copy())
