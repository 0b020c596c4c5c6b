"""Zero-lag Butterworth smoothing of 2D keypoint tracks.

The filter of gait and swimming biomechanics (Winter, *Biomechanics and Motor Control of Human
Movement*): a Butterworth low-pass of ``order`` run forward and then backward
(``scipy.signal.sosfiltfilt``), so the phase shifts cancel (no lag, unlike a causal filter such
as the one-euro filter) and the effective order doubles (order 2 -> a 4th-order zero-lag
filter; the -3 dB point of the pair lies a little below ``cutoff_hz``). The ends are padded by
odd reflection, which continues a straight line exactly, so steady motion is kept without bias.
Tracks are analysed after recording, so a non-causal filter costs nothing.

Missing samples (NaN) split a track into runs; each run of at least :data:`MIN_RUN` samples is
filtered on its own, shorter runs are left as they are.
"""

from __future__ import annotations

import numpy as np
from scipy.signal import butter, sosfiltfilt

from vision.errors import VisionError

MIN_RUN = 4


def _runs(valid: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) index ranges of the True runs of a 1-D bool array."""
    edges = np.diff(np.concatenate([[0], valid.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def butterworth(x: np.ndarray, fps: float, cutoff_hz: float, order: int) -> np.ndarray:
    """Zero-lag Butterworth low-pass of ``x`` [T, ...] along axis 0 (time), sampled at ``fps``
    Hz, with NaN gaps. Each run of samples that is finite in every trailing element is filtered
    separately. Returns an array of the same shape; NaN stays NaN."""
    x = np.asarray(x, dtype=float)
    nyquist = fps / 2.0
    if not 0 < cutoff_hz < nyquist:
        raise VisionError(f"smoothing.cutoff_hz = {cutoff_hz:g} Hz must lie between 0 and half "
                          f"the frame rate ({nyquist:g} Hz at {fps:g} fps); lower it in the "
                          f"tracking config")
    sos = butter(order, cutoff_hz / nyquist, output="sos")
    pad_default = 3 * (2 * len(sos) + 1 - min((sos[:, 2] == 0).sum(), (sos[:, 5] == 0).sum()))
    flat = x.reshape(len(x), -1)
    out = flat.copy()
    for j in range(flat.shape[1]):
        col = flat[:, j]
        for a, b in _runs(np.isfinite(col)):
            if b - a < MIN_RUN:
                continue
            out[a:b, j] = sosfiltfilt(sos, col[a:b], padlen=min(pad_default, b - a - 1))
    return out.reshape(x.shape)
