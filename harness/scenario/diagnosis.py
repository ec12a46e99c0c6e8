"""How a run diagnoses its faults: the scenario's ``diagnosis:`` section.

``assumed`` (the paper's): the exact faulty pair is handed to the law at t_f + ``t_fdi_s`` — an
oracle, said so in every output. ``estimator``: the controller's own diagnoser finds the fault from
the measurements (:mod:`ftcsim.controllers.diagnosis`), with the tuning below; it never reads the
scenario's ``mismatch`` (the plant's air and sensors). ``glr``: Kalman innovations on the nominal
model tested by a windowed GLR whose threshold is set for a stated false-alarm rate per flight
hour (:mod:`ftcsim.controllers.residual`); its sensor grade, delay, design air and model
uncertainty are its own declaration, never the scenario's ``mismatch``.
"""

from __future__ import annotations

from typing import Annotated, Literal, Self, get_args

from pydantic import Field, model_validator

from ftcsim.fileio.schema import StrictModel
from ftcsim.harness.scenario.air import Severity

__all__ = [
    "StateVectorSection",
    "StateRateSection",
    "ModelUncertainty",
    "AssumedDiagnosis",
    "DesignTurbulence",
    "EstimatorDiagnosis",
    "GLRDiagnosis",
    "DiagnosisSection",
    "DIAGNOSIS_KINDS",
    "MEASURED_DIAGNOSIS_KINDS",
]

_Pos = Annotated[float, Field(gt=0.0)]
_NonNeg = Annotated[float, Field(ge=0.0)]
_Fraction = Annotated[float, Field(ge=0.0, le=1.0)]


class _StateOrdered(StrictModel):
    """Eight numbers, one per state (or its derivative), declared in the state order."""

    def values(self) -> tuple[float, ...]:
        """The eight numbers in the state order [U V W P Q R θ φ] (the fields' order)."""
        return tuple(getattr(self, name) for name in type(self).model_fields)


class StateVectorSection(_StateOrdered):
    """One positive number per state, named with the state's unit."""

    U_fps: _Pos
    V_fps: _Pos
    W_fps: _Pos
    P_radps: _Pos
    Q_radps: _Pos
    R_radps: _Pos
    theta_rad: _Pos
    phi_rad: _Pos


class StateRateSection(_StateOrdered):
    """One number ≥ 0 per state's derivative, named with its unit (omitted: 0)."""

    U_fps2: _NonNeg = 0.0
    V_fps2: _NonNeg = 0.0
    W_fps2: _NonNeg = 0.0
    P_radps2: _NonNeg = 0.0
    Q_radps2: _NonNeg = 0.0
    R_radps2: _NonNeg = 0.0
    theta_radps: _NonNeg = 0.0
    phi_radps: _NonNeg = 0.0


class ModelUncertainty(StrictModel):
    """The GLR diagnoser's stated derivative uncertainty: ± a fraction of each nominal value.

    ``lateral``: the lateral aerodynamic derivatives (Y_v, Y_p, Y_r, L′_v, L′_p, L′_r, N′_v, N′_p,
    N′_r: the V, P, R rows and columns of the model's aerodynamic part); ``longitudinal``: X_u,
    X_w, Z_u, Z_w, M_u, M_w, M_q (with the Ẇ terms: the U, W, Q rows and columns); ``control``:
    every entry of the control matrix B at trim. Each entry is its own unknown constant within
    ± the fraction of its nominal value; the test's threshold allows the largest shift they can
    give the statistic (:mod:`ftcsim.controllers.residual`, section 4). A user's declaration,
    never the plant's mismatch.
    """

    lateral: _Fraction = 0.0
    longitudinal: _Fraction = 0.0
    control: _Fraction = 0.0


class AssumedDiagnosis(StrictModel):
    """The paper's assumed diagnosis: the exact faulty pair at t_f + accommodation.t_fdi_s."""

    kind: Literal["assumed"]


_Frac = Annotated[float, Field(gt=0.0, lt=1.0)]


class DesignTurbulence(StrictModel):
    """The turbulence the estimator is designed for (its own tuning, not the plant's air).

    Either a MIL-F-8785C ``severity`` (σ from the exceedance table at the controller's nominal
    altitude, L = 1,750 ft) or ``sigma_fps`` with an optional ``length_ft``. The harness turns it
    into the estimator's gust shaping filters (:func:`ftcsim.harness.setup.diagnoser.design_gusts`).
    """

    severity: Severity | None = None
    sigma_fps: Annotated[float, Field(gt=0.0, le=100.0)] | None = None
    length_ft: Annotated[float, Field(gt=0.0, le=1e5)] | None = None

    @model_validator(mode="after")
    def _one_way(self) -> Self:
        if (self.severity is None) == (self.sigma_fps is None):
            raise ValueError("give either severity or sigma_fps (with an optional length_ft)")
        if self.severity is not None and self.length_ft is not None:
            raise ValueError("length_ft goes with sigma_fps; a severity uses MIL-F-8785C's 1750 ft")
        return self


class EstimatorDiagnosis(StrictModel):
    """Diagnosis from the measurements (:mod:`ftcsim.controllers.diagnosis`), with its tuning.

    The defaults suit clean sensors in still air. For real sensors give ``measurement_sigma``
    (their grade); for turbulence ``design_turbulence`` (the air the estimator is designed for:
    gust states in the filter) with a detection window ``window_s`` and the re-declaration
    hysteresis ``change_persistence_s``, ``redeclare_dwell_s``. All of it is the estimator's own
    design: it never reads ``mismatch`` (the plant's air and sensors). ``accommodation.t_fdi_s``
    is not used: the accommodation starts when the decision rule fires.
    """

    kind: Literal["estimator"]
    measurement_sigma: StateVectorSection = StateVectorSection(
        U_fps=1e-3,
        V_fps=1e-3,
        W_fps=1e-3,
        P_radps=1e-6,
        Q_radps=1e-6,
        R_radps=1e-6,
        theta_rad=1e-6,
        phi_rad=1e-6,
    )
    process_psd: StateVectorSection = StateVectorSection(  # (unit/s)² per Hz
        U_fps=1e-6,
        V_fps=1e-6,
        W_fps=1e-6,
        P_radps=1e-12,
        Q_radps=1e-12,
        R_radps=1e-12,
        theta_rad=1e-12,
        phi_rad=1e-12,
    )
    tau_param_s: Annotated[float, Field(gt=0.0, le=1e5)] = 200.0
    tau_offset_s: Annotated[float, Field(gt=0.0, le=1e5)] = 1000.0
    sigma_eta0: Annotated[float, Field(gt=0.0, le=10.0)] = 0.5
    sigma_offset0_rad: Annotated[float, Field(gt=0.0, le=1.5)] = 0.1
    sigma_float0: Annotated[float, Field(gt=0.0, le=10.0)] = 0.5
    chi2_threshold: Annotated[float, Field(gt=0.0, le=1e6)] = 30.0
    persistence_s: Annotated[float, Field(ge=0.0, le=60.0)] = 0.5
    warmup_s: Annotated[float, Field(ge=0.0, le=600.0)] = 1.0
    min_eta_drop: _Frac = 0.25
    min_offset_rad: Annotated[float, Field(gt=0.0, le=1.5)] = 0.02
    min_float_gain: Annotated[float, Field(gt=0.0, le=10.0)] = 0.15
    max_eta_std: Annotated[float, Field(gt=0.0, le=10.0)] = 0.3
    eta_stuck_max: _Frac = 0.2
    hardover_fraction: Annotated[float, Field(gt=0.0, le=1.0)] = 0.8
    eta_floor: _Frac = 0.15
    float_z: Annotated[float, Field(gt=0.0, le=100.0)] = 5.0
    offset_z: Annotated[float, Field(gt=0.0, le=100.0)] = 3.0
    eta_change: Annotated[float, Field(gt=0.0, le=1.0)] = 0.2
    offset_change_rad: Annotated[float, Field(gt=0.0, le=1.5)] = 0.03
    design_turbulence: DesignTurbulence | None = None
    window_s: Annotated[float, Field(ge=0.0, le=60.0)] = 0.0
    change_persistence_s: Annotated[float, Field(ge=0.0, le=60.0)] | None = None
    redeclare_dwell_s: Annotated[float, Field(ge=0.0, le=600.0)] = 0.0


class ActiveExcitation(StrictModel):
    """A doublet the controller adds on a surface its GLR test suspects (off unless given).

    :mod:`ftcsim.controllers.excitation`: when the undeclared surface with the lowest alarm level
    (the smallest stated rate at which one of its tests would fire) is at or below
    ``trigger_alarms_per_hour``, a doublet of ``amplitude_rad`` (each half ``width_s``) is added
    to its command, at most one every ``dwell_s``. It reads the diagnoser's statistics only.
    Defaults, measured in docs/fdi.md "Active excitation": the trigger 1000 per hour (a χ²₁ or χ²₂
    statistic at 35–39 % of its threshold at 0.01 per hour); 0.02 rad (1.15°); halves of
    1 s (the doublet fills one 2 s GLR window); one doublet per 5 s at most.
    """

    trigger_alarms_per_hour: Annotated[float, Field(gt=0.0, le=3.6e6)] = 1000.0
    amplitude_rad: Annotated[float, Field(gt=0.0, le=0.1)] = 0.02
    width_s: Annotated[float, Field(gt=0.0, le=5.0)] = 1.0
    dwell_s: Annotated[float, Field(gt=0.0, le=600.0)] = 5.0

    @model_validator(mode="after")
    def _dwell_covers_the_doublet(self) -> Self:
        if self.dwell_s < 2.0 * self.width_s:
            raise ValueError(
                f"dwell_s = {self.dwell_s!r} is shorter than the doublet (2 width_s = "
                f"{2.0 * self.width_s!r})"
            )
        return self


class GLRDiagnosis(StrictModel):
    """A residual test with a stated false-alarm rate (:mod:`ftcsim.controllers.residual`).

    Everything here is the diagnoser's own declaration: the sensors' grade (``measurement_sigma``,
    one σ per formed state) and transport delay (``delay_s``, whole control periods), the air it
    is designed for, how uncertain it holds its model (``effectiveness_uncertainty``: a healthy
    surface may be up to this much weaker; ``model_uncertainty``: ± fractions of the
    derivatives, allowed for in the threshold; ``bias_sigma``: σ of bias states on the state
    derivatives, the constant force and moment a mismatched trim leaves, estimated by the
    filter). It never reads ``mismatch``. (The residual module can also project out uncertain
    stability derivatives, ``ResidualConfig.nuisance``; it is not offered here: measured on the
    lateral ×0.7 plant it did not stop the false alarms and made the isolation unstable,
    docs/fdi.md.)
    """

    kind: Literal["glr"]
    false_alarms_per_hour: Annotated[float, Field(gt=0.0, le=3600.0)] = 0.01
    window_s: Annotated[float, Field(gt=0.0, le=30.0)] = 2.0
    stride_s: Annotated[float, Field(gt=0.0, le=5.0)] = 0.25
    isolation_s: Annotated[float, Field(ge=0.0, le=10.0)] = 0.5
    warmup_s: Annotated[float, Field(ge=0.0, le=600.0)] = 1.0
    measurement_sigma: StateVectorSection = EstimatorDiagnosis.model_fields[
        "measurement_sigma"
    ].default
    process_psd: StateVectorSection = EstimatorDiagnosis.model_fields["process_psd"].default
    delay_s: Annotated[float, Field(ge=0.0, le=2.0)] = 0.0
    design_turbulence: DesignTurbulence | None = None
    effectiveness_uncertainty: Annotated[float, Field(ge=0.0, lt=1.0)] = 0.0
    eta_change: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.2
    model_uncertainty: ModelUncertainty | None = None
    bias_sigma: StateRateSection | None = None
    bias_tau_s: Annotated[float, Field(gt=0.0, le=1e4)] = 60.0
    excitation: ActiveExcitation | None = None

    @model_validator(mode="after")
    def _stride_in_window(self) -> Self:
        if self.stride_s > self.window_s:
            raise ValueError(f"stride_s = {self.stride_s!r} exceeds window_s = {self.window_s!r}")
        ex = self.excitation
        if ex is not None and not ex.trigger_alarms_per_hour > self.false_alarms_per_hour:
            raise ValueError(
                f"excitation.trigger_alarms_per_hour = {ex.trigger_alarms_per_hour!r} is not "
                f"above false_alarms_per_hour = {self.false_alarms_per_hour!r} (a suspicion "
                "comes before the alarm)"
            )
        return self


DiagnosisSection = Annotated[
    AssumedDiagnosis | EstimatorDiagnosis | GLRDiagnosis, Field(discriminator="kind")
]
#: The tags of the diagnosis union (a validation error names them; the file does not).
DIAGNOSIS_KINDS: tuple[str, ...] = tuple(
    get_args(cls.model_fields["kind"].annotation)[0]
    for cls in (AssumedDiagnosis, EstimatorDiagnosis, GLRDiagnosis)
)
#: The kinds that diagnose from the measurements (their declarations are scored).
MEASURED_DIAGNOSIS_KINDS: tuple[str, ...] = ("estimator", "glr")
