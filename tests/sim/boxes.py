"""Test bodies: a single free box (Archimedes, terminal velocity, the drag kernels)."""

from __future__ import annotations

import math

from sim.body import Body, Segment


def lone_box(size_m: tuple[float, float, float], density_kg_m3: float,
             drag_coefficient: float = 1.0, name: str = "box") -> Body:
    """A single free box of ``size_m`` (full edges) and ``density_kg_m3``."""
    volume = math.prod(size_m)
    seg = Segment(name=name, parent=None, joint=None, origin_m=(0.0, 0.0, 0.0),
                  center_m=(0.0, 0.0, 0.0), half_size_m=tuple(0.5 * s for s in size_m),
                  mass_kg=density_kg_m3 * volume, density_kg_m3=density_kg_m3,
                  drag_coefficient=drag_coefficient)
    return Body(segments=(seg,))
