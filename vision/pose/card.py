"""The model card: a small YAML beside the ``.onnx`` (same stem, ``.yaml``) saying how to feed a
pose model and read its outputs. Every field is optional: what a card leaves out is detected from
the model's input/output names and shapes, or taken from the format's published preprocessing
(``sample_configs/pose_formats.yaml``). Example, an RTMPose-m card::

    format: simcc            # heatmap | simcc | yolo_pose | movenet | blazepose
    layout: coco17           # a sample_configs/layouts/ name, or a path to a layout YAML
    input:
      name: input
      size: [192, 256]       # w, h px
      layout: nchw           # nchw | nhwc
      color: rgb             # rgb | bgr: channel order the model expects
      mean: [123.675, 116.28, 103.53]   # tensor = (pixel - mean) / std, pixels 0..255
      std: [58.395, 57.12, 57.375]
      resize: affine         # affine (crop around the person) | letterbox | stretch
      padding: 1.25          # box enlargement for the crop
      pad_value: 0           # fill outside the image, 0..255
    decode:
      refine: dark           # heatmap/SimCC sub-pixel peak: dark | quadratic | none
      split_ratio: 2.0       # SimCC bins per input pixel
      score_threshold: 0.25  # YOLO person score, BlazePose presence
      nms_iou: 0.45          # YOLO non-maximum suppression overlap
      max_people: 20
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from common import configio
from common.configio import Strict
from vision.pose.crop import Resize

Format = Literal["heatmap", "simcc", "yolo_pose", "movenet", "blazepose"]
Refine = Literal["dark", "quadratic", "none"]
PosInt = Annotated[int, Field(gt=0)]
Positive = Annotated[float, Field(gt=0)]
Fraction = Annotated[float, Field(ge=0, le=1)]




class CardInput(Strict):
    name: str | None = None
    size: tuple[PosInt, PosInt] | None = None
    layout: Literal["nchw", "nhwc"] | None = None
    color: Literal["rgb", "bgr"] | None = None
    mean: tuple[float, float, float] | None = None
    std: tuple[Positive, Positive, Positive] | None = None
    resize: Resize | None = None
    padding: Annotated[float, Field(ge=1)] | None = None
    pad_value: Annotated[float, Field(ge=0, le=255)] | None = None


class CardDecode(Strict):
    refine: Refine | None = None
    split_ratio: Positive | None = None
    score_threshold: Fraction | None = None
    nms_iou: Fraction | None = None
    max_people: PosInt | None = None


class ModelCard(Strict):
    format: Format | None = None
    layout: str | None = None
    input: CardInput = CardInput()
    decode: CardDecode = CardDecode()


def load_card(path: Path) -> ModelCard:
    """Read and validate a model card YAML (errors name the file, line and field)."""
    return configio.load(ModelCard, Path(path))


def card_beside(model_path: Path) -> Path | None:
    """The card next to a model (``pose.onnx`` -> ``pose.yaml`` or ``pose.yml``), if present."""
    for suffix in (".yaml", ".yml"):
        p = Path(model_path).with_suffix(suffix)
        if p.is_file():
            return p
    return None


@dataclass(frozen=True)
class TensorInfo:
    """One model input or output: its name, shape (ints, or names/None for dynamic dims), dtype."""

    name: str
    shape: tuple[int | str | None, ...]
    dtype: str

    def __str__(self) -> str:
        dims = ", ".join("?" if d is None else str(d) for d in self.shape)
        return f"{self.name} [{dims}] {self.dtype}"

    def dim(self, i: int) -> int | None:
        """The size of axis ``i`` when fixed, else None."""
        d = self.shape[i]
        return d if isinstance(d, int) and d > 0 else None


@dataclass(frozen=True)
class InputSpec:
    """The resolved preprocessing: tensor ``name``, ``size`` (w, h) px, ``layout``, ``dtype``,
    ``color`` order, ``mean``/``std`` (0..255 units), ``resize`` mode, ``padding``,
    ``pad_value``."""

    name: str
    size: tuple[int, int]
    layout: str
    dtype: str
    color: str
    mean: tuple[float, float, float]
    std: tuple[float, float, float]
    resize: str
    padding: float
    pad_value: float


@dataclass(frozen=True)
class DecodeSpec:
    refine: str
    split_ratio: float | None
    score_threshold: float
    nms_iou: float
    max_people: int
