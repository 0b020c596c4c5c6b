"""SimCC models (RTMPose): top-down, one person per crop, coordinates as 1-D classifications.

- preprocess: affine crop around the person box (padding 1.25, the model's aspect ratio), RGB,
  mean [123.675, 116.28, 103.53], std [58.395, 57.12, 57.375]; input ``input [N,3,256,192]``.
- infer: ``simcc_x [N,K,W*r]`` and ``simcc_y [N,K,H*r]``, split ratio r (2 for RTMPose; detected
  as the bins per input pixel when the card does not say).
- decode: the maximum bin of each vector, refined to sub-bin (:mod:`.peaks`), ``x_in = bin / r``;
  the score is the smaller of the two maxima (as mmpose), clipped to 0..1.
"""

from __future__ import annotations

import numpy as np

from vision.person import PersonPose
from vision.pose.adapters.base import Adapter, Mismatch, one_image_input
from vision.pose.adapters.peaks import peaks_1d
from vision.pose.card import TensorInfo
from vision.pose.crop import box_to_original, frame_box, to_original


def _xy_outputs(outputs: list[TensorInfo]) -> tuple[TensorInfo, TensorInfo] | None:
    r3 = [t for t in outputs if len(t.shape) == 3]
    named = {n: t for t in r3 for n in ("simcc_x", "simcc_y") if n in t.name.lower()}
    if len(named) == 2:
        return named["simcc_x"], named["simcc_y"]
    if len(outputs) == 2 and len(r3) == 2:
        return r3[0], r3[1]
    return None


class SimccAdapter(Adapter):
    format = "simcc"
    summary = ("simcc (RTMPose): input [N,3,H,W], outputs simcc_x [N,K,W*r] and "
               "simcc_y [N,K,H*r]")
    top_down = True

    @classmethod
    def matches(cls, inputs: list[TensorInfo], outputs: list[TensorInfo]) -> bool:
        if not one_image_input(inputs):
            return False
        xy = _xy_outputs(outputs)
        if xy is None or len(outputs) != 2:
            return False
        i = inputs[0]
        hw = (i.dim(2), i.dim(3)) if i.dim(1) == 3 else (i.dim(1), i.dim(2))
        tx, ty = xy
        if None in hw or not (tx.dim(2) and ty.dim(2)) or tx.shape[1] != ty.shape[1]:
            return False
        return tx.dim(2) / hw[1] == ty.dim(2) / hw[0] >= 1

    def _setup(self) -> None:
        xy = _xy_outputs(self.outputs)
        if xy is None:
            raise Mismatch("it has no pair of rank-3 outputs simcc_x [N,K,Lx], simcc_y [N,K,Ly]")
        tx, ty = xy
        if not (tx.dim(1) and tx.dim(2) and ty.dim(2)) or tx.shape[1] != ty.shape[1]:
            raise Mismatch(f"its outputs {tx.name} and {ty.name} do not share a fixed K")
        W, H = self.input.size
        r = self.decode_spec.split_ratio or tx.dim(2) / W
        if abs(tx.dim(2) / W - r) > 1e-6 or abs(ty.dim(2) / H - r) > 1e-6:
            raise Mismatch(f"its outputs {tx.name} [{tx.dim(2)}] and {ty.name} [{ty.dim(2)}] are "
                           f"not {r:g} bins per pixel of the {W}x{H} input")
        self.split_ratio = r
        self.output_names = [tx.name, ty.name]
        self.num_keypoints = tx.dim(1)

    def decode(self, outputs: list[np.ndarray], A: np.ndarray) -> list[PersonPose]:
        """``simcc_x [N,K,Lx]``, ``simcc_y [N,K,Ly]`` (first of the batch) -> one PersonPose."""
        mode = self.decode_spec.refine
        x, vx = peaks_1d(np.asarray(outputs[0])[0], mode)
        y, vy = peaks_1d(np.asarray(outputs[1])[0], mode)
        kps = to_original(np.stack([x, y], axis=1) / self.split_ratio, A)
        scores = np.clip(np.minimum(vx, vy), 0.0, 1.0)
        box = tuple(box_to_original(np.array(frame_box(*self.input.size)), A).tolist())
        return [PersonPose(kps, scores, box, float(scores.mean()))]
