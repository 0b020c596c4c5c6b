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


def offscreen_renderer(width: int, height: int):
    """A pyrender OffscreenRenderer of ``width`` x ``height`` px; a clear error without EGL."""
    pr = pyrender()
    try:
        return pr.OffscreenRenderer(int(width), int(height))
    except Exception as e:  # EGL's own errors are untyped and cryptic
        raise VisionError(f"cannot open an offscreen EGL context ({type(e).__name__}: {e}); "
                          f"{EGL_HELP}") from None
