"""The live mode's API (``/api/simulations``): a simulation-only swim in its own process
(:mod:`app.web.live`), its MJPEG stream, its state, a click on the water as its target, and
a new cycle (from the next cycle's start), stop (keep the swim, make its report)."""

from __future__ import annotations

import asyncio
import json
import math
import time
from pathlib import Path
from typing import Annotated

from fastapi import APIRouter, Body, HTTPException, Request
from fastapi.responses import FileResponse, Response, StreamingResponse

from app.web.api import _not_found, _web
from app.web.store import new_id, valid_id

router = APIRouter(prefix="/api")

SIM_FILES = {"sim_report.html": "text/html", "sim_report.json": "application/json",
             "reference.mp4": "video/mp4", "swim.npz": "application/octet-stream"}


# --- simulations --------------------------------------------------------------------------

@router.post("/simulations", status_code=201, summary="Start a live simulation-only swim")
def create_simulation(request: Request, body: Annotated[dict, Body(examples=[{
        "style": "front_crawl", "cycle_s": 1.2, "breathing": None, "fluid": "surface",
        "camera": "deck"}])]) -> dict:
    from app.web.live import LiveParams
    from sim.config import FLUID_MODELS

    web = _web(request)
    style_file, style = web.style_source(str(body.get("style") or ""))
    cycle = body.get("cycle_s")
    if cycle is not None:
        try:
            cycle = float(cycle)
        except (TypeError, ValueError):
            raise HTTPException(422, f"cycle_s {cycle!r}: give seconds per stroke cycle"
                                ) from None
    fluid = body.get("fluid") or None
    if fluid is not None and fluid not in FLUID_MODELS:
        raise HTTPException(422, f"fluid {fluid!r}: choose one of {', '.join(FLUID_MODELS)}")
    breathing = body.get("breathing") or None
    if breathing is not None and not _breathing_ok(breathing):
        raise HTTPException(422, f"breathing {breathing!r}: choose off or a pattern of "
                                 "sample_configs/breathing.yaml")
    cam_name = str(body.get("camera") or "deck")
    cam = web.store.one("SELECT * FROM cameras WHERE builtin = 1 AND name = ?", (cam_name,))
    if cam is None:
        cam = web.store.get("cameras", cam_name)
    if cam is None:
        raise HTTPException(422, f"camera {cam_name!r}: not a sample camera or an uploaded one")
    if cam["medium"] != "air":
        raise HTTPException(422, f"camera {cam['name']!r} is under water: a click can set a "
                                 "target only through a camera above the water")
    live = web.config.live
    params = LiveParams(style=style_file, cycle_s=cycle, breathing=breathing, fluid=fluid,
                        camera_path=cam["path"], camera_name=cam["camera_name"],
                        size=tuple(live.size), fps=live.fps, jpeg_quality=live.jpeg_quality,
                        max_seconds=live.max_seconds)
    _check_swim(style_file, cycle)
    id_ = new_id()
    web.store.insert("simulations", {"id": id_, "style": style, "cycle_s": cycle,
                                     "breathing": breathing, "fluid": fluid,
                                     "camera_id": cam["id"], "status": "starting",
                                     "created": time.time()})
    (web.data / "simulations" / id_).mkdir(parents=True, exist_ok=True)
    web.live.start(id_, params, on_stopped=lambda sim: _sim_stopped(web, sim))
    return simulation_out(web, id_)


def _breathing_ok(name: str) -> bool:
    import yaml

    from common.paths import sample_configs_dir

    if name == "off":
        return True
    data = yaml.safe_load((sample_configs_dir() / "breathing.yaml").read_text()) or {}
    patterns = data.get("patterns", data)
    return isinstance(patterns, dict) and name in patterns


def _check_swim(style: str, cycle: float | None) -> None:
    """The style and cycle checked as the swim will check them, before a process starts."""
    from sim.body import build_body
    from sim.config import SwimmerConfig
    from sim.style import load_style
    from sim.swim import SwimSettings

    sty = load_style(style, build_body(SwimmerConfig.load()), cycle)
    lo, hi = SwimSettings.load().cycle_range_s
    if not lo <= sty.cycle_duration_s <= hi:
        raise HTTPException(422, f"cycle_s {sty.cycle_duration_s:g}: outside the human range "
                                 f"of {lo:g}-{hi:g} s for a stroke cycle")


def _sim_stopped(web, sim) -> None:
    web.store.update("simulations", sim.id, status=sim.status, error=sim.error,
                     stopped=time.time(), state=json.dumps(sim.state or {}))
    if sim.kept and Path(sim.kept).is_file():
        web.store.update("simulations", sim.id, trajectory_path=sim.kept)
        web.queue.submit_sim_report(sim.id, Path(sim.kept),
                                    web.data / "simulations" / sim.id / "report")


def simulation_out(web, id_: str) -> dict:
    row = web.store.get("simulations", id_) if valid_id(id_) else None
    if row is None:
        raise _not_found("simulation", id_)
    sim = web.live.get(id_)
    state = dict(sim.state) if sim is not None and sim.state else json.loads(
        row["state"] or "{}")
    status = sim.status if sim is not None else row["status"]
    error = (sim.error if sim is not None else None) or row["error"]
    if sim is not None and sim.offset_m is not None and state.get("position_m"):
        off = sim.offset_m
        state["pool_position_m"] = [round(state["position_m"][0] + off[0], 4),
                                    round(state["position_m"][1] + off[1], 4)]
        state["pool_target_m"] = [round(state["target_m"][0] + off[0], 4),
                                  round(state["target_m"][1] + off[1], 4)]
    report_dir = web.data / "simulations" / id_ / "report"
    files = [n for n in SIM_FILES if n != "swim.npz" and (report_dir / n).is_file()]
    if row["trajectory_path"] or (sim is not None and sim.kept):
        files.append("swim.npz")
    return {"id": id_, "style": row["style"], "status": status, "error": error,
            "time_s": state.get("t_s"), "position_m": state.get("position_m"),
            "heading_deg": state.get("heading_deg"), "cycle_s": state.get("cycle_s"),
            "state": state,
            "frames": sim.frames if sim is not None else None,
            "warning": sim.warning if sim is not None else None,
            "size": list(web.config.live.size),
            "report": {"status": row["report_status"], "stage": row["report_stage"],
                       "progress": row["report_progress"], "error": row["report_error"]},
            "files": files}


@router.get("/simulations/{id}", summary="A live swim's state: time, position, heading")
def get_simulation(request: Request, id: str) -> dict:
    return simulation_out(_web(request), id)


def _live(web, id_: str):
    if not valid_id(id_) or web.store.get("simulations", id_) is None:
        raise _not_found("simulation", id_)
    sim = web.live.get(id_)
    if sim is None:
        raise HTTPException(409, f"simulation {id_} is not running (the server restarted or "
                                 "it was stopped); start a new one")
    return sim


@router.get("/simulations/{id}/stream", summary="The live frames, MJPEG "
            "(multipart/x-mixed-replace)")
async def simulation_stream(request: Request, id: str):
    web = _web(request)
    sim = _live(web, id)
    if sim.status == "failed":
        raise HTTPException(409, f"simulation {id} failed: {sim.error}")
    period = 0.5 / web.config.live.fps

    async def frames():
        seen = -1
        idle = 0.0
        while True:
            if sim.frames != seen and sim.jpeg:
                seen, jpeg = sim.frames, sim.jpeg
                idle = 0.0
                yield (b"--frame\r\nContent-Type: image/jpeg\r\nContent-Length: "
                       + str(len(jpeg)).encode() + b"\r\n\r\n" + jpeg + b"\r\n")
            elif sim.status in ("stopped", "failed"):
                return
            if await request.is_disconnected():
                return
            await asyncio.sleep(period)
            idle += period
            if idle > 60:
                return

    return StreamingResponse(frames(), media_type="multipart/x-mixed-replace; boundary=frame",
                             headers={"Cache-Control": "no-store"})


@router.get("/simulations/{id}/frame.jpg", summary="The latest live frame, one JPEG")
def simulation_frame(request: Request, id: str):
    sim = _live(_web(request), id)
    if not sim.jpeg:
        raise HTTPException(409, f"simulation {id} has no frame yet ({sim.status})")
    return Response(sim.jpeg, media_type="image/jpeg", headers={"Cache-Control": "no-store"})


@router.post("/simulations/{id}/target", summary="Steer: a click at (u, v) stream pixels "
             "sets a target on the water (422 when it misses the water)")
def simulation_target(request: Request, id: str, body: Annotated[dict, Body(examples=[
        {"u": 600, "v": 200}])]) -> dict:
    from app.web.live import MissedWater

    web = _web(request)
    sim = _live(web, id)
    try:
        u, v = float(body["u"]), float(body["v"])
    except (KeyError, TypeError, ValueError):
        raise HTTPException(422, "give u and v, the click's pixel in the stream "
                                 f"({web.config.live.size[0]}x{web.config.live.size[1]})"
                            ) from None
    if sim.status != "running" or sim.offset_m is None:
        raise HTTPException(409, f"simulation {id} is {sim.status}: it cannot be steered")
    try:
        pool_xy, target = sim.target_from_click(u, v)
    except MissedWater as e:
        raise HTTPException(422, str(e)) from None
    su_pool = _sim_pool_ok(target)
    if su_pool is not None:
        raise HTTPException(422, su_pool)
    sim.send("target", float(target[0]), float(target[1]))
    return {"u": u, "v": v, "pool_target_m": [round(float(x), 3) for x in pool_xy[:2]],
            "target_m": [round(float(x), 3) for x in target]}


@router.post("/simulations/{id}/cycle", summary="Change the cycle (s per stroke cycle): from "
             "the start of the next cycle on; 422 outside the human range")
def simulation_cycle(request: Request, id: str, body: Annotated[dict, Body(examples=[
        {"cycle_s": 1.6}])]) -> dict:
    from sim.swim import SwimSettings

    web = _web(request)
    sim = _live(web, id)
    lo, hi = SwimSettings.load().cycle_range_s
    try:
        cycle = float(body["cycle_s"])
    except (KeyError, TypeError, ValueError):
        raise HTTPException(422, f"give cycle_s, the seconds per stroke cycle ({lo:g}-{hi:g})"
                            ) from None
    if not (math.isfinite(cycle) and lo <= cycle <= hi):
        raise HTTPException(422, f"cycle_s {cycle:g}: outside the human range of {lo:g}-{hi:g} "
                                 "s for a stroke cycle (cycle_range_s in "
                                 "sample_configs/swim.yaml); choose a cycle within it")
    if sim.status != "running":
        raise HTTPException(409, f"simulation {id} is {sim.status}: its cycle cannot change")
    sim.send("cycle", cycle)
    out = simulation_out(web, id)
    out["cycle_asked_s"] = cycle
    return out


def _sim_pool_ok(target) -> str | None:
    """Why a target in the simulation's frame cannot be swum to, or None."""
    from sim.config import WaterConfig
    from sim.swim import SwimSettings

    pool = WaterConfig.load().pool
    margin = SwimSettings.load().target_wall_margin_m
    x, y = float(target[0]), float(target[1])
    if margin <= x <= pool.length_m - margin and abs(y) <= pool.width_m / 2 - margin:
        return None
    return (f"the click lands on the water, but {margin:g} m or less from a wall of the "
            f"simulated {pool.length_m:g} x {pool.width_m:g} m pool (around the swimmer's lane); "
            "click nearer the swimmer")


@router.post("/simulations/{id}/stop", summary="Stop the swim; keep it (a Trajectory) and make "
             "its simulation-only report")
def simulation_stop(request: Request, id: str,
                    body: Annotated[dict | None, Body(examples=[{"keep": True}])] = None
                    ) -> dict:
    web = _web(request)
    _live(web, id)
    keep = True if body is None else bool(body.get("keep", True))
    path = web.data / "simulations" / id / "swim.npz" if keep else None
    web.live.stop(id, path)
    return simulation_out(web, id)


@router.get("/simulations/{id}/files/{name}",
            summary="sim_report.html, sim_report.json, reference.mp4 or swim.npz")
def simulation_file(request: Request, id: str, name: str):
    web = _web(request)
    if not valid_id(id) or name not in SIM_FILES:
        raise HTTPException(404, f"no file {name!r} of simulation {id}; the files are "
                                 + ", ".join(SIM_FILES))
    if web.store.get("simulations", id) is None:
        raise _not_found("simulation", id)
    folder = web.data / "simulations" / id
    path = folder / name if name == "swim.npz" else folder / "report" / name
    if not path.is_file():
        raise HTTPException(404, f"simulation {id} has no {name} (yet)")
    return FileResponse(path, media_type=SIM_FILES[name],
                        filename=name if name == "swim.npz" else None)


