"""The HTTP API (``/api/...``): what the pages use, documented in docs/web.md and at ``/docs``.

Errors answer ``{"detail": "what was wrong and how to fix it"}`` with the HTTP status: 400 a
malformed request, 401 no token, 404 no such thing, 409 not in a state for that, 413 too large,
415 not a video / not an ONNX model, 422 a value that cannot be used.
"""

from __future__ import annotations

import asyncio
import csv
import json
import logging
import math
import shutil
import time
from pathlib import Path
from typing import Annotated

from fastapi import APIRouter, HTTPException, Query, Request
from fastapi.responses import FileResponse
from sse_starlette.sse import EventSourceResponse

from app.web import uploads
from app.web.store import new_id, valid_id

log = logging.getLogger(__name__)
router = APIRouter(prefix="/api")

# The files of an analysis the API serves, by name: nothing else is ever read from its folder.
ANALYSIS_FILES = {"report.html": "text/html", "report.json": "application/json",
                  "errors.csv": "text/csv", "frames.csv": "text/csv",
                  "side_by_side.mp4": "video/mp4", "reference.mp4": "video/mp4",
                  "overlay.mp4": "video/mp4"}
VIDEO_NAME = "video"  # the uploaded clip itself, while it is kept
FINAL = ("done", "failed", "cancelled")

_ANALYSIS_FORM = {"requestBody": {"required": True, "content": {"multipart/form-data": {
    "schema": {"type": "object", "required": ["video", "style"], "properties": {
        "video": {"type": "string", "format": "binary", "description": "the clip"},
        "style": {"type": "string", "description": "front_crawl, backstroke, butterfly, "
                                                   "breaststroke"},
        "camera": {"type": "string", "format": "binary",
                   "description": "a calibration.toml for this clip"},
        "camera_name": {"type": "string", "description": "a sample camera (deck, "
                                                         "side_window), or 'none'"},
        "camera_id": {"type": "string", "description": "a camera uploaded before"},
        "model_id": {"type": "string", "description": "default: the marker demo model"},
        "athlete": {"type": "string", "description": "the athlete's name"},
        "height_m": {"type": "number"}}}}}}}
_MODEL_FORM = {"requestBody": {"required": True, "content": {"multipart/form-data": {
    "schema": {"type": "object", "required": ["model"], "properties": {
        "model": {"type": "string", "format": "binary", "description": "the .onnx file"},
        "card": {"type": "string", "format": "binary",
                 "description": "its model card YAML (optional: detected otherwise)"},
        "name": {"type": "string"}}}}}}}
_CAMERA_FORM = {"requestBody": {"required": True, "content": {"multipart/form-data": {
    "schema": {"type": "object", "required": ["camera"], "properties": {
        "camera": {"type": "string", "format": "binary"},
        "camera_name": {"type": "string"}, "name": {"type": "string"}}}}}}}


def _web(request: Request):
    return request.app.state.web


def _not_found(what: str, id_: str) -> HTTPException:
    return HTTPException(404, f"no {what} {id_}")


# --- health and choices -------------------------------------------------------------------

@router.get("/health", summary="The server is up: version, workers, jobs")
def health(request: Request) -> dict:
    web = _web(request)
    counts = {r["status"]: r["n"] for r in web.store.query(
        "SELECT status, COUNT(*) AS n FROM analyses GROUP BY status")}
    return {"status": "ok", "version": request.app.version, "workers": web.executor.workers,
            "busy_workers": web.executor.busy, "analyses": counts,
            "live_running": web.live.running()}


@router.get("/styles", summary="The styles an analysis or a live swim can use")
def styles(request: Request) -> list[str]:
    return _web(request).styles()


@router.get("/cameras", summary="Sample cameras and uploaded calibrations")
def cameras(request: Request) -> list[dict]:
    return [_camera_out(r) for r in _web(request).store.query(
        "SELECT * FROM cameras ORDER BY builtin DESC, created")]


def _camera_out(r: dict) -> dict:
    return {"id": r["id"], "name": r["name"], "camera_name": r["camera_name"],
            "size": [r["width"], r["height"]], "medium": r["medium"],
            "sample": bool(r["builtin"])}


@router.post("/cameras", status_code=201, openapi_extra=_CAMERA_FORM,
             summary="Upload a calibration.toml (Pose2Sim/Anipose layout)")
async def upload_camera(request: Request) -> dict:
    web = _web(request)
    form = await uploads.read_form(request, web.data / "cameras", web.config.max_upload_bytes,
                                   ("camera",))
    try:
        if "camera" not in form.files:
            raise HTTPException(422, "camera: missing; attach the calibration.toml")
        return _camera_out(_keep_camera(web, form.files["camera"],
                                        form.fields.get("camera_name"),
                                        form.fields.get("name")))
    finally:
        form.remove()


def _keep_camera(web, saved: uploads.Saved, camera_name: str | None, name: str | None) -> dict:
    cam = uploads.check_camera(saved.path, camera_name, saved.client_name)
    id_ = new_id()
    path = uploads.keep(saved, web.data / "cameras" / f"{id_}.toml")
    row = {"id": id_, "name": (name or saved.client_name or cam.name)[:120],
           "camera_name": cam.name, "medium": cam.medium, "width": int(cam.size[0]),
           "height": int(cam.size[1]), "builtin": 0, "path": str(path),
           "created": time.time()}
    web.store.insert("cameras", row)
    return row


@router.get("/models", summary="The pose model library")
def models(request: Request) -> list[dict]:
    return [_model_out(r) for r in _web(request).store.query(
        "SELECT * FROM models ORDER BY builtin DESC, created")]


def _model_out(r: dict) -> dict:
    return {"id": r["id"], "name": r["name"], "format": r["format"], "layout": r["layout"],
            "keypoints": r["keypoints"], "demo": bool(r["builtin"])}


@router.post("/models", status_code=201, openapi_extra=_MODEL_FORM,
             summary="Upload an ONNX pose model (and its card) into the library")
async def upload_model(request: Request) -> dict:
    web = _web(request)
    folder = web.data / "models"
    form = await uploads.read_form(request, folder, web.config.max_upload_bytes,
                                   ("model", "card"))
    id_ = new_id()
    try:
        if "model" not in form.files:
            raise HTTPException(422, "model: missing; attach the .onnx file")
        saved = form.files["model"]
        card = None
        if "card" in form.files:  # the card must sit beside the model under its own name
            card = uploads.keep(form.files["card"], folder / f"{id_}.yaml")
        model_path = folder / f"{id_}.onnx"
        model = uploads.check_model(saved.path, card, saved.client_name)
        uploads.keep(saved, model_path)
        row = {"id": id_, "name": (form.fields.get("name") or saved.client_name
                                   or "model")[:120],
               "format": model.adapter.format, "layout": model.layout.name,
               "keypoints": int(model.adapter.num_keypoints), "builtin": 0,
               "path": str(model_path), "card_path": str(card) if card else None,
               "created": time.time()}
        web.store.insert("models", row)
        return _model_out(row)
    except BaseException:
        (folder / f"{id_}.yaml").unlink(missing_ok=True)
        raise
    finally:
        form.remove()


# --- athletes -----------------------------------------------------------------------------

@router.get("/athletes", summary="Athletes with their number of analyses")
def athletes(request: Request) -> list[dict]:
    return _web(request).store.query(
        "SELECT a.id, a.name, COUNT(x.id) AS analyses, MAX(x.created) AS last "
        "FROM athletes a LEFT JOIN analyses x ON x.athlete_id = a.id "
        "GROUP BY a.id ORDER BY a.name")


# --- analyses -----------------------------------------------------------------------------

def analysis_out(web, row: dict) -> dict:
    """An analysis as the API answers it."""
    athlete = web.store.get("athletes", row["athlete_id"]) if row["athlete_id"] else None
    out = web.queue.out_dir(row["id"])
    files = [n for n in ANALYSIS_FILES if (out / n).is_file()] if row["status"] == "done" \
        else []
    if row["video_path"] and row["video_removed"] is None and Path(row["video_path"]).is_file():
        files.append(VIDEO_NAME)
    return {"id": row["id"], "status": row["status"], "progress": row["progress"],
            "stage": row["stage"], "error": row["error"], "style": row["style"],
            "athlete": athlete["name"] if athlete else None,
            "athlete_id": row["athlete_id"], "video_name": row["video_name"],
            "created": row["created"], "started": row["started"], "finished": row["finished"],
            "video_removed": row["video_removed"], "summary": row["summary"],
            "files": files}


def _analysis(web, id_: str) -> dict:
    row = web.store.analysis(id_) if valid_id(id_) else None
    if row is None:
        raise _not_found("analysis", id_)
    return row


@router.post("/analyses", status_code=201, openapi_extra=_ANALYSIS_FORM,
             summary="Upload a clip and queue its analysis")
async def create_analysis(request: Request) -> dict:
    web = _web(request)
    id_ = new_id()
    folder = web.queue.analysis_dir(id_)
    try:
        form = await uploads.read_form(request, folder, web.config.max_upload_bytes,
                                       ("video", "camera"))
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        raise
    try:
        row = _new_analysis(web, id_, form)
    except BaseException:
        form.remove()
        shutil.rmtree(folder, ignore_errors=True)
        raise
    web.queue.submit(id_)
    return analysis_out(web, web.store.analysis(row["id"]))


def _new_analysis(web, id_: str, form: uploads.Form) -> dict:
    f = form.fields
    if not (f.get("style") or "").strip():
        raise HTTPException(422, "style: missing; choose one of " + ", ".join(web.styles()))
    style_file, style = web.style_source(f["style"])
    model_id = (f.get("model_id") or "").strip()
    model = (web.store.get("models", model_id) if model_id else
             web.store.one("SELECT * FROM models WHERE builtin = 1"))
    if model is None:
        raise HTTPException(422, f"model_id {model_id!r}: no such model in the library; "
                                 "upload it first (POST /api/models) or leave it empty for "
                                 "the marker demo model")
    height = None
    if f.get("height_m"):
        try:
            height = float(f["height_m"])
        except ValueError:
            height = math.nan
        if not (math.isfinite(height) and 1.0 <= height <= 2.4):
            raise HTTPException(422, f"height_m {f['height_m']!r}: give the athlete's height "
                                     "in metres, 1.0-2.4")
    if "video" not in form.files or form.files["video"].size == 0:
        raise HTTPException(422, "video: missing or empty; attach the clip")
    video = form.files["video"]
    info = uploads.check_video(video.path, video.client_name)
    suffix = Path(video.client_name).suffix.lower()
    suffix = suffix if suffix in (".mp4", ".mov", ".avi", ".mkv", ".m4v", ".webm") else ".mp4"
    video_path = uploads.keep(video, web.queue.analysis_dir(id_) / f"video{suffix}")
    camera = _choose_camera(web, form, info)
    athlete = None
    name = " ".join((f.get("athlete") or "").split())[:120]
    if name:
        athlete = web.store.athlete_by_name(name)
    row = {"id": id_, "athlete_id": athlete["id"] if athlete else None, "style": style,
           "style_path": style_file,
           "camera_id": camera["id"] if camera else None, "model_id": model["id"],
           "video_name": video.client_name[:200], "video_path": str(video_path),
           "height_m": height, "status": "queued", "stage": "queued", "progress": 0.0,
           "created": time.time()}
    web.store.insert("analyses", row)
    return row


def _choose_camera(web, form: uploads.Form, info) -> dict | None:
    f = form.fields
    if "camera" in form.files and form.files["camera"].size:
        cam = _keep_camera(web, form.files["camera"], f.get("camera_file_name"), None)
    elif f.get("camera_id"):
        cam = web.store.get("cameras", f["camera_id"].strip())
        if cam is None:
            raise HTTPException(422, f"camera_id {f['camera_id']!r}: no such camera; upload "
                                     "its calibration.toml (POST /api/cameras)")
    elif (f.get("camera_name") or "").strip().lower() in ("", "none"):
        return None
    else:
        name = f["camera_name"].strip()
        cam = web.store.one("SELECT * FROM cameras WHERE builtin = 1 AND name = ?", (name,))
        if cam is None:
            names = [r["name"] for r in web.store.query(
                "SELECT name FROM cameras WHERE builtin = 1 ORDER BY name")]
            raise HTTPException(422, f"camera_name {name!r}: not a sample camera; choose one "
                                     f"of {', '.join(names)}, or upload a calibration.toml")
    w, h = info.size
    if (cam["width"], cam["height"]) != (w, h):
        raise HTTPException(422, f"camera {cam['name']!r} is calibrated for {cam['width']}x"
                                 f"{cam['height']} px but the video is {w}x{h} px; upload the "
                                 "calibration made at the video's resolution")
    return cam


@router.get("/analyses", summary="Analyses, newest first (optionally one athlete's)")
def list_analyses(request: Request, athlete_id: str | None = None,
                  limit: Annotated[int, Query(ge=1, le=500)] = 100) -> list[dict]:
    web = _web(request)
    if athlete_id:
        rows = web.store.query("SELECT id FROM analyses WHERE athlete_id = ? "
                               "ORDER BY created DESC LIMIT ?", (athlete_id, limit))
    else:
        rows = web.store.query("SELECT id FROM analyses ORDER BY created DESC LIMIT ?",
                               (limit,))
    return [analysis_out(web, web.store.analysis(r["id"])) for r in rows]


@router.get("/analyses/{id}", summary="An analysis: status, progress 0-1, stage, error")
def get_analysis(request: Request, id: str) -> dict:
    web = _web(request)
    return analysis_out(web, _analysis(web, id))


@router.get("/analyses/{id}/events", summary="Server-Sent Events: progress until it ends")
async def analysis_events(request: Request, id: str):
    web = _web(request)
    _analysis(web, id)
    return job_events(request, id, lambda: web.store.analysis(id))


def job_events(request: Request, id: str, fetch) -> EventSourceResponse:
    """A job's row streamed as Server-Sent Events: ``progress`` whenever its status, progress,
    stage or error change, ``end`` when it is final, ``deleted`` when ``fetch()`` finds no row
    any more; polled every ``progress_interval_s`` until then or until the client goes."""
    interval = _web(request).config.progress_interval_s

    async def events():
        last = None
        while True:
            row = fetch()
            if row is None:
                yield {"event": "deleted", "data": json.dumps({"id": id})}
                return
            now = {k: row[k] for k in ("status", "progress", "stage", "error")}
            if now != last:
                yield {"event": "progress", "data": json.dumps(now)}
                last = now
            if row["status"] in FINAL:
                yield {"event": "end", "data": json.dumps(now)}
                return
            if await request.is_disconnected():
                return
            await asyncio.sleep(interval)

    return EventSourceResponse(events(), ping=15)


@router.post("/analyses/{id}/cancel", summary="Cancel a queued or running analysis")
def cancel_analysis(request: Request, id: str) -> dict:
    web = _web(request)
    row = _analysis(web, id)
    if row["status"] in FINAL:
        raise HTTPException(409, f"analysis {id} is {row['status']} already; nothing to cancel")
    web.queue.cancel(id)
    web.queue.wait(id, 15)
    return analysis_out(web, web.store.analysis(id))


@router.delete("/analyses/{id}", summary="Delete an analysis: the video and everything derived")
def delete_analysis(request: Request, id: str) -> dict:
    web = _web(request)
    row = _analysis(web, id)
    if row["status"] not in FINAL:
        web.queue.cancel(id)
        web.queue.wait(id, 15)
    shutil.rmtree(web.queue.analysis_dir(id), ignore_errors=True)
    web.store.execute("DELETE FROM analyses WHERE id = ?", (id,))
    return {"id": id, "deleted": True}


@router.get("/analyses/{id}/files/{name}",
            summary="One output: report.html, report.json, errors.csv, frames.csv, "
                    "side_by_side.mp4, reference.mp4, overlay.mp4, or the uploaded video")
def analysis_file(request: Request, id: str, name: str):
    web = _web(request)
    if not valid_id(id) or (name not in ANALYSIS_FILES and name != VIDEO_NAME):
        raise HTTPException(404, f"no file {name!r} of analysis {id}; the files are "
                                 + ", ".join([*ANALYSIS_FILES, VIDEO_NAME]))
    row = _analysis(web, id)
    if name == VIDEO_NAME:
        if row["video_removed"] is not None or not row["video_path"]:
            raise HTTPException(404, "the uploaded video was removed (retention setting)")
        path, media = Path(row["video_path"]), "video/mp4"
    else:
        path, media = web.queue.out_dir(id) / name, ANALYSIS_FILES[name]
    if row["status"] != "done" and name != VIDEO_NAME:
        raise HTTPException(404, f"analysis {id} is {row['status']}: its outputs are not there")
    if not path.is_file():
        raise HTTPException(404, f"analysis {id} has no {name}")
    return FileResponse(path, media_type=media, filename=None if name.endswith(
        (".mp4", ".html")) or name == VIDEO_NAME else name)


@router.get("/analyses/{id}/series", summary="Per-frame angles and phases (frames.csv as JSON)")
def analysis_series(request: Request, id: str) -> dict:
    web = _web(request)
    row = _analysis(web, id)
    path = web.queue.out_dir(id) / "frames.csv"
    if row["status"] != "done" or not path.is_file():
        raise HTTPException(404, f"analysis {id} is {row['status']}: no frames yet")
    return frames_json(path, (row["summary"] or {}).get("fps"))


def frames_json(path: Path, fps: float | None) -> dict:
    """frames.csv as columns: ``t_s``, ``cycle``, ``phase``, ``r_phase``, ``ref_frame`` [T] and
    ``angles`` {name: {"obs": [T], "ref": [T]}} (degrees, null where unknown)."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {"fps": fps, "t_s": [], "cycle": [], "phase": [], "angles": {}}
    cols = list(rows[0])

    def num(v):
        return float(v) if v not in ("", None) else None

    angles = {}
    for c in cols:
        if c.endswith("_obs_deg"):
            a = c[:-len("_obs_deg")]
            angles[a] = {"obs": [num(r[c]) for r in rows],
                         "ref": [num(r.get(f"{a}_ref_deg")) for r in rows]}
    return {"fps": fps, "t_s": [num(r["t_s"]) for r in rows],
            "cycle": [int(r["cycle"]) for r in rows], "phase": [r["phase"] for r in rows],
            "r_phase": [r["r_phase"] for r in rows],
            "ref_frame": [int(r["ref_frame"]) for r in rows], "angles": angles}


@router.get("/compare", summary="Two analyses of one athlete: stroke rate, faults then and now")
def compare(request: Request, a: str, b: str) -> dict:
    web = _web(request)
    ra, rb = _analysis(web, a), _analysis(web, b)
    for r in (ra, rb):
        if r["status"] != "done":
            raise HTTPException(409, f"analysis {r['id']} is {r['status']}; compare finished "
                                     "analyses")
    if ra["athlete_id"] != rb["athlete_id"] or ra["athlete_id"] is None:
        raise HTTPException(422, "the two analyses are not of the same athlete")
    then, now = sorted((ra, rb), key=lambda r: r["created"])
    return compare_rows(then, now)


def compare_rows(then: dict, now: dict) -> dict:
    """Stroke rate and faults of ``then`` and ``now``; each fault (joint, phase) with its
    difference in both (None where it was not a fault)."""
    st, sn = then["summary"] or {}, now["summary"] or {}
    faults: dict[tuple[str, str], dict] = {}
    for key, s in (("then", st), ("now", sn)):
        for f in s.get("faults", []):
            k = (f["joint"], f["phase"])
            faults.setdefault(k, {"joint": f["joint"], "phase": f["phase"], "then": None,
                                  "now": None, "text_then": None, "text_now": None})
            faults[k][key] = f["diff_deg"]
            faults[k][f"text_{key}"] = f["text"]
    rows = sorted(faults.values(), key=lambda r: -max(abs(r["then"] or 0), abs(r["now"] or 0)))
    for r in rows:
        r["verdict"] = ("new" if r["then"] is None else "gone" if r["now"] is None else
                        "better" if abs(r["now"]) < abs(r["then"]) else "worse"
                        if abs(r["now"]) > abs(r["then"]) else "same")
    return {"then": {"id": then["id"], "created": then["created"],
                     "stroke_rate_cpm": st.get("stroke_rate_cpm"),
                     "stroke_length_m": st.get("stroke_length_m"), "cycles": st.get("cycles"),
                     "faults": len(st.get("faults", []))},
            "now": {"id": now["id"], "created": now["created"],
                    "stroke_rate_cpm": sn.get("stroke_rate_cpm"),
                    "stroke_length_m": sn.get("stroke_length_m"), "cycles": sn.get("cycles"),
                    "faults": len(sn.get("faults", []))},
            "faults": rows}
