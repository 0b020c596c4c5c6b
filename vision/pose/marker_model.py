"""The marker pose model: an ONNX heatmap model, built with ``onnx.helper`` from the marker palette
(no training, nothing downloaded), that finds the coloured markers the renderer draws at the 18
skeleton keypoints. It goes through the pose pipeline like any user model: ``strokelab model
marker-pose --out marker.onnx`` writes it with its model card (``format: heatmap``, ``layout:
skeleton18``) beside it, and :func:`vision.pose.load_model` reads both.

Input ``input [1,3,H,W]`` float32, the heatmap format's preset (RGB, ImageNet mean/std in 0..255
units), default 512x288 px (w x h): landscape like swimmers and 16:9 footage; a whole 1280x720
frame goes in at scale 0.4, so a 5 px marker is 2 input px. (HRNet's 288x384 portrait would
shrink that frame 4.4x: 5 px markers become 1 px blobs, too small to find or to place within
1 px.) Output ``heatmaps [1,18,H/s,W/s]``, SKELETON order, map pixel (i, j) centred on input
pixel (s*i, s*j) as the heatmap adapter decodes it (DARK, score = peak value). The graph:

1. **Pixels back, relative to the water.** ``q = rgb - w = input * std + (mean - w)``
   [1,3,H,W], ``w`` the water colour (``colors.water``, read from render.yaml; (40, 120, 160)).
2. **Fog lines.** Markers are unlit, so marker k of colour ``c_k`` is seen as
   ``w + a (c_k - w)``, the fog factor ``a`` (0.6-1) fading it toward the water: a line in
   RGB through ``w``. With ``e_k = c_k - w``, per keypoint [1,18,H,W]: the fog factor a pixel
   would have as marker k, ``t_k = <q, e_k> / |e_k|^2``, and its RGB distance to that line,
   ``d_k = sqrt(|q|^2 - t_k^2 |e_k|^2)``. A marker's pixels stay on their line (``d = 0``)
   whatever the fog. The palette's lines stay >= 35 RGB units apart where ``t >= 0.5`` (hues
   20 degrees apart).
3. **Cores.** Pixel in marker k's core: ``d_k < match_rgb`` (20) and ``t_k > fog_min``
   (0.5; this also keeps shaded skin, which lies near the orange markers' lines at
   ``t <= 0.45``, out), in a core with a full 2x2 block within 3 px. The last test drops thin
   rings: a marker's anti-aliased rim, blended with what lies behind it, can cross another
   marker's line for a pixel's width. A marker needs a radius of ~1.5 input px to have a core.
4. **Evidence, linear in coverage.** Within 1 px of a core (3x3 dilation, which takes in the
   rim): ``relu(t_k - t_bg) * exp(-d_k^2 / (2 edge_rgb^2))``, ``t_bg`` 0.2. ``t`` of a rim
   pixel covering a fraction ``f`` of a marker is ``f a + (1 - f) t_b``, ``t_b`` that of the
   background (0-0.25 for pool colours), so the evidence grows in proportion to coverage
   (not thresholded) and the smoothed peak sits at the centroid of the
   anti-aliased disc (a thresholded mask instead doubles the error from sampling a 2-4 px disc
   on the pixel grid). The gate (``edge_rgb`` 45) damps rim pixels blended with colours far off
   the line (skin, grey), which would otherwise add weight on that side only.
5. **Smoothing to a peak.** The mean of the evidence blurred by Gaussians of standard
   deviation ``scales_px`` (4, 6, 10 input px): the first (also the anti-aliasing filter)
   sampled every ``stride`` px, each further one adding its variance at map resolution
   (separable depthwise convolutions, zero outside). A small disc gives a Gaussian peak at its
   centre, and a disc wider than the small Gaussians still peaks smoothly through the wide one
   (one scale alone gives it a flat top, whose maximum wanders), so DARK's step holds for
   markers from ~1.5 input px radius up (tried to 50).
6. **Score.** ``heatmaps = g * M / (M^2 + kappa^2)``, ``M`` the 3x3 maximum of ``g``: all of
   the 3x3 neighbourhood of a peak (what DARK reads) shares one ``M``, so the peak keeps its
   shape exactly and its value becomes ``M^2 / (M^2 + kappa^2)``: ~0.8-1 for a visible marker
   (``M`` ~0.03 for a 2 px marker, ~0.5 for a large one), 0 where the colour has no core.

Stride 4 (the default) places markers as well as 2 or 1 once the narrowest Gaussian is 4 input
px, which also averages H.264's chroma noise (measured in docs/vision.md). Seen from above
the surface, an underwater marker also carries the sky's reflection: its fog line runs through
the water with that reflection over it (``surface_rgb``), and each marker is matched against
both lines. Limits: colours blended toward anything but the water; a marker partly hidden is
placed at the centroid of its visible part; a hidden marker's channel may peak on a palette
neighbour blended toward its colour (docs/vision.md).
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

from common.errors import StrokelabError
from common.files import atomic_path, atomic_write_text
from vision.keypoints import skeleton
from vision.markers import MarkerPalette, default_palette_path, load_palette
from vision.pose.adapters.base import format_presets

log = logging.getLogger(__name__)

__all__ = ["MarkerPalette", "card_text", "load_palette", "marker_pose_model",
           "write_marker_model"]

LAYOUT = "skeleton18"
#: (w, h) px: landscape, as swimmers and 16:9 footage are (see the module docstring).
INPUT_SIZE = (512, 288)


def default_water_rgb() -> tuple[float, float, float]:
    """What fog fades everything under water toward: ``colors.water`` of the render config
    (``sample_configs/render.yaml``), the one place it is set."""
    from vision.render.config import load_render_config

    return tuple(float(c) for c in load_render_config().colors.water)


def default_surface_rgb() -> tuple[float, float, float]:
    """What an underwater marker seen from above the surface fades toward: the water colour
    with ``water.surface_reflectance`` of ``colors.sky`` reflected over it
    (``sample_configs/render.yaml``, as :mod:`vision.render.optics` shades it):
    ``(1 - r) w + r sky``."""
    from vision.render.config import load_render_config

    cfg = load_render_config()
    r = float(cfg.water.surface_reflectance)
    w, sky = np.asarray(cfg.colors.water, float), np.asarray(cfg.colors.sky, float)
    return tuple(float(c) for c in (1.0 - r) * w + r * sky)


def _gaussian(sigma: float) -> np.ndarray:
    """A 1-D Gaussian kernel ``[2r+1]``, ``r = ceil(3 sigma)``, summing to 1."""
    r = int(np.ceil(3 * sigma))
    x = np.arange(-r, r + 1, dtype=float)
    k = np.exp(-x ** 2 / (2 * sigma ** 2))
    return k / k.sum()


def fog_line_separation(palette: MarkerPalette, water_rgb=None, t_min: float = 0.5
                        ) -> float:
    """The smallest RGB distance between two markers' fog lines ``w + t (c - w)``,
    ``t_min <= t <= 1`` (sampled): how far apart the model's colour matches are. ``water_rgb``
    ``w`` defaults to :func:`default_water_rgb`."""
    w = np.asarray(default_water_rgb() if water_rgb is None else water_rgb, float)
    t = np.linspace(t_min, 1.0, 101)[:, None]
    segs = [w + t * (c - w) for c in palette.rgb.astype(float)]
    best = np.inf
    for i in range(len(segs)):
        for j in range(i + 1, len(segs)):
            d = np.linalg.norm(segs[i][:, None] - segs[j][None], axis=2).min()
            best = min(best, float(d))
    return best


class _Graph:
    """Nodes and initializers of an ONNX graph under construction."""

    def __init__(self) -> None:
        self.nodes: list[onnx.NodeProto] = []
        self.inits: list[onnx.TensorProto] = []

    def const(self, name: str, array, dtype=np.float32) -> str:
        self.inits.append(numpy_helper.from_array(np.asarray(array, dtype=dtype), name))
        return name

    def op(self, op_type: str, inputs: list[str], output: str, **attrs) -> str:
        self.nodes.append(helper.make_node(op_type, inputs, [output], **attrs))
        return output

    def blur(self, x: str, name: str, sigma: float, stride: int, gain: np.ndarray) -> str:
        """Depthwise separable Gaussian of ``sigma`` px on ``x [1,K,h,w]``, vertical then
        horizontal, sampling every ``stride`` px (output (i, j) centred on input
        (stride i, stride j)), zero outside, times ``gain [K]``."""
        k = _gaussian(sigma)
        n, r = len(k), len(k) // 2
        K = len(gain)
        ky = self.const(f"{name}_ky", (gain[:, None] * k[None]).reshape(K, 1, n, 1))
        kx = self.const(f"{name}_kx", np.tile(k, (K, 1)).reshape(K, 1, 1, n))
        v = self.op("Conv", [x, ky], f"{name}_v", group=K, kernel_shape=[n, 1],
                    strides=[stride, 1], pads=[r, 0, r, 0])
        return self.op("Conv", [v, kx], name, group=K, kernel_shape=[1, n],
                       strides=[1, stride], pads=[0, r, 0, r])


def marker_pose_model(palette: MarkerPalette, input_size: tuple[int, int] = INPUT_SIZE,
                      stride: int = 4, *, water_rgb: tuple[float, float, float] | None = None,
                      surface_rgb: tuple[float, float, float] | None = None,
                      match_rgb: float = 20.0, fog_min: float = 0.5, edge_rgb: float = 45.0,
                      t_bg: float = 0.2, scales_px: tuple[float, ...] = (4.0, 6.0, 10.0),
                      kappa: float = 0.01) -> onnx.ModelProto:
    """The marker heatmap model (see the module docstring for the graph).

    ``input [1,3,h,w]`` float32 (``input_size`` = (w, h) px; normalised as HRNet's: RGB,
    ``(pixel - mean) / std`` with the heatmap format's ImageNet mean/std in 0..255 units) ->
    ``heatmaps [1,18,h/stride,w/stride]`` float32, peaks 0..1, keypoints in SKELETON order.

    ``water_rgb``: the fog colour, RGB 0-255 (default: :func:`default_water_rgb`);
    ``surface_rgb``: what the fog fades toward seen from above the surface, the water with a
    little sky reflected (default: :func:`default_surface_rgb`): each marker has two fog
    lines of one direction ``c - w``, one through each, and a pixel is measured against the
    nearer. A pixel is a marker's core when it lies within ``match_rgb`` (RGB units) of the
    marker's fog line at a fog factor above ``fog_min``. The evidence near a core is
    ``relu(t - t_bg) * exp(-d^2 / (2 edge_rgb^2))``. ``scales_px``: the smoothing Gaussians'
    standard deviations, input px, increasing, the first > 0.8 * stride (anti-aliasing);
    ``kappa``: the smoothed evidence at which the score is 0.5.
    Raises ValueError for an impossible setting.
    """
    w_in, h_in = (int(v) for v in input_size)
    if stride not in (1, 2, 4):
        raise ValueError(f"stride must be 1, 2 or 4 (got {stride})")
    if w_in <= 0 or h_in <= 0 or w_in % stride or h_in % stride:
        raise ValueError(f"input size {w_in}x{h_in} px is not a positive multiple of the stride "
                         f"{stride}")
    scales = [float(v) for v in scales_px]
    if not scales or scales != sorted(set(scales)) or scales[0] <= 0.8 * stride:
        raise ValueError(f"scales_px must increase, the first above 0.8 x stride (got "
                         f"{scales_px} with stride {stride})")
    if not (match_rgb > 0 and edge_rgb > 0 and kappa > 0 and 0 <= t_bg < fog_min <= 1):
        raise ValueError("marker model: need match_rgb, edge_rgb, kappa > 0 and "
                         "0 <= t_bg < fog_min <= 1")
    preset = format_presets()["heatmap"]  # its mean/std, taken as RGB (the card says so)
    water_rgb = default_water_rgb() if water_rgb is None else water_rgb
    w = np.asarray(water_rgb, float)
    surf = np.asarray(default_surface_rgb() if surface_rgb is None else surface_rgb, float)
    e = palette.rgb.astype(float) - w  # [18,3] marker colour - water
    norm = np.linalg.norm(e, axis=1)  # [18] |e_k|
    if (norm < 1.0).any():
        bad = [skeleton()[i] for i in np.flatnonzero(norm < 1.0)]
        raise ValueError(f"the marker colour of {', '.join(bad)} is the water colour itself")
    sep = fog_line_separation(palette, water_rgb, fog_min)
    if sep < match_rgb + 5.0:
        log.warning("marker palette: two markers' fog lines come within %.0f RGB units (the "
                    "model takes pixels within %.0f of a line as that marker's)", sep, match_rgb)
    K = len(skeleton())
    mean, std = np.asarray(preset.mean, float), np.asarray(preset.std, float)
    unit = e / norm[:, None]  # [18,3] unit vectors along the fog lines
    g = _Graph()
    g.const("unit", unit.reshape(K, 3, 1, 1))
    g.const("axis1", [1], np.int64)
    rgb = g.op("Add", [g.op("Mul", ["input", g.const("std", std.reshape(1, 3, 1, 1))], "rgb_s"),
                       g.const("mean", mean.reshape(1, 3, 1, 1))], "rgb")  # [1,3,H,W] 0..255

    def fog_line(origin: np.ndarray, tag: str) -> tuple[str, str]:
        """(s_k, d_k^2) [1,18,H,W] against the fog lines through ``origin``: q = rgb - origin,
        s_k = <q, e_k> / |e_k| = t_k |e_k|, d_k^2 = |q|^2 - s_k^2 (squared distance)."""
        q = g.op("Sub", [rgb, g.const(f"origin_{tag}", origin.reshape(1, 3, 1, 1))], f"q_{tag}")
        s = g.op("Conv", [q, "unit"], f"s_{tag}", kernel_shape=[1, 1])
        qq = g.op("ReduceSum", [g.op("Mul", [q, q], f"q2_{tag}"), "axis1"], f"qq_{tag}",
                  keepdims=1)
        return s, g.op("Sub", [qq, g.op("Mul", [s, s], f"s2_{tag}")], f"d2_{tag}")

    # under water seen from under water, or above water: faded toward the water w
    s_w, d2_w = fog_line(w, "water")
    # under water seen from above: (1 - r)(a c + (1 - a) w) + r sky = w' + (1 - r) a (c - w),
    # the same direction through w' = (1 - r) w + r sky (vision/render/optics.py): the sky's
    # reflection alone moves the palette up to 16 RGB units off the lines through w, toward
    # its neighbours' lines
    s_a, d2_a = fog_line(surf, "surface")
    from_above = g.op("Less", [d2_a, d2_w], "from_above")  # the nearer of each marker's two
    s = g.op("Where", [from_above, s_a, s_w], "s")
    d2 = g.op("Min", [d2_a, d2_w], "d2")
    # core: d < match_rgb and t > fog_min; region: within 1 px of a core pixel
    core = g.op("And", [g.op("Less", [d2, g.const("match2", match_rgb ** 2)], "near_line"),
                        g.op("Greater", [s, g.const("s_min", (fog_min * norm).reshape(1, K, 1, 1))],
                             "bright")], "core")
    core_f = g.op("Cast", [core], "core_f", to=TensorProto.FLOAT)
    g.const("one", 1.0)
    # ... in a core at least 2 px thick somewhere: a marker's anti-aliased rim, blended with
    # what lies behind it, can cross another marker's fog line, but only as a thin ring
    thick = g.op("Sub", ["one", g.op("MaxPool", [g.op("Sub", ["one", core_f], "not_core")],
                                     "near_not_core", kernel_shape=[2, 2], strides=[1, 1],
                                     pads=[0, 0, 1, 1])], "thick")
    support = g.op("MaxPool", [thick], "support", kernel_shape=[7, 7], strides=[1, 1],
                   pads=[3, 3, 3, 3])
    near = g.op("MaxPool", [core_f], "near_core", kernel_shape=[3, 3], strides=[1, 1],
                pads=[1, 1, 1, 1])
    region = g.op("Mul", [near, support], "region")
    # evidence (times |e_k|, undone in the blur): region * relu(t - t_bg) * edge gate
    ev = g.op("Relu", [g.op("Sub", [s, g.const("s_bg", (t_bg * norm).reshape(1, K, 1, 1))],
                            "s_rel")], "s_pos")
    gate = g.op("Exp", [g.op("Mul", [d2, g.const("edge_k", -0.5 / edge_rgb ** 2)], "d2_k")],
                "edge_gate")
    match = g.op("Mul", [g.op("Mul", [region, ev], "region_ev"), gate], "match")
    # smoothing: the first (anti-aliasing) Gaussian samples every `stride` px; each further
    # scale adds its variance at map resolution; the mean over scales, divided by |e_k|
    gain = 1.0 / (norm * len(scales))
    level = g.blur(match, "g0", scales[0], stride, gain)
    levels = [level]
    for n in range(1, len(scales)):
        extra = np.sqrt(scales[n] ** 2 - scales[n - 1] ** 2) / stride
        level = g.blur(level, f"g{n}", float(extra), 1, np.ones(K))
        levels.append(level)
    total = g.op("Sum", levels, "g") if len(levels) > 1 else levels[0]
    # heatmaps = g * M / (M^2 + kappa^2), M the 3x3 maximum of g
    M = g.op("MaxPool", [total], "M", kernel_shape=[3, 3], strides=[1, 1], pads=[1, 1, 1, 1])
    den = g.op("Add", [g.op("Mul", [M, M], "M2"), g.const("kappa2", kappa ** 2)], "den")
    g.op("Mul", [total, g.op("Div", [M, den], "gain")], "heatmaps")

    out_shape = [1, K, h_in // stride, w_in // stride]
    graph = helper.make_graph(
        g.nodes, "marker_pose",
        [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, h_in, w_in])],
        [helper.make_tensor_value_info("heatmaps", TensorProto.FLOAT, out_shape)],
        initializer=g.inits)
    model = helper.make_model(
        graph, opset_imports=[helper.make_opsetid("", 17)], producer_name="strokelab",
        doc_string="strokelab marker pose model (vision/pose/marker_model.py)")
    model.ir_version = 8
    onnx.checker.check_model(model, full_check=True)
    return model


def card_text(input_size: tuple[int, int], palette_path: Path) -> str:
    """The model card YAML (:mod:`vision.pose.card`) of a marker model with ``input_size``
    (w, h) px."""
    p = format_presets()["heatmap"]
    w, h = input_size
    return (
        f"# The strokelab marker pose model (strokelab model marker-pose), built with\n"
        f"# onnx.helper from the marker palette {palette_path}\n"
        f"# (vision/pose/marker_model.py): finds the coloured markers of rendered footage.\n"
        f"format: heatmap\n"
        f"layout: {LAYOUT}\n"
        f"input:\n"
        f"  name: input\n"
        f"  size: [{w}, {h}]\n"
        f"  layout: nchw\n"
        f"  color: rgb\n"
        f"  mean: [{', '.join(f'{v:g}' for v in p.mean)}]\n"
        f"  std: [{', '.join(f'{v:g}' for v in p.std)}]\n"
        f"  resize: affine\n"
        f"  padding: {p.padding:g}\n"
        f"  pad_value: 0\n"
        f"decode:\n"
        f"  refine: dark\n")


def _reason(e: OSError) -> str:
    return e.strerror or str(e)


def write_marker_model(out: Path | str, palette_path: Path | str | None = None,
                       input_size: tuple[int, int] = INPUT_SIZE, stride: int = 4
                       ) -> tuple[Path, Path]:
    """Write the marker model to ``out`` (.onnx) and its model card to
    ``out.with_suffix(".yaml")``, each whole or not at all (no card is left without its model);
    returns (model path, card path). ``palette_path``: default ``sample_configs/markers.yaml``.

    Raises :class:`common.errors.StrokelabError` naming the file that cannot be written (and
    :class:`common.errors.ConfigError` for a bad palette)."""
    out = Path(out)
    if out.suffix.lower() != ".onnx":
        raise StrokelabError(f"--out {out}: the model file name ends in .onnx (its card is "
                             "written beside it as .yaml)")
    palette_path = Path(palette_path) if palette_path else default_palette_path()
    palette = load_palette(palette_path)
    model = marker_pose_model(palette, input_size, stride)
    card = out.with_suffix(".yaml")
    try:
        with atomic_path(out) as tmp:
            onnx.save(model, str(tmp))
            try:
                atomic_write_text(card, card_text(input_size, palette_path))
            except OSError as e:
                raise StrokelabError(f"cannot write {card}: {_reason(e)}") from None
    except OSError as e:
        raise StrokelabError(f"cannot write {out}: {_reason(e)}") from None
    log.info("marker pose model: %s (card %s)", out, card)
    return out, card
