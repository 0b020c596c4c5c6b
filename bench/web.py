"""The web app's throughput (``strokelab serve``), measured against a real server process:

1. the live stream: a simulation-only front crawl through the sample deck camera at the
   configured stream size (sample_configs/web.yaml: 960x540), the analysis workers idle; frames
   per second read from ``GET /api/simulations/{id}/stream`` (MJPEG) over ``--stream-seconds``
   after the first frame, and the simulated seconds per wall second (1.0: real time; the live
   process never runs ahead of real time). Target: >= 20 fps.
2. analyses: ``--analyses`` uploads of one 10 s clip (``--clip-seconds``) at the deck camera's
   1280x720 px, 30 fps, with the sample deck camera and the marker demo model: the front crawl
   in a flume (bench/analyze.py's clip: the swimmer stays in the deck camera's view), rendered
   with the markers the demo model finds. All are queued at once on the default workers (one
   per core); analyses finished per minute = count / (last finished - first queued), and each
   one's run time.

Writes ``bench/results/web.json``.

    python bench/web.py [--stream-seconds 20] [--analyses 4] [--clip-seconds 10]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx
from record import write_results

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "bench" / "results" / "web.json"
TARGET_FPS = 20.0


def start_server(data: Path, port: int) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen([sys.executable, "-m", "app", "serve", "--data", str(data),
                             "--port", str(port)], cwd=REPO, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(200):
        try:
            if httpx.get(f"http://127.0.0.1:{port}/api/health", timeout=2).status_code == 200:
                return proc
        except httpx.HTTPError:
            pass
        time.sleep(0.3)
    proc.kill()
    raise SystemExit("strokelab serve did not start")


def stream_fps(api: httpx.Client, url: str, seconds: float) -> dict:
    sim = api.post("/api/simulations", json={"style": "front_crawl", "camera": "deck"}).json()
    sid = sim["id"]
    while api.get(f"/api/simulations/{sid}").json()["status"] == "starting":
        time.sleep(0.2)
    frames, buf, t_first, sim_first = 0, b"", None, None
    with httpx.stream("GET", f"{url}/api/simulations/{sid}/stream", timeout=60) as r:
        for chunk in r.iter_bytes():
            buf += chunk
            while (end := buf.find(b"\xff\xd9")) >= 0:
                buf = buf[end + 2:]
                if t_first is None:
                    t_first = time.perf_counter()
                    sim_first = api.get(f"/api/simulations/{sid}").json()["time_s"]
                else:
                    frames += 1
            if t_first is not None and time.perf_counter() - t_first >= seconds:
                break
    wall = time.perf_counter() - t_first
    sim_t = api.get(f"/api/simulations/{sid}").json()["time_s"]
    api.post(f"/api/simulations/{sid}/stop", json={"keep": False})
    return {"size": sim["size"], "frames": frames, "seconds": round(wall, 2),
            "fps": round(frames / wall, 1),
            "simulated_per_wall_s": round((sim_t - sim_first) / wall, 3)}


def analyses_per_minute(api: httpx.Client, folder: Path, n: int, clip_s: float) -> dict:
    sys.path.insert(0, str(REPO / "bench"))
    from analyze import CAMERA, FPS, SIZE, make_clip

    from app.pipeline.render import run_render

    clip = make_clip(folder, clip_s, 0.05)
    video = folder / "marked.mp4"
    run_render(folder / "flume.npz", CAMERA, video, markers=True, size=SIZE, fps=FPS,
               at_camera=True)
    ids = []
    t0 = time.time()
    for _ in range(n):
        with open(video, "rb") as f:
            r = api.post("/api/analyses", files={"video": ("clip.mp4", f, "video/mp4")},
                         data={"style": "front_crawl", "camera_name": "deck"})
        r.raise_for_status()
        ids.append(r.json()["id"])
    while True:
        rows = [api.get(f"/api/analyses/{i}").json() for i in ids]
        if all(a["status"] in ("done", "failed", "cancelled") for a in rows):
            break
        time.sleep(1)
    failed = [a["error"] for a in rows if a["status"] != "done"]
    last = max(a["finished"] for a in rows)
    return {"clip": {"seconds": clip["duration_s"], "size": list(SIZE), "fps": FPS},
            "queued": n, "done": n - len(failed), "errors": failed,
            "workers": api.get("/api/health").json()["workers"],
            "elapsed_s": round(last - t0, 1),
            "per_minute": round(60.0 * (n - len(failed)) / (last - t0), 2),
            "run_s": [round(a["finished"] - a["started"], 1) for a in rows if a["started"]]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stream-seconds", type=float, default=20.0)
    ap.add_argument("--analyses", type=int, default=4)
    ap.add_argument("--clip-seconds", type=float, default=10.0)
    ap.add_argument("--port", type=int, default=8799)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        proc = start_server(Path(tmp) / "data", args.port)
        url = f"http://127.0.0.1:{args.port}"
        try:
            with httpx.Client(base_url=url, timeout=120) as api:
                stream = stream_fps(api, url, args.stream_seconds)
                stream["load_average_1min"] = round(os.getloadavg()[0], 2)
                print(f"live stream {stream['size'][0]}x{stream['size'][1]}: {stream['fps']} fps "
                      f"(target >= {TARGET_FPS:g}), {stream['simulated_per_wall_s']} simulated "
                      "s per s")
                jobs = analyses_per_minute(api, Path(tmp), args.analyses, args.clip_seconds)
                print(f"analyses of a {jobs['clip']['seconds']:.0f} s clip: {jobs['per_minute']} "
                      f"per minute on {jobs['workers']} workers ({jobs['done']} of "
                      f"{jobs['queued']} in {jobs['elapsed_s']} s)")
        finally:
            proc.terminate()
            proc.wait(30)
    write_results(RESULTS, "python bench/web.py " + " ".join(sys.argv[1:]),
                  load_average_1min_after=round(os.getloadavg()[0], 2), stream=stream,
                  stream_target_fps=TARGET_FPS, stream_ok=stream["fps"] >= TARGET_FPS,
                  analyses=jobs)


if __name__ == "__main__":
    main()
