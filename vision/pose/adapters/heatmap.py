"""Heatmap models (HRNet, ViTPose, SimpleBaseline, LiteHRNet): top-down, one person per crop.

- preprocess: affine crop around the person box (padding 1.25, the model's aspect ratio), RGB,
  ImageNet mean/std in 0..255 units; input ``[N,3,H,W]`` (or ``[N,H,W,3]``).
- infer: one output ``[N,K,h,w]``, one map per keypoint, ``h = H/s``, ``w = W/s`` (stride s,
  4 for HRNet and ViTPose).
- decode: the maximum of each map refined to sub-pixel (:mod:`.peaks`, DARK by default); a map
  coordinate maps to input px as ``x_in = x_hm * W / w`` (mmpose's MSRA/DARK convention, the
  map sampling the input every s px); the score is the peak value clipped to 0..1.
"""

from __future__ import annotations

import numpy as np

from vision.person import PersonPose
from vision.pose.adapters.base import Adapter, Mismatch, one_image_input
from vision.pose.adapters.peaks import peaks_2d
from vision.pose.card import TensorInfo
from vision.pose.crop import box_to_original, frame_box, to_original


def _heatmap_output(outputs: list[TensorInfo]) -> TensorInfo | None:
    maps = [t for t in outputs if len(t.shape) == 4]
    return maps[0] if maps else None


class HeatmapAdapter(Adapter):
    format = "heatmap"
    summary = "heatmap (HRNet, ViTPose): input [N,3,H,W] or [N,H,W,3], output [N,K,H/s,W/s]"
    top_down = True

    @classmethod
    def matches(cls, inputs: list[TensorInfo], outputs: list[TensorInfo]) -> bool:
        if not one_image_input(inputs) or len(outputs) != 1:
            return False
        i, o = inputs[0], outputs[0]
        if len(o.shape) != 4 or not (o.dim(1) and o.dim(1) > 1):
            return False
        hw = (i.dim(2), i.dim(3)) if i.dim(1) == 3 else (i.dim(1), i.dim(2))
        if None in hw or not (o.dim(2) and o.dim(3)):
            return False
        sy, sx = hw[0] / o.dim(2), hw[1] / o.dim(3)
        return sx == sy and sx >= 1 and float(sx).is_integer()

    def _setup(self) -> None:
        t = _heatmap_output(self.outputs)
        if t is None:
            raise Mismatch("it has no output of rank 4 [N,K,h,w]")
        if not (t.dim(1) and t.dim(2) and t.dim(3)):
            raise Mismatch(f"its heatmap output {t.name} has dynamic K, h or w")
        self.output_names = [t.name]
        self.num_keypoints = t.dim(1)

    def decode(self, outputs: list[np.ndarray], A: np.ndarray) -> list[PersonPose]:
        """``outputs[0] [N,K,h,w]`` (first of the batch used) -> one PersonPose."""
        hm = np.asarray(outputs[0], dtype=float)[0]
        _, h, w = hm.shape
        xy, val = peaks_2d(hm, self.decode_spec.refine)
        W, H = self.input.size
        xy_in = xy * np.array([W / w, H / h])
        kps = to_original(xy_in, A)
        scores = np.clip(val, 0.0, 1.0)
        box = tuple(box_to_original(np.array(frame_box(W, H)), A).tolist())
        return [PersonPose(kps, scores, box, float(scores.mean()))]
