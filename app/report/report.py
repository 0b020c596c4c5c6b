"""The Report (DESIGN.md data contract): what the comparison found, as written to
``report.json`` and read back by the HTML report, the web app and users' scripts.

Versioned by ``FORMAT``; every angle in degrees, every time in seconds from the video's first
frame, frame numbers 0-based in the observed video. A figure that cannot be measured (a stroke
length without a calibrated camera) is None (``null`` in JSON), never NaN. Fields:

- ``inputs``: what was compared, each file with its path and SHA-256: ``video``, ``tracks``,
  ``style``, ``camera`` (with ``calibrated``), ``model``, ``reference`` (with ``simulated``:
  made from the style at the swimmer's own cycle, and the ``cycle_s`` it was made at),
  ``height_m``;
- ``metrics``: ``frames``, ``fps``, ``duration_s``, ``cycles``, ``cycle_event`` (the event
  every cycle starts and ends at, e.g. ``l_sweep_end``: the steadiest of the arm the camera sees
  best, on both sides), ``stroke_rate_cpm`` (mean),
  ``stroke_length_m``, ``speed_mps``, ``speed_cv`` (None uncalibrated), ``kicks_per_cycle``,
  ``symmetry`` (per phase, ``left_pct`` and ``right_pct``: its share of the cycle for each
  arm, cut at that arm's own events; None in butterfly and breaststroke, or when one arm's
  phases were derived from the other's), ``breaths`` (None: not measured, see
  docs/analysis.md);
- ``cycles``: one :class:`CycleRow` per complete cycle;
- ``phases``: the style's phase names in cycle order; ``angles``: per angle, its tolerance and
  whether this view can measure it (:class:`AngleInfo`);
- ``table``: one :class:`PhaseRow` per cycle x phase x angle (errors.csv);
- ``summary``: one :class:`PhaseSummary` per phase x angle, over the cycles;
- ``faults``: ranked :class:`Fault` s, the largest and most consistent first;
- ``warnings``: sentences for the coach (uncalibrated camera, low scores, unmeasurable angles,
  another style that fits far better);
- ``outputs``: the files written beside report.json, by role, as names relative to it.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from common.errors import StrokelabError
from common.files import atomic_write_text, read_text
from common.jsonsafe import json_safe

FORMAT = "strokelab.report/1"


class ReportError(StrokelabError):
    """A file that is not a readable strokelab report."""


@dataclass(frozen=True)
class CycleRow:
    index: int
    start_s: float
    end_s: float
    start_frame: int
    end_frame: int
    rate_cpm: float


@dataclass(frozen=True)
class AngleInfo:
    tolerance_deg: float
    measurable: bool
    plane_tilt_deg: float | None  # median angle between the angle's plane and the image plane
    range_deg: tuple[float, float] = (-180.0, 180.0)  # where it is reported (analysis.yaml)
    arm: str = "l"  # whose phases it is judged in: the left arm's or the right's


@dataclass(frozen=True)
class PhaseRow:
    """One cycle x phase x angle: circular means over the phase's frames."""

    cycle: int
    phase: str
    joint: str
    observed_deg: float | None
    reference_deg: float | None
    diff_deg: float | None  # observed - reference, wrapped to [-180, 180)
    frames: int
    confidence: float  # mean keypoint score of the angle's points over those frames, 0..1


@dataclass(frozen=True)
class PhaseSummary:
    """One phase x angle over the cycles."""

    phase: str
    joint: str
    observed_mean_deg: float | None
    observed_sd_deg: float | None
    reference_deg: float | None
    diff_deg: float | None
    cycles: int  # cycles with a value
    cycles_flagged: int  # of those, beyond the tolerance
    frames: int
    confidence: float
    measurable: bool


@dataclass(frozen=True)
class Fault:
    rank: int
    joint: str
    phase: str
    observed_deg: float
    reference_deg: float
    diff_deg: float
    tolerance_deg: float
    cycles_flagged: int
    cycles: int
    text: str  # the sentence for the coach
    key_frame: int  # the observed frame where it shows best
    key_time_s: float


@dataclass
class Report:
    style: str
    inputs: dict[str, Any]
    metrics: dict[str, Any]
    cycles: list[CycleRow]
    phases: list[str]
    angles: dict[str, AngleInfo]
    table: list[PhaseRow]
    summary: list[PhaseSummary]
    faults: list[Fault]
    warnings: list[str] = field(default_factory=list)
    outputs: dict[str, str] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d = {"format": FORMAT, **d}
        return json_safe(d)

    def save(self, path: Path) -> Path:
        """Write ``report.json`` atomically."""
        try:
            return atomic_write_text(Path(path), json.dumps(self.to_dict(), indent=1,
                                                            allow_nan=False) + "\n")
        except OSError as e:
            raise ReportError(f"cannot write {path}: {e.strerror or e}") from None

    @classmethod
    def from_dict(cls, d: dict[str, Any], where: str = "report") -> Report:
        if d.get("format") != FORMAT:
            raise ReportError(f"{where}: not a {FORMAT} report (format {d.get('format')!r})")
        try:
            return cls(
                style=d["style"], inputs=d["inputs"], metrics=d["metrics"],
                cycles=[CycleRow(**c) for c in d["cycles"]], phases=list(d["phases"]),
                angles={k: AngleInfo(**{**v, "range_deg": tuple(v["range_deg"])})
                        for k, v in d["angles"].items()},
                table=[PhaseRow(**r) for r in d["table"]],
                summary=[PhaseSummary(**r) for r in d["summary"]],
                faults=[Fault(**f) for f in d["faults"]], warnings=list(d["warnings"]),
                outputs=dict(d["outputs"]))
        except (KeyError, TypeError) as e:
            raise ReportError(f"{where}: a {FORMAT} report with a missing or unknown field "
                              f"({e})") from None

    @classmethod
    def load(cls, path: Path) -> Report:
        """Read a ``report.json`` written by :meth:`save`."""
        text = read_text(Path(path), "report file", ReportError)
        try:
            d = json.loads(text)
        except json.JSONDecodeError as e:
            raise ReportError(f"{path}: not JSON ({e})") from None
        return cls.from_dict(d, str(path))

    def fault_dicts(self) -> list[dict[str, Any]]:
        """The ranked faults as the CLI prints them."""
        keys = ("joint", "phase", "observed_deg", "reference_deg", "diff_deg",
                "cycles_flagged", "text")
        return [{k: getattr(f, k) for k in keys} for f in self.faults]

