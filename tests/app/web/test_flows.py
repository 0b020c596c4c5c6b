"""The web app's flows on real work: analyses of a synthetic clip with a known fault run to
the end on worker processes (progress, events, files, compare, retention, delete), cancel,
a real server killed with a job in flight and started again, and a live swim steered by a
click and kept as a report."""

from __future__ import annotations

import json
import time

import httpx
import numpy as np
import pytest

from tests.app.web.conftest import wait_status


def _upload(c, clip, athlete="Ana", **fields):
    video, camera = clip
    r = c.post("/api/analyses", files={"video": ("clip.mp4", video.read_bytes(), "video/mp4"),
                                       "camera": ("calibration.toml", camera.read_bytes())},
               data={"style": "front_crawl", "athlete": athlete, **fields})
    assert r.status_code == 201, r.text
    return r.json()


@pytest.fixture(scope="module")
def done(tmp_path_factory, clip):
    """A client with two finished analyses of the same athlete (run side by side)."""
    from fastapi.testclient import TestClient

    from app.web.app import create_app

    data = tmp_path_factory.mktemp("web") / "data"
    with TestClient(create_app(data, workers=2)) as c:
        a, b = _upload(c, clip), _upload(c, clip)
        events = []
        with c.stream("GET", f"/api/analyses/{a['id']}/events") as r:
            assert r.headers["content-type"].startswith("text/event-stream")
            for line in r.iter_lines():
                if line.startswith("data:"):
                    events.append(json.loads(line[5:]))
        wait_status(c.get, b["id"], ("done", "failed"))
        yield c, data, events, c.get(f"/api/analyses/{a['id']}").json(), \
            c.get(f"/api/analyses/{b['id']}").json()


@pytest.mark.slow
def test_an_analysis_runs_to_the_end_with_its_progress_as_events(done):
    c, _data, events, a, b = done
    assert a["status"] == "done", a["error"]
    assert b["status"] == "done", b["error"]
    stages = [e["stage"] for e in events]
    progress = [e["progress"] for e in events]
    assert {"track", "placement", "side by side", "report"} <= set(stages), stages
    assert progress == sorted(progress) and progress[-1] == 1.0
    assert events[-1]["status"] == "done"
    faults = a["summary"]["faults"]
    # the clip's known fault is found (how it ranks is the comparison's own test's business:
    # tests/app/test_analyze.py)
    assert any(f["joint"] == "head" for f in faults), faults
    assert set(a["files"]) >= {"report.html", "report.json", "errors.csv", "side_by_side.mp4",
                               "reference.mp4", "overlay.mp4", "video"}
    rep = c.get(f"/api/analyses/{a['id']}/files/report.json").json()
    assert rep["faults"][0]["rank"] == 1
    r = c.get(f"/api/analyses/{a['id']}/files/side_by_side.mp4", headers={"Range": "bytes=0-99"})
    assert r.status_code == 206 and len(r.content) == 100  # browsers seek with ranges
    assert c.get(f"/api/analyses/{a['id']}/files/errors.csv").text.startswith("cycle,")
    series = c.get(f"/api/analyses/{a['id']}/series").json()
    assert len(series["t_s"]) == a["summary"]["frames"] and "r_elbow" in series["angles"]
    page = c.get(f"/analyses/{a['id']}").text
    assert 'id="faults"' in page and "side_by_side.mp4" in page
    assert c.get(f"/athletes/{a['athlete_id']}").status_code == 200


@pytest.mark.slow
def test_two_analyses_of_an_athlete_compare_then_and_now(done):
    c, _, _, a, b = done
    cmp = c.get(f"/api/compare?a={a['id']}&b={b['id']}").json()
    assert cmp["then"]["stroke_rate_cpm"] == pytest.approx(cmp["now"]["stroke_rate_cpm"])
    assert cmp["faults"] and {r["verdict"] for r in cmp["faults"]} == {"same"}  # same clip
    assert "then and now" in c.get(f"/compare?a={a['id']}&b={b['id']}").text


@pytest.mark.slow
def test_retention_removes_the_uploaded_video_but_not_the_report(done):
    c, data, _, a, _ = done
    web = c.app.state.web
    video = data / "analyses" / a["id"]
    assert [p.name for p in video.glob("video.*")]
    removed = web.remove_expired_videos(now=a["finished"] + web.config.retention_days * 86400
                                        + 1)
    assert a["id"] in removed
    assert not list(video.glob("video.*"))
    after = c.get(f"/api/analyses/{a['id']}").json()
    assert "video" not in after["files"] and "report.html" in after["files"]
    assert c.get(f"/api/analyses/{a['id']}/files/video").status_code == 404


@pytest.mark.slow
def test_delete_removes_the_video_and_everything_derived(done):
    c, data, _, _, b = done
    assert (data / "analyses" / b["id"]).is_dir()
    assert c.delete(f"/api/analyses/{b['id']}").json() == {"id": b["id"], "deleted": True}
    assert not (data / "analyses" / b["id"]).exists()
    assert c.get(f"/api/analyses/{b['id']}").status_code == 404
    assert c.get(f"/api/analyses/{b['id']}/files/report.json").status_code == 404


@pytest.mark.slow
def test_cancel_stops_a_running_analysis_and_removes_its_outputs(make_client, clip, tmp_path):
    c = make_client(workers=1)
    a = _upload(c, clip)
    wait_status(c.get, a["id"], ("running",), timeout_s=60)
    end = time.monotonic() + 60
    while c.get(f"/api/analyses/{a['id']}").json()["stage"] in ("starting", "queued") and \
            time.monotonic() < end:
        time.sleep(0.2)
    r = c.post(f"/api/analyses/{a['id']}/cancel")
    assert r.status_code == 200 and r.json()["status"] == "cancelled", r.json()
    assert not (tmp_path / "data" / "analyses" / a["id"] / "out").exists()
    assert c.post(f"/api/analyses/{a['id']}/cancel").status_code == 409
    assert "video" in c.get(f"/api/analyses/{a['id']}").json()["files"]


@pytest.mark.slow
def test_a_job_in_flight_when_the_server_dies_is_failed_on_restart(server, clip):
    srv = server("--workers", "1")
    video, camera = clip
    with open(video, "rb") as v, open(camera, "rb") as k:
        r = httpx.post(srv.url + "/api/analyses", files={"video": ("clip.mp4", v),
                                                         "camera": ("calibration.toml", k)},
                       data={"style": "front_crawl"}, timeout=60)
    assert r.status_code == 201, r.text
    id_ = r.json()["id"]
    wait_status(lambda p: httpx.get(srv.url + p, timeout=10), id_, ("running",), 60)
    srv.kill()
    again = server("--workers", "1", data=srv.data)
    a = httpx.get(f"{again.url}/api/analyses/{id_}", timeout=10).json()
    assert a["status"] == "failed"
    assert a["error"].startswith("the server stopped while this analysis was running")
    # the orphaned worker ends too (it notices its server is gone), removing what it wrote
    out = srv.data / "analyses" / id_ / "out"
    end = time.monotonic() + 30
    while out.exists() and time.monotonic() < end:
        time.sleep(0.2)
    assert not out.exists()
    time.sleep(2)
    assert not out.exists()  # nothing writes there again


def _read_frames(url: str, n: int, timeout_s: float = 90.0) -> list[bytes]:
    """The first ``n`` JPEGs of an MJPEG stream."""
    frames, buf = [], b""
    with httpx.stream("GET", url, timeout=timeout_s) as r:
        assert r.headers["content-type"].startswith("multipart/x-mixed-replace")
        for chunk in r.iter_bytes():
            buf += chunk
            while True:
                start, end = buf.find(b"\xff\xd8"), buf.find(b"\xff\xd9")
                if start < 0 or end < start:
                    break
                frames.append(buf[start:end + 2])
                buf = buf[end + 2:]
            if len(frames) >= n:
                return frames
    return frames


def click_for(state: dict, left_m: float = 3.0, size=(960, 540)):
    """(u, v): a stream pixel of the water ``left_m`` to the left of the swimmer and as far
    ahead of it (4 m at most) as the frame shows (pool frame: it swims toward +x, its left is
    +y), through the deck camera where the latest frame was made."""
    from pathlib import Path

    from app.pipeline.render import video_camera
    from app.web.live import moved
    from tests.app.web.conftest import DECK

    cam = moved(video_camera(Path(DECK), None, size), state["camera_dx_m"])
    x, y = state["pool_position_m"]
    h = np.radians(state["heading_deg"])
    w, hh = size
    for ahead_m in (4.0, 3.0, 2.0, 1.5, 1.0):
        p = np.array([[x + ahead_m * np.cos(h) - left_m * np.sin(h),
                       y + ahead_m * np.sin(h) + left_m * np.cos(h), 0.0]])
        u, v = cam.project(p)[0]
        if 20 <= u <= w - 20 and 20 <= v <= hh - 20:
            return float(u), float(v)
    raise AssertionError(f"no water {left_m} m left of the swimmer in the frame: {state}")


@pytest.mark.slow
def test_a_live_swim_streams_turns_to_a_click_and_is_kept_as_a_report(server):
    srv = server()
    api = httpx.Client(base_url=srv.url, timeout=30)
    s = api.post("/api/simulations", json={"style": "front_crawl", "camera": "deck"}).json()
    end = time.monotonic() + 90
    while api.get(f"/api/simulations/{s['id']}").json()["status"] == "starting":
        assert time.monotonic() < end
        time.sleep(0.3)
    frames = _read_frames(f"{srv.url}/api/simulations/{s['id']}/stream", 3)
    assert len(frames) == 3
    import cv2

    img = cv2.imdecode(np.frombuffer(frames[-1], np.uint8), cv2.IMREAD_COLOR)
    assert img.shape == (540, 960, 3)
    r = api.post(f"/api/simulations/{s['id']}/target", json={"u": -5, "v": 100})
    assert r.status_code == 422 and "outside the 960x540 px stream" in r.json()["detail"]
    r = api.post(f"/api/simulations/{s['id']}/target", json={"u": "left"})
    assert r.status_code == 422
    while api.get(f"/api/simulations/{s['id']}").json()["time_s"] < 4:
        time.sleep(0.3)
    st = api.get(f"/api/simulations/{s['id']}").json()["state"]
    u, v = click_for(st)
    r = api.post(f"/api/simulations/{s['id']}/target", json={"u": u, "v": v})
    assert r.status_code == 200, r.text
    assert r.json()["pool_target_m"][1] > st["pool_position_m"][1] + 2.0  # to its left
    t0, h0 = st["t_s"], st["heading_deg"]
    while (now := api.get(f"/api/simulations/{s['id']}").json()["state"])["t_s"] < t0 + 8:
        time.sleep(0.5)
    assert now["heading_deg"] - h0 >= 5.0, (h0, now["heading_deg"])
    stopped = api.post(f"/api/simulations/{s['id']}/stop", json={"keep": True}).json()
    assert stopped["status"] == "stopped" and "swim.npz" in stopped["files"]
    end = time.monotonic() + 240
    while (rep := api.get(f"/api/simulations/{s['id']}").json()["report"])["status"] in (
            None, "queued", "running"):
        assert time.monotonic() < end, rep
        time.sleep(1)
    assert rep["status"] == "done", rep
    html = api.get(f"/api/simulations/{s['id']}/files/sim_report.html")
    assert html.status_code == 200 and "front" in html.text.lower()
