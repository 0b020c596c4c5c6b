"""Stroke phases cut at kinematic events, the same way on the observed swimmer and the
reference, and the time map that aligns the reference to the observed frames phase by phase.

A style file lists its phases in cycle order, each starting at an arm event
(``analysis_phases`` in ``sample_configs/styles/*.yaml``). Cycles are cut at the first
phase's event; within a cycle, each later phase starts at the first of its events after the
phase before. A phase whose event is missing in one cycle merges into the phase before it
there; a phase whose event is never found on one side (no entry or exit without a calibrated
camera's water line) merges into the phase before it everywhere, on both sides, and its name
joins that phase's ("push+recovery").

Alignment is piecewise linear in time between the phase boundaries that an observed cycle and
the reference cycle share: the same fraction of a phase on both sides.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.analysis.cycles import cycles_at
from app.analysis.events import Events
from common.errors import StrokelabError


@dataclass(frozen=True)
class PhasePlan:
    """The phases both sides are cut into: ``names`` (merged where needed) and the event that
    starts each; ``merged`` says which of the style's phases were joined, for the report."""

    names: tuple[str, ...]
    events: tuple[str, ...]
    merged: tuple[str, ...]


def _merged_plan(style_phases: tuple[tuple[str, str], ...], keep: list[bool]) -> PhasePlan:
    """The plan with the phases of ``keep`` (at least one), each dropped phase joined to the
    kept one before it, cyclically."""
    n = len(style_phases)
    first = keep.index(True)
    names, events, merged = [], [], []
    for j in range(n):
        k = (first + j) % n
        name, event = style_phases[k]
        if keep[k]:
            names.append(name)
            events.append(event)
        else:
            names[-1] = f"{names[-1]}+{name}"
            merged.append(name)
    return PhasePlan(tuple(names), tuple(events), tuple(merged))


def plan_phases(style_phases: tuple[tuple[str, str], ...], *sides: Events,
                arm: str = "l", min_share: float = 0.75) -> PhasePlan:
    """The style's phases reduced to those both sides (observed, reference) show in order:
    a phase whose starting event is never found (on ``arm``), or is found in its place in
    fewer than ``min_share`` of the cycles of a side (the events of a poorly seen or an
    unusual stroke come out of order), joins the phase before it, cyclically, on both sides;
    the least consistent is dropped first, until the rest hold."""
    if not style_phases:
        raise StrokelabError("the style file names no analysis_phases; list its phases with "
                             "the event that starts each (see sample_configs/styles/)")
    keep = [all(ev.count(f"{arm}_{e}") > 0 for ev in sides) for _, e in style_phases]
    if not any(keep):
        raise StrokelabError("none of the style's phase events ("
                             + ", ".join(e for _, e in style_phases)
                             + ") was found; is the swimmer in view for two full cycles?")
    events = [e for _, e in style_phases]

    def shares_of(plan: PhasePlan) -> np.ndarray:
        """[P] the worse side's share of cycles with each phase's event in its place."""
        shares = np.ones(len(plan.names))
        for ev in sides:
            cut = cut_phases(ev, plan, arm)
            if cut.count:
                shares = np.minimum(shares, np.isfinite(cut.starts).mean(axis=0))
        return shares

    while True:
        plan = _merged_plan(style_phases, keep)
        if len(plan.names) == 1:
            return plan
        shares = shares_of(plan)
        worst = int(np.argmin(shares[1:])) + 1  # the cycle's own start holds by definition
        if shares[worst] >= min_share:
            return plan
        # an event out of place is out of order with the one before it: drop whichever of
        # the two leaves the more consistent phases (two events that nearly coincide, such
        # as a butterfly's hand entry and the start of its sweep, swap from cycle to cycle,
        # and the one that starts the cycle is as likely the one to drop)
        options = []
        for k in (worst, worst - 1):
            trial = list(keep)
            trial[events.index(plan.events[k])] = False
            if any(trial):
                t_plan = _merged_plan(style_phases, trial)
                t_shares = shares_of(t_plan)
                options.append((float(t_shares[1:].min()) if len(t_shares) > 1 else 1.0,
                                k == worst, trial))
        keep = max(options, key=lambda o: (o[0], o[1]))[2]


@dataclass(frozen=True)
class PhaseCut:
    """One arm's cycles and phases: cycle ``c`` runs from ``starts[c, 0]`` to ``ends[c]`` (s);
    phase ``k`` starts at ``starts[c, k]`` (NaN where its event is missing in that cycle)."""

    plan: PhasePlan
    starts: np.ndarray  # [C, P]
    ends: np.ndarray  # [C]

    @property
    def count(self) -> int:
        return len(self.ends)

    def label(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For times ``t`` [T]: the cycle [T] (-1 outside), the phase index [T] (-1 outside)
        and the fraction of that phase [T] (NaN outside)."""
        t = np.asarray(t, dtype=float)
        cyc = np.full(len(t), -1)
        ph = np.full(len(t), -1)
        frac = np.full(len(t), np.nan)
        for c in range(self.count):
            row, end = self.starts[c], self.ends[c]
            valid = np.flatnonzero(np.isfinite(row))
            bounds = np.r_[row[valid], end]
            inside = (t >= row[0]) & (t < end)
            k = np.searchsorted(bounds, t[inside], side="right") - 1
            cyc[inside] = c
            ph[inside] = valid[k]
            frac[inside] = (t[inside] - bounds[k]) / (bounds[k + 1] - bounds[k])
        return cyc, ph, frac

    def durations_s(self) -> np.ndarray:
        return self.ends - self.starts[:, 0]

    def phase_shares(self) -> np.ndarray:
        """[P] each phase's mean share of its cycle (0..1) over the cycles where both its
        bounds were found (NaN where none)."""
        bounds = np.concatenate([self.starts, self.ends[:, None]], axis=1)  # [C, P+1]
        share = np.diff(bounds, axis=1) / self.durations_s()[:, None]
        with np.errstate(invalid="ignore"):
            ok = np.isfinite(share)
            return np.where(ok.any(axis=0), np.nansum(np.where(ok, share, 0.0), axis=0)
                            / np.maximum(ok.sum(axis=0), 1), np.nan)


def cut_phases(events: Events, plan: PhasePlan, arm: str = "l") -> PhaseCut:
    """Cycles of ``arm`` cut at the plan's first event, each phase at the first of its events
    after the phase before, within the cycle."""
    period = events.period_s
    cycles = cycles_at(events[f"{arm}_{plan.events[0]}"], f"{arm}_{plan.events[0]}", period)
    starts = np.full((cycles.count, len(plan.names)), np.nan)
    for c in range(cycles.count):
        a, end = cycles.starts_s[c], cycles.ends_s[c]
        starts[c, 0] = a
        last = a
        for k, event in enumerate(plan.events[1:], start=1):
            times = events[f"{arm}_{event}"]
            after = times[(times > last) & (times < end)]
            if after.size:
                starts[c, k] = last = after[0]
    return PhaseCut(plan, starts, cycles.ends_s.copy())


def reference_cycle(cut: PhaseCut, skip: int = 2) -> int:
    """The reference cycle to compare against: of the cycles after the first ``skip`` (the
    start from rest) with every phase found, the one of median duration."""
    full = [c for c in range(skip, cut.count) if np.isfinite(cut.starts[c]).all()]
    if not full:
        full = [c for c in range(cut.count) if np.isfinite(cut.starts[c]).all()]
    if not full:
        raise StrokelabError("the reference's phases could not all be found in any of its "
                             f"{cut.count} cycles; it cannot be compared phase by phase")
    d = cut.durations_s()[full]
    return full[int(np.argsort(d)[len(d) // 2])]


def time_map(observed: PhaseCut, reference: PhaseCut, ref_cycle: int,
             t: np.ndarray) -> np.ndarray:
    """[T] the reference time (s) matched to each observed time ``t`` [T]: within each observed
    cycle, piecewise linear between the phase boundaries both it and the reference cycle have
    (so each phase's fraction is the same on both sides); NaN outside the observed cycles."""
    t = np.asarray(t, dtype=float)
    out = np.full(len(t), np.nan)
    b_row, b_end = reference.starts[ref_cycle], reference.ends[ref_cycle]
    for c in range(observed.count):
        a_row, a_end = observed.starts[c], observed.ends[c]
        both = np.isfinite(a_row) & np.isfinite(b_row)
        xa = np.r_[a_row[both], a_end]
        xb = np.r_[b_row[both], b_end]
        inside = (t >= a_row[0]) & (t < a_end)
        out[inside] = np.interp(t[inside], xa, xb)
    return out


def steadiest_event(arm: str, *sides: Events,
                    candidates: tuple[str, ...] = ("sweep_end", "under_shoulder", "entry",
                                                   "exit", "sweep_start", "deepest")) -> str:
    """The arm event whose cycles are steadiest on every side (the smallest coefficient of
    variation of the intervals between successive events, the worse side counted): the
    anchor of the time map, so that a poorly seen or biased event cannot skew it."""
    best, best_cv = None, np.inf
    for event in candidates:
        cvs = []
        for ev in sides:
            c = cycles_at(ev[f"{arm}_{event}"], event, ev.period_s)
            d = c.durations_s
            cvs.append(np.std(d) / np.mean(d) if len(d) >= 2 else np.inf)
        if max(cvs) < best_cv:
            best, best_cv = event, max(cvs)
    if best is None:
        raise StrokelabError("no arm event repeats steadily enough to align the reference "
                             "with the swimmer; is the swimmer in view for two full cycles?")
    return best


def anchor_cut(events: Events, event: str, arm: str) -> PhaseCut:
    """Cycles cut at one event, as a one-phase :class:`PhaseCut` (for the time map)."""
    return cut_phases(events, PhasePlan(("cycle",), (event,), ()), arm)
