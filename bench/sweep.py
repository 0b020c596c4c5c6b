"""Sweep throughput (``strokelab sweep``): runs per minute with 1 and 2 workers, on the local
process pool and on a local Ray, and the ratios that say how it scales and what Ray costs.

Each configuration runs the same cycle sweep (``--runs`` butterfly swims of ``--distance`` m)
into a fresh folder; runs per minute = runs / wall time of :func:`run_sweep` (Ray's start and
stop included, and measured apart). Rows are checked identical across the four (up to the
wall-clock columns). Writes ``bench/results/sweep.json``.

    python bench/sweep.py [--runs 8] [--distance 10]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from record import write_results

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from app.experiments.sweep import SweepSpec, comparable, read_rows, run_sweep  # noqa: E402

RESULTS = REPO / "bench" / "results" / "sweep.json"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--distance", type=float, default=10.0)
    a = ap.parse_args()
    values = tuple(round(0.9 + 0.05 * i, 3) for i in range(a.runs))
    spec = SweepSpec("cycle", "butterfly", values, distance_m=a.distance)
    figures: dict[str, dict] = {}
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        for backend in ("local", "ray"):
            for workers in (1, 2):
                name = f"{backend}_{workers}"
                out = Path(tmp) / name
                t = time.perf_counter()
                res = run_sweep(spec, out, backend=backend, workers=workers)
                wall = time.perf_counter() - t
                r = read_rows(out / "results.csv")
                rows[name] = comparable(r)
                per_run = sum(float(x["wall_s"]) for x in r) / len(r)
                figures[name] = {"wall_s": round(wall, 2), "runs": len(res.rows),
                                 "runs_per_min": round(60 * len(res.rows) / wall, 2),
                                 "mean_run_wall_s": round(per_run, 3)}
                print(f"{name}: {len(res.rows)} runs in {wall:.1f} s = "
                      f"{figures[name]['runs_per_min']:.1f} runs/min (a run's own wall time "
                      f"{per_run:.2f} s)")
        t = time.perf_counter()
        import ray

        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
        start_s = time.perf_counter() - t
        t = time.perf_counter()
        ray.shutdown()
        stop_s = time.perf_counter() - t
    same = all(v == rows["local_1"] for v in rows.values())
    ratios = {
        "local_2_over_1": round(figures["local_2"]["runs_per_min"]
                                / figures["local_1"]["runs_per_min"], 2),
        "ray_2_over_1": round(figures["ray_2"]["runs_per_min"]
                              / figures["ray_1"]["runs_per_min"], 2),
        "ray_over_local_2": round(figures["ray_2"]["runs_per_min"]
                                  / figures["local_2"]["runs_per_min"], 2),
    }
    overhead = {w: round(figures[f"ray_{w}"]["wall_s"] - figures[f"local_{w}"]["wall_s"], 2)
                for w in (1, 2)}
    print(f"scaling 1 -> 2 workers: local x{ratios['local_2_over_1']}, ray "
          f"x{ratios['ray_2_over_1']}; ray / local at 2 workers x{ratios['ray_over_local_2']} "
          f"(ray's own start {start_s:.1f} s, stop {stop_s:.1f} s; a sweep's extra wall time on "
          f"ray: {overhead[1]:+.1f} s at 1 worker, {overhead[2]:+.1f} s at 2); identical rows: "
          f"{same}")
    write_results(RESULTS, f"python bench/sweep.py --runs {a.runs} --distance {a.distance:g}",
                  spec={"kind": "cycle", "style": "butterfly", "values": list(values),
                        "distance_m": a.distance},
                  configs=figures, ratios=ratios, ray_start_s=round(start_s, 2),
                  ray_stop_s=round(stop_s, 2), ray_extra_wall_s=overhead,
                  identical_rows=same)


if __name__ == "__main__":
    main()
