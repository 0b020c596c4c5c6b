"""The key-pose editor's API (``/api/editor``, ``/api/library/styles``): edits checked and
previewed (:mod:`app.web.editor`), drags, styles saved in an athlete's library."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

from fastapi import APIRouter, Body, HTTPException, Request
from fastapi.responses import FileResponse

from app.web.api import _not_found, _web
from app.web.store import new_id

router = APIRouter(prefix="/api")

# --- key-pose editor ----------------------------------------------------------------------

def _edit(web, body: dict):
    """(base path, edited data, its Style, the key-pose index) of an editor request:
    ``base`` (a style name or a library id), ``targets``, ``shares``, ``pose``."""
    from app.web import editor

    if not isinstance(body, dict):
        raise HTTPException(422, "send a JSON object")
    path, _ = web.style_source(str(body.get("base") or ""), "base")
    targets, shares = body.get("targets") or {}, body.get("shares")
    if not isinstance(targets, dict) or (shares is not None and not isinstance(shares, list)):
        raise HTTPException(422, "targets: {pose index: {joint: degrees}}; shares: a list")
    data = editor.apply(editor.base_data(Path(path)), targets, shares)
    style = editor.check(data)
    try:
        pose = int(body.get("pose", 0))
    except (TypeError, ValueError):
        raise HTTPException(422, f"pose {body.get('pose')!r}: give a key-pose index") from None
    if not 0 <= pose < style.n_poses:
        raise HTTPException(422, f"pose {pose}: the style has key-poses 0-{style.n_poses - 1}")
    return path, data, style, pose


def _editor_out(data: dict, style, pose: int) -> dict:
    from app.web import editor

    names = sorted({n for p in data["key_poses"] for n in p["targets"]})
    body_names = []
    for n in names:  # unsided names stand for both sides: their limits are the left's
        body_names.append(n if n in editor.limits([n]) else f"l_{n}")
    lim = editor.limits(body_names)
    return {"alternate": bool(data.get("alternate")), "cycle_s": style.cycle_duration_s,
            "shares": [round(s, 4) for s in style.shares],
            "key_poses": [{"phase": p["phase"], "targets": p["targets"]}
                          for p in data["key_poses"]],
            "limits": {n: lim.get(n if n in lim else f"l_{n}") for n in names},
            "draggable": sorted(editor.DRAG), "pose": pose,
            "view": editor.side_view(style, pose)}


@router.post("/editor/preview", summary="Key-pose editor: the edited style checked and one "
             "key-pose seen from the side")
def editor_preview(request: Request, body: Annotated[dict, Body(examples=[{
        "base": "front_crawl", "pose": 2, "targets": {"2": {"l_elbow_flexion": 60}},
        "shares": None}])]) -> dict:
    _, data, style, pose = _edit(_web(request), body)
    return _editor_out(data, style, pose)


@router.post("/editor/drag", summary="Key-pose editor: drag a keypoint to (x, z) m in side "
             "view; its joint turns there within its limits")
def editor_drag(request: Request, body: Annotated[dict, Body(examples=[{
        "base": "front_crawl", "pose": 2, "targets": {}, "keypoint": "l_wrist",
        "to": [0.5, -0.5]}])]) -> dict:
    from app.web import editor

    _, data, style, pose = _edit(_web(request), body)
    try:
        to = [float(v) for v in body["to"]][:2]
    except (KeyError, TypeError, ValueError):
        raise HTTPException(422, "to: give [x, z] in metres from the pelvis (side view)"
                            ) from None
    name, deg = editor.drag(style, data, pose, str(body.get("keypoint")), tuple(to))
    targets = {str(k): dict(v) for k, v in (body.get("targets") or {}).items()}
    targets.setdefault(str(pose), {})[name] = deg
    data = editor.apply(data, {pose: {name: deg}}, None)
    style = editor.check(data)
    out = _editor_out(data, style, pose)
    out.update(joint=name, degrees=deg, targets=targets)
    return out


@router.get("/library/styles", summary="The styles saved from the key-pose editor")
def library_styles(request: Request, athlete_id: str | None = None) -> list[dict]:
    web = _web(request)
    rows = web.store.query("SELECT s.id, s.name, s.base, s.created, s.athlete_id, a.name AS "
                           "athlete FROM styles s LEFT JOIN athletes a ON a.id = s.athlete_id "
                           "ORDER BY s.created DESC")
    return [r for r in rows if athlete_id is None or r["athlete_id"] == athlete_id]


@router.post("/library/styles", status_code=201, summary="Save an edited style in the "
             "athlete's library (then usable for live swims and as an analysis' reference)")
def save_style(request: Request, body: Annotated[dict, Body(examples=[{
        "base": "front_crawl", "targets": {"2": {"l_elbow_flexion": 60}}, "shares": None,
        "name": "crawl, deeper catch", "athlete": "Mia"}])]) -> dict:
    from app.web import editor

    web = _web(request)
    path, data, _, _ = _edit(web, {**body, "pose": 0})
    name = " ".join(str(body.get("name") or "").split())[:80]
    if not name:
        raise HTTPException(422, "name: give the edited style a name")
    athlete = web.store.athlete_by_name(body["athlete"]) if (body.get("athlete") or
                                                              "").strip() else None
    id_ = new_id()
    saved = editor.save(web.data / "styles", id_, data,
                        f"strokelab key-pose editor: {name!r}, edited from {Path(path).stem}")
    web.store.insert("styles", {"id": id_, "athlete_id": athlete["id"] if athlete else None,
                                "name": name, "base": Path(path).stem, "path": str(saved),
                                "created": time.time()})
    return {"id": id_, "name": name, "base": Path(path).stem,
            "athlete": athlete["name"] if athlete else None}


@router.get("/library/styles/{id}/file", summary="A library style's YAML file")
def library_style_file(request: Request, id: str):
    row = _web(request).store.get("styles", id)
    if row is None or not Path(row["path"]).is_file():
        raise _not_found("style", id)
    return FileResponse(row["path"], media_type="text/yaml", filename=f"{row['name']}.yaml")
