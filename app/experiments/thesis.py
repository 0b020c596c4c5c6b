"""The thesis' chapter 5, all of it (``strokelab sweep thesis``): speed and simulation rate
against voxel resolution (figures 5.1, 5.2), time to the goal against the cycle duration for
butterfly, front crawl and backstroke at 25 and 50 m (5.3-5.5), and the breathing patterns over
100 m (5.6); each with today's drag law and with the thesis' own (``--fluid thesis``). Each is
one sweep (:mod:`app.experiments.sweep`) in its own folder under ``out``, so an interrupted set
resumes; then ``docs/experiments.md``'s tables are written from their rows.

The thesis' joint set (Table 3.1) refuses today's styles (its shoulder stops short of the
crawl's reach), so these run on the human joint set only; see docs/experiments.md.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from app.experiments.plots import THESIS_CYCLE_S, THESIS_VOXELS
from app.experiments.sweep import SweepResult, SweepSpec, run_sweep
from common.files import atomic_path, atomic_write_text
from common.progress import Progress

CYCLE_STYLES = ("butterfly", "front_crawl", "backstroke")
CYCLES = tuple(round(0.6 + 0.1 * i, 1) for i in range(19))  # 0.6-2.4 s, the human range's core
VOXELS = (2, 4, 6, 8, 10, 12)
BREATHING = {"butterfly": ("off", "butterfly_every_stroke", "butterfly_every_2nd",
                           "butterfly_every_3rd"),
             "front_crawl": ("off", "crawl_every_2nd", "crawl_every_4th", "crawl_bilateral"),
             "backstroke": ("off", "backstroke_every_2nd", "backstroke_every_3rd"),
             "breaststroke": ("off", "breaststroke_every_stroke")}
FLUIDS = ("surface", "thesis")
# docs/experiments.md: what follows this line is written by hand and kept when the tables are
HAND_WRITTEN = "<!-- written by hand below: sweep thesis --docs keeps it -->"


@dataclass(frozen=True)
class Experiment:
    figure: str  # the thesis' figure
    folder: str
    spec: SweepSpec


def adaptive_style(out: Path, style: str = "butterfly") -> Path:
    """``style`` with adaptive gains switched on (reference: its own cycle, exponent 1),
    written under ``out`` (the same file every time, so its sweep resumes)."""
    import yaml

    from sim.style import style_path

    data = yaml.safe_load(style_path(style).read_text())
    data["adaptive_gains"] = {"reference_cycle_s": data["cycle_duration_s"], "exponent": 1.0}
    path = Path(out) / "styles" / f"{style}_adaptive.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    text = yaml.safe_dump(data, sort_keys=False)
    if not path.exists() or path.read_text() != text:
        atomic_write_text(path, text)
    return path


def experiments(out: Path) -> list[Experiment]:
    long_water = "water_long"  # sample_configs/water_long.yaml by name: resumes anywhere
    out_dir = Path(out)
    out: list[Experiment] = []
    for fluid in FLUIDS:
        out.append(Experiment("5.1-5.2", f"{fluid}/voxels_front_crawl",
                              SweepSpec("voxels", "front_crawl", VOXELS, 25.0, fluid)))
        for style in CYCLE_STYLES:
            for dist in (25.0, 50.0):
                out.append(Experiment(
                    {"butterfly": "5.3", "front_crawl": "5.4", "backstroke": "5.5"}[style],
                    f"{fluid}/cycle_{style}_{dist:g}m",
                    SweepSpec("cycle", style, CYCLES, dist, fluid, voxels_per_axis=9,
                              water=long_water)))
        for style, patterns in BREATHING.items():
            out.append(Experiment("5.6", f"{fluid}/breathing_{style}_100m",
                                  SweepSpec("breathing", style, patterns, 100.0, fluid,
                                            water=long_water)))
    # the thesis' proposal (5.2): gains that follow the cycle, against figure 5.3's sweep
    out.append(Experiment("5.3 (adaptive gains)", "surface/cycle_butterfly_adaptive_25m",
                          SweepSpec("cycle", str(adaptive_style(out_dir)), CYCLES, 25.0,
                                    "surface", voxels_per_axis=9, water=long_water)))
    return out


def run_thesis(out: Path, backend: str = "local", workers: int | None = None,
               address: str | None = None, docs: Path | None = None,
               progress: Progress | None = None) -> list[tuple[Experiment, SweepResult]]:
    """Every experiment into ``out``; with ``docs``, the page written there (its figures
    beside it, in ``<docs stem>/``)."""
    done = []
    exps = experiments(out)
    for i, e in enumerate(exps):
        def step(stage, d, total, _i=i, _e=e):
            if progress is not None:
                progress(f"{_e.folder} ({_i + 1}/{len(exps)})", d, total)

        done.append((e, run_sweep(e.spec, Path(out) / e.folder, backend, workers, address,
                                  step)))
    if docs is not None:
        write_docs(done, Path(docs))
    return done


def _f(r, k):
    v = r.get(k, "")
    return float(v) if v not in ("", None) else None


def _fmt(v, spec=".2f") -> str:
    return "–" if v is None else format(v, spec)


def write_docs(done: list[tuple[Experiment, SweepResult]], docs: Path) -> None:
    """docs/experiments.md from the sweeps' rows, with their plots copied beside it."""
    fig_dir = docs.parent / docs.stem
    fig_dir.mkdir(parents=True, exist_ok=True)
    by = {e.folder: (e, r) for e, r in done}
    lines = [
        "# The thesis' experiments (chapter 5), run again",
        "",
        "Written by `strokelab sweep thesis --out OUT --docs docs/experiments.md` from the rows "
        "of its sweeps (each a `results.csv` under OUT; the plots are copied to "
        f"`{fig_dir.name}/`). Every run is one simulation from the start down the lane; "
        "`surface` is today's drag law, `thesis` the thesis' own (docs/physics.md). The thesis' "
        "joint set (Table 3.1) refuses today's styles, so every run uses the human joint set.",
        "",
    ]
    # 5.1-5.2
    lines += ["## Voxel resolution (figures 5.1, 5.2): front crawl, 25 m", "",
              "| voxels per axis | " + " | ".join(f"speed m/s ({f})" for f in FLUIDS) + " | "
              + " | ".join(f"steps/s ({f})" for f in FLUIDS) + " |",
              "|---|" + "---|" * (2 * len(FLUIDS))]
    vox = {f: by[f"{f}/voxels_front_crawl"][1] for f in FLUIDS}
    for i, n in enumerate(VOXELS):
        cells = [_fmt(_f(vox[f].rows[i], "mean_speed_mps"), ".3f") for f in FLUIDS]
        cells += [_fmt(_f(vox[f].rows[i], "steps_per_s"), ".0f") for f in FLUIDS]
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    plateau = {f: vox[f].summary.get("speed_plateau_voxels") for f in FLUIDS}
    def on(p):
        return f"from {p} voxels per axis on" if p is not None else "nowhere in this range"

    lines += ["", f"Speed gains stay under 1% {on(plateau['surface'])} (surface law) and "
                  f"{on(plateau['thesis'])} (thesis law); the thesis: "
                  f"{THESIS_VOXELS['speed_plateau']}. The thesis' frame rate fell below 30 fps "
                  f"above {THESIS_VOXELS['realtime_max']} voxels (Unity, rendering included); "
                  "here the physics alone runs at the steps per second above (one core, "
                  "timestep 0.01 s: 100 steps/s is real time).", ""]
    for f in FLUIDS:
        for png in ("speed.png", "realtime.png"):
            _copy(vox[f].out / png, fig_dir / f"voxels_{f}_{png}")
        lines.append(f"![speed, {f}]({fig_dir.name}/voxels_{f}_speed.png)")
    lines.append("")
    # 5.3-5.5
    lines += ["## Cycle duration (figures 5.3-5.5): the fastest cycle to the goal, 9 voxels",
              "", "| style | distance | surface law: fastest cycle s (time s) | thesis law: "
              "fastest cycle s (time s) | the thesis | failed runs (surface / thesis) |",
              "|---|---|---|---|---|---|"]
    for style in CYCLE_STYLES:
        for dist in (25.0, 50.0):
            cells = []
            fails = []
            for f in FLUIDS:
                _, r = by[f"{f}/cycle_{style}_{dist:g}m"]
                s = r.summary
                cells.append(f"{_fmt(s.get('best_value'), 'g')} "
                             f"({_fmt(s.get('best_time_to_goal_s'))})")
                fails.append(str(len(s["failed"])))
                _copy(r.out / "time.png", fig_dir / f"cycle_{style}_{dist:g}m_{f}.png")
            th = THESIS_CYCLE_S[style]
            lines.append(f"| {style} | {dist:g} m | {cells[0]} | {cells[1]} | "
                         f"{th[0]:g}-{th[1]:g} s | {' / '.join(fails)} |")
    lines.append("")
    for style in CYCLE_STYLES:
        lines.append(f"![{style}, 25 m]({fig_dir.name}/cycle_{style}_25m_surface.png)")
    lines.append("")
    # adaptive gains
    plain = by["surface/cycle_butterfly_25m"][1]
    adapt = by["surface/cycle_butterfly_adaptive_25m"][1]
    lines += ["## Adaptive gains (the thesis' proposal, 5.2): butterfly, 25 m, surface law", "",
              "Every servo's gains times (reference cycle / cycle), the reference being the "
              "style's own cycle (docs/swimming.md, \"Adaptive gains\").", "",
              "| cycle s | time s, fixed gains | time s, adaptive | servo work kJ, fixed | "
              "servo work kJ, adaptive |", "|---|---|---|---|---|"]
    for a, b in zip(plain.rows, adapt.rows, strict=True):
        wa, wb = _f(a, "servo_work_j"), _f(b, "servo_work_j")
        lines.append(f"| {a['value']} | {_fmt(_f(a, 'time_to_goal_s'))} | "
                     f"{_fmt(_f(b, 'time_to_goal_s'))} | {_fmt(wa and wa / 1000, '.1f')} | "
                     f"{_fmt(wb and wb / 1000, '.1f')} |")
    lines += ["", f"Fastest: {_fmt(plain.summary.get('best_value'), 'g')} s with fixed gains, "
                  f"{_fmt(adapt.summary.get('best_value'), 'g')} s with adaptive gains.", ""]
    # 5.6
    lines += ["## Breathing patterns over 100 m (figure 5.6)", "",
              "| style | pattern | time s (surface) | time s (thesis) |", "|---|---|---|---|"]
    for style, patterns in BREATHING.items():
        for i, p in enumerate(patterns):
            cells = [_fmt(_f(by[f"{f}/breathing_{style}_100m"][1].rows[i], "time_to_goal_s"))
                     for f in FLUIDS]
            lines.append(f"| {style} | {p} | {cells[0]} | {cells[1]} |")
    lines.append("")
    text = "\n".join(lines) + "\n"
    if docs.exists():  # the discussion written by hand below the marker is kept
        old = docs.read_text()
        if HAND_WRITTEN in old:
            text += "\n" + HAND_WRITTEN + old.split(HAND_WRITTEN, 1)[1]
    atomic_write_text(docs, text)


def _copy(src: Path, dst: Path) -> None:
    with atomic_path(dst) as tmp:
        shutil.copyfile(src, tmp)
