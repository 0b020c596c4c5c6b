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


# How much of an in-app intrinsics calibration each stage of
# vision.calibration.calibrate_intrinsics takes (shares of the whole).
CALIBRATION_WEIGHTS = {"detect": 0.85, "calibrate": 0.15}


def calibration_overall(stage: str, done: float, total: float | None) -> float | None:
    """The fraction 0-1 of an intrinsics calibration at ``stage``'s ``done`` of ``total``."""
    if stage not in CALIBRATION_WEIGHTS:
        return None
    before = 0.0 if stage == "detect" else CALIBRATION_WEIGHTS["detect"]
    frac = min(1.0, max(0.0, done / total)) if total else 0.0
    return min(1.0, before + CALIBRATION_WEIGHTS[stage] * frac)


def run_intrinsics(video: str, board: str, out: str, *, name: str, medium: str | None,
                   fisheye: bool, max_rms_px: float, board_label: str,
                   progress: Progress | None = None) -> dict:
    """:func:`vision.calibration.calibrate_intrinsics` of a board video, as ``strokelab
    calibrate intrinsics`` runs it; the camera (pose zero) written to ``out`` (a
    calibration.toml, atomically). An RMS reprojection error over ``max_rms_px`` (px) is an
    error saying what to film again. Returns the result's summary (``rms_px``, ``fx``...,
    ``size``, ``coverage``, ``frames_examined``, ``frames_with_board``)."""
    from common.errors import StrokelabError
    from vision.calibration import calibrate_intrinsics, load_board
    from vision.camera import save_cameras

    b = load_board(Path(board))
    try:
        r = calibrate_intrinsics(Path(video), b, fisheye=fisheye, name=name, medium=medium,
                                 progress=progress)
    except StrokelabError as e:  # the server's paths out of the message
        raise StrokelabError(str(e).replace(str(video), "the board video")
                             .replace(str(board), board_label)) from None
    s = r.summary()
    if r.rms_px > max_rms_px:
        raise StrokelabError(
            f"the board's reprojection error is {r.rms_px:.2f} px (RMS over "
            f"{s['views_used']} views), over the {max_rms_px:g} px a usable calibration has "
            "(calibration.max_board_rms_px in web.yaml): film the board again, sharp (hold it "
            "still, good light), tilted and in every part of the image, and check that the "
            "board chosen is the one filmed")
    save_cameras(Path(out), [r.camera], comment=f"strokelab web: intrinsics of {name} from "
                                                f"a {b.describe().split(' (')[0]}")
    s.update(size=[int(v) for v in r.camera.size], coverage=r.coverage,
             frames_examined=r.frames_examined, frames_with_board=r.frames_with_board)
    return json_safe(s)
