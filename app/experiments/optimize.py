"""Automatic optimisation of a style (the thesis' chapter 6): CMA-ES (the ``cma`` package) over
the cycle duration, the breathing pattern and the key-poses' joint targets, each within its
limits, for speed (mean m/s) or efficiency (metres per kilojoule of the servos' work,
``servo_work_j``: |torque x joint speed| over every joint, balance and steering included).

    spec = OptimizeSpec("butterfly", "speed", ("cycle", "poses"), budget=48, distance_m=15)
    result = optimize(spec, Path("out/opt"), backend="local", workers=2)

Every parameter is searched on [0, 1] (its range mapped linearly: a cycle within the human
range ``cycle_range_s``, a joint target within the joint's limits in the style's body, the
breathing pattern as one of the patterns of ``breathing.yaml`` or ``off``); a generation's
candidates are swum in parallel on the sweep's executors. A run that fails (diverges, flips,
misses the target, or does not reach it) scores worst. Seeded: the same spec gives the same
search. Writes ``best_style.yaml`` (loadable by ``simulate --style FILE``), ``evaluations.csv``,
``convergence.png``, ``report.json`` and ``index.html``.
"""

from __future__ import annotations

import base64
import copy
import csv
import io
import json
import logging
import math
import queue
from dataclasses import asdict, dataclass, field
from pathlib import Path

import yaml

from app.experiments.runs import swim_row
from common.errors import StrokelabError
from common.files import atomic_path, atomic_write_text
from common.progress import Progress, report

log = logging.getLogger(__name__)

OBJECTIVES = {"speed": ("mean_speed_mps", "m/s"), "efficiency": ("distance_per_kj", "m/kJ")}
PARAM_GROUPS = ("cycle", "breathing", "poses")
SIGMA0 = 0.15  # the first generation's spread, as a share of each parameter's range
# a joint target's spread relative to that (0.05 of the range, 7-10 degrees): many targets move
# at once, and together they disturb the stroke more than one cycle duration does
POSE_STD = 0.33
WORST = 1.0  # CMA-ES minimises -objective (< 0 for any swim that reached the goal)
OUTSIDE_PENALTY = 10.0  # per squared unit a candidate lies outside the [0, 1] box


@dataclass(frozen=True)
class OptimizeSpec:
    """What to optimise: ``style`` for ``objective`` over ``params`` (of :data:`PARAM_GROUPS`),
    ``budget`` swims of ``distance_m`` metres in all; ``seed`` fixes the search."""

    style: str
    objective: str = "speed"
    params: tuple[str, ...] = ("cycle", "poses")
    budget: int = 48
    distance_m: float = 15.0
    seed: int = 1
    popsize: int | None = None
    fluid_model: str | None = None
    joint_set: str | None = None  # of swimmer.yaml [default: the style's, or the swimmer's]
    lungs_preset: str | None = None  # of swimmer.yaml [default: its lungs_preset]


@dataclass
class Param:
    """One searched parameter: ``kind`` cycle, breathing or pose (key-pose ``where``, joint
    ``joint``), searched on [0, 1] mapped to [lo, hi]."""

    kind: str
    name: str
    lo: float
    hi: float
    start: float
    where: tuple = ()
    joint: str = ""
    choices: tuple[str, ...] = ()

    def x0(self) -> float:
        if self.kind == "breathing":
            return (self.choices.index(self.start) + 0.5) / len(self.choices)
        return (self.start - self.lo) / (self.hi - self.lo) if self.hi > self.lo else 0.5

    def value(self, x: float):
        x = min(max(float(x), 0.0), 1.0)
        if self.kind == "breathing":
            return self.choices[min(int(x * len(self.choices)), len(self.choices) - 1)]
        v = self.lo + x * (self.hi - self.lo)
        return round(v, 4) if self.kind == "cycle" else round(v, 2)


@dataclass
class OptimizeResult:
    spec: OptimizeSpec
    out: Path
    start: float | None
    best: float | None
    best_style: Path
    evaluations: list[dict] = field(default_factory=list)


# --- the parameters ----------------------------------------------------------------------------


def _style_data(style: str) -> tuple[dict, Path]:
    from sim.style import style_path

    path = style_path(style)
    try:
        return yaml.safe_load(path.read_text()), path
    except (OSError, yaml.YAMLError) as e:
        raise StrokelabError(f"--style {style}: cannot read it ({e})") from None


def parameters(spec: OptimizeSpec) -> tuple[list[Param], dict]:
    """The searched parameters of ``spec`` and the style's data they change."""
    from common import configio
    from sim.breathing import OFF, BreathingConfig, breathing_path
    from sim.config import SwimmerConfig
    from sim.style import body_for_style, load_style
    from sim.swim import SwimSettings

    bad = [p for p in spec.params if p not in PARAM_GROUPS]
    if bad or not spec.params:
        raise StrokelabError(f"--params {','.join(spec.params)}: choose from "
                             f"{', '.join(PARAM_GROUPS)} (comma-separated)")
    if spec.objective not in OBJECTIVES:
        raise StrokelabError(f"--objective {spec.objective!r}: choose one of "
                             f"{', '.join(OBJECTIVES)}")
    if spec.budget < 2:
        raise StrokelabError(f"--budget {spec.budget}: give at least 2 evaluations")
    data, _ = _style_data(spec.style)
    body = body_for_style(SwimmerConfig.load(), spec.style, spec.joint_set, spec.lungs_preset)
    style = load_style(spec.style, body)
    params: list[Param] = []
    if "cycle" in spec.params:
        lo, hi = SwimSettings.load().cycle_range_s
        c = style.cycle_duration_s
        params.append(Param("cycle", "cycle_duration_s", max(lo, 0.5 * c), min(hi, 2.0 * c), c))
    if "breathing" in spec.params:
        names = (OFF, *configio.load(BreathingConfig, breathing_path()).patterns)
        if style.breathing not in names:
            raise StrokelabError(f"--params breathing: the style breathes {style.breathing!r}, "
                                 "a pattern file; the search chooses among the named patterns "
                                 "of breathing.yaml, so name one in the style")
        params.append(Param("breathing", "breathing", 0, 1, style.breathing, choices=names))
    if "poses" in spec.params:
        dofs = {d.name: d for d in body.dofs}
        groups = [("key_poses", data["key_poses"])]
        if data.get("legs"):
            groups.append(("legs", data["legs"]["key_poses"]))
        for group, poses in groups:
            for i, kp in enumerate(poses):
                for joint, deg in (kp.get("targets") or {}).items():
                    dof = dofs.get(joint) or dofs.get(f"l_{joint}")
                    if dof is None:
                        continue  # load_style would have refused it; nothing to search
                    # the joint set's limits are degrees (swimmer.yaml), the body's radians:
                    # the round trip is an ulp off (-30 comes back -29.999999999999996, and
                    # a target at the limit fell outside [lo, hi]); rounded back to the
                    # degrees given
                    lo, hi = (round(math.degrees(v), 9) for v in dof.range_rad)
                    params.append(Param("pose", f"{group}[{i}].{kp.get('phase', i)}.{joint}",
                                        lo, hi, float(deg), where=(group, i), joint=joint))
    if not params:
        raise StrokelabError(f"--params {','.join(spec.params)}: nothing to search in "
                             f"{spec.style}")
    return params, data


def style_with(data: dict, params: list[Param], xs, header: str = "") -> str:
    """The style's YAML with ``params`` set to the values ``xs`` stand for."""
    d = copy.deepcopy(data)
    for p, x in zip(params, xs, strict=True):
        v = p.value(x)
        if p.kind == "cycle":
            d["cycle_duration_s"] = v
        elif p.kind == "breathing":
            d["breathing"] = v
        else:
            group, i = p.where
            poses = d["key_poses"] if group == "key_poses" else d["legs"]["key_poses"]
            poses[i]["targets"][p.joint] = v
    body = yaml.safe_dump(d, sort_keys=False, default_flow_style=None, width=100)
    return (header + body) if header else body


# --- the search --------------------------------------------------------------------------------


def _score(row: dict, objective: str) -> float | None:
    key = OBJECTIVES[objective][0]
    v = row.get(key)
    if row.get("status") != "ok" or not row.get("reached_target") or v is None:
        return None
    return float(v)


def _evaluate(ex, style_paths: list[Path], spec: OptimizeSpec) -> list[dict]:
    from app.experiments.backends import next_done

    done: queue.Queue = queue.Queue()
    jobs = [ex.submit(swim_row, {"run": i, "style": str(p), "goal_distance_m": spec.distance_m,
                                 "fluid_model": spec.fluid_model, "joint_set": spec.joint_set,
                                 "lungs_preset": spec.lungs_preset}, on_done=done.put)
            for i, p in enumerate(style_paths)]
    for _ in jobs:
        next_done(done)
    rows = []
    for job in jobs:
        if job.status == "done":
            rows.append(job.result)
        else:
            rows.append({"status": "failed", "error": job.error or job.status})
    return rows


def optimize(spec: OptimizeSpec, out: Path, backend: str = "local", workers: int | None = None,
             address: str | None = None, progress: Progress | None = None) -> OptimizeResult:
    """Search ``spec`` (see the module's docstring); reports stage ``"evaluations"``."""
    from app.experiments.backends import check_backend, make_executor

    check_backend(backend, workers, address)
    params, data = parameters(spec)
    import cma
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        (out / "candidates").mkdir(exist_ok=True)
    except OSError as e:
        raise StrokelabError(f"--out {out}: cannot make the folder ({e.strerror or e})") from None
    x0 = [p.x0() for p in params]
    # the [0, 1] box by clamping the decoded values and a penalty on the distance outside it
    # (pycma's own bounds handler does not take one-dimensional searches)
    opts = {"seed": spec.seed, "verbose": -9, "maxfevals": spec.budget,
            "CMA_stds": [POSE_STD if p.kind == "pose" else 1.0 for p in params]}
    if spec.popsize:
        opts["popsize"] = spec.popsize
    es = cma.CMAEvolutionStrategy(x0, SIGMA0, opts)
    evals: list[dict] = []
    ex = make_executor(backend, workers, address)
    best_f, best_x, best_s = math.inf, None, None
    try:
        start_path = out / "candidates" / "start.yaml"
        atomic_write_text(start_path, style_with(data, params, x0))
        start_row = _evaluate(ex, [start_path], spec)[0]
        start = _score(start_row, spec.objective)
        report(progress, "evaluations", 0, spec.budget)
        gen = 0
        while len(evals) < spec.budget and not es.stop():
            xs = es.ask()
            xs = xs[:spec.budget - len(evals)]
            paths = []
            for k, x in enumerate(xs):
                p = out / "candidates" / f"g{gen:03d}_{k:02d}.yaml"
                atomic_write_text(p, style_with(data, params, x))
                paths.append(p)
            rows = _evaluate(ex, paths, spec)
            fs = []
            for x, p, row in zip(xs, paths, rows, strict=True):
                s = _score(row, spec.objective)
                f = (WORST if s is None else -s) + OUTSIDE_PENALTY * float(
                    sum(max(0.0, -v) ** 2 + max(0.0, v - 1.0) ** 2 for v in x))
                fs.append(f)
                evals.append({"evaluation": len(evals), "generation": gen, "objective": s,
                              "status": row.get("status"), "error": row.get("error"),
                              "style": p.name,
                              **{q.name: q.value(v) for q, v in zip(params, x, strict=True)}})
                if f < best_f and s is not None:
                    best_f, best_x, best_s = f, list(x), s
                report(progress, "evaluations", len(evals), spec.budget)
            if len(xs) == es.popsize:
                es.tell(xs, fs)
            gen += 1
    finally:
        ex.shutdown(cancel=True)
    best = best_s  # the objective itself (the ranking adds the penalty outside the box)
    unit = OBJECTIVES[spec.objective][1]
    if best is None or (start is not None and best <= start):
        best_x, best = x0, start  # nothing better than the start: the start is the best
    header = (f"# strokelab optimize: {Path(spec.style).name} for {spec.objective} "
              f"({', '.join(spec.params)}), {len(evals)} evaluations of {spec.distance_m:g} m, "
              f"seed {spec.seed}\n# start {_fmt(start)} {unit}, best {_fmt(best)} {unit}\n")
    best_path = atomic_write_text(out / "best_style.yaml", style_with(data, params, best_x,
                                                                      header))
    result = OptimizeResult(spec, out, start, best, best_path, evals)
    _write_outputs(result, params, best_x, unit)
    return result


def _fmt(v) -> str:
    return "n/a" if v is None else f"{v:.4g}"


def _write_outputs(r: OptimizeResult, params: list[Param], best_x, unit: str) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from app.experiments.plots import png_bytes

    names = [p.name for p in params]
    cols = ["evaluation", "generation", "objective", "status", "error", "style", *names]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    w.writeheader()
    for e in r.evaluations:
        w.writerow({k: ("" if e.get(k) is None else e.get(k)) for k in cols})
    atomic_write_text(r.out / "evaluations.csv", buf.getvalue())

    fig = Figure(figsize=(6.4, 3.6), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    xs = [e["evaluation"] for e in r.evaluations if e["objective"] is not None]
    ys = [e["objective"] for e in r.evaluations if e["objective"] is not None]
    ax.plot(xs, ys, ".", color="#8aa", label="each evaluation")
    run, best = [], -math.inf
    for e in r.evaluations:
        if e["objective"] is not None:
            best = max(best, e["objective"])
        run.append(best if best > -math.inf else math.nan)
    ax.plot([e["evaluation"] for e in r.evaluations], run, "-", color="#2b7bb9",
            label="best so far")
    if r.start is not None:
        ax.axhline(r.start, color="#c0392b", ls=":", label="start")
    ax.set_xlabel("evaluation")
    ax.set_ylabel(f"{r.spec.objective} ({unit})")
    ax.set_title(f"CMA-ES on {Path(r.spec.style).name}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = png_bytes(fig)
    with atomic_path(r.out / "convergence.png") as tmp:
        tmp.write_bytes(png)

    changed = {p.name: {"start": p.start, "best": p.value(x)}
               for p, x in zip(params, best_x, strict=True) if p.value(x) != p.value(p.x0())}
    gain = None if (r.start is None or r.best is None or r.start == 0) else r.best / r.start - 1
    rep = {"spec": asdict(r.spec), "objective_unit": unit, "start": r.start, "best": r.best,
           "gain": gain, "evaluations": len(r.evaluations),
           "failed": sum(e["objective"] is None for e in r.evaluations),
           "best_style": str(r.best_style), "changed": changed}
    atomic_write_text(r.out / "report.json", json.dumps(rep, indent=1) + "\n")
    rows = "".join(f"<tr><td>{k}</td><td>{v['start']}</td><td>{v['best']}</td></tr>"
                   for k, v in changed.items())
    png_b64 = base64.b64encode(png).decode()
    atomic_write_text(r.out / "index.html", f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>strokelab optimize</title>
<style>body {{ font: 15px/1.45 system-ui, sans-serif; margin: 1.5rem auto; max-width: 60rem;
padding: 0 1rem; }} td, th {{ padding: 2px 8px; border-bottom: 1px solid #dde3ea; }}</style>
</head><body><h1>strokelab optimize: {Path(r.spec.style).name}, {r.spec.objective}</h1>
<p>{summary_line(rep)}</p><img alt="convergence" src="data:image/png;base64,{png_b64}">
<table><tr><th>parameter</th><th>start</th><th>best</th></tr>{rows}</table>
<p><a href="best_style.yaml">best_style.yaml</a> · <a href="evaluations.csv">evaluations.csv</a>
</p></body></html>
""")


def summary_line(rep: dict) -> str:
    u = rep["objective_unit"]
    g = "" if rep["gain"] is None else f" ({100 * rep['gain']:+.1f}%)"
    return (f"{rep['spec']['objective']}: start {_fmt(rep['start'])} {u}, best "
            f"{_fmt(rep['best'])} {u}{g} after {rep['evaluations']} evaluations "
            f"({rep['failed']} failed); {len(rep['changed'])} parameters changed")
