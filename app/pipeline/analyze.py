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


def _observed(track, camera, config, style, ref_hip_z_m: float) -> Observed:
    from app.analysis.angles import swimmer_frame
    from app.analysis.cycles import stroke_period
    from app.analysis.events import detect_events
    from app.analysis.placement import lane_y_m
    from app.analysis.water import height_above_water_px

    raw = np.where(track.interpolated[..., None], np.nan, track.keypoints)
    names = track.names
    pts = swimmer_frame(raw, names)
    period = stroke_period(track.t, pts, names)
    height = lane = None
    if camera is not None:
        lane = lane_y_m(camera, track, ref_hip_z_m)
        height = height_above_water_px(raw, camera, lane, (-5.0, 60.0))
    ev = detect_events(track.t, pts, names, period, height=height)
    return Observed(track, raw, period, ev, height, lane)


def _reference_events(ref, camera, lane_y: float | None):
    """The reference's events as the same camera sees them: kept in the middle of its view
    at the swimmer's lane (a rough placement: enough for events, which are body-relative or
    against the water line); without a camera, seen from the side with its own heights."""
    from app.analysis.angles import sagittal_frame, swimmer_frame
    from app.analysis.cycles import stroke_period
    from app.analysis.events import detect_events
    from app.analysis.signals import point
    from app.analysis.water import height_above_water_px

    names = tuple(ref.keypoint_names)
    if camera is None:
        pts = sagittal_frame(ref.keypoints, names)
        return detect_events(ref.t, pts, names, stroke_period(ref.t, pts, names),
                             height=ref.keypoints[..., 2])
    kp = ref.keypoints.copy()
    hips = point(kp, names, ["l_hip", "r_hip"])
    kp[..., 0] += (camera.position_m[0] - hips[:, 0])[:, None]
    kp[..., 1] += (lane_y - hips[:, 1])[:, None]
    px = camera.project(kp.reshape(-1, 3)).reshape(len(kp), -1, 2)
    pts = swimmer_frame(px, names)
    h = height_above_water_px(px, camera, lane_y,
                              (camera.position_m[0] - 10.0, camera.position_m[0] + 10.0))
    return detect_events(ref.t, pts, names, stroke_period(ref.t, pts, names), height=h)


def _confidence(track, config) -> dict[str, np.ndarray]:
    """Per angle [T]: the mean score of the keypoints that make it."""
    out = {}
    for name, a in config.angles.items():
        needs = sorted(set().union(*a.keypoints().values()))
        idx = [track.names.index(n) for n in needs]
        out[name] = track.scores[:, idx].mean(axis=1)
    return out


def _metrics(obs: Observed, cut, camera, placement) -> dict:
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
        hips = point(obs.track.keypoints, obs.track.names, ["l_hip", "r_hip"])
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


def _style_warning(obs: Observed, style) -> str | None:
    """A warning when the footage's arm timing contradicts the style: alternating arms half a
    cycle apart, or together."""
    left, right = obs.events["l_sweep_end"], obs.events["r_sweep_end"]
    if len(left) < 2 or len(right) < 2:
        return None
    lags = [((right[right > x] - x).min() / obs.period_s) % 1.0 for x in left
            if (right > x).any()]
    lag = float(np.median(np.minimum(lags, 1.0 - np.array(lags))))  # 0 together, 0.5 apart
    alternate = bool(style.alternate)
    if alternate and lag < 0.15:
        return (f"the arms move together (half-cycle lag {lag:.2f}), not alternately: this "
                f"footage looks like butterfly or breaststroke, not {style.name}")
    if not alternate and lag > 0.35:
        return (f"the arms alternate (lag {lag:.2f} of a cycle): this footage looks like front "
                f"crawl or backstroke, not {style.name}")
    return None


def analyze(video: Path, style: str, out: Path, *, model: Path | None = None,
            tracks: Path | None = None, camera: Path | None = None,
            camera_name: str | None = None, reference: Path | None = None,
            height_m: float | None = None, card: Path | None = None,
            videos: bool = True, progress: Progress | None = None):
    """Compare the swimmer of ``video`` with the reference of ``style``; write the outputs in
    ``out`` and return the :class:`app.report.report.Report`."""
    from app.analysis.angles import joint_angles, swimmer_frame
    from app.analysis.compare import find_faults, phase_rows, summarize
    from app.analysis.config import AnalysisConfig
    from app.analysis.phases import cut_phases, plan_phases, reference_cycle, time_map
    from app.analysis.placement import place_reference
    from app.analysis.signals import point
    from app.analysis.view import measurability
    from app.pipeline.outputs import output_folder
    from app.pipeline.reference import simulated_reference
    from app.report.frames import FrameTable
    from app.report.report import AngleInfo, CycleRow, Report
    from sim.body import build_body
    from sim.config import SwimmerConfig
    from sim.style import load_style
    from sim.trajectory import Trajectory
    from vision.camera import load_camera
    from vision.track2d import Track2D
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
        if tracks is not None:
            track = Track2D.load(tracks)
            _check_tracks(track, info, tracks)
            tracks_path = Path(tracks)
        else:
            from app.pipeline.track import run_track

            tracks_path = out / "tracks.json"
            written.append(tracks_path)
            run_track(video, model, tracks_path, card=card, camera=camera,
                      camera_name=camera_name, progress=progress)
            track = Track2D.load(tracks_path)
        seen = track.scores[track.scores > 0]
        if seen.size == 0:
            raise StrokelabError(f"{video}: the swimmer is never found in the track")
        if float(np.mean(seen)) < LOW_SCORE:
            warnings.append(f"the pose model's keypoint scores are low (mean "
                            f"{np.mean(seen):.2f}): angles may be unreliable")
        # 2. the observed strokes
        report(progress, "events", 0, 3)
        ref_hip_z = -0.25 if ref_traj is None else float(np.median(
            point(ref_traj.keypoints, tuple(ref_traj.keypoint_names), ["l_hip", "r_hip"])[:, 2]))
        obs = _observed(track, cam, config, sty, ref_hip_z)
        # 3. the reference
        simulated = ref_traj is None
        if simulated:
            ref_traj, ref_path = simulated_reference(sty.source, obs.period_s, height_m,
                                                     progress=progress)
        else:
            ref_path = Path(reference)
        report(progress, "events", 1, 3)
        # 4. events, phases, alignment
        ref_events = _reference_events(ref_traj, cam, obs.lane_y_m)
        plan = plan_phases(sty.analysis_phases, obs.events, ref_events)
        if plan.merged:
            why = ("without a calibrated camera the water line is unknown, so hand entry and "
                   "exit are not found" if cam is None else "their starting events were not "
                   "found")
            warnings.append(f"phases {', '.join(plan.merged)} are merged into the phase "
                            f"before: {why}")
        cuts = {"l": cut_phases(obs.events, plan, "l")}
        if sty.alternate:
            cuts["r"] = cut_phases(obs.events, plan, "r")
        if cuts["l"].count < MIN_CYCLES:
            raise StrokelabError(
                f"{video}: {cuts['l'].count} complete stroke cycle"
                f"{'s' if cuts['l'].count != 1 else ''} found in {track.t[-1]:.1f} s; the "
                f"comparison needs at least {MIN_CYCLES}: film the swimmer for at least "
                f"{(MIN_CYCLES + 1) * obs.period_s:.0f} s in view")
        ref_cut = cut_phases(ref_events, plan, "l")
        rc = reference_cycle(ref_cut)
        ref_t = time_map(cuts["l"], ref_cut, rc, track.t)
        report(progress, "events", 3, 3)
        # 5. the reference where the swimmer is
        report(progress, "placement", 0, 1)
        placement = place_reference(ref_traj, ref_t, track, cam)
        warnings.extend(placement.warnings)
        report(progress, "placement", 1, 1)
        # 6. angles, per phase, faults
        report(progress, "compare", 0, 1)
        supine = sty.orientation == "supine"
        names = track.names
        observed = joint_angles(swimmer_frame(track.keypoints, names), names, config, supine)
        reference_px = placement.pixels
        ref_ok = np.isfinite(reference_px).all(axis=2).any(axis=1)
        reference_ang = {k: np.full(len(track), np.nan) for k in observed}
        if ref_ok.sum() > 2:
            r = joint_angles(swimmer_frame(reference_px, names), names, config, supine)
            reference_ang = r
        confidence = _confidence(track, config)
        if placement.trajectory is not None and cam is not None:
            view = measurability(placement.trajectory.keypoints, names, config,
                                 cam.position_m)
        else:
            view = {n: (True, None) for n in config.angles}
        unmeasurable = [n for n, (ok, _) in view.items() if not ok]
        if unmeasurable:
            warnings.append("not measurable from this view (their plane is turned away from "
                            "the camera): " + ", ".join(unmeasurable))
        rows = phase_rows(track.t, observed, reference_ang, confidence, cuts, config)
        summary = summarize(rows, config, {n: ok for n, (ok, _) in view.items()})
        frames_idx = np.arange(len(track))
        faults = find_faults(summary, config, track.t, frames_idx, observed, reference_ang,
                             confidence, cuts)
        style_warning = _style_warning(obs, sty)
        if style_warning:
            warnings.append(style_warning)
        metrics = _metrics(obs, cuts["l"], cam, placement)
        metrics["fps"] = round(info.fps, 3)
        report(progress, "compare", 1, 1)
        # the per-frame table
        cyc, ph, frac = cuts["l"].label(track.t)
        rcut = cuts.get("r", cuts["l"])
        _, rph, rfrac = rcut.label(track.t)
        ref_frame = np.full(len(track), -1)
        okt = np.isfinite(ref_t)
        ref_frame[okt] = np.clip(np.searchsorted(ref_traj.t, ref_t[okt]), 0, len(ref_traj) - 1)
        table = FrameTable(
            frame=frames_idx, t=track.t, cycle=cyc,
            phase=[plan.names[k] if k >= 0 else "" for k in ph], phase_fraction=frac,
            r_phase=[plan.names[k] if k >= 0 else "" for k in rph], r_phase_fraction=rfrac,
            ref_t=ref_t, ref_frame=ref_frame, observed=observed, reference=reference_ang,
            names=tuple(names), obs_px=track.keypoints, ref_px=reference_px,
            obs_score=track.scores)
        fps = info.fps
        cut = cuts["l"]
        cycles = [CycleRow(index=c, start_s=round(float(cut.starts[c, 0]), 4),
                           end_s=round(float(cut.ends[c]), 4),
                           start_frame=round(cut.starts[c, 0] * fps),
                           end_frame=round(cut.ends[c] * fps),
                           rate_cpm=round(60.0 / float(cut.ends[c] - cut.starts[c, 0]), 2))
                  for c in range(cut.count)]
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
                                       reference_cycle=rc),
                    "height_m": height_m},
            metrics=metrics, cycles=cycles, phases=list(plan.names),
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

    files = {"report_json": "report.json", "errors_csv": "errors.csv",
             "frames_csv": "frames.csv", "report_html": "report.html"}
    if videos:
        files.update(reference_video="reference.mp4", side_by_side="side_by_side.mp4",
                     overlay="overlay.mp4")
    written += [out / f for f in files.values()]
    table.save_csv(out / "frames.csv")
    html.write_errors_csv(rep, out / "errors.csv")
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
