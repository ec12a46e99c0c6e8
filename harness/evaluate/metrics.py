"""Metrics of one run as the paper reports them (eq (28), (29), (31)), plus peaks and events.

:func:`evaluate_run` gives the typed :class:`~ftcsim.harness.evaluate.results.RunMetrics`;
:func:`compute_metrics` its ``metrics.json`` mapping; :func:`metric_at` reads a stored mapping
(a campaign record, a baseline) by dotted path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ftcsim.aircraft.dc8 import OUTPUT_NAMES
from ftcsim.controllers.schedule import nearest_step, step_index
from ftcsim.harness.evaluate.diagnosis import diagnosis_metrics, roc_metrics
from ftcsim.harness.evaluate.results import (
    PEAK_SIGNALS,
    RECORDED_SIGNALS,
    AccommodationTimes,
    DiagnosisScores,
    Extremum,
    IntegralSquaredErrors,
    Peak,
    PerOutput,
    PerSurface,
    PostFault,
    RocScores,
    RunMetrics,
    SteadyError,
    Verdict,
)
from ftcsim.harness.evaluate.verdict import evaluate
from ftcsim.harness.scenario.criteria import Criteria
from ftcsim.harness.scenario.diagnosis import MEASURED_DIAGNOSIS_KINDS
from ftcsim.harness.scenario.faults import SURFACES
from ftcsim.harness.scenario.record import COMMAND_COLUMNS, STATE_COLUMNS, SURFACE_COLUMNS

if TYPE_CHECKING:
    from ftcsim.harness.loop.runner import RunResult

__all__ = ["evaluate_run", "compute_metrics", "metric_at", "judge"]


def metric_at(metrics: dict, path: str, default: Any = None) -> Any:
    """The value at a dotted ``path`` (``steady_error.U_fps``) of a metrics dict, or ``default``."""
    node = metrics
    for part in path.split("."):
        if not isinstance(node, dict) or part not in node:
            return default
        node = node[part]
    return node


_SURFACE_COLUMNS = (*SURFACE_COLUMNS, *COMMAND_COLUMNS)


def _num(v: float) -> float | None:
    """JSON-safe float: NaN/inf become None."""
    v = float(v)
    return v if math.isfinite(v) else None


def _event_time(events: list[dict], kind: str) -> float | None:
    for ev in events:
        if ev["kind"] == kind:
            return float(ev["time_s"])
    return None


def _kleinman_iterations(events: list[dict]) -> int | None:
    for kind in ("converged", "diagnosis"):
        for ev in events:
            if ev["kind"] == kind and ev.get("iterations") is not None:
                return int(ev["iterations"])
    return None


def _peak(sig: np.ndarray, t: np.ndarray) -> Peak:
    k = int(np.argmax(np.abs(sig)))
    return Peak(value=_num(sig[k]), time_s=_num(t[k]))


def _surface_factors(result: RunResult, steps: np.ndarray) -> list[np.ndarray]:
    """Per surface, the effectiveness its command has at each row: 1, then η or 0 after a fault.

    A row is a control step; a fault counts from the first control step at or after its time.
    """
    sc = result.scenario
    factors = [np.ones(len(steps)) for _ in range(3)]
    for f in sc.surface_faults():
        # a lost surface's command moves nothing; stuck, floating, hard-over ones ignore it
        struck = steps >= step_index(f.time_s, sc.control_period_s)
        factors[f.index] = np.where(struck, f.effectiveness, 1.0)
    return factors


@dataclass(frozen=True)
class _Rows:
    """The finite rows of a run: their columns, times and control step indices."""

    cols: dict[str, np.ndarray]
    t: np.ndarray
    steps: np.ndarray
    dU: np.ndarray  # U − U0, the peak and steady error of U are taken from trim

    def signal(self, name: str) -> np.ndarray:
        """The column ``name``, U measured from trim."""
        return self.dU if name == "U_fps" else self.cols[name]


def _margins(result: RunResult):
    """The linear margins (``output.margins: true``; docs/clearance.md), else None."""
    if not result.scenario.output.margins:
        return None
    from ftcsim.harness.evaluate.clearance import run_margins  # scipy.optimize, only when asked

    return run_margins(result)


def evaluate_run(result: RunResult) -> RunMetrics:
    """Compute the run's metrics.

    ``steady_error`` follows eq (28)/(31): |U − U0| and the signed means of p, q, r over the last
    ``output.steady_window_s`` seconds (5 s by default), measured from trim as the paper does;
    ``steady_tracking_error`` is the signed mean of y − z over the same window (the error against
    the reference, which differs from trim when a step is demanded); ``steady_surfaces_rad``
    follows eq (29): the mean actual surface positions over the same window. ``peaks`` hold the
    largest deviation from trim of each signal and its time; ``samples`` the states at
    ``output.sample_times_s``; ``accommodation`` the event times (fault, diagnosis, first iterate
    t_i0, convergence t_fc); ``post_fault`` the peaks, integral squared errors (tracking error of
    y, and φ, β) and the quadratic cost J of eq (17) with the scenario's weights, from the fault
    on. ``cost_J`` charges each command by the effect it has (η·u: a lost, stuck, floating or
    hard-over surface's command costs nothing, as in the faulty system's own cost);
    ``cost_J_commanded`` charges every command, ``cost_J_tracking`` is the eᵀQe part alone.

    Windows are counted in control steps: the steady window is the last
    ``step_index(steady_window_s, period)`` samples, the post-fault rows start at the first
    control step at or after the fault.

    Rows with a non-finite state, surface or command (the last row of a run that ended on a NaN)
    are left out of every statistic; ``t_end_s`` is still the run's last time.

    Parameters
    ----------
    result : RunResult
        A finished (or diverged) run.

    Returns
    -------
    RunMetrics
        The typed metrics; ``to_dict()`` is ``metrics.json``.
    """
    sc = result.scenario
    cols = result.recorder.columns()
    t_all = cols["t_s"]
    header = {
        "scenario": sc.name,
        "plant": sc.plant.type,
        "law": sc.controller.law_name,
        "strategy": sc.accommodation.strategy,
        "status": result.status,
        "reason": result.reason,
        "t_end_s": _num(t_all[-1]) if len(t_all) else 0.0,
    }
    rows = _finite_rows(cols, result.U0_fps)
    if len(rows.t) == 0:
        return RunMetrics(**header, judgement=_verdict(result, rows))
    t_fault = _event_time(result.events, "fault_injected")
    return RunMetrics(
        **header,
        **_steady_state(result, rows),
        peaks={name: _peak(rows.signal(name), rows.t) for name in PEAK_SIGNALS},
        post_fault=None if t_fault is None else _post_fault(result, rows, t_fault),
        extrema={
            name: Extremum(min=_num(np.min(rows.cols[name])), max=_num(np.max(rows.cols[name])))
            for name in RECORDED_SIGNALS
        },
        samples=_samples(result, rows),
        accommodation=_accommodation(result.events),
        judgement=_verdict(result, rows),
        diagnosis=_diagnosis(result),
        roc=_roc(result, cols),
        margins=_margins(result),
    )


def compute_metrics(result: RunResult) -> dict:
    """The run's ``metrics.json`` mapping (:func:`evaluate_run`, as JSON values)."""
    return evaluate_run(result).to_dict()


def _diagnosis(result: RunResult) -> DiagnosisScores | None:
    """How the estimator did (None with the assumed diagnosis)."""
    sc = result.scenario
    if sc.diagnosis.kind not in MEASURED_DIAGNOSIS_KINDS:
        return None
    limits = {
        name: a.position_limit_rad for name, a in zip(SURFACES, sc.actuator_list(), strict=True)
    }
    return diagnosis_metrics(result.events, sc.surface_faults(), limits)


def _roc(result: RunResult, cols: dict[str, np.ndarray]) -> RocScores | None:
    """The GLR test's first alarm at every stated rate, from its alarm level (None otherwise)."""
    sc = result.scenario
    d = sc.diagnosis
    if d.kind != "glr":
        return None
    stride = max(1, round(d.stride_s * sc.controller.rate_hz))  # as the diagnoser counts it
    return roc_metrics(
        cols, result.events, sc.surface_faults(), d.false_alarms_per_hour, d.warmup_s, stride
    )


def judge(result: RunResult, criteria: Criteria | None = None) -> Verdict:
    """The verdict of a run on its scenario's criteria, or on others, from its record.

    The verdict is a function of the record alone, so one run can be judged by several sets of
    criteria (docs/verdicts/rejudge.py judges every shipped scenario by ``legacy`` and
    ``transport``).

    Parameters
    ----------
    result : RunResult
        A finished (or diverged) run.
    criteria : Criteria, optional
        What the run must satisfy (default: its scenario's ``criteria``).

    Returns
    -------
    Verdict
        The verdict, its reasons and the handling metrics they read.
    """
    return _verdict(result, _finite_rows(result.recorder.columns(), result.U0_fps), criteria)


def _verdict(result: RunResult, rows: _Rows, criteria: Criteria | None = None) -> Verdict:
    """The verdict on the scenario's criteria, its reasons and the handling metrics they read.

    Recovery counts from the first fault (surface or engine), t = 0 without one; a surface a
    fault took away (lost with η = 0, stuck, floating, hard-over) is not judged on its limit
    after the fault (:mod:`ftcsim.harness.evaluate.verdict`).
    """
    sc = result.scenario
    faults = sc.all_faults()
    lost: list[float | None] = [None, None, None]
    for f in sc.surface_faults():
        if f.takes_surface_away:
            i = f.index
            lost[i] = f.time_s if lost[i] is None else min(lost[i], f.time_s)
    acts = sc.actuator_list()
    return evaluate(
        rows.cols,
        sc.criteria if criteria is None else criteria,
        status=result.status,
        reason=result.reason,
        duration_s=sc.duration_s,
        period_s=sc.control_period_s,
        from_s=faults[0].time_s if faults else 0.0,
        position_limits_rad=[a.position_limit_rad for a in acts],
        rate_limits_radps=[a.rate_limit_radps for a in acts],
        surface_trim_rad=result.surface_trim_rad,
        lost_after_s=lost,
        g_fps2=result.g_fps2,
    )


def _finite_rows(cols: dict[str, np.ndarray], U0_fps: float) -> _Rows:
    """The rows whose states, surfaces and commands are all finite."""
    steps = np.arange(len(cols["t_s"]))  # one row per control step, from step 0
    finite = np.ones(len(steps), dtype=bool)
    for name in (*STATE_COLUMNS, *_SURFACE_COLUMNS):
        finite &= np.isfinite(cols[name])
    if not finite.all():
        cols = {k: v[finite] for k, v in cols.items()}
        steps = steps[finite]
    return _Rows(cols, cols["t_s"], steps, cols["U_fps"] - U0_fps)


def _steady_state(result: RunResult, rows: _Rows) -> dict:
    """Means over the steady window (eq (28), (29), (31)): errors, tracking errors, surfaces."""
    sc, cols, t = result.scenario, rows.cols, rows.t
    n_window = step_index(sc.output.steady_window_s, sc.control_period_s)
    mask = rows.steps > rows.steps[-1] - n_window
    mask[-1] = True  # at least the last sample, whatever the window
    return {
        "steady_window_s": [_num(t[mask][0]), _num(t[-1])],
        "steady_U_fps": _num(np.mean(cols["U_fps"][mask])),
        "steady_error": SteadyError(
            U_fps=_num(np.mean(np.abs(rows.dU[mask]))),
            p_radps=_num(np.mean(cols["P_radps"][mask])),
            q_radps=_num(np.mean(cols["Q_radps"][mask])),
            r_radps=_num(np.mean(cols["R_radps"][mask])),
        ),
        "steady_tracking_error": PerOutput(
            **{y: _num(np.mean((cols[y] - cols["z_" + y])[mask])) for y in OUTPUT_NAMES}
        ),
        "steady_surfaces_rad": PerSurface(
            **{
                surface: _num(np.mean(cols[col][mask]))
                for surface, col in zip(SURFACES, SURFACE_COLUMNS, strict=True)
            }
        ),
    }


def _post_fault(result: RunResult, rows: _Rows, t_fault: float) -> PostFault:
    """From the fault on: peaks, integral squared errors and the cost J of eq (17)."""
    sc, cols = result.scenario, rows.cols
    # the first control step at or after the fault
    after = rows.steps >= step_index(t_fault, sc.control_period_s)
    ta = rows.t[after]

    def integral(y: np.ndarray) -> float | None:
        return _num(np.trapezoid(y, ta)) if len(ta) > 1 else 0.0

    peaks = {name: _peak(rows.signal(name)[after], ta) for name in PEAK_SIGNALS}
    ise = {y: integral((cols[y] - cols["z_" + y])[after] ** 2) for y in OUTPUT_NAMES}
    # the cost the law minimises (eq (17)), with the scenario's own weights, from the fault on
    q_w, r_w = sc.controller.Q_outputs, sc.controller.R
    tracking = sum(
        q_w[j] * (cols[y] - cols["z_" + y])[after] ** 2 for j, y in enumerate(OUTPUT_NAMES)
    )
    cmds = [cols[c][after] for c in COMMAND_COLUMNS]
    eff = [f[after] for f in _surface_factors(result, rows.steps)]
    commanded = sum(r_w[j] * cmds[j] ** 2 for j in range(3))
    effective = sum(r_w[j] * (eff[j] * cmds[j]) ** 2 for j in range(3))
    for name in ("phi_rad", "beta_rad"):
        ise[name] = integral(cols[name][after] ** 2)
    return PostFault(
        from_s=_num(t_fault),
        peaks=peaks,
        ise=IntegralSquaredErrors(**ise),
        cost_J=integral(tracking + effective),
        cost_J_commanded=integral(tracking + commanded),
        cost_J_tracking=integral(tracking),
    )


def _samples(result: RunResult, rows: _Rows) -> dict[str, dict[str, float | None]]:
    """The recorded signals at ``output.sample_times_s``: the row of the nearest control step."""
    sc = result.scenario
    samples = {}
    for ts in sc.output.sample_times_s:
        step = nearest_step(ts, sc.control_period_s)
        k = int(np.searchsorted(rows.steps, step))
        if k < len(rows.steps) and rows.steps[k] == step:
            samples[f"{ts:g}"] = {name: _num(rows.cols[name][k]) for name in RECORDED_SIGNALS}
    return samples


def _accommodation(events: list[dict]) -> AccommodationTimes:
    """The accommodation's event times and iteration counts."""
    # an iterate whose loop is not Hurwitz is logged but never flown (the law fails over)
    iterates = [ev for ev in events if ev["kind"] == "iterate" and ev.get("hurwitz", True)]
    return AccommodationTimes(
        t_fault_s=_event_time(events, "fault_injected"),
        t_diagnosis_s=_event_time(events, "diagnosis"),
        t_i0_s=iterates[0]["time_s"] if iterates else None,
        # t_fc: the full faulty-model law takes over (NPA: at convergence; direct/ideal: switch)
        t_fc_s=_event_time(events, "converged") or _event_time(events, "switch"),
        # Kleinman iterations to convergence (NPA: at convergence; direct/ideal: computed at
        # diagnosis to time the switch); iterates_applied counts only those NPA flew with
        iterations=_kleinman_iterations(events),
        iterates_applied=len(iterates),
        failures=[ev for ev in events if ev["kind"] == "failure"],
    )
