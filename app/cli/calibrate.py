"""``strokelab calibrate``: camera intrinsics from a board, camera pose from pool landmarks."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from app.cli.options import JsonOpt
from app.cli.output import emit, fmt
from common.errors import StrokelabError
from common.files import check_writable

calibrate_app = typer.Typer(add_completion=False, no_args_is_help=True,
                            pretty_exceptions_enable=False, rich_markup_mode=None,
                            help="Calibrate cameras: intrinsics from a board, the pose in the "
                                 "pool from landmarks.")

class MediumOpt(StrEnum):
    air = "air"
    water = "water"


def _check_out(out: Path) -> None:
    check_writable(out, suffix=".toml", example="cam.toml")


def _px(value: float | None, undefined: str) -> str:
    text = fmt(value, ".2f", "")
    return f"{text} px" if text else undefined


def _save(out: Path, cams: list) -> None:
    from vision.camera import save_cameras

    try:
        save_cameras(out, cams)
    except OSError as e:
        raise StrokelabError(f"cannot write {out}: {e.strerror or e}") from None


@calibrate_app.command()
def intrinsics(
    source: Annotated[Path, typer.Argument(help="A video file or a folder of images of the "
                                                "board.")],
    board: Annotated[Path, typer.Option("--board", help="Board YAML (sample_configs/boards/).")],
    out: Annotated[Path, typer.Option("--out", help="Camera file to write (calibration.toml).")],
    fisheye: Annotated[bool, typer.Option("--fisheye", help="Fit the fisheye lens model.")]
    = False,
    name: Annotated[str | None, typer.Option(
        "--name", help="Camera name [default: the source's file name].")] = None,
    medium: Annotated[MediumOpt | None, typer.Option(
        "--medium", help="Where the lens sits; calibrate underwater cameras in water "
                         "[default: water].")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Intrinsics (focal lengths, principal point, distortion) from views of a board."""
    from vision.calibration import calibrate_intrinsics, load_board

    _check_out(out)
    b = load_board(board)
    r = calibrate_intrinsics(source, b, fisheye=fisheye, name=name,
                             medium=medium.value if medium else None)
    _save(out, [r.camera])
    emit(r.summary(), None, as_json, lambda s: "\n".join([
        f"{r.camera.name}: RMS {s['rms_px']:.3f} px over {s['views_used']} views "
        f"({s['views_rejected']} rejected; board in {r.frames_with_board} of "
        f"{r.frames_examined} frames examined), corners cover {r.coverage:.0%} of the image",
        f"  fx {s['fx']:.2f}  fy {s['fy']:.2f}  cx {s['cx']:.2f}  cy {s['cy']:.2f}  "
        f"dist [{', '.join(f'{d:+.5f}' for d in s['dist'])}]",
        *(f"  {label}: {e:.3f} px" for label, e in r.per_view_rms_px.items()),
        *(f"  {label}: {e:.3f} px (rejected)" for label, e in r.rejected_rms_px.items()),
        *(f"  warning: {note}" for note in r.notes),
        f"wrote {out}"]))


@calibrate_app.command()
def pool(
    camera: Annotated[Path, typer.Option("--camera", help="Camera file with the intrinsics.")],
    points: Annotated[Path, typer.Option("--points", help="Landmarks YAML: pool landmarks "
                                                          "and their pixels.")],
    out: Annotated[Path, typer.Option("--out", help="Camera file to write (may be --camera).")],
    name: Annotated[str | None, typer.Option(
        "--name", help="Which camera of the file [default: its only one].")] = None,
    config: Annotated[Path | None, typer.Option(
        "--config", help="PnP settings [default: sample_configs/calibration.yaml].")] = None,
    as_json: JsonOpt = False,
) -> None:
    """The camera's pose in the pool frame from at least 4 landmarks seen in its image."""
    from vision.calibration import calibrate_pool, load_landmarks
    from vision.calibration.pool import load_pnp_settings
    from vision.camera import load_camera, load_cameras

    _check_out(out)
    pnp = load_pnp_settings(config)
    cam = load_camera(camera, name)
    r = calibrate_pool(cam, load_landmarks(points), pnp)
    cams = [r.camera if c.name == cam.name else c for c in load_cameras(camera)]
    _save(out, cams)
    def lines(s) -> str:
        x, y, z = s["camera_position_m"]
        left_out = s["landmarks_left_out"]
        refracted = " (refracted fit)" if r.refracted else ""
        return "\n".join([
            f"{cam.name}: RMS {s['rms_px']:.2f} px over the {s['landmarks_used']} landmarks "
            f"used, {_px(s['rms_all_px'], 'undefined (one lies behind the camera)')} over all "
            f"{len(r.errors_px)}; camera at x {x:.3f} m, y {y:+.3f} m, z {z:+.3f} m{refracted}",
            *(f"  {n}: {_px(e, 'behind the camera')}" + (" (left out)" if n in r.outliers else "")
              for n, e in r.errors_px.items()),
            *([f"  left out: {', '.join(left_out)}"] if left_out else []),
            f"wrote {out}"])

    emit(r.summary(), None, as_json, lines)
