"""The marker pose model (vision.pose.marker_model): the palette and its checks, the graph, and
keypoints found on synthetic frames through the ordinary pose pipeline (``load_model`` with the
card written beside the model).

The frames: 1280x720, a pool-like background (a gradient with ripples and a dark lane line),
grey, skin (lit and shaded), dark-suit and white-cap boxes, and the 18 palette markers drawn by
``cv2.circle`` anti-aliased at sub-pixel centres (``shift`` = 8 fractional bits), radii 5-12 px,
many on or across box edges. What is measured: the Euclidean distance, in ORIGINAL frame px,
between each decoded keypoint and the centre cv2 drew (the float centre rounded to 1/256 px).
Measured on this file's frame (worst of the 18 markers; mean in brackets): clean 0.27 px (0.16)
on the whole frame, 0.31 px (0.10) with the box; fog a = 0.65 and an H.264 round trip (crf 18,
yuv420p) 0.40 px (0.18) and 0.38 px (0.14). The bounds asserted are the brief's, 1.0 and 1.5 px.
"""

from __future__ import annotations

import shutil

import cv2
import numpy as np
import onnx
import pytest
from typer.testing import CliRunner

from common.errors import ConfigError
from common.paths import sample_configs_dir
from vision.errors import VisionError
from vision.keypoints import SKELETON, layout_for_count, load_layout
from vision.markers import default_palette_path, load_palette
from vision.pose import load_model
from vision.pose.marker_model import default_water_rgb, marker_pose_model, write_marker_model

W, H = 1280, 720
SHIFT = 8  # cv2 fixed-point bits: centres and radii in 1/256 px


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------


def pool_frame(rng: np.random.Generator) -> np.ndarray:
    """[720,1280,3] uint8 BGR: a blue-green gradient with ripples and a dark lane line."""
    yy, xx = np.mgrid[0:H, 0:W].astype(np.float32)
    rgb = (np.array([95, 165, 190], np.float32)
           + (xx / W - 0.5)[..., None] * np.array([-20, -10, 5], np.float32)
           + (yy / H - 0.5)[..., None] * np.array([-10, -15, -10], np.float32)
           + 6 * np.sin(xx / 37 + np.sin(yy / 23))[..., None]
           + rng.normal(0, 1.5, (H, W, 1)).astype(np.float32))
    bgr = np.ascontiguousarray(np.clip(rgb[..., ::-1], 0, 255).astype(np.uint8))
    cv2.rectangle(bgr, (0, 610), (W, 650), (120, 90, 35), -1)
    return bgr


BODY_BGR = [(128, 128, 128), (150, 180, 222), (110, 110, 110), (90, 108, 133), (40, 32, 30),
            (245, 240, 240), (105, 126, 155), (128, 153, 189), (150, 150, 150)]  # grey, skin
# (lit and shaded x0.6/0.7/0.85), suit, cap


def scene(seed: int = 3, absent: tuple[str, ...] = ()):
    """(frame [720,1280,3] uint8 BGR, marker centres [18,2] px as drawn, radii [18] px, a
    swimmer box (x0, y0, x1, y1) px: the markers' extent grown by 30 px)."""
    rng = np.random.default_rng(seed)
    img = pool_frame(rng)
    cx, cy = 640.0, 360.0
    for i in range(12):  # body boxes ("limbs") around the markers' area
        c = (cx + rng.uniform(-330, 330), cy + rng.uniform(-120, 120))
        rect = (c, (rng.uniform(60, 220), rng.uniform(30, 70)), rng.uniform(0, 180))
        corners = np.round(cv2.boxPoints(rect) * 16).astype(np.int32)
        cv2.fillPoly(img, [corners], BODY_BGR[i % len(BODY_BGR)], cv2.LINE_AA, 4)
    pts: list[np.ndarray] = []
    while len(pts) < len(SKELETON):
        p = np.array([cx + rng.uniform(-380, 380), cy + rng.uniform(-150, 150)])
        if all(np.hypot(*(p - q)) > 45 for q in pts):
            pts.append(p)
    radii = rng.uniform(5, 12, len(SKELETON))
    fixed = np.round(np.array(pts) * 2 ** SHIFT).astype(int)
    rgb = load_palette().rgb
    for k, name in enumerate(SKELETON):
        if name not in absent:
            cv2.circle(img, tuple(int(v) for v in fixed[k]), round(radii[k] * 2 ** SHIFT),
                       tuple(int(v) for v in rgb[k][::-1]), -1, cv2.LINE_AA, SHIFT)
    centres = fixed / 2 ** SHIFT
    box = (*(centres.min(axis=0) - 30), *(centres.max(axis=0) + 30))
    return img, centres, radii, box


def fog(img: np.ndarray, a: float) -> np.ndarray:
    """The renderer's underwater fade: ``out = c a + water (1 - a)``, every pixel."""
    water_bgr = np.array(default_water_rgb()[::-1])
    return np.clip(np.rint(img * a + water_bgr * (1 - a)), 0, 255).astype(np.uint8)


def errors(person, centres) -> np.ndarray:
    return np.linalg.norm(person.keypoints - centres, axis=1)


@pytest.fixture(scope="module")
def model_files(tmp_path_factory):
    return write_marker_model(tmp_path_factory.mktemp("marker") / "marker.onnx")


@pytest.fixture(scope="module")
def model(model_files):
    return load_model(model_files[0])


@pytest.fixture(scope="module")
def frame():
    return scene()


# ---------------------------------------------------------------------------------------------
# palette
# ---------------------------------------------------------------------------------------------


def test_palette_has_every_skeleton_colour_in_skeleton_order():
    p = load_palette()
    assert p.radius_m == pytest.approx(0.05) and p.pull_m == pytest.approx(0.15)
    assert p.rgb.shape == (18, 3) and p.rgb.dtype == np.uint8
    assert p.rgb[SKELETON.index("head")].tolist() == [255, 0, 0]
    assert p.rgb[SKELETON.index("r_toe")].tolist() == [255, 0, 85]
    assert len({tuple(c) for c in p.rgb.tolist()}) == 18


@pytest.mark.parametrize(("old", "new", "message"), [
    ("  r_toe: [255, 0, 85]\n", "", r"colors_rgb: no colour for r_toe"),
    ("  head: [255, 0, 0]", "  head: [256, 0, 0]", r"colors_rgb\.head\.0: Input should be less "
                                                    r"than or equal to 255"),
    ("  head: [255, 0, 0]", "  head: [255, 0]", r"colors_rgb\.head"),
    ("  head: [255, 0, 0]", "  head: [255, 0, 0.5]", r"colors_rgb\.head\.2"),
    ("  head: [255, 0, 0]", "  nose: [255, 0, 0]", r"'nose' is not a skeleton name"),
    ("  neck: [0, 255, 255]", "  neck: [255, 0, 0]", r"colors_rgb\.neck: the same colour as head"),
    ("radius_m: 0.05", "radius_m: 0", r"radius_m: Input should be greater than 0"),
    ("pull_m: 0.15", "pull_m: -0.1", r"pull_m: Input should be greater than 0"),
    ("radius_m: 0.05", "radius_m: 0.2", r"radius_m: 0.2 m is not smaller than pull_m"),
])
def test_a_bad_palette_is_rejected_with_file_and_line(edited_config, old, new, message):
    path, line = edited_config("markers.yaml", old, new)
    with pytest.raises(ConfigError, match=message) as e:
        load_palette(path)
    assert str(e.value).startswith(f"{path}:")
    if "no colour" not in message:  # a missing entry is reported at colors_rgb itself
        assert str(e.value).startswith(f"{path}:{line}:")


def test_the_skeleton_layout_maps_each_name_to_itself():
    lay = load_layout("skeleton18")
    assert tuple(lay.keypoints) == SKELETON
    assert all(lay.skeleton[n] == n for n in SKELETON)
    assert not lay.by_count and layout_for_count(18) is None  # only a card names it
    assert layout_for_count(17).name == "coco17"  # the other counts are unchanged
    assert layout_for_count(39).name == "blazepose33"


def test_an_18_keypoint_model_without_a_card_must_name_its_layout(tmp_path):
    path = tmp_path / "bare.onnx"
    onnx.save(marker_pose_model(load_palette()), str(path))
    with pytest.raises(VisionError, match="18 keypoints; no shipped layout is picked by that "
                                          "count alone, name one with 'layout:'"):
        load_model(path)
    card = tmp_path / "card.yaml"
    card.write_text("layout: skeleton18\n")
    assert load_model(path, card).layout.name == "skeleton18"  # the format is detected


# ---------------------------------------------------------------------------------------------
# the graph
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("size", "stride", "out"), [((512, 288), 4, [1, 18, 72, 128]),
                                                     ((288, 384), 2, [1, 18, 192, 144]),
                                                     ((64, 32), 1, [1, 18, 32, 64])])
def test_the_graph_has_the_heatmap_format_shapes(size, stride, out):
    m = marker_pose_model(load_palette(), size, stride)
    onnx.checker.check_model(m)
    (inp,), (res,) = m.graph.input, m.graph.output
    assert (inp.name, res.name) == ("input", "heatmaps")
    assert [d.dim_value for d in inp.type.tensor_type.shape.dim] == [1, 3, size[1], size[0]]
    assert [d.dim_value for d in res.type.tensor_type.shape.dim] == out


@pytest.mark.parametrize(("kw", "message"), [
    ({"stride": 3}, "stride must be 1, 2 or 4"),
    ({"input_size": (510, 288)}, "not a positive multiple of the stride 4"),
    ({"scales_px": (2.0, 6.0)}, "the first above 0.8 x stride"),
    ({"water_rgb": (255.0, 0.0, 0.0)}, "the marker colour of head is the water colour"),
])
def test_impossible_settings_are_refused(kw, message):
    with pytest.raises(ValueError, match=message):
        marker_pose_model(load_palette(), **kw)


def test_the_card_beside_the_model_sets_format_layout_and_input(model_files, model):
    onnx_path, card = model_files
    assert card == onnx_path.with_suffix(".yaml") and card.is_file()
    assert model.format == "heatmap" and model.layout.name == "skeleton18"
    spec = model.adapter.input
    assert spec.size == (512, 288) and spec.color == "rgb" and spec.resize == "affine"
    assert spec.mean == (123.675, 116.28, 103.53) and spec.std == (58.395, 57.12, 57.375)
    assert model.adapter.decode_spec.refine == "dark"


# ---------------------------------------------------------------------------------------------
# markers found
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("use_box", [False, True], ids=["whole-frame", "box"])
def test_markers_are_found_within_1px(model, frame, use_box):
    img, centres, _radii, box = frame
    people = model(img, box=box if use_box else None)
    assert len(people) == 1
    err = errors(people[0], centres)
    assert err.max() < 1.0, dict(zip(SKELETON, err.round(2), strict=True))
    assert (people[0].scores > 0.5).all(), people[0].scores.round(2)


def test_markers_are_found_within_1_5px_through_fog_and_h264(model, frame, tmp_path):
    from vision.video import open_video, write_video

    img, centres, _radii, box = frame
    video = write_video(tmp_path / "fog.mp4", [fog(img, 0.65)], 25.0)
    (decoded,) = list(open_video(video))
    for b in (None, box):
        person = model(decoded, box=b)[0]  # the decoded YUV frame goes in as it is
        err = errors(person, centres)
        assert err.max() < 1.5, (b, dict(zip(SKELETON, err.round(2), strict=True)))
        assert (person.scores > 0.5).all(), person.scores.round(2)


def test_an_absent_marker_scores_low_and_the_others_stay(model):
    gone = ("l_hand", "r_wrist", "neck")
    img, centres, _radii, box = scene(seed=5, absent=gone)
    for b in (None, box):
        person = model(fog(img, 0.8), box=b)[0]
        out = np.array([n in gone for n in SKELETON])
        assert (person.scores[out] < 0.3).all(), person.scores.round(2)
        assert (person.scores[~out] > 0.5).all(), person.scores.round(2)
        assert errors(person, centres)[~out].max() < 1.0


def test_an_empty_pool_has_no_marker(model):
    person = model(pool_frame(np.random.default_rng(1)))[0]
    assert (person.scores < 0.3).all(), person.scores.round(2)


# ---------------------------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------------------------


def test_cli_writes_the_model_and_its_card(tmp_path):
    from app.cli import app

    out = tmp_path / "marker.onnx"
    res = CliRunner().invoke(app, ["model", "marker-pose", "--out", str(out)])
    assert res.exit_code == 0, res.output
    card = tmp_path / "marker.yaml"
    assert out.is_file() and card.is_file()
    assert f"wrote {out} (marker pose model) and {card} (its model card)" in res.output
    assert "format: heatmap" in card.read_text() and "layout: skeleton18" in card.read_text()
    onnx.checker.check_model(onnx.load(str(out)))
    assert load_model(out).layout.name == "skeleton18"


def test_cli_model_still_writes_the_swimmer_mjcf(tmp_path):
    from app.cli import app

    out = tmp_path / "x.xml"
    res = CliRunner().invoke(app, ["model", "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert out.read_text().lstrip().startswith("<mujoco")


@pytest.mark.parametrize(("args", "message"), [
    (["--out", "{tmp}/no/marker.onnx"], "cannot write {tmp}/no/marker.onnx: {tmp}/no: no such "
                                        "folder"),
    (["--out", "{tmp}/marker.xml"], "the model file name ends in .onnx"),
    (["--out", "{tmp}/m.onnx", "--markers", "{tmp}/none.yaml"], "none.yaml: no such config "
                                                                 "file"),
    (["--out", "{tmp}/m.onnx", "--joint-set", "thesis"], "--joint-set: only for the swimmer"),
])
def test_cli_errors_are_one_line_and_write_nothing(tmp_path, capsys, args, message):
    from app.cli import main

    args = [a.format(tmp=tmp_path) for a in args]
    assert main(["model", "marker-pose", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("strokelab: error: ") and message.format(tmp=tmp_path) in err
    assert err.count("\n") == 1
    assert not list(tmp_path.rglob("*.onnx")) and not list(tmp_path.rglob("*.yaml"))
    assert not list(tmp_path.rglob("*.tmp"))


def test_the_default_palette_is_the_shipped_one():
    assert default_palette_path().name == "markers.yaml" and default_palette_path().is_file()


def test_the_water_colour_is_the_render_configs(tmp_path, monkeypatch):
    """One source of truth: the model's fog colour is colors.water of render.yaml."""
    configs = tmp_path / "configs"
    shutil.copytree(sample_configs_dir(), configs)
    render = configs / "render.yaml"
    text = render.read_text()
    assert "  water: [40, 120, 160]" in text
    assert default_water_rgb() == (40.0, 120.0, 160.0)
    render.write_text(text.replace("  water: [40, 120, 160]", "  water: [30, 110, 170]"))
    monkeypatch.setenv("STROKELAB_CONFIGS", str(configs))
    assert default_water_rgb() == (30.0, 110.0, 170.0)


def test_markers_seen_from_above_the_surface_are_found_on_their_reflected_fog_lines(tmp_path,
                                                                                    frame):
    """An underwater marker seen from above carries the surface's reflection of the sky,
    ``(1 - r)(a c + (1 - a) w) + r sky`` (vision/render/optics.py): on a line through
    ``(1 - r) w + r sky``, not through ``w``. With a reflectance of 0.2 (the sample's 0.08 moves
    colours 16 RGB units, inside the match; 0.2 moves them 40) the model given that line finds
    every marker within 1.5 px; the model that knows only the water's line finds none."""
    img, centres, _, box = frame
    r, sky = 0.2, np.array([200.0, 215.0, 230.0])
    w = np.array(default_water_rgb())
    seen = np.clip(np.rint((1 - r) * fog(img, 0.8) + r * sky[::-1]), 0, 255).astype(np.uint8)
    card = tmp_path / "card.yaml"
    card.write_text("layout: skeleton18\n")
    found = {}
    for name, surface in (("reflected", (1 - r) * w + r * sky), ("water only", w)):
        path = tmp_path / f"{name.replace(' ', '_')}.onnx"
        onnx.save(marker_pose_model(load_palette(), surface_rgb=tuple(surface)), str(path))
        (person,) = load_model(path, card)(seen, box)
        found[name] = (person.scores > 0.5, errors(person, centres))
    ok, err = found["reflected"]
    assert ok.all() and err.max() < 1.5, err
    assert not found["water only"][0].any()
