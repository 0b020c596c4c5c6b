"""The thesis' chapter 5, all of it (``strokelab sweep thesis``): speed and simulation rate
against voxel resolution (figures 5.1, 5.2), time to the goal against the cycle duration for
butterfly, front crawl and backstroke at 25 and 50 m (5.3-5.5), and the breathing patterns over
100 m (5.6). Each in three settings (:data:`SETTINGS`): today's drag law, the thesis' drag law
(``--fluid thesis``), both with the thesis' lungs and the styles tuned at them
(sample_configs/styles/thesis_float/), and the thesis' own swimmer: its drag law, joint set
(Table 3.1) and lungs (610/710 kg/m^3) with the thesis' versions of the styles
(sample_configs/styles/thesis/), which Table 3.1 admits (today's styles reach beyond its
shoulder). Each is one sweep
(:mod:`app.experiments.sweep`) in its own folder under ``out``, so an interrupted set resumes;
then ``docs/experiments.md``'s tables are written from their rows.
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


@dataclass(frozen=True)
class Setting:
    """What the runs of one column swim with: ``name`` (their folder), the drag law, the
    joint set and lungs preset (None: the defaults), and the style file of each stroke."""

    name: str
    fluid: str
    joint_set: str | None = None
    lungs_preset: str | None = None
    styles_under: str = ""  # the styles' folder under sample_configs/styles ("": the shipped)

    def style(self, stroke: str) -> str:
        return f"{self.styles_under}/{stroke}" if self.styles_under else stroke

    def strokes(self, strokes):
        """The strokes of ``strokes`` this setting has a style for."""
        from sim.style import styles_dir

        return [s for s in strokes
                if (styles_dir() / f"{self.style(s)}.yaml").exists()]


# The first two: today's joints with the styles tuned at the thesis' float (610/710 lungs,
# sample_configs/styles/thesis_float/), the swimmer docs/experiments.md was measured with; the
# shipped styles, tuned at the human float since, are not in these sweeps yet
SETTINGS = (Setting("surface", "surface", lungs_preset="thesis", styles_under="thesis_float"),
            Setting("thesis", "thesis", lungs_preset="thesis", styles_under="thesis_float"),
            Setting("thesis_swimmer", "thesis", joint_set="thesis", lungs_preset="thesis",
                    styles_under="thesis"))
# docs/experiments.md: what follows this line is written by hand and kept when the tables are
HAND_WRITTEN = "<!-- written by hand below: sweep thesis --docs keeps it -->"


@dataclass(frozen=True)
class Experiment:
    figure: str  # the thesis' figure
    folder: str
    spec: SweepSpec


def adaptive_style(out: Path, style: str) -> Path:
    """``style`` with adaptive gains switched on (reference: its own cycle, exponent 1),
    written under ``out`` (the same file every time, so its sweep resumes)."""
    import yaml

    from sim.style import style_path

    data = yaml.safe_load(style_path(style).read_text())
    data["adaptive_gains"] = {"reference_cycle_s": data["cycle_duration_s"], "exponent": 1.0}
    path = Path(out) / "styles" / f"{Path(style).name}_adaptive.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    text = yaml.safe_dump(data, sort_keys=False)
    if not path.exists() or path.read_text() != text:
        atomic_write_text(path, text)
    return path


def experiments(out: Path) -> list[Experiment]:
    long_water = "water_long"  # sample_configs/water_long.yaml by name: resumes anywhere
    out_dir = Path(out)
    out: list[Experiment] = []
    for st in SETTINGS:
        kw = {"joint_set": st.joint_set, "lungs_preset": st.lungs_preset}
        if st.strokes(["front_crawl"]):
            out.append(Experiment("5.1-5.2", f"{st.name}/voxels_front_crawl", SweepSpec(
                "voxels", st.style("front_crawl"), VOXELS, 25.0, st.fluid, **kw)))
        for style in st.strokes(CYCLE_STYLES):
            for dist in (25.0, 50.0):
                out.append(Experiment(
                    {"butterfly": "5.3", "front_crawl": "5.4", "backstroke": "5.5"}[style],
                    f"{st.name}/cycle_{style}_{dist:g}m",
                    SweepSpec("cycle", st.style(style), CYCLES, dist, st.fluid,
                              voxels_per_axis=9, water=long_water, **kw)))
        for style in st.strokes(BREATHING):
            out.append(Experiment("5.6", f"{st.name}/breathing_{style}_100m",
                                  SweepSpec("breathing", st.style(style), BREATHING[style],
                                            100.0, st.fluid, water=long_water, **kw)))
    # the thesis' proposal (5.2): gains that follow the cycle, against figure 5.3's sweep (the
    # first setting's butterfly)
    first = SETTINGS[0]
    out.append(Experiment("5.3 (adaptive gains)", "surface/cycle_butterfly_adaptive_25m",
                          SweepSpec("cycle", str(adaptive_style(out_dir, first.style("butterfly"))),
                                    CYCLES, 25.0, first.fluid, voxels_per_axis=9,
                                    water=long_water, lungs_preset=first.lungs_preset)))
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


LABEL = {"surface": "today's swimmer, surface law", "thesis": "today's swimmer, thesis law",
         "thesis_swimmer": "the thesis' swimmer"}


def write_docs(done: list[tuple[Experiment, SweepResult]], docs: Path) -> None:
    """docs/experiments.md from the sweeps' rows, with their plots copied beside it."""
    fig_dir = docs.parent / docs.stem
    fig_dir.mkdir(parents=True, exist_ok=True)
    by = {e.folder: (e, r) for e, r in done}
    names = [st.name for st in SETTINGS]
    lines = [
        "# The thesis' experiments (chapter 5), run again",
        "",
        "Written by `strokelab sweep thesis --out OUT --docs docs/experiments.md` from the rows "
        "of its sweeps (each a `results.csv` under OUT; the plots are copied to "
        f"`{fig_dir.name}/`). Every run is one simulation from the start down the lane, in "
        "three settings: today's swimmer (the human joint set, the default lungs preset, the "
        "shipped styles) with today's drag law (`surface`) and with the thesis' (`thesis`, "
        "docs/physics.md); and the "
        "thesis' swimmer (`thesis_swimmer`: the thesis' drag law, joint set (Table 3.1) and "
        "lungs (610/710 kg/m³), swimming the thesis' versions of the styles, "
        "sample_configs/styles/thesis/: `--joint-set thesis --fluid thesis --lungs thesis`).",
        "",
    ]
    # 5.1-5.2
    vox = {n: by[f"{n}/voxels_front_crawl"][1] for n in names
           if f"{n}/voxels_front_crawl" in by}
    lines += ["## Voxel resolution (figures 5.1, 5.2): front crawl, 25 m", "",
              "| voxels per axis | " + " | ".join(f"speed m/s ({n})" for n in vox) + " | "
              + " | ".join(f"steps/s ({n})" for n in vox) + " |",
              "|---|" + "---|" * (2 * len(vox))]
    for i, n in enumerate(VOXELS):
        cells = [_fmt(_f(r.rows[i], "mean_speed_mps"), ".3f") for r in vox.values()]
        cells += [_fmt(_f(r.rows[i], "steps_per_s"), ".0f") for r in vox.values()]
        lines.append(f"| {n} | " + " | ".join(cells) + " |")

    def on(p):
        return f"from {p} voxels per axis on" if p is not None else "nowhere in this range"

    plateaus = "; ".join(f"{on(r.summary.get('speed_plateau_voxels'))} ({n})"
                         for n, r in vox.items())
    lines += ["", f"Speed gains stay under 1% {plateaus}; the thesis: "
                  f"{THESIS_VOXELS['speed_plateau']}. The thesis' frame rate fell below 30 fps "
                  f"above {THESIS_VOXELS['realtime_max']} voxels (Unity, rendering included); "
                  "here the physics alone runs at the steps per second above (one core, "
                  "timestep 0.01 s: 100 steps/s is real time).", ""]
    for n, r in vox.items():
        for png in ("speed.png", "realtime.png"):
            _copy(r.out / png, fig_dir / f"voxels_{n}_{png}")
        lines.append(f"![speed, {n}]({fig_dir.name}/voxels_{n}_speed.png)")
    lines.append("")
    # 5.3-5.5
    lines += ["## Cycle duration (figures 5.3-5.5): the fastest cycle to the goal, 9 voxels",
              "", "| style | distance | " + " | ".join(
                  f"{n}: fastest cycle s (time s)" for n in names)
              + " | the thesis | failed runs (" + " / ".join(names) + ") |",
              "|---|---|" + "---|" * len(names) + "---|---|"]
    for style in CYCLE_STYLES:
        for dist in (25.0, 50.0):
            cells, fails = [], []
            for n in names:
                key = f"{n}/cycle_{style}_{dist:g}m"
                if key not in by:
                    cells.append("–")
                    fails.append("–")
                    continue
                s = by[key][1].summary
                cells.append(f"{_fmt(s.get('best_value'), 'g')} "
                             f"({_fmt(s.get('best_time_to_goal_s'))})")
                fails.append(str(len(s["failed"])))
                _copy(by[key][1].out / "time.png",
                      fig_dir / f"cycle_{style}_{dist:g}m_{n}.png")
            th = THESIS_CYCLE_S[style]
            lines.append(f"| {style} | {dist:g} m | {' | '.join(cells)} | "
                         f"{th[0]:g}-{th[1]:g} s | {' / '.join(fails)} |")
    lines.append("")
    for style in CYCLE_STYLES:
        for n in ("surface", "thesis_swimmer"):
            if f"{n}/cycle_{style}_25m" in by:
                lines.append(f"![{style}, 25 m, {LABEL[n]}]"
                             f"({fig_dir.name}/cycle_{style}_25m_{n}.png)")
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
              "| style | pattern | " + " | ".join(f"time s ({n})" for n in names) + " |",
              "|---|---|" + "---|" * len(names)]
    for style, patterns in BREATHING.items():
        for i, p in enumerate(patterns):
            cells = [_fmt(_f(by[k][1].rows[i], "time_to_goal_s")) if k in by else "–"
                     for k in (f"{n}/breathing_{style}_100m" for n in names)]
            lines.append(f"| {style} | {p} | {' | '.join(cells)} |")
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
