"""Kinematics of a simulated stroke against published technique (issue 11): the measuring
instrument the reference strokes are tuned against (``strokelab kinematics``,
``tests/sim/test_kinematics.py``).

Every measure is a pure function of a :class:`Stroke`, the Trajectory's events and cycles found
once by :func:`prepare`. The events are those of the comparison's own detector
(:mod:`app.analysis.events`) on the 3D keypoints seen from the side (x along the lane, z up,
heights above the water known), and the arm phases are cut by :func:`app.analysis.phases.
cut_phases`, so that these measures and the comparison agree on what a phase is.

Conventions:

- **Cycles**: the left arm's, cut at the event that starts the style's first ``analysis_phases``
  phase (crawl, backstroke, butterfly: hand entry; breaststroke: start of the outsweep). Only
  whole cycles whose start has the head at least ``start_m`` (5 m) from where it started are
  measured (the start from rest is left out).
- **Left side** unless a measure says otherwise.
- Angles in degrees, lengths in metres, shares of the cycle in per cent.
- An event that a measure needs and that is missing in one of the measured cycles raises
  :class:`MeasureError` naming the event and the cycle: a missing figure is never a NaN.

Sources of the target ranges are given at each measure; ``TARGETS`` holds the issue's ranges
as data, for the table and the tests.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from app.analysis.angles import sagittal_frame
from app.analysis.cycles import stroke_period
from app.analysis.events import Events, detect_events, event_words
from app.analysis.phases import PhaseCut, PhasePlan, cut_phases
from app.analysis.signals import trunk_length
from common.errors import StrokelabError
from common.rotations import quat_to_matrix

START_M = 5.0  # cycles are measured once the head is this far from where it started


class MeasureError(StrokelabError, ValueError):
    """A measure cannot be taken: an event it needs is missing (the message says which, in
    which cycle), or the swim has no whole cycle to measure."""


# ----------------------------------------------------------------------------------------------
# The stroke: events and cycles, found once


@dataclass(frozen=True)
class Stroke:
    """A Trajectory with its events and its measured cycles.

    ``cut``: the left arm's cycles and the style's phases (every phase of the style, none
    merged: a phase whose event is missing is an error of the measure that needs it);
    ``cycles``: the indices of ``cut``'s cycles that are measured (after ``start_m``);
    ``supine``: a backstroke swimmer (roll is then measured in its own left/right)."""

    traj: Any  # sim.trajectory.Trajectory
    style: str
    phases: tuple[tuple[str, str], ...]
    supine: bool
    names: tuple[str, ...]
    t: np.ndarray
    points: np.ndarray  # [T,K,2] sagittal (x' forward, z up), as the detector saw them
    period_s: float
    events: Events
    cut: PhaseCut
    cycles: tuple[int, ...]
    travel: np.ndarray  # [2] unit horizontal direction of travel over the measured cycles

    def bounds(self, c: int) -> tuple[float, float]:
        """(start, end) s of measured cycle ``c`` (an index into ``cut``)."""
        return float(self.cut.starts[c, 0]), float(self.cut.ends[c])

    def kp(self, name: str) -> np.ndarray:
        """[T,3] one keypoint (pool frame, m)."""
        return np.asarray(self.traj.keypoints[:, self.names.index(name)], dtype=float)

    def window(self) -> tuple[float, float]:
        """From the first measured cycle's start to the last one's end (s)."""
        return self.bounds(self.cycles[0])[0], self.bounds(self.cycles[-1])[1]

    def mask(self, a: float, b: float) -> np.ndarray:
        """[T] samples with a <= t < b."""
        return (self.t >= a) & (self.t < b)

    @property
    def left(self) -> np.ndarray:
        """[2] the horizontal unit vector to the left of the direction of travel."""
        return np.array([-self.travel[1], self.travel[0]])


def style_of(traj) -> Any:
    """The :class:`sim.style.Style` a Trajectory was swum with: the file its config names,
    else the style of its name."""
    from sim.body import build_body
    from sim.config import SwimmerConfig
    from sim.style import load_style

    meta = traj.metadata or {}
    name = ((meta.get("config") or {}).get("swim") or {}).get("style") or meta.get("style")
    if not name:
        raise MeasureError("the trajectory does not say which style it swims (no metadata "
                           "style); give the style's analysis phases")
    body = build_body(SwimmerConfig.load())
    try:
        return load_style(name, body)
    except StrokelabError:
        if Path(str(name)).suffix in (".yaml", ".yml") and meta.get("style"):
            return load_style(meta["style"], body)
        raise


def prepare(traj, phases: tuple[tuple[str, str], ...] | None = None,
            orientation: str | None = None, start_m: float = START_M) -> Stroke:
    """Events, period and measured cycles of ``traj``. ``phases`` (the style's
    ``analysis_phases``: (name, starting event) in cycle order) and ``orientation`` (prone or
    supine) default to those of the style the trajectory was swum with."""
    if phases is None or orientation is None:
        style = style_of(traj)
        phases = style.analysis_phases if phases is None else phases
        orientation = style.orientation if orientation is None else orientation
    phases = tuple((str(n), str(e)) for n, e in phases)
    if not phases:
        raise MeasureError("the style names no analysis_phases: the cycles start at the first "
                           "phase's event")
    names = tuple(traj.keypoint_names)
    t = np.asarray(traj.t, dtype=float)
    pts = sagittal_frame(traj.keypoints, names)
    period = stroke_period(t, pts, names)
    events = detect_events(t, pts, names, period, height=np.asarray(traj.keypoints)[..., 2])
    plan = PhasePlan(tuple(n for n, _ in phases), tuple(e for _, e in phases), ())
    cut = cut_phases(events, plan, "l")
    first = f"l_{phases[0][1]}"
    if cut.count == 0:
        raise MeasureError(f"no whole cycle: the {event_words(first)} ({first}) was found "
                           f"{events.count(first)} time(s) in {t[-1] - t[0]:.1f} s")
    head = np.asarray(traj.keypoints[:, names.index("head"), :2], dtype=float)
    gone = np.linalg.norm(head - head[0], axis=1)
    starts = cut.starts[:, 0]
    at = np.interp(starts, t, gone)
    cycles = tuple(int(c) for c in np.flatnonzero(at >= start_m))
    if not cycles:
        raise MeasureError(f"none of the {cut.count} whole cycles starts with the head "
                           f"{start_m:g} m from its start (it swam {gone.max():.1f} m)")
    a, b = float(starts[cycles[0]]), float(cut.ends[cycles[-1]])
    hips = 0.5 * (traj.keypoints[:, names.index("l_hip"), :2]
                  + traj.keypoints[:, names.index("r_hip"), :2])
    d = np.array([np.interp(b, t, hips[:, k]) - np.interp(a, t, hips[:, k]) for k in (0, 1)])
    n = float(np.linalg.norm(d))
    travel = d / n if n > 1e-9 else np.array([1.0, 0.0])
    meta = traj.metadata or {}
    return Stroke(traj=traj, style=str(meta.get("style", "")), phases=phases,
                  supine=orientation == "supine", names=names, t=t, points=pts,
                  period_s=float(period), events=events, cut=cut, cycles=cycles,
                  travel=travel)


def _first_in(s: Stroke, name: str, a: float, b: float, k: int) -> float:
    """The first ``name`` event in [a, b) of measured cycle number ``k``; an error naming the
    event and the cycle if there is none."""
    times = s.events[name]
    inside = times[(times >= a) & (times < b)]
    if inside.size == 0:
        raise MeasureError(f"{s.style or 'stroke'}: no {event_words(name)} ({name}) in cycle "
                           f"{k} ({a:.2f}-{b:.2f} s)")
    return float(inside[0])


# ----------------------------------------------------------------------------------------------
# Results


@dataclass(frozen=True)
class PerCycle:
    """One figure per measured cycle, and their median."""

    values: tuple[float, ...]
    unit: str

    @property
    def median(self) -> float:
        return float(np.median(self.values))

    @property
    def mean(self) -> float:
        return float(np.mean(self.values))


def _pc(values, unit: str) -> PerCycle:
    return PerCycle(tuple(float(v) for v in values), unit)


# ----------------------------------------------------------------------------------------------
# Geometry


def included_angle_deg(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """[T] the angle at ``b`` (deg) between b->a and b->c, points [T,3]: 180 in a straight line
    (the elbow's included angle with a = shoulder, b = elbow, c = wrist)."""
    u, v = np.asarray(a) - b, np.asarray(c) - b
    cos = (u * v).sum(-1) / (np.linalg.norm(u, axis=-1) * np.linalg.norm(v, axis=-1))
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


_SIGNS = np.array(list(itertools.product((-1, 1), repeat=3)), dtype=float)


def box_corners(center_w: np.ndarray, R: np.ndarray, half: np.ndarray) -> np.ndarray:
    """The 8 corners [...,8,3] of boxes with centres ``center_w`` [...,3] (world), rotations
    ``R`` [...,3,3] and half sizes ``half`` [...,3]."""
    local = _SIGNS * np.asarray(half)[..., None, :]  # [...,8,3]
    return np.asarray(center_w)[..., None, :] + np.einsum("...ij,...kj->...ki", R, local)


def submerged_volume(corners: np.ndarray, water_z: float = 0.0) -> float:
    """Exact volume of a box (its 8 corners [8,3]) below the plane z = ``water_z``, by
    clipping it into a convex polytope: the corners below plus the crossings of the plane with
    the segments between corners above and below. (Every such segment lies in the convex box,
    so crossings of face or space diagonals fall inside the section and leave the hull as the
    edges make it.)"""
    from scipy.spatial import ConvexHull, QhullError

    below = corners[:, 2] <= water_z
    if below.all():
        return float(ConvexHull(corners).volume)
    if not below.any():
        return 0.0
    pts = list(corners[below])
    for i, j in itertools.combinations(range(8), 2):
        if below[i] == below[j]:
            continue
        zi, zj = corners[i, 2] - water_z, corners[j, 2] - water_z
        pts.append(corners[i] + zi / (zi - zj) * (corners[j] - corners[i]))
    try:
        return float(ConvexHull(np.array(pts)).volume)
    except QhullError:  # a degenerate sliver (all points on the plane)
        return 0.0


def volume_above_water_fraction(box_pos: np.ndarray, box_quat: np.ndarray,
                                half: np.ndarray) -> np.ndarray:
    """[T] the share (0..1) of the boxes' total volume above z = 0, each box by its exact
    clipped volume: boxes [T,B,3] centres, [T,B,4] quaternions, [B,3] half sizes."""
    half = np.asarray(half, dtype=float)
    corners = box_corners(box_pos, quat_to_matrix(box_quat), half[None])  # [T,B,8,3]
    vol = 8.0 * np.prod(half, axis=1)  # [B]
    z = corners[..., 2]
    under = np.where((z <= 0).all(-1), vol[None], 0.0)  # whole boxes under water
    for i, b in zip(*np.nonzero((z <= 0).any(-1) & (z > 0).any(-1)), strict=True):
        under[i, b] = submerged_volume(corners[i, b])
    return 1.0 - under.sum(1) / vol.sum()


# ----------------------------------------------------------------------------------------------
# The measures


def elbow_at_deepest(s: Stroke, side: str = "l") -> PerCycle:
    """Elbow included angle (deg; 180 straight) between shoulder->elbow and elbow->wrist in 3D,
    at the hand's deepest point of each cycle: its lowest sample below the water (pool z).

    Not the detector's ``deepest`` (the hand's lowest point *below its shoulder*, for a view
    without the water line): a rolling body moves the shoulder, and in today's backstroke the
    two can differ by tens of degrees (measured on backstroke before issue 11's rework: 180
    below the shoulder, 154 at the lowest z). The depth of the pull
    is a depth in the water, as coaches and the papers below mean it.

    Published: a high-elbow catch bends the elbow to about 90-120 deg at the deepest point of
    the pull in front crawl (Maglischo 2003, Swimming Fastest, ch. 7: the elbow flexed about
    90-100 deg at the end of the insweep; issue 11: 90-120, target 90-130); butterfly's pull
    likewise (issue 11's target 90-140)."""
    sh, el, wr = s.kp(f"{side}_shoulder"), s.kp(f"{side}_elbow"), s.kp(f"{side}_wrist")
    hand = s.kp(f"{side}_hand") if f"{side}_hand" in s.names else wr
    angle = included_angle_deg(sh, el, wr)
    out = []
    for c in s.cycles:
        i = np.flatnonzero(s.mask(*s.bounds(c)))
        out.append(angle[i[np.argmin(hand[i, 2])]])
    return _pc(out, "deg")


@dataclass(frozen=True)
class Roll:
    """Per cycle, the largest roll toward each side (deg, signed: the swimmer's left side up
    positive, prone or supine alike), and their medians."""

    left_up: PerCycle  # each cycle's largest angle (left side up: positive)
    right_up: PerCycle  # each cycle's least (right side up: negative)

    @property
    def left_deg(self) -> float:
        return self.left_up.median

    @property
    def right_deg(self) -> float:
        return self.right_up.median


def roll_series_deg(s: Stroke, left: str, right: str) -> np.ndarray:
    """[T] the roll (deg) of the line ``right`` -> ``left`` (keypoints) about the direction of
    travel, from horizontal: its angle in the plane across the lane, between the line and the
    water, positive with the swimmer's left point up. A supine swimmer's left lies to the
    right of its travel: measured in its own left and right, a symmetric roll reads +X / -X as
    a prone one does."""
    v = s.kp(left) - s.kp(right)
    across = v[:, :2] @ s.left * (-1.0 if s.supine else 1.0)
    return np.degrees(np.arctan2(v[:, 2], across))


def roll(s: Stroke, segment: str = "shoulder") -> Roll:
    """Shoulder roll (``segment="shoulder"``: the line r_shoulder -> l_shoulder) or hip roll
    (``"hip"``: r_hip -> l_hip) about the direction of travel (the hips' horizontal progress
    over the measured cycles), per cycle its largest angle toward each side (deg, signed).

    Published: front crawl shoulder roll about 45-60 deg each side, hips about 18-25 less
    than the shoulders, swimmers roll their shoulders significantly more than their hips
    (Psycharakis & Sanders 2010, Body roll in swimming: a review, J Sports Sci 28(3);
    Psycharakis & Sanders 2008, Med Sci Sports Exerc 40:2129, 200 m front crawl); backstroke
    about 48-52 deg, symmetric (issue 11's figure; the review notes backstroke roll is little
    studied)."""
    if segment not in ("shoulder", "hip"):
        raise ValueError(f"roll of 'shoulder' or 'hip', not {segment!r}")
    r = roll_series_deg(s, f"l_{segment}", f"r_{segment}")
    hi, lo = [], []
    for c in s.cycles:
        sel = s.mask(*s.bounds(c))
        hi.append(r[sel].max())
        lo.append(r[sel].min())
    return Roll(_pc(hi, "deg"), _pc(lo, "deg"))


def kick_times(s: Stroke, together: float = 0.08) -> np.ndarray:
    """The downbeats of the kick (s): the ``kick_down`` events of both legs (the ankle's lowest
    point against the hip), where a downbeat of one leg within ``together`` of a cycle of the
    other's is one kick of both legs (butterfly's dolphin kick: the legs beat together; crawl's
    alternate ones lie a sixth of a cycle apart or more)."""
    both = np.sort(np.r_[s.events["l_kick_down"], s.events["r_kick_down"]])
    kept: list[float] = []
    for x in both:
        if kept and x - kept[-1] < together * s.period_s:
            continue
        kept.append(float(x))
    return np.array(kept)


def kicks_per_cycle(s: Stroke) -> PerCycle:
    """Kicks per arm cycle: downbeats of either leg (:func:`kick_times`) in each cycle.

    Published: front crawl most often a six-beat kick (Maglischo 2003 ch. 7; two- and four-beat
    kicks are used in distance swimming); backstroke six-beat (Maglischo 2003 ch. 8); butterfly
    two kicks per arm cycle (Maglischo 2003 ch. 9; Chollet et al. 2006, Int J Sports Med 27:322,
    two undulations per cycle)."""
    k = kick_times(s)
    return _pc([np.count_nonzero((k >= a) & (k < b))
                for a, b in (s.bounds(c) for c in s.cycles)], "kicks")


@dataclass(frozen=True)
class KneeRange:
    """Knee flexion (deg, 0 straight) per cycle: its least and its greatest."""

    min: PerCycle
    max: PerCycle

    @property
    def range_deg(self) -> float:
        """The median per-cycle range, max - min."""
        return float(np.median(np.subtract(self.max.values, self.min.values)))


def knee_flexion(s: Stroke, side: str = "l") -> KneeRange:
    """Knee flexion per cycle from the joint angle ``{side}_knee_flexion``: its least and its
    greatest (deg). In breaststroke the greatest is the knee at the end of the leg recovery.

    Published: dolphin kick knee flexion about 70 deg at its greatest (Wadrzyk et al. 2017,
    Human Movement 18(4):27, KFmax 71 +- 9 deg in underwater dolphin kicks; issue 11: about
    70); breaststroke knee flexed to about 135-140 deg at the end of the leg recovery (issue
    11; target at least 110)."""
    name = f"{side}_knee_flexion"
    joints = list(s.traj.joint_names)
    if name not in joints:
        raise MeasureError(f"the trajectory has no joint {name!r} (joints: "
                           f"{', '.join(j for j in joints if 'knee' in j) or 'none with knee'})")
    q = np.degrees(np.asarray(s.traj.joint_angles)[:, joints.index(name)])
    lo, hi = [], []
    for c in s.cycles:
        sel = s.mask(*s.bounds(c))
        lo.append(q[sel].min())
        hi.append(q[sel].max())
    return KneeRange(_pc(lo, "deg"), _pc(hi, "deg"))


@dataclass(frozen=True)
class TimeMean:
    """A time mean over the measured cycles, and each cycle's."""

    mean: float
    per_cycle: PerCycle


def _time_mean(s: Stroke, x: np.ndarray, unit: str) -> TimeMean:
    a, b = s.window()
    per = [float(np.mean(x[s.mask(*s.bounds(c))])) for c in s.cycles]
    return TimeMean(float(np.mean(x[s.mask(a, b)])), _pc(per, unit))


def volume_above_water(s: Stroke) -> TimeMean:
    """The share of the body's volume above the water (%), time mean over the measured
    cycles: each box's exact volume above z = 0 (clipped by the plane), summed and divided by
    the boxes' total volume (each box weighted by its geometric volume).

    Published: a human floats with a few per cent of the body above water: whole-body density
    about 940-1000 kg/m^3 between full and empty lungs (issue 11) against pool water 996-997
    kg/m^3 gives at most 1 - 940/997 = 5.7%."""
    tr = s.traj
    frac = volume_above_water_fraction(tr.box_pos, tr.box_quat, tr.box_half_size)
    return _time_mean(s, 100.0 * frac, "%")


def trunk_incline(s: Stroke) -> TimeMean:
    """Trunk incline (deg, positive head up): the line from the hips' midpoint to the
    shoulders' midpoint against the horizontal, time mean over the measured cycles.

    Published: near level in front crawl (issue 11: within 8 deg of level; elite swimmers
    keep the body nearly horizontal, Maglischo 2003 ch. 14, body position)."""
    sh = 0.5 * (s.kp("l_shoulder") + s.kp("r_shoulder"))
    hp = 0.5 * (s.kp("l_hip") + s.kp("r_hip"))
    d = sh - hp
    deg = np.degrees(np.arctan2(d[:, 2], np.linalg.norm(d[:, :2], axis=1)))
    return _time_mean(s, deg, "deg")


@dataclass(frozen=True)
class PhaseShares:
    """The style's arm phases (left arm), each one's share of the cycle (%): the mean over the
    measured cycles, and per cycle."""

    names: tuple[str, ...]
    mean_pct: tuple[float, ...]
    per_cycle: tuple[tuple[float, ...], ...]


def arm_phase_shares(s: Stroke) -> PhaseShares:
    """Each of the style's ``analysis_phases`` (crawl: entry / pull / push / recovery) as a
    share of the cycle, cut by the comparison's :func:`app.analysis.phases.cut_phases` at the
    left arm's events; every phase must be found in every measured cycle.

    Published: Chollet, Chalies & Chatard (2000) Int J Sports Med 21:54, front crawl: entry and
    catch (entry to the start of the hand's backward movement), pull (to the hand under the
    shoulder), push (to the exit), recovery (to the next entry); elite sprint 35/22/14/28
    (issue 11's figures)."""
    rows = []
    for k, c in enumerate(s.cycles):
        a, b = s.bounds(c)
        row = s.cut.starts[c]
        for j in np.flatnonzero(~np.isfinite(row)):
            name = f"l_{s.cut.plan.events[j]}"
            raise MeasureError(f"{s.style}: no {event_words(name)} ({name}) after the "
                               f"{s.cut.plan.names[j - 1]} phase's start in cycle {k} "
                               f"({a:.2f}-{b:.2f} s): the {s.cut.plan.names[j]} phase is "
                               "missing")
        rows.append(tuple(float(x) for x in 100.0 * np.diff(np.r_[row, b]) / (b - a)))
    mean = tuple(float(np.mean([r[j] for r in rows])) for j in range(len(s.phases)))
    return PhaseShares(tuple(n for n, _ in s.phases), mean, tuple(rows))


@dataclass(frozen=True)
class Coordination:
    """Index of coordination (% of the cycle): per measured cycle (the mean of its two lags),
    the left-to-right and right-to-left lags, and the mean."""

    per_cycle: PerCycle
    left_to_right: PerCycle
    right_to_left: PerCycle

    @property
    def mean(self) -> float:
        return self.per_cycle.mean


def _nearest(times: np.ndarray, x: float, within: float) -> float | None:
    if times.size == 0:
        return None
    i = int(np.argmin(np.abs(times - x)))
    return float(times[i]) if abs(times[i] - x) <= within else None


def index_of_coordination(s: Stroke) -> Coordination:
    """Index of coordination IdC (Chollet, Chalies & Chatard 2000, Int J Sports Med 21:54):
    the lag between the end of one arm's propulsion (the end of its push: its exit) and the
    start of the other arm's propulsion (the start of its pull: its ``sweep_start``), as %
    of the cycle, ``100 (exit_A - pull_start_B) / cycle``: negative when a gap leaves the body
    without propulsion (catch-up), 0 opposition, positive superposition. Per measured cycle:
    the left exit with the right pull start nearest it, and the right exit that follows with
    the left pull start nearest it; IdC is the mean of the two.

    Published: elite front crawl sprinters near 0 to slightly positive; elite middle distance
    -9.6 +- 7.1% (issue 11's figure; Chollet et al. 2000 found IdC rising with speed from
    catch-up toward superposition). Target: -20 to 0."""
    lr, rl = [], []
    half = 0.5 * s.period_s
    for k, c in enumerate(s.cycles):
        a, b = s.bounds(c)
        cyc = b - a
        e_l = _first_in(s, "l_exit", a, b, k)
        p_r = _nearest(s.events["r_sweep_start"], e_l, half)
        if p_r is None:
            raise MeasureError(f"{s.style}: no {event_words('r_sweep_start')} (r_sweep_start) "
                               f"within half a cycle of the left exit at {e_l:.2f} s (cycle {k})")
        e_r = _first_in(s, "r_exit", e_l, e_l + cyc, k)
        p_l = _nearest(s.events["l_sweep_start"], e_r, half)
        if p_l is None:
            raise MeasureError(f"{s.style}: no {event_words('l_sweep_start')} (l_sweep_start) "
                               f"within half a cycle of the right exit at {e_r:.2f} s "
                               f"(cycle {k})")
        lr.append(100.0 * (e_l - p_r) / cyc)
        rl.append(100.0 * (e_r - p_l) / cyc)
    per = 0.5 * (np.array(lr) + np.array(rl))
    return Coordination(_pc(per, "%"), _pc(lr, "%"), _pc(rl, "%"))


def breast_kick_events(s: Stroke, side: str = "l", back: float = 0.1
                       ) -> tuple[np.ndarray, np.ndarray]:
    """The breaststroke leg kick's start and end (s), from the knee: its start is the knee's
    greatest flexion of each cycle (the end of the leg recovery, the feet start back); its end
    the first time after it that the knee is back within ``back`` (10%) of that cycle's range
    of its least flexion (legs extended: Chollet et al. 2004's end of leg propulsion, "legs
    extended and together"). The detector's ``kick_down``/``kick_up`` (the ankle's turning
    points against the hip) do not fit the whip kick: its ankle turns two or three times a
    cycle. Cycles here run from one knee maximum to the next, found a period apart."""
    from app.analysis.events import turning_points

    q = np.degrees(np.asarray(s.traj.joint_angles)[:, list(s.traj.joint_names)
                              .index(f"{side}_knee_flexion")])
    rng = float(np.percentile(q, 95) - np.percentile(q, 5))
    starts = turning_points(s.t, q, 0.25 * rng, 0.5 * s.period_s)
    ends = []
    for x, nxt in zip(starts, np.r_[starts[1:], s.t[-1]], strict=True):
        sel = (s.t >= x) & (s.t < nxt)
        lo, hi = q[sel].min(), q[sel].max()
        under = np.flatnonzero(q[sel] <= lo + back * (hi - lo))
        if under.size:
            i = np.flatnonzero(sel)[under[0]]
            # interpolated crossing of the threshold
            y0, y1 = q[i - 1] - (lo + back * (hi - lo)), q[i] - (lo + back * (hi - lo))
            ends.append(s.t[i - 1] + (s.t[i] - s.t[i - 1]) * y0 / (y0 - y1) if y0 != y1
                        else s.t[i])
        else:
            ends.append(np.nan)
    return np.asarray(starts), np.asarray(ends)


@dataclass(frozen=True)
class Glide:
    """Breaststroke glide (% of the cycle), per measured cycle and median: ``body`` Chollet et
    al. (2004)'s T1, the time between the end of the leg kick and the start of the arms'
    outsweep (negative: they overlap); ``arms`` the arms' glide phase, from the end of their
    recovery (the hand within the detector's ``depart`` of its most forward point) to the start
    of the outsweep."""

    body: PerCycle
    arms: PerCycle


def breaststroke_glide(s: Stroke) -> Glide:
    """Breaststroke glide (% of the cycle), the body's (``body``: T1 of Chollet, Seifert,
    Leblanc, Boulesteix & Carter 2004, Int J Sports Med 25:486, "effective glide": from the end
    of the legs' propulsion, legs extended, to the start of the arms' outsweep, the detector's
    ``sweep_start``) and the arms' glide phase (``arms``). Each cycle's outsweep start is the
    first in it (the breaststroke's cycles start there); its kick end is the last before it.

    Published: glide 11.9% of the cycle (elite men) against 19.6% (non-elite men), 18.8%
    against 31.0% for women (Leblanc, Seifert, Baudry & Chollet 2005, Int J Sports Med 26:787);
    issue 11: 12-19 elite, 20-31 non-elite, target 12-31."""
    _, kick_end = breast_kick_events(s)
    kick_end = kick_end[np.isfinite(kick_end)]
    ahead = (s.kp("l_hand") - s.kp("l_shoulder"))[:, :2] @ s.travel
    leave = 0.08 * trunk_length(s.points, s.names)
    body, arms = [], []
    for k, c in enumerate(s.cycles):
        a, b = s.bounds(c)
        cyc = b - a
        out = _first_in(s, "l_sweep_start", a, b, k)
        before = kick_end[(kick_end <= out + 0.5 * cyc) & (kick_end > out - cyc)]
        if before.size == 0:
            raise MeasureError(f"{s.style}: no end of the leg kick (the knee extended) within "
                               f"a cycle before the outsweep at {out:.2f} s (cycle {k})")
        # the kick end nearest the outsweep start, before or (overlapping) after it
        kick = float(before[np.argmin(np.abs(before - out))])
        body.append(100.0 * (out - kick) / cyc)
        sel = np.flatnonzero((s.t > out - cyc) & (s.t <= out))
        top = ahead[sel].max()
        reach = s.t[sel[np.flatnonzero(ahead[sel] >= top - leave)[0]]]
        arms.append(100.0 * (out - reach) / cyc)
    return Glide(_pc(body, "%"), _pc(arms, "%"))


def toe_vertical_range(s: Stroke, side: str = "l") -> PerCycle:
    """The toe's vertical range per cycle (m): its highest minus its lowest z.

    Published: dolphin kick toe amplitude about 0.46 +- 0.08 m (Wadrzyk et al. 2017, Human
    Movement 18(4):27, underwater dolphin kick; von Loebbecke et al. 2009, Hum Mov Sci 28:99,
    elite kick amplitude at the toes); issue 11's target 0.35-0.6 m."""
    z = s.kp(f"{side}_toe")[:, 2]
    return _pc([np.ptp(z[s.mask(*s.bounds(c))]) for c in s.cycles], "m")


@dataclass(frozen=True)
class Recovery:
    """Front crawl arm recovery per measured cycle: the share (%) of it with the elbow above
    the hand, and the hand's largest lateral distance from the body's midline (m)."""

    elbow_above_hand: PerCycle
    hand_off_midline: PerCycle


def crawl_recovery(s: Stroke, side: str = "l") -> Recovery:
    """The recovery, from the hand's exit to its next entry (the detector's ``exit`` and
    ``entry``): the share of its samples with the elbow higher (z) than the hand, and the
    hand's largest horizontal distance from the midline, the line through the hips' midpoint
    along the direction of travel.

    Published: a high-elbow recovery, the elbow above the hand and the hand carried close to
    the body (Maglischo 2003 ch. 7, recovery); issue 11's targets: elbow above the hand for at
    least 70% of the recovery, the hand within 0.6 m of the midline."""
    el, hand = s.kp(f"{side}_elbow"), s.kp(f"{side}_hand")
    hips = 0.5 * (s.kp("l_hip") + s.kp("r_hip"))
    lateral = np.abs((hand - hips)[:, :2] @ s.left)
    above, off = [], []
    for k, c in enumerate(s.cycles):
        a, b = s.bounds(c)
        ex = _first_in(s, f"{side}_exit", a, b, k)
        en = _first_in(s, f"{side}_entry", ex, b + s.period_s, k)
        sel = (s.t >= ex) & (s.t < en)
        above.append(100.0 * np.mean(el[sel, 2] > hand[sel, 2]))
        off.append(lateral[sel].max())
    return Recovery(_pc(above, "%"), _pc(off, "m"))


# Which key-pose label names each event (the first label of these the style uses): the start of
# a run of key-poses with that label is where the state machine says the event happens.
EVENT_LABELS: dict[str, tuple[str, ...]] = {
    "entry": ("entry",),
    "exit": ("exit", "release", "recovery"),
    "sweep_start": ("outsweep", "catch"),
    "kick": ("kick",),
}
# The events whose labels each style is checked on (issue 11: hand entry and exit through the
# surface in crawl, backstroke and butterfly; the start of the outsweep and of the kick in
# breaststroke); another style: entry and exit.
LABEL_EVENTS: dict[str, tuple[str, ...]] = {
    "front_crawl": ("entry", "exit"),
    "backstroke": ("entry", "exit"),
    "butterfly": ("entry", "exit"),
    "breaststroke": ("sweep_start", "kick"),
}


@dataclass(frozen=True)
class LabelAgreement:
    """One event against the key-pose label that names it: per occurrence in the measured
    cycles, ``(event - label start) / cycle`` (signed: positive, the limb is later than the
    label), its median and its largest magnitude."""

    event: str
    label: str
    offsets: PerCycle

    @property
    def median(self) -> float:
        return self.offsets.median

    @property
    def max_abs(self) -> float:
        return float(np.max(np.abs(self.offsets.values)))


def label_starts(traj, label: str) -> np.ndarray:
    """The times (s) where a run of key-poses labelled ``label`` begins (the sample where the
    state machine's key-pose turns to one with that label from one without)."""
    lab = np.array([traj.phase_names[i] == label for i in np.asarray(traj.key_pose)])
    i = np.flatnonzero(lab[1:] & ~lab[:-1]) + 1
    return np.asarray(traj.t, dtype=float)[i]


def label_agreement(s: Stroke, event: str) -> LabelAgreement:
    """``event`` (``entry``, ``exit``, ``sweep_start`` of the left arm, or ``kick``: the start
    of the breaststroke kick, :func:`breast_kick_events`) against the start of the key-pose
    run whose label names it (:data:`EVENT_LABELS`): for each event in the measured cycles, the
    nearest such start, the offset as a share of the cycle in [-0.5, 0.5).

    Target (issue 11): within 8% of a cycle; the thesis' equal-time key-poses lag the limbs by
    up to one key-pose (DESIGN.md)."""
    labels = [lb for lb in EVENT_LABELS.get(event, (event,)) if lb in s.traj.phase_names]
    if not labels:
        raise MeasureError(f"{s.style}: no key-pose is labelled "
                           f"{' or '.join(EVENT_LABELS.get(event, (event,)))} (labels: "
                           f"{', '.join(dict.fromkeys(s.traj.phase_names))})")
    label = labels[0]
    starts = label_starts(s.traj, label)
    if event == "kick":
        times, name = breast_kick_events(s)[0], "the start of the leg kick"
    else:
        times, name = s.events[f"l_{event}"], f"the {event_words('l_' + event)}"
    out = []
    for k, c in enumerate(s.cycles):
        a, b = s.bounds(c)
        cyc = b - a
        inside = times[(times >= a) & (times < b)]
        if inside.size == 0:
            raise MeasureError(f"{s.style}: no {name} in cycle {k} ({a:.2f}-{b:.2f} s)")
        x = float(inside[0])
        if starts.size == 0:
            raise MeasureError(f"{s.style}: the key-pose label {label!r} never starts")
        d = (x - starts) / cyc
        d = (d + 0.5) % 1.0 - 0.5
        out.append(float(d[np.argmin(np.abs(d))]))
    return LabelAgreement(event, label, _pc(out, "cycle"))


# ----------------------------------------------------------------------------------------------
# Everything at once, for the table


@dataclass
class Figures:
    """Every measure that applies to a style, by name: a result dataclass, or the error that
    stopped it (a missing event), as text."""

    style: str
    cycles: int  # how many cycles were measured
    measures: dict[str, Any] = field(default_factory=dict)
    errors: dict[str, str] = field(default_factory=dict)


def _all_measures(style: str, s: Stroke) -> dict[str, Any]:
    """The measures of issue 11's table that apply to ``style``, as callables."""
    m: dict[str, Any] = {
        "elbow_at_deepest": lambda: elbow_at_deepest(s),
        "shoulder_roll": lambda: roll(s, "shoulder"),
        "hip_roll": lambda: roll(s, "hip"),
        "kicks_per_cycle": lambda: kicks_per_cycle(s),
        "knee_flexion": lambda: knee_flexion(s),
        "volume_above_water": lambda: volume_above_water(s),
        "trunk_incline": lambda: trunk_incline(s),
        "arm_phases": lambda: arm_phase_shares(s),
    }
    if style == "front_crawl":
        m["index_of_coordination"] = lambda: index_of_coordination(s)
        m["recovery"] = lambda: crawl_recovery(s)
    if style == "breaststroke":
        m["glide"] = lambda: breaststroke_glide(s)
    if style == "butterfly":
        m["toe_range"] = lambda: toe_vertical_range(s)
    for ev in LABEL_EVENTS.get(style, ("entry", "exit")):
        m[f"label_{ev}"] = (lambda e: lambda: label_agreement(s, e))(ev)
    return m


def measure_all(traj, phases=None, orientation=None, start_m: float = START_M) -> Figures:
    """Every measure of issue 11's table that applies to the trajectory's style; a measure
    that fails (an event not found) is kept as its error message, never as a number."""
    s = prepare(traj, phases, orientation, start_m)
    fig = Figures(s.style, len(s.cycles))
    for name, fn in _all_measures(s.style, s).items():
        try:
            fig.measures[name] = fn()
        except MeasureError as e:
            fig.errors[name] = str(e)
    return fig
