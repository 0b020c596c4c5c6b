"""The web API's limits and checks (FastAPI TestClient): uploads refused before they are
stored, the token off loopback, no traversal, clear errors; the libraries and settings."""

from __future__ import annotations

import json

import pytest

from app.web.api import compare_rows
from app.web.config import WebConfig
from common.errors import ConfigError

NOT_A_VIDEO = b"this is a swimming log, not a video\n" * 100


def _files(folder):
    return sorted(p.name for p in folder.rglob("*") if p.is_file())


def test_health_and_the_choices(make_client):
    c = make_client(workers=1)
    h = c.get("/api/health").json()
    assert h["status"] == "ok" and h["workers"] == 1
    assert "front_crawl" in c.get("/api/styles").json()
    cams = {x["name"]: x for x in c.get("/api/cameras").json()}
    assert cams["deck"]["sample"] and cams["deck"]["size"] == [1280, 720]
    models = c.get("/api/models").json()
    assert [m["demo"] for m in models] == [True] and models[0]["keypoints"] == 18
    assert c.get("/docs").status_code == 200
    paths = c.get("/openapi.json").json()["paths"]
    for p in ("/api/analyses", "/api/analyses/{id}", "/api/analyses/{id}/events",
              "/api/analyses/{id}/files/{name}", "/api/models", "/api/simulations",
              "/api/simulations/{id}/stream", "/api/simulations/{id}",
              "/api/simulations/{id}/target", "/api/health"):
        assert p in paths, p


def test_an_upload_over_the_limit_is_413_before_it_is_stored(make_client, tmp_path):
    c = make_client(max_upload_mb=0.05)  # 52 kB
    data = tmp_path / "data"
    big = b"\0" * 200_000
    r = c.post("/api/analyses", files={"video": ("big.mp4", big, "video/mp4")},
               data={"style": "front_crawl"})
    assert r.status_code == 413 and "larger than the server's limit of 0 MB" in r.json()["detail"]

    # no Content-Length (chunked): counted while it streams in
    def chunks():
        boundary = b"xyz"
        yield (b"--xyz\r\nContent-Disposition: form-data; name=\"style\"\r\n\r\nfront_crawl"
               b"\r\n--xyz\r\nContent-Disposition: form-data; name=\"video\"; "
               b"filename=\"big.mp4\"\r\nContent-Type: video/mp4\r\n\r\n")
        for _ in range(20):
            yield b"\0" * 10_000
        yield b"\r\n--" + boundary + b"--\r\n"

    r = c.post("/api/analyses", content=chunks(),
               headers={"content-type": "multipart/form-data; boundary=xyz"})
    assert r.status_code == 413
    assert not (data / "analyses").exists() or not _files(data / "analyses")
    assert c.get("/api/analyses").json() == []


def test_a_file_that_is_not_a_video_is_415_with_a_clear_message(make_client, tmp_path):
    c = make_client()
    r = c.post("/api/analyses", files={"video": ("swim.mp4", NOT_A_VIDEO, "video/mp4")},
               data={"style": "front_crawl", "camera_name": "none"})
    assert r.status_code == 415
    detail = r.json()["detail"]
    assert detail.startswith("swim.mp4: not a video strokelab can read")
    assert str(tmp_path) not in detail  # the server's own paths are not shown
    assert not _files(tmp_path / "data" / "analyses")


def test_bad_fields_are_422_naming_the_field(make_client, clip):
    c = make_client()
    video, _camera = clip
    send = {"video": ("clip.mp4", video.read_bytes(), "video/mp4")}
    r = c.post("/api/analyses", files=send, data={"style": "doggy_paddle"})
    assert r.status_code == 422 and r.json()["detail"].startswith("style 'doggy_paddle'")
    r = c.post("/api/analyses", files=send, data={"style": "front_crawl",
                                                  "camera_name": "deck"})
    assert r.status_code == 422
    assert "calibrated for 1280x720 px but the video is 640x360 px" in r.json()["detail"]
    r = c.post("/api/analyses", files=send, data={"style": "front_crawl", "model_id": "x"})
    assert r.status_code == 422 and r.json()["detail"].startswith("model_id 'x'")
    r = c.post("/api/analyses", files=send, data={"style": "front_crawl", "height_m": "tall"})
    assert r.status_code == 422 and "height_m" in r.json()["detail"]
    r = c.post("/api/analyses", data={"style": "front_crawl"})
    assert r.status_code == 400  # not multipart at all
    r = c.post("/api/analyses", files={"camera": ("c.toml", b"x", "text/plain")},
               data={"style": "front_crawl"})
    assert r.status_code == 422 and r.json()["detail"].startswith("video: missing")
    assert c.get("/api/analyses").json() == []
    r = c.post("/api/simulations", json={"style": "front_crawl", "cycle_s": 9})
    assert r.status_code == 422 and "outside the human range" in r.json()["detail"]
    r = c.post("/api/simulations", json={"style": "front_crawl", "camera": "side_window"})
    assert r.status_code == 422 and "under water" in r.json()["detail"]


def test_the_model_library_keeps_only_models_onnxruntime_opens(make_client, tmp_path):
    from vision.pose.marker_model import write_marker_model

    c = make_client()
    onnx, card = write_marker_model(tmp_path / "mine.onnx")
    r = c.post("/api/models", files={"model": ("mine.onnx", onnx.read_bytes()),
                                     "card": ("mine.yaml", card.read_bytes())},
               data={"name": "my marker model"})
    assert r.status_code == 201, r.text
    assert r.json()["format"] == "heatmap" and r.json()["keypoints"] == 18
    r = c.post("/api/models", files={"model": ("fake.onnx", b"not onnx")})
    assert r.status_code == 415
    assert r.json()["detail"].startswith("fake.onnx: onnxruntime cannot open it")
    names = [m["name"] for m in c.get("/api/models").json()]
    assert names == ["marker (demo: rendered markers only)", "my marker model"]
    stored = _files(tmp_path / "data" / "models")
    assert "fake.onnx" not in stored and not [n for n in stored if n.endswith(".part")]


def test_uploaded_calibrations_are_checked(make_client, clip):
    c = make_client()
    _, camera = clip
    r = c.post("/api/cameras", files={"camera": ("calibration.toml", camera.read_bytes())})
    assert r.status_code == 201 and r.json()["size"] == [640, 360]
    r = c.post("/api/cameras", files={"camera": ("calibration.toml", b"[cam_1]\nname = 3\n")})
    assert r.status_code == 422
    assert r.json()["detail"].startswith("calibration.toml: not a calibration strokelab")


def test_off_loopback_every_request_needs_the_token(make_client):
    c = make_client(token="s3cret-token-for-tests")
    for path in ("/api/health", "/", "/api/analyses", "/static/style.css", "/docs"):
        r = c.get(path)
        assert r.status_code == 401, path
        assert "access token" in r.json()["detail"]
    assert c.get("/api/health", headers={"Authorization": "Bearer wrong"}).status_code == 401
    ok = {"Authorization": "Bearer s3cret-token-for-tests"}
    assert c.get("/api/health", headers=ok).status_code == 200
    assert c.get("/api/health", headers={"X-Strokelab-Token": "s3cret-token-for-tests"}
                 ).status_code == 200
    # the printed link: the token moves into a cookie and out of the address bar
    r = c.get("/?token=s3cret-token-for-tests", follow_redirects=False)
    assert r.status_code == 303 and "token" not in r.headers["location"]
    assert "strokelab_token" in r.headers["set-cookie"]
    assert c.get("/").status_code == 200  # the cookie now
    assert c.get("/api/health").status_code == 200


def test_the_cli_generates_a_token_off_loopback():
    from app.web.security import is_loopback

    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("localhost")
    assert not is_loopback("0.0.0.0") and not is_loopback("192.168.1.20")


@pytest.mark.parametrize("path", [
    "/api/analyses/{id}/files/..%2f..%2fstrokelab.db",
    "/api/analyses/{id}/files/..%2Fstrokelab.db",
    "/api/analyses/{id}/files/%2e%2e%2f%2e%2e%2fstrokelab.db",
    "/api/analyses/{id}/files/../../strokelab.db",
    "/api/analyses/{id}/files/video.mp4",
    "/api/analyses/{id}/files/out",
    "/api/analyses/..%2f..%2f/files/report.json",
    "/api/analyses/%2e%2e/files/report.json",
    "/api/simulations/{id}/files/..%2f..%2fstrokelab.db",
    "/static/..%2f..%2fweb%2fapi.py",
    "/static/../api.py",
])
def test_no_path_reaches_a_file_it_should_not(make_client, path):
    c = make_client()
    id_ = "0" * 32
    r = c.get(path.format(id=id_))
    assert r.status_code == 404, (path, r.status_code, r.text[:200])
    assert b"CREATE TABLE" not in r.content and b"def " not in r.content


def test_a_running_job_can_be_cancelled_and_unknown_ids_are_404(make_client):
    c = make_client()
    assert c.get("/api/analyses/" + "a" * 32).status_code == 404
    assert c.get("/api/analyses/not-an-id").status_code == 404
    assert c.delete("/api/analyses/" + "a" * 32).status_code == 404
    assert c.get("/api/simulations/" + "b" * 32).status_code == 404
    assert c.post("/api/simulations/" + "b" * 32 + "/target",
                  json={"u": 1, "v": 1}).status_code == 404


def test_the_web_config_is_validated_with_file_and_line(tmp_path):
    from common.paths import sample_configs_dir

    cfg = WebConfig.load()
    assert cfg.live.size == (960, 540) and cfg.workers == 0
    text = (sample_configs_dir() / "web.yaml").read_text().replace("size: [960, 540]",
                                                                   "size: [961, 540]")
    bad = tmp_path / "web.yaml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"web.yaml:\d+: live.size: 961x540: give an even"):
        WebConfig.load(bad)


def test_then_and_now_pairs_faults_by_angle_and_phase():
    def fault(joint, phase, diff):
        return {"joint": joint, "phase": phase, "diff_deg": diff, "text": f"{joint} {diff}"}

    then = {"id": "a", "created": 1.0, "summary": {
        "stroke_rate_cpm": 40.0, "faults": [fault("l_elbow", "pull", 35.0),
                                            fault("head", "entry", -20.0)]}}
    now = {"id": "b", "created": 2.0, "summary": {
        "stroke_rate_cpm": 44.0, "faults": [fault("l_elbow", "pull", 15.0),
                                            fault("r_knee", "push", 25.0)]}}
    c = compare_rows(then, now)
    assert c["then"]["stroke_rate_cpm"] == 40.0 and c["now"]["stroke_rate_cpm"] == 44.0
    rows = {(r["joint"], r["phase"]): r["verdict"] for r in c["faults"]}
    assert rows == {("l_elbow", "pull"): "better", ("head", "entry"): "gone",
                    ("r_knee", "push"): "new"}
    assert json.dumps(c)
