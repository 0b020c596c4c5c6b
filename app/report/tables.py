"""The report's tables: ``errors.csv`` (one row per cycle x phase x joint of ``Report.table``)
and the per-phase table of ``report.html`` (``Report.summary``, flagged cells marked)."""

from __future__ import annotations

import csv
import io
import math
from html import escape
from pathlib import Path

from app.report.report import Report, ReportError
from common.files import atomic_write_text

ERRORS_COLUMNS = ("cycle", "phase", "joint", "observed_deg", "reference_deg", "diff_deg",
                  "frames", "confidence", "tolerance_deg", "flagged", "measurable")


def _num(x: float | None, digits: int) -> str:
    if x is None or not math.isfinite(float(x)):
        return ""
    return f"{float(x):.{digits}f}"


def _bool(x: bool | None) -> str:
    return "" if x is None else ("true" if x else "false")


def beyond(diff_deg: float | None, tolerance_deg: float | None) -> bool | None:
    """Whether a difference lies beyond the tolerance (None when either is unknown)."""
    if diff_deg is None or tolerance_deg is None or not math.isfinite(float(diff_deg)):
        return None
    return abs(float(diff_deg)) > float(tolerance_deg)


def errors_csv(report: Report) -> str:
    """errors.csv as text: the header :data:`ERRORS_COLUMNS`, then one row per
    ``report.table`` row in its order. ``cycle`` is the report's 0-based cycle index; angles in
    degrees (2 decimals), ``confidence`` 0..1; ``tolerance_deg`` the angle's; ``flagged`` true
    when ``|diff_deg| > tolerance_deg`` on a measurable angle, empty when it cannot be judged
    (no difference, or an angle this view cannot measure: ``measurable`` false). Empty cells
    for every unknown value."""
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(ERRORS_COLUMNS)
    for r in report.table:
        info = report.angles.get(r.joint)
        tol = info.tolerance_deg if info is not None else None
        measurable = info.measurable if info is not None else None
        flagged = beyond(r.diff_deg, tol) if measurable else None
        w.writerow([r.cycle, r.phase, r.joint, _num(r.observed_deg, 2), _num(r.reference_deg, 2),
                    _num(r.diff_deg, 2), r.frames, _num(r.confidence, 3), _num(tol, 1),
                    _bool(flagged), _bool(measurable)])
    return out.getvalue()


def write_errors_csv(report: Report, path: Path) -> Path:
    """Write errors.csv (:func:`errors_csv`) atomically; returns its path."""
    try:
        return atomic_write_text(Path(path), errors_csv(report))
    except OSError as e:
        raise ReportError(f"cannot write {path}: {e.strerror or e}") from None


def _deg(x: float | None, signed: bool = False) -> str:
    if x is None or not math.isfinite(float(x)):
        return "–"
    v = round(float(x)) + 0  # no "-0"
    text = f"{v:+d}°" if signed and v else f"{v:d}°"
    return text.replace("-", "−")


def summary_table_html(report: Report, labels: dict[str, str]) -> str:
    """The per-phase table: a row per angle, a column per phase; each cell the mean difference
    from the reference (observed - reference), the observed and reference means, and in how many
    cycles it was beyond the tolerance. A cell that is a ranked fault is marked (bold, a
    border, "!"), one beyond the tolerance in some cycles lightly; an angle this view cannot
    measure is one row saying so."""
    cells = {(s.joint, s.phase): s for s in report.summary}
    faults = {(f.joint, f.phase): f for f in report.faults}
    h = ['<div class="table-wrap"><table class="phases">',
         '<thead><tr><th scope="col">Angle</th>',
         *(f'<th scope="col">{escape(p)}</th>' for p in report.phases),
         "</tr></thead><tbody>"]
    for name, info in report.angles.items():
        label = escape(labels.get(name, name))
        tol = f'<span class="tol">±{info.tolerance_deg:.0f}°</span>'
        if not info.measurable:
            tilt = ("" if info.plane_tilt_deg is None
                    else f" (its plane is {info.plane_tilt_deg:.0f}° from the image plane)")
            h.append(f'<tr class="unmeasurable"><th scope="row">{label} {tol}</th>'
                     f'<td colspan="{max(len(report.phases), 1)}">not measurable from this view'
                     f"{escape(tilt)}</td></tr>")
            continue
        h.append(f'<tr><th scope="row"><a href="#angle-{escape(name)}">{label}</a> {tol}</th>')
        for p in report.phases:
            s = cells.get((name, p))
            if s is None or s.diff_deg is None:
                h.append('<td class="empty">–</td>')
                continue
            fault = (name, p) in faults
            cls = "fault" if fault else ("some" if s.cycles_flagged else "ok")
            mark = '<span class="mark" aria-label="fault">!</span> ' if fault else ""
            h.append(
                f'<td class="{cls}">{mark}<span class="diff">{_deg(s.diff_deg, True)}</span>'
                f'<span class="pair">{_deg(s.observed_mean_deg)} vs {_deg(s.reference_deg)}'
                f'</span><span class="cyc">{s.cycles_flagged}/{s.cycles} cycles</span></td>')
        h.append("</tr>")
    h.append("</tbody></table></div>")
    return "".join(h)
