"""BlazePose landmark models (MediaPipe Pose lite/full/heavy): top-down, one person per crop.

- preprocess: a square crop around the person box (padding 1.25), RGB, pixels / 255; input
  ``[1,3,256,256]`` (or NHWC ``[1,256,256,3]``).
- infer: landmarks ``[1,5P]`` (P = 39: the 33 BlazePose points and 6 auxiliary ones), per
  point (x, y, z, visibility, presence), x and y in input px, visibility and presence logits;
  and a person flag ``[1,1]`` (a probability, or a logit when outside 0..1). Other outputs
  (segmentation, heatmap, world landmarks) are not used.
- decode: the crop undone; keypoint score = sigmoid(visibility); no person when the flag is under
  ``score_threshold`` (0.5, MediaPipe's).
"""

from __future__ import annotations

import numpy as np

from vision.person import PersonPose
from vision.pose.adapters.base import Adapter, Mismatch, one_image_input, sigmoid
from vision.pose.card import TensorInfo
from vision.pose.crop import box_to_original, frame_box, to_original


def _landmarks(outputs: list[TensorInfo]) -> TensorInfo | None:
    found = [t for t in outputs if len(t.shape) == 2 and t.dim(1) and t.dim(1) % 5 == 0
             and t.dim(1) >= 5 * 25]
    return found[0] if len(found) == 1 else None


def _flag(outputs: list[TensorInfo]) -> TensorInfo | None:
    found = [t for t in outputs if len(t.shape) == 2 and t.dim(1) == 1]
    return found[0] if len(found) == 1 else None


class BlazePoseAdapter(Adapter):
    format = "blazepose"
    summary = ("blazepose (landmark model): input [1,3,256,256] or [1,256,256,3], outputs "
               "[1,5P] landmarks (x, y, z, visibility, presence) and [1,1] person flag")
    top_down = True

    @classmethod
    def matches(cls, inputs: list[TensorInfo], outputs: list[TensorInfo]) -> bool:
        return (one_image_input(inputs) and _landmarks(outputs) is not None
                and _flag(outputs) is not None)

    def _setup(self) -> None:
        lm, flag = _landmarks(self.outputs), _flag(self.outputs)
        if lm is None:
            raise Mismatch("it has no single landmarks output [1,5P] (x, y, z, visibility, "
                           "presence per point)")
        self.output_names = [lm.name] + ([flag.name] if flag is not None else [])
        self.num_keypoints = lm.dim(1) // 5

    def decode(self, outputs: list[np.ndarray], A: np.ndarray) -> list[PersonPose]:
        """``[1,5P]`` landmarks and ``[1,1]`` flag -> one PersonPose, or none when no person."""
        lm = np.asarray(outputs[0], dtype=float).reshape(-1, 5)
        score = 1.0
        if len(outputs) > 1:
            f = float(np.asarray(outputs[1]).ravel()[0])
            score = f if 0.0 <= f <= 1.0 else float(sigmoid(f))
            if score < self.decode_spec.score_threshold:
                return []
        scores = sigmoid(lm[:, 3])
        box = tuple(box_to_original(np.array(frame_box(*self.input.size)), A).tolist())
        return [PersonPose(to_original(lm[:, :2], A), scores, box, score)]
