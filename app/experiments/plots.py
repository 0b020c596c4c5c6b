"""A sweep's figures (PNG, matplotlib's Agg canvas, no pyplot), its summary beside the
thesis' values, and one self-contained HTML page (the PNGs inline, no network)."""

from __future__ import annotations

import base64
import html
import io
import itertools
import json
import math
from pathlib import Path
from typing import Any

from common.files import atomic_path, atomic_write_text

# The thesis' findings (chapter 5), for the summary.
THESIS_CYCLE_S = {"butterfly": (1.45, 1.55), "front_crawl": (2.05, 2.15),
                  "backstroke": (1.95, 2.0)}  # figures 5.3-5.5: fastest to the goal, 9 voxels
THESIS_VOXELS = {"speed_plateau": 8, "realtime_max": 10}  # figures 5.1 and 5.2
PLATEAU_GAIN = 0.01  # the thesis' criterion: more voxels are not needed once speed gains < 1%

LABELS = {"voxels": "voxels per axis", "cycle": "cycle duration (s)",
          "breathing": "breathing pattern"}


def _f(r: dict[str, str], key: str) -> float | None:
    v = r.get(key, "")
    return float(v) if v not in ("", None) else None


def _x(kind: str, r: dict[str, str]):
    return r["value"] if kind == "breathing" else float(r["value"])


def summarize(spec, rows: list[dict[str, str]]) -> dict[str, Any]:
    """The sweep's answer: the fastest value to the goal (cycle, breathing), or where more
    voxels stop paying (voxels), with the thesis' value beside it, and the failed runs."""
    ok = [r for r in rows if r["status"] == "ok"]
    failed = {r["value"]: r["error"] for r in rows if r["status"] != "ok"}
    s: dict[str, Any] = {"sweep": spec.kind, "style": spec.style, "distance_m": spec.distance_m,
                         "runs": len(rows), "failed": failed}
    timed = [r for r in ok if _f(r, "time_to_goal_s") is not None]
    if spec.kind in ("cycle", "breathing"):
        if timed:
            best = min(timed, key=lambda r: _f(r, "time_to_goal_s"))
            s.update(best_value=_x(spec.kind, best), best_time_to_goal_s=_f(best, "time_to_goal_s"),
                     best_speed_mps=_f(best, "mean_speed_mps"))
        else:
            s.update(best_value=None, note="no run reached the goal")
        if spec.kind == "cycle":
            from sim.style import style_stroke

            s["thesis_best_cycle_s"] = THESIS_CYCLE_S.get(style_stroke(spec.style))
    else:
        pts = sorted((float(r["value"]), _f(r, "mean_speed_mps")) for r in ok
                     if _f(r, "mean_speed_mps") is not None)
        plateau = None
        for i, (n, _) in enumerate(pts):
            later = pts[i:]
            if all(b[1] <= a[1] * (1 + PLATEAU_GAIN) for a, b in itertools.pairwise(later)):
                plateau = int(n)
                break
        s.update(speed_plateau_voxels=plateau, thesis=THESIS_VOXELS,
                 steps_per_s={r["value"]: _f(r, "steps_per_s") for r in ok})
    return s


def _figure(kind: str, rows, ys: list[tuple[str, str]], title: str,
            band: tuple[float, float] | None = None, band_label: str = ""):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 3.6), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ok = [r for r in rows if r["status"] == "ok"]
    for key, label in ys:
        pts = [(_x(kind, r), _f(r, key)) for r in ok if _f(r, key) is not None]
        if kind == "breathing":
            ax.bar([p[0] for p in pts], [p[1] for p in pts], label=label, color="#2b7bb9")
            ax.tick_params(axis="x", labelrotation=30)
        else:
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
    bad = [r for r in rows if r["status"] != "ok"]
    if bad and kind != "breathing":
        for r in bad:
            ax.axvline(float(r["value"]), color="#c0392b", lw=0.8, ls=":")
        ax.plot([], [], color="#c0392b", ls=":", label="failed run")
    if band is not None:
        ax.axvspan(*band, color="#f1c40f", alpha=0.25, label=band_label)
    ax.set_xlabel(LABELS[kind])
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def png_bytes(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


def _save(png: bytes, path: Path) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_bytes(png)
    return path


def write_outputs(spec, rows: list[dict[str, str]], out: Path) -> tuple[list[Path], dict]:
    """The plots, ``summary.json`` and ``index.html`` of a finished sweep in ``out``."""
    out = Path(out)
    where = f"{spec.style}, {spec.distance_m:g} m"
    figs: list[tuple[str, Any]] = []
    if spec.kind == "voxels":
        figs.append(("speed.png", _figure("voxels", rows, [("mean_speed_mps", "mean speed (m/s)")],
                                          f"Speed against voxel resolution ({where})")))
        figs.append(("realtime.png", _figure("voxels", rows, [
            ("steps_per_s", "physics steps per second"),
        ], f"Simulation rate against voxel resolution ({where})")))
    else:
        from sim.style import style_stroke

        band = THESIS_CYCLE_S.get(style_stroke(spec.style)) if spec.kind == "cycle" else None
        figs.append(("time.png", _figure(spec.kind, rows, [("time_to_goal_s", "time to goal (s)")],
                                         f"Time to the goal ({where})", band,
                                         "the thesis' fastest cycles")))
        figs.append(("speed.png", _figure(spec.kind, rows, [("mean_speed_mps",
                                                             "mean speed (m/s)")],
                                          f"Mean speed ({where})")))
    pngs = [(name, png_bytes(fig)) for name, fig in figs]  # rendered once: file and page
    files = [_save(png, out / name) for name, png in pngs]
    summary = summarize(spec, rows)
    files.append(atomic_write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n"))
    files.append(atomic_write_text(out / "index.html", _page(spec, rows, summary, pngs)))
    return files, summary


def summary_line(summary: dict) -> str:
    """The summary in one or two sentences, as the CLI prints it."""
    k = summary["sweep"]
    fails = summary["failed"]
    tail = f"; {len(fails)} failed: " + ", ".join(f"{v} ({e})" for v, e in fails.items()) \
        if fails else ""
    if k == "voxels":
        p = summary["speed_plateau_voxels"]
        th = summary["thesis"]
        return (f"speed gains stay under 1% from {p} voxels per axis on" if p is not None
                else "no plateau in speed") + \
            f" (thesis: {th['speed_plateau']}; real time up to {th['realtime_max']})" + tail
    if summary.get("best_value") is None:
        return f"{summary.get('note')}" + tail
    line = (f"fastest to the goal: {k} {summary['best_value']} "
            f"({summary['best_time_to_goal_s']:.2f} s, {summary['best_speed_mps']:.2f} m/s)")
    th = summary.get("thesis_best_cycle_s")
    if k == "cycle":
        line += f" (thesis: {th[0]:g}-{th[1]:g} s)" if th else " (the thesis has no value for " \
                                                               "this style)"
    return line + tail


def _page(spec, rows, summary, pngs: list[tuple[str, bytes]]) -> str:
    imgs = []
    for name, png in pngs:
        b64 = base64.b64encode(png).decode()
        imgs.append(f'<figure><img alt="{html.escape(name)}" src="data:image/png;base64,{b64}">'
                    f"<figcaption>{html.escape(name)}</figcaption></figure>")
    cols = ("run", "value", "status", "time_to_goal_s", "mean_speed_mps", "stroke_rate_cpm",
            "cycles", "max_roll_deg", "steps_per_s", "error")

    def cell(c, v):
        if c not in ("value", "status", "error") and v not in ("", None):
            x = float(v)
            v = f"{x:.3g}" if math.isfinite(x) and abs(x) < 1000 else f"{x:.0f}"
        return f"<td>{html.escape(str(v))}</td>"

    body = "".join("<tr>" + "".join(cell(c, r.get(c, "")) for c in cols) + "</tr>" for r in rows)
    head = "".join(f"<th>{c}</th>" for c in cols)
    title = f"strokelab sweep: {LABELS[spec.kind]}, {spec.style}"
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
body {{ font: 15px/1.45 system-ui, sans-serif; margin: 1.5rem auto; max-width: 60rem;
  padding: 0 1rem; color: #1d2733; }}
figure {{ display: inline-block; margin: 0 1rem 1rem 0; }} img {{ max-width: 100%; }}
table {{ border-collapse: collapse; font-size: 13px; }}
td, th {{ border-bottom: 1px solid #dde3ea; padding: 3px 8px; text-align: right; }}
td:last-child {{ text-align: left; }}
.summary {{ background: #eef5fb; padding: 0.6rem 1rem; border-radius: 6px; }}
</style></head><body>
<h1>{html.escape(title)}</h1>
<p class="summary">{html.escape(summary_line(summary))}</p>
<p>{len(rows)} runs of {spec.distance_m:g} m; fluid {html.escape(str(spec.fluid_model or
    "default"))}; the other parameters at their defaults unless swept. The data:
<a href="results.csv">results.csv</a>.</p>
{''.join(imgs)}
<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>
</body></html>
"""
