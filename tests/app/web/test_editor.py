"""The key-pose editor's API: a key-pose seen from the side, a drag that stops at the joint's
limit, a value beyond it refused, shares, saving to the library, the saved style used for an
analysis and a live swim."""

from __future__ import annotations

import math

import pytest

from app.web import editor

# the shipped crawl's key-poses: the catch is straight-armed (elbow target 0.5), so bending its
# elbow 90 degrees, a high-elbow catch, moves the wrist far
CRAWL = editor.base_data(editor.Path(editor.__file__).parents[2] / "sample_configs" / "styles" /
                         "front_crawl.yaml")["key_poses"]
N = len(CRAWL)
CATCH = next(i for i, p in enumerate(CRAWL) if p["phase"] == "catch")
assert abs(CRAWL[CATCH]["targets"]["l_elbow_flexion"]) < 30


def test_a_drag_turns_the_joint_toward_the_point_within_its_limits(make_client):
    c = make_client()
    d = c.post("/api/editor/preview", json={"base": "front_crawl", "pose": CATCH}).json()
    assert d["key_poses"][CATCH]["phase"] == "catch" and len(d["shares"]) == N
    assert d["limits"]["l_elbow_flexion"] == [0.0, 150.0]
    wrist = d["view"]["points"]["l_wrist"]
    elbow = d["view"]["points"]["l_elbow"]
    # where the wrist is with the elbow bent 90 degrees: dragged there, the elbow bends 90
    bent = c.post("/api/editor/preview", json={"base": "front_crawl", "pose": CATCH, "targets": {
        str(CATCH): {"l_elbow_flexion": 90}}}).json()["view"]["points"]["l_wrist"]
    assert math.dist(bent, wrist) > 0.2
    r = c.post("/api/editor/drag", json={"base": "front_crawl", "pose": CATCH,
                                         "keypoint": "l_wrist", "to": bent}).json()
    assert r["joint"] == "l_elbow_flexion" and r["degrees"] == pytest.approx(90, abs=3), r
    assert r["targets"] == {str(CATCH): {"l_elbow_flexion": r["degrees"]}}
    assert math.dist(r["view"]["points"]["l_wrist"], bent) < 0.02
    # a point the forearm cannot reach: the joint stops at its limit
    far = c.post("/api/editor/drag", json={"base": "front_crawl", "pose": CATCH,
                                           "keypoint": "l_wrist",
                                           "to": [elbow[0] - 5.0, elbow[1] + 5.0]}).json()
    assert 0.0 <= far["degrees"] <= 150.0
    # a value beyond the limit, as a slider could not send it: refused, saying which
    bad = c.post("/api/editor/preview", json={"base": "front_crawl", "pose": CATCH,
                                              "targets": {str(CATCH): {"l_elbow_flexion": 200}}})
    assert bad.status_code == 422
    assert "outside the limits of l_elbow_flexion [0, 150]" in bad.json()["detail"]
    r = c.post("/api/editor/drag", json={"base": "front_crawl", "pose": CATCH,
                                         "keypoint": "r_wrist", "to": [0, 0]})
    assert r.status_code == 422 and "drag the left ones" in r.json()["detail"]


def test_shares_are_made_to_fill_the_cycle():
    data = editor.base_data(editor.Path(editor.__file__).parents[2] / "sample_configs" /
                            "styles" / "front_crawl.yaml")
    assert len(data["key_poses"]) == N
    out = editor.apply(data, None, [2] + [1] * (N - 2) + [0.5])  # N + 0.5 in all
    shares = [p["share"] for p in out["key_poses"]]
    assert sum(shares) == pytest.approx(1.0, abs=1e-6)
    assert shares[0] == pytest.approx(2 / (N + 0.5), abs=1e-3)
    assert shares[-1] == pytest.approx(0.5 / (N + 0.5), abs=1e-3)
    style = editor.check(out)
    assert style.shares[0] == pytest.approx(2 / (N + 0.5), abs=1e-3)


def test_a_saved_style_is_in_the_library_and_used_by_analyses_and_live_swims(make_client, clip,
                                                                            tmp_path):
    c = make_client(workers=1)
    r = c.post("/api/library/styles", json={
        "base": "front_crawl", "name": "crawl, high-elbow catch", "athlete": "Mia",
        "targets": {str(CATCH): {"l_elbow_flexion": 60}}, "shares": [2] + [1] * (N - 1)})
    assert r.status_code == 201, r.text
    s = r.json()
    assert s["athlete"] == "Mia" and s["base"] == "front_crawl"
    lib = c.get("/api/library/styles").json()
    assert [x["id"] for x in lib] == [s["id"]]
    text = c.get(f"/api/library/styles/{s['id']}/file").text
    assert "l_elbow_flexion: 60" in text and "share:" in text
    assert c.post("/api/library/styles", json={"base": "front_crawl"}).status_code == 422
    # the reference of an analysis
    video, camera = clip
    a = c.post("/api/analyses", files={"video": ("clip.mp4", video.read_bytes()),
                                       "camera": ("calibration.toml", camera.read_bytes())},
               data={"style": s["id"], "athlete": "Mia"})
    assert a.status_code == 201, a.text
    assert a.json()["style"] == "crawl, high-elbow catch"
    row = c.app.state.web.store.analysis(a.json()["id"])
    assert row["style_path"].endswith(f"{s['id']}.yaml")
    c.delete(f"/api/analyses/{a.json()['id']}")
    # a live swim of it
    sim = c.post("/api/simulations", json={"style": s["id"], "camera": "deck"})
    assert sim.status_code == 201, sim.text
    assert sim.json()["style"] == "crawl, high-elbow catch"
    c.post(f"/api/simulations/{sim.json()['id']}/stop", json={"keep": False})
    assert c.get("/editor").status_code == 200
