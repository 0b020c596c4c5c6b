"""A live swim: the same swim as :func:`sim.swim.simulate`, stepped from outside.

The web app's simulation-only mode swims the reference while it is watched, and steers it to
wherever the coach taps the water::

    live = LiveSwim(SwimConfig(style="front_crawl", seconds=120))
    live.advance(0.05)                  # simulated seconds
    live.set_target((20.0, 3.0))        # m, pool frame of the simulation (x down the lane)
    live.set_cycle(1.6)                 # s per stroke cycle, from the next cycle's start
    live.state()                        # {"t_s", "position_m", "heading_deg", ...}
    traj = live.trajectory()            # the swim so far, as simulate() records it

Set-up, stop rules (wall, rolled over) and recording are :func:`simulate`'s own
(:func:`sim.swim.setup_swim`); ``config.seconds`` is the longest the swim may last. Until a
target is set the swimmer holds a line straight down the lane.
"""

from __future__ import annotations

import math
import time

import numpy as np

from sim.errors import ConfigError
from sim.metrics import summarize
from sim.swim import SwimConfig, _Recorder, _StopRules, setup_swim
from sim.trajectory import Trajectory


class LiveSwim:
    """One swimmer in the pool, stepped by :meth:`advance`. ``config.seconds`` is required:
    the longest swim (the recording is preallocated for it)."""

    def __init__(self, config: SwimConfig):
        if config.seconds is None:
            raise ConfigError("a live swim needs seconds: the longest it may last")
        self.config = config
        self.setup = su = setup_swim(config)
        self.world = su.world
        self.controller = su.controller()
        self.target_m = tuple(float(v) for v in su.start + su.target_rel)
        dt = self.world.dt_s
        self._every = max(1, round(1.0 / (su.settings.record_hz * dt)))
        self._steps = 0
        self._max_steps = math.ceil(config.seconds / dt)
        self._rec = _Recorder(self.world, self._max_steps // self._every + 2)
        self._stops = _StopRules(self.world, su.settings, su.style.orientation, su.flip_deg,
                                 su.start, np.array(self.target_m), aiming=False)
        self._wall_s = 0.0
        self.cycle_changes: list[tuple[float, float]] = []  # (asked at s, new cycle s)
        self.stop_reason: str | None = None
        self.stop_detail: str | None = None

    @property
    def swimming(self) -> bool:
        return self.stop_reason is None

    @property
    def time_s(self) -> float:
        return float(self.world.data.time)

    def advance(self, seconds: float) -> bool:
        """Swim ``seconds`` more (simulated), or until a stop rule ends the swim; True while it
        goes on."""
        n = max(0, round(seconds / self.world.dt_s))
        c, rec = self.controller, self._rec
        t0 = time.perf_counter()
        for _ in range(n):
            if not self.swimming:
                break
            c.update()
            if self._steps % self._every == 0:
                rec.sample(c)
            stop = self._stops.check(c)
            if stop is None and self._steps >= self._max_steps:
                stop = self._stops.time_up(self.config.seconds, True)
            if stop is not None:
                self.stop_reason, self.stop_detail = stop
                rec.sample(c)
                break
            self.world.step()
            self._steps += 1
        self._wall_s += time.perf_counter() - t0
        return self.swimming

    def stop(self, detail: str = "stopped by the user") -> None:
        """End the swim here."""
        if self.swimming:
            self.controller.update()
            self._rec.sample(self.controller)
            self.stop_reason, self.stop_detail = "stopped", detail

    def set_target(self, xy_m: tuple[float, float]) -> None:
        """Steer toward ``xy_m`` (m, the simulation's pool frame) from where the swimmer is. A
        target outside the pool, or closer to a wall than the swim settings allow, is refused
        (:class:`ConfigError`)."""
        x, y = (float(v) for v in xy_m)
        su = self.setup
        pool, margin = su.water_cfg.pool, su.settings.target_wall_margin_m
        if not (math.isfinite(x) and math.isfinite(y)
                and margin <= x <= pool.length_m - margin
                and abs(y) <= pool.width_m / 2 - margin):
            raise ConfigError(f"target ({x:.2f}, {y:.2f}) m lies outside the pool "
                              f"({pool.length_m:g} x {pool.width_m:g} m, targets {margin:g} m "
                              "inside the walls)")
        self.controller.set_target((x, y))
        self.target_m = (x, y)

    def set_cycle(self, cycle_s: float) -> None:
        """Stroke at ``cycle_s`` seconds per cycle from the start of the next cycle on
        (:meth:`sim.control.Controller.set_cycle`: the key-poses, their shares and the
        breathing keep their places in the cycle). A cycle outside the swim settings'
        ``cycle_range_s`` (sample_configs/swim.yaml) is refused (:class:`ConfigError`)."""
        lo, hi = self.setup.settings.cycle_range_s
        try:
            value = float(cycle_s)
        except (TypeError, ValueError):
            raise ConfigError(f"cycle {cycle_s!r}: give seconds per stroke cycle") from None
        if not (math.isfinite(value) and lo <= value <= hi):
            raise ConfigError(f"cycle {value:g} s is outside the human range of {lo:g}-{hi:g} s "
                              "for a stroke cycle (cycle_range_s in sample_configs/swim.yaml)")
        self.controller.set_cycle(value)
        self.cycle_changes.append((round(self.time_s, 4), value))

    @property
    def cycle_s(self) -> float:
        """The cycle the swimmer strokes at now (s; a change waits for the next cycle)."""
        return float(self.controller.cycle_duration_s)

    def state(self) -> dict:
        """Where the swimmer is: ``t_s``, ``position_m`` [x, y] of the pelvis, ``heading_deg``
        (the pelvis' heading averaged over the last stroke cycle, counter-clockwise from +x),
        ``speed_mps`` (the pelvis' horizontal speed), ``cycle`` (index), ``cycle_s`` (the
        cycle stroked now, s), ``cycle_asked_s`` (the last one asked for by :meth:`set_cycle`,
        which starts with the next cycle; None until then), ``key_pose``, ``target_m``,
        ``swimming`` and, once it ended, ``stop_reason`` and ``stop_detail``."""
        d = self.world.data
        root = self.world.body.root.name
        pos = d.body(root).xpos
        import mujoco

        vel = np.zeros(6)
        mujoco.mj_objectVelocity(self.world.model, d, mujoco.mjtObj.mjOBJ_BODY,
                                 self.world.model.body(root).id, vel, 0)
        c = self.controller
        return {"t_s": round(self.time_s, 3),
                "position_m": [round(float(pos[0]), 4), round(float(pos[1]), 4)],
                "heading_deg": round(math.degrees(c.heading), 3),
                "speed_mps": round(float(np.hypot(vel[3], vel[4])), 4),
                "cycle": int(c.cycle_index), "cycle_s": round(self.cycle_s, 4),
                "cycle_asked_s": self.cycle_changes[-1][1] if self.cycle_changes else None,
                "key_pose": int(c.pose_index),
                "phase": (self.setup.style.phases[c.pose_index]
                          if 0 <= c.pose_index < len(self.setup.style.phases) else None),
                "target_m": [round(v, 4) for v in self.target_m],
                "swimming": self.swimming, "stop_reason": self.stop_reason,
                "stop_detail": self.stop_detail}

    def boxes(self) -> dict:
        """The body now, for drawing: ``box_names [B]``, ``box_pos [B,3]`` m, ``box_quat [B,4]``
        (w, x, y, z), ``box_half_size [B,3]`` m, ``keypoint_names [K]``, ``keypoints [K,3]`` m."""
        import mujoco

        d, rec = self.world.data, self._rec
        quat = np.empty((len(rec.geoms), 4))
        for j, g in enumerate(rec.geoms):
            mujoco.mju_mat2Quat(quat[j], d.geom_xmat[g])
        body = self.world.body
        return {"box_names": [s.name for s in body.segments],
                "box_pos": d.geom_xpos[rec.geoms].copy(), "box_quat": quat,
                "box_half_size": np.array([s.half_size_m for s in body.segments]),
                "keypoint_names": [k.name for k in body.keypoints],
                "keypoints": d.site_xpos[rec.sites].copy()}

    def trajectory(self) -> Trajectory:
        """The swim so far as a Trajectory, with the metadata :func:`simulate` writes (the
        config's ``seconds`` is the time swum; ``cycle_changes`` lists the :meth:`set_cycle`
        calls as [asked at s, cycle s])."""
        su, style = self.setup, self.setup.style
        traj = self._rec.trajectory(style)
        if len(traj.t) < 2:
            raise ConfigError("the swim has not started: nothing to keep yet")
        summary = summarize(traj, style, start=su.start, reached=False,
                            realtime_factor=self.time_s / max(self._wall_s, 1e-9))
        water = su.water_cfg
        summary.update(voxels_per_axis=water.voxels_per_axis, fluid_model=water.fluid_model,
                       breathing=su.breathing.name,
                       stop_reason=self.stop_reason or "stopped",
                       stop_detail=self.stop_detail or "kept while swimming")
        swum = self.config.model_copy(update={"seconds": round(max(self.time_s, 0.01), 3)})
        traj.metadata.update(
            style=style.name, cycle_duration_s=style.cycle_duration_s,
            voxels_per_axis=water.voxels_per_axis, fluid_model=water.fluid_model,
            breathing=su.breathing.name, orientation=style.orientation,
            start_m=su.start.tolist(), target_m=list(self.target_m),
            timestep_s=self.world.dt_s, live=True,
            cycle_changes=[list(c) for c in self.cycle_changes],
            config={"swim": swum.model_dump(mode="json"),
                    "swimmer": su.swimmer_cfg.model_dump(mode="json"),
                    "water": water.model_dump(mode="json"),
                    "settings": su.settings.model_dump(mode="json")},
            summary=summary)
        return traj
