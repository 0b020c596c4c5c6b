"""Calibrating in the app: a board video rendered by the project's own board renderer gives
the intrinsics (a job, its progress over SSE), pool landmarks projected through a known camera
plus noise give its pose; the camera lands in the library and is used by a live swim. Bad
input is a 4xx saying what to do."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest

from tests.app.web.conftest import BOARD, CLICKED, POOL, landmark_clicks


def _points(clicks: dict) -> list[dict]:
    return [{"landmark": n, "pixel": list(px)} for n, px in clicks.items()]


def _upload_board(c, video, board=BOARD, **fields):
    with open(video, "rb") as f:
        return c.post("/api/calibrations", files={"video": ("board.mp4", f, "video/mp4")},
                      data={"board": board, **fields})


def _wait_done(c, id_, timeout_s=120.0) -> dict:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        r = c.get(f"/api/calibrations/{id_}").json()
        if r["status"] in ("done", "failed", "cancelled"):
            return r
        time.sleep(0.3)
    raise AssertionError(f"calibration {id_} still {r['status']} after {timeout_s:g} s")


def test_boards_and_pools_are_listed(make_client):
    c = make_client()
    boards = {b["name"]: b for b in c.get("/api/calibration/boards").json()}
    assert set(boards) == {"checkerboard_10x7", "charuco_7x5"}
    assert boards["checkerboard_10x7"]["type"] == "checkerboard"
    pools = {p["name"]: p for p in c.get("/api/calibration/pools").json()}
    marks = {m["name"]: m["pool_m"] for m in pools[POOL]["landmarks"]}
    assert marks["lane1_line_start"] == [2.0, -8.75, -2.0] and len(marks) > 100
    paths = c.get("/openapi.json").json()["paths"]
    for p in ("/api/calibrations", "/api/calibrations/{id}", "/api/calibrations/{id}/events",
              "/api/calibrations/{id}/footage", "/api/calibrations/{id}/frame.jpg",
              "/api/calibrations/{id}/pose", "/api/calibration/boards",
              "/api/calibration/pools"):
        assert p in paths, p


@pytest.mark.slow
def test_a_board_video_and_clicked_landmarks_make_a_camera_of_the_library(
        make_client, calibration_inputs):
    board_video, frame, truth = calibration_inputs
    c = make_client()
    t0 = time.perf_counter()
    r = _upload_board(c, board_video, name="Poolside")
    assert r.status_code == 201, r.text
    cal = r.json()
    assert cal["status"] == "queued" and cal["name"] == "Poolside"
    # progress over SSE, rising, until the end
    seen = []
    with c.stream("GET", f"/api/calibrations/{cal['id']}/events") as s:
        event = None
        for line in s.iter_lines():
            if line.startswith("event:"):
                event = line.split(":", 1)[1].strip()
            elif line.startswith("data:"):
                seen.append((event, json.loads(line.split(":", 1)[1])))
                if event == "end":
                    break
    progress = [d["progress"] for e, d in seen if e == "progress"]
    assert progress == sorted(progress) and seen[-1][1]["status"] == "done", seen
    cal = c.get(f"/api/calibrations/{cal['id']}").json()
    intr = cal["intrinsics"]
    assert intr["size"] == [640, 360] and intr["rms_px"] < 0.5
    assert intr["fx"] == pytest.approx(truth.K[0, 0], rel=0.01)
    assert intr["fy"] == pytest.approx(truth.K[1, 1], rel=0.01)
    assert intr["cx"] == pytest.approx(truth.K[0, 2], abs=3)
    t_board = time.perf_counter() - t0

    # the pose needs the frame first
    clicks = landmark_clicks(truth)
    r = c.post(f"/api/calibrations/{cal['id']}/pose", json={"pool": POOL,
                                                             "points": _points(clicks)})
    assert r.status_code == 409 and "upload it first" in r.json()["detail"]
    with open(frame, "rb") as f:
        r = c.post(f"/api/calibrations/{cal['id']}/footage",
                   files={"footage": ("poolside.png", f, "image/png")})
    assert r.status_code == 200, r.text
    assert r.json()["frame"]["size"] == [640, 360]
    jpg = c.get(r.json()["frame"]["url"])
    assert jpg.status_code == 200 and jpg.content[:2] == b"\xff\xd8"

    # fewer than 4 landmarks, an unknown one, a pool that is not shipped: 422 saying so
    few = dict(list(clicks.items())[:3])
    r = c.post(f"/api/calibrations/{cal['id']}/pose", json={"pool": POOL, "points": _points(few)})
    assert r.status_code == 422 and "at least 4 landmarks clicked, got 3" in r.json()["detail"]
    bad = _points(clicks)
    bad[0]["landmark"] = "lane1_line_strat"
    r = c.post(f"/api/calibrations/{cal['id']}/pose", json={"pool": POOL, "points": bad})
    assert r.status_code == 422 and "did you mean lane1_line_start" in r.json()["detail"]
    r = c.post(f"/api/calibrations/{cal['id']}/pose", json={"pool": "../x", "points": bad})
    assert r.status_code == 422 and "choose one of long_course_50m" in r.json()["detail"]

    # the clicks: the pose within tolerance of the truth
    t1 = time.perf_counter()
    r = c.post(f"/api/calibrations/{cal['id']}/pose",
               json={"pool": POOL, "points": _points(clicks), "name": "Poolside, lane 1"})
    assert r.status_code == 201, r.text
    pose = r.json()["pose"]
    t_pose = time.perf_counter() - t1
    assert pose["landmarks_used"] == len(CLICKED) and pose["rms_px"] < 1.5, pose
    err_m = np.linalg.norm(np.array(pose["camera_position_m"]) - truth.position_m)
    assert err_m < 0.15, (pose["camera_position_m"], truth.position_m)
    import cv2

    from vision.camera import load_camera

    cam_out = r.json()["camera"]
    assert cam_out["name"] == "Poolside, lane 1" and cam_out["size"] == [640, 360]
    row = c.app.state.web.store.get("cameras", cam_out["id"])
    got = load_camera(row["path"])
    R_err = cv2.Rodrigues(got.R @ truth.R.T)[0]
    assert np.degrees(np.linalg.norm(R_err)) < 0.5, np.degrees(np.linalg.norm(R_err))
    # a pool point reprojects where the truth puts it
    probe = np.array([[3.0, -8.75, 0.0], [6.0, -5.0, -2.0]])
    assert np.abs(got.project(probe) - truth.project(probe)).max() < 2.0
    # ... in the library, for analyses and live swims
    assert cam_out["id"] in [x["id"] for x in c.get("/api/cameras").json()]
    sim = c.post("/api/simulations", json={"style": "front_crawl", "camera": cam_out["id"]})
    assert sim.status_code == 201, sim.text
    c.post(f"/api/simulations/{sim.json()['id']}/stop", json={"keep": False})
    print(f"board calibration {t_board:.1f} s, pose {t_pose * 1000:.0f} ms, "
          f"position off {err_m * 100:.1f} cm")

    # a reprojection error over the limit: 422 with the figure and what to do
    web = c.app.state.web
    web.config = web.config.model_copy(update={"calibration": web.config.calibration
                                               .model_copy(update={"max_pose_rms_px": 0.05})})
    r = c.post(f"/api/calibrations/{cal['id']}/pose",
               json={"pool": POOL, "points": _points(clicks)})
    assert r.status_code == 422, r.text
    d = r.json()["detail"]
    assert "RMS reprojection error of" in d and "over the 0.05 px accepted" in d
    assert "Check that each click is the landmark chosen" in d


def test_a_video_without_the_board_is_422_at_once(make_client, clip, calibration_inputs):
    c = make_client()
    r = _upload_board(c, clip[0])
    assert r.status_code == 422, r.text
    d = r.json()["detail"]
    assert "no checkerboard board found in any frame of board.mp4" in d
    assert "sample_configs/boards/checkerboard_10x7.yaml" in d and "/tmp" not in d
    r = _upload_board(c, calibration_inputs[0], board="charuco_7x5")  # another board chosen
    assert r.status_code == 422 and "no charuco board found" in r.json()["detail"]
    r = _upload_board(c, calibration_inputs[0], board="../../etc/passwd")
    assert r.status_code == 422 and "choose one of" in r.json()["detail"]
    assert c.get("/api/calibrations").json() == []
    assert not any((c.app.state.web.data / "calibrations").glob("*/*"))


@pytest.mark.slow
def test_a_board_calibration_over_the_error_limit_fails_saying_what_to_film(
        make_client, calibration_inputs):
    from app.web.config import WebConfig

    cfg = WebConfig.load()
    cfg = cfg.model_copy(update={"calibration": cfg.calibration.model_copy(
        update={"max_board_rms_px": 0.001})})
    c = make_client(config=cfg)
    r = _upload_board(c, calibration_inputs[0])
    assert r.status_code == 201, r.text
    cal = _wait_done(c, r.json()["id"])
    assert cal["status"] == "failed" and cal["intrinsics"] is None
    assert "the board's reprojection error is 0.0" in cal["error"]
    assert "over the 0.001 px" in cal["error"] and "film the board again" in cal["error"]
    r = c.post(f"/api/calibrations/{cal['id']}/pose", json={"pool": POOL, "points": []})
    assert r.status_code == 409 and "the pose needs them done first" in r.json()["detail"]
    assert c.delete(f"/api/calibrations/{cal['id']}").json()["deleted"]
    assert not (c.app.state.web.data / "calibrations" / cal["id"]).exists()
