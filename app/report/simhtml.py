"""sim_report.html: the reference swimmer alone, for teaching (``strokelab report``).

The same look and the same offline rules as report.html (:mod:`app.report.html`: its CSS,
Content-Security-Policy, video embedding; :mod:`app.report.plots`: its matplotlib style, SVG
clean-up, phase bands and the stroke-rate plot): no JavaScript, plots as inline SVG, images and
the video as data: URIs. What it shows is in docs/reports.md, "Simulation-only report".
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from html import escape
from pathlib import Path

import matplotlib
import matplotlib.ticker
import numpy as np
from matplotlib.figure import Figure

from app.report import html as page
from app.report.plots import (
    BLUE,
    GREY_BAND,
    GRID,
    INK,
    RC,
    VERMILLION,
    _band_label,
    _on_grid,
    _svg,
    phase_bands,
    rate_plot_svg,
)
from app.report.report import CycleRow

SIDE_STYLE = {"l": (BLUE, "-"), "r": (VERMILLION, (0, (5, 2)))}
CAMERA_TITLES = {"side_window": "Side window (under water, 0.7 m deep)",
                 "deck": "Pool deck (above the water, 3 m up)"}
EXTRA_CSS = """
.frames.phases4 { grid-template-columns:repeat(auto-fill,minmax(13rem,1fr)); }
.cam { margin:0 0 1.2rem; }
"""


def _deg(y, _p=None) -> str:
    return f"{round(y) + 0:d}°".replace("-", "−")


def _title(fig: Figure, text: str) -> None:
    fig.text(0.015, 0.975, text, ha="left", va="top", fontsize=12, fontweight="bold",
             color=INK)


def _bands(ax, bands, pct_pt: float) -> None:
    for k, b in enumerate(bands):
        if k % 2 == 0:
            ax.axvspan(b.start, b.end, color=GREY_BAND, lw=0, zorder=0)
        if b.start > 0:
            ax.axvline(b.start, color="#9a9a9a", lw=0.6, zorder=0.5)
        label = _band_label(b.phase, False, b.end - b.start, pct_pt)
        if label:
            ax.text((b.start + b.end) / 2, 1.02, label[0], transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=label[1], color=INK, clip_on=False)


def _percent_axis(ax) -> None:
    ax.set_xlim(0, 100)
    ax.set_xticks(np.arange(0, 101, 20))
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _p: f"{x:.0f}%"))
    ax.set_xlabel("through the cycle", labelpad=1)
    ax.grid(axis="y", color="#c8c8c8", lw=0.5, zorder=0.4)
    ax.set_axisbelow(True)


def cycle_plot_svg(slug: str, title: str, sides: dict[str, list[tuple[np.ndarray, np.ndarray]]],
                   bands, unit: str = "deg", figsize=(4.8, 2.7)) -> str:
    """Values against cycle percent: per side ("l" blue solid, "r" vermillion dashed; "" one
    series in blue) each cycle a thin line and the mean over cycles bold; phase bands named at
    the top."""
    with matplotlib.rc_context(RC | {"svg.hashsalt": slug}):
        fig = Figure(figsize=figsize)
        ax = fig.add_axes((0.135, 0.17, 0.82, 0.63))
        _title(fig, title)
        _bands(ax, bands, 0.82 * figsize[0] * 72.0 / 100.0)
        for side, cycles in sides.items():
            colour, ls = SIDE_STYLE.get(side, (BLUE, "-"))
            for p, y in cycles:
                ax.plot(p, y, color=colour, lw=0.6, alpha=0.35, ls="-", zorder=2)
            mean = np.full(len(GRID), np.nan)
            if cycles:
                with warnings.catch_warnings():  # a grid point no cycle reaches stays NaN
                    warnings.simplefilter("ignore", RuntimeWarning)
                    mean = np.nanmean(np.vstack([_on_grid(p, y) for p, y in cycles]), axis=0)
            ax.plot(GRID, mean, color=colour, lw=2.4, ls=ls, zorder=3)
        _percent_axis(ax)
        ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(5, steps=[1, 2, 2.5, 5, 10]))
        if unit == "deg":
            ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(_deg))
        else:
            ax.set_ylabel(unit)
        return _svg(fig, f"s-{slug}-")


def time_plot_svg(slug: str, title: str, t: np.ndarray,
                  lines: Sequence[tuple[np.ndarray, str, object, float]], steady: tuple[float,
                                                                                        float],
                  ylabel: str, mean: float | None = None, figsize=(9.6, 2.6)) -> str:
    """Values against time (s): ``lines`` of (values, colour, line style, width); the start
    from rest (before ``steady[0]``) in a grey band, ``mean`` as a dashed line over the
    steady part."""
    with matplotlib.rc_context(RC | {"svg.hashsalt": slug}):
        fig = Figure(figsize=figsize)
        ax = fig.add_axes((0.07, 0.19, 0.91, 0.66))
        _title(fig, title)
        ax.axvspan(t[0], steady[0], color=GREY_BAND, lw=0, zorder=0)
        ax.text(0.5 * (t[0] + steady[0]), 1.02, "start", transform=ax.get_xaxis_transform(),
                ha="center", va="bottom", fontsize=9, color=INK)
        for y, colour, ls, lw in lines:
            ax.plot(t, y, color=colour, ls=ls, lw=lw, zorder=2)
        if mean is not None:
            ax.hlines(mean, steady[0], steady[1], color=INK, lw=1.4, ls=(0, (5, 2)), zorder=3)
        ax.set_xlim(t[0], t[-1])
        ax.set_xlabel("time (s)", labelpad=1)
        if ylabel == "deg":
            ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(_deg))
        else:
            ax.set_ylabel(ylabel)
        ax.grid(axis="y", color="#c8c8c8", lw=0.5, zorder=0)
        ax.set_axisbelow(True)
        return _svg(fig, f"s-{slug}-")


def _per_cycle(series, arm: str, values: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """The steady cycles of ``arm``: (cycle percent, values) each."""
    cut = series.cuts[arm]
    t = series.t
    out = []
    for c in range(series.steady_from[arm], cut.count):
        a, b = cut.starts[c, 0], cut.ends[c]
        m = (t >= a) & (t < b)
        if m.sum() >= 2:
            out.append(((t[m] - a) / (b - a) * 100.0, values[m]))
    return out


def _left_bands(series, names: Sequence[str]):
    cut = series.cuts["l"]
    cyc, ph, _ = cut.label(series.t)
    pct = np.full(len(series.t), np.nan)
    ok = cyc >= series.steady_from["l"]
    starts, ends = cut.starts[cyc[ok], 0], cut.ends[cyc[ok]]
    pct[ok] = (series.t[ok] - starts) / (ends - starts) * 100.0
    labels = [names[k] if good else "" for k, good in zip(ph, ok, strict=True)]
    return phase_bands(labels, pct)


def _cards(rep) -> str:
    rates = [c.rate_cpm for c in rep.cycles]
    lengths = [c.length_m for c in rep.cycles]
    cv = rep.speed_cv
    sh, pe = rep.roll["shoulder"], rep.roll["pelvis"]
    cards = [
        ("Style", page.style_label(rep.style), rep.orientation, True),
        ("Speed", f"{rep.mean_speed_mps:.2f} m/s",
         f"varies {100 * cv:.0f}% within a cycle · {rep.min_speed_mps:.2f}–"
         f"{rep.max_speed_mps:.2f}", False),
        ("Stroke rate", f"{rep.stroke_rate_cpm:.1f} /min",
         f"cycles per minute · range {min(rates):.1f}–{max(rates):.1f}", False),
        ("Stroke length", f"{rep.stroke_length_m:.2f} m",
         f"per cycle · range {min(lengths):.2f}–{max(lengths):.2f}", False),
        ("Cycle", f"{rep.period_s:.2f} s", f"simulated at {rep.cycle_s:.2f} s", False),
        ("Shoulder roll", f"{sh['max_deg']:.0f}°",
         f"left up {sh['left_deg']:.0f}° · right up {sh['right_deg']:.0f}°", False),
        ("Pelvis roll", f"{pe['max_deg']:.0f}°",
         f"left up {pe['left_deg']:.0f}° · right up {pe['right_deg']:.0f}°", False),
    ]
    if rep.kicks_per_cycle is not None:
        cards.append(("Kicks per cycle", f"{rep.kicks_per_cycle:.1f}", "both legs", False))
    cards.append(("Swim", f"{rep.distance_m:.1f} m", f"in {rep.duration_s:.1f} s · "
                  f"{rep.steady['cycles']} steady cycles", False))
    if rep.breathing:
        cards.append(("Breathing", rep.breathing.replace("_", " "), "", True))
    return page.cards_html(cards)


def _legend_sides() -> str:
    return ('<div class="legend" aria-label="legend">'
            f'<span><i class="sw" style="background:{BLUE};height:.3rem"></i>left: mean of '
            "the cycles</span>"
            f'<span><i class="sw" style="border-top:3px dashed {VERMILLION}"></i>right: mean '
            "of the cycles</span>"
            f'<span><i class="sw" style="background:{BLUE};opacity:.45;height:.12rem"></i>each '
            "cycle</span>"
            '<span><i class="sw" style="background:#e9e9e9;border:1px solid #9a9a9a"></i>'
            "phases</span></div>")


def joint_label(side: str, dof: str, labels: dict[str, str]) -> str:
    return f"{page.SIDES[side]} {labels[dof].lower()}"


def _table(rep, main: Sequence[tuple[str, str]]) -> str:
    cells = {(r.joint, r.phase): r for r in rep.table}
    head = "".join(f"<th>{escape(p)}</th>" for p in rep.phases)
    rows = []
    labels = dict(main)
    for dof, _ in main:
        for side in "lr":
            joint = f"{side}_{dof}"
            if not any((joint, p) in cells for p in rep.phases):
                continue
            tds = []
            for p in rep.phases:
                r = cells.get((joint, p))
                if r is None:
                    tds.append("<td>–</td>")
                    continue
                tds.append(f'<td><span class="diff">{_deg(r.mean_deg)}</span>'
                           f'<span class="pair">{_deg(r.min_deg)} to {_deg(r.max_deg)}</span>'
                           f'<span class="cyc">± {r.sd_deg:.1f}° across {r.cycles}</span></td>')
            arm = next((cells[(joint, p)].arm for p in rep.phases if (joint, p) in cells), "l")
            phases = "" if side == "l" or arm == "r" else \
                ' <span class="tol">(left arm\'s phases)</span>'
            rows.append(f'<tr><th><a href="#joint-{escape(dof)}">'
                        f"{escape(joint_label(side, dof, labels))}</a>{phases}</th>"
                        + "".join(tds) + "</tr>")
    return ('<div class="table-wrap"><table class="phases"><thead><tr><th>joint</th>'
            f"{head}</tr></thead><tbody>{''.join(rows)}</tbody></table></div>")


def _key_frames(rep, shots: dict[str, list[bytes]]) -> str:
    out = []
    for cam, images in shots.items():
        figs = []
        for kf, img in zip(rep.key_frames, images, strict=False):
            when = f"{kf['phase']} · {kf['t_s']:.2f} s"
            if img:
                figs.append(f'<figure><img alt="{escape(cam)}: start of the {escape(kf["phase"])}'
                            f' phase" src="{page._data_uri(img, page._mime(img))}">'
                            f"<figcaption>{escape(when)}</figcaption></figure>")
            else:
                figs.append(f'<div class="noframe">No frame: the {escape(kf["phase"])} phase '
                            "was not found in this cycle.</div>")
        title = CAMERA_TITLES.get(cam, cam.replace("_", " "))
        out.append(f'<div class="cam"><h3>{escape(title)}</h3><div class="frames phases4">'
                   + "".join(figs) + "</div></div>")
    return "".join(out)


def _inputs(rep) -> str:
    rows = []
    for key, v in rep.inputs.items():
        if isinstance(v, dict):
            parts = []
            for k, x in v.items():
                if x is None:
                    continue
                if k == "sha256":
                    parts.append(f"sha256 <code>{escape(str(x)[:12])}…</code>")
                elif k == "path":
                    parts.append(f"<code>{escape(Path(str(x)).name)}</code>")
                else:
                    parts.append(f"{escape(str(k))}: {escape(str(x))}")
            text = " · ".join(parts) or "–"
        else:
            text = escape(str(v))
        rows.append(f"<dt>{escape(str(key))}</dt><dd>{text}</dd>")
    links = " · ".join(f'<a href="{escape(p)}">{escape(p)}</a>' for p in rep.outputs.values())
    rows.append(f"<dt>files</dt><dd>{links}</dd>")
    return f'<dl class="inputs">{"".join(rows)}</dl>'


def render_sim_html(rep, series, out_dir: Path, *, key_frames: dict[str, list[bytes]] | None
                    = None, videos: dict[str, Path] | None = None,
                    max_video_mb: float = page.MAX_VIDEO_MB) -> str:
    """The page as a string (see :func:`write_sim_html`)."""
    from app.pipeline.simreport import MAIN_JOINTS

    key_frames = key_frames or {}
    videos = videos or {}
    bands = _left_bands(series, rep.phases)
    steady = (rep.steady["from_s"], rep.steady["to_s"])
    speed = [
        time_plot_svg("speed", f"Hip speed along the lane · mean {rep.mean_speed_mps:.2f} m/s "
                      "(dashed) over the steady cycles", series.t,
                      [(series.speed_mps, BLUE, "-", 1.4)], steady, "m/s",
                      mean=rep.mean_speed_mps),
        cycle_plot_svg("speed-cycle", "Hip speed through the cycle",
                       {"": _per_cycle(series, "l", series.speed_mps)}, bands, unit="m/s")]
    roll = time_plot_svg("roll", "Roll (left side up +)", series.t,
                         [(series.shoulder_roll_deg, BLUE, "-", 1.6),
                          (series.pelvis_roll_deg, VERMILLION, (0, (5, 2)), 1.4)],
                         steady, "deg")
    rows = [CycleRow(c.index, c.start_s, c.end_s, 0, 0, c.rate_cpm) for c in rep.cycles]
    joint_plots = []
    for dof, label in MAIN_JOINTS:
        sides = {}
        for side in "lr":
            name = f"{side}_{dof}"
            if name in series.joints_deg:
                arm = next((r.arm for r in rep.table if r.joint == name), "l")
                sides[side] = _per_cycle(series, arm, series.joints_deg[name])
        if sides:
            joint_plots.append(
                f'<figure class="plotbox" id="joint-{escape(dof)}" aria-label="{escape(label)} '
                f'against cycle percent">{cycle_plot_svg(dof, label, sides, bands)}</figure>')
    nav = [("summary", "Summary"), ("speed", "Speed"), ("rate", "Stroke rate"),
           ("roll", "Roll"), ("joints", "Joint angles"), ("table", "Per phase"),
           ("frames", "Key frames")]
    if videos:
        nav.append(("videos", "Video"))
    nav.append(("inputs", "Inputs"))
    style = page.style_label(rep.style)
    warn = ""
    if rep.warnings:
        items = "".join(f"<li>{escape(w)}</li>" for w in rep.warnings)
        warn = (f'<section class="warnings" role="alert" id="warnings"><h2>⚠ Read first</h2>'
                f"<ul>{items}</ul></section>")
    how = ("simulated" if rep.inputs.get("simulated", True) else "a simulated swim read back")
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f'<meta http-equiv="Content-Security-Policy" content="{page.CSP}">',
        '<link rel="icon" href="data:,">',
        f"<title>strokelab · reference {escape(style)}</title>"
        f"<style>{page.CSS}{EXTRA_CSS}</style></head><body>",
        f"<header><h1>The reference swimmer: {escape(style)}</h1>"
        f"<p>{escape(how)}: {rep.distance_m:.1f} m in {rep.duration_s:.1f} s at a "
        f"{rep.cycle_s:.2f} s cycle · figures over {rep.steady['cycles']} steady cycles "
        f"({rep.steady['from_s']:.1f}–{rep.steady['to_s']:.1f} s; the start from rest left "
        "out)</p></header>",
        "<nav>" + "".join(f'<a href="#{k}">{v}</a>' for k, v in nav) + "</nav>", "<main>", warn,
        f'<section id="summary"><h2>Summary</h2>{_cards(rep)}</section>',
        '<section id="speed"><h2>Speed</h2><p class="note">The hips\' speed along the lane '
        "(their midpoint, the swimmer's \"speedometer\"): it rises in the pull and push and "
        "falls in the glide and recovery. Above against time (the start from rest in grey), "
        "below through the cycle (each steady cycle thin, their mean bold; phases of the left "
        "arm).</p>"
        f'<figure class="plotbox">{speed[0]}</figure><div class="plots" style="margin-top:.8rem">'
        f'<figure class="plotbox">{speed[1]}</figure></div></section>',
        f'<section id="rate"><h2>Stroke rate and length</h2><p class="note">A cycle runs from '
        f"one hand entry to the next of the left arm. Stroke length is the distance the hips "
        f"travel in a cycle: mean {rep.stroke_length_m:.2f} m.</p>"
        f'<figure class="plotbox rate">{rate_plot_svg(rows)}</figure></section>',
        '<section id="roll"><h2>Roll</h2><p class="note">The body\'s rotation about the lane, '
        "0 flat" + (" on the back" if rep.orientation == "supine" else " on the front")
        + ", positive with the left side up: the shoulders (the torso, solid blue) and the "
        "pelvis (dashed vermillion).</p>"
        f'<figure class="plotbox">{roll}</figure></section>',
        '<section id="joints"><h2>Joint angles through the cycle</h2><p class="note">The '
        "simulated body's own joint angles (3D, degrees), each side through its own arm's "
        "cycle: the arm joints of the right side with the right arm's phases, so the two "
        "curves lie over each other when the stroke is symmetric. Phases are cut at hand "
        "events, as the comparison cuts them.</p>" + _legend_sides()
        + f'<div class="plots">{"".join(joint_plots)}</div></section>',
        '<section id="table"><h2>Per phase</h2><p class="note">Each cell: the mean over the '
        "steady cycles of the joint's mean in that phase (large), its lowest and highest "
        "value in the phase, and how much the phase mean varies from cycle to cycle.</p>"
        + _table(rep, MAIN_JOINTS) + "</section>",
        '<section id="frames"><h2>Key frames</h2><p class="note">The swimmer at the start of '
        "each phase of one steady cycle (of median duration), through two sample cameras."
        "</p>" + _key_frames(rep, key_frames) + "</section>",
    ]
    if videos:
        parts.append('<section id="videos"><h2>Video</h2><p class="note">The swimmer passing '
                     "the side window.</p>"
                     f"{page._videos(videos, out_dir, max_video_mb)}</section>")
    parts += [f'<section id="inputs"><h2>Inputs</h2>{_inputs(rep)}</section>', "</main>",
              f"<footer>strokelab · {escape(rep.format)} · works offline: everything is in "
              "this file</footer></body></html>"]
    return "\n".join(parts)


def write_sim_html(rep, series, out_dir: Path, *, key_frames: dict[str, list[bytes]] | None
                   = None, videos: dict[str, Path] | None = None,
                   max_video_mb: float = page.MAX_VIDEO_MB) -> Path:
    """Write ``out_dir/sim_report.html`` atomically and return its path. ``key_frames``: per
    camera, a JPEG per phase (``rep.key_frames``' order; empty bytes where none); ``videos``:
    ``{"reference": path}``, embedded up to ``max_video_mb``."""
    out_dir = Path(out_dir)
    text = render_sim_html(rep, series, out_dir, key_frames=key_frames, videos=videos,
                           max_video_mb=max_video_mb)
    return page.write_page(out_dir / "sim_report.html", text)
