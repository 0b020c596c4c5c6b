"""What a swim achieved, measured from its Trajectory alone (so observed tracks can be measured
the same way): speed, its variation within cycles, stroke rate and length, roll.

The body's position is the midpoint of the hip keypoints, the hip "speedometer" of swimming
biomechanics.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sim.style import Style
from sim.trajectory import Trajectory


def hip_xy(traj: Trajectory) -> np.ndarray:
    """[T,2] horizontal position (m) of the hips' midpoint."""
    return 0.5 * (traj.keypoint("l_hip") + traj.keypoint("r_hip"))[:, :2]


def roll_deg(traj: Trajectory, segment: str = "pelvis") -> np.ndarray:
    """[T] roll (degrees) of a segment about the lane: 0 prone, +-180 supine (as
    ``World.roll_pitch_deg``). Prone, the left side up is positive; supine, the left side up
    brings it down from 180 (and the right side up, up from -180)."""
    q = traj.box_quat[:, traj.box_names.index(segment)]
    out = np.empty(len(q))
    R = np.empty(9)
    for i, qi in enumerate(q):
        mujoco.mju_quat2Mat(R, qi)
        front, left = R[[0, 3, 6]], R[[1, 4, 7]]
        out[i] = math.degrees(math.atan2(left[2], -front[2]))
    return out


def stroke_rate_cpm(traj: Trajectory, window: slice) -> float | None:
    """Dominant frequency (cycles per minute) of the left hand's motion along the heading,
    relative to the hips: the peak of its spectrum between 10 and 120 cycles per minute, refined
    by a parabola through the peak and its neighbours. None when the window is too short for a
    spectrum (fewer than 8 samples or less than one period of the slowest rate)."""
    t = traj.t[window]
    if len(t) < 8 or t[-1] - t[0] < 60.0 / 120:
        return None
    hips = 0.5 * (traj.keypoint("l_hip") + traj.keypoint("r_hip"))[window]
    head = traj.keypoint("head")[window]
    heading = head[:, :2] - hips[:, :2]
    norm = np.linalg.norm(heading, axis=1, keepdims=True)
    if not np.all(norm > 1e-9):
        return None
    heading /= norm
    s = np.einsum("ij,ij->i", (traj.keypoint("l_hand")[window] - hips)[:, :2], heading)
    s = (s - s.mean()) * np.hanning(len(s))
    dt = float(np.mean(np.diff(t)))
    n = 16 * len(s)  # zero padding for a fine grid
    power = np.abs(np.fft.rfft(s, n)) ** 2
    f = np.fft.rfftfreq(n, dt)
    band = np.flatnonzero((f >= 10 / 60) & (f <= 120 / 60))
    if len(band) == 0 or not np.any(power[band] > 0):
        return None
    k = int(band[np.argmax(power[band])])
    a, b, c = power[k - 1], power[k], power[k + 1]
    shift = 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else 0.0
    rate = float(60.0 * (f[k] + shift * (f[1] - f[0])))
    return rate if math.isfinite(rate) else None


def summarize(traj: Trajectory, style: Style, start: np.ndarray, reached: bool,
              realtime_factor: float) -> dict:
    """The summary of ``strokelab simulate`` (without the model keys the caller adds).

    Mean speed, its coefficient of variation and the stroke rate are taken over the whole
    cycles after the first (the start from rest is left out); with fewer than three cycles,
    over the whole swim. A figure that cannot be measured is None, and ``notes`` says why:
    every number in the summary is finite (it is written as JSON).
    """
    notes: list[str] = []
    xy = hip_xy(traj)
    cycles = int(traj.cycle[-1])
    if cycles >= 3:
        first = int(np.flatnonzero(traj.cycle >= 1)[0])
        last = int(np.flatnonzero(traj.cycle >= cycles)[0])  # start of the unfinished cycle
        window = slice(first, last + 1)
    else:
        window = slice(0, len(traj))
        notes.append(f"only {cycles} whole cycle{'s' if cycles != 1 else ''}: speed and stroke "
                     f"rate are taken over the whole swim, the start from rest included")
    t = traj.t[window]
    p = xy[window]
    duration = float(t[-1] - t[0]) if len(t) > 1 else 0.0
    mean_speed = speed_cv = None
    if duration > 0:
        path = np.linalg.norm(np.diff(p, axis=0), axis=1)
        speeds = path / np.diff(t)
        mean_speed = float(path.sum() / duration)
        if np.mean(speeds) > 0:
            speed_cv = float(np.std(speeds) / np.mean(speeds))
        else:
            notes.append("speed cv: the hips did not move")
    else:
        notes.append("mean speed and speed cv: the swim lasted no time")
    rate = stroke_rate_cpm(traj, window)
    if rate is None:
        notes.append("stroke rate: too short a swim for a spectrum of the hand's motion")
    length = None
    if rate is not None and rate > 0 and mean_speed is not None:
        length = mean_speed / (rate / 60.0)
    elif rate is not None or mean_speed is not None:
        notes.append("stroke length: needs both the speed and the stroke rate")
    ref = 0.0 if style.orientation == "prone" else 180.0
    roll_err = (roll_deg(traj) - ref + 180.0) % 360.0 - 180.0
    summary = {
        "style": style.name,
        "distance_m": float(np.linalg.norm(xy[-1] - xy[0])),
        "time_s": float(traj.t[-1]),
        "reached_target": bool(reached),
        "mean_speed_mps": mean_speed,
        "speed_cv": speed_cv,
        "stroke_rate_cpm": rate,
        "stroke_length_m": length,
        "cycles": cycles,
        "max_roll_deg": float(np.max(np.abs(roll_err))),
        "realtime_factor": float(realtime_factor),
    }
    for key, value in summary.items():  # a last guard: nothing non-finite goes out
        if isinstance(value, float) and not math.isfinite(value):
            summary[key] = None
            notes.append(f"{key}: not a finite number ({value})")
    summary["notes"] = notes
    return summary
