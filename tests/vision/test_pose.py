"""Pose models: for each format an ONNX model built here with onnx.helper, with the format's real
input/output names, shapes, dtypes and layouts, whose outputs encode known keypoints; decoded
positions must land on those keypoints in the ORIGINAL frame (within 1 px) once crops and
letterboxes are undone.

Heatmap and SimCC models derive their outputs from the image they are fed: the test draws
Gaussian blobs at known points of a frame whose size and aspect differ from the model's input, the
graph turns its (normalised, cropped) input back into pixel values, gates them per keypoint
with a mask around where the test expects the crop to put that point, and emits the result as
heatmaps or SimCC vectors. The pipeline's crop, colour order and normalisation are therefore
exercised; a wrong crop moves a blob out of its mask. The other formats emit a constant tensor
the test computes from the known points through its own letterbox/crop formula.
"""

from __future__ import annotations

import math

import numpy as np
import onnx
import pytest
from onnx import TensorProto, helper, numpy_helper

from common.errors import ConfigError
from vision.errors import VisionError
from vision.keypoints import SKELETON, layouts_dir, load_layout
from vision.person import PersonPose
from vision.pose import load_model
from vision.pose.synthetic import brightness_heatmap_model

COCO = load_layout("coco17")
BLAZE = load_layout("blazepose33")
MEAN = (123.675, 116.28, 103.53)
STD = (58.395, 57.12, 57.375)


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------


def save_model(path, nodes, inputs, outputs, inits=()):
    graph = helper.make_graph(nodes, "pose", inputs, outputs, initializer=list(inits))
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    onnx.save(model, str(path))
    return path


def const(name, array, dtype=np.float32):
    return numpy_helper.from_array(np.asarray(array, dtype=dtype), name)


def fit_map(box, in_w, in_h, padding):
    """The test's own crop formula: (x, y) original -> input px, box enlarged by padding and
    fitted (aspect kept) into the input, centred; pixel centres at integers."""
    x0, y0, x1, y1 = box
    s = min(in_w / ((x1 - x0) * padding), in_h / ((y1 - y0) * padding))
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return lambda p: np.stack([s * (p[:, 0] - cx) + (in_w - 1) / 2,
                               s * (p[:, 1] - cy) + (in_h - 1) / 2], axis=1)


def grid_points(box, n=17, cols=4):
    """``n`` points on a grid inside ``box``, well apart."""
    x0, y0, x1, y1 = box
    rows = math.ceil(n / cols)
    xs = np.linspace(x0 + 0.15 * (x1 - x0), x1 - 0.15 * (x1 - x0), cols)
    ys = np.linspace(y0 + 0.1 * (y1 - y0), y1 - 0.1 * (y1 - y0), rows)
    pts = np.array([(x, y) for y in ys for x in xs][:n], dtype=float)
    return pts + np.random.default_rng(7).uniform(-3, 3, pts.shape)  # off the pixel grid


def draw_blobs(size, points, sigma, channel):
    """A BGR uint8 image ``size`` (w, h), black, with a Gaussian blob (peak 255) at each point
    in one channel (0 blue, 2 red)."""
    w, h = size
    yy, xx = np.mgrid[0:h, 0:w].astype(float)
    layer = np.zeros((h, w))
    for x, y in points:
        layer = np.maximum(layer, np.exp(-((xx - x) ** 2 + (yy - y) ** 2) / (2 * sigma ** 2)))
    img = np.zeros((h, w, 3), np.uint8)
    img[:, :, channel] = np.rint(255 * layer).astype(np.uint8)
    return img


def discs(centres, w, h, radius):
    """[1,K,h,w] masks, 1 within ``radius`` of each centre (x, y)."""
    yy, xx = np.mgrid[0:h, 0:w].astype(float)
    m = [((xx - x) ** 2 + (yy - y) ** 2 <= radius ** 2) for x, y in centres]
    return np.stack(m)[None].astype(np.float32)


def pixel_nodes(name, mean, std):
    """Nodes turning channel 0 of a normalised NCHW input back into pixels / 255 ("pix")."""
    return [helper.make_node("Slice", [name, "c0", "c1", "ax1"], ["ch0"]),
            helper.make_node("Mul", ["ch0", "std0"], ["m0"]),
            helper.make_node("Add", ["m0", "mean0"], ["a0"]),
            helper.make_node("Mul", ["a0", "inv255"], ["pix"])], [
        const("c0", [0], np.int64), const("c1", [1], np.int64), const("ax1", [1], np.int64),
        const("std0", std), const("mean0", mean), const("inv255", 1 / 255)]


def skeleton_expected(layout, points):
    """What the layout's documented mapping gives for model points ``[K,2]``."""
    idx = {k: i for i, k in enumerate(layout.keypoints)}
    out = np.full((18, 2), np.nan)
    for j, name in enumerate(SKELETON):
        src = layout.skeleton[name]
        if src is None:
            continue
        ids = [idx[src]] if isinstance(src, str) else [idx[p] for p in src]
        out[j] = points[ids].mean(axis=0)
    return out


def assert_pose(person: PersonPose, expected, tol=1.0):
    present = ~np.isnan(expected[:, 0])
    assert np.isnan(person.keypoints[~present]).all()
    assert (person.scores[~present] == 0).all()
    err = np.linalg.norm(person.keypoints[present] - expected[present], axis=1)
    assert err.max() < tol, dict(zip(np.array(SKELETON)[present], err.round(3), strict=True))


# ---------------------------------------------------------------------------------------------
# heatmaps (HRNet / ViTPose): derived from the input
# ---------------------------------------------------------------------------------------------


def heatmap_model(path, centres_hm, mean=MEAN, std=STD):
    """input [1,3,256,192] -> output [1,17,64,48]: channel 0 in pixels/255, sampled every 4 px
    (hm[j] = in[4j]), gated by discs around ``centres_hm``."""
    nodes, inits = pixel_nodes("input", mean[0], std[0])
    nodes += [helper.make_node("Resize", ["pix", "", "scales"], ["small"], mode="linear",
                               coordinate_transformation_mode="asymmetric"),
              helper.make_node("Mul", ["small", "mask"], ["output"])]
    inits += [const("scales", [1, 1, 0.25, 0.25]), const("mask", discs(centres_hm, 48, 64, 3))]
    return save_model(path, nodes,
                      [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, 256, 192])],
                      [helper.make_tensor_value_info("output", TensorProto.FLOAT, [1, 17, 64, 48])],
                      inits)


BOX = (200.0, 40.0, 440.0, 460.0)


def test_heatmap_model_decodes_keypoints_in_the_original_frame(tmp_path):
    pts = grid_points(BOX)
    image = draw_blobs((640, 480), pts, sigma=6.0, channel=2)  # red: the model's channel 0 (RGB)
    to_in = fit_map(BOX, 192, 256, 1.25)
    path = heatmap_model(tmp_path / "hrnet.onnx", to_in(pts) / 4)
    model = load_model(path)
    assert model.format == "heatmap" and model.layout.name == "coco17"
    people = model(image, box=BOX)
    assert len(people) == 1
    assert_pose(people[0], skeleton_expected(COCO, pts), tol=0.5)
    present = ~np.isnan(people[0].keypoints[:, 0])
    assert (people[0].scores[present] > 0.5).all()
    assert set(model.timings_ms) == {"preprocess", "infer", "decode"}
    assert all(v >= 0 for v in model.timings_ms.values())


def test_heatmap_refinement_beats_the_integer_peak(tmp_path):
    pts = grid_points(BOX)
    image = draw_blobs((640, 480), pts, sigma=6.0, channel=2)
    path = heatmap_model(tmp_path / "hrnet.onnx", fit_map(BOX, 192, 256, 1.25)(pts) / 4)
    errs = {}
    for refine in ("none", "quadratic", "dark"):
        card = tmp_path / f"{refine}.yaml"
        card.write_text(f"decode:\n  refine: {refine}\n")
        person = load_model(path, card=card)(image, box=BOX)[0]
        exp = skeleton_expected(COCO, pts)
        ok = ~np.isnan(exp[:, 0])
        errs[refine] = np.linalg.norm(person.keypoints[ok] - exp[ok], axis=1).mean()
    # one heatmap px is 1 / (0.4876 * 0.25) = 8.2 original px: the integer peak is off by ~2-4
    assert errs["dark"] < 0.5 < errs["none"]
    assert errs["quadratic"] < errs["none"]


def test_a_model_card_beside_the_model_overrides_detection(tmp_path):
    """A BGR model fed raw pixels: without its card the pipeline sends RGB ImageNet-normalised
    tensors and finds nothing where the blobs are; with the card it finds them."""
    pts = grid_points(BOX)
    image = draw_blobs((640, 480), pts, sigma=6.0, channel=0)  # blue: the model's channel 0 (BGR)
    centres = fit_map(BOX, 192, 256, 1.25)(pts) / 4
    path = heatmap_model(tmp_path / "bgr_net.onnx", centres, mean=(0, 0, 0), std=(1, 1, 1))
    exp = skeleton_expected(COCO, pts)
    ok = ~np.isnan(exp[:, 0])
    wrong = load_model(path)(image, box=BOX)[0]
    assert np.linalg.norm(wrong.keypoints[ok] - exp[ok], axis=1).max() > 5
    (tmp_path / "bgr_net.yaml").write_text(
        "format: heatmap\nlayout: coco17\ninput:\n  color: bgr\n  mean: [0, 0, 0]\n"
        "  std: [1, 1, 1]\n")
    model = load_model(path)
    assert model.adapter.input.color == "bgr"
    assert_pose(model(image, box=BOX)[0], exp, tol=1.0)


def test_input_tensor_is_the_normalised_rgb_crop(tmp_path):
    """The feed equals the crop computed here another way: cv2.warpAffine with the test's own
    crop matrix, channels reversed, (x - mean) / std in float64, NCHW; an int32 NHWC model
    gets the rounded RGB pixels themselves."""
    import cv2

    rng = np.random.default_rng(11)
    image = cv2.GaussianBlur(rng.integers(0, 256, (480, 640, 3), dtype=np.uint8), (5, 5), 0)
    x0, y0, x1, y1 = BOX
    s = min(192 / ((x1 - x0) * 1.25), 256 / ((y1 - y0) * 1.25))
    A = np.array([[s, 0, 95.5 - s * (x0 + x1) / 2], [0, s, 127.5 - s * (y0 + y1) / 2]])
    crop = cv2.warpAffine(image, A, (192, 256), flags=cv2.INTER_LINEAR)
    model = load_model(heatmap_model(tmp_path / "hrnet.onnx", np.zeros((17, 2))))
    feeds, A_used = model.adapter.preprocess(image, BOX)
    np.testing.assert_allclose(A_used, A, atol=1e-12)
    expected = ((crop[:, :, ::-1] - np.array(MEAN)) / np.array(STD)).transpose(2, 0, 1)[None]
    assert feeds["input"].dtype == np.float32 and feeds["input"].shape == (1, 3, 256, 192)
    np.testing.assert_allclose(feeds["input"], expected, atol=1e-5)

    out = np.zeros((1, 1, 17, 3), np.float32)
    path = constant_model(tmp_path / "movenet.onnx", ("input", [1, 192, 192, 3]),
                          [("output_0", out)], in_type=TensorProto.INT32)
    feeds, A = load_model(path).adapter.preprocess(image, None)  # the whole frame, letterboxed
    view = cv2.warpAffine(image, A, (192, 192), flags=cv2.INTER_LINEAR,
                          borderValue=(0, 0, 0))
    assert feeds["input"].dtype == np.int32
    np.testing.assert_array_equal(feeds["input"][0], view[:, :, ::-1])


def test_a_decoded_video_frame_goes_in_without_converting_the_whole_frame(tmp_path):
    """A Frame from the video reader (YUV planes) goes to the model as it is: the adapter warps
    its planes (their agreement with the BGR path is tested in test_video) and the keypoints
    land on the blobs; the whole frame is never converted to BGR."""
    from vision.video import open_video, write_video

    pts = grid_points(BOX)
    image = draw_blobs((640, 480), pts, sigma=6.0, channel=2)
    video = write_video(tmp_path / "blobs.mp4", [image, image], 25.0)
    model = load_model(heatmap_model(tmp_path / "hrnet.onnx",
                                     fit_map(BOX, 192, 256, 1.25)(pts) / 4))
    frame = next(iter(open_video(video)))
    assert frame.yuv is not None
    person = model(frame, box=BOX)[0]
    assert "image" not in frame.__dict__
    # H.264 (crf 18, 4:2:0) alters the blobs' profile a little, and DARK on maps sampled every
    # 8 original px turns that into ~1 px (the uncompressed image gives 0.06 px).
    assert_pose(person, skeleton_expected(COCO, pts), tol=1.5)


# ---------------------------------------------------------------------------------------------
# SimCC (RTMPose): derived from the input
# ---------------------------------------------------------------------------------------------


def simcc_model(path, centres_in):
    """input [1,3,256,192] -> simcc_x [1,17,384], simcc_y [1,17,512]: channel 0 in pixels/255,
    gated per keypoint, maximum over the other axis, upsampled x2 (cubic; bin b = input px b/2).
    """
    nodes, inits = pixel_nodes("input", MEAN[0], STD[0])
    nodes += [helper.make_node("Mul", ["pix", "mask"], ["gated"])]
    for out, axis, scales in (("simcc_x", 2, [1, 1, 1, 2]), ("simcc_y", 3, [1, 1, 2, 1])):
        nodes += [helper.make_node("ReduceMax", ["gated"], [f"{out}_m"], axes=[axis], keepdims=1),
                  helper.make_node("Resize", [f"{out}_m", "", f"{out}_s"], [f"{out}_u"],
                                   mode="cubic", coordinate_transformation_mode="asymmetric"),
                  helper.make_node("Squeeze", [f"{out}_u", f"{out}_ax"], [out])]
        inits += [const(f"{out}_s", scales), const(f"{out}_ax", [axis], np.int64)]
    inits += [const("mask", discs(centres_in, 192, 256, 10))]
    return save_model(
        path, nodes,
        [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, 256, 192])],
        [helper.make_tensor_value_info("simcc_x", TensorProto.FLOAT, [1, 17, 384]),
         helper.make_tensor_value_info("simcc_y", TensorProto.FLOAT, [1, 17, 512])], inits)


@pytest.mark.parametrize("box", [None, (120.0, 20.0, 380.0, 290.0)])
def test_simcc_model_decodes_keypoints_in_the_original_frame(tmp_path, box):
    size = (500, 300)
    region = box or (-0.5, -0.5, size[0] - 0.5, size[1] - 0.5)
    pts = grid_points(box or (40, 20, 460, 280), cols=5)
    image = draw_blobs(size, pts, sigma=5.0, channel=2)
    to_in = fit_map(region, 192, 256, 1.25 if box else 1.0)
    model = load_model(simcc_model(tmp_path / "rtmpose.onnx", to_in(pts)))
    assert model.format == "simcc" and model.adapter.split_ratio == 2
    people = model(image, box=box)
    assert len(people) == 1
    assert_pose(people[0], skeleton_expected(COCO, pts), tol=0.5)


# ---------------------------------------------------------------------------------------------
# YOLO-pose, MoveNet, BlazePose: constant outputs computed from known points
# ---------------------------------------------------------------------------------------------


def constant_model(path, inp, outputs, in_type=TensorProto.FLOAT):
    """A graph whose outputs are constants (+ 0 x the input's mean, so the input is used)."""
    nodes = [helper.make_node("Cast", [inp[0]], ["xf"], to=TensorProto.FLOAT),
             helper.make_node("ReduceMean", ["xf"], ["xm"], keepdims=0),
             helper.make_node("Mul", ["xm", "zero"], ["x0"])]
    inits = [const("zero", 0.0)]
    outs = []
    for name, value in outputs:
        nodes.append(helper.make_node("Add", ["x0", f"{name}_c"], [name]))
        inits.append(const(f"{name}_c", value))
        outs.append(helper.make_tensor_value_info(name, TensorProto.FLOAT, list(value.shape)))
    return save_model(path, nodes, [helper.make_tensor_value_info(inp[0], in_type, inp[1])],
                      outs, inits)


def test_yolo_pose_model_filters_suppresses_and_undoes_the_letterbox(tmp_path):
    size = (1280, 720)
    to_in = fit_map((-0.5, -0.5, size[0] - 0.5, size[1] - 0.5), 640, 640, 1.0)
    rng = np.random.default_rng(3)
    people = {"a": (400, 150, 600, 600), "b": (800, 200, 1000, 650), "c": (50, 50, 200, 400)}
    pts = {k: rng.uniform(b[:2], b[2:], (17, 2)) for k, b in people.items()}
    out = np.zeros((1, 56, 8400), np.float32)

    def put(anchor, who, score, jitter=0.0):
        b = np.array(people[who], float) + jitter
        c = to_in(np.array([b[:2], b[2:]]))
        out[0, :4, anchor] = [(c[0, 0] + c[1, 0]) / 2, (c[0, 1] + c[1, 1]) / 2,
                              c[1, 0] - c[0, 0], c[1, 1] - c[0, 1]]
        out[0, 4, anchor] = score
        k = np.concatenate([to_in(pts[who] + jitter), np.full((17, 1), 0.8)], axis=1)
        out[0, 5:, anchor] = k.ravel()

    put(100, "a", 0.9)
    put(101, "a", 0.85, jitter=6.0)   # duplicates of a: suppressed by NMS
    put(102, "a", 0.8, jitter=-6.0)
    put(5000, "b", 0.6)
    put(7000, "c", 0.1)               # under the score threshold
    path = constant_model(tmp_path / "yolo11n-pose.onnx", ("images", [1, 3, 640, 640]),
                          [("output0", out)])
    model = load_model(path)
    assert model.format == "yolo_pose"
    found = model(np.zeros((size[1], size[0], 3), np.uint8))
    assert [round(p.score, 2) for p in found] == [0.9, 0.6]
    for p, who in zip(found, ("a", "b"), strict=True):
        assert_pose(p, skeleton_expected(COCO, pts[who]), tol=0.05)
        np.testing.assert_allclose(p.box, people[who], atol=0.05)
        assert np.allclose(p.scores[~np.isnan(p.keypoints[:, 0])], 0.8, atol=1e-6)


@pytest.mark.parametrize(("side", "box"), [(192, None), (256, (60.0, 100.0, 240.0, 420.0))])
def test_movenet_model_undoes_letterbox_and_crop(tmp_path, side, box):
    size = (300, 500)  # portrait frame into a square input
    region = box or (-0.5, -0.5, size[0] - 0.5, size[1] - 0.5)
    to_in = fit_map(region, side, side, 1.25 if box else 1.0)
    pts = np.random.default_rng(5).uniform((70, 110), (230, 410), (17, 2))
    xy = (to_in(pts) + 0.5) / side  # normalised to the input's pixel edges
    out = np.zeros((1, 1, 17, 3), np.float32)
    out[0, 0, :, 0], out[0, 0, :, 1], out[0, 0, :, 2] = xy[:, 1], xy[:, 0], 0.7
    path = constant_model(tmp_path / "movenet.onnx", ("input", [1, side, side, 3]),
                          [("output_0", out)], in_type=TensorProto.INT32)
    model = load_model(path)
    assert model.format == "movenet" and model.adapter.input.dtype == "int32"
    people = model(np.full((size[1], size[0], 3), 90, np.uint8), box=box)
    assert len(people) == 1
    assert_pose(people[0], skeleton_expected(COCO, pts), tol=0.05)


@pytest.mark.parametrize("layout", ["nchw", "nhwc"])
def test_blazepose_model_maps_hands_and_toes_and_drops_the_auxiliary_points(tmp_path, layout):
    size, box = (640, 480), (100.0, 50.0, 300.0, 450.0)
    to_in = fit_map(box, 256, 256, 1.25)
    pts = np.random.default_rng(11).uniform(box[:2], box[2:], (39, 2))
    lm = np.zeros((39, 5))
    lm[:, :2] = to_in(pts)
    lm[:, 2] = 5.0
    lm[:, 3] = np.linspace(-2, 4, 39)  # visibility logits
    lm[:, 4] = 3.0
    shape = [1, 3, 256, 256] if layout == "nchw" else [1, 256, 256, 3]

    def build(flag):
        return load_model(constant_model(
            tmp_path / f"pose_landmark_{flag}.onnx", ("input_1", shape),
            [("Identity", lm.reshape(1, 195)), ("Identity_1", np.array([[flag]]))]))

    model = build(0.97)
    assert model.format == "blazepose" and model.layout.name == "blazepose33"
    assert model.adapter.input.layout == layout
    people = model(np.zeros((size[1], size[0], 3), np.uint8), box=box)
    assert len(people) == 1 and people[0].score == pytest.approx(0.97)
    vis = 1 / (1 + np.exp(-lm[:33, 3]))
    assert_pose(people[0], skeleton_expected(BLAZE, pts[:33]), tol=0.05)
    i = SKELETON.index("l_toe")
    assert people[0].scores[i] == pytest.approx(vis[BLAZE.keypoints.index("left_foot_index")])
    assert build(0.2)(np.zeros((size[1], size[0], 3), np.uint8), box=box) == []


# ---------------------------------------------------------------------------------------------
# bad models, layouts
# ---------------------------------------------------------------------------------------------

FORMATS = (
    "heatmap (HRNet, ViTPose): input [N,3,H,W] or [N,H,W,3], output [N,K,H/s,W/s]; "
    "simcc (RTMPose): input [N,3,H,W], outputs simcc_x [N,K,W*r] and simcc_y [N,K,H*r]; "
    "yolo_pose (YOLOv8/v11-pose): input images [1,3,640,640], output0 [1,5+3K,anchors]; "
    "movenet: input [1,H,W,3] int32 (H = W = 192 or 256), output [1,1,K,3] (y, x, score); "
    "blazepose (landmark model): input [1,3,256,256] or [1,256,256,3], outputs [1,5P] landmarks "
    "(x, y, z, visibility, presence) and [1,1] person flag")


def test_a_model_that_fits_no_format_names_its_io_and_the_supported_formats(tmp_path):
    path = save_model(tmp_path / "flat.onnx", [helper.make_node("Relu", ["x"], ["y"])],
                      [helper.make_tensor_value_info("x", TensorProto.FLOAT, ["batch", 3])],
                      [helper.make_tensor_value_info("y", TensorProto.FLOAT, ["batch", 3])])
    with pytest.raises(VisionError) as e:
        load_model(path)
    assert str(e.value) == (
        f"{path}: the model fits no supported pose format. It has inputs: x [batch, 3] float32; "
        f"outputs: y [batch, 3] float32. Supported formats: {FORMATS}. If it is one of these, "
        "describe it in a model card (--card, or a .yaml beside the .onnx)")
    card = tmp_path / "card.yaml"
    card.write_text("format: simcc\n")
    with pytest.raises(VisionError) as e:
        load_model(path, card=card)
    assert str(e.value) == (
        f"{path}: the model card says format 'simcc', but its input x has rank 2, not 4 (an "
        "image batch). The model has inputs: x [batch, 3] float32; outputs: y [batch, 3] float32")


def test_a_card_input_size_that_contradicts_the_model_is_refused_on_load(tmp_path):
    """A card saying 256x144 for a model fixed at 512x288 ended in an onnxruntime traceback at
    the first frame of `track`; now load_model refuses it, naming both sizes and the fix."""
    path = tmp_path / "pose.onnx"
    onnx.save(brightness_heatmap_model((512, 288)), path)
    card = tmp_path / "pose.yaml"
    card.write_text("format: heatmap\nlayout: coco17\ninput:\n  size: [256, 144]\n")
    with pytest.raises(VisionError) as e:
        load_model(path)
    assert str(e.value) == (
        f"{path}: the model card {card} says input.size [256, 144] (256x144 px, w x h), but the "
        "model's input tensor 'input' is fixed at 512x288 px ([1, 3, 288, 512]); set input.size: "
        "[512, 288] in the card, or remove it (a fixed input size is read from the model)")
    card.write_text("format: heatmap\nlayout: coco17\ninput:\n  size: [512, 288]\n")
    people = load_model(path)(np.zeros((720, 1280, 3), np.uint8))
    assert len(people) == 1 and people[0].keypoints.shape == (18, 2)


def test_bad_files_and_cards_get_clear_errors(tmp_path):
    junk = tmp_path / "junk.onnx"
    junk.write_bytes(b"not a model")
    with pytest.raises(VisionError, match="onnxruntime cannot load this model"):
        load_model(junk)
    with pytest.raises(VisionError, match="no such model file"):
        load_model(tmp_path / "missing.onnx")
    card = tmp_path / "c.yaml"
    card.write_text("format: heatmap\ninput:\n  colour: rgb\n")
    with pytest.raises(ConfigError, match=r"c\.yaml:3: input\.colour: unknown field 'colour'"):
        load_model(junk, card=card)


def test_coco_layout_derives_head_and_neck_as_documented():
    rng = np.random.default_rng(0)
    kps, scores = rng.uniform(0, 100, (17, 2)), rng.uniform(0.1, 1.0, 17)
    out, s = COCO.to_skeleton(kps, scores)
    face = [COCO.keypoints.index(n) for n in
            ("nose", "left_eye", "right_eye", "left_ear", "right_ear")]
    sh = [COCO.keypoints.index("left_shoulder"), COCO.keypoints.index("right_shoulder")]
    np.testing.assert_allclose(out[0], kps[face].mean(axis=0))
    assert s[0] == pytest.approx(scores[face].mean())
    np.testing.assert_allclose(out[1], (kps[sh[0]] + kps[sh[1]]) / 2)
    assert s[1] == pytest.approx((scores[sh[0]] + scores[sh[1]]) / 2)
    i = SKELETON.index("l_wrist")
    np.testing.assert_array_equal(out[i], kps[COCO.keypoints.index("left_wrist")])
    for name in ("l_hand", "r_hand", "l_toe", "r_toe"):
        assert np.isnan(out[SKELETON.index(name)]).all() and s[SKELETON.index(name)] == 0
    with pytest.raises(VisionError, match="layout 'coco17' has 17 keypoints, the model gives 33"):
        COCO.to_skeleton(np.zeros((33, 2)), np.zeros(33))


def test_a_layout_missing_a_skeleton_name_is_rejected_with_its_line(tmp_path):
    text = (layouts_dir() / "coco17.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("  r_toe: null\n", ""))
    line = text[: text.index("skeleton:")].count("\n") + 1
    with pytest.raises(ConfigError, match=rf"bad\.yaml:{line}: skeleton: no entry for r_toe"):
        load_layout(bad)
    bad.write_text(text.replace("l_hand: null", "l_hand: left_thumb"))
    with pytest.raises(ConfigError, match=r"'left_thumb' is not one of this layout's keypoints"):
        load_layout(bad)
