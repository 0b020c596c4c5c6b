"""A differentiable twin of :class:`vision.camera.Camera` on CPU torch (float64), for fitting the
reference's placement to observed keypoints (:mod:`app.analysis.placement`).

The same model as ``Camera.project``: pool point -> (for an ``air`` camera, an underwater point
is replaced by where its ray leaves the water, Snell at z = 0) -> camera frame ``R X + t`` ->
pinhole (kornia ``project_points``) -> OpenCV distortion k1 k2 p1 p2 k3 (kornia
``distort_points``; a fisheye's k1..k4 by kornia's Kannala-Brandt). Points behind the camera are
flagged, as ``Camera.project`` gives them NaN.

The surface crossing solves the same one-dimensional Fermat problem as
``vision.camera.surface_crossing`` (``F(t) = h_a t + h_b k t / sqrt(1 + (1 - k^2) t^2) - D``):
Newton's method without gradients to convergence, then one Newton step with them, whose
derivative at the root is the implicit-function one, ``dt = -F_theta / F_t``: exact gradients
at the cost of one step.
"""

from __future__ import annotations

import torch
from kornia.geometry.calibration import distort_points
from kornia.geometry.camera import distort_points_kannala_brandt
from kornia.geometry.camera.perspective import project_points

from common.errors import StrokelabError
from vision.camera import N_AIR, N_WATER, Camera

DTYPE = torch.float64
_NEWTON_ITERS = 12  # monotone, quadratic: pool geometry converges in 3-6 (vision/camera.py)


class TorchCamera:
    """``camera`` (a :class:`vision.camera.Camera`) as float64 tensors; :meth:`project` is
    differentiable in the points."""

    def __init__(self, camera: Camera, n_water: float = N_WATER):
        self.camera = camera
        self.R = torch.as_tensor(camera.R, dtype=DTYPE)
        self.t = torch.as_tensor(camera.tvec, dtype=DTYPE)
        self.K = torch.as_tensor(camera.K, dtype=DTYPE)
        self.dist = torch.as_tensor(camera.dist, dtype=DTYPE)
        self.air = camera.medium == "air"
        self.n_water = float(n_water)
        self.eye = torch.as_tensor(camera.position_m, dtype=DTYPE)
        if self.air and float(self.eye[2]) <= 0:
            raise StrokelabError(f"camera {camera.name!r} is in air but its centre is at "
                                 f"z = {float(self.eye[2]):.3f} m, at or below the water surface")

    def surface_points(self, points_m: torch.Tensor) -> torch.Tensor:
        """[...,3] pool points (m) -> [...,3] where light from each leaves the water toward an
        ``air`` camera (on z = 0) for underwater points; the points themselves otherwise."""
        if not self.air:
            return points_m
        under = points_m[..., 2] < 0
        k = N_AIR / self.n_water  # the eye is on the side of lower index
        c = 1.0 - k * k
        h_a = self.eye[2]
        h_b = torch.where(under, -points_m[..., 2], torch.ones_like(points_m[..., 2]))
        u = points_m[..., :2] - self.eye[:2]
        D = torch.sqrt((u * u).sum(-1) + 1e-30)

        def newton_step(tt, hb, DD):
            q = 1.0 + c * tt * tt
            F = h_a * tt + hb * k * tt / torch.sqrt(q) - DD
            return tt - F / (h_a + hb * k / q**1.5)

        with torch.no_grad():
            g_max = k / c**0.5
            tt = torch.clamp((D - h_b * g_max) / h_a, min=0.0)
            for _ in range(_NEWTON_ITERS):
                tt = newton_step(tt, h_b, D)
        tt = newton_step(tt.detach(), h_b, D)  # carries the implicit-function gradient
        r = h_a * tt
        xy = self.eye[:2] + (r / D)[..., None] * u
        crossing = torch.cat([xy, torch.zeros_like(xy[..., :1])], -1)
        return torch.where(under[..., None], crossing, points_m)

    def project(self, points_m: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """[...,3] pool points (m, float64) -> (pixels [...,2], in_front [...] bool): the
        pixels ``Camera.project`` gives (to ~1e-9 px), and whether each point is in front of the
        camera (``Camera.project`` gives NaN where it is not; here the pixels there are
        finite placeholders, to be masked)."""
        shape = points_m.shape[:-1]
        target = self.surface_points(points_m).reshape(-1, 3)
        cam = target @ self.R.T + self.t
        in_front = cam[:, 2] > 0
        z = torch.where(in_front, cam[:, 2], torch.ones_like(cam[:, 2]))
        cam = torch.cat([cam[:, :2], z[:, None]], -1)
        if self.camera.fisheye:
            xy = cam[:, :2] / cam[:, 2:]
            params = torch.cat([self.K[0, 0:1], self.K[1, 1:2], self.K[0, 2:3], self.K[1, 2:3],
                                self.dist[:4]])
            px = distort_points_kannala_brandt(xy, params)
        else:
            px = distort_points(project_points(cam, self.K), self.K, self.dist)
        return px.reshape(*shape, 2), in_front.reshape(shape)
