"""Camera calibration: intrinsics from views of a board, pool extrinsics from landmarks.

- :mod:`.board`: board files (checkerboard, ChArUco) and their detection;
- :mod:`.frames`: frames from a video or a folder of images;
- :mod:`.intrinsics`: view selection, calibration with outlier rejection;
- :mod:`.pool`: landmarks files and the camera pose by PnP (the pool files themselves:
  :mod:`vision.pool`).
"""

from vision.calibration.board import Board, BoardConfig, Detection, load_board
from vision.calibration.intrinsics import IntrinsicsResult, calibrate_intrinsics
from vision.calibration.pool import (
    Landmarks,
    PoolPoseResult,
    calibrate_pool,
    load_landmarks,
    solve_pool_pose,
)

__all__ = ["Board", "BoardConfig", "Detection", "IntrinsicsResult", "Landmarks",
           "PoolPoseResult", "calibrate_intrinsics", "calibrate_pool", "load_board",
           "load_landmarks", "solve_pool_pose"]
