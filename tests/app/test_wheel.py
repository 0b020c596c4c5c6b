"""strokelab as a user installs it: the wheel built from this checkout, installed into a fresh
venv outside it, run from an empty folder (no checkout on the path, no sample_configs beside
it, PYOPENGL_PLATFORM unset: the package sets up rendering itself)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _run(args, cwd, env, timeout=900):
    r = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert r.returncode == 0, f"{' '.join(map(str, args))}\n{r.stdout}\n{r.stderr}"
    return r.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(the venv's bin folder, an empty working folder, the environment to run in)."""
    root = tmp_path_factory.mktemp("wheel")
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "PYOPENGL_PLATFORM", "VIRTUAL_ENV", "STROKELAB_CONFIGS")}
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", root / "dist", REPO],
         root, env)
    (wheel,) = (root / "dist").glob("strokelab-*.whl")
    _run([sys.executable, "-m", "venv", root / "venv"], root, env)
    bin_dir = root / "venv" / "bin"
    _run([bin_dir / "python", "-m", "pip", "install", "-q", "-c", REPO / "constraints.txt",
          wheel], root, env)
    empty = root / "empty"
    empty.mkdir()
    return bin_dir, empty, env


@pytest.mark.slow
def test_the_wheel_runs_from_an_empty_folder(installed):
    bin_dir, empty, env = installed
    where = _run([bin_dir / "python", "-c", "import app, sim, vision.pose.adapters, "
                  "vision.render, vision.calibration, common.paths as p; "
                  "print(app.__file__); print(p.sample_configs_dir())"], empty, env)
    for line in where.split():
        assert Path(line).is_relative_to(bin_dir.parent), where  # not the checkout
    strokelab = bin_dir / "strokelab"
    assert "simulate" in _run([strokelab, "--help"], empty, env)
    assert _run([strokelab, "--version"], empty, env).strip() == "strokelab 0.1.0"
    f = json.loads(_run([strokelab, "float", "--seconds", "2", "--json"], empty, env))
    assert 0.1 < f["draft_m"] < 1.0 and f["fluid_model"] == "surface"
    out = _run([strokelab, "demo"], empty, env)
    assert "median error" in out and "the known fault comes first" in out, out
    demo = empty / "out" / "demo"
    assert (demo / "front_crawl_deck.mp4").stat().st_size > 10_000
    assert (demo / "front_crawl_deck.tracks.json").is_file()
    assert (demo / "comparison" / "report.html").is_file()
    assert not list(empty.rglob("*.tmp"))
