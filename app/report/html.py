"""report.html: the comparison for the coach, one self-contained file that works offline.

Everything is inside the file: the CSS, the plots (inline SVG from :mod:`app.report.plots`), the
key frames and the videos (base64 data URIs; a video over ``max_video_mb`` is linked by its name
relative to the page instead, and the page says so). There is no JavaScript, and a
Content-Security-Policy forbids the page to load anything but data: URIs (and, for those large
videos, files beside it), so a browser with no network shows all of it. Text is escaped with
:func:`html.escape`; no template engine. docs/reports.md describes what the page shows and why.
"""

from __future__ import annotations

import base64
import math
import os
from html import escape
from pathlib import Path
from urllib.parse import quote

from app.report.frames import FrameTable
from app.report.plots import (
    BLUE,
    MAX_CYCLE_LINES,
    ORANGE,
    VERMILLION,
    angle_plots,
    rate_plot_svg,
)
from app.report.report import FORMAT, Fault, Report, ReportError
from app.report.tables import summary_table_html
from common.files import atomic_write_text

MAX_VIDEO_MB = 60.0
VIDEO_ROLES = {"side_by_side": "Side by side", "overlay": "Overlay: the reference as a ghost",
               "reference": "The reference"}
SIDES = {"l": "Left", "r": "Right"}

CSP = ("default-src 'none'; img-src data:; media-src data: 'self' file:; "
       "style-src 'unsafe-inline'")

CSS = f"""
:root {{ --ink:#111; --muted:#4a4a4a; --line:#c9c9c9; --bg:#fff; --panel:#f5f5f3;
  --blue:{BLUE}; --verm:{VERMILLION}; --orange:{ORANGE}; --warn-bg:#fff1c2; --warn:#7a4b00; }}
* {{ box-sizing:border-box; }}
html {{ font-size:18px; -webkit-text-size-adjust:100%; }}
body {{ margin:0; color:var(--ink); background:var(--bg); line-height:1.45;
  font-family:system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",Helvetica,Arial,sans-serif; }}
header {{ background:#0b2a4a; color:#fff; padding:1rem 1.2rem .8rem; }}
header h1 {{ margin:0; font-size:1.55rem; line-height:1.2; }}
header p {{ margin:.25rem 0 0; color:#dbe6f2; font-size:.9rem; overflow-wrap:anywhere; }}
nav {{ position:sticky; top:0; z-index:10; background:#fff; border-bottom:2px solid var(--line);
  padding:.35rem .8rem; display:flex; flex-wrap:wrap; gap:.2rem .4rem; }}
nav a {{ color:#0b2a4a; font-weight:600; text-decoration:none; padding:.35rem .6rem;
  border-radius:.4rem; font-size:.95rem; }}
nav a:hover, nav a:focus {{ background:#e6eef7; }}
main {{ max-width:1180px; margin:0 auto; padding:0 1rem 2rem; }}
section {{ margin-top:1.6rem; scroll-margin-top:3.4rem; }}
h2 {{ font-size:1.3rem; margin:0 0 .6rem; border-bottom:3px solid var(--ink);
  padding-bottom:.2rem; }}
h3 {{ font-size:1.05rem; margin:0 0 .3rem; }}
p.note {{ color:var(--muted); font-size:.9rem; margin:.3rem 0; }}
.warnings {{ background:var(--warn-bg); border-left:.45rem solid #b86e00; padding:.7rem 1rem;
  border-radius:.3rem; margin-top:1rem; }}
.warnings h2 {{ border:0; margin:0 0 .3rem; font-size:1.1rem; color:var(--warn); }}
.warnings ul {{ margin:0; padding-left:1.2rem; }}
.warnings li {{ margin:.2rem 0; font-weight:600; }}
.cards {{ display:grid; grid-template-columns:repeat(auto-fill,minmax(10.5rem,1fr)); gap:.6rem; }}
.card {{ background:var(--panel); border:1px solid var(--line); border-radius:.5rem;
  padding:.55rem .75rem; }}
.card .k {{ font-size:.8rem; text-transform:uppercase; letter-spacing:.04em; color:var(--muted); }}
.card .v {{ font-size:1.35rem; font-weight:700; line-height:1.25; }}
.card .v.small {{ font-size:1rem; font-weight:600; }}
.card .s {{ font-size:.85rem; color:var(--muted); }}
.fault {{ border:2px solid var(--ink); border-radius:.6rem; padding:.8rem 1rem; margin:0 0 1rem;
  break-inside:avoid; }}
.fault .head {{ display:flex; gap:.8rem; align-items:flex-start; }}
.rank {{ flex:none; width:2.2rem; height:2.2rem; border-radius:50%; background:var(--verm);
  color:#fff; font-weight:800; display:flex; align-items:center; justify-content:center;
  font-size:1.1rem; }}
.fault .text {{ font-size:1.15rem; font-weight:700; margin:0; }}
.fault .facts {{ margin:.25rem 0 0; color:var(--muted); font-size:.92rem; }}
.fault .facts a {{ color:#0b2a4a; }}
.frames {{ display:grid; grid-template-columns:1fr 1fr; gap:.6rem; margin-top:.7rem; }}
.frames figure {{ margin:0; }}
.frames img {{ width:100%; height:auto; display:block; border:1px solid var(--line);
  border-radius:.3rem; background:#ddd; }}
figcaption {{ font-size:.85rem; color:var(--muted); margin-top:.2rem; }}
.noframe {{ border:1px dashed var(--line); border-radius:.3rem; padding:1.5rem .8rem;
  color:var(--muted); text-align:center; font-size:.9rem; }}
.legend {{ display:flex; flex-wrap:wrap; gap:.4rem 1.2rem; font-size:.9rem; margin:.2rem 0 .8rem; }}
.legend span {{ display:inline-flex; align-items:center; gap:.4rem; }}
.sw {{ display:inline-block; width:1.8rem; height:.8rem; border-radius:.15rem; }}
.plots {{ display:grid; grid-template-columns:repeat(auto-fill,minmax(25rem,1fr)); gap:.8rem; }}
.plotbox {{ margin:0; border:1px solid var(--line); border-radius:.5rem; padding:.3rem .3rem .1rem;
  background:#fff; break-inside:avoid; scroll-margin-top:3.4rem; }}
.plotbox.rate {{ max-width:34rem; }}
.plotbox.na {{ background:var(--panel); padding:.8rem 1rem; }}
.plotbox.na p {{ margin:.2rem 0; }}
.na-tag {{ display:inline-block; font-weight:700; color:var(--warn); background:var(--warn-bg);
  border:1px solid #b86e00; border-radius:.3rem; padding:.05rem .4rem; font-size:.85rem; }}
svg.plot {{ width:100%; height:auto; display:block; }}
.table-wrap {{ overflow-x:auto; -webkit-overflow-scrolling:touch; }}
table.phases {{ border-collapse:collapse; width:100%; font-size:.88rem; }}
table.phases th, table.phases td {{ border:1px solid var(--line); padding:.3rem .4rem;
  text-align:center; vertical-align:middle; }}
table.phases thead th {{ background:#0b2a4a; color:#fff; font-weight:700; }}
table.phases tbody th {{ text-align:left; white-space:nowrap; background:var(--panel); }}
table.phases tbody th a {{ color:var(--ink); }}
table.phases .tol {{ color:var(--muted); font-weight:400; font-size:.8rem; }}
table.phases td span {{ display:block; }}
table.phases .diff {{ font-size:1.05rem; font-weight:700; }}
table.phases .pair, table.phases .cyc {{ font-size:.75rem; color:var(--muted); }}
table.phases td.some {{ background:#fff6e0; }}
table.phases td.fault {{ background:#ffd9c2; outline:3px solid var(--verm); outline-offset:-3px; }}
table.phases td.fault .diff {{ color:#8a2a00; }}
.mark {{ display:inline-block !important; background:var(--verm); color:#fff; font-weight:800;
  border-radius:50%; width:1.2rem; height:1.2rem; line-height:1.2rem; font-size:.8rem;
  text-align:center; vertical-align:middle; }}
table.phases tr.unmeasurable td {{ font-style:italic; color:var(--warn);
  background:var(--warn-bg); }}
.videos {{ display:grid; grid-template-columns:repeat(auto-fill,minmax(26rem,1fr)); gap:1rem; }}
video {{ width:100%; background:#000; border-radius:.3rem; }}
dl.inputs {{ display:grid; grid-template-columns:max-content 1fr; gap:.2rem .9rem;
  font-size:.88rem; margin:0; }}
dl.inputs dt {{ font-weight:700; }}
dl.inputs dd {{ margin:0; overflow-wrap:anywhere; }}
code {{ font-size:.85em; }}
footer {{ max-width:1180px; margin:0 auto; padding:1rem; color:var(--muted); font-size:.8rem; }}
@media (max-width:700px) {{ html {{ font-size:16px; }} .frames {{ grid-template-columns:1fr; }}
  .plots, .videos {{ grid-template-columns:1fr; }} }}
@media print {{ nav {{ display:none; }} section {{ break-inside:auto; }} }}
"""


def angle_label(name: str) -> str:
    """``l_elbow`` -> "Left elbow", ``trunk`` -> "Trunk"."""
    side, _, rest = name.partition("_")
    if side in SIDES and rest:
        return f"{SIDES[side]} {rest.replace('_', ' ')}"
    return name.replace("_", " ").capitalize()


def style_label(style: str) -> str:
    return style.replace("_", " ").capitalize()


def _fmt(x, digits: int = 1, unit: str = "") -> str | None:
    if x is None or isinstance(x, bool):
        return None
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return None if not math.isfinite(v) else f"{v:.{digits}f}{unit}"


def _mime(data: bytes) -> str:
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return "image/png"
    if data[:4] == b"RIFF" and data[8:12] == b"WEBP":
        return "image/webp"
    return "image/jpeg"


def _data_uri(data: bytes, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"


def _calibrated(report: Report) -> bool | None:
    cam = report.inputs.get("camera")
    if isinstance(cam, dict) and "calibrated" in cam:
        return bool(cam["calibrated"])
    return None


def _file_name(entry) -> str | None:
    if isinstance(entry, dict):
        p = entry.get("path") or entry.get("name")
        return Path(str(p)).name if p else None
    if isinstance(entry, str) and entry:
        return Path(entry).name
    return None


def _summary(report: Report) -> str:
    m = report.metrics
    calibrated = _calibrated(report)
    rates = [c.rate_cpm for c in report.cycles]
    cards: list[tuple[str, str, str, bool]] = []  # key, value, subtext, small value
    cards.append(("Style", style_label(report.style), "", True))
    n = m.get("cycles", len(report.cycles))
    cards.append(("Cycles analysed", str(n), "complete cycles in view", False))
    rate = _fmt(m.get("stroke_rate_cpm"), 1)
    sub = ""
    if len(rates) >= 2:
        sub = f"range {min(rates):.1f}–{max(rates):.1f}"
    sub = "cycles per minute" + (f" · {sub}" if sub else "")
    cards.append(("Stroke rate", f"{rate} /min" if rate else "not measured", sub, not rate))
    length = _fmt(m.get("stroke_length_m"), 2)
    if length:
        cards.append(("Stroke length", f"{length} m", "per cycle", False))
    else:
        why = "no calibrated camera" if calibrated is not True else "not enough track"
        cards.append(("Stroke length", "not measured", why, True))
    speed = _fmt(m.get("speed_mps"), 2)
    if speed:
        cv = _fmt(100 * m["speed_cv"], 0) if _fmt(m.get("speed_cv")) else None
        cards.append(("Speed", f"{speed} m/s",
                      f"varies {cv}% within a cycle" if cv else "", False))
    elif "speed_mps" in m:
        cards.append(("Speed", "not measured",
                      "no calibrated camera" if calibrated is not True else "", True))
    kicks = _fmt(m.get("kicks_per_cycle"), 1)
    if kicks:
        cards.append(("Kicks per cycle", kicks, "", False))
    breaths = m.get("breaths")
    if isinstance(breaths, (int, float)) and not isinstance(breaths, bool):
        cards.append(("Breaths", f"{breaths:g}", "", False))
    elif isinstance(breaths, dict) and breaths:
        cards.append(("Breaths", ", ".join(f"{escape(str(k))} {v}" for k, v in breaths.items()),
                      "", True))
    elif "breaths" in m:
        cards.append(("Breaths", "not measured", "breathing is not detected yet", True))
    cards += _symmetry_card(m)
    dur = _fmt(m.get("duration_s"), 1)
    fps = _fmt(m.get("fps"), 0)
    frames = m.get("frames")
    if dur:
        cards.append(("Clip", f"{dur} s",
                      " · ".join(x for x in (f"{frames} frames" if frames else "",
                                             f"{fps} fps" if fps else "") if x), False))
    nf = len(report.faults)
    cards.append(("Faults", str(nf), "beyond tolerance in ≥ half the cycles" if nf else
                  "none beyond tolerance", False))
    return cards_html(cards)


def _symmetry_card(m: dict) -> list[tuple[str, str, str, bool]]:
    """Left/right: the phase whose share of the cycle differs most between the arms
    (``metrics.symmetry``), or why it is not measured."""
    sym = m.get("symmetry")
    if "symmetry" not in m:
        return []
    pairs = [(abs(v["left_pct"] - v["right_pct"]), k, v) for k, v in (sym or {}).items()
             if v.get("left_pct") is not None and v.get("right_pct") is not None]
    if not pairs:
        return [("Left / right", "not measured", "needs each arm's phases from its own "
                 "events (alternating arms, both in view)", True)]
    _, phase, v = max(pairs, key=lambda p: p[0])
    return [("Left / right", f"{v['left_pct']:.0f} / {v['right_pct']:.0f} %",
             f"of the cycle in the {escape(phase)}, where the arms differ most", True)]


def cards_html(cards: list[tuple[str, str, str, bool]]) -> str:
    """The summary cards: (label, value, note, small value) each, escaped."""
    out = ['<div class="cards">']
    for k, v, s, small in cards:
        out.append(f'<div class="card"><div class="k">{escape(k)}</div>'
                   f'<div class="v{" small" if small else ""}">{escape(v)}</div>'
                   + (f'<div class="s">{escape(s)}</div>' if s else "") + "</div>")
    out.append("</div>")
    return "".join(out)


def _warnings(report: Report) -> str:
    if not report.warnings:
        return ""
    items = "".join(f"<li>{escape(w)}</li>" for w in report.warnings)
    return (f'<section class="warnings" role="alert" id="warnings"><h2>⚠ Read first: '
            f'{len(report.warnings)} warning{"s" if len(report.warnings) != 1 else ""}</h2>'
            f"<ul>{items}</ul></section>")


def _fault(f: Fault, key_frames: dict[int, tuple[bytes, bytes]]) -> str:
    facts = (f"{escape(f.phase)} · observed {f.observed_deg:.0f}° · reference "
             f"{f.reference_deg:.0f}° · difference {f.diff_deg:+.0f}° (tolerance "
             f"±{f.tolerance_deg:.0f}°) · {f.cycles_flagged} of {f.cycles} cycles · "
             f'<a href="#angle-{escape(f.joint)}">see the plot</a>')
    pair = key_frames.get(f.key_frame)
    when = f"frame {f.key_frame}, {f.key_time_s:.2f} s"
    if pair is not None:
        obs, ref = pair
        frames = (
            f'<div class="frames"><figure><img alt="the swimmer at {escape(when)}" '
            f'src="{_data_uri(obs, _mime(obs))}"><figcaption>Swimmer · {escape(when)}'
            f'</figcaption></figure><figure><img alt="the reference at the matched moment" '
            f'src="{_data_uri(ref, _mime(ref))}"><figcaption>Reference · the same moment of '
            f"the stroke</figcaption></figure></div>")
    else:
        frames = f'<div class="noframe">No key frame image for {escape(when)}.</div>'
    return (f'<article class="fault" id="fault-{f.rank}"><div class="head">'
            f'<div class="rank" aria-label="rank {f.rank}">{f.rank}</div><div>'
            f'<p class="text">{escape(f.text)}</p><p class="facts">{facts}</p></div></div>'
            f"{frames}</article>")


def _faults(report: Report, key_frames: dict[int, tuple[bytes, bytes]]) -> str:
    if not report.faults:
        return ('<p class="text">No fault: every measurable angle stays within its tolerance '
                "of the reference in most cycles.</p>")
    return "".join(_fault(f, key_frames) for f in report.faults)


def _legend() -> str:
    return (
        '<div class="legend" aria-label="legend">'
        f'<span><i class="sw" style="background:{BLUE};height:.3rem"></i>swimmer: mean of the '
        "cycles</span>"
        f'<span><i class="sw" style="background:{BLUE};opacity:.45;height:.12rem"></i>each '
        "cycle</span>"
        f'<span><i class="sw" style="background:linear-gradient({ORANGE}55,{ORANGE}55);'
        f'border-top:3px dashed {VERMILLION}"></i>reference, with its tolerance</span>'
        '<span><i class="sw" style="background:#e9e9e9;border:1px solid #9a9a9a"></i>'
        "phases (“!”: a fault)</span></div>")


def _angles(report: Report, plots: dict[str, str | None]) -> str:
    out = [_legend(), '<div class="plots">']
    for name, info in report.angles.items():
        label = escape(angle_label(name))
        if not info.measurable:
            tilt = ("" if info.plane_tilt_deg is None else
                    f"Its plane is {info.plane_tilt_deg:.0f}° from the image plane: "
                    "this camera sees it too obliquely to measure it. ")
            out.append(f'<div class="plotbox na" id="angle-{escape(name)}"><h3>{label}</h3>'
                       '<p><span class="na-tag">not measurable from this view</span></p>'
                       f'<p class="note">{escape(tilt)}It is not judged; film from the side '
                       "to measure it.</p></div>")
        elif plots.get(name) is None:
            out.append(f'<div class="plotbox na" id="angle-{escape(name)}"><h3>{label}</h3>'
                       '<p class="note">No samples of this angle in any complete cycle '
                       "(its keypoints were not seen).</p></div>")
        else:
            out.append(f'<figure class="plotbox" id="angle-{escape(name)}" '
                       f'aria-label="{label} against cycle percent">{plots[name]}</figure>')
    out.append("</div>")
    return "".join(out)


def _video(role: str, path: Path, out_dir: Path, max_mb: float) -> str:
    title = escape(VIDEO_ROLES.get(role, role.replace("_", " ").capitalize()))
    path = Path(path)
    rel = Path(os.path.relpath(path.resolve(), Path(out_dir).resolve())).as_posix()
    if not path.is_file():
        return (f'<div><h3>{title}</h3><p class="note">The video {escape(rel)} was not '
                "found when this report was written.</p></div>")
    mb = path.stat().st_size / 1e6
    if mb > max_mb:
        return (f'<div><h3>{title}</h3><video controls preload="metadata" '
                f'src="{escape(quote(rel))}"></video><p class="note">{mb:.0f} MB is too large to '
                f'embed (limit {max_mb:.0f} MB): it plays from <a href="{escape(quote(rel))}">'
                f"{escape(rel)}</a> beside this file; keep them together.</p></div>")
    uri = _data_uri(path.read_bytes(), "video/mp4")
    return (f'<div><h3>{title}</h3><video controls preload="metadata" playsinline '
            f'src="{uri}"></video></div>')


def _videos(videos: dict[str, Path], out_dir: Path, max_mb: float) -> str:
    order = [r for r in VIDEO_ROLES if r in videos] + [r for r in videos if r not in VIDEO_ROLES]
    return ('<div class="videos">' + "".join(_video(r, videos[r], out_dir, max_mb)
                                             for r in order) + "</div>")


def _inputs(report: Report) -> str:
    rows = []
    for key, v in report.inputs.items():
        if isinstance(v, dict):
            parts = []
            name = _file_name(v)
            if name:
                parts.append(f"<code>{escape(name)}</code>")
            for k, x in v.items():
                if k in ("path", "name"):
                    continue
                if k == "sha256" and isinstance(x, str):
                    parts.append(f"sha256 <code>{escape(x[:12])}…</code>")
                elif x is not None:
                    parts.append(f"{escape(str(k))}: {escape(str(x))}")
            text = " · ".join(parts) or "–"
        else:
            text = "–" if v is None else escape(str(v))
        rows.append(f"<dt>{escape(str(key))}</dt><dd>{text}</dd>")
    if report.outputs:
        links = " · ".join(f'<a href="{escape(quote(str(p)))}">{escape(str(p))}</a>'
                           for p in report.outputs.values())
        rows.append(f"<dt>files</dt><dd>{links}</dd>")
    return f'<dl class="inputs">{"".join(rows)}</dl>'


def _cycle_event_words(report: Report) -> str:
    """The event the cycles start at, in words (``report.metrics["cycle_event"]``)."""
    from app.analysis.events import event_words

    name = report.metrics.get("cycle_event")
    try:
        return event_words(name) if name else "cycle start"
    except ValueError:
        return "cycle start"


def render_html(report: Report, frames: FrameTable, out_dir: Path, *,
                key_frames: dict[int, tuple[bytes, bytes]] | None = None,
                videos: dict[str, Path] | None = None,
                max_video_mb: float = MAX_VIDEO_MB) -> str:
    """The page as a string (see :func:`write_html`)."""
    key_frames = key_frames or {}
    videos = videos or {}
    labels = {name: angle_label(name) for name in report.angles}
    plots = angle_plots(report, frames, labels)
    video_name = _file_name(report.inputs.get("video")) or ""
    title = f"{style_label(report.style)}" + (f" · {video_name}" if video_name else "")
    nav = [("summary", "Summary"), ("faults", "Faults"), ("angles", "Angles"),
           ("rate", "Stroke rate"), ("table", "Per phase")]
    if videos:
        nav.append(("videos", "Videos"))
    nav.append(("inputs", "Inputs"))
    n_meas = sum(1 for a in report.angles.values() if a.measurable)
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f'<meta http-equiv="Content-Security-Policy" content="{CSP}">',
        '<link rel="icon" href="data:,">',
        f"<title>strokelab · {escape(title)}</title><style>{CSS}</style></head><body>",
        f"<header><h1>Stroke comparison: {escape(style_label(report.style))}</h1>"
        f"<p>{escape(video_name or 'observed swimmer')} against the reference swimmer, phase "
        f"by phase · {len(report.cycles)} cycles · {n_meas} of {len(report.angles)} angles "
        "measurable from this view</p></header>",
        "<nav>" + "".join(f'<a href="#{k}">{v}</a>' for k, v in nav) + "</nav>",
        "<main>", _warnings(report),
        f'<section id="summary"><h2>Summary</h2>{_summary(report)}</section>',
        f'<section id="faults"><h2>Faults, largest first</h2>{_faults(report, key_frames)}'
        "</section>",
        '<section id="angles"><h2>Angles through the cycle</h2><p class="note">Each angle '
        "against the time through the stroke cycle (0–100 %, from one "
        f"{escape(_cycle_event_words(report))} to the next), "
        f"every cycle overlaid (up to {MAX_CYCLE_LINES}); the band around the reference is the "
        "tolerance. Arm angles of the right side carry the right arm's phases. An arm that "
        "turns the full circle leaves the plot at one edge and comes back at the other.</p>"
        + _angles(report, plots) + "</section>",
        f'<section id="rate"><h2>Stroke rate</h2><figure class="plotbox rate">'
        f"{rate_plot_svg(report.cycles)}</figure></section>",
        '<section id="table"><h2>Per phase</h2><p class="note">Each cell: the swimmer\'s mean '
        "difference from the reference over the cycles (+ means a larger angle), the two means, "
        "and in how many cycles it was beyond the tolerance. <span class=\"mark\">!</span> marks "
        "a ranked fault.</p>" + summary_table_html(report, labels) + "</section>",
    ]
    if videos:
        parts.append(f'<section id="videos"><h2>Videos</h2>'
                     f"{_videos(videos, out_dir, max_video_mb)}</section>")
    parts += [f'<section id="inputs"><h2>Inputs</h2>{_inputs(report)}</section>', "</main>",
              f"<footer>strokelab · {escape(FORMAT)} · works offline: everything is in this "
              "file</footer></body></html>"]
    return "\n".join(parts)


def write_html(report: Report, frames: FrameTable, out_dir: Path, *,
               key_frames: dict[int, tuple[bytes, bytes]] | None = None,
               videos: dict[str, Path] | None = None,
               max_video_mb: float = MAX_VIDEO_MB) -> Path:
    """Write ``out_dir/report.html`` atomically and return its path.

    ``key_frames`` maps an observed frame number (a fault's ``key_frame``) to two encoded
    images (JPEG or PNG bytes), the swimmer and the reference at that moment; ``videos`` maps
    the roles ``side_by_side``, ``overlay``, ``reference`` to MP4 files, embedded up to
    ``max_video_mb`` each and linked by their name relative to ``out_dir`` beyond it."""
    out_dir = Path(out_dir)
    text = render_html(report, frames, out_dir, key_frames=key_frames, videos=videos,
                       max_video_mb=max_video_mb)
    return write_page(out_dir / "report.html", text)


def write_page(path: Path, text: str) -> Path:
    """Write a page atomically; a failure is a ReportError naming the file."""
    try:
        return atomic_write_text(path, text)
    except OSError as e:
        raise ReportError(f"cannot write {path}: {e.strerror or e}") from None
