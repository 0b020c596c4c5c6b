"""The web app's settings (``sample_configs/web.yaml``), validated like every config: an error
names the file, line and field (:mod:`common.configio`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

from pydantic import Field

from common import configio
from common.configio import Invalid, Strict
from common.paths import sample_configs_dir


class LiveSettings(Strict):
    """The simulation-only live mode."""

    size: tuple[Annotated[int, Field(ge=64, le=3840)], Annotated[int, Field(ge=64, le=2160)]]
    fps: Annotated[float, Field(gt=0, le=60)]
    jpeg_quality: Annotated[int, Field(ge=10, le=100)]
    max_seconds: Annotated[float, Field(gt=0, le=3600)]
    max_running: Annotated[int, Field(ge=1, le=16)]

    def check(self) -> None:
        if self.size[0] % 2 or self.size[1] % 2:
            raise Invalid(("size",), f"{self.size[0]}x{self.size[1]}: give an even width and "
                                     "height (the sample cameras are scaled to it)")


class CalibrationSettings(Strict):
    """In-app calibration (``calibration:`` of web.yaml): the largest RMS reprojection errors
    (px) accepted from the board (intrinsics) and from the clicked landmarks (pose), and how
    many frames of a board video are looked at before its job is queued."""

    max_board_rms_px: Annotated[float, Field(gt=0)] = 1.0
    max_pose_rms_px: Annotated[float, Field(gt=0)] = 4.0
    precheck_frames: Annotated[int, Field(ge=1, le=150)] = 12


class WebConfig(Strict):
    """``max_upload_mb`` MB, ``retention_days`` days (0: keep), ``workers`` (0: one per core),
    ``progress_interval_s`` s, ``live``: :class:`LiveSettings`, ``calibration``:
    :class:`CalibrationSettings`."""

    max_upload_mb: Annotated[float, Field(gt=0)]
    retention_days: Annotated[float, Field(ge=0)]
    workers: Annotated[int, Field(ge=0, le=64)]
    progress_interval_s: Annotated[float, Field(gt=0, le=10)]
    live: LiveSettings
    calibration: CalibrationSettings = CalibrationSettings()

    def check(self) -> None:
        try:
            self.live.check()
        except Invalid as e:
            raise Invalid(("live", *e.loc), e.message) from None

    @classmethod
    def load(cls, path: Path | None = None) -> WebConfig:
        return configio.load(cls, Path(path) if path else sample_configs_dir() / "web.yaml")

    @property
    def max_upload_bytes(self) -> int:
        return int(self.max_upload_mb * 1024 * 1024)
