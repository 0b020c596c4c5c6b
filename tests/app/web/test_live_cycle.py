"""A live swim's cycle changed between cycles (``POST /api/simulations/{id}/cycle``): the
swimmer's measured cycle, from its kept trajectory, is the old one before and the new one
after; a cycle outside ``cycle_range_s`` is 422."""

from __future__ import annotations

import time

import numpy as np
import pytest

OLD_S, NEW_S = 1.2, 1.8


def _wait(c, id_, until, timeout_s=120.0) -> dict:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        s = c.get(f"/api/simulations/{id_}").json()
        if until(s):
            return s
        assert s["status"] in ("starting", "running"), s
        time.sleep(0.2)
    raise AssertionError(f"simulation {id_} not there after {timeout_s:g} s: {s}")


def _cycle_starts(traj) -> np.ndarray:
    """[C] times (s) at which the trajectory's cycle index goes up."""
    steps = np.flatnonzero(np.diff(traj.cycle) > 0) + 1
    return np.asarray(traj.t)[steps]


@pytest.mark.slow
def test_the_live_swims_cycle_changes_from_the_next_cycle(make_client, tmp_path):
    from sim.trajectory import Trajectory

    c = make_client()
    sim = c.post("/api/simulations", json={"style": "front_crawl", "camera": "deck",
                                           "cycle_s": OLD_S})
    assert sim.status_code == 201, sim.text
    id_ = sim.json()["id"]
    s = _wait(c, id_, lambda s: s["status"] == "running" and (s["time_s"] or 0) > 2 * OLD_S + 0.2)
    assert s["cycle_s"] == pytest.approx(OLD_S)
    for bad, words in ((0.3, "outside the human range of 0.6-4 s"), ("fast", "give cycle_s"),
                       (None, "give cycle_s")):
        r = c.post(f"/api/simulations/{id_}/cycle", json={"cycle_s": bad})
        assert r.status_code == 422 and words in r.json()["detail"], r.text
    r = c.post(f"/api/simulations/{id_}/cycle", json={"cycle_s": NEW_S})
    assert r.status_code == 200 and r.json()["cycle_asked_s"] == NEW_S, r.text
    asked_at = r.json()["time_s"]
    s = _wait(c, id_, lambda s: s["state"].get("cycle_asked_s") == NEW_S)
    s = _wait(c, id_, lambda s: s["time_s"] > asked_at + OLD_S + 2 * NEW_S + 0.3)
    assert s["cycle_s"] == pytest.approx(NEW_S) and s["state"]["cycle_s"] == NEW_S
    stopped = c.post(f"/api/simulations/{id_}/stop", json={"keep": True}).json()
    assert "swim.npz" in stopped["files"], stopped
    path = tmp_path / "swim.npz"
    path.write_bytes(c.get(f"/api/simulations/{id_}/files/swim.npz").content)
    traj = Trajectory.load(path)
    assert [round(x, 3) for x in traj.metadata["cycle_changes"][0]][1] == NEW_S
    starts = _cycle_starts(traj)
    first_new = starts[starts > asked_at][0]  # the cycle going on when asked ends at the old
    before = np.diff(starts[starts <= first_new])  # cycle: the new one starts after it
    after = np.diff(starts[starts >= first_new])
    assert len(before) >= 2 and len(after) >= 2, (starts, asked_at)
    assert before == pytest.approx(OLD_S, abs=0.02), starts
    assert after == pytest.approx(NEW_S, abs=0.02), starts
