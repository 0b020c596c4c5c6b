"""The comparison (``strokelab analyze``): a swimmer's footage against the reference, stroke
phase by stroke phase.

1. the observed track: given (``tracks``) or made with the user's pose model (``model``);
2. its stroke period, events and cycles (:mod:`app.analysis`), the water line from the
   calibrated camera;
3. the reference: given, or the style simulated at the swimmer's own cycle (cached);
4. its events seen through the same camera, the phases both sides share, and the time map that
   aligns a steady reference cycle to every observed cycle, phase by phase;
5. the reference placed where the swimmer is and projected through the camera (a kornia fit;
   uncalibrated: an image-plane fit, with a warning);
6. the angles on both sides, per cycle x phase x angle, the ranked faults, the metrics;
7. the outputs in ``out``: report.json, errors.csv, frames.csv, report.html and the reference,
   side-by-side and overlay videos.

Every input is checked before the first long step; the folder is written all or nothing.
"""

from __future__ import annotations

import dataclasses
import hashlib
import logging
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.errors import StrokelabError
from common.progress import Progress, report

log = logging.getLogger(__name__)

SUMMARY_KEYS = ("style", "frames", "cycles", "stroke_rate_cpm", "stroke_length_m", "faults",
                "warnings", "report_html", "report_json")
STAGES = ("track", "swim", "events", "placement", "compare", "reference video",
          "side by side", "overlay", "report")
MIN_CYCLES = 2
LOW_SCORE = 0.5
MIN_SEEN_SHARE = 0.6  # an angle whose points the body hides more often is not judged
GROSS_TRUNKS = 1.0  # farther from the placed reference than this: a wrong detection


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _file(path: Path | None, **extra) -> dict | None:
    if path is None:
        return None
    return {"path": str(path), "sha256": sha256(Path(path)), **extra}


@dataclass
class Observed:
    """The observed swimmer: the track, its raw pixels (gap-filled points removed) for events,
    and what the detector found."""

    track: object
    raw_px: np.ndarray
    period_s: float
    events: object
    height: np.ndarray | None
    lane_y_m: float | None
    heading_x: float | None  # +1 swimming toward +x in the pool, -1 toward -x


def _check_tracks(track, info, path: Path) -> None:
    if len(track) != info.frame_count and info.frame_count:
        raise StrokelabError(f"--tracks {path}: {len(track)} frames, but the video has "
                             f"{info.frame_count}; give the tracks made from this video")
    w, h = info.size
    px = track.keypoints[np.isfinite(track.keypoints).all(axis=2)]
    if len(px) and (px[:, 0].max() > 1.05 * w or px[:, 1].max() > 1.05 * h):
        raise StrokelabError(f"--tracks {path}: keypoints reach {px[:, 0].max():.0f}x"
                             f"{px[:, 1].max():.0f} px, beyond the {w}x{h} px video; give the "
                             "tracks made from this video")


def _heading_x(camera, track, lane: float) -> float:
    """+1 when the swimmer swims toward +x in the pool, -1 toward -x: the hips' path on the
    lane's plane."""
    from app.analysis.signals import point
    from vision.camera import Plane

    hips = point(track.keypoints, track.names, ["l_hip", "r_hip"])
    ok = np.isfinite(hips).all(axis=1)
    if ok.sum() < 2:
        raise StrokelabError("the swimmer's hips are never seen: cannot tell where they swim")
    x = camera.backproject(hips[ok], Plane.lane_plane(lane))[:, 0]
    return 1.0 if np.polyfit(track.t[ok], x, 1)[0] >= 0 else -1.0


def _heights(pixels, names, camera, lane: float, heading_x: float, px_per_m: float,
             placed_m: np.ndarray | None = None):
    """[T,K] the keypoints' heights above the water (:func:`app.analysis.water.height_m`), in
    the pixels' scale (the detector's thresholds are shares of the trunk as it is seen): each
    on the plane of the placed reference's same keypoint, frame by frame, when ``placed_m``
    [T,K,3] (track order) is given, else on its own side's plane of the lane."""
    from app.analysis.water import height_m, reference_planes_y_m, side_planes_y_m

    planes = side_planes_y_m(names, lane, heading_x)
    if placed_m is not None:
        planes = reference_planes_y_m(placed_m, planes)
    return height_m(pixels, camera, planes) * px_per_m


def _px_per_m(pts, names, ref) -> float:
    """How many of the points' units make a metre: the trunk seen against the reference's."""
    from app.analysis.signals import trunk_length

    return trunk_length(pts, names) / trunk_length(ref.keypoints[..., [0, 2]],
                                                    tuple(ref.keypoint_names))


def _raw_points(track) -> np.ndarray:
    """[T,K,2] the points the pose model saw (gap-filled ones NaN): what periods and events
    are measured on."""
    return np.where(track.interpolated[..., None], np.nan, track.keypoints)


def _observed(track, camera, ref, ref_hip_z_m: float, period: float,
              lane: float | None = None, placed_m: np.ndarray | None = None) -> Observed:
    """The observed swimmer's events, at stroke ``period`` (s); heights above the water on
    the lane's side planes, or on the placed reference's keypoints' planes (``placed_m``
    [T,K,3])."""
    from app.analysis.angles import swimmer_frame
    from app.analysis.events import detect_events
    from app.analysis.placement import lane_y_m

    raw = _raw_points(track)
    names = track.names
    pts = swimmer_frame(raw, names)
    height = heading = None
    if camera is not None:
        lane = lane_y_m(camera, track, ref_hip_z_m) if lane is None else lane
        heading = _heading_x(camera, track, lane)
        height = _heights(raw, names, camera, lane, heading, _px_per_m(pts, names, ref),
                          placed_m)
    ev = detect_events(track.t, pts, names, period, height=height)
    return Observed(track, raw, period, ev, height, lane, heading)


def _reference_events(ref, camera, obs: Observed):
    """The reference's events as the same camera sees them, by the same detector: kept in
    the middle of its view at the swimmer's lane and heading (a rough placement: enough for
    events, which are body-relative or against the water line); without a camera, seen from
    the side with its own heights."""
    from app.analysis.angles import sagittal_frame, swimmer_frame
    from app.analysis.cycles import stroke_period
    from app.analysis.events import detect_events
    from app.analysis.signals import point

    names = tuple(ref.keypoint_names)
    if camera is None:
        pts = sagittal_frame(ref.keypoints, names)
        return detect_events(ref.t, pts, names, stroke_period(ref.t, pts, names),
                             height=ref.keypoints[..., 2])
    kp = ref.keypoints.copy()
    hips = point(kp, names, ["l_hip", "r_hip"])
    turn = obs.heading_x  # turned about its hips to swim the way the swimmer does
    kp[..., 0] = camera.position_m[0] + turn * (kp[..., 0] - hips[:, None, 0])
    kp[..., 1] = obs.lane_y_m + turn * (kp[..., 1] - hips[:, None, 1])
    px = camera.project(kp.reshape(-1, 3)).reshape(len(kp), -1, 2)
    pts = swimmer_frame(px, names)
    h = kp[..., 2] * _px_per_m(pts, names, ref)  # its own heights: known, not estimated
    return detect_events(ref.t, pts, names, stroke_period(ref.t, pts, names), height=h)


@dataclass
class Alignment:
    """Phases on both sides and the time map: ``cuts`` per arm ("l", "r"), cut at the
    style's events; ``timing`` the arm the time map follows (the one the camera sees best);
    ``derived`` the arm whose phases were taken half a cycle from the other's (or None)."""

    plan: object
    cuts: dict
    ref_events: object  # the reference's events, by the same detector through the camera
    timing: str
    derived: str | None
    ref_cycle: int
    ref_t: np.ndarray
    anchor: str  # the event the time map is anchored at
    cycles: object  # the observed cycles cut at it (stroke rate, cycle table, cycle %)


def _align(obs: Observed, ref, camera, style, track) -> Alignment:
    from app.analysis.phases import (
        PhaseCut,
        anchor_cut,
        cut_phases,
        plan_phases,
        reference_cycle,
        steadiest_event,
        time_map,
    )

    ref_events = _reference_events(ref, camera, obs)
    # the time map follows the arm the camera sees best (a side camera sees the far arm
    # through the body for much of its pull); the left on a tie
    seen = {a: float(np.isfinite(obs.raw_px[:, [track.names.index(f"{a}_{k}")
                                                for k in ("wrist", "elbow")]]).all(axis=2)
                     .mean()) for a in "lr"}
    timing = max("lr", key=lambda a: (round(seen[a], 1), a == "l"))
    plan = plan_phases(style.analysis_phases, obs.events, ref_events, arm=timing)
    if not style.alternate:  # the arms move together: the one seen best times both
        cut = cut_phases(obs.events, plan, timing)
        cuts = {"l": cut, "r": cut}
    else:
        cuts = {a: cut_phases(obs.events, plan, a) for a in "lr"}
    derived = None
    if style.alternate:
        other = "r" if timing == "l" else "l"
        if seen[other] < 0.8 * seen[timing] or cuts[other].count < cuts[timing].count - 1:
            half = 0.5 * obs.period_s
            t_cut = cuts[timing]
            cuts[other] = PhaseCut(plan, t_cut.starts + half, t_cut.ends + half)
            derived = other
    # the time map: each observed cycle onto one steady reference cycle, linearly between the
    # steadiest of the arm's events (a biased or poorly seen event would skew it)
    anchor = steadiest_event(timing, obs.events, ref_events)
    obs_anchor, ref_anchor = (anchor_cut(e, anchor, timing) for e in (obs.events, ref_events))
    rc = reference_cycle(ref_anchor)
    return Alignment(plan, cuts, ref_events, timing, derived, rc,
                     time_map(obs_anchor, ref_anchor, rc, track.t), anchor, obs_anchor)


def _gross_errors(track, ref_px: np.ndarray) -> np.ndarray:
    """[T,K] observed keypoints more than GROSS_TRUNKS trunk lengths from the placed
    reference's: no difference of technique moves a joint that far from where the body is, a
    wrong detection does. (A tighter gate for the trunk's own points, 0.4, was tried: it left
    out true points of the crawl, whose elbow fault then measured 21 degrees, not 24.)"""
    from app.analysis.signals import trunk_length

    d = np.linalg.norm(track.keypoints - ref_px, axis=2)
    with np.errstate(invalid="ignore"):
        return d > GROSS_TRUNKS * trunk_length(track.keypoints, track.names)


def _confidence(track, config) -> dict[str, np.ndarray]:
    """Per angle [T]: the mean score of the keypoints that make it."""
    out = {}
    for name, a in config.angles.items():
        needs = sorted(set().union(*a.keypoints().values()))
        idx = [track.names.index(n) for n in needs]
        out[name] = track.scores[:, idx].mean(axis=1)
    return out


def _symmetry(al) -> dict | None:
    """Left/right: each phase's share of the cycle (%) for each arm, cut at its own events;
    None in simultaneous strokes, or when an arm's phases were derived from the other's."""
    if al.derived or al.cuts["l"] is al.cuts["r"]:
        return None
    shares = {a: al.cuts[a].phase_shares() for a in "lr"}
    return {name: {"left_pct": None if not np.isfinite(shares["l"][k])
                   else round(100.0 * float(shares["l"][k]), 1),
                   "right_pct": None if not np.isfinite(shares["r"][k])
                   else round(100.0 * float(shares["r"][k]), 1)}
            for k, name in enumerate(al.plan.names)}


def _metrics(obs: Observed, cut, camera, hidden: np.ndarray) -> dict:
    """Stroke rate per cycle, stroke count, kicks per cycle, left/right phase durations; with a
    calibrated camera, speed along the lane (the hip on the swimmer's plane), its variation
    within cycles, and stroke length."""
    from app.analysis.signals import point
    from vision.camera import Plane

    t = obs.track.t
    durations = cut.durations_s()
    rates = 60.0 / durations
    kicks = []
    for c in range(cut.count):
        a, b = cut.starts[c, 0], cut.ends[c]
        kicks.append(sum(int(((obs.events[f"{s}_kick_down"] >= a)
                              & (obs.events[f"{s}_kick_down"] < b)).sum()) for s in "lr"))
    m = {"frames": len(t), "duration_s": round(float(t[-1] - t[0]), 3),
         "cycles": cut.count, "period_s": round(obs.period_s, 4),
         "stroke_rate_cpm": round(float(np.mean(rates)), 2) if cut.count else None,
         "stroke_rate_per_cycle": [round(float(r), 2) for r in rates],
         "kicks_per_cycle": round(float(np.mean(kicks)), 2) if kicks else None,
         "stroke_length_m": None, "speed_mps": None, "speed_cv": None,
         "breaths": None}
    if camera is not None and obs.lane_y_m is not None:
        seen = np.where(hidden[..., None], np.nan, obs.track.keypoints)  # the hips it sees
        hips = point(seen, obs.track.names, ["l_hip", "r_hip"])
        ok = np.isfinite(hips).all(axis=1)
        x = np.full(len(t), np.nan)
        x[ok] = camera.backproject(hips[ok], Plane.lane_plane(obs.lane_y_m))[:, 0]
        speeds, cvs = [], []
        for c in range(cut.count):
            sel = (t >= cut.starts[c, 0]) & (t < cut.ends[c]) & np.isfinite(x)
            if sel.sum() < 5:
                continue
            tt, xx = t[sel], x[sel]
            speeds.append(abs(xx[-1] - xx[0]) / (tt[-1] - tt[0]))
            v = np.abs(np.gradient(xx, tt))
            cvs.append(float(np.std(v) / np.mean(v)) if np.mean(v) > 0 else np.nan)
        if speeds:
            v = float(np.mean(speeds))
            m["speed_mps"] = round(v, 3)
            m["speed_cv"] = round(float(np.nanmean(cvs)), 3)
            m["stroke_length_m"] = round(v * float(np.mean(durations)), 3)
    return m


def _read_track(video: Path, info, model: Path | None, tracks: Path | None, out: Path,
                written: list[Path], card, camera, camera_name, progress, warnings: list[str]):
    """Step 1: the observed track, given (checked against the video) or made with the model
    into ``out``. Returns (track, its path)."""
    from vision.track2d import Track2D

    if tracks is not None:
        track = Track2D.load(tracks)
        _check_tracks(track, info, tracks)
        tracks_path = Path(tracks)
    else:
        from app.pipeline.track import run_track

        tracks_path = out / "tracks.json"
        written.append(tracks_path)
        run_track(video, model, tracks_path, card=card, camera=camera, camera_name=camera_name,
                  progress=progress)
        track = Track2D.load(tracks_path)
    seen = track.scores[track.scores > 0]
    if seen.size == 0:
        raise StrokelabError(f"{video}: the swimmer is never found in the track")
    if float(np.mean(seen)) < LOW_SCORE:
        warnings.append(f"the pose model's keypoint scores are low (mean {np.mean(seen):.2f}): "
                        "angles may be unreliable")
    return track, tracks_path


def _fit(track, cam, ref_traj, sty, video: Path, period: float, progress: Progress | None):
    """Steps 4 and 5: events, phases and the time map on both sides (the observed swimmer's
    at stroke ``period``, s), and the reference placed where the swimmer is. Returns
    (observed, alignment, placement, hidden [T,K]: the points not to measure, hidden by the
    body from this camera or mistaken detections)."""
    from app.analysis.placement import in_track_order, place
    from app.analysis.signals import point
    from app.analysis.view import hidden_keypoints

    ref_hip_z = float(np.median(point(ref_traj.keypoints, tuple(ref_traj.keypoint_names),
                                      ["l_hip", "r_hip"])[:, 2]))
    def enough(obs, al) -> None:
        if al.cycles.count < MIN_CYCLES:
            n = al.cycles.count
            raise StrokelabError(
                f"{video}: {n} complete stroke cycle{'s' if n != 1 else ''} found in "
                f"{track.t[-1]:.1f} s; the comparison needs at least {MIN_CYCLES}: film the "
                f"swimmer for at least {(MIN_CYCLES + 1) * obs.period_s:.0f} s in view")

    obs = _observed(track, cam, ref_traj, ref_hip_z, period)
    al = _align(obs, ref_traj, cam, sty, track)
    enough(obs, al)
    report(progress, "events", 1, 1)
    report(progress, "placement", 0, 1)
    placement = place(ref_traj, al.ref_t, track, cam)
    if cam is not None and placement.trajectory is not None:
        # the heights above the water again, each keypoint on the plane the placed
        # reference's moves in (the rough lane's side planes put a hand 0.4 m off them 0.2 m
        # too high or low through the deck camera), and the events, phases and map with them
        placed_m = in_track_order(placement.trajectory.keypoints,
                                  placement.trajectory.keypoint_names, track.names)
        obs = _observed(track, cam, ref_traj, ref_hip_z, period,
                        lane=placement.params["lane_y_m"], placed_m=placed_m)
        al = _align(obs, ref_traj, cam, sty, track)
        enough(obs, al)
        placement = place(ref_traj, al.ref_t, track, cam)
    hidden = np.zeros(track.scores.shape, dtype=bool)
    if cam is not None and placement.trajectory is not None:
        # what the body hides from this camera the pose model can only guess: fit again
        # without those points, and measure no angle from them
        hidden = hidden_keypoints(placement.trajectory, cam)
        seen_track = dataclasses.replace(track, scores=np.where(hidden, 0.0, track.scores))
        placement = place(ref_traj, al.ref_t, seen_track, cam)
        # and a point the model put farther from the placed body than any technique moves
        # it is a mistaken detection (the far hip found on the near one): not measured, and
        # the fit made again without them (they pulled it: with a fifth of the points lost,
        # the crawl's mistaken far hips turned the fitted heading 9 degrees)
        gross = _gross_errors(track, placement.pixels)
        if (gross & ~hidden).any():
            hidden |= gross
            seen_track = dataclasses.replace(track, scores=np.where(hidden, 0.0, track.scores))
            placement = place(ref_traj, al.ref_t, seen_track, cam)
    report(progress, "placement", 1, 1)
    return obs, al, placement, hidden


def _phase_warnings(al, cam) -> list[str]:
    """What the coach must know about the phases: merged ones, a derived arm."""
    out = []
    if al.plan.merged:
        why = ("without a calibrated camera the water line is unknown, so hand entry and "
               "exit are not found" if cam is None else "their starting events were not found")
        merged = " and ".join(al.plan.merged)
        out.append(f"the {merged} phase{'s are' if len(al.plan.merged) > 1 else ' is'} merged "
                   f"into the phase before: {why}")
    if al.derived:
        out.append(f"the {'left' if al.derived == 'l' else 'right'} arm is mostly hidden from "
                   "this camera: its phases are taken half a cycle from the other arm's")
    return out


def _views(placement, cam, config, hidden: np.ndarray, al, track
           ) -> tuple[dict[str, tuple[bool, float | None]], list[str]]:
    """Per angle (measurable from this view, its plane's median tilt or None), and the
    warnings naming those it is not: a plane turned away, or points the body hides."""
    from app.analysis.view import measurability, seen_share

    names = track.names
    if placement.trajectory is None or cam is None:
        return {n: (True, None) for n in config.angles}, []
    view = measurability(placement.trajectory.keypoints, names, config, cam.position_m)
    turned = [n for n, (ok, _) in view.items() if not ok]
    in_cycles = al.cycles.label(track.t)[0] >= 0
    behind = [n for n, a in config.angles.items() if view[n][0]
              and seen_share(hidden, names, a, in_cycles) < MIN_SEEN_SHARE]
    view.update({n: (False, view[n][1]) for n in behind})

    def labels(angles: list[str]) -> str:
        return ", ".join(config.angles[n].label for n in angles)

    warnings = []
    if turned:
        warnings.append("not measurable from this view (their plane is turned away from the "
                        "camera): " + labels(turned))
    if behind:
        warnings.append("not measurable from this view (the body hides them from the camera "
                        "for most of the stroke): " + labels(behind))
    return view, warnings


def _frame_table(track, al, ref_traj, observed, reference_ang, reference_px):
    """frames.csv: per observed frame its cycle, both arms' phase and fraction, the matched
    reference frame, every angle on both sides and both sides' pixels."""
    from app.report.frames import FrameTable

    plan, cuts, ref_t = al.plan, al.cuts, al.ref_t
    cyc, _, _ = al.cycles.label(track.t)
    _, ph, frac = cuts["l"].label(track.t)
    _, rph, rfrac = cuts.get("r", cuts["l"]).label(track.t)
    ref_frame = np.full(len(track), -1)
    okt = np.isfinite(ref_t)
    ref_frame[okt] = np.clip(np.searchsorted(ref_traj.t, ref_t[okt]), 0, len(ref_traj) - 1)
    return FrameTable(
        frame=np.arange(len(track)), t=track.t, cycle=cyc,
        phase=[plan.names[k] if k >= 0 else "" for k in ph], phase_fraction=frac,
        r_phase=[plan.names[k] if k >= 0 else "" for k in rph], r_phase_fraction=rfrac,
        ref_t=ref_t, ref_frame=ref_frame, observed=observed, reference=reference_ang,
        names=tuple(track.names), obs_px=track.keypoints, ref_px=reference_px,
        obs_score=track.scores)


def _cycle_rows(cut, fps: float) -> list:
    """One :class:`app.report.report.CycleRow` per complete cycle of ``cut``."""
    from app.report.report import CycleRow

    return [CycleRow(index=c, start_s=round(float(cut.starts[c, 0]), 4),
                     end_s=round(float(cut.ends[c]), 4),
                     start_frame=round(cut.starts[c, 0] * fps),
                     end_frame=round(cut.ends[c] * fps),
                     rate_cpm=round(60.0 / float(cut.ends[c] - cut.starts[c, 0]), 2))
            for c in range(cut.count)]


def analyze(video: Path, style: str, out: Path, *, model: Path | None = None,
            tracks: Path | None = None, camera: Path | None = None,
            camera_name: str | None = None, reference: Path | None = None,
            height_m: float | None = None, card: Path | None = None,
            videos: bool = True, progress: Progress | None = None):
    """Compare the swimmer of ``video`` with the reference of ``style``; write the outputs in
    ``out`` and return the :class:`app.report.report.Report`. The steps are those of
    docs/analysis.md ("The pipeline")."""
    from app.analysis import stroke_kind
    from app.analysis.angles import joint_angles, swimmer_frame
    from app.analysis.compare import find_faults, phase_rows, summarize
    from app.analysis.config import AnalysisConfig
    from app.analysis.cycles import stroke_period
    from app.pipeline.outputs import output_folder
    from app.pipeline.reference import simulated_reference
    from app.report.report import AngleInfo, Report
    from sim.body import build_body
    from sim.config import SwimmerConfig
    from sim.style import load_style
    from sim.trajectory import Trajectory
    from vision.camera import load_camera
    from vision.video import video_info

    start = time.perf_counter()
    video, out = Path(video), Path(out)
    if (model is None) == (tracks is None):
        raise StrokelabError("give the pose model (--model M.onnx) or the tracks made from "
                             "this video (--tracks T.json), one of them")
    config = AnalysisConfig.load()
    sty = load_style(style, build_body(SwimmerConfig.load()))
    if not sty.analysis_phases:
        raise StrokelabError(f"style {sty.name} ({sty.source}) names no analysis_phases; list "
                             "its phases with the event that starts each")
    info = video_info(video)
    cam = None
    if camera is not None:
        cam = load_camera(camera, camera_name)
        if tuple(int(v) for v in cam.size) != tuple(info.size):
            raise StrokelabError(
                f"--camera {camera}: camera {cam.name!r} is calibrated for {cam.size[0]}x"
                f"{cam.size[1]} px but {video} is {info.size[0]}x{info.size[1]} px; calibrate "
                "the camera at the video's resolution")
    ref_traj = Trajectory.load(reference) if reference is not None else None
    warnings: list[str] = []
    with output_folder(out, "analyze") as written:
        # 1. the observed track
        track, tracks_path = _read_track(video, info, model, tracks, out, written, card,
                                         camera, camera_name, progress, warnings)
        # 2. the stroke period; 3. the reference at the swimmer's own cycle
        report(progress, "events", 0, 1)
        period = stroke_period(track.t, swimmer_frame(_raw_points(track), track.names),
                               track.names)
        simulated = ref_traj is None
        if simulated:  # the swimmer's own cycle
            ref_traj, ref_path = simulated_reference(sty.source, period, height_m,
                                                     progress=progress)
        else:
            ref_path = Path(reference)
        # 4. events, phases, alignment; 5. the reference where the swimmer is
        obs, al, placement, hidden = _fit(track, cam, ref_traj, sty, video, period, progress)
        warnings += _phase_warnings(al, cam) + placement.warnings
        # 6. angles, per phase, faults
        report(progress, "compare", 0, 1)
        supine = sty.orientation == "supine"
        names = track.names
        seen_px = np.where(hidden[..., None], np.nan, track.keypoints)
        observed = joint_angles(swimmer_frame(seen_px, names), names, config, supine)
        reference_px = placement.pixels
        reference_ang = {k: np.full(len(track), np.nan) for k in observed}
        if np.isfinite(reference_px).all(axis=2).any(axis=1).sum() > 2:
            reference_ang = joint_angles(swimmer_frame(reference_px, names), names, config,
                                         supine)
        confidence = _confidence(track, config)
        view, view_warnings = _views(placement, cam, config, hidden, al, track)
        warnings += view_warnings
        rows = phase_rows(track.t, observed, reference_ang, confidence, al.cuts, config)
        summary = summarize(rows, config, {n: ok for n, (ok, _) in view.items()})
        faults = find_faults(summary, config, track.t, np.arange(len(track)), observed,
                             reference_ang, confidence, al.cuts)
        # footage of another stroke: the arms' timing on both sides, by the same detector
        style_warning = stroke_kind.mismatch(
            stroke_kind.arm_lag(obs.events, obs.period_s),
            stroke_kind.arm_lag(al.ref_events, al.ref_events.period_s), sty.name,
            config.style_check)
        if style_warning:
            warnings.append(style_warning)
        metrics = _metrics(obs, al.cycles, cam, hidden)
        metrics["fps"] = round(info.fps, 3)
        metrics["cycle_event"] = f"{al.timing}_{al.anchor}"
        metrics["symmetry"] = _symmetry(al)
        report(progress, "compare", 1, 1)
        table = _frame_table(track, al, ref_traj, observed, reference_ang, reference_px)
        if cam is None:
            warnings.insert(0, "no calibrated camera: angles are measured in the image plane "
                               "only, and stroke length and speed are not measured")
        rep = Report(
            style=sty.name,
            inputs={"video": _file(video, frames=len(track), fps=round(info.fps, 3),
                                   size=list(info.size)),
                    "tracks": _file(tracks_path), "style": _file(Path(sty.source)),
                    "camera": (_file(Path(camera), name=cam.name, calibrated=True)
                               if cam is not None else {"calibrated": False}),
                    "model": _file(Path(model)) if model is not None else None,
                    "reference": _file(ref_path, simulated=simulated,
                                       cycle_s=round(float(ref_traj.metadata.get(
                                           "cycle_duration_s", np.nan)), 4),
                                       reference_cycle=al.ref_cycle),
                    "height_m": height_m},
            metrics=metrics, cycles=_cycle_rows(al.cycles, info.fps), phases=list(al.plan.names),
            angles={n: AngleInfo(config.angles[n].tolerance_deg, ok,
                                 None if tilt is None else round(tilt, 1),
                                 config.angles[n].range_deg, config.angles[n].arm)
                    for n, (ok, tilt) in view.items()},
            table=rows, summary=summary, faults=faults, warnings=warnings)
        # 7. outputs
        _write_outputs(rep, table, placement, cam, video, out, written, videos, progress)
    log.info("analyze: %s in %.1f s", video, time.perf_counter() - start)
    return rep


def _write_outputs(rep, table, placement, cam, video: Path, out: Path, written: list[Path],
                   videos: bool, progress: Progress | None) -> None:
    """errors.csv, frames.csv, the videos, report.html and report.json (last: its presence
    says the folder is complete)."""
    from app.report import html
    from app.report.tables import write_errors_csv

    files = {"report_json": "report.json", "errors_csv": "errors.csv",
             "frames_csv": "frames.csv", "report_html": "report.html"}
    if videos:
        files.update(reference_video="reference.mp4", side_by_side="side_by_side.mp4",
                     overlay="overlay.mp4")
    written += [out / f for f in files.values()]
    table.save_csv(out / "frames.csv")
    write_errors_csv(rep, out / "errors.csv")
    vids: dict[str, Path] = {}
    key_frames = None
    if videos:
        from app.report import video as rv

        fps = float(rep.metrics["fps"])
        if placement.trajectory is not None and cam is not None:
            rv.render_reference_video(placement.trajectory, cam, out / "reference.mp4", fps,
                                      progress=progress)
        else:
            rv.render_skeleton_video(table, video, out / "reference.mp4", progress=progress)
        rv.side_by_side_video(video, out / "reference.mp4", table, out / "side_by_side.mp4",
                              progress=progress)
        rv.overlay_video(video, table, out / "overlay.mp4",
                         tolerance_deg={n: a.tolerance_deg for n, a in rep.angles.items()},
                         progress=progress)
        vids = {"side_by_side": out / "side_by_side.mp4", "overlay": out / "overlay.mp4",
                "reference": out / "reference.mp4"}
        key_frames = rv.key_frames(video, out / "reference.mp4",
                                   [f.key_frame for f in rep.faults])
    rep.outputs = dict(files)
    report(progress, "report", 0, 1)
    html.write_html(rep, table, out, key_frames=key_frames, videos=vids)
    rep.save(out / "report.json")
    report(progress, "report", 1, 1)
