"""One run of a sweep: a swim, and its row of ``results.csv``.

A row holds the run's parameters, its outcome (``status`` ``ok`` or ``failed``, with ``error``
saying why: the simulation diverged, the swimmer flipped, hit a wall or missed the target, or
a config was refused), every figure of ``strokelab simulate --json``, and three wall-clock
columns (:data:`WALL_COLUMNS`) that differ between machines and runs; everything else is the
same wherever the run is made (the swim is deterministic).
"""

from __future__ import annotations

import math
import time
from typing import Any

from common.progress import Progress

# the run's parameters: the swept one and the others, as simulate was given them (None: the
# default of the style or the water config) and as the swim used them
PARAM_COLUMNS = ("run", "sweep", "value", "style", "goal_distance_m", "cycle_duration_s",
                 "voxels_per_axis", "fluid_model", "breathing", "water", "joint_set",
                 "lungs_preset")
# the figures of `strokelab simulate --json` (app/cli/swim.py SUMMARY_KEYS, less the parameters
# above) and the time to the goal (the thesis' figures 5.3-5.6: time_s of a run that reached it)
METRIC_COLUMNS = ("status", "error", "distance_m", "time_s", "reached_target", "stop_reason",
                  "mean_speed_mps", "speed_cv", "stroke_rate_cpm", "stroke_length_m", "cycles",
                  "max_roll_deg", "servo_work_j", "distance_per_kj", "time_to_goal_s")
# what depends on the machine and its load: left out when two sweeps' rows are compared
# (peak_rss_mb: the peak resident memory of the process that ran it, so far: a local pool's
# process is the run's own, a Ray worker's may have run others before)
WALL_COLUMNS = ("realtime_factor", "steps_per_s", "wall_s", "peak_rss_mb")
COLUMNS = PARAM_COLUMNS + METRIC_COLUMNS + WALL_COLUMNS
# stop reasons that make a run failed (its figures are kept, with the reason in `error`)
FAILED_STOPS = ("flipped", "wall", "missed")


def water_path(water: str | None):
    """A sweep's ``water``: a file, or the name of a water config of sample_configs
    (``water_long``), kept as a name so that a sweep's folder resumes from any checkout."""
    from pathlib import Path

    from common.paths import sample_configs_dir

    if water is None:
        return None
    if "/" not in water and not water.endswith((".yaml", ".yml")):
        return sample_configs_dir() / f"{water}.yaml"
    return Path(water)


def swim_config(params: dict[str, Any]):
    """The :class:`sim.swim.SwimConfig` of a run's ``params`` (:data:`PARAM_COLUMNS`)."""
    from sim.swim import SwimConfig

    return SwimConfig(style=params["style"], distance_m=params["goal_distance_m"],
                      cycle_duration_s=params.get("cycle_duration_s"),
                      voxels_per_axis=params.get("voxels_per_axis"),
                      fluid_model=params.get("fluid_model"), breathing=params.get("breathing"),
                      water=water_path(params.get("water")), joint_set=params.get("joint_set"),
                      lungs_preset=params.get("lungs_preset"))


def swim_row(params: dict[str, Any], progress: Progress | None = None) -> dict[str, Any]:
    """Swim ``params`` (the :data:`PARAM_COLUMNS`; ``goal_distance_m`` metres down the lane)
    and return its row (:data:`COLUMNS`). A refused config or a diverged simulation is a
    ``failed`` row with the message; nothing is raised for them, so the sweep goes on."""
    from common.errors import StrokelabError
    from sim.swim import simulate

    row = {c: params.get(c) for c in PARAM_COLUMNS}
    row.update({c: None for c in METRIC_COLUMNS + WALL_COLUMNS})
    wall = time.perf_counter()
    try:
        traj = simulate(swim_config(params), progress)
    except StrokelabError as e:
        row.update(status="failed", error=str(e), wall_s=time.perf_counter() - wall,
                   peak_rss_mb=_peak_rss_mb())
        return row
    s = traj.metadata["summary"]
    dt_s = float(traj.metadata["timestep_s"])
    row.update(
        cycle_duration_s=float(traj.metadata["cycle_duration_s"]),
        voxels_per_axis=int(s["voxels_per_axis"]), fluid_model=s["fluid_model"],
        breathing=s["breathing"], joint_set=s["joint_set"], lungs_preset=s["lungs_preset"],
        **{k: s.get(k) for k in METRIC_COLUMNS if k in s},
        time_to_goal_s=float(s["time_s"]) if s["reached_target"] else None,
        realtime_factor=s["realtime_factor"],
        steps_per_s=s["realtime_factor"] / dt_s if s["realtime_factor"] else None,
        wall_s=time.perf_counter() - wall, peak_rss_mb=_peak_rss_mb())
    stop = s.get("stop_reason")
    if stop in FAILED_STOPS:
        row.update(status="failed", error=f"{stop}: {s.get('stop_detail') or stop}")
    else:
        row.update(status="ok", error=None)
    for k, v in row.items():  # the CSV never holds a non-finite number
        if isinstance(v, float) and not math.isfinite(v):
            row[k] = None
    return row


def _peak_rss_mb() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux
