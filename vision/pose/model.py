"""A user's ONNX pose model behind one interface: ``load_model(path, card=None) -> PoseModel``,
``PoseModel(image_bgr, box=None) -> list[PersonPose]`` in the skeleton order of
:data:`vision.keypoints.SKELETON`.

The format (heatmap, SimCC, YOLO-pose, MoveNet, BlazePose) and its preprocessing come from the
model card (``--card``, or ``<stem>.yaml`` beside the model), else are detected from the model's
input/output names and shapes when exactly one adapter fits them.
"""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path

import numpy as np
import onnxruntime as ort

from vision.errors import VisionError
from vision.keypoints import Layout, layout_for_count, load_layout
from vision.person import PersonPose
from vision.pose.adapters import ADAPTERS, Adapter, Mismatch
from vision.pose.adapters.base import ONNX_DTYPES, CardConflict
from vision.pose.card import ModelCard, TensorInfo, card_beside, load_card
from vision.pose.crop import Box, Warpable

log = logging.getLogger(__name__)


def _tensor_info(args) -> list[TensorInfo]:
    return [TensorInfo(a.name, tuple(a.shape), _dtype(a.type)) for a in args]


def _dtype(onnx_type: str) -> str:
    return ONNX_DTYPES.get(onnx_type, onnx_type)


def describe_io(inputs: list[TensorInfo], outputs: list[TensorInfo]) -> str:
    """``inputs: a [1, 3] float32; outputs: b [1, 17] float32`` (for error messages)."""
    return (f"inputs: {', '.join(map(str, inputs)) or 'none'}; "
            f"outputs: {', '.join(map(str, outputs)) or 'none'}")


def supported_formats() -> str:
    return "; ".join(a.summary for a in ADAPTERS.values())


def _choose_adapter(path: Path, inputs: list[TensorInfo], outputs: list[TensorInfo],
                    card: ModelCard, card_path: Path | None = None) -> Adapter:
    io = describe_io(inputs, outputs)
    conflict = f"{path}: the model card {card_path or ''}".rstrip() + " "
    if card.format is not None:
        try:
            return ADAPTERS[card.format](inputs, outputs, card)
        except CardConflict as e:
            raise VisionError(f"{conflict}{e}") from None
        except Mismatch as e:
            raise VisionError(f"{path}: the model card says format {card.format!r}, but {e}. "
                              f"The model has {io}") from None
    fits = [a for a in ADAPTERS.values() if a.matches(inputs, outputs)]
    if len(fits) > 1:
        raise VisionError(f"{path}: the model could be {' or '.join(a.format for a in fits)}; "
                          f"say which with 'format:' in a model card. The model has {io}")
    if not fits:
        raise VisionError(f"{path}: the model fits no supported pose format. It has {io}. "
                          f"Supported formats: {supported_formats()}. If it is one of these, "
                          "describe it in a model card (--card, or a .yaml beside the .onnx)")
    try:
        return fits[0](inputs, outputs, card)
    except CardConflict as e:
        raise VisionError(f"{conflict}{e}") from None
    except Mismatch as e:
        raise VisionError(f"{path}: looks like a {fits[0].format} model, but {e}. "
                          f"The model has {io}") from None


class PoseModel:
    """An ONNX pose model: ``self(image, box=None) -> list[PersonPose]``, ``image`` BGR
    [H,W,3] uint8 or a :class:`vision.video.Frame`.

    ``name`` (the file stem), ``format``, ``layout``, ``adapter``; ``timings_ms`` holds the last
    call's ``preprocess``, ``infer`` and ``decode`` milliseconds."""

    def __init__(self, path: Path, session: ort.InferenceSession, adapter: Adapter,
                 layout: Layout):
        self.path, self.session, self.adapter, self.layout = path, session, adapter, layout
        self.name = path.stem
        self.format = adapter.format
        self.timings_ms: dict[str, float] = {"preprocess": 0.0, "infer": 0.0, "decode": 0.0}

    def __repr__(self) -> str:
        return f"PoseModel({self.name!r}, format={self.format!r}, layout={self.layout.name!r})"

    def __call__(self, image_bgr: np.ndarray | Warpable, box: Box | None = None
                 ) -> list[PersonPose]:
        """People in ``image_bgr``: a BGR image [H,W,3] uint8 or a decoded video frame
        (:class:`vision.video.Frame`, cheaper: only the model's view is converted from YUV);
        ``box`` (x0, y0, x1, y1) px where a top-down model should look (None: the whole
        frame)."""
        if isinstance(image_bgr, Warpable):
            image = image_bgr
        else:
            image = np.asarray(image_bgr)
            if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
                raise VisionError(f"pose model {self.name}: expected a BGR image [H,W,3] uint8 "
                                  f"or a video frame, got shape {list(image.shape)} "
                                  f"{image.dtype}")
        if box is not None:
            box = tuple(float(v) for v in box)
            if (len(box) != 4 or not all(math.isfinite(v) for v in box)
                    or box[2] <= box[0] or box[3] <= box[1]):
                raise VisionError(f"pose model {self.name}: box must be (x0, y0, x1, y1) px with "
                                  f"x1 > x0 and y1 > y0, got {box}")
        t0 = time.perf_counter()
        feeds, A = self.adapter.preprocess(image, box)
        t1 = time.perf_counter()
        try:
            outs = self.session.run(self.adapter.output_names, feeds)
        except Exception as e:  # onnxruntime's own untyped errors, for a model it loaded
            first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            raise VisionError(f"pose model {self.path}: onnxruntime failed on an input of "
                              f"{self.adapter.input.size[0]}x{self.adapter.input.size[1]} px "
                              f"({first}); check the model card's input section against the "
                              "model") from None
        t2 = time.perf_counter()
        people = []
        for raw in self.adapter.decode(outs, A):
            kps, scores = self.layout.to_skeleton(raw.keypoints, raw.scores)
            people.append(PersonPose(kps, scores, raw.box, raw.score))
        t3 = time.perf_counter()
        self.timings_ms = {"preprocess": 1e3 * (t1 - t0), "infer": 1e3 * (t2 - t1),
                           "decode": 1e3 * (t3 - t2)}
        return people


def load_model(path: Path | str, card: Path | str | None = None) -> PoseModel:
    """Open an ONNX pose model with onnxruntime (CPU) and pick its adapter.

    ``card``: a model card YAML; by default ``<stem>.yaml`` beside the model when it exists."""
    path = Path(path)
    if not path.is_file():
        raise VisionError(f"{path}: no such model file (give the path to a .onnx pose model)")
    card_path = Path(card) if card is not None else card_beside(path)
    if card is not None and not card_path.is_file():
        raise VisionError(f"{card_path}: no such model card")
    mc = load_card(card_path) if card_path is not None else ModelCard()
    try:
        session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    except Exception as e:  # onnxruntime raises its own untyped errors for bad files
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise VisionError(f"{path}: onnxruntime cannot load this model ({first}); is it an "
                          "ONNX file?") from None
    inputs, outputs = _tensor_info(session.get_inputs()), _tensor_info(session.get_outputs())
    adapter = _choose_adapter(path, inputs, outputs, mc, card_path)
    k = adapter.num_keypoints
    if mc.layout is not None:
        layout = load_layout(mc.layout)
    else:
        found = layout_for_count(k)
        if found is None:
            raise VisionError(f"{path}: a {adapter.format} model with {k} keypoints; no shipped "
                              "layout is picked by that count alone, name one with 'layout:' in "
                              "the model card")
        layout = found
    if k not in (layout.size, layout.size + layout.auxiliary):
        raise VisionError(f"{path}: the model gives {k} keypoints but layout {layout.name!r} has "
                          f"{layout.size}; name the right layout in the model card")
    log.info("pose model %s: %s, layout %s, input %s", path.name, adapter.format, layout.name,
             adapter.input)
    return PoseModel(path, session, adapter, layout)
