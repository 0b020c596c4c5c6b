"""Calibration boards (``sample_configs/boards/*.yaml``) and finding them in an image.

A board is a checkerboard or a ChArUco board of ``columns`` x ``rows`` squares (squares, not
inner corners) of ``square_size_m`` metres. Object points lie in the board plane, z = 0, in
metres, x along the columns and y along the rows, origin at the board's top-left corner as
printed (ChArUco: OpenCV's convention) or at the first inner corner (checkerboard).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Annotated, Literal

import cv2
import numpy as np
from pydantic import Field, StrictInt, field_validator

from common import configio
from common.configio import Invalid, Strict
from vision.errors import VisionError

log = logging.getLogger(__name__)

Positive = Annotated[float, Field(gt=0)]


def aruco_dictionaries() -> list[str]:
    """Names of the predefined ArUco dictionaries of this OpenCV (``DICT_5X5_100``...)."""
    return sorted(n for n in dir(cv2.aruco) if n.startswith("DICT_")
                  and isinstance(getattr(cv2.aruco, n), int))




class CalibrationSettings(Strict):
    """How views are chosen and rejected (the ``calibration:`` section of a board file)."""

    candidate_frames: Annotated[StrictInt, Field(ge=1)]
    max_views: Annotated[StrictInt, Field(ge=3)]
    min_views: Annotated[StrictInt, Field(ge=3)]
    min_corners: Annotated[StrictInt, Field(ge=6)]
    reject_factor: Annotated[float, Field(gt=1)]
    reject_floor_px: Positive
    coverage_warning: Annotated[float, Field(ge=0, le=1)]


class BoardConfig(Strict):
    """A board file: geometry, and for ChArUco the marker size and ArUco dictionary."""

    type: Literal["checkerboard", "charuco"]
    columns: Annotated[StrictInt, Field(ge=3)]
    rows: Annotated[StrictInt, Field(ge=3)]
    square_size_m: Positive
    marker_size_m: Positive | None = None
    dictionary: str | None = None
    legacy_pattern: bool = False
    calibration: CalibrationSettings

    @field_validator("dictionary")
    @classmethod
    def _known_dictionary(cls, name: str | None) -> str | None:
        if name is not None and name not in aruco_dictionaries():
            raise ValueError(f"unknown ArUco dictionary {name!r}; OpenCV has "
                             f"{', '.join(aruco_dictionaries())}")
        return name

    def check(self) -> None:
        if self.type == "charuco":
            if self.marker_size_m is None:
                raise Invalid(("marker_size_m",), "a ChArUco board needs marker_size_m")
            if self.dictionary is None:
                raise Invalid(("dictionary",), "a ChArUco board needs its ArUco dictionary, "
                                               "like DICT_5X5_100")
            if self.marker_size_m >= self.square_size_m:
                raise Invalid(("marker_size_m",), f"the markers ({self.marker_size_m} m) must "
                              f"be smaller than the squares ({self.square_size_m} m)")
            n_markers = (self.columns * self.rows) // 2
            size = cv2.aruco.getPredefinedDictionary(
                getattr(cv2.aruco, self.dictionary)).bytesList.shape[0]
            if n_markers > size:
                raise Invalid(("dictionary",), f"{self.dictionary} holds {size} markers; "
                              f"this board needs {n_markers}")
        else:
            for name in ("marker_size_m", "dictionary"):
                if getattr(self, name) is not None:
                    raise Invalid((name,), "a checkerboard has no markers; remove this field")
        s = self.calibration
        if s.min_views > s.max_views:
            raise Invalid(("calibration", "min_views"),
                          f"must not exceed max_views ({s.max_views})")


@dataclass(frozen=True)
class Detection:
    """One view of the board: ``object_points [N,3]`` (m, board frame, z = 0) and
    ``image_points [N,2]`` (px)."""

    object_points: np.ndarray
    image_points: np.ndarray


@dataclass(frozen=True)
class Board:
    """A loaded board file and its detector."""

    config: BoardConfig
    source: str

    @property
    def kind(self) -> str:
        return self.config.type

    def describe(self) -> str:
        c = self.config
        extra = f", {c.dictionary}, markers {c.marker_size_m} m" if c.type == "charuco" else ""
        return (f"{c.type} of {c.columns} x {c.rows} squares of {c.square_size_m} m{extra} "
                f"({self.source})")

    @cached_property
    def charuco(self) -> cv2.aruco.CharucoBoard:
        c = self.config
        dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, c.dictionary))
        board = cv2.aruco.CharucoBoard((c.columns, c.rows), c.square_size_m, c.marker_size_m,
                                       dictionary)
        board.setLegacyPattern(c.legacy_pattern)
        return board

    @cached_property
    def _detector(self) -> cv2.aruco.CharucoDetector:
        return cv2.aruco.CharucoDetector(self.charuco)

    @cached_property
    def checkerboard_points(self) -> np.ndarray:
        """[(columns-1)*(rows-1), 3] inner corners, row by row, metres."""
        c = self.config
        nx, ny = c.columns - 1, c.rows - 1
        grid = np.mgrid[0:nx, 0:ny].T.reshape(-1, 2) * c.square_size_m
        return np.hstack([grid, np.zeros((len(grid), 1))])

    def detect(self, image: np.ndarray) -> Detection | None:
        """Find the board in ``image`` ([H,W] or [H,W,3] uint8); None when it is not there or
        shows fewer than ``calibration.min_corners`` corners."""
        gray = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        if self.config.type == "checkerboard":
            return self._detect_checkerboard(gray)
        return self._detect_charuco(gray)

    def _detect_checkerboard(self, gray: np.ndarray) -> Detection | None:
        c = self.config
        pattern = (c.columns - 1, c.rows - 1)
        found, corners = cv2.findChessboardCorners(
            gray, pattern, flags=cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
            | cv2.CALIB_CB_FAST_CHECK)
        if found:
            corners = cv2.cornerSubPix(
                gray, corners, (5, 5), (-1, -1),
                (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-3))
        else:  # the sector-based detector copes better with blur and noise, but is slower
            found, corners = cv2.findChessboardCornersSB(
                gray, pattern, flags=cv2.CALIB_CB_NORMALIZE_IMAGE | cv2.CALIB_CB_ACCURACY)
            if not found:
                return None
            # It lists the corners from the other end than findChessboardCorners does (every
            # one of 200 rendered views; tests/render/test_board.py): the board's pose would
            # come out turned by 180 degrees. One order for both detectors:
            corners = corners[::-1]
        return Detection(self.checkerboard_points.copy(), corners.reshape(-1, 2).astype(float))

    def _detect_charuco(self, gray: np.ndarray) -> Detection | None:
        corners, ids, _, _ = self._detector.detectBoard(gray)
        if ids is None or len(ids) < self.config.calibration.min_corners:
            return None
        obj, img = self.charuco.matchImagePoints(corners, ids)
        if obj is None or len(obj) < self.config.calibration.min_corners:
            return None
        return Detection(obj.reshape(-1, 3).astype(float), img.reshape(-1, 2).astype(float))

    def not_found_message(self, where: str) -> str:
        c = self.config
        if c.type == "checkerboard":
            hint = (f"check rows ({c.rows}) and columns ({c.columns}) in {self.source}: they "
                    f"count squares, so the board has {c.columns - 1} x {c.rows - 1} inner "
                    "corners, and the whole board must be in view")
        else:
            hint = (f"check rows ({c.rows}), columns ({c.columns}) and dictionary "
                    f"({c.dictionary}) in {self.source}"
                    + ("" if c.legacy_pattern else ", or set legacy_pattern: true for boards "
                       "from OpenCV < 4.6 or calib.io with an even number of rows"))
        return f"no {c.type} board found in any frame of {where}; {hint}"


def load_board(path: Path) -> Board:
    """Read and validate a board YAML file; errors name the file and line."""
    data, source = configio.read_yaml(Path(path))
    config = configio.validate(BoardConfig, data, source)
    if config.type == "charuco":
        try:
            Board(config, str(path)).charuco  # noqa: B018  (builds the OpenCV board)
        except cv2.error as e:
            raise VisionError(f"{path}: OpenCV cannot build this ChArUco board: "
                              f"{e.err or e}") from None
    return Board(config, str(path))
