"""End to end in a real browser (Playwright driving Debian's chromium) against a real
``python -m app serve`` process: a coach uploads a short synthetic clip, watches the
progress reach done, sees the faults and the side-by-side playing, and seeks the video to move
the plot's cursor; then swims the reference live through the deck camera, steers it with a
click on the water and changes its cycle; calibrates a camera in the app (a board video, then
pool landmarks clicked on a frame of the footage). The pages' screenshots at tablet and laptop
sizes go to docs/web/."""

from __future__ import annotations

import time

import httpx
import numpy as np
import pytest

from tests.app.web.conftest import BOARD, REPO, Server, landmark_clicks
from tests.app.web.test_flows import click_for

SHOTS = REPO / "docs" / "web"
SIZES = {"tablet": (1024, 768), "laptop": (1440, 900)}


@pytest.fixture(scope="module")
def srv(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("e2e") / "data").start()
    yield s
    s.stop()


def shoot(browser, url: str, name: str, ready: str | None = None, scroll_to: str | None = None):
    """Screenshots of ``url`` at both sizes: docs/web/NAME-tablet.png, NAME-laptop.png."""
    SHOTS.mkdir(parents=True, exist_ok=True)
    for size, (w, h) in SIZES.items():
        page = browser.new_page(viewport={"width": w, "height": h})
        try:
            page.goto(url)
            if ready:
                page.wait_for_selector(ready, timeout=30_000)
            page.wait_for_timeout(1200)
            if scroll_to:
                page.evaluate("(sel) => document.querySelector(sel).scrollIntoView("
                              "{block: 'center'})", scroll_to)
                page.wait_for_timeout(300)
            page.screenshot(path=str(SHOTS / f"{name}-{size}.png"))
        finally:
            page.close()


@pytest.mark.slow
def test_a_coach_uploads_a_clip_and_reads_the_results(browser, srv, clip):
    video, camera = clip
    page = browser.new_page(viewport={"width": 1440, "height": 900})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(srv.url + "/new")
    page.fill("input[name=athlete]", "Mia Example")
    page.select_option("select[name=style]", "front_crawl")
    page.set_input_files("input[name=video]", str(video))
    page.set_input_files("input[name=camera]", str(camera))
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "new-laptop.png"))  # the filled form
    page.click("#start")
    page.wait_for_url("**/analyses/*", timeout=60_000)
    id_ = page.url.rstrip("/").split("/")[-1]
    # progress, pushed by the server (SSE): it moves while the job runs
    page.wait_for_function("document.getElementById('progress') && "
                           "document.getElementById('progress').value > 0.05",
                           timeout=120_000)
    page.screenshot(path=str(SHOTS / "progress-laptop.png"))
    # done: the page reloads into the results
    page.wait_for_selector("#faults", timeout=300_000)
    assert httpx.get(f"{srv.url}/api/analyses/{id_}").json()["status"] == "done"
    rows = page.locator("#faults tbody tr")
    assert rows.count() >= 1
    assert "head" in page.locator("#faults").inner_text().lower()  # the clip's known fault
    # the side-by-side video plays
    page.click("#play")
    page.wait_for_function("!document.getElementById('sbs').paused && "
                           "document.getElementById('sbs').currentTime > 0.3", timeout=20_000)
    page.click("#play")
    # seeking the video moves the plot's cursor to that frame
    page.evaluate("() => { const v = document.getElementById('sbs'); v.pause(); "
                  "v.currentTime = 2.0 + 0.5 / 30; }")
    page.wait_for_function("document.getElementById('plot').dataset.cursorFrame === '60'",
                           timeout=10_000)
    # a fault jumps to its key frame
    jump = page.locator("button.jump").first
    key = jump.get_attribute("data-frame")
    jump.click()
    page.wait_for_function(f"document.getElementById('plot').dataset.cursorFrame === '{key}'",
                           timeout=10_000)
    # frame stepping
    page.click("#fwd")
    page.wait_for_function(f"document.getElementById('plot').dataset.cursorFrame === "
                           f"'{int(key) + 1}'", timeout=10_000)
    # the two videos side by side, synchronised
    page.click("button.tab[data-view=sync]")
    page.evaluate("() => { document.getElementById('obs').currentTime = 1.0; }")
    page.wait_for_function("Math.abs(document.getElementById('ref').currentTime - 1.0) < 0.1",
                           timeout=10_000)
    assert not errors, errors
    page.close()
    shoot(browser, f"{srv.url}/analyses/{id_}", "results", ready="#faults")
    shoot(browser, f"{srv.url}/analyses/{id_}", "results-angles", ready="#faults",
          scroll_to="#plot")
    shoot(browser, srv.url + "/", "home")


@pytest.mark.slow
def test_a_coach_steers_the_live_swimmer_with_a_click(browser, srv):
    page = browser.new_page(viewport={"width": 1440, "height": 900})
    page.goto(srv.url + "/live")
    page.select_option("select[name=style]", "front_crawl")
    page.select_option("select[name=camera]", "deck")
    page.screenshot(path=str(SHOTS / "live-form-laptop.png"))
    page.click("#live-form button[type=submit]")
    page.wait_for_url("**/simulations/*", timeout=30_000)
    sid = page.url.rstrip("/").split("/")[-1]
    page.wait_for_function("document.getElementById('stream').naturalWidth === 960",
                           timeout=90_000)
    api = httpx.Client(base_url=srv.url, timeout=30)

    def state():
        return api.get(f"/api/simulations/{sid}").json()["state"]

    end = time.monotonic() + 60
    while (st := state()).get("t_s", 0) < 4:
        assert time.monotonic() < end
        time.sleep(0.3)
    u, v = click_for(st)  # the water ahead, to the swimmer's left
    page.locator("#stream").scroll_into_view_if_needed()
    box = page.locator("#stream").bounding_box()
    x, y = box["x"] + u * box["width"] / 960, box["y"] + v * box["height"] / 540
    page.mouse.click(x, y)
    page.wait_for_function("!document.getElementById('marker').hidden || "
                           "!document.getElementById('sim-message').hidden", timeout=10_000)
    assert page.locator("#sim-message").is_hidden(), page.locator("#sim-message").inner_text()
    t0, h0 = st["t_s"], st["heading_deg"]
    turned = -999.0
    while (now := state())["t_s"] < t0 + 10:
        turned = max(turned, now["heading_deg"] - h0)
        time.sleep(0.3)
    assert turned >= 5.0, f"the heading turned {turned:.1f} deg toward the click"
    # a new cycle, from the next cycle's start
    page.fill("#cycle-input", "1.6")
    page.click("#cycle-form button[type=submit]")
    page.wait_for_function("document.getElementById('cycle').textContent === '1.60'",
                           timeout=30_000)
    assert state()["cycle_s"] == 1.6
    for size, (w, h) in SIZES.items():
        p = page if size == "laptop" else browser.new_page(viewport={"width": w, "height": h})
        if p is not page:
            p.goto(page.url)
            p.wait_for_function("document.getElementById('stream').naturalWidth === 960",
                                timeout=30_000)
            p.wait_for_timeout(1500)
        p.screenshot(path=str(SHOTS / f"live-{size}.png"))
        if p is not page:
            p.close()
    page.click("#discard")
    page.wait_for_function("document.getElementById('sim-status').textContent === 'stopped'",
                           timeout=30_000)
    page.close()


@pytest.mark.slow
def test_a_coach_drags_a_limb_saves_the_style_and_swims_it(browser, srv):
    page = browser.new_page(viewport={"width": 1440, "height": 900})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(srv.url + "/editor")
    page.wait_for_selector("#joints input", timeout=60_000)
    # the shipped crawl's catch is straight-armed: the coach bends it to a high-elbow catch
    from app.web import editor

    poses = editor.base_data(REPO / "sample_configs" / "styles" / "front_crawl.yaml")["key_poses"]
    catch = next(i for i, p in enumerate(poses) if p["phase"] == "catch")
    page.click(f"#poses button:nth-child({catch + 1})")
    page.wait_for_function("document.getElementById('pose-name').textContent.includes('catch')")
    slider = "#joints input[data-joint=l_elbow_flexion]"
    before = float(page.locator(slider).input_value())
    # drag the left wrist's handle to where it is with the elbow bent 90 degrees
    bent = httpx.post(srv.url + "/api/editor/preview", json={
        "base": "front_crawl", "pose": catch, "targets": {str(catch): {"l_elbow_flexion": 90}}},
        timeout=30).json()["view"]["points"]["l_wrist"]
    now = httpx.post(srv.url + "/api/editor/preview", json={"base": "front_crawl", "pose": catch},
                     timeout=30).json()["view"]["points"]["l_wrist"]
    to_px = page.evaluate("""([a, b]) => { const c = document.getElementById('pose-canvas');
        const r = c.getBoundingClientRect(); const s = c.height / 2.8;
        const k = r.width / c.width;
        return [a, b].map(([x, z]) => [r.left + (c.width / 2 + x * s) * k,
                                       r.top + (c.height / 2 - z * s) * k]); }""", [now, bent])
    (x0, y0), (x1, y1) = to_px
    page.mouse.move(x0, y0)
    page.mouse.down()
    page.mouse.move((x0 + x1) / 2, (y0 + y1) / 2, steps=5)
    page.mouse.move(x1, y1, steps=5)
    page.mouse.up()
    page.wait_for_function(f"parseFloat(document.querySelector('{slider}').value) > "
                           f"{before + 40}", timeout=20_000)
    assert abs(float(page.locator(slider).input_value()) - 90) <= 5
    shoot_editor = SHOTS / "editor-laptop.png"
    page.screenshot(path=str(shoot_editor))
    page.fill("#save-form input[name=name]", "crawl, high-elbow catch")
    page.fill("#save-form input[name=athlete]", "Mia Example")
    page.click("#save")
    page.wait_for_selector("#saved:not([hidden])", timeout=20_000)
    lib = httpx.get(srv.url + "/api/library/styles", timeout=10).json()
    assert [s["name"] for s in lib] == ["crawl, high-elbow catch"]
    text = httpx.get(f"{srv.url}/api/library/styles/{lib[0]['id']}/file", timeout=10).text
    assert "l_elbow_flexion: 9" in text  # about 90, as dragged
    page.click("#swim-live")
    page.wait_for_url("**/simulations/*", timeout=30_000)
    page.wait_for_function("document.getElementById('stream').naturalWidth === 960",
                           timeout=90_000)
    assert "Crawl, high-elbow catch" in page.locator("h1").inner_text()
    page.click("#discard")
    assert not errors, errors
    page.close()
    tablet = browser.new_page(viewport={"width": 1024, "height": 768})
    tablet.goto(srv.url + "/editor")
    tablet.wait_for_selector("#joints input", timeout=60_000)
    tablet.click(f"#poses button:nth-child({catch + 1})")
    tablet.wait_for_timeout(1000)
    tablet.screenshot(path=str(SHOTS / "editor-tablet.png"))
    tablet.close()


@pytest.mark.slow
def test_a_coach_calibrates_a_camera_by_clicking_pool_landmarks(browser, srv,
                                                                calibration_inputs):
    board_video, frame, truth = calibration_inputs
    page = browser.new_page(viewport={"width": 1440, "height": 900})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(srv.url + "/calibrate")
    page.select_option("select[name=board]", BOARD)
    page.set_input_files("input[name=video]", str(board_video))
    page.fill("input[name=name]", "Poolside")
    page.click("#board-start")
    page.wait_for_url("**/calibrations/*", timeout=60_000)
    cid = page.url.rstrip("/").split("/")[-1]
    page.wait_for_function("document.getElementById('cal-status').textContent === 'done'",
                           timeout=120_000)
    page.set_input_files("input[name=footage]", str(frame))
    page.click("#footage-start")
    page.wait_for_function("!document.getElementById('calib').hidden && "
                           "document.getElementById('frame').naturalWidth === 640",
                           timeout=30_000)
    page.wait_for_function("document.querySelectorAll('#landmark option').length > 100")
    w, h = truth.size

    def click(u: float, v: float) -> None:
        box = page.locator("#frame").bounding_box()
        page.mouse.click(box["x"] + u * box["width"] / w, box["y"] + v * box["height"] / h)

    clicks = landmark_clicks(truth)
    for name, (u, v) in clicks.items():
        page.select_option("#landmark", name)
        click(u, v)
    rows = page.locator("#click-list tbody tr")
    assert rows.count() == len(clicks)
    assert page.locator("#clicks circle").count() == len(clicks)  # the clicks are drawn
    page.select_option("#landmark", "corner_start_left")  # a wrong click, undone
    click(320, 200)
    assert rows.count() == len(clicks) + 1
    page.click("#undo")
    assert rows.count() == len(clicks)
    page.click("#solve")
    page.wait_for_selector("#pose-result b", timeout=30_000)
    assert page.locator("#pose-error").is_hidden(), page.locator("#pose-error").inner_text()
    assert page.locator("#clicks path.reproj").count() == len(clicks)
    page.screenshot(path=str(SHOTS / "calibrate-laptop.png"), full_page=True)
    cal = httpx.get(f"{srv.url}/api/calibrations/{cid}", timeout=10).json()
    pos = np.array(cal["pose"]["camera_position_m"])
    assert np.linalg.norm(pos - truth.position_m) < 0.2, (pos, truth.position_m)
    assert cal["camera"]["name"] == "Poolside"
    cams = httpx.get(f"{srv.url}/api/cameras", timeout=10).json()
    assert cal["camera"]["id"] in [c["id"] for c in cams]
    assert not errors, errors
    page.close()
    tablet = browser.new_page(viewport={"width": 1024, "height": 768})
    tablet.goto(f"{srv.url}/calibrations/{cid}")  # the clicks of the pose are shown again
    tablet.wait_for_function("document.querySelectorAll('#clicks circle').length === "
                             f"{len(clicks)}", timeout=30_000)
    tablet.wait_for_timeout(500)
    tablet.screenshot(path=str(SHOTS / "calibrate-tablet.png"), full_page=True)
    tablet.close()
