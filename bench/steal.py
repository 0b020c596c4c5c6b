"""How much CPU time the hypervisor took during a benchmark: on a shared virtual machine every
figure slows by about that share, so each bench prints it beside its figures."""

from __future__ import annotations

import numpy as np


class StealMeter:
    """``with StealMeter() as m: ...`` then ``m.fraction``: the share of CPU time stolen by the
    hypervisor meanwhile (/proc/stat's ``steal`` over all its counters), None off Linux."""

    fraction: float | None = None

    @staticmethod
    def _ticks() -> np.ndarray | None:
        try:
            with open("/proc/stat") as f:
                return np.array(f.readline().split()[1:9], dtype=float)
        except OSError:
            return None

    def __enter__(self) -> StealMeter:
        self._start = self._ticks()
        return self

    def __exit__(self, *exc) -> None:
        end = self._ticks()
        if self._start is not None and end is not None:
            d = end - self._start
            self.fraction = float(d[7] / max(d.sum(), 1.0))

    def line(self) -> str:
        if self.fraction is None:
            return "(CPU time taken by the hypervisor: unknown off Linux)"
        return (f"(CPU time taken by the hypervisor during the run: {100 * self.fraction:.0f}%;"
                f" figures from a contended machine are slower)")
