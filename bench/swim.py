"""Cost of a whole swim (controller, water, recording): real-time factor per style at v = 8
and 10 (``make bench``). Writes ``bench/results/swim.json``.

    python bench/swim.py [--seconds 10] [--voxels 8 10]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from record import write_results

from sim.style import available_styles
from sim.swim import SwimConfig, simulate

RESULTS = Path(__file__).resolve().parent / "results" / "swim.json"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--voxels", type=int, nargs="+", default=[8, 10])
    args = ap.parse_args()
    simulate(SwimConfig(style="front_crawl", seconds=0.1))  # warm: kernels compiled or loaded
    rows = []
    print(f"strokelab swim bench: {args.seconds} s simulated per run, surface drag, one core")
    print(f"{'style':14} {'v':>3} {'RTF':>7} {'wall s':>7} {'speed m/s':>9}")
    for style in available_styles():
        for v in args.voxels:
            t = time.perf_counter()
            traj = simulate(SwimConfig(style=style, seconds=args.seconds, voxels_per_axis=v))
            wall = time.perf_counter() - t
            s = traj.metadata["summary"]
            row = {"style": style, "voxels_per_axis": v, "simulated_s": args.seconds,
                   "wall_s": wall, "realtime_factor": args.seconds / wall,
                   "stepping_realtime_factor": s["realtime_factor"],
                   "mean_speed_mps": s["mean_speed_mps"]}
            rows.append(row)
            print(f"{style:14} {v:3d} {row['realtime_factor']:7.1f} {wall:7.2f} "
                  f"{row['mean_speed_mps']:9.2f}")
    write_results(RESULTS, f"python bench/swim.py --seconds {args.seconds} "
                           f"--voxels {' '.join(map(str, args.voxels))}", rows=rows)


if __name__ == "__main__":
    main()
