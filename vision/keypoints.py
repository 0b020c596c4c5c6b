"""The skeleton vocabulary and the keypoint layouts of pose models, both read from data.

:func:`skeleton` gives the tuple of the 18 strokelab keypoint names of
``sample_configs/skeleton.yaml`` (DESIGN.md), in that order, read on first use (importing this
module reads nothing); ``vision.keypoints.SKELETON`` is the same tuple, looked up through the
module's ``__getattr__``. A :class:`Layout` (``sample_configs/layouts/<name>.yaml``) lists a
model's keypoints in its output order and maps each skeleton name onto them:

- ``l_wrist: left_wrist``: direct, the model's point as it is;
- ``head: [nose, left_eye, ...]``: averaged, the plain mean of the listed points (a neck is the
  midpoint of the shoulders whatever their confidence); its score is the mean of their scores;
- ``l_toe: null``: absent, position NaN and score 0.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import Field

from common import configio
from common.configio import Invalid, Strict
from common.paths import sample_configs_dir
from vision.errors import VisionError


class _SkeletonFile(Strict):
    keypoints: list[str] = Field(min_length=1)

    def check(self) -> None:
        seen: set[str] = set()
        for i, name in enumerate(self.keypoints):
            if name in seen:
                raise Invalid(("keypoints", i), f"{name!r} is listed twice")
            seen.add(name)


@cache
def skeleton() -> tuple[str, ...]:
    """The skeleton keypoint names, in order (``skeleton.yaml`` of the configs folder, read once
    per process)."""
    return tuple(configio.load(_SkeletonFile, sample_configs_dir() / "skeleton.yaml").keypoints)


def __getattr__(name: str) -> Any:
    """``SKELETON``: :func:`skeleton`, read when first asked for, not at import."""
    if name == "SKELETON":
        return skeleton()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class Layout(Strict):
    """A model's keypoints in output order (``keypoints [K]``), ``auxiliary`` trailing points the
    model emits that are not keypoints (dropped), and the map onto :func:`skeleton`.
    ``by_count: false`` keeps a layout from being guessed from a model's keypoint count alone
    (:func:`layout_for_count`): a card must name it."""

    name: str
    keypoints: list[str] = Field(min_length=1)
    auxiliary: int = Field(ge=0)
    skeleton: dict[str, str | list[str] | None]
    by_count: bool = True

    def check(self) -> None:
        if len(set(self.keypoints)) != len(self.keypoints):
            dup = next(k for k in self.keypoints if self.keypoints.count(k) > 1)
            raise Invalid(("keypoints", self.keypoints.index(dup)), f"{dup!r} is listed twice")
        names = skeleton()
        for name, src in self.skeleton.items():
            if name not in names:
                raise Invalid(("skeleton", name), f"{name!r} is not a skeleton name; the names "
                              f"are {', '.join(names)}")
            parts = [src] if isinstance(src, str) else (src or [])
            if isinstance(src, list) and not src:
                raise Invalid(("skeleton", name), "an empty list; write null for an absent point")
            for p in parts:
                if p not in self.keypoints:
                    raise Invalid(("skeleton", name), f"{p!r} is not one of this layout's "
                                  "keypoints")
        missing = [n for n in names if n not in self.skeleton]
        if missing:
            raise Invalid(("skeleton",), f"no entry for {', '.join(missing)} (write null for a "
                          "point the model does not have)")

    @property
    def size(self) -> int:
        """K, the number of named keypoints."""
        return len(self.keypoints)

    def to_skeleton(self, keypoints: np.ndarray, scores: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
        """Model keypoints ``[K(+auxiliary),2]`` px and scores ``[K(+auxiliary)]`` ->
        skeleton keypoints ``[18,2]`` px (NaN where absent) and scores ``[18]`` (0 where absent).
        """
        keypoints = np.asarray(keypoints, dtype=float)
        scores = np.asarray(scores, dtype=float)
        if keypoints.shape[0] not in (self.size, self.size + self.auxiliary):
            raise VisionError(f"layout {self.name!r} has {self.size} keypoints"
                              f"{f' (+{self.auxiliary} auxiliary)' if self.auxiliary else ''}, "
                              f"the model gives {keypoints.shape[0]}; name the right layout in "
                              "the model card")
        idx, weight, absent = _gather(self)
        # Each skeleton point: the mean of its sources, as a weighted sum over m slots (unused
        # slots repeat the first source with weight 0, so one source is copied exactly).
        out = np.einsum("jm,jmc->jc", weight, keypoints[idx])  # [18,2]
        out_scores = (weight * scores[idx]).sum(axis=1)
        out[absent] = np.nan
        out_scores[absent] = 0.0
        return out, out_scores


@cache
def _gather_cached(keypoints: tuple[str, ...], mapping: tuple
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each skeleton point, its source indices in the model's layout ``idx [18,m]``, their
    weights ``weight [18,m]`` (1/n for n sources, 0 for padding) and ``absent [18]`` bool."""
    pos = {k: i for i, k in enumerate(keypoints)}
    src = dict(mapping)
    parts = [[] if src[n] is None else [pos[p] for p in ([src[n]] if isinstance(src[n], str)
                                                          else src[n])] for n in skeleton()]
    m = max(len(p) for p in parts)
    idx = np.array([p + [p[0] if p else 0] * (m - len(p)) for p in parts], dtype=np.intp)
    weight = np.array([[1.0 / len(p)] * len(p) + [0.0] * (m - len(p)) if p else [0.0] * m
                       for p in parts])
    return idx, weight, np.array([not p for p in parts])


def _gather(layout: Layout) -> tuple[np.ndarray, np.ndarray]:
    sk = tuple((k, v if not isinstance(v, list) else tuple(v)) for k, v in layout.skeleton.items())
    return _gather_cached(tuple(layout.keypoints), sk)


def layouts_dir() -> Path:
    return sample_configs_dir() / "layouts"


def load_layout(name_or_path: str | Path) -> Layout:
    """A layout by name (``coco17`` -> ``sample_configs/layouts/coco17.yaml``) or by file path."""
    p = Path(name_or_path)
    if p.suffix not in (".yaml", ".yml"):
        p = layouts_dir() / f"{name_or_path}.yaml"
        if not p.exists():
            known = sorted(f.stem for f in layouts_dir().glob("*.yaml"))
            raise VisionError(f"no keypoint layout {str(name_or_path)!r}; the layouts are "
                              f"{', '.join(known)} (sample_configs/layouts/), or give a file path")
    return configio.load(Layout, p)


def layout_for_count(k: int) -> Layout | None:
    """The shipped layout whose model emits ``k`` points (K or K + auxiliary), if exactly one;
    layouts with ``by_count: false`` (skeleton18) are never guessed this way."""
    found = []
    for f in sorted(layouts_dir().glob("*.yaml")):
        lay = load_layout(f)
        if lay.by_count and k in (lay.size, lay.size + lay.auxiliary):
            found.append(lay)
    return found[0] if len(found) == 1 else None
