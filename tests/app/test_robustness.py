"""Bad input and interruptions as a user meets them: every command checks what it will write
before any work, a failed demo leaves nothing, Ctrl-C and SIGTERM end a render with one line,
exit 130 / 143, no temporary file and no ffmpeg left running."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from common.paths import sample_configs_dir
from tests.app.cli_runner import run_cli

SIDE = sample_configs_dir() / "cameras" / "side_window.toml"


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory):
    from sim.swim import SwimConfig, simulate

    path = tmp_path_factory.mktemp("swim") / "crawl.npz"
    simulate(SwimConfig(style="front_crawl", seconds=6.0)).save(path)
    return path


@pytest.fixture
def read_only_dir(tmp_path):
    """A folder that exists but takes no new file, for root too (a read-only place)."""
    if os.geteuid() != 0:
        tmp_path.chmod(0o555)
        yield tmp_path
        tmp_path.chmod(0o755)
        return
    for place in ("/sys", "/proc/self"):
        try:
            fd, probe = tempfile.mkstemp(dir=place)
        except OSError:
            yield Path(place)
            return
        os.close(fd)
        os.unlink(probe)
    pytest.skip("no read-only folder on this machine")


def test_an_empty_trajectory_file_is_a_bad_file_not_an_interrupt(tmp_path):
    empty = tmp_path / "empty.npz"
    empty.write_bytes(b"")
    r = run_cli("render", empty, "--camera", SIDE, "--out", tmp_path / "v.mp4")
    assert r.exit_code == 2, r.output
    assert r.stderr.startswith(f"strokelab: error: {empty}: not a readable trajectory")
    assert "interrupted" not in r.stderr and not (tmp_path / "v.mp4").exists()


@pytest.mark.parametrize("command", [
    ["simulate", "--style", "front_crawl", "--seconds", "2", "--out", "{ro}/run.npz"],
    ["track", "{video}", "--model", "{model}", "--out", "{ro}/tracks.json"],
    ["render", "{traj}", "--camera", str(SIDE), "--out", "{ro}/v.mp4"],
    ["model", "--out", "{ro}/swimmer.xml"],
    ["calibrate", "pool", "--camera", str(SIDE), "--points", "{tmp}/none.yaml",
     "--out", "{ro}/cam.toml"],
])
def test_an_unwritable_output_fails_before_any_work(command, read_only_dir, tmp_path,
                                                    trajectory):
    args = [a.format(ro=read_only_dir, tmp=tmp_path, traj=trajectory,
                     video=tmp_path / "missing.mp4", model=tmp_path / "missing.onnx")
            for a in command]
    start = time.perf_counter()
    r = run_cli(*args)
    assert r.exit_code == 2, r.output
    out = args[args.index("--out") + 1]
    assert r.stderr.startswith(f"strokelab: error: --out {out}: cannot write in "
                               f"{read_only_dir} ("), r.stderr
    assert r.stderr.count("\n") == 1
    assert time.perf_counter() - start < 5.0  # nothing was simulated, tracked or rendered


@pytest.mark.parametrize(("args", "message"), [
    (["--size", "641x361"], "needs an even width and height; give --size 642x362"),
    (["--size", "wide"], "--size 'wide': give WIDTHxHEIGHT in pixels"),
    (["--size", "10000x10000"], "(memory_budget_mb in render.yaml); choose a smaller size"),
    (["--size", "17000x100"], "OpenGL here draws at most"),
])
def test_demo_checks_its_arguments_before_the_swim_and_leaves_nothing(tmp_path, args, message):
    out = tmp_path / "demo"
    start = time.perf_counter()
    r = run_cli("demo", "--out", out, *args)
    assert r.exit_code == 2 and message in r.stderr, r.output
    assert time.perf_counter() - start < 5.0
    assert not out.exists()


def test_a_demo_that_fails_midway_removes_what_it_wrote(tmp_path, monkeypatch):
    from app.pipeline import demo as demo_mod
    from app.pipeline import render as render_mod
    from common.errors import StrokelabError

    def broken_render(*args, **kwargs):
        raise StrokelabError("the renderer broke")

    monkeypatch.setattr(render_mod, "run_render", broken_render)
    out = tmp_path / "demo"
    with pytest.raises(StrokelabError, match="the renderer broke"):
        demo_mod.run_demo(out, distance_m=4.0, size=(320, 180))
    assert not out.exists()  # the swim it had saved went with the folder it made
    kept = tmp_path / "kept"
    kept.mkdir()
    (kept / "notes.txt").write_text("mine")
    with pytest.raises(StrokelabError):
        demo_mod.run_demo(kept, distance_m=4.0, size=(320, 180))
    assert [p.name for p in kept.iterdir()] == ["notes.txt"]  # the user's folder stays


def test_two_demos_into_one_folder_at_once_are_refused(tmp_path):
    import fcntl

    from app.pipeline.demo import run_demo
    from common.errors import StrokelabError

    out = tmp_path / "demo"
    out.mkdir()
    held = os.open(out, os.O_RDONLY)  # as a running demo holds it
    try:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(StrokelabError, match="another strokelab demo is writing there"):
            run_demo(out, distance_m=4.0, size=(320, 180))
    finally:
        os.close(held)
    assert list(out.iterdir()) == []


def _children(pid: int) -> set[int]:
    """Pids of the live child processes of ``pid`` (from /proc)."""
    kids = set()
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid and fields[0] != "Z":
            kids.add(int(stat.parent.name))
    return kids


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.slow
@pytest.mark.parametrize(("sig", "code", "word"), [(signal.SIGTERM, 143, "terminated"),
                                                   (signal.SIGINT, 130, "interrupted")])
def test_a_signal_during_render_leaves_no_temporary_file_and_no_ffmpeg(
        trajectory, tmp_path, sig, code, word):
    out = tmp_path / "v.mp4"
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    # the swimmer in view at 1280x720 and 60 fps: some 15 s of rendering, so the signal comes
    # in the middle of it
    p = subprocess.Popen([sys.executable, "-m", "app", "render", str(trajectory), "--camera",
                          str(SIDE), "--size", "1280x720", "--fps", "60", "--at-camera",
                          "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                         cwd=tmp_path)
    deadline = time.monotonic() + 120
    ffmpeg: set[int] = set()
    while time.monotonic() < deadline and p.poll() is None:  # until it is writing frames
        ffmpeg = {k for k in _children(p.pid)
                  if "ffmpeg" in Path(f"/proc/{k}/cmdline").read_bytes().decode(errors="ignore")}
        if ffmpeg and list(tmp_path.glob(".v.mp4.*.tmp")):
            break
        time.sleep(0.05)
    assert ffmpeg, "the render never started writing"
    time.sleep(1.0)  # some frames written
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    assert p.returncode == code, err
    assert err.strip().splitlines() == [f"strokelab: {word}"], err
    assert not list(tmp_path.glob("*.tmp")) and not out.exists()
    time.sleep(0.2)
    assert not any(_alive(k) for k in ffmpeg), "ffmpeg is still running"


def test_a_signal_inside_a_c_call_still_ends_with_the_signal_code(monkeypatch, capsys):
    """A signal that lands while ctypes converts an argument comes out as ctypes' own
    ``ArgumentError`` (as it did inside pyrender's glReadPixels); the CLI still exits 130 with
    its one line, not 1 with a traceback."""
    import ctypes

    import app.cli as cli

    class Arg:
        @property
        def _as_parameter_(self):
            os.kill(os.getpid(), signal.SIGINT)  # the handler runs inside the conversion
            time.sleep(0.1)
            return 1

    def command(args, standalone_mode):
        ctypes.CDLL(None).abs(Arg())

    with pytest.raises(ctypes.ArgumentError):  # what the signal turns into, unhandled
        with cli.signals_as_interrupted():
            command([], False)
    monkeypatch.setattr(cli, "app", command)
    assert cli.main([]) == 130
    assert capsys.readouterr().err.strip().splitlines() == ["strokelab: interrupted"]
