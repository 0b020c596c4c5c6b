"""``strokelab track``: a tiny generated video tracked with a tiny ONNX heatmap model built with
onnx.helper (its heatmaps peak on the brightest part of the crop, so every keypoint follows a
white disc), and bad input (not a video, a truncated video) giving exit code 2, one clear line
and no output file."""

from __future__ import annotations

import json

import cv2
import numpy as np
import onnx
import pytest

from app.pipeline.track import SUMMARY_KEYS
from tests.app.cli_runner import command_runner
from vision.pose.synthetic import brightness_heatmap_model
from vision.track2d import Track2D
from vision.video import write_video

W, H, FPS, N = 160, 120, 25.0, 16


def disc_centre(i: int) -> tuple[float, float]:
    return 40.0 + 5.0 * i, 60.0 + 1.0 * i


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("track")
    frames = []
    for i in range(N):
        img = np.full((H, W, 3), 20, np.uint8)
        cx, cy = disc_centre(i)
        cv2.circle(img, (round(cx * 16), round(cy * 16)), 18 * 16, (255, 255, 255), -1,
                   cv2.LINE_AA, shift=4)
        frames.append(cv2.GaussianBlur(img, (0, 0), 6))
    video = d / "disc.mp4"
    write_video(video, frames, FPS)
    model = d / "tiny_heatmap.onnx"
    onnx.save(brightness_heatmap_model((48, 64), gain=0.6, bias=-1.0, name="tiny_heatmap"),
              model)
    return d, video, model


@pytest.fixture
def cli():
    return command_runner("track")


def test_tracks_the_disc_and_prints_the_summary(files, cli):
    d, video, model = files
    out = d / "tracks.json"
    r = cli(video, "--model", model, "--out", out, "--json")
    assert r.exit_code == 0, r.output
    s = json.loads(r.stdout)
    assert set(s) == set(SUMMARY_KEYS)
    assert s["frames"] == N and s["fps"] == pytest.approx(FPS)
    assert s["gaps_filled"] == 0 and s["swaps_repaired"] == 0
    assert 0.5 < s["mean_score"] <= 1.0 and s["inference_ms_per_frame"] > 0
    tr = Track2D.load(out)
    assert tr.model == "tiny_heatmap" and tr.source == str(video) and tr.camera is None
    np.testing.assert_allclose(tr.t, np.arange(N) / FPS, atol=1e-3)
    seen = np.isfinite(tr.keypoints).all(axis=2)
    assert s["keypoints"] == int(seen.any(axis=0).sum()) >= 12  # COCO-17 has no hands/toes
    centre = np.array([disc_centre(i) for i in range(N)])
    err = np.linalg.norm(tr.keypoints[:, tr.index("l_wrist")] - centre, axis=1)
    assert err.max() < 4.0  # a heatmap cell is ~17 px of this video


def test_human_summary(files, cli):
    d, video, model = files
    out = d / "tracks_h.json"
    r = cli(video, "--model", model, "--out", out)
    assert r.exit_code == 0, r.output
    assert r.stdout.startswith(f"disc.mp4: {N} frames at 25 fps, ") and "wrote" in r.stdout
    assert out.exists()


def test_unreadable_video_exits_2_without_output(files, cli, tmp_path):
    _, video, model = files
    fake = tmp_path / "clip.mp4"
    fake.write_text("this is not a video\n" * 20)
    out = tmp_path / "tracks.json"
    r = cli(fake, "--model", model, "--out", out, "--json")
    assert r.exit_code == 2 and r.stdout == ""
    assert r.stderr.startswith(f"strokelab: error: {fake}: cannot read this file as a video")
    assert len(r.stderr.strip().splitlines()) == 1
    cut = tmp_path / "cut.mp4"
    data = video.read_bytes()
    cut.write_bytes(data[: len(data) // 2])
    r = cli(cut, "--model", model, "--out", out, "--json")
    assert r.exit_code == 2 and "the file is truncated" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clip.mp4", "cut.mp4"]


def test_bad_options_exit_2(files, cli, tmp_path):
    _, video, model = files
    r = cli(video, "--model", tmp_path / "none.onnx", "--out", tmp_path / "t.json")
    assert r.exit_code == 2 and "no such model file" in r.stderr
    r = cli(video, "--model", model, "--out", tmp_path / "t.csv")
    assert r.exit_code == 2 and "the file must end in .json (like tracks.json)" in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_camera_name_goes_in_the_track_and_its_size_must_match(files, cli, tmp_path):
    from vision.camera import look_at, save_cameras

    _, video, model = files
    cams = tmp_path / "cams.toml"
    save_cameras(cams, [look_at("side", (W, H), 60.0, (5.0, -3.0, -0.5), (5.0, 0.0, -0.5)),
                        look_at("hd", (1920, 1080), 60.0, (5.0, 3.0, 1.0), (5.0, 0.0, 0.0))])
    out = tmp_path / "t.json"
    r = cli(video, "--model", model, "--out", out, "--camera", cams, "--camera-name", "side",
            "--json")
    assert r.exit_code == 0, r.output
    assert Track2D.load(out).camera == "side"
    out.unlink()
    r = cli(video, "--model", model, "--out", out, "--camera", cams, "--camera-name", "hd")
    assert r.exit_code == 2 and not out.exists()
    assert (f"camera 'hd' is calibrated for 1920x1080 px but {video} is {W}x{H} px"
            in r.stderr)
