"""vision.render: rendered frames agree with the cameras' own projection, keypoint by keypoint.

A short front-crawl swim (sim.simulate) is placed in lane 1 and rendered through the sample
cameras: the underwater side window (straight rays) and the deck camera (refraction at the
surface, applied to vertices), at 1280x720. Checked: the truth pixels are the recorded MuJoCo
site positions projected independently (cv2.projectPoints; for the air camera a brute-force
Fermat path), coloured markers found by thresholding sit on the truth, the depth test hides
what lies behind, and bad input is refused clearly."""

from __future__ import annotations

import resource
from dataclasses import replace

import cv2
import numpy as np
import pytest
import yaml
from scipy.optimize import minimize_scalar

from common.paths import sample_configs_dir
from vision.camera import N_WATER, load_camera
from vision.errors import VisionError
from vision.keypoints import SKELETON
from vision.pool import load_pool
from vision.render import Motion, Renderer, check_size, load_render_config
from vision.render.gl import max_size_px
from vision.render.optics import scaled_camera

SIZE = (1280, 720)


class Palette:
    """The marker palette as the renderer reads it (radius_m, pull_m, colors_rgb)."""

    def __init__(self):
        d = yaml.safe_load((sample_configs_dir() / "markers.yaml").read_text())
        self.radius_m, self.pull_m, self.colors_rgb = d["radius_m"], d["pull_m"], d["colors_rgb"]


@pytest.fixture(scope="module")
def swim():
    from sim.swim import SwimConfig, simulate

    tr = simulate(SwimConfig(style="front_crawl", seconds=1.5))
    cfg = load_render_config()
    pool = load_pool(cfg.pool)
    mid = len(tr.t) // 2
    offset = np.array([25.0 - tr.keypoints[mid, 0, 0], pool.lane_centres_y()[cfg.lane], 0.0])
    motion = Motion(tr.t, tr.box_names, tr.box_pos, tr.box_quat, tr.box_half_size,
                    tr.keypoint_names, tr.keypoints, offset)
    return tr, motion, pool, cfg


def _camera(name):
    if name == "side_window_distorted":  # the window camera through a real, barrelled lens
        return replace(_camera("side_window"), dist=np.array([-0.22, 0.06, 0.0008, -0.0005,
                                                              0.0]))
    return load_camera(sample_configs_dir() / "cameras" / f"{name}.toml")


def _fermat_pixel(cam, p):
    """The air camera's pixel of underwater point p by brute force: the surface point that
    minimises the optical path |S - C| + n |P - S| (on the vertical plane through C and P)."""
    c = cam.position_m
    horiz = p[:2] - c[:2]
    length = np.linalg.norm(horiz)
    u = horiz / length

    def path(s):
        q = np.array([*(c[:2] + s * u), 0.0])
        return np.linalg.norm(q - c) + N_WATER * np.linalg.norm(p - q)

    s = minimize_scalar(path, bounds=(0, length), method="bounded",
                        options={"xatol": 1e-12}).x
    q = np.array([*(c[:2] + s * u), 0.0])
    px, _ = cv2.projectPoints(q[None], cam.rvec, cam.tvec, cam.K, cam.dist)
    return px.ravel()


@pytest.mark.parametrize("name", ["side_window", "deck", "side_window_distorted"])
def test_truth_is_the_sites_projected(swim, name):
    tr, motion, pool, cfg = swim
    with Renderer(_camera(name), motion, pool, cfg, size=SIZE) as r:
        cam = r.camera
        idx = [tr.keypoint_names.index(n) for n in SKELETON]
        for i in (len(tr.t) // 3, len(tr.t) // 2):
            t = tr.t[i]
            frame = r.render(t)
            sites = tr.keypoints[i, idx] + motion.offset_m  # recorded MuJoCo site positions
            for k, p in enumerate(sites):
                if cam.medium == "water" or p[2] >= 0:
                    ref, _ = cv2.projectPoints(p[None], cam.rvec, cam.tvec, cam.K, cam.dist)
                    ref = ref.ravel()
                else:
                    ref = _fermat_pixel(cam, p)
                assert np.linalg.norm(frame.keypoints_px[k] - ref) < 0.5, (name, SKELETON[k])
            assert frame.image.shape == (SIZE[1], SIZE[0], 3)
            assert frame.depth_m.shape == (SIZE[1], SIZE[0])


@pytest.mark.parametrize("name", ["side_window", "deck", "side_window_distorted"])
def test_markers_sit_on_the_truth(swim, name):
    """Each visible marker, found by its colour in the frame, is centred on its truth pixel
    within 1.5 px (markers whose disc is cut by another body part or a neighbour are left
    out: their visible part is not centred)."""
    tr, motion, pool, cfg = swim
    pal = Palette()
    t = tr.t[len(tr.t) // 2]
    with Renderer(_camera(name), motion, pool, cfg, size=SIZE, markers=pal) as r:
        frame = r.render(t)
        cam = r.camera
        kp3 = r.keypoints_at(t)
    img = frame.image.astype(int)
    checked = 0
    for k, n in enumerate(SKELETON):
        if not frame.visible[k]:
            continue
        bgr = np.array(pal.colors_rgb[n][::-1])
        # water fades colours toward the water's: compare chromaticity-free, by distance
        # to the palette colour faded by the keypoint's own distance
        mask = np.abs(img - _faded(bgr, cam, kp3[k], cfg)).max(axis=2) < 30
        n_lab, _, stats, cent = cv2.connectedComponentsWithStats(mask.astype(np.uint8))
        u, v = frame.keypoints_px[k]
        near = [j for j in range(1, n_lab) if np.hypot(*(cent[j] - (u, v))) < 20]
        if len(near) != 1:
            continue
        j = near[0]
        f = cam.K[0, 0]
        dist = np.linalg.norm(kp3[k] - cam.position_m)
        full = np.pi * (f * pal.radius_m / max(dist - pal.pull_m, 0.1)) ** 2
        w, h = stats[j, cv2.CC_STAT_WIDTH], stats[j, cv2.CC_STAT_HEIGHT]
        if stats[j, cv2.CC_STAT_AREA] < 0.9 * full or abs(w - h) > max(2, 0.1 * max(w, h)):
            continue  # partly hidden: less than a disc's area, or not round (cut straight)
        centre = cam.position_m + (kp3[k] - cam.position_m) * (1 - pal.pull_m / dist)
        if cam.medium == "water" and centre[2] > -pal.radius_m:
            continue  # cut by the surface: an underwater camera sees nothing above it
        assert np.hypot(*(cent[j] - (u, v))) < 1.5, n
        checked += 1
    assert checked >= 6, checked


def _faded(bgr, cam, p, cfg):
    """The marker colour after the water's fade over the path the keypoint's light travels."""
    water = np.array(cfg.colors.water[::-1])
    if cam.medium == "water":
        path = np.linalg.norm(p - cam.position_m)
        a = np.exp(-path / cfg.water.attenuation_m)
        return a * bgr + (1 - a) * water
    if p[2] >= 0:
        return bgr
    s = cam.refraction_points(p[None])[0]
    a = np.exp(-np.linalg.norm(p - s) / cfg.water.attenuation_m)
    rho = cfg.water.surface_reflectance
    return (1 - rho) * (a * bgr + (1 - a) * water) + rho * np.array(cfg.colors.sky[::-1])


def test_depth_test_hides_keypoints_behind_the_body(swim):
    """From the side window, keypoints above the water are never visible, and every keypoint
    called visible has no surface more than pull_m nearer than itself at its pixel."""
    tr, motion, pool, cfg = swim
    t = tr.t[len(tr.t) // 2]
    with Renderer(_camera("side_window"), motion, pool, cfg, size=SIZE) as r:
        frame = r.render(t)
        kp = r.keypoints_at(t)
        cam = r.camera
    assert not frame.visible[kp[:, 2] >= 0].any()
    z = cam.to_camera(kp)[:, 2]
    for k in np.flatnonzero(frame.visible):
        u, v = np.rint(frame.keypoints_px[k]).astype(int)
        assert frame.depth_m[v, u] > z[k] - 0.25


def test_bad_input_is_refused(swim):
    tr, motion, pool, cfg = swim
    with pytest.raises(VisionError, match=r"motion: box_pos is \(3, 15, 3\), expected"):
        Motion(tr.t, tr.box_names, tr.box_pos[:3], tr.box_quat, tr.box_half_size,
               tr.keypoint_names, tr.keypoints)
    with pytest.raises(VisionError, match="image size must be positive, got 0x720"):
        scaled_camera(_camera("deck"), (0, 720))
    sunk = replace(_camera("deck"), tvec=_camera("side_window").tvec,
                   rvec=_camera("side_window").rvec)
    with pytest.raises(VisionError, match=r"is in air but its centre is at z = -0\.700 m"):
        Renderer(sunk, motion, pool, cfg, size=SIZE)
    few = Motion(tr.t, tr.box_names, tr.box_pos, tr.box_quat, tr.box_half_size,
                 tr.keypoint_names[:-1], tr.keypoints[:, :-1])
    with pytest.raises(VisionError, match="the motion has no keypoints r_toe"):
        Renderer(_camera("deck"), few, pool, cfg, size=SIZE)


def test_sizes_beyond_the_memory_budget_or_the_gl_limit_are_refused_before_allocating(swim):
    """`render --size 10000x10000` allocated 9.6 GB and hung; `--size 17000x100` crashed with a
    GLError. Both are refused before any per-pixel buffer or GL framebuffer exists."""
    _, motion, pool, cfg = swim
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    with pytest.raises(VisionError) as e:
        Renderer(_camera("deck"), motion, pool, cfg, size=(10000, 10000))
    assert str(e.value) == (
        "cannot render 10000x10000 px through camera 'deck': a frame would take about 8.4 GB of "
        "memory (90 bytes per pixel of its 10000x10000 px canvas), over the budget of 4096 MB "
        "(memory_budget_mb in render.yaml); choose a smaller size, at most about 6908x6908 at "
        "this aspect, or raise the budget")
    limit = max_size_px()
    assert limit >= 4096  # GL guarantees far less, every Mesa gives 16384
    with pytest.raises(VisionError) as e:
        Renderer(_camera("deck"), motion, pool, cfg, size=(limit + 616, 100))
    assert str(e.value) == (
        f"cannot render {limit + 616}x100 px through camera 'deck': OpenGL here draws at most "
        f"{limit} px on a side (GL_MAX_RENDERBUFFER_SIZE, GL_MAX_VIEWPORT_DIMS); choose a size "
        f"within {limit // 2 * 2}x{int(100 * limit / (limit + 616)) // 2 * 2}")
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 100_000  # kB
    # the check alone, as the app runs it before simulating: the camera's lens counts
    assert check_size(SIZE, _camera("deck"), cfg) == SIZE
    w, h = limit // 16 * 16, limit // 16 * 9
    with pytest.raises(VisionError, match=rf"cannot render {w}x{h} px through camera "
                                          r"'side_window' \(its lens needs a \d+x\d+ px canvas\): "
                                          rf"OpenGL here draws at most {limit} px on a side"):
        check_size((w, h), _camera("side_window_distorted"),
                   cfg.model_copy(update={"memory_budget_mb": 10**6}))
    small = cfg.model_copy(update={"memory_budget_mb": 64})
    with pytest.raises(VisionError, match=r"cannot render 1280x720 px: a frame would take about "
                                          r"0\.1 GB .* over the budget of 64 MB "):
        check_size(SIZE, cfg=small)
