"""The pages: server-rendered Jinja2 templates (``templates/``) with small plain scripts
(``static/``) that call the API. No build step, nothing from a CDN."""

from __future__ import annotations

from pathlib import Path

from fastapi import APIRouter, HTTPException, Request
from fastapi.responses import HTMLResponse
from fastapi.templating import Jinja2Templates

from app.web import api, api_calibrate, api_editor, api_live
from app.web.store import valid_id

router = APIRouter(include_in_schema=False)
templates = Jinja2Templates(directory=Path(__file__).parent / "templates")


def _page(request: Request, name: str, **context) -> HTMLResponse:
    return templates.TemplateResponse(request, name, context)


@router.get("/", response_class=HTMLResponse)
def home(request: Request):
    web = request.app.state.web
    athletes = api.athletes(request)
    recent = api.list_analyses(request, limit=20)
    return _page(request, "home.html", athletes=athletes, recent=recent,
                 live=web.store.query("SELECT * FROM simulations ORDER BY created DESC "
                                      "LIMIT 5"))


@router.get("/athletes/{id}", response_class=HTMLResponse)
def athlete(request: Request, id: str):
    web = request.app.state.web
    row = web.store.get("athletes", id)
    if row is None:
        raise HTTPException(404, f"no athlete {id}")
    return _page(request, "athlete.html", athlete=row,
                 analyses=api.list_analyses(request, athlete_id=id, limit=500))


@router.get("/new", response_class=HTMLResponse)
def new_analysis(request: Request):
    web = request.app.state.web
    return _page(request, "new.html", styles=web.styles(),
                 library=api_editor.library_styles(request), cameras=api.cameras(request),
                 models=api.models(request), athletes=api.athletes(request),
                 max_mb=web.config.max_upload_mb)


@router.get("/editor", response_class=HTMLResponse)
def editor(request: Request, style: str = "front_crawl"):
    web = request.app.state.web
    return _page(request, "editor.html", styles=web.styles(), base=style,
                 library=api_editor.library_styles(request), athletes=api.athletes(request))


@router.get("/models", response_class=HTMLResponse)
def model_library(request: Request):
    return _page(request, "models.html", models=api.models(request),
                 cameras=api.cameras(request))


@router.get("/calibrate", response_class=HTMLResponse)
def calibrate_camera(request: Request):
    return _calibrate_page(request, None)


@router.get("/calibrations/{id}", response_class=HTMLResponse)
def calibration(request: Request, id: str):
    web = request.app.state.web
    row = web.store.get("calibrations", id) if valid_id(id) else None
    if row is None:
        raise HTTPException(404, f"no calibration {id}")
    return _calibrate_page(request, api_calibrate.calibration_out(web, row))


def _calibrate_page(request: Request, cal: dict | None) -> HTMLResponse:
    recent = [c for c in api_calibrate.list_calibrations(request)[:10]
              if cal is None or c["id"] != cal["id"]]
    return _page(request, "calibrate.html", cal=cal, boards=api_calibrate.boards(),
                 pools=api_calibrate.pools(), recent=recent)


@router.get("/analyses/{id}", response_class=HTMLResponse)
def analysis(request: Request, id: str):
    web = request.app.state.web
    row = web.store.analysis(id) if valid_id(id) else None
    if row is None:
        raise HTTPException(404, f"no analysis {id}")
    a = api.analysis_out(web, row)
    report = None
    if a["status"] == "done":
        import json

        path = web.queue.out_dir(id) / "report.json"
        if path.is_file():
            report = json.loads(path.read_text(encoding="utf-8"))
    others = []
    if row["athlete_id"]:
        others = [x for x in api.list_analyses(request, athlete_id=row["athlete_id"])
                  if x["id"] != id and x["status"] == "done"]
    return _page(request, "analysis.html", a=a, report=report, others=others)


@router.get("/compare", response_class=HTMLResponse)
def compare(request: Request, a: str, b: str):
    data = api.compare(request, a, b)
    web = request.app.state.web
    row = web.store.analysis(a)
    athlete = web.store.get("athletes", row["athlete_id"])
    return _page(request, "compare.html", c=data, athlete=athlete)


@router.get("/live", response_class=HTMLResponse)
def live(request: Request):
    web = request.app.state.web
    cams = [c for c in api.cameras(request) if c["medium"] == "air"]
    return _page(request, "live.html", styles=web.styles(),
                 library=api_editor.library_styles(request), cameras=cams,
                 size=web.config.live.size)


@router.get("/simulations/{id}", response_class=HTMLResponse)
def simulation(request: Request, id: str):
    web = request.app.state.web
    s = api_live.simulation_out(web, id)
    from sim.swim import SwimSettings

    return _page(request, "simulation.html", s=s, size=web.config.live.size,
                 cycle_range=SwimSettings.load().cycle_range_s)
