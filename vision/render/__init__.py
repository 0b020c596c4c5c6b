"""Rendering: the pool and a simulated swimmer through any Camera, with exact ground truth.

- :mod:`.config`: the render config (``sample_configs/render.yaml``) and the marker palette;
- :mod:`.gl`: pyrender on headless EGL;
- :mod:`.motion`: the swimmer's boxes and keypoints over time (from a Trajectory's arrays);
- :mod:`.scene`: the pool's meshes;
- :mod:`.optics`: what a camera sees of the water: refraction of vertices for air cameras,
  lens distortion after rendering, the water's fade and surface;
- :mod:`.renderer`: frames, depth and keypoint visibility; :func:`check_size`, what a size
  needs (memory, the GL's largest framebuffer), checked before anything is allocated.
"""

from vision.render.config import RenderConfig, load_render_config
from vision.render.motion import Motion
from vision.render.renderer import RenderedFrame, Renderer, check_size

__all__ = ["Motion", "RenderConfig", "RenderedFrame", "Renderer", "check_size",
           "load_render_config"]
