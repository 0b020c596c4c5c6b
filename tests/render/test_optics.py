"""vision.render.optics: cutting triangles at the water surface, and the apparent positions
that make a straight-ray rasteriser show refraction."""

from __future__ import annotations

import numpy as np

from common.paths import sample_configs_dir
from vision.camera import load_camera
from vision.render.motion import box_surface
from vision.render.optics import apparent_points, split_at_surface


def _areas(v, f):
    return 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]),
                                axis=1)


def test_split_at_surface_keeps_the_surface_and_leaves_no_triangle_across():
    v, f, n = box_surface(np.array([0.1, 0.2, 0.3]), 0.08)
    v = v @ np.array([[1, 0, 0], [0, 0.8, -0.6], [0, 0.6, 0.8]]).T + [0, 0, 0.05]  # tilted
    colours = np.random.default_rng(0).uniform(0, 1, (len(v), 3))
    v2, f2, n2, c2 = split_at_surface(v, f, n, colours)
    assert np.isclose(_areas(v2, f2).sum(), _areas(v, f).sum(), rtol=1e-12)  # nothing lost
    z = v2[f2][:, :, 2]
    assert not ((z < -1e-12).any(axis=1) & (z > 1e-12).any(axis=1)).any()
    assert len(f2) > len(f)
    # the winding (outward facing) is kept: each new face's normal agrees with its vertices'
    nf = np.cross(v2[f2[:, 1]] - v2[f2[:, 0]], v2[f2[:, 2]] - v2[f2[:, 0]])
    big = _areas(v2, f2) > 1e-12
    assert (np.einsum("ij,ij->i", nf[big], n2[f2[big, 0]]) > 0).all()
    # attributes interpolate linearly: the new vertices' colours lie between their edge's ends
    assert c2.min() >= colours.min() and c2.max() <= colours.max()
    # the two triangles on an edge compute its crossing point identically (no hairline cracks):
    # new points that agree to 1e-9 m agree to the bit
    new = v2[len(v):]
    _, group = np.unique(np.round(new, 9), axis=0, return_inverse=True)
    for g in np.unique(group):
        same = new[group.ravel() == g]
        assert (same == same[0]).all()
    assert len(np.unique(group)) < len(new)  # shared edges exist, and were checked


def test_apparent_points_project_like_the_refracted_camera():
    cam = load_camera(sample_configs_dir() / "cameras" / "deck.toml")
    rng = np.random.default_rng(1)
    p = np.column_stack([rng.uniform(23, 27, 50), rng.uniform(-10, -7.5, 50),
                         rng.uniform(-1.8, 0.5, 50)])
    a = apparent_points(cam, p)
    straight = cam.project_direct(a)
    np.testing.assert_allclose(straight, cam.project(p), atol=1e-6)
    # along each ray the order of distances is kept: apparent distance = path length
    above = p[:, 2] >= 0
    np.testing.assert_allclose(a[above], p[above])
    d_app = np.linalg.norm(a - cam.position_m, axis=1)
    assert (d_app >= np.linalg.norm(p - cam.position_m, axis=1) - 1e-9).all()


def test_each_renderer_keeps_its_own_multisampling():
    """A renderer's anti-aliasing is its own, whatever another one created since asked for."""
    from vision.render.gl import offscreen_renderer, pyrender

    pr = pyrender()

    def scene():
        s = pr.Scene(bg_color=[0, 0, 0, 1])
        tri = pr.Primitive(
            positions=np.array([[-1, -1, -3], [1, -1, -3], [0, 1.3, -3]], np.float32),
            indices=np.array([[0, 1, 2]], np.uint32),
            material=pr.MetallicRoughnessMaterial(baseColorFactor=[1.0, 1.0, 1.0, 1.0]))
        s.add(pr.Mesh([tri]))
        s.add(pr.IntrinsicsCamera(100, 100, 32, 32), pose=np.eye(4))
        return s

    def levels(samples):
        r = offscreen_renderer(64, 64, raw=True, samples=samples)
        try:
            return set(np.unique(r.render(scene(), flags=pr.RenderFlags.FLAT)[0][:, :, 0]))
        finally:
            r.delete()

    assert levels(0) <= {0, 255}  # no anti-aliased greys
    assert len(levels(4)) > 2  # greys along the edges
    assert levels(0) <= {0, 255}  # the 4 asked for in between did not stay


def test_one_offscreen_renderer_at_a_time():
    import pytest

    from vision.errors import VisionError
    from vision.render.gl import offscreen_renderer

    r = offscreen_renderer(32, 32)
    try:
        with pytest.raises(VisionError, match="an offscreen renderer is already open"):
            offscreen_renderer(32, 32)
    finally:
        r.delete()
    offscreen_renderer(32, 32).delete()  # after closing, a new one opens
