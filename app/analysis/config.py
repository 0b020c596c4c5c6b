"""``sample_configs/analysis.yaml``: the joint-angle definitions and the fault rule."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from common import configio
from common.configio import Invalid, Strict
from common.paths import sample_configs_dir

Point = str | list[str]  # a keypoint name, or names whose mean is the point
Direction = tuple[Point, Point]  # [tail, head]


class Words(Strict):
    positive: str = Field(min_length=1)
    negative: str = Field(min_length=1)


class AngleDef(Strict):
    """One angle: the signed rotation from ``from_`` to ``to`` (see analysis.yaml)."""

    from_: Literal["water"] | Direction = Field(alias="from")
    to: Direction
    sign: Literal[1, -1]
    body: bool
    offset_deg: float = 0.0
    range_deg: tuple[float, float]
    tolerance_deg: Annotated[float, Field(gt=0, le=180)]
    label: str = Field(min_length=1)
    words: Words
    by_magnitude: bool = False
    arm: Literal["l", "r"] = "l"

    def check(self) -> None:
        lo, hi = self.range_deg
        if abs(hi - lo - 360.0) > 1e-9:
            raise Invalid(("range_deg",), f"a range spans 360 degrees (got {lo:g} to {hi:g})")

    def keypoints(self) -> dict[str, set[str]]:
        """The keypoint names each direction needs: {"from": ..., "to": ...}."""
        dirs = {"to": self.to} if self.from_ == "water" else {"from": self.from_, "to": self.to}
        return {k: {n for p in d for n in ([p] if isinstance(p, str) else p)}
                for k, d in dirs.items()}


class FaultRule(Strict):
    min_cycle_share: Annotated[float, Field(gt=0, le=1)]
    min_cycles: Annotated[int, Field(ge=1)]
    max_plane_tilt_deg: Annotated[float, Field(gt=0, le=90)]


class StyleCheck(Strict):
    """Thresholds of :mod:`app.analysis.stroke_kind` (see analysis.yaml)."""

    together_lag: Annotated[float, Field(ge=0, le=0.5)]
    apart_lag: Annotated[float, Field(ge=0, le=0.5)]

    def check(self) -> None:
        if self.together_lag >= self.apart_lag:
            raise Invalid(("together_lag",), f"must be below apart_lag ({self.apart_lag:g})")


class AnalysisConfig(Strict):
    fault: FaultRule
    style_check: StyleCheck
    angles: dict[str, AngleDef] = Field(min_length=1)

    def check(self) -> None:
        try:
            self.style_check.check()
        except Invalid as e:
            raise Invalid(("style_check", *e.loc), e.message) from None
        for name, a in self.angles.items():
            try:
                a.check()
            except Invalid as e:
                raise Invalid(("angles", name, *e.loc), e.message) from None

    def check_names(self, keypoints: tuple[str, ...] | list[str]) -> None:
        """Every keypoint an angle names is one of ``keypoints``."""
        known = set(keypoints)
        for name, a in self.angles.items():
            for field, needs in a.keypoints().items():
                missing = sorted(needs - known)
                if missing:
                    raise Invalid(("angles", name, field), f"unknown keypoint {missing[0]!r}; "
                                                           f"known: {', '.join(keypoints)}")

    @classmethod
    def load(cls, path: Path | None = None) -> AnalysisConfig:
        """Read and validate the file; every keypoint it names is one of the skeleton's."""
        from vision.keypoints import SKELETON

        data, source = configio.read_yaml(path or sample_configs_dir() / "analysis.yaml")
        cfg = configio.validate(cls, data, source)
        try:
            cfg.check_names(SKELETON)
        except Invalid as e:
            raise source.error(e.loc, e.message) from None
        return cfg
