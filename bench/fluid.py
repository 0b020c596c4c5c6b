"""Cost of the water: real-time factor per voxel resolution and drag model (``make bench``).

For each drag model and v voxels per axis, the relaxed swimmer starts prone at 1.5 m/s with
seeded random PD targets (new every 0.25 s), and ``World.step`` (mj_step1, water kernels,
mj_step2) is timed over simulated seconds; the same model is also stepped bare (``mj_step``, no
water, from the same start in short blocks so that it never reaches the pool floor). Prints a
table, writes ``bench/results/fluid.json``. One core: MuJoCo and the numba kernels are
single-threaded.

    python bench/fluid.py [--seconds 3] [--repeats 3] [--voxels 2 4 6 8 10 12 16 20]
"""

from __future__ import annotations

import argparse
import platform
import time
from pathlib import Path

import mujoco
import numpy as np
from record import write_results

from sim.body import build_body
from sim.config import SwimmerConfig, WaterConfig
from sim.pose import load_pose
from sim.world import PRONE_QUAT, World

RESULTS = Path(__file__).resolve().parent / "results" / "fluid.json"


def _start(world: World) -> None:
    world.place((10.0, 0.0, 0.0), PRONE_QUAT, load_pose(world.body, "relaxed"),
                velocity_m_s=(1.5, 0.0, 0.0))


def time_water(world: World, seconds: float, repeats: int, seed: int = 0) -> float:
    """Best wall-clock seconds per simulated second of World.step."""
    lo, hi = world.model.actuator_ctrlrange.T
    every = round(0.25 / world.dt_s)
    blocks = max(1, round(seconds / world.dt_s / every))
    best = np.inf
    for _ in range(repeats):
        rng = np.random.default_rng(seed)
        _start(world)
        world.step(5)  # warm: kernels compiled or loaded from cache
        t = time.perf_counter()
        for _ in range(blocks):
            world.data.ctrl[:] = rng.uniform(lo, hi)
            world.step(every)
        best = min(best, (time.perf_counter() - t) / (blocks * every * world.dt_s))
    return best


def time_bare(world: World, seconds: float, repeats: int) -> float:
    """Best wall-clock seconds per simulated second of a bare mj_step of the same model."""
    m, d = world.model, world.data
    _start(world)
    qpos, qvel, ctrl = d.qpos.copy(), d.qvel.copy(), d.ctrl.copy()
    block = 25  # 0.25 s: the body falls ~0.3 m, far from the floor
    n_blocks = max(1, round(seconds / m.opt.timestep / block))
    best = np.inf
    for _ in range(repeats):
        total = 0.0
        for _ in range(n_blocks):
            d.qpos[:], d.qvel[:], d.ctrl[:] = qpos, qvel, ctrl
            d.xfrc_applied[:] = 0.0
            mujoco.mj_forward(m, d)
            t = time.perf_counter()
            for _ in range(block):
                mujoco.mj_step(m, d)
            total += time.perf_counter() - t
        best = min(best, total / (n_blocks * block * m.opt.timestep))
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--voxels", type=int, nargs="+", default=[2, 4, 6, 8, 10, 12, 16, 20])
    args = ap.parse_args()

    body = build_body(SwimmerConfig.load())
    base = WaterConfig.load()
    rows = []
    print(f"strokelab water bench: dt = {base.timestep_s} s, {args.seconds} s simulated, "
          f"best of {args.repeats}, one core ({platform.processor() or platform.machine()})")
    print(f"{'model':8} {'v':>3} {'voxels':>7} {'patches':>8} {'RTF':>8} {'bare RTF':>9} "
          f"{'step us':>8} {'bare us':>8} {'ratio':>6}")
    for model in ("surface", "thesis"):
        for v in args.voxels:
            world = World(body, base.model_copy(update={"fluid_model": model,
                                                        "voxels_per_axis": v}))
            water_s = time_water(world, args.seconds, args.repeats)
            bare_s = time_bare(world, args.seconds, args.repeats)
            row = {
                "fluid_model": model, "voxels_per_axis": v,
                "voxels": 15 * v**3, "patches": 15 * 6 * v**2,
                "realtime_factor": 1.0 / water_s, "bare_realtime_factor": 1.0 / bare_s,
                "step_us": water_s * base.timestep_s * 1e6,
                "bare_step_us": bare_s * base.timestep_s * 1e6,
                "cost_ratio_to_bare": water_s / bare_s,
            }
            rows.append(row)
            print(f"{model:8} {v:3d} {row['voxels']:7d} {row['patches']:8d} "
                  f"{row['realtime_factor']:8.1f} {row['bare_realtime_factor']:9.1f} "
                  f"{row['step_us']:8.1f} {row['bare_step_us']:8.1f} "
                  f"{row['cost_ratio_to_bare']:6.2f}")
    write_results(RESULTS, "python bench/fluid.py " + " ".join(
        f"--{k} {' '.join(map(str, v)) if isinstance(v, list) else v}"
        for k, v in vars(args).items()), timestep_s=base.timestep_s, rows=rows)


if __name__ == "__main__":
    main()
