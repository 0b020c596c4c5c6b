"""What every pose-model adapter shares: resolving the input spec (card, else detected, else the
format's preset) and turning an image into the input tensor.

An adapter is preprocess -> (onnxruntime) -> decode:

- ``preprocess(image_bgr [H,W,3] uint8, box) -> (feeds {name: tensor}, A [2,3])``, ``A`` the
  affine from original px to input px (:mod:`vision.pose.crop`);
- ``decode(outputs [list of arrays, in output_names order], A) -> list[PersonPose]``, keypoints in
  ORIGINAL px in the model's own layout order (:class:`vision.person.PersonPose`).
"""

from __future__ import annotations

from functools import cache, cached_property
from typing import ClassVar, Literal

import cv2
import numpy as np

from common import configio
from common.configio import Strict
from common.paths import sample_configs_dir
from vision.person import PersonPose
from vision.pose.card import DecodeSpec, InputSpec, ModelCard, TensorInfo
from vision.pose.crop import Box, Warpable, box_to_input, frame_box, image_size, warp

ONNX_DTYPES = {"tensor(float)": "float32", "tensor(float16)": "float16",
               "tensor(double)": "float64", "tensor(int32)": "int32", "tensor(int64)": "int64",
               "tensor(uint8)": "uint8", "tensor(int8)": "int8"}
IMAGE_DTYPES = ("float32", "float16", "float64", "int32", "int64", "uint8")


class Mismatch(Exception):
    """The model does not fit this adapter; the message says why (used in the user's error)."""


class CardConflict(Exception):
    """The model card contradicts the model itself (not a question of format); the message
    (``says ...``, to follow "the model card") says what each says and how to fix the card."""


def one_image_input(inputs: list[TensorInfo]) -> bool:
    """A single rank-4 input: what every format's image tensor looks like."""
    return len(inputs) == 1 and len(inputs[0].shape) == 4


def image_input(inputs: list[TensorInfo], name: str | None) -> TensorInfo:
    """The image input: the one called ``name``, or the only input."""
    if name is not None:
        for t in inputs:
            if t.name == name:
                return t
        raise Mismatch(f"it has no input called {name!r}")
    if len(inputs) != 1:
        raise Mismatch(f"it has {len(inputs)} inputs and an image model has one")
    return inputs[0]


def input_layout(t: TensorInfo, card_layout: str | None) -> str:
    """``nchw`` or ``nhwc`` from a rank-4 input with 3 channels (or the card's word)."""
    if len(t.shape) != 4:
        raise Mismatch(f"its input {t.name} has rank {len(t.shape)}, not 4 (an image batch)")
    if card_layout is not None:
        return card_layout
    if t.dim(1) == 3 and t.dim(3) != 3:
        return "nchw"
    if t.dim(3) == 3 and t.dim(1) != 3:
        return "nhwc"
    raise Mismatch(f"its input {t.name} has no single axis of 3 colour channels "
                   "(say input.layout: nchw or nhwc in the card)")


def sigmoid(x: np.ndarray) -> np.ndarray:
    return 1.0 / (1.0 + np.exp(-np.asarray(x, dtype=float)))


class FormatPreset(Strict):
    """One format's entry in ``sample_configs/pose_formats.yaml``."""

    color: Literal["rgb", "bgr"]
    mean: tuple[float, float, float]
    std: tuple[float, float, float]
    resize: Literal["affine", "letterbox"]
    padding: float
    pad_value: float
    refine: Literal["dark", "quadratic", "none"]
    score_threshold: float
    nms_iou: float
    max_people: int


class FormatPresets(Strict):
    formats: dict[str, FormatPreset]


@cache
def format_presets() -> dict[str, FormatPreset]:
    """The formats' published preprocessing and decoding, from ``pose_formats.yaml``."""
    return configio.load(FormatPresets, sample_configs_dir() / "pose_formats.yaml").formats


class Adapter:
    """Base of the format adapters. Subclasses set ``format`` (its entry in
    ``sample_configs/pose_formats.yaml``: the format's published preprocessing and decoding),
    ``summary`` (what they accept, for the no-fit error) and ``top_down``, and implement
    ``matches``, ``_setup`` and ``decode``."""

    format: ClassVar[str]
    summary: ClassVar[str]
    top_down: ClassVar[bool] = True

    def __init__(self, inputs: list[TensorInfo], outputs: list[TensorInfo], card: ModelCard):
        self.inputs, self.outputs, self.card = inputs, outputs, card
        t = image_input(inputs, card.input.name)
        layout = input_layout(t, card.input.layout)
        if t.dtype not in IMAGE_DTYPES:
            raise Mismatch(f"its input {t.name} is {t.dtype}, not a number type")
        h_ax, w_ax = (2, 3) if layout == "nchw" else (1, 2)
        fixed = (t.dim(w_ax), t.dim(h_ax))  # None where dynamic
        if card.input.size is not None and any(
                f is not None and f != c for f, c in zip(fixed, card.input.size, strict=True)):
            cw, ch = card.input.size
            mw, mh = ("?" if f is None else f for f in fixed)
            raise CardConflict(
                f"says input.size [{cw}, {ch}] ({cw}x{ch} px, w x h), but the "
                f"model's input tensor {t.name!r} is fixed at {mw}x{mh} px ({list(t.shape)}); set "
                f"input.size: [{mw}, {mh}] in the card, or remove it (a fixed input size is "
                "read from the model)")
        size = card.input.size or fixed
        if None in size:
            raise Mismatch(f"its input {t.name} has a dynamic height or width (give input.size "
                           "[w, h] in the card)")
        ci, p = card.input, format_presets()[self.format]
        self.input = InputSpec(
            name=t.name, size=(int(size[0]), int(size[1])), layout=layout, dtype=t.dtype,
            color=ci.color or p.color, mean=tuple(ci.mean or p.mean),
            std=tuple(ci.std or p.std), resize=ci.resize or p.resize,
            padding=ci.padding if ci.padding is not None else p.padding,
            pad_value=ci.pad_value if ci.pad_value is not None else p.pad_value)
        cd = card.decode
        self.decode_spec = DecodeSpec(
            refine=cd.refine or p.refine,
            split_ratio=cd.split_ratio,
            score_threshold=(cd.score_threshold if cd.score_threshold is not None
                             else p.score_threshold),
            nms_iou=cd.nms_iou if cd.nms_iou is not None else p.nms_iou,
            max_people=cd.max_people or p.max_people)
        self.output_names: list[str] = []
        self.num_keypoints = 0
        self._setup()

    @classmethod
    def matches(cls, inputs: list[TensorInfo], outputs: list[TensorInfo]) -> bool:
        raise NotImplementedError

    def _setup(self) -> None:
        """Pick ``output_names`` and ``num_keypoints`` from the outputs; raise Mismatch."""
        raise NotImplementedError

    def decode(self, outputs: list[np.ndarray], A: np.ndarray) -> list[PersonPose]:
        raise NotImplementedError

    def preprocess(self, image: np.ndarray | Warpable, box: Box | None
                   ) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """``image`` (BGR [H,W,3] uint8, or a decoded video frame that warps itself) -> feeds
        ``{name: [1,3,h,w] or [1,h,w,3]}`` and the affine ``A [2,3]`` original px -> input px.
        Top-down adapters look at ``box`` enlarged by ``padding``; with no box (or a whole-image
        adapter) at the whole frame, unpadded."""
        spec = self.input
        W, H = image_size(image)
        if box is None or not self.top_down:
            A = box_to_input(frame_box(W, H), spec.size, spec.resize, 1.0)
        else:
            A = box_to_input(box, spec.size, spec.resize, spec.padding)
        view = warp(image, A, spec.size, spec.pad_value)  # [h,w,3] uint8 BGR
        x = cv2.transform(view.astype(np.float32), self._normalise)  # [h,w,3] model channels
        if spec.dtype.startswith(("int", "uint")):
            x = np.rint(x, out=x)
            if spec.dtype == "uint8":
                x = np.clip(x, 0, 255, out=x)
        if spec.layout == "nchw":
            x = x.transpose(2, 0, 1)
        return {spec.name: np.ascontiguousarray(x, dtype=spec.dtype)[None]}, A

    @cached_property
    def _normalise(self) -> np.ndarray:
        """``M [3,4]`` float32 taking a BGR pixel (0..255) to the model's channels in one affine
        map (``cv2.transform``): channel order (RGB models take B and R swapped), then
        ``(v - mean) / std`` with the card's mean and std in the model's channel order."""
        spec = self.input
        mean, std = np.asarray(spec.mean, float), np.asarray(spec.std, float)
        order = [2, 1, 0] if spec.color == "rgb" else [0, 1, 2]  # model channel <- BGR channel
        M = np.zeros((3, 4))
        M[np.arange(3), order] = 1.0 / std
        M[:, 3] = -mean / std
        return M.astype(np.float32)
