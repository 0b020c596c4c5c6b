"""Breathing (thesis 3.5): the torso's density as a piecewise-linear function of time.

A pattern spans ``strokes_per_pattern`` stroke cycles and holds ``inhales_per_pattern``
breaths, evenly spaced. Time is counted in key-pose states (a cycle of n key-poses has n
states). Each breath starts to inhale ``inhale_offset_states`` after its slot begins, with the
lungs empty (exhaled density), fills them by ``exhale_offset_states`` (inhaled density), then
exhales evenly until the next breath starts to inhale. ``off`` keeps the torso at its configured
density. The presets of Table 4.1 are in ``sample_configs/breathing.yaml``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

from pydantic import Field

from common import configio
from common.configio import Invalid, Strict
from sim.config import sample_configs_dir
from sim.errors import ConfigError

OFF = "off"


class PatternConfig(Strict):
    inhales_per_pattern: Annotated[int, Field(ge=1)]
    strokes_per_pattern: Annotated[int, Field(ge=1)]
    inhale_offset_states: Annotated[float, Field(ge=0)]
    exhale_offset_states: Annotated[float, Field(gt=0)]
    description: str = ""

    def check(self) -> None:
        if self.exhale_offset_states <= self.inhale_offset_states:
            raise Invalid(("exhale_offset_states",),
                          "the lungs must fill after they start to (exhale offset > inhale "
                          "offset)")


class BreathingConfig(Strict):
    patterns: dict[str, PatternConfig]

    def check(self) -> None:
        for name, p in self.patterns.items():
            try:
                p.check()
            except Invalid as e:
                raise Invalid(("patterns", name, *e.loc), e.message) from None


@dataclass(frozen=True)
class Breathing:
    """A pattern bound to a style's cycle: ``density(t_s)`` in kg/m^3."""

    name: str
    pattern: PatternConfig | None  # None: off
    n_poses: int
    pose_duration_s: float
    inhaled_kg_m3: float
    exhaled_kg_m3: float

    def density(self, t_s: float) -> float:
        """Torso density at time ``t_s`` (piecewise linear; constant when off)."""
        p = self.pattern
        if p is None:
            return self.inhaled_kg_m3
        states = t_s / self.pose_duration_s
        slot = p.strokes_per_pattern * self.n_poses / p.inhales_per_pattern  # states per breath
        x = (states - p.inhale_offset_states) % slot  # states since this breath began to inhale
        fill = p.exhale_offset_states - p.inhale_offset_states
        if x <= fill:  # inhaling: exhaled -> inhaled density
            f = x / fill
            return self.exhaled_kg_m3 + f * (self.inhaled_kg_m3 - self.exhaled_kg_m3)
        f = (x - fill) / (slot - fill)  # exhaling until the next breath
        return self.inhaled_kg_m3 + f * (self.exhaled_kg_m3 - self.inhaled_kg_m3)


def breathing_path() -> Path:
    return sample_configs_dir() / "breathing.yaml"


def load_breathing(name_or_path: str | Path, n_poses: int, pose_duration_s: float,
                   inhaled_kg_m3: float, exhaled_kg_m3: float) -> Breathing:
    """A preset of ``breathing.yaml`` by name, ``off``, or a YAML file holding one pattern."""
    if str(name_or_path) == OFF:
        return Breathing(OFF, None, n_poses, pose_duration_s, inhaled_kg_m3, exhaled_kg_m3)
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        pattern = configio.load(PatternConfig, p)
        name = p.stem
    else:
        presets = configio.load(BreathingConfig, breathing_path())
        if str(name_or_path) not in presets.patterns:
            raise ConfigError(f"unknown breathing pattern {str(name_or_path)!r}; available: "
                              f"{OFF}, {', '.join(presets.patterns)}, or a pattern's YAML file")
        pattern = presets.patterns[str(name_or_path)]
        name = str(name_or_path)
    slot = pattern.strokes_per_pattern * n_poses / pattern.inhales_per_pattern
    if pattern.exhale_offset_states - pattern.inhale_offset_states >= slot:
        raise ConfigError(f"breathing {name!r}: the inhale lasts "
                          f"{pattern.exhale_offset_states - pattern.inhale_offset_states} states, "
                          f"as long as a whole breath ({slot:g} states) or longer")
    return Breathing(name, pattern, n_poses, pose_duration_s, inhaled_kg_m3, exhaled_kg_m3)
