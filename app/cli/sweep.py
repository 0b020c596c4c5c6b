"""``strokelab sweep`` and ``optimize``: the thesis' parameter sweeps
(:mod:`app.experiments.sweep`) and CMA-ES on a style (:mod:`app.experiments.optimize`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from app.cli.options import (
    AddressOpt,
    BackendOpt,
    FluidOpt,
    JointSetOpt,
    JsonOpt,
    LungsOpt,
    WorkersOpt,
)
from app.cli.output import with_progress
from common.errors import Interrupted


def sweep(
    kind: Annotated[str, typer.Argument(
        help="What to sweep: voxels (voxels per axis), cycle (cycle duration, s) or breathing "
             "(pattern names of sample_configs/breathing.yaml, or off); thesis: the thesis' "
             "chapter 5, all of it (no --style or values).")],
    out: Annotated[Path, typer.Option(
        "--out", help="Folder for results.csv, the plots, index.html and summary.json; the "
                      "same command on the same folder resumes an interrupted sweep.")],
    style: Annotated[str | None, typer.Option(
        "--style", help="Style name or style YAML file.")] = None,
    docs: Annotated[Path | None, typer.Option(
        "--docs", help="thesis: also write this page (docs/experiments.md) from the rows, its "
                       "figures in a folder of its name beside it.")] = None,
    values: Annotated[str | None, typer.Option(
        "--values", help="The values, separated by commas: 6,8,10 or 1.2,1.3 or "
                         "butterfly_every_stroke,off.")] = None,
    range_: Annotated[str | None, typer.Option(
        "--range", help="A:B:STEP, B included where a step lands on it: 1.2:1.6:0.05.")] = None,
    distance: Annotated[float, typer.Option(
        "--distance", min=1.0, help="Metres each run swims down the lane.")] = 25.0,
    fluid: FluidOpt = None,
    voxels: Annotated[int | None, typer.Option(
        "--voxels", help="Voxels per axis of every run (not for a voxels sweep) [default: the "
                         "water config's].")] = None,
    cycle: Annotated[float | None, typer.Option(
        "--cycle", help="Cycle duration (s) of every run (not for a cycle sweep) [default: the "
                        "style's].")] = None,
    breathing: Annotated[str | None, typer.Option(
        "--breathing", help="Breathing pattern of every run (not for a breathing sweep) "
                            "[default: the style's].")] = None,
    water: Annotated[Path | None, typer.Option(
        "--water", help="Water and pool config [default: sample_configs/water.yaml; "
                        "sample_configs/water_long.yaml for the thesis' 100 m].")] = None,
    joint_set: JointSetOpt = None,
    lungs: LungsOpt = None,
    backend: BackendOpt = "local",
    workers: WorkersOpt = None,
    address: AddressOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Sweep one parameter over independent swims: results.csv (one row a run, every figure
    of simulate --json), plots, an HTML page, and the optimum beside the thesis' value."""
    from app.experiments.plots import summary_line
    from app.experiments.sweep import SweepSpec, parse_values, run_sweep
    from common.errors import StrokelabError

    if kind == "thesis":
        if joint_set is not None or lungs is not None:
            raise StrokelabError("--joint-set, --lungs: sweep thesis runs the thesis' own "
                                 "settings beside the defaults; leave them out")
        return _thesis(out, style, values, range_, docs, backend, workers, address, as_json)
    if style is None:
        raise StrokelabError("--style: give the style to sweep (a name or a style YAML file)")
    if docs is not None:
        raise StrokelabError("--docs: only for sweep thesis")
    vals = parse_values(kind, values, range_)
    fixed = {"voxels": voxels, "cycle": cycle, "breathing": breathing}
    if fixed.get(kind) is not None:
        raise StrokelabError(f"--{kind}: it is what this sweep varies; give its values with "
                             "--values or --range")
    spec = SweepSpec(kind, style, vals, distance_m=distance,
                     fluid_model=fluid.value if fluid else None, voxels_per_axis=voxels,
                     cycle_duration_s=cycle, breathing=breathing,
                     water=str(water.resolve()) if water else None, joint_set=joint_set,
                     lungs_preset=lungs)
    try:
        result = with_progress(f"sweep {kind} ({len(vals)} runs)", lambda progress: run_sweep(
            spec, out, backend=backend, workers=workers, address=address, progress=progress),
            quiet=as_json)
    except Interrupted:
        csv_path = out / "results.csv"
        kept = max(0, len(csv_path.read_text().splitlines()) - 1) if csv_path.exists() else 0
        typer.echo(f"strokelab: sweep interrupted: {kept} of {len(vals)} runs kept in "
                   f"{csv_path}; run the same command to resume", err=True)
        raise
    s = result.summary
    if as_json:
        typer.echo(json.dumps({"out": str(out), "resumed": result.resumed, **s},
                              allow_nan=False))
        return
    resumed = f" ({result.resumed} kept from before)" if result.resumed else ""
    typer.echo(f"sweep {kind} of {style}: {len(result.rows)} runs{resumed}; "
               f"{summary_line(s)}\nwrote {out}/results.csv, {out}/index.html")


def _thesis(out: Path, style, values, range_, docs, backend, workers, address,
            as_json: bool) -> None:
    from app.experiments.plots import summary_line
    from app.experiments.thesis import run_thesis
    from common.errors import StrokelabError

    given = [f for f, v in (("--style", style), ("--values", values), ("--range", range_))
             if v is not None]
    if given:
        raise StrokelabError(f"{', '.join(given)}: sweep thesis runs the thesis' own set; "
                             "leave them out")
    try:
        done = with_progress("sweep thesis", lambda progress: run_thesis(
            out, backend, workers, address, docs, progress), quiet=as_json)
    except Interrupted:
        typer.echo(f"strokelab: sweep thesis interrupted: the finished runs are kept under "
                   f"{out}; run the same command to resume", err=True)
        raise
    if as_json:
        typer.echo(json.dumps({e.folder: r.summary for e, r in done}, allow_nan=False))
        return
    for e, r in done:
        typer.echo(f"{e.folder} (figure {e.figure}): {summary_line(r.summary)}")
    if docs is not None:
        typer.echo(f"wrote {docs}")


def optimize(
    style: Annotated[str, typer.Option("--style", help="Style name or style YAML file to start "
                                                       "from.")],
    out: Annotated[Path, typer.Option(
        "--out", help="Folder for best_style.yaml, evaluations.csv, convergence.png, "
                      "report.json and index.html.")],
    objective: Annotated[str, typer.Option(
        "--objective", help="speed (mean m/s) or efficiency (metres per kJ of the servos' "
                            "work).")] = "speed",
    params: Annotated[str, typer.Option(
        "--params", help="What to search, comma-separated: cycle, breathing, poses (every "
                         "key-pose joint target, within the joint's limits).")] = "cycle,poses",
    budget: Annotated[int, typer.Option("--budget", help="Swims in all.")] = 48,
    distance: Annotated[float, typer.Option(
        "--distance", min=1.0, help="Metres each evaluation swims.")] = 15.0,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the search.")] = 1,
    popsize: Annotated[int | None, typer.Option(
        "--popsize", help="Candidates a generation [default: CMA-ES's, 4 + 3 ln n].")] = None,
    fluid: FluidOpt = None,
    joint_set: JointSetOpt = None,
    lungs: LungsOpt = None,
    backend: BackendOpt = "local",
    workers: WorkersOpt = None,
    address: AddressOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Optimise a style with CMA-ES (cycle, breathing, key-pose targets) for speed or
    efficiency; writes the best style (simulate --style FILE swims it) and the convergence."""
    from app.experiments.optimize import OptimizeSpec, summary_line
    from app.experiments.optimize import optimize as run

    spec = OptimizeSpec(style, objective, tuple(p.strip() for p in params.split(",")),
                        budget=budget, distance_m=distance, seed=seed, popsize=popsize,
                        fluid_model=fluid.value if fluid else None, joint_set=joint_set,
                        lungs_preset=lungs)
    result = with_progress(f"optimize {objective}", lambda progress: run(
        spec, out, backend=backend, workers=workers, address=address, progress=progress),
        quiet=as_json)
    rep = json.loads((out / "report.json").read_text())
    if as_json:
        typer.echo(json.dumps(rep, allow_nan=False))
        return
    typer.echo(f"{summary_line(rep)}\nwrote {result.best_style}, {out}/index.html")
