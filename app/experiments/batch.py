"""``strokelab analyze --batch DIR``: every video of a folder analysed against the reference, on
the local process pool or on Ray (the sweeps' executors, :mod:`app.experiments.backends`).

Each video gets its own folder under ``out`` (named after the video) with the usual outputs;
``out/batch.csv`` holds one row a video (its status, the error when it failed, cycles, stroke
rate, the number of faults and the largest), rewritten as each analysis ends: an interrupted
batch keeps the finished rows and the same command analyses only the rest. A video that
cannot be analysed is a failed row with the reason; the others go on.
"""

from __future__ import annotations

import csv
import io
import queue
from pathlib import Path
from typing import Any

from common.errors import StrokelabError
from common.files import atomic_write_text
from common.progress import Progress, report

VIDEO_SUFFIXES = (".mp4", ".mov", ".avi", ".mkv", ".m4v", ".webm")
COLUMNS = ("video", "status", "error", "cycles", "stroke_rate_cpm", "faults", "top_fault",
           "report_html")


def analyze_one(video: str, style: str, out: str, options: dict[str, Any],
                progress: Progress | None = None) -> dict[str, Any]:
    """One video's analysis (:func:`app.pipeline.analyze.analyze`) and its batch row."""
    from app.pipeline.analyze import analyze

    rep = analyze(Path(video), style, Path(out), progress=progress, **options)
    top = rep.faults[0].text if rep.faults else ""
    return {"video": Path(video).name, "status": "ok", "error": "",
            "cycles": rep.metrics["cycles"], "stroke_rate_cpm": rep.metrics["stroke_rate_cpm"],
            "faults": len(rep.faults), "top_fault": top,
            "report_html": str(Path(out) / rep.outputs["report_html"])}


def videos_in(folder: Path) -> list[Path]:
    folder = Path(folder)
    if not folder.is_dir():
        raise StrokelabError(f"--batch {folder}: no such folder; give the folder of videos")
    found = sorted(p for p in folder.iterdir()
                   if p.is_file() and p.suffix.lower() in VIDEO_SUFFIXES)
    if not found:
        raise StrokelabError(f"--batch {folder}: no videos there (looked for "
                             f"{', '.join(VIDEO_SUFFIXES)})")
    return found


def _csv(rows: dict[str, dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for name in sorted(rows):
        w.writerow({c: "" if rows[name].get(c) is None else rows[name].get(c) for c in COLUMNS})
    return buf.getvalue()


def analyze_batch(folder: Path, style: str, out: Path, options: dict[str, Any],
                  backend: str = "local", workers: int | None = None,
                  address: str | None = None,
                  progress: Progress | None = None) -> list[dict[str, str]]:
    """Analyse every video of ``folder`` into ``out`` (see the module's docstring); returns the
    rows, in the videos' order. ``options`` are :func:`app.pipeline.analyze.analyze`'s keyword
    arguments (model, camera, ...). Reports stage ``"videos"``."""
    from app.experiments.backends import check_backend, make_executor, next_done

    check_backend(backend, workers, address)
    vids = videos_in(folder)
    stems = [v.stem for v in vids]
    twice = sorted({s for s in stems if stems.count(s) > 1})
    if twice:
        raise StrokelabError(f"--batch {folder}: {', '.join(twice)}: two videos of one name "
                             "(their outputs would share a folder); rename one")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / "batch.csv"
    rows: dict[str, dict] = {}
    if csv_path.exists():
        with open(csv_path, newline="") as f:
            r = csv.DictReader(f)
            if r.fieldnames != list(COLUMNS):
                raise StrokelabError(f"--out {out}: its batch.csv is not a strokelab batch's; "
                                     "give another folder")
            rows = {row["video"]: row for row in r if row["status"] == "ok"}
    todo = [v for v in vids if v.name not in rows]
    report(progress, "videos", len(vids) - len(todo), len(vids))
    if todo:
        done: queue.Queue = queue.Queue()
        ex = make_executor(backend, workers, address)
        try:
            jobs = [ex.submit(analyze_one, str(v), style, str(out / v.stem), options,
                              on_done=done.put) for v in todo]
            for _ in jobs:
                job = next_done(done)
                name = Path(job.args[0]).name
                if job.status == "done":
                    rows[name] = job.result
                else:
                    rows[name] = {"video": name, "status": job.status,
                                  "error": job.error or job.status}
                atomic_write_text(csv_path, _csv(rows))
                report(progress, "videos", len(rows), len(vids))
        finally:
            ex.shutdown(cancel=True)
    atomic_write_text(csv_path, _csv(rows))
    return [{c: str(rows[v.name].get(c, "")) for c in COLUMNS} for v in vids]
