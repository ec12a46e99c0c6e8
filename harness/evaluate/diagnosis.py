"""How well a run's diagnoser did: detection, isolation, estimate errors, false alarms, misses.

Scores the ``diagnosis_declared`` events of a run against the faults the scenario injected
(:meth:`~ftcsim.harness.scenario.faults.LossFault.effectiveness` is the true η; a stuck fault's
position and a hard-over's stop are the true positions).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields

import numpy as np

from ftcsim.harness.evaluate.results import (
    ROC_RATES_PER_H,
    DeclarationScore,
    DiagnosisScores,
    FirstDeclarationScore,
    RateOutcome,
    RocScores,
    roc_rate_key,
)
from ftcsim.harness.scenario.faults import SURFACES, HardoverFault, StuckFault, SurfaceFault
from ftcsim.harness.scenario.record import GLR_COLUMNS

__all__ = ["diagnosis_metrics", "roc_metrics"]


@dataclass(frozen=True)
class _Struck:
    """A fault of the scenario and when the plant received it (its injection event's time)."""

    fault: SurfaceFault
    time_s: float

    def true_position_rad(self, limit_rad: float) -> float | None:
        """Where the fault put the surface, from trim: a stuck position or a hard-over's stop."""
        f = self.fault
        if isinstance(f, StuckFault):
            return f.position_rad
        if isinstance(f, HardoverFault):
            return f.stop_rad(limit_rad)
        return None


def _score(decl: dict, struck: _Struck, limit_rad: float) -> dict:
    """How one declaration compares with the fault on its surface (DeclarationScore's fields)."""
    pos = struck.true_position_rad(limit_rad)
    fault = struck.fault
    return {
        "time_s": decl["time_s"],
        "onset_s": decl["onset_s"],
        "surface": decl["surface"],
        "kind": decl["fault"],
        "eta": decl["eta"],
        "position_rad": decl["position_rad"],
        "surface_ok": decl["surface"] == fault.surface,
        "kind_ok": decl["fault"] == fault.kind,
        "eta_error": decl["eta"] - fault.effectiveness,
        "position_error_rad": (
            None if pos is None or decl["position_rad"] is None else decl["position_rad"] - pos
        ),
    }


_NONE = dict.fromkeys(f.name for f in fields(DeclarationScore))


def diagnosis_metrics(
    events: list[dict], faults: tuple[SurfaceFault, ...], limits_rad: dict[str, float]
) -> DiagnosisScores:
    """Detection, isolation, estimate error, false alarms and missed detections.

    Parameters
    ----------
    events : list of dict
        The run's events (``fault_injected`` and ``diagnosis_declared``).
    faults : tuple of SurfaceFault
        The scenario's surface faults (one per surface); those the run injected are scored.
    limits_rad : dict
        Travel limit per surface name (for the hard-over's true position).

    Returns
    -------
    DiagnosisScores
        ``first`` — the first declaration on a faulty surface scored against its fault
        (surface_ok, kind_ok, eta_error, position_error_rad), with ``delay_s`` after the fault;
        ``final`` — the last declaration on that surface, scored alike (all None when nothing
        was declared); ``declarations``,
        ``changes``; ``false_alarms`` — declarations before any fault or on a surface with no
        fault (a loss with η = 1 is no fault); ``missed`` — faults with no declaration on their
        surface; ``faults`` — how many faults there were to find.
    """
    # surface faults only: an engine failure is not the estimator's to find; a "loss" with
    # η = 1 changes nothing (a campaign's fault-free arm): declaring it is a false alarm
    of_surface = {f.surface: f for f in faults}
    struck = {
        e["surface"]: _Struck(of_surface[e["surface"]], e["time_s"])
        for e in events
        if e["kind"] == "fault_injected" and "surface" in e
    }
    struck = {s: k for s, k in struck.items() if k.fault.effectiveness < 1.0}
    decls = [e for e in events if e["kind"] == "diagnosis_declared"]
    false_alarms = [
        d for d in decls if d["surface"] not in struck or d["time_s"] < struck[d["surface"]].time_s
    ]
    true_decls = [d for d in decls if d not in false_alarms]
    first = FirstDeclarationScore(**_NONE)  # the same fields whether or not anything was declared
    final = DeclarationScore(**_NONE)
    if true_decls:
        decl = true_decls[0]
        hit = struck[decl["surface"]]
        lim = limits_rad[hit.fault.surface]
        first = FirstDeclarationScore(**_score(decl, hit, lim), delay_s=decl["time_s"] - hit.time_s)
        last = [d for d in true_decls if d["surface"] == decl["surface"]][-1]
        final = DeclarationScore(**_score(last, hit, lim))
    elif decls and struck:
        # only wrong-surface or early declarations: score the first against the first fault
        hit = min(struck.values(), key=lambda k: k.time_s)
        first = FirstDeclarationScore(
            **_score(decls[0], hit, limits_rad[hit.fault.surface]),
            delay_s=decls[0]["time_s"] - hit.time_s,
        )
    return DiagnosisScores(
        declarations=len(decls),
        changes=sum(1 for d in decls if d["changed"]),
        false_alarms=len(false_alarms),
        first_false_alarm_s=false_alarms[0]["time_s"] if false_alarms else None,
        missed=sum(1 for s in struck if not any(d["surface"] == s for d in true_decls)),
        faults=len(struck),
        first=first,
        final=final,
    )


def _first_fault_s(events: list[dict], faults: tuple[SurfaceFault, ...]) -> float | None:
    """When the first surface fault that changes anything (η < 1) struck (None: none did)."""
    of_surface = {f.surface: f for f in faults}
    times = [
        e["time_s"]
        for e in events
        if e["kind"] == "fault_injected"
        and e.get("surface") in of_surface
        and of_surface[e["surface"]].effectiveness < 1.0
    ]
    return min(times) if times else None


def roc_metrics(
    cols: Mapping[str, np.ndarray],
    events: list[dict],
    faults: tuple[SurfaceFault, ...],
    stated_per_h: float,
    warmup_s: float,
    stride: int,
) -> RocScores:
    """The GLR run's first alarm at each stated rate, from its recorded alarm level.

    The level (``alarm_rate_<surface>_per_h``, :data:`~ftcsim.harness.scenario.record.GLR_COLUMNS`)
    is, at each evaluation, the smallest stated rate λ at which one of the surface's tests
    exceeds its threshold (the test fires at λ exactly when the level is below λ); it holds
    until the next evaluation, and is infinite in the warm-up and while an alarm is isolated.
    Until the test set for λ fires it decides nothing, so the run at λ is this run up to then:
    for every λ at or above the run's own rate its first alarm is the first recorded level
    below λ, with no run at λ. Below the run's own rate the record after its own first alarm is
    not the other run's: those rates are None.

    Parameters
    ----------
    cols : mapping
        The recorder's columns (``t_s`` and the GLR columns).
    events : list of dict
        The run's events (``fault_injected``).
    faults : tuple of SurfaceFault
        The scenario's surface faults (a loss with η = 1 is no fault).
    stated_per_h : float
        The run's own stated rate (``diagnosis.false_alarms_per_hour``).
    warmup_s : float
        The diagnoser's warm-up (no test before it).
    stride : int
        Control samples between evaluations (``stride_s`` × the control rate): the test
        evaluates at samples ``stride``, ``2 stride``, …

    Returns
    -------
    RocScores
    """
    t = np.asarray(cols["t_s"], dtype=float)
    levels = np.column_stack([np.asarray(cols[c], dtype=float) for c in GLR_COLUMNS])
    level = np.min(levels, axis=1) if len(t) else np.zeros(0)
    level = np.where(np.isnan(level), np.inf, level)  # rows before the first estimate
    t0 = float(t[0]) if len(t) else 0.0
    watched_from = t0 + warmup_s
    t_end = float(t[-1]) if len(t) else t0
    t_fault = _first_fault_s(events, faults)
    # an evaluation's level is held for the samples that follow it: count each evaluation once
    fresh = np.zeros(len(level), dtype=bool)
    fresh[stride::stride] = True

    def first_below(rate: float) -> int | None:
        hit = np.flatnonzero(fresh & (level < rate))
        return int(hit[0]) if len(hit) else None

    own = first_below(stated_per_h)
    own_s = None if own is None else float(t[own])
    free_end = min(x for x in (t_fault, own_s, t_end) if x is not None)
    rates: dict[str, RateOutcome | None] = {}
    for rate in ROC_RATES_PER_H:
        key = roc_rate_key(rate)
        if rate < stated_per_h * (1.0 - 1e-12):
            rates[key] = None
            continue
        k = first_below(rate)
        t_alarm = None if k is None else float(t[k])
        false = t_alarm is not None and (t_fault is None or t_alarm < t_fault)
        delay = None if t_alarm is None or false or t_fault is None else t_alarm - t_fault
        surface = None if k is None else SURFACES[int(np.argmin(levels[k]))]
        risk_end = min(x for x in (t_alarm, t_fault, t_end) if x is not None)
        free = (t < free_end) & fresh & (level < rate)
        rates[key] = RateOutcome(
            first_alarm_s=t_alarm,
            alarm_surface=surface,
            false_alarm=bool(false),
            delay_s=delay,
            at_risk_s=max(0.0, risk_end - watched_from),
            exceedances=int(np.count_nonzero(free)),
        )
    return RocScores(
        stated_per_h=float(stated_per_h),
        watched_from_s=watched_from,
        fault_s=t_fault,
        own_alarm_s=own_s,
        rates=rates,
    )
