"""Issue 11's table: the reference strokes' kinematics beside the published ranges
(``strokelab kinematics``; the measures are :mod:`app.analysis.kinematics`).

``stroke_table(trajectories)`` measures each swim and returns the table as markdown and every
figure as JSON-ready data (per cycle too); a measure that could not be taken (an event not found)
shows as ``n/a`` in the table, with the reason in the notes and in the JSON's ``errors``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import numpy as np

from app.analysis.kinematics import Figures, measure_all
from sim.style import style_stroke

STYLES = ("front_crawl", "backstroke", "butterfly", "breaststroke")
COLUMNS = {"front_crawl": "crawl", "backstroke": "back", "butterfly": "fly",
           "breaststroke": "breast"}


def simulate_styles(styles: Iterable[str] = STYLES, distance_m: float = 25.0,
                    progress: Callable[[str, float, float | None], None] | None = None):
    """Each style swum ``distance_m`` with its defaults: {style: Trajectory}."""
    from sim import SwimConfig, simulate

    styles = list(styles)
    out = {}
    for i, style in enumerate(styles):
        if progress:
            progress(f"simulating {style}", i, len(styles))
        out[style] = simulate(SwimConfig(style=style, distance_m=distance_m))
    return out


def load_trajectories(paths: Iterable[Path]):
    """{style: Trajectory} from .npz files (each names its style in its metadata)."""
    from sim.trajectory import Trajectory

    out = {}
    for p in paths:
        tr = Trajectory.load(Path(p))
        out[str(tr.metadata.get("style") or Path(p).stem)] = tr
    return out


def _f(x: float | None, spec: str = ".0f") -> str:
    if x is None or not math.isfinite(x):
        return "n/a"
    text = format(x, spec)
    if float(text) == 0:
        text = text.lstrip("-")  # no "-0"
    return text.replace("-", "−")


def _signed(x: float) -> str:
    text = _f(x)
    return text if text.startswith(("−", "n/a")) or text == "0" else "+" + text


def _cell(fig: Figures | None, key: str, fmt: Callable[[Any], str]) -> str:
    if fig is None:
        return ""
    if key in fig.errors:
        return "n/a¹"
    if key not in fig.measures:
        return "–"
    return fmt(fig.measures[key])


# (row label, measure key, formatter, styles it is shown for (None: all), published)
ROWS: tuple[tuple[str, str, Callable[[Any], str], tuple[str, ...] | None, str], ...] = (
    ("elbow included angle at the deepest hand (180 = straight)", "elbow_at_deepest",
     lambda m: _f(m.median), None, "crawl 90-120 (high-elbow catch; target 90-130); fly target "
     "90-140"),
    ("shoulder roll per side / hip roll (deg, left up +)", "roll",
     None, None, "crawl about ±50 / ±18-25, shoulders more than hips (target shoulders "
     "±40-60); back 48-52, symmetric (target within 10°)"),
    ("kicks per arm cycle", "kicks_per_cycle", lambda m: _f(m.median),
     ("front_crawl", "backstroke", "butterfly"),
     "crawl 6-beat usual (target 6); fly 2"),
    ("knee flexion range (deg)", "knee_flexion",
     lambda m: f"{_f(m.min.median)} to {_f(m.max.median)}", None,
     "fly dolphin kick about 70; breast about 135-140 (target ≥110 at the end of the leg "
     "recovery)"),
    ("body volume above water (%, time mean)", "volume_above_water",
     lambda m: _f(m.mean), None, "a few % (whole body 940-1000 kg/m³: at most 5.7%)"),
    ("trunk incline, head up (deg)", "trunk_incline", lambda m: _f(m.mean), None,
     "near level (crawl target within 8°)"),
    ("crawl arm phases entry+catch / pull / push / recovery (% cycle)", "arm_phases",
     lambda m: "/".join(_f(x) for x in m.mean_pct), ("front_crawl",),
     "35/22/14/28 (target each within 10 points)"),
    ("crawl index of coordination (%)", "index_of_coordination", lambda m: _f(m.mean),
     ("front_crawl",), "elite −9.6 ± 7.1% (target −20 to 0)"),
    ("breaststroke glide, body T1 (arms' glide phase) (% cycle)", "glide",
     lambda m: f"{_f(m.body.median)} ({_f(m.arms.median)})", ("breaststroke",),
     "12-19 elite, 20-31 non-elite (target 12-31)"),
    ("butterfly toe vertical range (m)", "toe_range", lambda m: _f(m.median, ".2f"),
     ("butterfly",), "about 0.46 (target 0.35-0.6)"),
    ("crawl recovery: elbow above hand (% of it) / hand's largest distance from the midline "
     "(m)", "recovery",
     lambda m: f"{_f(m.elbow_above_hand.median)} / {_f(m.hand_off_midline.median, '.2f')}",
     ("front_crawl",), "high elbow, hand near the body (target ≥70% / ≤0.6 m)"),
    ("key-pose label vs event, median (largest) offset (% cycle)", "labels", None, None,
     "target within 8% (entry and exit; breast: outsweep and kick start)"),
)


def _roll_cell(fig: Figures) -> str:
    parts = []
    for key in ("shoulder_roll", "hip_roll"):
        if key in fig.errors:
            parts.append("n/a¹")
        else:
            r = fig.measures[key]
            parts.append(f"{_signed(r.left_deg)}, {_signed(r.right_deg)}")
    return " / ".join(parts)


def _labels_cell(fig: Figures) -> str:
    parts = []
    for key in sorted(k for k in (*fig.measures, *fig.errors) if k.startswith("label_")):
        ev = key.removeprefix("label_")
        if key in fig.errors:
            parts.append(f"{ev} n/a¹")
        else:
            m = fig.measures[key]
            parts.append(f"{ev} {_signed(100 * m.median)} ({_f(100 * m.max_abs)})")
    return "; ".join(parts)


def markdown(figs: dict[str, Figures]) -> str:
    """The table (styles as columns, in issue 11's order), and notes for what failed."""
    styles = [s for s in STYLES if s in figs] + sorted(s for s in figs if s not in STYLES)
    head = "| measure | " + " | ".join(COLUMNS.get(s, s) for s in styles) + " | published |"
    lines = [head, "|---" * (len(styles) + 2) + "|"]
    for label, key, fmt, only, published in ROWS:
        cells = []
        for s in styles:
            fig = figs[s]
            if only is not None and style_stroke(s) not in only:
                cells.append("")
            elif key == "roll":
                cells.append(_roll_cell(fig))
            elif key == "labels":
                cells.append(_labels_cell(fig))
            else:
                cells.append(_cell(fig, key, fmt))
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {published} |")
    notes = [f"- {COLUMNS.get(s, s)}, {k}: {e}" for s in styles
             for k, e in figs[s].errors.items()]
    if notes:
        lines += ["", "¹ not measured:", *notes]
    return "\n".join(lines)


def _plain(x: Any) -> Any:
    """A result dataclass as JSON-ready data, with its derived figures (median, mean...)."""
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        out = {f.name: _plain(getattr(x, f.name)) for f in dataclasses.fields(x)}
        for name in ("median", "mean", "left_deg", "right_deg", "range_deg", "max_abs"):
            if isinstance(getattr(type(x), name, None), property):
                out[name] = _plain(getattr(x, name))
        return out
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, list | tuple | np.ndarray):
        return [_plain(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    return x


def stroke_table(trajectories: dict[str, Any]) -> tuple[str, dict[str, Any]]:
    """Measure each swim ({style: Trajectory}): (the markdown table, the JSON-ready figures
    {style: {measures, errors, speed}})."""
    figs = {style: measure_all(tr) for style, tr in trajectories.items()}
    dump = {}
    for style, fig in figs.items():
        summary = trajectories[style].metadata.get("summary") or {}
        dump[style] = {"cycles_measured": fig.cycles, "measures": _plain(fig.measures),
                       "errors": dict(fig.errors),
                       "mean_speed_mps": summary.get("mean_speed_mps")}
    return markdown(figs), dump
