"""Calibrating in the app: the boards and pools a coach chooses from, a board video checked
before its intrinsics are queued, a frame of the footage to click landmarks on, and the pose
from those clicks.

The calibration itself is the vision package's (:mod:`vision.calibration`), called as
``strokelab calibrate intrinsics|pool`` calls it: the intrinsics run as a job
(:func:`app.web.worker.run_intrinsics`); the pose is :func:`vision.calibration.solve_pool_pose`
on the clicked landmarks (pool frame, m) and their pixels (px of the footage's frame).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.errors import StrokelabError
from common.paths import sample_configs_dir

log = logging.getLogger(__name__)


class CalibrationInputError(StrokelabError):
    """What the coach gave cannot be calibrated from (answered 422, saying what to do)."""


def boards_dir() -> Path:
    return sample_configs_dir() / "boards"


def board_names() -> list[str]:
    """The shipped boards (``sample_configs/boards/*.yaml``), by file stem."""
    return sorted(p.stem for p in boards_dir().glob("*.yaml"))


def board_label(name: str) -> str:
    return f"sample_configs/boards/{name}.yaml"


def load_board(name: str):
    """The :class:`vision.calibration.Board` of a shipped board named ``name``."""
    from vision.calibration import load_board as load

    if name not in board_names():
        raise CalibrationInputError(f"board {name!r}: choose one of {', '.join(board_names())} "
                                    "(sample_configs/boards/)")
    return load(boards_dir() / f"{name}.yaml")


def board_out(name: str) -> dict:
    """A board as the API lists it: ``name``, ``type``, ``columns``, ``rows`` (squares),
    ``square_size_m``, ``description``."""
    b = load_board(name)
    c = b.config
    return {"name": name, "type": c.type, "columns": c.columns, "rows": c.rows,
            "square_size_m": c.square_size_m, "description": b.describe().split(" (")[0]}


def pool_names() -> list[str]:
    from vision.pool import pools_dir

    return sorted(p.stem for p in pools_dir().glob("*.yaml"))


def load_pool(name: str):
    from vision.pool import load_pool as load

    if name not in pool_names():
        raise CalibrationInputError(f"pool {name!r}: choose one of {', '.join(pool_names())} "
                                    "(sample_configs/pools/)")
    return load(name)


def pool_out(name: str) -> dict:
    """A pool as the API lists it: ``name``, ``length_m``, ``width_m``, ``lanes`` and its
    ``landmarks`` [{``name``, ``pool_m`` [x, y, z] m}] in the pool file's order."""
    p = load_pool(name)
    return {"name": name, "length_m": p.length_m, "width_m": p.width_m, "lanes": p.lanes,
            "landmarks": [{"name": k, "pool_m": [float(v) for v in xyz]}
                          for k, xyz in p.landmarks.items()]}


def check_board_video(video: Path, board, frames: int, client_name: str) -> None:
    """Look for ``board`` in ``frames`` frames spread over ``video``; none with it is a
    :class:`CalibrationInputError` saying what to check (the board chosen, the whole board in
    view). The job then looks at the board's ``candidate_frames``."""
    from vision.calibration.frames import iter_frames

    seen = 0
    for _, image in iter_frames(video, frames):
        seen += 1
        if board.detect(image) is not None:
            return
    where = f"{client_name or 'the board video'} ({seen} frames spread over it examined)"
    msg = board.not_found_message(where).replace(board.source,
                                                 board_label(Path(board.source).stem))
    raise CalibrationInputError(msg + "; or choose the board that was filmed")


def footage_frame(path: Path, out: Path, client_name: str, t_s: float = 0.0
                  ) -> tuple[int, int]:
    """Write a frame of the footage (a video: the first frame at or after ``t_s`` s; or an
    image) to ``out`` as JPEG, atomically; its (width, height) px. Neither readable is a
    :class:`CalibrationInputError`."""
    import cv2

    from common.files import atomic_path
    from vision.errors import VisionError
    from vision.video import open_video

    data = np.fromfile(path, np.uint8)
    image = cv2.imdecode(data, cv2.IMREAD_COLOR) if data.size else None
    if image is None:
        try:
            with open_video(path) as reader:
                for frame in reader:
                    image = frame.image
                    if frame.t_s >= t_s - 1e-9:
                        break
        except VisionError:
            image = None
    if image is None:
        raise CalibrationInputError(f"{client_name or 'the footage'}: neither a video nor an "
                                    "image strokelab can read; upload a clip (MP4, MOV, AVI) "
                                    "or a frame of it (PNG, JPEG) from the camera to calibrate")
    ok, jpeg = cv2.imencode(".jpg", image, [int(cv2.IMWRITE_JPEG_QUALITY), 92])
    if not ok:
        raise StrokelabError("OpenCV could not encode the footage's frame as JPEG")
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(out) as tmp:
        tmp.write_bytes(jpeg.tobytes())
    return int(image.shape[1]), int(image.shape[0])


@dataclass(frozen=True)
class Click:
    """One landmark clicked: its ``name`` in the pool file and its ``pixel`` (u, v) px."""

    name: str
    pixel: tuple[float, float]


def parse_clicks(points, pool) -> list[Click]:
    """``points`` [{``landmark``, ``pixel`` [u, v]}] of the request, checked against ``pool``'s
    landmarks: a name it lacks, one given twice, a pixel that is not two numbers, or fewer
    than 4 points are :class:`CalibrationInputError` s."""
    from difflib import get_close_matches

    from vision.pool import MIN_LANDMARKS

    if not isinstance(points, list):
        raise CalibrationInputError("points: give a list of {landmark, pixel: [u, v]}")
    clicks: list[Click] = []
    for i, p in enumerate(points):
        name = p.get("landmark") if isinstance(p, dict) else None
        if not isinstance(name, str) or name not in pool.landmarks:
            near = get_close_matches(str(name), list(pool.landmarks), n=3)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise CalibrationInputError(f"points[{i}]: pool {pool.name!r} has no landmark "
                                        f"{name!r}{hint}")
        if any(c.name == name for c in clicks):
            raise CalibrationInputError(f"points[{i}]: {name} is clicked twice; undo one")
        try:
            u, v = (float(x) for x in p.get("pixel"))
        except (TypeError, ValueError):
            raise CalibrationInputError(f"points[{i}] ({name}): pixel must be [u, v] in the "
                                        "frame's pixels") from None
        if not (np.isfinite(u) and np.isfinite(v)):
            raise CalibrationInputError(f"points[{i}] ({name}): pixel ({u}, {v}) is not finite")
        clicks.append(Click(name, (u, v)))
    if len(clicks) < MIN_LANDMARKS:
        raise CalibrationInputError(
            f"the camera's pose needs at least {MIN_LANDMARKS} landmarks clicked, got "
            f"{len(clicks)}" + (f" ({', '.join(c.name for c in clicks)})" if clicks else "")
            + ": click more, spread over the image (lane-line ends, T-marks, wall corners), "
            "choosing for each which landmark it is")
    return clicks


def solve_pose(intrinsics: Path, pool, clicks: list[Click], max_rms_px: float):
    """The :class:`vision.calibration.PoolPoseResult` of the camera of ``intrinsics`` posed
    on ``clicks`` (:func:`vision.calibration.solve_pool_pose`, the shipped PnP settings).
    An RMS reprojection error over ``max_rms_px`` (px) is a :class:`CalibrationInputError`
    naming the landmarks worst off."""
    from vision.calibration import solve_pool_pose
    from vision.calibration.pool import load_pnp_settings
    from vision.camera import load_camera

    camera = load_camera(intrinsics)
    names = [c.name for c in clicks]
    pool_m = np.array([pool.landmarks[n] for n in names], float)
    pixels = np.array([c.pixel for c in clicks], float)
    r = solve_pool_pose(camera, pool_m, pixels, names, load_pnp_settings(),
                        where="the landmarks clicked")
    if r.rms_px > max_rms_px:
        worst = sorted(r.errors_px.items(), key=lambda kv: -kv[1])[:3]
        raise CalibrationInputError(
            f"the landmarks clicked fit a camera pose with an RMS reprojection error of "
            f"{r.rms_px:.1f} px, over the {max_rms_px:g} px accepted "
            "(calibration.max_pose_rms_px in web.yaml); worst: "
            + ", ".join(f"{n} {e:.1f} px" for n, e in worst)
            + ". Check that each click is the landmark chosen for it (undo and click again), "
              "that the pool is the one filmed, and that the board video is of this camera")
    log.info("pose from %d landmarks: RMS %.2f px, camera at %s m", len(clicks), r.rms_px,
             np.round(r.camera.position_m, 3))
    return r
