"""The geometric part of preprocessing: the affine map from the original image to a model input.

Convention (OpenCV's): pixel centres sit at integer coordinates, so an image of width W spans
[-0.5, W - 0.5]. Every model input here is one affine map ``A [2,3]`` of the original image
(``x_in = A @ [x, y, 1]``), which makes undoing it exact:

- ``affine``: a crop around a box, enlarged by ``padding`` (1.25 for RTMPose) and widened or
  heightened to the model's aspect ratio, so one scale serves both axes (no distortion);
- ``letterbox``: the whole box (the frame by default) scaled to fit, centred, padded with a
  constant (114 for YOLO). It is the ``affine`` map with padding 1;
- ``stretch``: the box scaled to the input on each axis separately (aspect not kept).
"""

from __future__ import annotations

from typing import Literal, Protocol, runtime_checkable

import cv2
import numpy as np

Resize = Literal["affine", "letterbox", "stretch"]
Box = tuple[float, float, float, float]


@runtime_checkable
class Warpable(Protocol):
    """An image that makes its own warped views (:class:`vision.video.Frame` does, from the
    decoder's YUV planes, without converting the whole frame to BGR): ``size`` (w, h) px and
    ``warp(A [2,3], (w_in, h_in), pad_value) -> [h_in, w_in, 3] uint8 BGR``."""

    @property
    def size(self) -> tuple[int, int]: ...

    def warp(self, A: np.ndarray, size: tuple[int, int], pad_value: float) -> np.ndarray: ...


def image_size(image: np.ndarray | Warpable) -> tuple[int, int]:
    """(w, h) px of a BGR array [H,W,3] or a :class:`Warpable`."""
    if isinstance(image, np.ndarray):
        return image.shape[1], image.shape[0]
    return tuple(int(v) for v in image.size)


def frame_box(width: int, height: int) -> Box:
    """The box (x0, y0, x1, y1) px of a whole ``width`` x ``height`` image (its pixel edges)."""
    return (-0.5, -0.5, width - 0.5, height - 0.5)


def box_to_input(box: Box, input_size: tuple[int, int], resize: Resize,
                 padding: float) -> np.ndarray:
    """The affine ``A [2,3]`` mapping original px to input px for a box (x0, y0, x1, y1) px and
    a model input ``input_size`` (w, h) px. ``padding`` enlarges the box about its centre."""
    x0, y0, x1, y1 = (float(v) for v in box)
    w_in, h_in = input_size
    bw, bh = max(x1 - x0, 1e-6) * padding, max(y1 - y0, 1e-6) * padding
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    if resize == "stretch":
        sx, sy = w_in / bw, h_in / bh
    else:  # affine crop and letterbox keep the aspect ratio: the box fits, centred
        sx = sy = min(w_in / bw, h_in / bh)
    return np.array([[sx, 0.0, (w_in - 1) / 2 - sx * cx],
                     [0.0, sy, (h_in - 1) / 2 - sy * cy]])


def warp(image: np.ndarray | Warpable, A: np.ndarray, input_size: tuple[int, int],
         pad_value: float) -> np.ndarray:
    """The model's view ``[h_in, w_in, 3]`` uint8 BGR of ``image`` (BGR [H,W,3] or a
    :class:`Warpable`) through ``A`` (bilinear; outside the image filled with ``pad_value``)."""
    size = tuple(int(v) for v in input_size)
    if not isinstance(image, np.ndarray):
        return image.warp(A, size, pad_value)
    return cv2.warpAffine(image, A, size, flags=cv2.INTER_LINEAR,
                          borderMode=cv2.BORDER_CONSTANT, borderValue=(pad_value,) * 3)


def to_original(points_in: np.ndarray, A: np.ndarray) -> np.ndarray:
    """Input px ``[..., 2]`` -> original px ``[..., 2]`` (the inverse of ``A``)."""
    Ainv = cv2.invertAffineTransform(A)
    p = np.asarray(points_in, dtype=float)
    return p @ Ainv[:, :2].T + Ainv[:, 2]


def box_to_original(box_in: np.ndarray, A: np.ndarray) -> np.ndarray:
    """Boxes ``[..., 4]`` (x0, y0, x1, y1) in input px -> original px (``A`` has no rotation)."""
    b = np.asarray(box_in, dtype=float)
    corners = to_original(b.reshape(-1, 2, 2), A)
    return corners.reshape(b.shape)
