"""Parameter sweeps of independent swims (the thesis' chapter 5): voxel resolution, cycle
duration and breathing pattern, each value one run (:func:`app.experiments.runs.swim_row`).

    spec = SweepSpec("cycle", "butterfly", (1.3, 1.4, 1.5), distance_m=25.0)
    result = run_sweep(spec, Path("out/cycle"), backend="local", workers=2)

The output folder holds ``sweep.json`` (the spec), ``results.csv`` (one row a run, in run
order, rewritten whole after each run finishes: an interrupted sweep keeps every finished row
and the same command resumes it), the plots (PNG), ``index.html`` and ``summary.json``. Every
run is checked before the first one starts (:func:`sim.swim.check_swim`), so a value
``simulate`` would refuse stops the sweep at once with its message; a run that diverges, flips
or misses is a ``failed`` row with its reason and the sweep goes on.
"""

from __future__ import annotations

import csv
import io
import json
import logging
import math
import queue
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from app.experiments.runs import COLUMNS, WALL_COLUMNS, swim_config, swim_row
from common.errors import StrokelabError
from common.files import atomic_write_text
from common.progress import Progress, report

log = logging.getLogger(__name__)

KINDS = ("voxels", "cycle", "breathing")
FORMAT = "strokelab-sweep/1"
MAX_RUNS = 10_000


@dataclass(frozen=True)
class SweepSpec:
    """One sweep: ``kind`` over ``values`` (voxels per axis, cycle seconds, or breathing
    pattern names) for ``style``, each run ``distance_m`` down the lane; the other parameters
    fixed (None: the style's or the water config's default)."""

    kind: str
    style: str
    values: tuple
    distance_m: float = 25.0
    fluid_model: str | None = None
    voxels_per_axis: int | None = None
    cycle_duration_s: float | None = None
    breathing: str | None = None
    # a water config file, or a sample config's name (water_long) [default: water.yaml]
    water: str | None = None
    joint_set: str | None = None  # of swimmer.yaml [default: the style's, or the swimmer's]
    lungs_preset: str | None = None  # of swimmer.yaml [default: its lungs_preset]

    def runs(self) -> list[dict[str, Any]]:
        """The runs' parameters (:data:`app.experiments.runs.PARAM_COLUMNS`), in order."""
        key = {"voxels": "voxels_per_axis", "cycle": "cycle_duration_s",
               "breathing": "breathing"}[self.kind]
        base = {"sweep": self.kind, "style": self.style, "goal_distance_m": self.distance_m,
                "cycle_duration_s": self.cycle_duration_s,
                "voxels_per_axis": self.voxels_per_axis, "fluid_model": self.fluid_model,
                "breathing": self.breathing, "water": self.water, "joint_set": self.joint_set,
                "lungs_preset": self.lungs_preset}
        return [{**base, "run": i, "value": v, key: v} for i, v in enumerate(self.values)]

    def to_json(self) -> dict:
        return {"format": FORMAT, **asdict(self), "values": list(self.values)}


@dataclass
class SweepResult:
    """What a sweep made: its rows (strings, as in the CSV), the files written, the summary."""

    spec: SweepSpec
    out: Path
    rows: list[dict[str, str]]
    files: list[Path] = field(default_factory=list)
    summary: dict[str, Any] = field(default_factory=dict)
    resumed: int = 0  # rows kept from an earlier, interrupted run of the same sweep


# --- values ------------------------------------------------------------------------------------


def parse_values(kind: str, values: str | None, range_: str | None) -> tuple:
    """``--values 1.2,1.3`` or ``--range 1.2:1.6:0.1`` (inclusive of B where the steps land on
    it) as the sweep's values: ints for voxels, seconds for cycle, names for breathing."""
    if kind not in KINDS:
        raise StrokelabError(f"sweep {kind!r}: choose one of {', '.join(KINDS)}")
    if (values is None) == (range_ is None):
        raise StrokelabError("give the values to sweep: --values A,B,C or --range A:B:STEP, "
                             "one of them")
    if values is not None:
        items = [v.strip() for v in values.split(",")]
        if not items or any(not v for v in items):
            raise StrokelabError(f"--values {values!r}: an empty value; give them separated by "
                                 "commas, like 1.2,1.3,1.4")
        if kind == "breathing":
            out: tuple = tuple(items)
        else:
            out = tuple(_number(kind, v, "--values") for v in items)
    else:
        if kind == "breathing":
            raise StrokelabError("--range: breathing patterns are names; give them with "
                                 "--values every_stroke,off,...")
        out = _range(kind, range_)
    if len(set(out)) != len(out):
        twice = sorted({str(v) for v in out if out.count(v) > 1})
        raise StrokelabError(f"--values: {', '.join(twice)} given twice; each value is one run")
    if len(out) > MAX_RUNS:
        raise StrokelabError(f"{len(out)} runs: more than {MAX_RUNS}; split the sweep")
    return out


def _number(kind: str, text: str, flag: str):
    try:
        x = float(text)
    except ValueError:
        raise StrokelabError(f"{flag}: {text!r} is not a number") from None
    if not math.isfinite(x):
        raise StrokelabError(f"{flag}: {text!r} is not a finite number")
    if kind == "voxels":
        if x != int(x):
            raise StrokelabError(f"{flag}: voxels per axis are whole numbers (got {text})")
        return int(x)
    return round(x, 9)


def _range(kind: str, text: str) -> tuple:
    parts = text.split(":")
    if len(parts) != 3:
        raise StrokelabError(f"--range {text!r}: give A:B:STEP, like 1.2:1.6:0.05")
    a, b, step = (_number("cycle", p, "--range") for p in parts)
    if step <= 0:
        raise StrokelabError(f"--range {text}: the step {step:g} must be above 0")
    if b < a:
        raise StrokelabError(f"--range {text}: inverted, the end {b:g} is below the start "
                             f"{a:g}; give A:B:STEP with A <= B")
    n = math.floor((b - a) / step + 1e-9) + 1
    if n > MAX_RUNS:
        raise StrokelabError(f"--range {text}: {n} runs, more than {MAX_RUNS}; a larger step")
    vals = [round(a + i * step, 9) for i in range(n)]
    if kind == "voxels":
        if any(v != int(v) for v in (a, b, step)):
            raise StrokelabError(f"--range {text}: voxels per axis are whole numbers")
        return tuple(int(v) for v in vals)
    return tuple(vals)


# --- checks ------------------------------------------------------------------------------------


def check(spec: SweepSpec) -> None:
    """Every run checked as ``simulate`` checks it, before any starts: the first refused value
    is an error naming it."""
    import pydantic

    from sim.swim import check_swim

    if spec.kind not in KINDS:
        raise StrokelabError(f"sweep {spec.kind!r}: choose one of {', '.join(KINDS)}")
    if not spec.values:
        raise StrokelabError("the sweep has no values")
    for p in spec.runs():
        what = f"{spec.kind} {p['value']}"
        try:
            check_swim(swim_config(p))
        except pydantic.ValidationError as e:
            first = e.errors()[0]
            raise StrokelabError(f"{what}: {'.'.join(map(str, first['loc']))}: "
                                 f"{first['msg']} (got {first.get('input')!r})") from None
        except StrokelabError as e:
            raise StrokelabError(f"{what}: {e}") from None


# --- the CSV -----------------------------------------------------------------------------------


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def rows_csv(rows: list[dict[str, str]]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in sorted(rows, key=lambda r: int(r["run"])):
        w.writerow({c: r.get(c, "") for c in COLUMNS})
    return buf.getvalue()


def read_rows(path: Path) -> list[dict[str, str]]:
    """The rows of a ``results.csv`` (strings, as written)."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames is None or list(reader.fieldnames) != list(COLUMNS):
            raise StrokelabError(f"{path}: not a strokelab results.csv of this version (its "
                                 "columns differ); give another --out")
        return list(reader)


def comparable(rows: list[dict[str, str]]) -> list[dict[str, str]]:
    """The rows without the wall-clock columns: what two machines' runs of a sweep share."""
    return [{k: v for k, v in r.items() if k not in WALL_COLUMNS} for r in rows]


# --- running -----------------------------------------------------------------------------------


def _kept_rows(spec: SweepSpec, out: Path) -> list[dict[str, str]]:
    """The rows an earlier run of this same sweep left in ``out`` (none for a new folder); an
    error when ``out`` holds another sweep."""
    meta, csv_path = out / "sweep.json", out / "results.csv"
    if not meta.exists():
        if csv_path.exists():
            raise StrokelabError(f"--out {out}: it holds a results.csv of no sweep.json; give "
                                 "another folder")
        return []
    try:
        old = json.loads(meta.read_text())
    except (OSError, ValueError) as e:
        raise StrokelabError(f"{meta}: unreadable ({e}); give another --out") from None
    if old != spec.to_json():
        what = f"a {old.get('kind')} sweep of {old.get('style')}" if isinstance(old, dict) \
            else "another sweep"
        raise StrokelabError(f"--out {out}: it holds {what} with other settings (see its "
                             "sweep.json); give another folder, or the same options to resume "
                             "it")
    if not csv_path.exists():
        return []
    rows = read_rows(csv_path)
    n = len(spec.values)
    return [r for r in rows if r["run"].isdigit() and int(r["run"]) < n]


def run_sweep(spec: SweepSpec, out: Path, backend: str = "local", workers: int | None = None,
              address: str | None = None, progress: Progress | None = None) -> SweepResult:
    """Run ``spec``'s runs that ``out`` does not hold yet on ``backend``, writing each row as
    it finishes; then the plots, the HTML page and the summary. Reports stage ``"runs"``."""
    from app.experiments.backends import check_backend, make_executor, next_done
    from app.experiments.plots import write_outputs

    check_backend(backend, workers, address)
    check(spec)
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise StrokelabError(f"--out {out}: cannot make the folder ({e.strerror or e})") from None
    kept = _kept_rows(spec, out)
    atomic_write_text(out / "sweep.json", json.dumps(spec.to_json(), indent=1) + "\n")
    rows = {int(r["run"]): r for r in kept}
    todo = [p for p in spec.runs() if p["run"] not in rows]
    total = len(spec.values)
    report(progress, "runs", len(rows), total)
    if kept:
        log.info("resuming %s: %d of %d runs already in results.csv", out, len(kept), total)
    if todo:
        done: queue.Queue = queue.Queue()
        ex = make_executor(backend, workers, address)
        try:
            jobs = [ex.submit(swim_row, p, on_done=done.put) for p in todo]
            for _ in jobs:
                job = next_done(done)
                if job.status == "done":
                    row = {c: _cell(job.result.get(c)) for c in COLUMNS}
                else:  # the worker itself failed (killed, out of memory): a row that says so
                    p = job.args[0]
                    row = {c: _cell(p.get(c)) for c in COLUMNS}
                    row.update(status="failed", error=job.error or job.status)
                rows[int(row["run"])] = row
                atomic_write_text(out / "results.csv", rows_csv(list(rows.values())))
                report(progress, "runs", len(rows), total)
        finally:
            ex.shutdown(cancel=True)
    elif not (out / "results.csv").exists():
        atomic_write_text(out / "results.csv", rows_csv([]))
    ordered = [rows[i] for i in sorted(rows)]
    result = SweepResult(spec, out, ordered, resumed=len(kept))
    result.files, result.summary = write_outputs(spec, ordered, out)
    return result

