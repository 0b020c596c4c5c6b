"""Per phase and per joint: the observed angles against the reference's, cycle by cycle, and
the faults a coach should hear about.

Every frame of an observed cycle is matched to a reference frame (the phase alignment), so an
angle's difference is taken frame by frame and averaged over the phase (circular means). A
fault is a phase x angle whose difference goes beyond the angle's tolerance, the same way, in
at least ``min_cycle_share`` of the cycles (``sample_configs/analysis.yaml``); faults are
ranked by their size in degrees times that share: the tolerance decides what is a fault, not
its rank. (Ranked by size over the tolerance, a fault's consequences outranked it: the crawl
with elbows bent 40 degrees in the pull also swims 17 degrees flatter and 25 degrees more
flexed at the hips in the push, real changes of its body's attitude, and the trunk's
10-degree tolerance made 17 degrees count for more than the elbow's 32 over 20.) Angles the
view cannot measure are never faults.
"""

from __future__ import annotations

import numpy as np

from app.analysis.angles import circular_mean_deg, circular_std_deg, wrap180
from app.analysis.config import AnalysisConfig, AngleDef
from app.analysis.phases import PhaseCut
from app.report.report import Fault, PhaseRow, PhaseSummary


def _r(x: float) -> float | None:
    return None if not np.isfinite(x) else round(float(x), 2)


def phase_rows(t: np.ndarray, observed: dict[str, np.ndarray],
               reference: dict[str, np.ndarray], confidence: dict[str, np.ndarray],
               cuts: dict[str, PhaseCut], config: AnalysisConfig) -> list[PhaseRow]:
    """One row per cycle x phase x angle. ``t`` [T] the observed times, angles by name [T]
    (degrees; the reference at the matched frames), ``confidence`` by name [T] (0..1),
    ``cuts`` the phase cut of each arm ("l", "r"). Angles in ``config`` order."""
    rows: list[PhaseRow] = []
    labels = {arm: cut.label(t) for arm, cut in cuts.items()}
    for name, a in config.angles.items():
        cut = cuts.get(a.arm, cuts["l"])
        cyc, ph, _ = labels[a.arm if a.arm in cuts else "l"]
        obs, ref, conf = observed[name], reference[name], confidence[name]
        diff = wrap180(obs - ref)
        for c in range(cut.count):
            for k, phase in enumerate(cut.plan.names):
                sel = (cyc == c) & (ph == k)
                ok = sel & np.isfinite(diff)
                n = int(ok.sum())
                rows.append(PhaseRow(
                    cycle=c, phase=phase, joint=name,
                    observed_deg=_r(circular_mean_deg(obs[ok])) if n else None,
                    reference_deg=_r(circular_mean_deg(ref[ok])) if n else None,
                    diff_deg=_r(circular_mean_deg(diff[ok])) if n else None,
                    frames=n, confidence=round(float(np.mean(conf[ok])), 3) if n else 0.0))
    return rows


def summarize(rows: list[PhaseRow], config: AnalysisConfig,
              measurable: dict[str, bool]) -> list[PhaseSummary]:
    """Per phase x angle over the cycles (rows of :func:`phase_rows`)."""
    out: list[PhaseSummary] = []
    groups: dict[tuple[str, str], list[PhaseRow]] = {}
    for r in rows:
        groups.setdefault((r.phase, r.joint), []).append(r)
    for (phase, joint), rs in groups.items():
        have = [r for r in rs if r.diff_deg is not None]
        tol = config.angles[joint].tolerance_deg
        if not have:
            out.append(PhaseSummary(phase, joint, None, None, None, None, 0, 0, 0, 0.0,
                                    measurable[joint]))
            continue
        d = np.array([r.diff_deg for r in have])
        mean = circular_mean_deg(d)
        flagged = int(np.sum((np.abs(d) > tol) & (np.sign(d) == np.sign(mean))))
        obs = np.array([r.observed_deg for r in have])
        out.append(PhaseSummary(
            phase=phase, joint=joint, observed_mean_deg=_r(circular_mean_deg(obs)),
            observed_sd_deg=_r(circular_std_deg(obs)),
            reference_deg=_r(circular_mean_deg(np.array([r.reference_deg for r in have]))),
            diff_deg=_r(mean), cycles=len(have), cycles_flagged=flagged,
            frames=sum(r.frames for r in have),
            confidence=round(float(np.mean([r.confidence for r in have])), 3),
            measurable=measurable[joint]))
    return out


def coach_text(a: AngleDef, phase: str, observed: float, reference: float, diff: float,
               flagged: int, cycles: int) -> str:
    """"Left elbow 38° straighter than the reference during the pull, in 5 of 6 cycles"."""
    if a.by_magnitude and np.sign(observed) == np.sign(reference):
        bigger = abs(observed) > abs(reference)
        size = abs(abs(observed) - abs(reference))
    else:
        bigger = diff > 0
        size = abs(diff)
    word = a.words.positive if bigger else a.words.negative
    during = " and ".join(phase.split("+"))
    return (f"{a.label} {size:.0f}° {word} than the reference during the {during}, in "
            f"{flagged} of {cycles} cycles")


def find_faults(summary: list[PhaseSummary], config: AnalysisConfig, t: np.ndarray,
                frames: np.ndarray, observed: dict[str, np.ndarray],
                reference: dict[str, np.ndarray], confidence: dict[str, np.ndarray],
                cuts: dict[str, PhaseCut]) -> list[Fault]:
    """The ranked faults of ``summary``, each with its coach sentence and the observed frame
    (of ``frames`` [T], at times ``t`` [T]) where it shows best: the largest difference the
    same way as the fault, among its phase's frames of confident keypoints."""
    share = config.fault.min_cycle_share
    cands = []
    for s in summary:
        a = config.angles[s.joint]
        if (not s.measurable or s.diff_deg is None or s.cycles == 0
                or abs(s.diff_deg) <= a.tolerance_deg
                or s.cycles_flagged < max(share * s.cycles, config.fault.min_cycles)):
            continue
        score = abs(s.diff_deg) * s.cycles_flagged / s.cycles  # size x consistency
        cands.append((score, s))
    cands.sort(key=lambda x: -x[0])
    faults = []
    for rank, (_, s) in enumerate(cands, start=1):
        a = config.angles[s.joint]
        arm = a.arm if a.arm in cuts else "l"
        cut = cuts[arm]
        cyc, ph, _ = cut.label(t)
        k = cut.plan.names.index(s.phase)
        d = wrap180(observed[s.joint] - reference[s.joint])
        sel = (ph == k) & (cyc >= 0) & np.isfinite(d)
        conf = confidence[s.joint]
        if sel.any():
            sel &= conf >= np.median(conf[sel])
        best = int(np.argmax(np.where(sel, np.sign(s.diff_deg) * d, -np.inf)))
        faults.append(Fault(
            rank=rank, joint=s.joint, phase=s.phase, observed_deg=s.observed_mean_deg,
            reference_deg=s.reference_deg, diff_deg=s.diff_deg,
            tolerance_deg=a.tolerance_deg, cycles_flagged=s.cycles_flagged, cycles=s.cycles,
            text=coach_text(a, s.phase, s.observed_mean_deg, s.reference_deg, s.diff_deg,
                            s.cycles_flagged, s.cycles),
            key_frame=int(frames[best]), key_time_s=round(float(t[best]), 3)))
    return faults
