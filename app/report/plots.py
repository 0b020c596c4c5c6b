"""The report's plots as inline SVG strings (matplotlib, no JavaScript, no network).

Figures are made with :class:`matplotlib.figure.Figure` and the SVG canvas directly: no pyplot,
so no GUI backend is ever touched, no global figure list grows and nothing needs closing; the
style lives in one ``rc_context`` per call, so the process's rcParams are left alone. Text stays
text in the SVG (``svg.fonttype: none``: small, sharp, the page's font), the XML prologue and
metadata are dropped (they name w3.org and matplotlib.org URLs), and every ``id`` gets a prefix
so that several plots can share one HTML page.

Cycle percent: frame ``i`` of cycle ``c`` lies ``(t[i] - start_s[c]) / (end_s[c] - start_s[c])``
through it (the Report's :class:`~app.report.report.CycleRow` times), as 0-100 %.

Colours are Okabe-Ito (distinguishable with the common colour-vision deficiencies): observed in
blue, the reference in vermillion over an orange tolerance band, phases in alternating greys.
"""

from __future__ import annotations

import io
import re
from collections.abc import Sequence
from dataclasses import dataclass

import matplotlib
import matplotlib.ticker
import numpy as np
from matplotlib.backends.backend_svg import FigureCanvasSVG
from matplotlib.figure import Figure

from app.analysis.angles import unwrap_deg
from app.report.frames import FrameTable
from app.report.report import CycleRow, Report

BLUE = "#0072B2"  # observed
VERMILLION = "#D55E00"  # reference line
ORANGE = "#E69F00"  # tolerance band
SKY = "#56B4E9"
INK = "#1a1a1a"
GREY_BAND = "#e9e9e9"

GRID = np.linspace(0.0, 100.0, 101)  # cycle percent, the grid of the mean curves
MAX_GAP_PCT = 8.0  # a mean is not drawn across a gap in a cycle's samples wider than this
MAX_POINTS = 150  # thin cycle lines are thinned to at most this many points each
MAX_CYCLE_LINES = 40  # at most this many cycles drawn as thin lines (evenly chosen); the mean
# is over all of them

RC = {
    "svg.fonttype": "none",
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans", "Helvetica", "Arial"],
    "font.size": 10.0,
    "axes.unicode_minus": True,
    "axes.edgecolor": INK,
    "axes.labelcolor": INK,
    "axes.linewidth": 0.8,
    "xtick.color": INK,
    "ytick.color": INK,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "path.simplify": True,
}

@dataclass(frozen=True)
class Band:
    phase: str
    start: float  # cycle percent
    end: float


def cycle_percent(frames: FrameTable, cycles: Sequence[CycleRow]) -> np.ndarray:
    """[T] how far through its cycle each frame is, 0-100 %; NaN outside every cycle (and in
    a cycle the report does not list)."""
    by_index = {c.index: c for c in cycles}
    out = np.full(len(frames), np.nan)
    t = np.asarray(frames.t, dtype=float)
    for ci in np.unique(frames.cycle):
        c = by_index.get(int(ci))
        if ci < 0 or c is None or c.end_s <= c.start_s:
            continue
        m = frames.cycle == ci
        out[m] = np.clip((t[m] - c.start_s) / (c.end_s - c.start_s) * 100.0, 0.0, 100.0)
    return out


def phase_bands(labels: Sequence[str], pct: np.ndarray) -> list[Band]:
    """The phases as bands of cycle percent. Each phase starts where the frames' label turns
    into it (between two frames inside cycles); its start is the circular mean of those
    percents over the cycles, and it runs to the next phase's start. A phase that wraps round
    the cycle boundary (the right arm's, in alternating strokes) gives two bands."""
    pct = np.asarray(pct, dtype=float)
    inside = np.isfinite(pct) & np.array([bool(x) for x in labels], dtype=bool)
    starts: dict[str, list[float]] = {}
    for i in np.flatnonzero(inside[1:] & inside[:-1]) + 1:
        if labels[i] != labels[i - 1]:
            starts.setdefault(labels[i], []).append(float(pct[i]))
    present = {labels[i] for i in np.flatnonzero(inside)}
    if not present:
        return []
    if not starts:  # one phase all through
        return [Band(next(iter(present)), 0.0, 100.0)]
    mean = {}
    for ph, xs in starts.items():
        a = np.radians(np.asarray(xs) * 3.6)
        mean[ph] = float(np.degrees(np.arctan2(np.sin(a).mean(), np.cos(a).mean())) / 3.6
                         % 100.0)
    order = sorted(mean, key=mean.get)
    bands: list[Band] = []
    for k, ph in enumerate(order):
        s, e = mean[ph], mean[order[(k + 1) % len(order)]]
        if len(order) == 1:
            e = s + 100.0
        if e <= s:
            e += 100.0
        if e > 100.0:
            if s < 100.0:
                bands.append(Band(ph, s, 100.0))
            if e - 100.0 > 0:
                bands.append(Band(ph, 0.0, e - 100.0))
        else:
            bands.append(Band(ph, s, e))
    return sorted(bands, key=lambda b: b.start)


def _on_grid(pct: np.ndarray, deg: np.ndarray) -> np.ndarray:
    """[len(GRID)] one cycle's samples interpolated on the grid; NaN outside them and across
    gaps wider than MAX_GAP_PCT."""
    ok = np.isfinite(pct) & np.isfinite(deg)
    out = np.full(len(GRID), np.nan)
    if ok.sum() < 2:
        return out
    order = np.argsort(pct[ok])
    x, y = pct[ok][order], deg[ok][order]
    out[:] = np.interp(GRID, x, y)
    right = np.clip(np.searchsorted(x, GRID), 1, len(x) - 1)
    gap = x[right] - x[right - 1]
    out[(GRID < x[0]) | (GRID > x[-1]) | (gap > MAX_GAP_PCT)] = np.nan
    return out


def wrap_into(deg: np.ndarray | float, lo: float) -> np.ndarray:
    """Degrees brought into [lo, lo + 360)."""
    return (np.asarray(deg, dtype=float) - lo) % 360.0 + lo


def display_cut(values: np.ndarray) -> float:
    """Where the circle of angles is cut for display, as ``lo`` of [lo, lo + 360): the middle
    of the widest stretch of directions the values visit least (a swimming arm turns through
    the full circle; the cut goes where the limb spends least time, as analysis.yaml's ranges
    do), taken on the turn that brings the values' median closest to 0."""
    v = values[np.isfinite(values)]
    if v.size == 0:
        return -180.0
    hist = np.bincount((v % 360.0 // 10).astype(int) % 36, minlength=36)
    smooth = hist + np.roll(hist, 1) + np.roll(hist, -1)
    low = smooth == smooth.min()
    best, best_len = 0, 0
    for k in np.flatnonzero(low):  # the longest circular run of least-visited sectors
        n = 0
        while n < 36 and low[(k + n) % 36]:
            n += 1
        if n > best_len:
            best, best_len = int(k), n
    c = (10.0 * best + 5.0 * best_len) % 360.0
    return min((c - 360.0, c), key=lambda lo: abs(float(np.median(wrap_into(v, lo)))))


@dataclass
class AngleCurves:
    """One angle over the cycles, each curve continuous (unwrapped): per cycle the observed
    samples (percent, degrees), the mean observed and reference curves on :data:`GRID`
    (circular means over the cycles), and ``lo``: the display range is [lo, lo + 360)."""

    cycles: list[tuple[np.ndarray, np.ndarray]]
    observed_mean: np.ndarray
    reference_mean: np.ndarray
    lo: float


def _circular_mean_columns(rows: list[np.ndarray]) -> np.ndarray:
    a = np.radians(np.vstack(rows))
    ok = np.isfinite(a)
    s = np.where(ok, np.sin(a), 0.0).sum(axis=0)
    c = np.where(ok, np.cos(a), 0.0).sum(axis=0)
    out = np.degrees(np.arctan2(s, c))
    out[ok.sum(axis=0) == 0] = np.nan
    return unwrap_deg(out)


def angle_curves(observed: np.ndarray, reference: np.ndarray, pct: np.ndarray,
                 cycle: np.ndarray, lo: float | None = None) -> AngleCurves | None:
    """The curves of one angle over the cycles (None if no cycle has two samples). ``lo``:
    the display range's start (default :func:`display_cut` of the reference)."""
    raw, obs_c, ref_c = [], [], []
    for ci in np.unique(cycle[cycle >= 0]):
        m = (cycle == ci) & np.isfinite(pct)
        if m.sum() < 2:
            continue
        raw.append((pct[m], observed[m]))
        obs_c.append(_on_grid(pct[m], observed[m]))
        ref_c.append(_on_grid(pct[m], reference[m]))
    if not raw:
        return None
    om, rm = _circular_mean_columns(obs_c), _circular_mean_columns(ref_c)
    if lo is None:
        ref_known = reference[(cycle >= 0) & np.isfinite(reference)]
        lo = display_cut(ref_known if ref_known.size else observed[cycle >= 0])
    return AngleCurves(raw, om, rm, float(lo))


def _thin(p: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    order = np.argsort(p)
    p, y = p[order], y[order]
    if len(p) > MAX_POINTS:
        idx = np.linspace(0, len(p) - 1, MAX_POINTS).round().astype(int)
        p, y = p[idx], y[idx]
    return p, y


def _svg(fig: Figure, prefix: str) -> str:
    """The figure as an inline ``<svg>`` element: no prologue, no metadata, ids prefixed, sized
    by its viewBox (the page's CSS sets the width)."""
    buf = io.StringIO()
    FigureCanvasSVG(fig).print_svg(buf, metadata={"Date": None, "Creator": None,
                                                  "Format": None, "Type": None})
    s = buf.getvalue()
    s = s[s.index("<svg"):]
    s = re.sub(r"<metadata>.*?</metadata>\s*", "", s, flags=re.S)
    s = re.sub(r'\s+xmlns(:xlink)?="[^"]*"', "", s, count=2)
    s = re.sub(r'(<svg[^>]*?)\s+width="[^"]*"\s+height="[^"]*"', r"\1", s, count=1)
    s = re.sub(r'\bid="([^"]+)"', rf'id="{prefix}\1"', s)
    s = re.sub(r'url\(#([^)]+)\)', rf"url(#{prefix}\1)", s)
    s = re.sub(r'href="#([^"]+)"', rf'href="#{prefix}\1"', s)
    return s.replace("<svg", '<svg class="plot" role="img" preserveAspectRatio="xMidYMid meet"',
                     1)


def _turns(y: np.ndarray, ylo: float, yhi: float) -> list[float]:
    """The offsets k * 360 at which the continuous curve ``y`` shows in [ylo, yhi]."""
    f = y[np.isfinite(y)]
    if f.size == 0:
        return []
    k0 = int(np.floor((ylo - f.max()) / 360.0))
    k1 = int(np.ceil((yhi - f.min()) / 360.0))
    return [360.0 * k for k in range(k0, k1 + 1)
            if ((f + 360.0 * k >= ylo) & (f + 360.0 * k <= yhi)).any()]


def _band_label(name: str, flagged: bool, width_pct: float,
                pct_pt: float) -> tuple[str, float] | None:
    """The phase name (with " !" when flagged) and a font size that fit a band (about 0.6 em a
    character), the name abbreviated ("rec.") when only that fits; None when nothing does."""
    room = width_pct * pct_pt - 2.0
    mark = " !" if flagged else ""
    for size in (9.0, 7.5):
        if len(name + mark) * 0.6 * size <= room:
            return name + mark, size
    for n in range(min(len(name) - 1, 5), 2, -1):
        short = name[:n] + "." + mark
        if len(short) * 0.6 * 7.5 <= room:
            return short, 7.5
    return (mark.strip(), 7.5) if flagged else None


def angle_plot_svg(name: str, title: str, curves: AngleCurves, tolerance_deg: float,
                   bands: Sequence[Band], flagged_phases: Sequence[str] = (),
                   figsize: tuple[float, float] = (4.8, 2.7)) -> str:
    """One angle against cycle percent: each observed cycle a thin blue line, their mean bold,
    the reference dashed vermillion over its tolerance band, the phases as grey bands named at
    the top (a flagged phase's name in bold vermillion, with "!"). The y axis spans the values
    brought into [lo, lo + 360); a curve that crosses the cut leaves at one edge and comes back
    at the other (each curve is drawn at the whole turns where it shows)."""
    rm, om = curves.reference_mean, curves.observed_mean
    parts = [om, *(y for _, y in curves.cycles)]
    if np.isfinite(rm).any():
        parts += [rm - tolerance_deg, rm + tolerance_deg]
    allv = np.concatenate([wrap_into(v[np.isfinite(v)], curves.lo) for v in parts])
    if allv.size == 0:
        allv = np.array([0.0])
    lo_v, hi_v = float(allv.min()), float(allv.max())
    if hi_v - lo_v > 300.0:  # the whole circle: show exactly one turn
        ylo, yhi = curves.lo, curves.lo + 360.0
    else:
        mid = 0.5 * (lo_v + hi_v)
        lo_v, hi_v = min(lo_v, mid - 10.0), max(hi_v, mid + 10.0)
        pad = 0.04 * (hi_v - lo_v)
        ylo, yhi = lo_v - pad, hi_v + pad
    with matplotlib.rc_context(RC | {"svg.hashsalt": name}):
        fig = Figure(figsize=figsize)
        ax = fig.add_axes((0.135, 0.17, 0.82, 0.63))
        pct_pt = 0.82 * figsize[0] * 72.0 / 100.0  # points per cycle percent
        fig.text(0.015, 0.975, title, ha="left", va="top", fontsize=12, fontweight="bold",
                 color=INK)
        for k, b in enumerate(bands):
            if k % 2 == 0:
                ax.axvspan(b.start, b.end, color=GREY_BAND, lw=0, zorder=0)
            if b.start > 0:
                ax.axvline(b.start, color="#9a9a9a", lw=0.6, zorder=0.5)
            label = _band_label(b.phase, b.phase in flagged_phases, b.end - b.start, pct_pt)
            if label:
                flagged = b.phase in flagged_phases
                ax.text((b.start + b.end) / 2, 1.02, label[0],
                        transform=ax.get_xaxis_transform(), ha="center", va="bottom",
                        fontsize=label[1], color=VERMILLION if flagged else INK,
                        fontweight="bold" if flagged else "normal", clip_on=False)
        if np.isfinite(rm).any():
            for off in _turns(np.r_[rm - tolerance_deg, rm + tolerance_deg], ylo, yhi):
                ax.fill_between(GRID, rm - tolerance_deg + off, rm + tolerance_deg + off,
                                color=ORANGE, alpha=0.32, lw=0, zorder=1)
        shown = curves.cycles
        if len(shown) > MAX_CYCLE_LINES:
            pick = np.linspace(0, len(shown) - 1, MAX_CYCLE_LINES).round().astype(int)
            shown = [shown[i] for i in pick]
        for p, y in shown:
            p, y = _thin(p, y)
            for off in _turns(y, ylo, yhi):
                ax.plot(p, y + off, color=BLUE, lw=0.7, alpha=0.45, zorder=2)
        for off in _turns(rm, ylo, yhi):
            ax.plot(GRID, rm + off, color=VERMILLION, lw=2.0, ls=(0, (5, 2)), zorder=3)
        for off in _turns(om, ylo, yhi):
            ax.plot(GRID, om + off, color=BLUE, lw=2.6, zorder=4)
        ax.set_xlim(0, 100)
        ax.set_ylim(ylo, yhi)
        ax.set_xticks(np.arange(0, 101, 20))
        ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _p: f"{x:.0f}%"))
        ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(5, steps=[1, 2, 3, 5, 10]))
        ax.yaxis.set_major_formatter(
            matplotlib.ticker.FuncFormatter(lambda y, _p: f"{round(y) + 0:d}°".replace("-", "−")))
        if yhi - ylo >= 359.0:
            ax.set_yticks(np.arange(np.ceil(ylo / 90.0) * 90.0, yhi + 1e-6, 90.0))
        ax.set_xlabel("through the cycle", labelpad=1)
        ax.grid(axis="y", color="#c8c8c8", lw=0.5, zorder=0.4)
        ax.set_axisbelow(True)
        return _svg(fig, f"a-{_slug(name)}-")


def rate_plot_svg(cycles: Sequence[CycleRow], figsize: tuple[float, float] = (4.8, 2.5)) -> str:
    """Stroke rate per cycle (cycles/min): a point per cycle, numbered from 1, joined by a line
    (not bars: the axis does not start at 0), and the mean as a dashed line."""
    with matplotlib.rc_context(RC | {"svg.hashsalt": "rate"}):
        fig = Figure(figsize=figsize)
        ax = fig.add_axes((0.135, 0.19, 0.82, 0.66))
        x = np.arange(1, len(cycles) + 1)
        r = np.array([c.rate_cpm for c in cycles], dtype=float)
        if len(r):
            ax.plot(x, r, color=BLUE, lw=1.6, marker="o", ms=6, mfc=SKY, mec=BLUE, mew=1.2,
                    zorder=2)
            mean = float(np.nanmean(r))
            ax.axhline(mean, color=INK, lw=1.4, ls=(0, (5, 2)), zorder=3)
            ax.text(x[-1] + 0.45, mean, f" mean {mean:.1f}", va="bottom", ha="right",
                    fontsize=9, color=INK, zorder=4)
            lo, hi = float(np.nanmin(r)), float(np.nanmax(r))
            pad = max(0.25 * (hi - lo), 2.0)
            ax.set_ylim(max(0.0, lo - 2 * pad), hi + pad)
            ax.set_xlim(0.4, len(r) + 0.6)
        ax.set_xticks(x)
        ax.set_xlabel("cycle", labelpad=1)
        ax.set_ylabel("cycles/min")
        fig.text(0.015, 0.975, "Stroke rate per cycle", ha="left", va="top", fontsize=12,
                 fontweight="bold", color=INK)
        ax.grid(axis="y", color="#c8c8c8", lw=0.5, zorder=0)
        ax.set_axisbelow(True)
        return _svg(fig, "rate-")


def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]", "_", name)


def angle_plots(report: Report, frames: FrameTable, titles: dict[str, str] | None = None,
                ) -> dict[str, str | None]:
    """Per measurable angle of the report (in its order), its SVG plot; None for an angle with
    no samples in any cycle. Unmeasurable angles are left out (the page marks them)."""
    titles = titles or {}
    pct = cycle_percent(frames, report.cycles)
    cycle = np.asarray(frames.cycle)
    bands_l = phase_bands(frames.phase, pct)
    bands_r = phase_bands(frames.r_phase, pct)
    inside = cycle >= 0

    def mirror(n: str) -> str:
        side, _, rest = n.partition("_")
        return {"l": "r_", "r": "l_"}.get(side, "") + rest if side in ("l", "r") else n

    flagged: dict[str, list[str]] = {}
    for f in report.faults:
        flagged.setdefault(f.joint, []).append(f.phase)
    out: dict[str, str | None] = {}
    for name, info in report.angles.items():
        if not info.measurable:
            continue
        if name not in frames.observed:
            out[name] = None
            continue
        rng = info.range_deg  # analysis.yaml's
        if rng:
            lo = float(rng[0])
        else:  # one cut for a joint's left and right, so that their plots read alike
            both = [np.asarray(frames.reference[n], float)[inside] for n in {name, mirror(name)}
                    if n in frames.reference]
            ref = np.concatenate(both)
            lo = display_cut(ref) if np.isfinite(ref).any() else None
        curves = angle_curves(np.asarray(frames.observed[name], float),
                              np.asarray(frames.reference[name], float), pct, cycle, lo=lo)
        if curves is None or not np.isfinite(curves.observed_mean).any():
            out[name] = None
            continue
        bands = bands_r if info.arm == "r" else bands_l
        out[name] = angle_plot_svg(name, titles.get(name, name), curves, info.tolerance_deg,
                                   bands, flagged.get(name, ()))
    return out
