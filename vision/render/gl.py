"""pyrender on headless EGL (Mesa's llvmpipe on these machines).

``PYOPENGL_PLATFORM`` must be ``egl`` before PyOpenGL is first imported (the project sets it
here, not the user); pyrender 0.1.45 uses ``np.infty``, gone in numpy 2, aliased here, once,
before pyrender is imported. pyrender pins PyOpenGL 3.1.0, with which EGL works on Mesa.
"""

from __future__ import annotations

import os
from functools import cache

import numpy as np

from vision.errors import VisionError

#: The offscreen renderers open now (ids): one at a time.
_live: set[int] = set()

#: The largest framebuffer side this OpenGL draws (px), once known (:func:`max_size_px`).
_max_size_px: int | None = None

#: OpenGL cameras look down -z with y up; OpenCV's down +z with y down.
_FLIP_YZ = np.diag([1.0, -1.0, -1.0])

EGL_HELP = ("rendering needs EGL with Mesa: install the Debian packages libegl1 libegl-mesa0 "
            "libgl1-mesa-dri (`make setup` does it when run as root)")


@cache
def pyrender():
    """The pyrender module, imported for headless EGL rendering."""
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    if os.environ["PYOPENGL_PLATFORM"] != "egl":
        raise VisionError(f"PYOPENGL_PLATFORM is {os.environ['PYOPENGL_PLATFORM']!r}; strokelab "
                          "renders headless with egl: unset it or set it to egl")
    if not hasattr(np, "infty"):
        np.infty = np.inf  # noqa: NPY201 (pyrender 0.1.45 still says np.infty)
    try:
        import pyrender as module
    except ImportError as e:
        raise VisionError(f"cannot import pyrender ({e}); {EGL_HELP}") from None
    return module


def _use_samples(samples: int) -> None:
    """Make pyrender 0.1.45 allocate ``samples`` per pixel for the framebuffer it sets up next
    (it hard-codes 4 in a module-level call, rebound here)."""
    import pyrender.renderer as prr

    original = getattr(prr, "_strokelab_original_multisample", None)
    if original is None:
        original = prr.glRenderbufferStorageMultisample
        prr._strokelab_original_multisample = original

    def storage(target, _samples, fmt, width, height):
        return original(target, int(samples), fmt, width, height)

    prr.glRenderbufferStorageMultisample = storage


def _query_max_size_px() -> int:
    """The least of GL_MAX_RENDERBUFFER_SIZE and GL_MAX_VIEWPORT_DIMS in the current context."""
    from OpenGL import GL

    viewport = GL.glGetIntegerv(GL.GL_MAX_VIEWPORT_DIMS)
    return int(min(int(GL.glGetIntegerv(GL.GL_MAX_RENDERBUFFER_SIZE)), *map(int, viewport)))


def max_size_px() -> int:
    """The largest width or height (px) this OpenGL can render (the least of
    GL_MAX_RENDERBUFFER_SIZE and GL_MAX_VIEWPORT_DIMS; 16384 on Mesa's llvmpipe). Queried once
    per process, in a 1x1 context opened and closed for it (~0.25 s after pyrender's import),
    or when the first renderer opens."""
    global _max_size_px
    if _max_size_px is None:
        offscreen_renderer(1, 1).delete()
    return int(_max_size_px)


def offscreen_renderer(width: int, height: int, raw: bool = False, samples: int = 4):
    """A pyrender OffscreenRenderer of ``width`` x ``height`` px; a clear error without EGL.

    ``samples``: anti-aliasing samples per pixel (0: none). pyrender hard-codes 4; on llvmpipe
    that costs 2.3x (74 against 32 ms for a 1280x720 pool frame). Each renderer keeps its own:
    the choice is applied whenever it (re)allocates its framebuffer.

    ``raw``: its ``render`` returns the framebuffer as OpenGL leaves it, (colour [h,w,3] uint8
    RGB, depth [h,w] float32 0..1 non-linear), both bottom row first, for a caller that flips
    and linearises them in its own pass (:func:`linear_depth`). pyrender's own read does both
    in numpy, with boolean indexing: 35 ms of a 1280x720 frame on these machines."""
    pr = pyrender()
    if _live:
        raise VisionError("an offscreen renderer is already open in this process; close it "
                          "first (Renderer.close(), or use it in a `with` block): pyrender's "
                          "EGL contexts do not coexist here")
    global _max_size_px
    try:
        r = pr.OffscreenRenderer(int(width), int(height))
    except Exception as e:  # EGL's own errors are untyped and cryptic
        raise VisionError(f"cannot open an offscreen EGL context ({type(e).__name__}: {e}); "
                          f"{EGL_HELP}") from None
    if _max_size_px is None:  # the context is current: the limit costs nothing now
        _max_size_px = _query_max_size_px()
    if max(width, height) > _max_size_px:  # before any framebuffer is allocated
        r.delete()
        raise VisionError(f"cannot render {width}x{height} px: OpenGL here draws at most "
                          f"{_max_size_px} px on a side (GL_MAX_RENDERBUFFER_SIZE, "
                          "GL_MAX_VIEWPORT_DIMS); choose a smaller size")
    _live.add(id(r))
    delete = r.delete

    def delete_and_forget():
        _live.discard(id(r))
        delete()

    r.delete = delete_and_forget
    configure = r._renderer._configure_main_framebuffer

    def configure_with_samples():
        _use_samples(samples)
        return configure()

    r._renderer._configure_main_framebuffer = configure_with_samples
    if raw:
        r._renderer._read_main_framebuffer = _raw_reader(r._renderer)
    return r


def _raw_reader(renderer):
    """pyrender 0.1.45's ``Renderer._read_main_framebuffer`` without its numpy post-processing:
    resolve the multisampled buffer, read depth and colour as they are."""
    from OpenGL import GL

    def read(scene, flags):
        w, h = renderer._main_fb_dims
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, renderer._main_fb_ms)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, renderer._main_fb)
        GL.glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL.GL_COLOR_BUFFER_BIT, GL.GL_LINEAR)
        GL.glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL.GL_DEPTH_BUFFER_BIT, GL.GL_NEAREST)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, renderer._main_fb)
        depth = np.frombuffer(GL.glReadPixels(0, 0, w, h, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT),
                              dtype=np.float32).reshape(h, w)
        color = np.frombuffer(GL.glReadPixels(0, 0, w, h, GL.GL_RGB, GL.GL_UNSIGNED_BYTE),
                              dtype=np.uint8).reshape(h, w, 3)
        return color, depth

    return read


def gl_camera_pose(R: np.ndarray, position_m: np.ndarray) -> np.ndarray:
    """[4,4] the pose (camera -> world) of the GL camera that sees what an OpenCV-convention
    camera with rotation ``R [3,3]`` (world -> camera) at ``position_m [3]`` sees."""
    pose = np.eye(4)
    pose[:3, :3] = np.asarray(R, float).T @ _FLIP_YZ
    pose[:3, 3] = position_m
    return pose


def intrinsics_camera(K: np.ndarray, znear: float, zfar: float):
    """pyrender's ``IntrinsicsCamera`` for OpenCV intrinsics ``K [3,3]`` (px): GL puts pixel
    centres at half-integers, OpenCV at integers, so the principal point moves half a pixel."""
    return pyrender().IntrinsicsCamera(K[0, 0], K[1, 1], K[0, 2] + 0.5, K[1, 2] + 0.5,
                                       znear=znear, zfar=zfar)
