"""Sub-pixel peak location in heatmaps ``[K,h,w]`` and 1-D SimCC vectors ``[K,L]``.

Modes:

- ``dark`` (Zhang et al. 2020, "Distribution-Aware Coordinate Representation"): one Newton step
  on the log of the map at the integer maximum, ``offset = -H^-1 g`` with the gradient ``g`` and
  Hessian ``H`` of ``log(map)`` by central differences. Exact for a Gaussian peak, which is what
  these models are trained to emit. (DARK's optional Gaussian modulation of the raw map is not
  applied.) Where the Hessian is not negative definite, or the peak touches the border, the
  integer maximum is kept.
- ``quadratic``: a parabola through the maximum and its two neighbours on each axis,
  ``offset = (l - r) / (2 (l - 2c + r))``.
- ``none``: the integer maximum.

Offsets are clipped to +-0.5 bin (a peak cannot lie nearer another bin's centre).
"""

from __future__ import annotations

import numpy as np

_EPS = 1e-10


def _parabola(left: np.ndarray, c: np.ndarray, right: np.ndarray) -> np.ndarray:
    den = left - 2 * c + right
    with np.errstate(divide="ignore", invalid="ignore"):
        off = np.where(den < 0, 0.5 * (left - right) / den, 0.0)
    return np.clip(np.nan_to_num(off), -0.5, 0.5)


def peaks_1d(v: np.ndarray, mode: str) -> tuple[np.ndarray, np.ndarray]:
    """``v [K,L]`` -> (position ``[K]`` in bins, maximum ``[K]``)."""
    v = np.asarray(v, dtype=float)
    K, L = v.shape
    i = v.argmax(axis=1)
    k = np.arange(K)
    val = v[k, i]
    pos = i.astype(float)
    if mode == "none" or L < 3:
        return pos, val
    inner = (i > 0) & (i < L - 1)
    il, ir = np.clip(i - 1, 0, L - 1), np.clip(i + 1, 0, L - 1)
    trip = [v[k, il], val, v[k, ir]]
    if mode == "dark":
        trip = [np.log(np.maximum(t, _EPS)) for t in trip]
    pos += np.where(inner, _parabola(*trip), 0.0)
    return pos, val


def peaks_2d(hm: np.ndarray, mode: str) -> tuple[np.ndarray, np.ndarray]:
    """``hm [K,h,w]`` -> (positions ``[K,2]`` (x, y) in heatmap px, maxima ``[K]``)."""
    hm = np.asarray(hm, dtype=float)
    K, h, w = hm.shape
    flat = hm.reshape(K, -1).argmax(axis=1)
    y, x = np.divmod(flat, w)
    val = hm[np.arange(K), y, x]
    xy = np.stack([x, y], axis=1).astype(float)
    if mode == "none":
        return xy, val
    inner = (x > 0) & (x < w - 1) & (y > 0) & (y < h - 1)
    xc, yc = np.clip(x, 1, max(w - 2, 1)), np.clip(y, 1, max(h - 2, 1))
    if h < 3 or w < 3:
        return xy, val
    d = np.arange(-1, 2)
    rows, cols = (yc[:, None] + d)[:, :, None], (xc[:, None] + d)[:, None, :]
    p = hm[np.arange(K)[:, None, None], rows, cols]
    if mode == "quadratic":  # p [K,3,3] around each peak
        off = np.stack([_parabola(p[:, 1, 0], p[:, 1, 1], p[:, 1, 2]),
                        _parabola(p[:, 0, 1], p[:, 1, 1], p[:, 2, 1])], axis=1)
    else:
        q = np.log(np.maximum(p, _EPS))
        gx, gy = (q[:, 1, 2] - q[:, 1, 0]) / 2, (q[:, 2, 1] - q[:, 0, 1]) / 2
        dxx = q[:, 1, 2] - 2 * q[:, 1, 1] + q[:, 1, 0]
        dyy = q[:, 2, 1] - 2 * q[:, 1, 1] + q[:, 0, 1]
        dxy = (q[:, 2, 2] - q[:, 2, 0] - q[:, 0, 2] + q[:, 0, 0]) / 4
        det = dxx * dyy - dxy * dxy
        ok = (dxx < 0) & (det > 0)  # negative definite: a true maximum
        safe = np.where(ok, det, 1.0)
        # -H^-1 g with H = [[dxx, dxy], [dxy, dyy]]
        off = np.stack([-(dyy * gx - dxy * gy) / safe, -(dxx * gy - dxy * gx) / safe], axis=1)
        off = np.where(ok[:, None], np.clip(off, -0.5, 0.5), 0.0)
    return xy + np.where(inner[:, None], off, 0.0), val
