"""Calibrating in the app (``/api/calibrations``): a board video for the intrinsics (a job,
its progress over SSE), a frame of the footage, the pool landmarks clicked on it for the pose;
the result is kept as a camera of the library (``/api/cameras``), for analyses and live swims.
The calibration itself is :mod:`vision.calibration`'s (:mod:`app.web.calibrate`)."""

from __future__ import annotations

import json
import shutil
import time
from pathlib import Path
from typing import Annotated

import numpy as np
from fastapi import APIRouter, Body, HTTPException, Request
from fastapi.responses import FileResponse

from app.web import calibrate, uploads
from app.web.api import FINAL, _camera_out, _not_found, _web, job_events
from app.web.store import new_id, valid_id

router = APIRouter(prefix="/api")

MEDIA = ("air", "water")

_CALIBRATION_FORM = {"requestBody": {"required": True, "content": {"multipart/form-data": {
    "schema": {"type": "object", "required": ["video", "board"], "properties": {
        "video": {"type": "string", "format": "binary",
                  "description": "a video of the calibration board, moved around the image"},
        "board": {"type": "string", "description": "a board of sample_configs/boards/ "
                                                   "(GET /api/calibration/boards)"},
        "name": {"type": "string", "description": "the camera's name in the library"},
        "medium": {"type": "string", "description": "air (default) or water: where the lens "
                                                   "sits"},
        "fisheye": {"type": "boolean"}}}}}}}
_FOOTAGE_FORM = {"requestBody": {"required": True, "content": {"multipart/form-data": {
    "schema": {"type": "object", "required": ["footage"], "properties": {
        "footage": {"type": "string", "format": "binary",
                    "description": "a clip of the camera to calibrate, or a frame of it"},
        "t_s": {"type": "number", "description": "the clip's frame at this time (s)"}}}}}}}


@router.get("/calibration/boards", summary="The calibration boards to choose from")
def boards() -> list[dict]:
    return [calibrate.board_out(n) for n in calibrate.board_names()]


@router.get("/calibration/pools", summary="The pools and their landmarks (pool frame, m)")
def pools() -> list[dict]:
    return [calibrate.pool_out(n) for n in calibrate.pool_names()]


def _folder(web, id_: str):
    return web.data / "calibrations" / id_


def calibration_out(web, row: dict) -> dict:
    """A calibration as the API answers it: ``status`` (queued, running, done, failed) of its
    intrinsics, ``progress`` 0-1, ``stage``, ``error``, ``intrinsics`` (the board's summary:
    ``rms_px``, ``fx``..., ``size``), ``frame`` (the footage's frame: ``size``, ``url``),
    ``pose`` (the last pose solved) and ``camera`` (the library's camera it made)."""
    cam = web.store.get("cameras", row["camera_id"]) if row["camera_id"] else None
    frame = ({"size": [row["frame_width"], row["frame_height"]],
              "url": f"/api/calibrations/{row['id']}/frame.jpg"} if row["frame_path"] else None)
    return {"id": row["id"], "name": row["name"], "board": row["board"],
            "medium": row["medium"], "fisheye": bool(row["fisheye"]), "status": row["status"],
            "progress": row["progress"], "stage": row["stage"], "error": row["error"],
            "intrinsics": json.loads(row["summary"]) if row["summary"] else None,
            "frame": frame, "pose": json.loads(row["pose"]) if row["pose"] else None,
            "camera": _camera_out(cam) if cam else None, "created": row["created"]}


def _calibration(web, id_: str) -> dict:
    row = web.store.get("calibrations", id_) if valid_id(id_) else None
    if row is None:
        raise _not_found("calibration", id_)
    return row


@router.post("/calibrations", status_code=201, openapi_extra=_CALIBRATION_FORM,
             summary="Calibrate a camera's intrinsics from a board video (a job)")
async def create_calibration(request: Request) -> dict:
    web = _web(request)
    id_ = new_id()
    folder = _folder(web, id_)
    form = await uploads.read_form(request, folder, web.config.max_upload_bytes, ("video",))
    try:
        if "video" not in form.files:
            raise HTTPException(422, "video: missing; attach a video of the calibration board")
        f = form.fields
        board_name = (f.get("board") or "").strip()
        if not board_name:
            raise HTTPException(422, "board: missing; choose one of "
                                     + ", ".join(calibrate.board_names()))
        try:
            board = calibrate.load_board(board_name)
        except calibrate.CalibrationInputError as e:
            raise HTTPException(422, str(e)) from None
        medium = (f.get("medium") or "air").strip()
        if medium not in MEDIA:
            raise HTTPException(422, f"medium {medium!r}: air (a camera above the water) or "
                                     "water (an underwater camera)")
        fisheye = (f.get("fisheye") or "").lower() in ("1", "true", "on", "yes")
        saved = form.files["video"]
        uploads.check_video(saved.path, saved.client_name)
        try:
            calibrate.check_board_video(saved.path, board, web.config.calibration
                                        .precheck_frames, saved.client_name)
        except calibrate.CalibrationInputError as e:
            raise HTTPException(422, str(e)) from None
        suffix = Path(saved.client_name).suffix.lower()
        suffix = suffix if suffix in (".mp4", ".mov", ".avi", ".mkv", ".m4v", ".webm") else ".mp4"
        video = uploads.keep(saved, folder / f"board{suffix}")
        name = (f.get("name") or "").strip()[:120] or f"camera {time.strftime('%Y-%m-%d %H:%M')}"
        web.store.insert("calibrations", {
            "id": id_, "name": name, "board": board_name, "medium": medium,
            "fisheye": int(fisheye), "video_path": str(video),
            "intrinsics_path": str(folder / "intrinsics.toml"), "status": "queued",
            "progress": 0.0, "created": time.time()})
    except BaseException:
        form.remove()
        if web.store.get("calibrations", id_) is None:
            shutil.rmtree(folder, ignore_errors=True)
        raise
    web.queue.submit_calibration(id_)
    return calibration_out(web, web.store.get("calibrations", id_))


@router.get("/calibrations", summary="The in-app calibrations, newest first")
def list_calibrations(request: Request) -> list[dict]:
    web = _web(request)
    return [calibration_out(web, r) for r in web.store.query(
        "SELECT * FROM calibrations ORDER BY created DESC")]


@router.get("/calibrations/{id}", summary="A calibration: its intrinsics' job, frame, pose")
def get_calibration(request: Request, id: str) -> dict:
    web = _web(request)
    return calibration_out(web, _calibration(web, id))


@router.get("/calibrations/{id}/events", summary="Server-Sent Events: the intrinsics' "
            "progress until the job ends")
async def calibration_events(request: Request, id: str):
    web = _web(request)
    _calibration(web, id)
    return job_events(request, id, lambda: web.store.get("calibrations", id))


@router.post("/calibrations/{id}/footage", openapi_extra=_FOOTAGE_FORM,
             summary="A frame of the footage to click the pool landmarks on")
async def calibration_footage(request: Request, id: str) -> dict:
    web = _web(request)
    row = _calibration(web, id)
    folder = _folder(web, id)
    form = await uploads.read_form(request, folder, web.config.max_upload_bytes, ("footage",))
    try:
        if "footage" not in form.files:
            raise HTTPException(422, "footage: missing; attach a clip of this camera or a "
                                     "frame of it")
        try:
            t_s = float(form.fields.get("t_s") or 0.0)
        except ValueError:
            raise HTTPException(422, "t_s: give the time of the frame in seconds") from None
        saved = form.files["footage"]
        out = folder / "frame.jpg"
        tmp = folder / f"frame-{new_id()}.jpg"
        try:
            w, h = calibrate.footage_frame(saved.path, tmp, saved.client_name, t_s)
        except calibrate.CalibrationInputError as e:
            raise HTTPException(415, str(e)) from None
        intr = json.loads(row["summary"]) if row["summary"] else None
        if intr and list(intr["size"]) != [w, h]:
            tmp.unlink(missing_ok=True)
            bw, bh = intr["size"]
            raise HTTPException(422, f"{saved.client_name or 'the footage'} is {w}x{h} px but "
                                     f"the board video was {bw}x{bh} px: intrinsics hold for "
                                     "one resolution; film the board and the pool at the same "
                                     "resolution")
        tmp.replace(out)
    finally:
        form.remove()
    web.store.update("calibrations", id, frame_path=str(out), frame_width=w, frame_height=h)
    return calibration_out(web, web.store.get("calibrations", id))


@router.get("/calibrations/{id}/frame.jpg", summary="The footage's frame (JPEG)")
def calibration_frame(request: Request, id: str):
    web = _web(request)
    row = _calibration(web, id)
    if not row["frame_path"]:
        raise HTTPException(404, f"calibration {id} has no frame yet; upload the footage")
    return FileResponse(row["frame_path"], media_type="image/jpeg",
                        headers={"Cache-Control": "no-store"})


@router.post("/calibrations/{id}/pose", status_code=201,
             summary="The camera's pose from 4 or more pool landmarks clicked on the frame; "
                     "kept as a camera of the library")
def calibration_pose(request: Request, id: str, body: Annotated[dict, Body(examples=[{
        "pool": "long_course_50m", "points": [
            {"landmark": "lane1_line_start", "pixel": [200.5, 301.0]},
            {"landmark": "lane2_line_start", "pixel": [251.0, 240.5]},
            {"landmark": "lane3_line_start", "pixel": [288.0, 199.0]},
            {"landmark": "rope3_start", "pixel": [120.0, 180.0]}]}])]) -> dict:
    from vision.camera import save_cameras

    web = _web(request)
    row = _calibration(web, id)
    if row["status"] != "done":
        raise HTTPException(409, f"calibration {id}: the board's intrinsics are "
                                 f"{row['status']}" + (f" ({row['error']})" if row["error"]
                                                        else "")
                            + "; the pose needs them done first")
    if not row["frame_path"]:
        raise HTTPException(409, f"calibration {id} has no frame of the footage; upload it "
                                 "first and click the landmarks on it")
    intr = json.loads(row["summary"])
    if list(intr["size"]) != [row["frame_width"], row["frame_height"]]:
        raise HTTPException(422, f"the footage's frame is {row['frame_width']}x"
                                 f"{row['frame_height']} px but the board video was "
                                 f"{intr['size'][0]}x{intr['size'][1]} px: intrinsics hold for "
                                 "one resolution; upload footage at the board video's")
    try:
        pool = calibrate.load_pool(str(body.get("pool") or ""))
        clicks = calibrate.parse_clicks(body.get("points"), pool)
        r = calibrate.solve_pose(row["intrinsics_path"], pool, clicks,
                                 web.config.calibration.max_pose_rms_px)
    except calibrate.CalibrationInputError as e:
        raise HTTPException(422, str(e)) from None
    cam_id = new_id()
    name = str(body.get("name") or row["name"])[:120]
    (web.data / "cameras").mkdir(parents=True, exist_ok=True)
    path = save_cameras(web.data / "cameras" / f"{cam_id}.toml", [r.camera], comment=(
        f"strokelab web: calibrated in the app (board {row['board']}, {len(clicks)} landmarks "
        f"of {pool.name}, RMS {r.rms_px:.2f} px)"))
    cam_row = {"id": cam_id, "name": name, "camera_name": r.camera.name,
               "medium": r.camera.medium, "width": int(r.camera.size[0]),
               "height": int(r.camera.size[1]), "builtin": 0, "path": str(path),
               "created": time.time()}
    web.store.insert("cameras", cam_row)
    names = [c.name for c in clicks]
    pool_m = np.array([pool.landmarks[n] for n in names], float)
    proj = r.camera.project(pool_m) if r.refracted else r.camera.project_direct(pool_m)
    pose = {**r.summary(), "pool": pool.name,
            "errors_px": {n: round(float(e), 3) for n, e in r.errors_px.items()},
            "reprojected": {n: [round(float(u), 2), round(float(v), 2)]
                            for n, (u, v) in zip(names, proj, strict=True)},
            "clicks": [{"landmark": c.name, "pixel": list(c.pixel)} for c in clicks]}
    web.store.update("calibrations", id, pose=json.dumps(pose, allow_nan=False),
                     camera_id=cam_id)
    return calibration_out(web, web.store.get("calibrations", id))


@router.delete("/calibrations/{id}", summary="Delete a calibration (its camera stays in the "
               "library)")
def delete_calibration(request: Request, id: str) -> dict:
    web = _web(request)
    row = _calibration(web, id)
    if row["status"] not in FINAL:
        raise HTTPException(409, f"calibration {id} is {row['status']}: wait for its board to "
                                 "be calibrated, then delete it")
    shutil.rmtree(_folder(web, id), ignore_errors=True)
    web.store.execute("DELETE FROM calibrations WHERE id = ?", (id,))
    return {"id": id, "deleted": True}
