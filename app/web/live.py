"""Simulation-only live mode: a swimmer simulated and rendered in its own process (one EGL
renderer per process), its frames streamed as JPEG, steered by a click on the water.

The process (:func:`_live_main`) swims a :class:`sim.live.LiveSwim` at real time at most,
renders every frame through the chosen camera scaled to the stream's size, and sends
``("frame", jpeg, state)`` to the server over a pipe; the server sends it ``("target", x, y)``
(m, the simulation's pool frame), ``("cycle", seconds)`` (the cycle from the next cycle's start
on) and ``("stop", keep_path)``. The swim is placed in the
rendered pool as ``strokelab render --at-camera`` places a swim: on the centre line of the
render config's lane; the camera follows it along the deck in steps (:func:`station`). A click
(u, v) in the stream's pixels becomes a target by the ray of the camera that made the latest
frame onto the water surface z = 0
(:meth:`vision.camera.Camera.backproject`); a ray that misses the pool's water is refused.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from common.errors import StrokelabError

log = logging.getLogger(__name__)


# The camera follows the swimmer in steps (one renderer per process, rebuilt at each step):
# when the swimmer leaves the middle of the image (beyond STATION_EDGE of its width from either
# side), the camera moves along the deck to see it STATION_AT of the width from the edge it
# comes from.
STATION_EDGE = 0.1
STATION_AT = 0.15


class MissedWater(StrokelabError):
    """A click whose ray does not land on the water of the pool."""


@dataclass
class LiveParams:
    style: str
    cycle_s: float | None
    breathing: str | None
    fluid: str | None
    camera_path: str
    camera_name: str | None
    size: tuple[int, int]
    fps: float
    jpeg_quality: int
    max_seconds: float


def placement(start_xy_m) -> np.ndarray:
    """[3] m added to the simulation's pool frame to place the swim in the rendered pool: its
    start on the centre line of the render config's lane (x unchanged: both pools start at the
    same wall)."""
    from vision.pool import load_pool
    from vision.render import load_render_config

    cfg = load_render_config()
    lanes = load_pool(cfg.pool).lane_centres_y()
    return np.array([0.0, lanes[cfg.lane] - start_xy_m[1], 0.0])


def moved(camera, dx_m: float):
    """``camera`` moved ``dx_m`` along the lane (x), turned the same way: a camera operator
    walking along the deck."""
    R = camera.R
    return camera.with_pose(camera.rvec, camera.tvec - R @ np.array([dx_m, 0.0, 0.0]))


def station(camera, swimmer_m: np.ndarray, heading_x: float) -> float:
    """How far along x to move ``camera`` so that the swimmer (pool point [3]) is seen
    :data:`STATION_AT` of the image's width from the edge it comes from."""
    w, h = camera.size
    from vision.camera import Plane

    px = camera.project(swimmer_m[None])[0]
    v = float(np.clip(px[1], 0, h - 1)) if np.isfinite(px).all() else h / 2
    ends = camera.backproject(np.array([[0.0, v], [w - 1.0, v]]), Plane.water_surface())
    span = abs(ends[1, 0] - ends[0, 0]) if np.isfinite(ends).all() else 6.0
    want_x = swimmer_m[0] + np.sign(heading_x or 1.0) * (0.5 - STATION_AT) * span
    return float(want_x - camera.position_m[0])


def stream_camera(params: LiveParams):
    """The camera the stream is rendered through: the chosen one scaled to the stream."""
    from app.pipeline.render import video_camera

    return video_camera(Path(params.camera_path), params.camera_name, params.size)


def _live_main(conn, params: LiveParams) -> None:
    """The live process: swim, render, send frames; obey the server's messages."""
    import signal

    import cv2

    from sim.live import LiveSwim
    from sim.swim import SwimConfig
    from vision.pool import load_pool
    from vision.render import Motion, Renderer, load_render_config

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        live = LiveSwim(SwimConfig(style=params.style, seconds=params.max_seconds,
                                   cycle_duration_s=params.cycle_s, breathing=params.breathing,
                                   fluid_model=params.fluid))
        base = stream_camera(params)
        offset = placement(live.setup.start)
        cfg = load_render_config()
        pool = load_pool(cfg.pool)

        def motion() -> Motion:
            b = live.boxes()
            return Motion(np.array([live.time_s]), b["box_names"], b["box_pos"][None],
                          b["box_quat"][None], b["box_half_size"], b["keypoint_names"],
                          b["keypoints"][None], offset)

        def swimmer_m() -> np.ndarray:
            x, y = live.state()["position_m"]
            return np.array([x + offset[0], y + offset[1], 0.0])

        dx = station(base, swimmer_m(), 1.0)
        renderer = Renderer(moved(base, dx), motion(), pool, cfg)
    except Exception as e:  # a config the user chose that does not work, or no GL
        conn.send(("error", str(e)))
        conn.close()
        return
    conn.send(("ready", {"offset_m": offset.tolist(), "start_m": live.setup.start.tolist(),
                         "size": list(base.size)}))
    step = 1.0 / params.fps
    wall0, sim0 = time.perf_counter(), live.time_s
    quality = [int(cv2.IMWRITE_JPEG_QUALITY), int(params.jpeg_quality)]
    w = base.size[0]
    try:
        while True:
            while conn.poll():
                msg = conn.recv()
                if msg[0] == "target":
                    try:
                        live.set_target((msg[1], msg[2]))
                    except StrokelabError as e:
                        conn.send(("warning", str(e)))
                elif msg[0] == "cycle":
                    try:
                        live.set_cycle(msg[1])
                    except StrokelabError as e:
                        conn.send(("warning", str(e)))
                elif msg[0] == "stop":
                    live.stop()
                    keep = msg[1]
                    if keep:
                        live.trajectory().save(Path(keep))
                    conn.send(("stopped", live.state(), keep))
                    return
            if live.swimming:
                live.advance(step)
            state = live.state()
            u = renderer.camera.project(swimmer_m()[None])[0, 0]
            if not (STATION_EDGE * w <= u <= (1 - STATION_EDGE) * w):  # the next station
                heading_x = np.cos(np.radians(state["heading_deg"]))
                dx = station(base, swimmer_m(), heading_x)
                renderer.close()
                renderer = Renderer(moved(base, dx), motion(), pool, cfg)
            renderer.motion = motion()
            frame = renderer.render(live.time_s)
            ok, jpeg = cv2.imencode(".jpg", frame.image, quality)
            state["camera_dx_m"] = round(dx, 4)
            conn.send(("frame", jpeg.tobytes() if ok else b"", state))
            # real time at most: wait for the wall clock to catch up with the swim
            ahead = (live.time_s - sim0) - (time.perf_counter() - wall0)
            if not live.swimming:
                ahead = step
            if ahead > 0:
                time.sleep(ahead)
            else:
                wall0 -= ahead  # behind: slow motion rather than skipped frames
    except (BrokenPipeError, EOFError, OSError):
        pass  # the server went away
    finally:
        renderer.close()
        conn.close()


@dataclass
class LiveSim:
    """The server's side of one live simulation."""

    id: str
    params: LiveParams
    camera: object  # the stream's camera before it moves (the state says how far it moved)
    process: object = None
    conn: object = None
    status: str = "starting"  # starting | running | ended | stopped | failed
    error: str | None = None
    offset_m: np.ndarray | None = None
    jpeg: bytes = b""
    frames: int = 0
    state: dict = field(default_factory=dict)
    warning: str | None = None
    kept: str | None = None
    cond: threading.Condition = field(default_factory=threading.Condition)

    def send(self, *msg) -> None:
        try:
            self.conn.send(msg)
        except (BrokenPipeError, OSError):
            raise StrokelabError(f"simulation {self.id} is not running any more") from None

    def target_from_click(self, u: float, v: float) -> tuple[np.ndarray, np.ndarray]:
        """(pool point [3], simulation target [2]) of a click at stream pixel (u, v); raises
        :class:`MissedWater` when its ray does not land on the pool's water."""
        from vision.camera import Plane
        from vision.pool import load_pool
        from vision.render import load_render_config

        camera = moved(self.camera, float(self.state.get("camera_dx_m", 0.0)))
        w, h = camera.size
        if not (0 <= u <= w and 0 <= v <= h):
            raise MissedWater(f"the click ({u:g}, {v:g}) is outside the {w:g}x{h:g} px stream")
        hit = camera.backproject(np.array([[u, v]], float), Plane.water_surface())[0]
        if not np.isfinite(hit).all():
            raise MissedWater(f"the click ({u:g}, {v:g}) misses the water: its ray does not "
                              "come down to the surface (it looks above the horizon); click "
                              "on the water")
        pool = load_pool(load_render_config().pool)
        if not (0 <= hit[0] <= pool.length_m and abs(hit[1]) <= pool.width_m / 2):
            raise MissedWater(f"the click ({u:g}, {v:g}) misses the water: it lands on the "
                              f"deck at ({hit[0]:.1f}, {hit[1]:.1f}) m, outside the "
                              f"{pool.length_m:g} x {pool.width_m:g} m pool; click on the water")
        return hit, hit[:2] - self.offset_m[:2]


class LiveManager:
    """The running live simulations of this server."""

    def __init__(self, max_running: int):
        self.max_running = max_running
        self.sims: dict[str, LiveSim] = {}
        self._ctx = mp.get_context("spawn")
        self._lock = threading.Lock()

    def running(self) -> int:
        with self._lock:
            return sum(s.status in ("starting", "running") for s in self.sims.values())

    def start(self, id_: str, params: LiveParams, on_stopped=None) -> LiveSim:
        if self.running() >= self.max_running:
            raise StrokelabError(f"{self.max_running} live simulations are running already "
                                 "(live.max_running in web.yaml); stop one first")
        sim = LiveSim(id_, params, stream_camera(params))
        parent, child = self._ctx.Pipe()
        proc = self._ctx.Process(target=_live_main, args=(child, params), daemon=True,
                                 name=f"live-{id_[:8]}")
        proc.start()
        child.close()
        sim.process, sim.conn = proc, parent
        with self._lock:
            self.sims[id_] = sim
        threading.Thread(target=self._read, args=(sim, on_stopped), daemon=True).start()
        return sim

    def _read(self, sim: LiveSim, on_stopped) -> None:
        try:
            while True:
                try:
                    msg = sim.conn.recv()
                except (EOFError, OSError):
                    break
                with sim.cond:
                    kind = msg[0]
                    if kind == "ready":
                        sim.offset_m = np.array(msg[1]["offset_m"])
                        sim.status = "running"
                    elif kind == "frame":
                        sim.jpeg, sim.state = msg[1], msg[2]
                        sim.frames += 1
                        if not msg[2]["swimming"] and sim.status == "running":
                            sim.status = "ended"
                    elif kind == "warning":
                        sim.warning = msg[1]
                    elif kind == "error":
                        sim.status, sim.error = "failed", msg[1]
                    elif kind == "stopped":
                        sim.state, sim.kept = msg[1], msg[2]
                        sim.status = "stopped"
                    sim.cond.notify_all()
        finally:
            with sim.cond:
                if sim.status in ("starting", "running", "ended"):
                    if sim.status == "starting":
                        sim.status, sim.error = "failed", (
                            sim.error or "the simulation process ended before its first frame")
                    else:
                        sim.status = "stopped"
                sim.cond.notify_all()
            sim.process.join(5)
            if on_stopped is not None:
                try:
                    on_stopped(sim)
                except Exception:
                    log.exception("live simulation %s: on_stopped failed", sim.id)

    def get(self, id_: str) -> LiveSim | None:
        with self._lock:
            return self.sims.get(id_)

    def stop(self, id_: str, keep: Path | None, timeout_s: float = 30.0) -> LiveSim:
        """Stop the swim (keeping its Trajectory at ``keep``) and wait for the process."""
        sim = self.get(id_)
        if sim is None:
            raise KeyError(id_)
        if sim.status in ("starting", "running", "ended"):
            sim.send("stop", str(keep) if keep else None)
            with sim.cond:
                sim.cond.wait_for(lambda: sim.status in ("stopped", "failed"), timeout_s)
        return sim

    def shutdown(self) -> None:
        with self._lock:
            sims = list(self.sims.values())
        for sim in sims:
            if sim.process is not None and sim.process.is_alive():
                sim.process.terminate()
                sim.process.join(5)
                if sim.process.is_alive():
                    sim.process.kill()
