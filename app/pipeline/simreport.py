"""The simulation-only report (``strokelab report``): the reference swimmer alone, for teaching.

``sim_report(out, style=S | trajectory=T.npz)`` simulates the style (25 m by default) or reads a
swim simulated before, measures it from the Trajectory alone, and writes into ``out``, all or
nothing (:func:`app.pipeline.outputs.output_folder`):

- ``sim_report.json``: the figures and the per phase x joint table (:data:`FORMAT`, described in
  docs/reports.md, "Simulation-only report");
- ``sim_report.html``: one offline page in the look of report.html (:mod:`app.report.simhtml`);
- ``reference.mp4``: the swimmer passing the sample side window (``run_render``,
  ``at_camera=True``), cut to the part of the swim the window sees.

Cycles and phases come from the comparison's own event detector (:mod:`app.analysis`) on the 3D
keypoints seen from the side, with the heights above the water from z, and the style file's
``analysis_phases``: the same cuts a comparison uses for its reference. The first
:data:`SETTLE_CYCLES` cycles (the start from rest) are left out of every figure.
"""

from __future__ import annotations

import logging
import math
import shutil
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from common.errors import StrokelabError
from common.progress import Progress, report

log = logging.getLogger(__name__)

FORMAT = "strokelab.sim_report/1"
SUMMARY_KEYS = ("style", "cycle_s", "distance_m", "mean_speed_mps", "stroke_rate_cpm",
                "stroke_length_m", "max_roll_deg", "report_html", "report_json")
STAGES = ("swim", "phases", "key frames", "render", "report")
DEFAULT_DISTANCE_M = 25.0
SETTLE_CYCLES = 2  # cycles of the start from rest, left out of the figures
MIN_CYCLES = 2  # steady cycles the report needs
SPEED_SMOOTH_S = 0.1  # the hip speed is smoothed over this window (Savitzky-Golay)
CAMERAS = ("side_window", "deck")  # sample_configs/cameras/, key frames from both
VIDEO_CAMERA = "side_window"
VIDEO_MARGIN_M = 1.5  # the video runs while the hips are this far beyond the window's view
# the joints of the per-phase table and plots: (degree of freedom without side, label)
MAIN_JOINTS = (("shoulder_flexion", "Shoulder flexion"),
               ("shoulder_abduction", "Shoulder abduction"),
               ("shoulder_rotation", "Shoulder rotation"),
               ("elbow_flexion", "Elbow flexion"), ("hip_flexion", "Hip flexion"),
               ("knee_flexion", "Knee flexion"), ("ankle_plantarflexion", "Ankle plantarflexion"))
ARM_JOINTS = ("shoulder_", "elbow_", "wrist_")  # they take their own arm's phases
FILES = {"report_json": "sim_report.json", "report_html": "sim_report.html",
         "video": "reference.mp4"}


@dataclass
class JointRow:
    """One joint degree of freedom in one phase, over the steady cycles (degrees): the mean of
    the per-cycle means, their spread (sd across cycles), and the lowest and highest sample."""

    phase: str
    joint: str
    arm: str  # the arm whose phases it takes: "l" or "r"
    mean_deg: float
    sd_deg: float
    min_deg: float
    max_deg: float
    cycles: int


@dataclass
class CycleFigures:
    index: int  # the steady cycle, counted from 0 at the first cycle after the start
    start_s: float
    end_s: float
    rate_cpm: float
    speed_mps: float
    length_m: float


@dataclass
class SimReport:
    """The ``sim_report.json`` contract (docs/reports.md, "Simulation-only report")."""

    style: str
    orientation: str
    cycle_s: float  # the cycle duration the style was simulated at
    breathing: str | None
    distance_m: float  # the hips' path from start to end of the whole swim
    duration_s: float
    period_s: float  # the stroke period the detector measured
    steady: dict  # from_s, to_s, cycles, skipped
    mean_speed_mps: float
    speed_cv: float  # intra-cycle variation: sd / mean of the hip speed over the steady cycles
    min_speed_mps: float
    max_speed_mps: float
    stroke_rate_cpm: float
    stroke_length_m: float
    max_roll_deg: float  # the larger of the shoulder's and the pelvis' over the steady cycles
    roll: dict  # {"shoulder"|"pelvis": {"max_deg", "left_deg", "right_deg"}}
    kicks_per_cycle: float | None
    phases: list[str]
    merged: list[str]
    cycles: list[CycleFigures]
    table: list[JointRow]
    key_frames: list[dict] = field(default_factory=list)  # phase, t_s, cycle
    inputs: dict = field(default_factory=dict)
    outputs: dict = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    format: str = FORMAT

    def to_dict(self) -> dict:
        from common.jsonsafe import json_safe

        d = asdict(self)
        return json_safe({"format": d.pop("format"), **d})

    def save(self, path: Path) -> Path:
        import json

        from common.files import atomic_write_text

        return atomic_write_text(Path(path), json.dumps(self.to_dict(), indent=1,
                                                        allow_nan=False) + "\n")

    @classmethod
    def load(cls, path: Path) -> SimReport:
        import json

        d = json.loads(Path(path).read_text(encoding="utf-8"))
        if d.get("format") != FORMAT:
            raise StrokelabError(f"{path}: not a {FORMAT} file")
        d["cycles"] = [CycleFigures(**c) for c in d["cycles"]]
        d["table"] = [JointRow(**r) for r in d["table"]]
        return cls(**d)

    def summary(self, out: Path) -> dict:
        """The CLI's ``--json`` (SUMMARY_KEYS)."""
        out = Path(out)
        return {"style": self.style, "cycle_s": self.cycle_s, "distance_m": self.distance_m,
                "mean_speed_mps": self.mean_speed_mps, "stroke_rate_cpm": self.stroke_rate_cpm,
                "stroke_length_m": self.stroke_length_m, "max_roll_deg": self.max_roll_deg,
                "report_html": str(out / FILES["report_html"]),
                "report_json": str(out / FILES["report_json"])}


@dataclass
class Series:
    """What the page plots: per sample the time, the hip speed along the lane, the shoulder
    and pelvis roll; per arm its phase cut; the joint angles in degrees by name."""

    t: np.ndarray
    speed_mps: np.ndarray
    shoulder_roll_deg: np.ndarray
    pelvis_roll_deg: np.ndarray
    cuts: dict  # "l", "r" -> app.analysis.phases.PhaseCut
    steady_from: dict  # arm -> the first steady cycle of its cut
    ref_cycle: int  # the steady left-arm cycle the key frames show
    joints_deg: dict[str, np.ndarray]


def _r(x, digits: int = 3):
    if x is None:
        return None
    x = float(x)
    return round(x, digits) if math.isfinite(x) else None


def _arm(joint: str, alternate: bool) -> str:
    side, _, rest = joint.partition("_")
    if alternate and side == "r" and rest.startswith(ARM_JOINTS):
        return "r"
    return "l"


def measure(traj, style) -> tuple[SimReport, Series]:
    """The figures of a swim, from its Trajectory and its :class:`sim.style.Style` (for the
    analysis phases and orientation), without writing anything."""
    from app.analysis.angles import sagittal_frame
    from app.analysis.cycles import stroke_period
    from app.analysis.events import detect_events
    from app.analysis.phases import cut_phases, plan_phases, reference_cycle
    from app.analysis.signals import smooth
    from sim.metrics import hip_xy, roll_deg

    names = tuple(traj.keypoint_names)
    t = np.asarray(traj.t, dtype=float)
    pts = sagittal_frame(traj.keypoints, names)
    period = stroke_period(t, pts, names)
    events = detect_events(t, pts, names, period, height=traj.keypoints[..., 2])
    plan = plan_phases(style.analysis_phases, events, arm="l")
    arms = "lr" if style.alternate else "l"
    cuts = {a: cut_phases(events, plan, a) for a in arms}
    left = cuts["l"]
    warnings: list[str] = []
    skip = SETTLE_CYCLES if left.count >= SETTLE_CYCLES + MIN_CYCLES else max(
        0, left.count - MIN_CYCLES)
    if left.count - skip < MIN_CYCLES:
        n = left.count
        raise StrokelabError(
            f"{n} complete stroke cycle{'s' if n != 1 else ''} found in {t[-1] - t[0]:.1f} s "
            f"of swim; the report needs at least {MIN_CYCLES} after the start from rest: "
            f"swim for at least {(SETTLE_CYCLES + MIN_CYCLES + 1) * period:.0f} s")
    if skip < SETTLE_CYCLES:
        warnings.append(f"only {left.count} cycles: the figures include the start from rest")
    a, b = float(left.starts[skip, 0]), float(left.ends[-1])
    steady_from = {"l": skip}
    if "r" in cuts:  # the right arm's first cycle that starts after the left's steady start
        rs = cuts["r"].starts[:, 0]
        steady_from["r"] = int(np.searchsorted(rs, a - 1e-9))
    if plan.merged:
        many = "s" if len(plan.merged) > 1 else ""
        warnings.append(f"the {' and '.join(plan.merged)} phase{many} merged into the phase "
                        "before: their starting events were not found")

    # speed along the lane (the hips' midpoint), intra-cycle from its smoothed derivative
    xy = hip_xy(traj)
    sel = (t >= a) & (t <= b)
    i0, i1 = np.flatnonzero(sel)[[0, -1]]
    lane = xy[i1] - xy[i0]
    u = lane / max(float(np.linalg.norm(lane)), 1e-9)
    s = (xy - xy[0]) @ u
    speed = np.gradient(smooth(s, t, SPEED_SMOOTH_S), t)
    figures = []
    for k, c in enumerate(range(skip, left.count)):
        c0, c1 = float(left.starts[c, 0]), float(left.ends[c])
        ds = float(np.interp(c1, t, s) - np.interp(c0, t, s))
        figures.append(CycleFigures(k, _r(c0, 4), _r(c1, 4), _r(60.0 / (c1 - c0), 2),
                                    _r(ds / (c1 - c0)), _r(ds)))
    durations = left.durations_s()[skip:]
    mean_speed = float((np.interp(b, t, s) - np.interp(a, t, s)) / (b - a))
    rate = 60.0 / float(np.mean(durations))
    v = speed[sel]
    # roll from prone (or supine), the left side up positive: supine, the raw roll falls from
    # 180 as the left side rises (sim.metrics.roll_deg), so its offset is turned round
    ref, sign = (0.0, 1.0) if style.orientation == "prone" else (180.0, -1.0)
    roll = {seg: sign * ((roll_deg(traj, box) - ref + 180.0) % 360.0 - 180.0)
            for seg, box in (("shoulder", "torso"), ("pelvis", "pelvis"))}
    roll_fig = {seg: {"max_deg": _r(np.abs(r[sel]).max(), 1), "left_deg": _r(r[sel].max(), 1),
                      "right_deg": _r(-r[sel].min(), 1)} for seg, r in roll.items()}
    kicks = sum(int(((events[f"{x}_kick_down"] >= a) & (events[f"{x}_kick_down"] < b)).sum())
                for x in "lr")

    # the joints per phase, each side with its own arm's phases (trunk and legs: the left's)
    deg = {n: np.degrees(traj.joint_angles[:, j]) for j, n in enumerate(traj.joint_names)}
    labels = {arm: cut.label(t) for arm, cut in cuts.items()}
    table = []
    for joint, series in deg.items():
        arm = _arm(joint, style.alternate)
        cyc, ph, _ = labels[arm]
        steady = cyc >= steady_from[arm]
        for k, phase in enumerate(plan.names):
            m = steady & (ph == k)
            if not m.any():
                continue
            per = [float(series[m & (cyc == c)].mean()) for c in np.unique(cyc[m])]
            table.append(JointRow(phase, joint, arm, _r(np.mean(per), 2),
                                  _r(np.std(per), 2), _r(series[m].min(), 2),
                                  _r(series[m].max(), 2), len(per)))
    rc = reference_cycle(left, skip=skip)
    xy_all = np.linalg.norm(xy[-1] - xy[0])
    meta = traj.metadata or {}
    rep = SimReport(
        style=style.name, orientation=style.orientation,
        cycle_s=_r(meta.get("cycle_duration_s", style.cycle_duration_s), 4),
        breathing=meta.get("breathing"), distance_m=_r(xy_all, 2),
        duration_s=_r(t[-1] - t[0], 2), period_s=_r(period, 4),
        steady={"from_s": _r(a, 3), "to_s": _r(b, 3), "cycles": len(durations),
                "skipped": skip},
        mean_speed_mps=_r(mean_speed), speed_cv=_r(np.std(v) / np.mean(v)),
        min_speed_mps=_r(v.min()), max_speed_mps=_r(v.max()), stroke_rate_cpm=_r(rate, 2),
        stroke_length_m=_r(mean_speed * 60.0 / rate),
        max_roll_deg=max(f["max_deg"] for f in roll_fig.values()), roll=roll_fig,
        kicks_per_cycle=_r(kicks / len(durations), 2), phases=list(plan.names),
        merged=list(plan.merged), cycles=figures, table=table, warnings=warnings)
    series = Series(t, speed, roll["shoulder"], roll["pelvis"], cuts, steady_from, rc, deg)
    return rep, series


def _style_of(traj, path: Path):
    """The style a trajectory was swum with: the file its config names, else its name."""
    from sim.body import build_body
    from sim.config import SwimmerConfig
    from sim.style import load_style

    meta = traj.metadata or {}
    name = ((meta.get("config") or {}).get("swim") or {}).get("style") or meta.get("style")
    if not name:
        raise StrokelabError(f"--trajectory {path}: it does not say which style it swims "
                             "(no metadata style); give --style to simulate one instead")
    try:
        return load_style(name, build_body(SwimmerConfig.load()))
    except StrokelabError as e:
        if Path(str(name)).suffix in (".yaml", ".yml") and meta.get("style"):
            try:  # the file has moved: the style of that name
                return load_style(meta["style"], build_body(SwimmerConfig.load()))
            except StrokelabError:
                pass
        raise StrokelabError(f"--trajectory {path}: its style {name!r} cannot be read: {e}"
                             ) from None


def _camera_path(name: str) -> Path:
    from sim.config import sample_configs_dir

    return sample_configs_dir() / "cameras" / f"{name}.toml"


def _scene():
    from vision.pool import load_pool
    from vision.render import load_render_config

    cfg = load_render_config()
    return cfg, load_pool(cfg.pool)


def key_frames(traj, series: Series, plan_names: list[str], size: tuple[int, int],
               quality: int = 85, progress: Progress | None = None) -> dict[str, list[bytes]]:
    """JPEG images at each phase start of the steady cycle ``series.ref_cycle`` (left arm)
    through each sample camera: {camera: [JPEG per phase]}. The swimmer is placed in the render
    config's lane with its hips at the camera's x in the middle of that cycle."""
    import cv2

    from sim.metrics import hip_xy
    from vision.camera import load_camera
    from vision.render import Motion, Renderer
    from vision.render.scene import swim_offset_m

    cfg, pool = _scene()
    cut = series.cuts["l"]
    rc = series.ref_cycle
    times = cut.starts[rc]
    mid = 0.5 * (cut.starts[rc, 0] + cut.ends[rc])
    hip = hip_xy(traj)
    hip_x = float(np.interp(mid, traj.t, hip[:, 0]))
    out: dict[str, list[bytes]] = {}
    total = len(CAMERAS) * len(times)
    report(progress, "key frames", 0, total)
    for ci, name in enumerate(CAMERAS):
        cam = load_camera(_camera_path(name))
        offset = swim_offset_m(pool, cfg.lane, traj.keypoints)
        offset[0] = cam.position_m[0] - hip_x
        motion = Motion(traj.t, tuple(traj.box_names), traj.box_pos, traj.box_quat,
                        traj.box_half_size, tuple(traj.keypoint_names), traj.keypoints,
                        offset)
        shots = []
        with Renderer(cam, motion, pool, cfg, size=size) as r:
            for k, tk in enumerate(times):
                if not np.isfinite(tk):
                    shots.append(b"")
                    continue
                ok, buf = cv2.imencode(".jpg", r.render(float(tk)).image,
                                       [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
                if not ok:
                    raise StrokelabError(f"key frame {plan_names[k]} ({name}) does not encode "
                                         "as JPEG")
                shots.append(buf.tobytes())
                report(progress, "key frames", ci * len(times) + k + 1, total)
        out[name] = shots
    return out


def video_window(traj, series: Series, camera) -> slice:
    """The samples during which the swimmer passes the camera's view (plus VIDEO_MARGIN_M each
    side), centred on the middle of the steady cycles, when ``at_camera`` puts that middle at
    the camera."""
    from sim.metrics import hip_xy
    from vision.camera import Plane

    cfg, pool = _scene()
    lane_y = float(pool.lane_centres_y()[cfg.lane])
    w, h = camera.size
    edges = camera.backproject(np.array([[0.0, h / 2], [w, h / 2]]), Plane.lane_plane(lane_y))
    half = 0.5 * abs(float(edges[1, 0] - edges[0, 0])) + VIDEO_MARGIN_M
    t = np.asarray(traj.t, dtype=float)
    xy = hip_xy(traj)
    cut = series.cuts["l"]
    a, b = cut.starts[series.steady_from["l"], 0], cut.ends[-1]
    i0, i1 = np.searchsorted(t, [a, b])
    i1 = min(i1, len(t) - 1)
    lane = xy[i1] - xy[i0]
    s = (xy - xy[i0]) @ (lane / max(float(np.linalg.norm(lane)), 1e-9))
    mid = 0.5 * (s[i0] + s[i1])
    inside = np.flatnonzero(np.abs(s - mid) <= half)
    return slice(int(inside[0]), int(inside[-1]) + 1)


def _sliced(traj, window: slice):
    import dataclasses

    per_sample = ("t", "box_pos", "box_quat", "keypoints", "joint_angles", "key_pose", "cycle",
                  "torso_density")
    return dataclasses.replace(traj, **{k: getattr(traj, k)[window] for k in per_sample})


def _check_out(out: Path) -> None:
    """An --out that cannot be a folder: refused before anything is simulated."""
    p = out
    while not p.exists() and p != p.parent:
        p = p.parent
    if p.exists() and not p.is_dir():
        what = "is a file" if p == out else f"{p} is a file"
        raise StrokelabError(f"--out {out}: {what}; give a folder")


def sim_report(out: Path, *, style: str | None = None, trajectory: Path | None = None,
               cycle_s: float | None = None, breathing: str | None = None,
               distance_m: float | None = None, seconds: float | None = None,
               video: bool = True, video_size: tuple[int, int] = (1280, 720),
               frame_size: tuple[int, int] = (640, 360), fps: float = 30.0,
               progress: Progress | None = None) -> SimReport:
    """Simulate ``style`` (``distance_m``, default 25 m, or ``seconds``; at ``cycle_s`` and
    ``breathing``, default the style's) or read ``trajectory``, and write the report into
    ``out`` (sim_report.json, sim_report.html, reference.mp4); return the :class:`SimReport`.
    Progress stages: STAGES."""
    from app.pipeline.outputs import output_folder
    from sim.body import build_body
    from sim.config import SwimmerConfig
    from sim.style import load_style
    from sim.trajectory import Trajectory, TrajectoryError

    start = time.perf_counter()
    out = Path(out)
    if style is not None and trajectory is not None:
        raise StrokelabError("give --style S or --trajectory T.npz, not both")
    if style is None and trajectory is None:
        raise StrokelabError("give --style S (a style to simulate) or --trajectory T.npz (a "
                             "swim simulated before)")
    given = [f for f, v in (("--cycle", cycle_s), ("--breathing", breathing),
                            ("--distance", distance_m), ("--seconds", seconds)) if v is not None]
    if trajectory is not None and given:
        raise StrokelabError(f"{', '.join(given)}: only with --style; a --trajectory was swum "
                             "with its own")
    traj = None
    if trajectory is not None:
        import zipfile

        if Path(trajectory).is_file() and not zipfile.is_zipfile(trajectory):
            raise StrokelabError(f"--trajectory {trajectory}: not a strokelab trajectory (not "
                                 "an .npz file; strokelab simulate --out T.npz writes one)")
        try:
            traj = Trajectory.load(trajectory)
        except TrajectoryError as e:
            raise StrokelabError(f"--trajectory {e}") from None
        sty = _style_of(traj, Path(trajectory))
    else:
        sty = load_style(style, build_body(SwimmerConfig.load()), cycle_s)
    if not sty.analysis_phases:
        raise StrokelabError(f"style {sty.name} ({sty.source}) names no analysis_phases; list "
                             "its phases with the event that starts each")
    _check_out(out)
    if video:
        from app.pipeline.render import video_camera

        video_cam = video_camera(_camera_path(VIDEO_CAMERA), size=video_size)
    with output_folder(out, "report") as written:
        if traj is None:
            import pydantic

            from sim.swim import SwimConfig, simulate

            if distance_m is None and seconds is None:
                distance_m = DEFAULT_DISTANCE_M
            try:
                config = SwimConfig(style=sty.source, distance_m=distance_m, seconds=seconds,
                                    cycle_duration_s=cycle_s, breathing=breathing)
            except pydantic.ValidationError as e:
                first = e.errors()[0]
                flag = {"distance_m": "--distance", "seconds": "--seconds"}.get(
                    str(first["loc"][0]) if first["loc"] else "", "--style")
                raise StrokelabError(f"{flag}: {first['msg'].removeprefix('Value error, ')}"
                                     ) from None
            traj = simulate(config, progress=progress)
        report(progress, "phases", 0, 1)
        rep, series = measure(traj, sty)
        report(progress, "phases", 1, 1)
        inputs = {"style": {"path": sty.source}, "simulated": trajectory is None}
        if trajectory is not None:
            from app.pipeline.analyze import sha256

            inputs["trajectory"] = {"path": str(trajectory), "sha256": sha256(Path(trajectory))}
        else:
            inputs["swim"] = {"distance_m": distance_m, "seconds": seconds,
                              "cycle_s": cycle_s, "breathing": breathing}
        rep.inputs = inputs
        cut = series.cuts["l"]
        rep.key_frames = [{"phase": p, "t_s": _r(cut.starts[series.ref_cycle, k], 3),
                           "cycle": series.ref_cycle - series.steady_from["l"]}
                          for k, p in enumerate(rep.phases)]
        shots = key_frames(traj, series, rep.phases, frame_size, progress=progress)
        files = {k: v for k, v in FILES.items() if video or k != "video"}
        written += [out / f for f in files.values()]
        videos = {}
        if video:
            tmp = out / ".render"
            written.append(tmp)
            tmp.mkdir(exist_ok=True)
            part = _sliced(traj, video_window(traj, series, video_cam))
            part.save(tmp / "swim.npz")
            from app.pipeline.render import run_render

            run_render(tmp / "swim.npz", _camera_path(VIDEO_CAMERA), tmp / "reference.mp4",
                       fps=fps, size=video_size, at_camera=True, progress=progress)
            (tmp / "reference.mp4").replace(out / FILES["video"])
            shutil.rmtree(tmp)
            videos["reference"] = out / FILES["video"]
        rep.outputs = files
        report(progress, "report", 0, 1)
        from app.report.simhtml import write_sim_html

        write_sim_html(rep, series, out, key_frames=shots, videos=videos)
        rep.save(out / FILES["report_json"])
        report(progress, "report", 1, 1)
    log.info("report: %s in %.1f s", rep.style, time.perf_counter() - start)
    return rep
