"""YOLO-pose models (Ultralytics v8/v11): bottom-up, every person in the whole frame.

- preprocess: the frame letterboxed into ``images [1,3,640,640]`` (scaled to fit, centred,
  padded with 114), RGB, pixels / 255.
- infer: ``output0 [1,5+3K,A]`` (or ``[1,A,5+3K]``), per anchor box centre x, y, width, height
  (input px), person score, then K x (x, y, visibility) (input px; visibility 0..1). K = 17,
  A = 8400 for 640 px.
- decode: anchors scoring under ``score_threshold`` dropped, overlapping boxes suppressed
  (``cv2.dnn.NMSBoxes`` at ``nms_iou``), at most ``max_people`` kept (highest score first), the
  letterbox undone.
"""

from __future__ import annotations

import cv2
import numpy as np

from vision.person import PersonPose
from vision.pose.adapters.base import Adapter, Mismatch, one_image_input
from vision.pose.card import TensorInfo
from vision.pose.crop import box_to_original, to_original


def _channels_axis(t: TensorInfo) -> int | None:
    """The axis (1 or 2) of a rank-3 ``[1,C,A]``/``[1,A,C]`` output holding 5 + 3K channels."""
    if len(t.shape) != 3:
        return None
    fits = [ax for ax in (1, 2) if t.dim(ax) and t.dim(ax) > 5 and (t.dim(ax) - 5) % 3 == 0]
    if len(fits) == 2:  # both could be channels: the anchors are the longer axis
        fits = [1 if t.dim(1) < t.dim(2) else 2]
    if len(fits) == 1:
        return fits[0]
    other = {1: 2, 2: 1}
    dyn = [ax for ax in (1, 2) if t.dim(other[ax]) is None and t.dim(ax)
           and t.dim(ax) > 5 and (t.dim(ax) - 5) % 3 == 0]
    return dyn[0] if dyn else None


class YoloPoseAdapter(Adapter):
    format = "yolo_pose"
    summary = "yolo_pose (YOLOv8/v11-pose): input images [1,3,640,640], output0 [1,5+3K,anchors]"
    top_down = False

    @classmethod
    def matches(cls, inputs: list[TensorInfo], outputs: list[TensorInfo]) -> bool:
        return (one_image_input(inputs) and len(outputs) == 1
                and _channels_axis(outputs[0]) is not None)

    def _setup(self) -> None:
        t = next((o for o in self.outputs if _channels_axis(o) is not None), None)
        if t is None:
            raise Mismatch("it has no output [1,5+3K,anchors] (box, score, K x (x, y, vis))")
        self.channels_axis = _channels_axis(t)
        self.output_names = [t.name]
        self.num_keypoints = (t.dim(self.channels_axis) - 5) // 3

    def decode(self, outputs: list[np.ndarray], A: np.ndarray) -> list[PersonPose]:
        """``output0 [1,5+3K,A]`` -> the persons kept, best first."""
        p = np.asarray(outputs[0], dtype=float)[0]
        if self.channels_axis == 1:
            p = p.T  # [A, 5+3K]
        d = self.decode_spec
        keep = p[:, 4] >= d.score_threshold
        p = p[keep]
        if not len(p):
            return []
        cx, cy, w, h = p[:, 0], p[:, 1], p[:, 2], p[:, 3]
        xywh = np.stack([cx - w / 2, cy - h / 2, w, h], axis=1)
        idx = cv2.dnn.NMSBoxes(xywh.tolist(), p[:, 4].tolist(), d.score_threshold, d.nms_iou)
        idx = np.asarray(idx, dtype=int).ravel()
        idx = idx[np.argsort(-p[idx, 4], kind="stable")][: d.max_people]
        people = []
        for i in idx:
            k = p[i, 5:].reshape(-1, 3)
            box_in = np.array([cx[i] - w[i] / 2, cy[i] - h[i] / 2, cx[i] + w[i] / 2,
                               cy[i] + h[i] / 2])
            people.append(PersonPose(to_original(k[:, :2], A), np.clip(k[:, 2], 0.0, 1.0),
                                  tuple(box_to_original(box_in, A).tolist()), float(p[i, 4])))
        return people
