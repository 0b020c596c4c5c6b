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


def make_clip(folder: Path, seconds: float = CLIP_SECONDS, elbow_deg: float = 40.0):
    """(video, its camera file): front crawl with the elbows bent ``elbow_deg`` more than the
    reference's in the pull and push, simulated ``seconds``, rendered with the render's
    coloured markers through the sample deck camera at 640x360 (as the demo makes its clip)."""
    from app.pipeline.render import run_render
    from sim import SwimConfig, simulate
    from tests.app.test_analyze import edited_style

    folder.mkdir(parents=True, exist_ok=True)
    style = edited_style(folder, "front_crawl", "l_elbow_flexion", elbow_deg, {"pull", "push"})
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
