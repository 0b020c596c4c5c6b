"""MoveNet single-pose models (Lightning 192 px, Thunder 256 px).

- preprocess: the frame letterboxed (padded with 0) into a square int32 (or float) NHWC input
  ``[1,192,192,3]`` or ``[1,256,256,3]``, RGB, raw 0..255. With a box, a square crop around it
  (padding 1.25), as MoveNet's own cropping algorithm does from the previous frame.
- infer: ``[1,1,K,3]``, per keypoint (y, x, score), y and x normalised to the input, 0..1
  (K = 17, COCO order).
- decode: ``x_in = x * W - 0.5`` (normalised coordinates span the pixel edges [0, W]; input px
  have their centres at integers), the letterbox or crop undone, the score as given.
"""

from __future__ import annotations

import numpy as np

from vision.person import PersonPose
from vision.pose.adapters.base import Adapter, Mismatch
from vision.pose.card import TensorInfo
from vision.pose.crop import box_to_original, frame_box, to_original


def _is_movenet_output(t: TensorInfo) -> bool:
    return len(t.shape) == 4 and t.dim(1) == 1 and t.dim(3) == 3 and bool(t.dim(2))


class MoveNetAdapter(Adapter):
    format = "movenet"
    summary = "movenet: input [1,H,W,3] int32 (H = W = 192 or 256), output [1,1,K,3] (y, x, score)"
    top_down = True

    @classmethod
    def matches(cls, inputs: list[TensorInfo], outputs: list[TensorInfo]) -> bool:
        if len(inputs) != 1 or len(outputs) != 1:
            return False
        i = inputs[0]
        return (len(i.shape) == 4 and i.dim(3) == 3 and i.dim(1) != 3
                and _is_movenet_output(outputs[0]))

    def _setup(self) -> None:
        t = next((o for o in self.outputs if _is_movenet_output(o)), None)
        if t is None:
            raise Mismatch("it has no output [1,1,K,3] of (y, x, score)")
        self.output_names = [t.name]
        self.num_keypoints = t.dim(2)

    def decode(self, outputs: list[np.ndarray], A: np.ndarray) -> list[PersonPose]:
        """``[1,1,K,3]`` (y, x, score) normalised -> one PersonPose."""
        o = np.asarray(outputs[0], dtype=float)[0, 0]
        W, H = self.input.size
        xy_in = np.stack([o[:, 1] * W - 0.5, o[:, 0] * H - 0.5], axis=1)
        scores = np.clip(o[:, 2], 0.0, 1.0)
        box = tuple(box_to_original(np.array(frame_box(W, H)), A).tolist())
        return [PersonPose(to_original(xy_in, A), scores, box, float(scores.mean()))]
