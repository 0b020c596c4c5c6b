"""What the web app's worker processes run (:mod:`app.jobs`): the library's own pipelines,
called as the CLI calls them, returning a small summary for the database.

Each function takes ``progress=`` (:mod:`common.progress`) and raises
:class:`~common.errors.StrokelabError` for what the user must fix. They run in a fresh process:
``cache`` points the reference cache (``$STROKELAB_CACHE``) into the data folder.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

from common.jsonsafe import json_safe
from common.progress import Progress

# How much of an analysis each stage of app.pipeline.analyze.STAGES takes (shares of the
# whole, measured roughly on the 10 s clips of bench/web.py): the overall progress 0-1.
STAGE_WEIGHTS = {"track": 0.30, "swim": 0.10, "events": 0.02, "placement": 0.15,
                 "compare": 0.03, "reference video": 0.12, "side by side": 0.12,
                 "overlay": 0.12, "report": 0.04}


def overall(stage: str, done: float, total: float | None) -> float | None:
    """The fraction 0-1 of a whole analysis at ``stage``'s ``done`` of ``total``; None for a
    stage it does not know."""
    if stage not in STAGE_WEIGHTS:
        return None
    names = list(STAGE_WEIGHTS)
    before = sum(STAGE_WEIGHTS[n] for n in names[:names.index(stage)])
    frac = min(1.0, max(0.0, done / total)) if total else 0.0
    return min(1.0, before + STAGE_WEIGHTS[stage] * frac)


def run_analysis(video: str, style: str, out: str, *, model: str, camera: str | None,
                 camera_name: str | None, height_m: float | None, cache: str | None,
                 progress: Progress | None = None) -> dict:
    """:func:`app.pipeline.analyze.analyze` with every output; the summary the pages list:
    ``stroke_rate_cpm``, ``stroke_length_m``, ``cycles``, ``frames``, ``fps``, ``faults``
    (the Report's :class:`~app.report.report.Fault` s as dicts), ``warnings``."""
    if cache:
        os.environ.setdefault("STROKELAB_CACHE", cache)
    from app.pipeline.analyze import analyze

    rep = analyze(Path(video), style, Path(out), model=Path(model),
                  camera=Path(camera) if camera else None, camera_name=camera_name,
                  height_m=height_m, videos=True, progress=progress)
    return {"style": rep.style, "stroke_rate_cpm": rep.metrics.get("stroke_rate_cpm"),
            "stroke_length_m": rep.metrics.get("stroke_length_m"),
            "cycles": rep.metrics.get("cycles"), "frames": rep.metrics.get("frames"),
            "fps": rep.metrics.get("fps"), "warnings": list(rep.warnings),
            "faults": json_safe([dataclasses.asdict(f) for f in rep.faults])}


def run_sim_report(trajectory: str, out: str, *, progress: Progress | None = None) -> dict:
    """:func:`app.pipeline.simreport.sim_report` of a kept live swim."""
    from app.pipeline.simreport import sim_report

    rep = sim_report(Path(out), trajectory=Path(trajectory), progress=progress)
    return rep.summary(Path(out))
