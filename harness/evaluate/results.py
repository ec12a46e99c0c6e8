"""A run's evaluation as types: metrics, handling, verdict and diagnosis scores, frozen.

:func:`~ftcsim.harness.evaluate.metrics.evaluate_run` returns a :class:`RunMetrics`; its
:meth:`~RunMetrics.to_dict` is ``metrics.json``, key for key (a field that is None because the run
has no such section — no fault, no estimator — is left out; a value that is None inside a
section is written as null; non-finite numbers are written as null). What ``metrics.json`` can
hold is read from these types, never learned by running the metrics code:
:func:`metric_paths` lists every value a finished run of a scenario writes, for the campaign and
regression files that name metrics by dotted path.

Units are in the field names; peaks carry their signed value (the value at the largest
magnitude) and its time.
"""

from __future__ import annotations

import math
import types
import typing
from dataclasses import dataclass, field, fields, is_dataclass
from typing import TYPE_CHECKING, Any, Union

from ftcsim.harness.scenario.diagnosis import MEASURED_DIAGNOSIS_KINDS
from ftcsim.harness.scenario.faults import SURFACES
from ftcsim.harness.scenario.record import STATE_COLUMNS, SURFACE_COLUMNS

if TYPE_CHECKING:
    from ftcsim.harness.scenario import Scenario

__all__ = [
    "Peak",
    "Extremum",
    "SteadyError",
    "PerOutput",
    "PerSurface",
    "IntegralSquaredErrors",
    "PostFault",
    "AccommodationTimes",
    "SurfaceLimits",
    "LoadFactor",
    "Altitude",
    "Trajectory",
    "Recovery",
    "Trend",
    "Recovered",
    "Handling",
    "Verdict",
    "DeclarationScore",
    "FirstDeclarationScore",
    "DiagnosisScores",
    "RateOutcome",
    "RocScores",
    "ROC_RATES_PER_H",
    "roc_rate_key",
    "PointMargins",
    "RunMargins",
    "RunMetrics",
    "PEAK_SIGNALS",
    "TREND_SIGNALS",
    "RECORDED_SIGNALS",
    "MetricPaths",
    "metric_paths",
    "to_json",
]

#: The signals whose peak (largest deviation from trim) is reported, and their printed names.
PEAK_SIGNALS: dict[str, str] = {
    "U_fps": "|U - U0|",
    "V_fps": "|V|",
    "W_fps": "|W|",
    "P_radps": "|p|",
    "Q_radps": "|q|",
    "R_radps": "|r|",
    "theta_rad": "|theta|",
    "phi_rad": "|phi|",
    "beta_rad": "|beta|",
    "de_rad": "|de|",
    "da_rad": "|da|",
    "dr_rad": "|dr|",
}
#: The signals whose trend the recovered state judges: the recovery band's, then the trajectory's.
TREND_SIGNALS: tuple[str, ...] = (
    "U_fps",
    "P_radps",
    "Q_radps",
    "R_radps",
    "phi_rad",
    "beta_rad",
    "heading_rad",
    "track_rad",
    "altitude_ft",
)
#: The recorded signals whose extrema and samples are reported.
RECORDED_SIGNALS: tuple[str, ...] = (*STATE_COLUMNS, *SURFACE_COLUMNS)

_OMIT = {"omit_if_none": True}  # a section a run may not have: left out of the JSON
_FLAT = {"flatten": True}  # its fields are written at the level above


@dataclass(frozen=True)
class Peak:
    """A signal's value at its largest magnitude and when."""

    value: float | None
    time_s: float | None


@dataclass(frozen=True)
class Extremum:
    """A signal's least and greatest recorded value."""

    min: float | None
    max: float | None


@dataclass(frozen=True)
class SteadyError:
    """Eq (28)/(31) over the steady window: mean |U − U0| and the signed means of p, q, r."""

    U_fps: float | None
    p_radps: float | None
    q_radps: float | None
    r_radps: float | None


@dataclass(frozen=True)
class PerOutput:
    """One number per tracked output y = [U, P, Q, R]."""

    U_fps: float | None
    P_radps: float | None
    Q_radps: float | None
    R_radps: float | None


@dataclass(frozen=True)
class PerSurface:
    """One number per surface (eq (29): the mean actual positions, rad)."""

    elevator: float | None
    aileron: float | None
    rudder: float | None


@dataclass(frozen=True)
class IntegralSquaredErrors:
    """∫ e² dt from the fault on: the tracking errors of y, and φ, β (unit² s)."""

    U_fps: float | None
    P_radps: float | None
    Q_radps: float | None
    R_radps: float | None
    phi_rad: float | None
    beta_rad: float | None


@dataclass(frozen=True)
class PostFault:
    """From the first fault on: peaks, integral squared errors and the cost J of eq (17)."""

    from_s: float | None
    peaks: dict[str, Peak]
    ise: IntegralSquaredErrors
    cost_J: float | None
    cost_J_commanded: float | None
    cost_J_tracking: float | None


@dataclass(frozen=True)
class AccommodationTimes:
    """The accommodation's event times (fault, diagnosis, first iterate t_i0, t_fc) and counts."""

    t_fault_s: float | None
    t_diagnosis_s: float | None
    t_i0_s: float | None
    t_fc_s: float | None
    iterations: int | None
    iterates_applied: int
    failures: list[dict]


@dataclass(frozen=True)
class SurfaceLimits:
    """Time a surface spent on its position and rate limits, s."""

    position_limit_s: float
    position_limit_longest_s: float
    position_limit_longest_judged_s: float
    rate_limit_s: float


@dataclass(frozen=True)
class LoadFactor:
    """The least and greatest normal load factor, and its largest increment n − 1 from the fault."""

    min: Peak
    max: Peak
    increment: Peak


@dataclass(frozen=True)
class Altitude:
    """Altitude lost (h(0) − min h), when it was lowest, the final change, and its source."""

    lost_ft: float
    lowest_at_s: float
    change_ft: float
    source: str


@dataclass(frozen=True)
class Trajectory:
    """Where the aircraft went: heading and track from the first fault, altitude from the start.

    Each change is its signed value at its largest magnitude (rad, ft) and when.
    """

    heading_source: str
    heading_change_rad: Peak
    track_change_rad: Peak
    altitude_deviation_ft: Peak


@dataclass(frozen=True)
class Recovery:
    """When the run entered the recovery band for good (None: never), and why not."""

    from_s: float
    t_recover_s: float | None
    time_to_recover_s: float | None
    in_band_at_end: bool
    why: str


@dataclass(frozen=True)
class Trend:
    """A signal's trend over the last window, and where it takes the signal ``hold_s`` on.

    ``value`` is the straight-line fit at the run's end and ``slope_per_s`` its slope (the
    signal's unit per second); the slope counts only when ``significant`` (beyond three standard
    errors of the scatter). ``projected`` is ``value + slope · hold_s``, ``limit`` the bound it is
    held to; ``doubling_time_s`` is set when the signal grows away from zero and accelerates
    (ln 2 / σ with σ = ÿ/ẏ of a quadratic fit, at the window's middle), else None.
    """

    value: float
    slope_per_s: float
    slope_se_per_s: float
    significant: bool
    projected: float
    limit: float | None
    doubling_time_s: float | None


@dataclass(frozen=True)
class Recovered:
    """The recovered state: from when the recovery was due (``from_s``) to the end, its last window.

    Heading, track and altitude changes are measured from their values at ``from_s``, less the
    stated turn and climb; the rates are the least-squares slopes over ``window_s``.
    """

    from_s: float
    window_s: list[float]
    turn_rate_radps: float
    climb_rate_fps: float
    heading_change_rad: Peak
    track_change_rad: Peak
    altitude_change_ft: Peak
    trends: dict[str, Trend]


@dataclass(frozen=True)
class Handling:
    """What the verdict's criteria read (:mod:`ftcsim.harness.evaluate.verdict`)."""

    surfaces: dict[str, SurfaceLimits]
    beta_source: str
    peak_beta_aero_rad: Peak
    peak_phi_rad: Peak
    load_factor: LoadFactor
    altitude: Altitude
    trajectory: Trajectory
    recovery: Recovery | None = field(default=None, metadata=_OMIT)
    recovered: Recovered | None = field(default=None, metadata=_OMIT)


@dataclass(frozen=True)
class Verdict:
    """Pass or fail on the scenario's criteria, with the reasons and what they read.

    ``handling`` is None when nothing was recorded (written as an empty mapping).
    """

    verdict: str
    reasons: list[str]
    failed_criteria: list[str]
    criteria: dict[str, Any]
    handling: Handling | None

    @property
    def passed(self) -> bool:
        """Whether the run passed."""
        return self.verdict == "pass"


@dataclass(frozen=True)
class DeclarationScore:
    """One declaration of the diagnoser scored against the fault on its surface."""

    time_s: float | None
    onset_s: float | None
    surface: str | None
    kind: str | None
    eta: float | None
    position_rad: float | None
    surface_ok: bool | None
    kind_ok: bool | None
    eta_error: float | None
    position_error_rad: float | None


@dataclass(frozen=True)
class FirstDeclarationScore(DeclarationScore):
    """The first declaration, with its delay after the fault."""

    delay_s: float | None = None


@dataclass(frozen=True)
class DiagnosisScores:
    """Detection, isolation, estimate errors, false alarms and missed detections."""

    declarations: int
    changes: int
    false_alarms: int
    first_false_alarm_s: float | None
    missed: int
    faults: int
    first: FirstDeclarationScore
    final: DeclarationScore


#: The stated false-alarm rates (per flight hour) at which a GLR run's ROC is read (``roc.rates``).
ROC_RATES_PER_H: tuple[float, ...] = (1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0, 1000.0)


def roc_rate_key(rate_per_h: float) -> str:
    """The ``roc.rates`` key of a stated rate: ``at_0p01_per_h``, ``at_100_per_h``."""
    return "at_" + f"{rate_per_h:g}".replace(".", "p") + "_per_h"


@dataclass(frozen=True)
class RateOutcome:
    """What the GLR test set for one stated rate λ would have done, read from the alarm level.

    A run at λ is the recorded run until its first alarm (the threshold decides nothing before):
    its first alarm is the first evaluation whose recorded level (the smallest stated rate at
    which a test would have fired) is below λ. ``false_alarm``: that alarm came before the first
    surface fault (or the run had none); ``delay_s``: the alarm's time after the fault (None: no
    alarm after it, or a false alarm first); ``alarm_surface``: the surface of the most
    significant test at the alarm (the isolation that follows may name another);
    ``at_risk_s``: the fault-free time watched until the alarm, the fault or the end;
    ``exceedances``: evaluations below λ in the fault-free part before the run's own first
    alarm (the union bound's comparisons, at most λ × the time on average).
    """

    first_alarm_s: float | None
    alarm_surface: str | None
    false_alarm: bool
    delay_s: float | None
    at_risk_s: float
    exceedances: int


@dataclass(frozen=True)
class RocScores:
    """The GLR run's alarms at every stated rate of :data:`ROC_RATES_PER_H` (``roc``).

    ``stated_per_h`` is the run's own rate λ0: rates below it are None (after the run's first
    alarm, at λ0, the record is no longer what a run at a smaller rate would have flown).
    ``fault_s`` is the first surface fault's injection (None: fault-free); ``watched_from_s`` the
    end of the warm-up; ``own_alarm_s`` the run's first alarm at λ0.
    """

    stated_per_h: float
    watched_from_s: float
    fault_s: float | None
    own_alarm_s: float | None
    rates: dict[str, RateOutcome | None]


@dataclass(frozen=True)
class PointMargins:
    """The least linear margins of the laws a run flies at one point, on its plant's linearisation.

    Computed by :func:`ftcsim.harness.evaluate.clearance.point_margins` (docs/clearance.md): the
    disk margins are balanced (σ = 0); ``min_disk_margin`` is the multiloop one (simultaneous
    perturbations at every working surface), ``min_loop_disk_margin`` the least loop-at-a-time
    one; ``min_gain_margin_db`` the least classical gain margin of any loop, either way;
    ``min_nichols_clearance`` ≥ 1 when every Nichols locus avoids the exclusion zone; the
    ``*_met`` flags are the clearance criteria, every law judged (``criterion_met``: all three);
    ``not_met`` names each law that misses one, and which (``after_fault: eigenvalue``).
    """

    point: str
    linearisation: str
    laws: list[str]
    worst_law: str | None
    min_disk_margin: float | None
    min_disk_gain_margin_db: float | None
    min_disk_phase_margin_deg: float | None
    min_loop_disk_margin: float | None
    min_gain_margin_db: float | None
    min_phase_margin_deg: float | None
    min_nichols_clearance: float | None
    max_real_eig_radps: float | None
    min_damping: float | None
    eigenvalue_met: bool
    loops_met: bool
    multiloop_met: bool
    criterion_met: bool
    not_met: list[str]


@dataclass(frozen=True)
class RunMargins:
    """The linear prediction beside the run: margins at the plant's trim and at the final state.

    ``trim`` judges every law of the schedule (nominal, after the fault, each iterate, the
    accommodated law); ``recovered`` the law in force at the last sample, at that state (None on
    JSBSim, whose linearisation is at its trim only).
    """

    trim: PointMargins
    recovered: PointMargins | None = field(metadata=_OMIT)
    min_disk_margin: float | None = None
    criterion_met: bool = False


@dataclass(frozen=True)
class RunMetrics:
    """Everything ``metrics.json`` holds about one run.

    The steady-state fields, ``peaks``, ``extrema``, ``samples`` and ``accommodation`` are None for
    a run that recorded no finite row; ``post_fault`` for a run without a fault; ``diagnosis``
    without the estimator; ``roc`` without the GLR diagnoser; ``margins`` unless the scenario asks
    for them (``output.margins``).
    """

    scenario: str
    plant: str
    law: str  # controller.law: sdre, indi or python (a user's law)
    strategy: str
    status: str
    reason: str
    t_end_s: float | None
    steady_window_s: list[float | None] | None = field(default=None, metadata=_OMIT)
    steady_U_fps: float | None = field(default=None, metadata=_OMIT)
    steady_error: SteadyError | None = field(default=None, metadata=_OMIT)
    steady_tracking_error: PerOutput | None = field(default=None, metadata=_OMIT)
    steady_surfaces_rad: PerSurface | None = field(default=None, metadata=_OMIT)
    peaks: dict[str, Peak] | None = field(default=None, metadata=_OMIT)
    post_fault: PostFault | None = field(default=None, metadata=_OMIT)
    extrema: dict[str, Extremum] | None = field(default=None, metadata=_OMIT)
    samples: dict[str, dict[str, float | None]] | None = field(default=None, metadata=_OMIT)
    accommodation: AccommodationTimes | None = field(default=None, metadata=_OMIT)
    judgement: Verdict | None = field(default=None, metadata={**_OMIT, **_FLAT})
    diagnosis: DiagnosisScores | None = field(default=None, metadata=_OMIT)
    roc: RocScores | None = field(default=None, metadata=_OMIT)
    margins: RunMargins | None = field(default=None, metadata=_OMIT)

    @property
    def verdict(self) -> str:
        """``pass`` or ``fail``."""
        assert self.judgement is not None
        return self.judgement.verdict

    def to_dict(self) -> dict[str, Any]:
        """``metrics.json``: plain, JSON-ready values in the order written."""
        return to_json(self)


def to_json(obj: Any) -> Any:
    """A typed result as plain JSON values (non-finite numbers as None; see the module)."""
    if is_dataclass(obj):
        out: dict[str, Any] = {}
        for f in fields(obj):
            value = getattr(obj, f.name)
            if f.metadata.get("flatten"):
                if value is not None:
                    out.update(to_json(value))
            elif value is None and f.metadata.get("omit_if_none"):
                continue
            elif isinstance(obj, Verdict) and f.name == "handling" and value is None:
                out[f.name] = {}
            else:
                out[f.name] = to_json(value)
        return out
    if isinstance(obj, dict):
        return {k: to_json(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_json(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


# ----- what a run writes, from the types ---------------------------------------------------------


@dataclass(frozen=True)
class MetricPaths:
    """The dotted paths of ``metrics.json``: its values (``leaves``) and sections (``groups``)."""

    leaves: frozenset[str]
    groups: frozenset[str]

    def kind(self, path: str) -> str | None:
        """``"metric"``, ``"group"`` or None (no such path)."""
        if path in self.leaves:
            return "metric"
        return "group" if path in self.groups else None


def _keys_of(path: str, sc: Scenario) -> tuple[str, ...] | None:
    """The keys of a mapping-valued field at ``path`` (None: its values are leaves)."""
    if path in ("peaks", "post_fault.peaks"):
        return tuple(PEAK_SIGNALS)
    if path == "extrema":
        return RECORDED_SIGNALS
    if path == "samples":
        return tuple(f"{t:g}" for t in sc.output.sample_times_s)
    if path.startswith("samples."):  # one sample: every recorded signal
        return RECORDED_SIGNALS
    if path == "handling.surfaces":
        return SURFACES
    if path == "roc.rates":
        return tuple(roc_rate_key(r) for r in ROC_RATES_PER_H)
    if path == "handling.recovered.trends":
        return _trend_keys(sc)
    return None


def _trend_keys(sc: Scenario) -> tuple[str, ...]:
    """The trends a run of ``sc`` writes: the band's signals (with a band), the trajectory's."""
    keys = TREND_SIGNALS[:6] if sc.criteria.recovery is not None else ()
    return (*keys, *TREND_SIGNALS[6:])


def _value_type(tp: Any) -> Any:
    """The type a field holds when it is there: ``X | None`` is X."""
    if typing.get_origin(tp) in (Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return args[0] if len(args) == 1 else tp
    return tp


def _present(cls: type, name: str, sc: Scenario) -> bool:
    """Whether a section a run may lack is written by a finished run of ``sc``."""
    if cls is RunMetrics and name == "post_fault":
        return bool(sc.faults)
    if cls is RunMetrics and name == "diagnosis":
        return sc.diagnosis.kind in MEASURED_DIAGNOSIS_KINDS
    if cls is RunMetrics and name == "roc":
        return sc.diagnosis.kind == "glr"
    if cls is RunMetrics and name == "margins":
        return sc.output.margins
    if cls is RunMargins and name == "recovered":
        return sc.plant.type != "jsbsim"
    if cls is Handling and name == "recovery":
        return sc.criteria.recovery is not None
    if cls is Handling and name == "recovered":
        return sc.criteria.recovered is not None
    return True


def _walk(tp: Any, prefix: str, sc: Scenario, leaves: set[str], groups: set[str]) -> None:
    tp = _value_type(tp)
    if is_dataclass(tp):
        if prefix:
            groups.add(prefix.rstrip("."))
        hints = typing.get_type_hints(tp)
        for f in fields(tp):
            if not _present(tp, f.name, sc):
                continue
            here = prefix if f.metadata.get("flatten") else f"{prefix}{f.name}."
            _walk(hints[f.name], here, sc, leaves, groups)
        return
    path = prefix.rstrip(".")
    if typing.get_origin(tp) is dict:
        _, value_tp = typing.get_args(tp)
        keys = _keys_of(path, sc)
        if path.endswith("criteria") and path.count(".") == 0:
            _walk_criteria(sc, leaves, groups)
            return
        if keys is not None:
            if not keys:  # an empty mapping is written as a value, {}
                leaves.add(path)
                return
            groups.add(path)
            for k in keys:
                _walk(value_tp, f"{path}.{k}.", sc, leaves, groups)
            return
    leaves.add(path)


def _walk_criteria(sc: Scenario, leaves: set[str], groups: set[str]) -> None:
    """``criteria``: the scenario's criteria section as written (its own schema's fields)."""
    groups.add("criteria")

    def walk(node: dict, prefix: str) -> None:
        for k, v in node.items():
            if isinstance(v, dict):
                groups.add(prefix + k)
                walk(v, f"{prefix}{k}.")
            else:
                leaves.add(prefix + k)

    walk(sc.criteria.model_dump(), "criteria.")


def metric_paths(sc: Scenario) -> MetricPaths:
    """Every value and section ``metrics.json`` of a finished run of ``sc`` holds.

    Parameters
    ----------
    sc : Scenario
        A validated scenario (its faults, estimator, criteria and sample times decide which
        sections and keys a run writes).

    Returns
    -------
    MetricPaths
        The dotted paths (``post_fault.cost_J``, ``handling.surfaces.rudder.rate_limit_s``).
    """
    leaves: set[str] = set()
    groups: set[str] = set()
    _walk(RunMetrics, "", sc, leaves, groups)
    return MetricPaths(frozenset(leaves), frozenset(groups))
