"""Small ONNX pose models built with onnx.helper, for benchmarks and end-to-end tests: real
heatmap-format models (the HRNet layout) whose output needs no training.

Why it ships in the package rather than under tests/: ``bench/track.py`` (not a test) measures
the tracking pipeline's own cost per frame with it, and tests in two packages
(``tests/vision``, ``tests/app``) feed it to ``load_model`` and ``strokelab track``; one copy
serves all three. It needs only onnx, which the marker model already requires, and nothing in
the library or the app calls it.

The brightness model turns the image into one map, the same for every keypoint: the sigmoid of
``gain * (sum of channels averaged over a 5x5 window) + bias``, sampled at ``stride``. Window
(i, j) is centred on input pixel (stride i, stride j), the heatmap convention the adapter
undoes (x_input = stride * x_map), so a bright blob in the frame decodes to its own centre.
"""

from __future__ import annotations

import onnx
from onnx import TensorProto, helper


def brightness_heatmap_model(input_size: tuple[int, int], stride: int = 4,
                             keypoints: int = 17, gain: float = 1.0, bias: float = 0.0,
                             name: str = "brightness_heatmap") -> onnx.ModelProto:
    """``input [1,3,h,w]`` (``input_size`` = (w, h)) -> ``heatmaps [1,K,h/stride,w/stride]``."""
    w, h = input_size
    if w % stride or h % stride:
        raise ValueError(f"input size {w}x{h} is not a multiple of the stride {stride}")
    out = [1, keypoints, h // stride, w // stride]
    nodes = [
        helper.make_node("AveragePool", ["input"], ["pooled"], kernel_shape=[5, 5],
                         strides=[stride, stride], pads=[2, 2, 2, 2], count_include_pad=0),
        helper.make_node("ReduceSum", ["pooled", "axes"], ["summed"], keepdims=1),
        helper.make_node("Mul", ["summed", "gain"], ["scaled"]),
        helper.make_node("Add", ["scaled", "bias"], ["logit"]),
        helper.make_node("Sigmoid", ["logit"], ["map"]),
        helper.make_node("Expand", ["map", "shape"], ["heatmaps"]),
    ]
    inits = [helper.make_tensor("axes", TensorProto.INT64, [1], [1]),
             helper.make_tensor("gain", TensorProto.FLOAT, [], [gain]),
             helper.make_tensor("bias", TensorProto.FLOAT, [], [bias]),
             helper.make_tensor("shape", TensorProto.INT64, [4], out)]
    graph = helper.make_graph(
        nodes, name, [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, h, w])],
        [helper.make_tensor_value_info("heatmaps", TensorProto.FLOAT, out)], initializer=inits)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    return model
