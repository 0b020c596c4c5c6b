"""The one pose record: a person found in an image, as pose models give it and the tracker
reads it (:mod:`vision.pose`, :mod:`vision.tracking`). Kept apart from both so that neither
imports the other (nor onnxruntime) for it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PersonPose:
    """One person: ``keypoints [K,2]`` px in the ORIGINAL image (NaN where the layout has no
    such point), ``scores [K]`` 0..1 (0 where absent), ``box`` (x0, y0, x1, y1) px (the
    detection for YOLO-pose, the region the model looked at for top-down models), ``score``
    0..1 (detection score, BlazePose's person flag, or the mean keypoint score).

    A pose model's adapter gives its keypoints in the model's own layout order (K of the
    model); :class:`vision.pose.PoseModel` gives them in the skeleton order of
    :data:`vision.keypoints.SKELETON` (K = 18), which the tracker takes."""

    keypoints: np.ndarray
    scores: np.ndarray
    box: tuple[float, float, float, float]
    score: float
