"""Fixtures of the web app's tests: a short synthetic clip with a known fault, the app over a
fresh data folder (FastAPI's TestClient), and a real ``python -m app serve`` process."""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from common.paths import sample_configs_dir

REPO = Path(__file__).resolve().parents[3]
DECK = sample_configs_dir() / "cameras" / "deck.toml"
CLIP_SECONDS = 6.0
CLIP_SIZE = (640, 360)


def make_clip(folder: Path, seconds: float = CLIP_SECONDS, neck_deg: float = -35.0):
    """(video, its camera file): the shipped front crawl with the head lifted (neck flexion
    ``neck_deg`` from the reference's in every key-pose: a fault the deck camera sees),
    simulated ``seconds``, rendered with the render's coloured markers through the sample deck
    camera at 640x360 (as the demo makes its clip)."""
    from app.pipeline.render import run_render
    from sim import SwimConfig, simulate
    from tests.app.test_analyze import edited_style

    folder.mkdir(parents=True, exist_ok=True)
    style = edited_style(folder, "front_crawl", "neck_flexion", neck_deg)
    swim = simulate(SwimConfig(style=str(style), seconds=seconds))
    swim.save(folder / "swim.npz")
    video = folder / "clip.mp4"
    r = run_render(folder / "swim.npz", DECK, video, markers=True, fps=30.0, size=CLIP_SIZE,
                   at_camera=True)
    return video, Path(r["camera"])


@pytest.fixture(scope="session")
def clip(tmp_path_factory):
    return make_clip(tmp_path_factory.mktemp("clip"))


@pytest.fixture
def make_client(tmp_path):
    """``make_client(**create_app options)``: a TestClient over a fresh data folder, its
    lifespan (job recovery, retention) running; closed after the test."""
    from fastapi.testclient import TestClient

    from app.web.app import create_app

    clients = []

    def make(data: Path | None = None, **kw):
        c = TestClient(create_app(data or tmp_path / "data", **kw))
        c.__enter__()
        clients.append(c)
        return c

    yield make
    for c in clients:
        c.__exit__(None, None, None)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """A real ``python -m app serve`` process of this checkout."""

    def __init__(self, data: Path, *args: str):
        self.data, self.args = data, args
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc = None

    def start(self, timeout_s: float = 60.0) -> Server:
        env = {**os.environ, "PYTHONPATH": str(REPO)}
        self.log = open(self.data.parent / f"serve-{self.port}.log", "ab")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "app", "serve", "--data", str(self.data), "--port",
             str(self.port), *self.args], cwd=REPO, env=env, stdout=self.log,
            stderr=subprocess.STDOUT)
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                raise RuntimeError(f"strokelab serve exited with {self.proc.returncode}: "
                                   + (self.data.parent / f"serve-{self.port}.log").read_text())
            with contextlib.suppress(httpx.HTTPError):
                if httpx.get(self.url + "/api/health", timeout=2).status_code in (200, 401):
                    return self
            time.sleep(0.3)
        raise RuntimeError("strokelab serve did not answer /api/health")

    def kill(self) -> None:
        """SIGKILL: the server stops with no chance to clean up (a crash, a power cut)."""
        self.proc.kill()
        self.proc.wait(10)

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(10)
        self.log.close()


@pytest.fixture
def server(tmp_path):
    """``server(*args)``: a started real server over ``tmp_path/data``; stopped after."""
    started = []

    def start(*args: str, data: Path | None = None):
        s = Server(data or tmp_path / "data", *args).start()
        started.append(s)
        return s

    yield start
    for s in started:
        s.stop()


def wait_status(get, id_: str, statuses, timeout_s: float = 240.0) -> dict:
    """Poll ``get(path) -> response`` until the analysis' status is one of ``statuses``."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        a = get(f"/api/analyses/{id_}").json()
        if a["status"] in statuses:
            return a
        time.sleep(0.5)
    raise AssertionError(f"analysis {id_} still {a['status']} ({a['stage']}) after "
                         f"{timeout_s:g} s")


# --- calibrating in the app ---------------------------------------------------------------

BOARD = "checkerboard_10x7"
POOL = "long_course_50m"
# The landmarks the tests click (all seen by the poolside camera, spread over its image: two
# lane-rope ends at the surface, lane-line ends and T-marks on the bottom, a wall target).
CLICKED = ("rope3_start", "rope4_start", "lane1_line_start", "lane2_t_start_left",
           "lane3_line_start", "lane3_t_start_right", "lane4_line_start", "lane4_target_start")


def poolside_camera():
    """The truth of the calibration tests: the sample deck camera (sample_configs/cameras/
    deck.toml) at the clip's 640x360 px, walked 20 m along the deck to film the start end,
    where the pool's landmarks are (the deck camera's own view of mid-pool has none)."""
    import dataclasses

    from app.web.live import moved
    from vision.camera import load_camera
    from vision.render.optics import scaled_camera

    cam = scaled_camera(load_camera(DECK), CLIP_SIZE)
    return dataclasses.replace(moved(cam, -20.0), name="poolside")


def make_board_video(folder: Path, camera, views: int = 14, seed: int = 3) -> Path:
    """A video of the board :data:`BOARD` through ``camera`` (its intrinsics): ``views`` views
    at known varied poses rendered by the project's own board renderer
    (:func:`vision.render.board.render_board_views`, as ``strokelab render board`` does), each
    held for 2 frames of a 4 fps H.264 MP4."""
    import cv2

    from vision.calibration import load_board
    from vision.render.board import render_board_views
    from vision.video import write_video

    board = load_board(sample_configs_dir() / "boards" / f"{BOARD}.yaml")
    shown = render_board_views(board, camera, views, folder / "board_views", seed=seed)
    frames = [img for v in shown for img in [cv2.imread(str(v.path))] * 2]
    return write_video(folder / "board.mp4", frames, fps=4.0, crf=12)


def make_pool_frame(folder: Path, camera, swim: Path, t_s: float = 2.0) -> Path:
    """A PNG of the pool through ``camera``: the swim ``swim`` (a Trajectory file) rendered
    at ``t_s`` in the render config's pool (:mod:`vision.render`), the footage to click on."""
    import cv2

    from app.pipeline.render import motion_from_trajectory
    from vision.pool import load_pool
    from vision.render import Renderer, load_render_config

    cfg = load_render_config()
    pool = load_pool(cfg.pool)
    motion = motion_from_trajectory(swim, pool, cfg, None)
    with Renderer(camera, motion, pool, cfg) as r:
        image = r.render(float(motion.t[0]) + t_s).image
    path = folder / "poolside.png"
    cv2.imwrite(str(path), image)
    return path


def landmark_clicks(camera, names=CLICKED, noise_px: float = 0.4, seed: int = 5) -> dict:
    """{landmark: (u, v) px}: the pool's landmarks projected through ``camera`` (refracted
    for the underwater ones, as it sees them) plus Gaussian noise of ``noise_px`` px a
    coordinate: a coach's clicks."""
    import numpy as np

    from vision.pool import load_pool

    pool = load_pool(POOL)
    px = camera.project(np.array([pool.landmarks[n] for n in names], float))
    px = px + np.random.default_rng(seed).normal(0.0, noise_px, px.shape)
    w, h = camera.size
    assert np.isfinite(px).all() and (px[:, 0] > 5).all() and (px[:, 0] < w - 5).all() \
        and (px[:, 1] > 5).all() and (px[:, 1] < h - 5).all(), px
    return {n: (float(u), float(v)) for n, (u, v) in zip(names, px, strict=True)}


@pytest.fixture(scope="session")
def calibration_inputs(tmp_path_factory, clip):
    """(board video, pool frame PNG, the truth camera) for the calibration tests."""
    folder = tmp_path_factory.mktemp("calibration")
    cam = poolside_camera()
    return (make_board_video(folder, cam), make_pool_frame(folder, cam, clip[0].parent
                                                           / "swim.npz"), cam)
