"""``strokelab analyze``: a swimmer's footage against the reference, phase by phase
(:mod:`app.pipeline.analyze`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from app.cli.options import AddressOpt, BackendOpt, JsonOpt, WorkersOpt
from app.cli.output import emit, with_progress
from app.pipeline.analyze import SUMMARY_KEYS


def analyze(
    style: Annotated[str, typer.Option("--style", help="The stroke: a style name "
                                       "(sample_configs/styles/) or a style YAML file.")],
    out: Annotated[Path, typer.Option("--out", help="Folder for the report and videos.")],
    video: Annotated[Path | None, typer.Argument(
        help="The swimmer's video (or --batch DIR for a folder of them).")] = None,
    model: Annotated[Path | None, typer.Option(
        "--model", help="The ONNX pose model to track the video with.")] = None,
    tracks: Annotated[Path | None, typer.Option(
        "--tracks", help="Tracks already made from this video (strokelab track).")] = None,
    card: Annotated[Path | None, typer.Option(
        "--card", help="The pose model's card [default: the .yaml beside it].")] = None,
    camera: Annotated[Path | None, typer.Option(
        "--camera", help="The video's calibrated camera (calibration.toml) [default: none: "
                         "image-plane angles only].")] = None,
    camera_name: Annotated[str | None, typer.Option(
        "--camera-name", help="Which camera of the --camera file.")] = None,
    reference: Annotated[Path | None, typer.Option(
        "--reference", help="A reference Trajectory (.npz) [default: the style simulated at "
                            "the swimmer's own cycle].")] = None,
    height: Annotated[float | None, typer.Option(
        "--height", help="The athlete's height (m): the reference body is scaled to it "
                         "[default: the swimmer config's, 1.93].")] = None,
    no_videos: Annotated[bool, typer.Option(
        "--no-videos", help="Skip the reference, side-by-side and overlay videos.")] = False,
    batch: Annotated[Path | None, typer.Option(
        "--batch", help="Analyse every video of this folder instead, each into --out/<video "
                        "name>/, with --out/batch.csv; resumable.")] = None,
    backend: BackendOpt = "local",
    workers: WorkersOpt = None,
    address: AddressOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Compare a swimmer's footage with the reference, stroke phase by stroke phase."""
    from app.pipeline.analyze import analyze as run
    from common.errors import StrokelabError

    if (video is None) == (batch is None):
        raise StrokelabError("give the video, or --batch DIR for a folder of videos, one of "
                             "them")
    if batch is not None:
        if tracks is not None or reference is not None:
            raise StrokelabError("--tracks and --reference are one video's; leave them out "
                                 "with --batch")
        return _batch(batch, style, out, dict(
            model=model, camera=camera, camera_name=camera_name, height_m=height, card=card,
            videos=not no_videos), backend, workers, address, as_json)
    if (backend, workers, address) != ("local", None, None):
        raise StrokelabError("--backend, --workers and --address: only with --batch")

    rep = with_progress(f"analysing {video.name}", lambda progress: run(
        video, style, out, model=model, tracks=tracks, camera=camera,
        camera_name=camera_name, reference=reference, height_m=height, card=card,
        videos=not no_videos, progress=progress), quiet=as_json)
    s = {"style": rep.style, "frames": rep.metrics["frames"], "cycles": rep.metrics["cycles"],
         "stroke_rate_cpm": rep.metrics["stroke_rate_cpm"],
         "stroke_length_m": rep.metrics["stroke_length_m"], "faults": rep.fault_dicts(),
         "warnings": rep.warnings, "report_html": str(out / rep.outputs["report_html"]),
         "report_json": str(out / rep.outputs["report_json"])}
    emit(s, SUMMARY_KEYS, as_json, lambda s: _lines(s, rep))


def _lines(s, rep) -> str:
    length = (f", {s['stroke_length_m']:.2f} m per cycle" if s["stroke_length_m"] is not None
              else "")
    lines = [f"{s['style']}: {s['cycles']} cycles over {s['frames']} frames, "
             f"{s['stroke_rate_cpm']:.1f} cycles/min{length}"]
    if rep.faults:
        lines.append("faults, largest first:")
        lines += [f"  {f.rank}. {f.text} (frame {f.key_frame})" for f in rep.faults]
    else:
        lines.append("no fault beyond the tolerances")
    lines += [f"  warning: {w}" for w in s["warnings"]]
    lines.append(f"report: {s['report_html']}")
    return "\n".join(lines)


def _batch(folder, style, out, options, backend, workers, address, as_json) -> None:
    import json

    from app.experiments.batch import analyze_batch

    rows = with_progress(f"analysing {folder}", lambda progress: analyze_batch(
        folder, style, out, options, backend, workers, address, progress), quiet=as_json)
    if as_json:
        typer.echo(json.dumps({"batch_csv": str(out / "batch.csv"), "videos": rows}))
        return
    ok = sum(r["status"] == "ok" for r in rows)
    lines = [f"{ok} of {len(rows)} videos analysed; {out / 'batch.csv'}"]
    for r in rows:
        lines.append(f"  {r['video']}: " + (f"{r['faults']} faults" + (
            f", largest: {r['top_fault']}" if r["top_fault"] else "") if r["status"] == "ok"
            else f"{r['status']}: {r['error']}"))
    typer.echo("\n".join(lines))
