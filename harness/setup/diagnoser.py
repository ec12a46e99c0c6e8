"""The controller's diagnoser, built from what the controller may know (``diagnosis: estimator``).

Builds the :class:`~ftcsim.controllers.diagnosis.SurfaceDiagnoser`'s configuration from the
scenario's ``diagnosis`` section and the controller's own knowledge — its nominal SDC model, the
aircraft's nominal geometry and trim, the actuators' travel, rate limits and lags — never from the
scenario's ``mismatch`` (the plant's air and sensors). The loop hands the diagnoser the measured
state and the commands, nothing else.

Floating regressors (the local flow angle each free surface trails, see
:mod:`ftcsim.aircraft.surfaces`): elevator α ≈ w/U0, ailerons the wing-tip helix angle
p (b/2)/U0, rudder β ≈ v/U0, all from the trim state.
"""

from __future__ import annotations

import math

import numpy as np

from ftcsim.aircraft.dc8 import Aircraft
from ftcsim.aircraft.surfaces import DC8_FLOATING, FloatingModel
from ftcsim.controllers.diagnosis import DiagnosisConfig
from ftcsim.controllers.residual import ResidualConfig
from ftcsim.harness.plants.air import (
    TURBULENCE_SCALE_FT,
    DrydenParameters,
    DrydenTurbulence,
    dryden_parameters,
    gust_input_matrix,
)
from ftcsim.harness.runtime.errors import InputError
from ftcsim.harness.scenario.actuators import Actuator
from ftcsim.harness.scenario.diagnosis import (
    DesignTurbulence,
    EstimatorDiagnosis,
    GLRDiagnosis,
    ModelUncertainty,
)
from ftcsim.harness.scenario.record import GUST_STATES
from ftcsim.harness.scenario.sensors import delay_periods

__all__ = [
    "design_gusts",
    "design_parameters",
    "servo_model",
    "diagnoser_config",
    "glr_config",
    "uncertainty_bounds",
    "floating_regressor",
]


def design_parameters(
    design: DesignTurbulence, altitude_ft: float, V_fps: float, span_ft: float
) -> DrydenParameters:
    """The Dryden parameters of a diagnoser's design turbulence at the nominal condition.

    A severity gives MIL-F-8785C's σ and scales at ``altitude_ft``; otherwise the stated σ with
    the stated scale (the MIL-F-8785C 1,750 ft above 2,000 ft when none is given).
    """
    if design.severity is not None:
        return dryden_parameters(design.severity, altitude_ft, V_fps, span_ft)
    L = TURBULENCE_SCALE_FT if design.length_ft is None else float(design.length_ft)
    return DrydenParameters(float(design.sigma_fps), L, float(V_fps), float(span_ft))


def servo_model(actuators: tuple[Actuator, ...]) -> dict[str, tuple[float, ...]]:
    """A diagnoser's nominal actuators: travel (±, from trim), rate limit and lag per surface."""
    return {
        "travel_low_rad": tuple(-a.position_limit_rad for a in actuators),
        "travel_high_rad": tuple(a.position_limit_rad for a in actuators),
        "rate_limit_radps": tuple(a.rate_limit_radps for a in actuators),
        "lag_s": tuple(a.lag_s for a in actuators),
    }


def design_gusts(
    design: DesignTurbulence | None,
    altitude_ft: float,
    V_fps: float,
    span_ft: float,
    derivatives: dict[str, float],
) -> dict[str, tuple]:
    """The estimator's gust shaping filters for a design turbulence, at the nominal condition.

    A pure function of the estimator's own tuning and the controller's nominal aircraft — never
    of the scenario's ``mismatch.turbulence`` (the plant's air). Each gust is a first-order
    Gauss–Markov process with the Dryden standard deviation (MIL-F-8785C 3.7.2, the stationary
    covariance of :class:`~ftcsim.harness.plants.air.DrydenTurbulence`'s forming filters) and its
    correlation time: u_g, v_g, w_g with τ = L/V (the first-order form of the spectra that JSBSim's
    ``milspec`` model also uses for v and w), p_g and q_g with τ = 4b/(πV), r_g with 3b/(πV) (the
    break frequencies of their spectra; q_g and r_g are modelled as independent of w_g and v_g).
    They enter the nominal model as the plant's gusts do
    (:func:`ftcsim.harness.plants.air.gust_input_matrix`: the negated aerodynamic derivative
    columns), and the air data measure the velocity relative to the air,
    y = x − [u_g v_g w_g 0 …].

    Parameters
    ----------
    design : DesignTurbulence or None
        The estimator's ``design_turbulence`` (None: still air, no gust states).
    altitude_ft, V_fps, span_ft : float
        The controller's nominal flight condition and span.
    derivatives : dict
        The nominal dimensional derivatives.

    Returns
    -------
    dict
        ``gust_input`` (8 × 6), ``gust_output`` (8 × 6), ``gust_sigma`` (6), ``gust_tau_s`` (6)
        for :class:`~ftcsim.controllers.diagnosis.DiagnosisConfig` (all empty for None).
    """
    if design is None:
        return {"gust_input": (), "gust_output": (), "gust_sigma": (), "gust_tau_s": ()}
    par = design_parameters(design, altitude_ft, V_fps, span_ft)
    k = len(GUST_STATES)
    F = gust_input_matrix(derivatives)
    H = np.zeros((8, k))
    H[0, 0] = H[1, 1] = H[2, 2] = -1.0
    # the covariance needs no random draw: the generator is never stepped here
    forming = DrydenTurbulence(par, 1.0, np.random.default_rng(0))
    sigma = np.sqrt(np.diag(forming.stationary_covariance()))
    tau_v = par.L_ft / par.V_fps
    tau_pq = 4.0 * par.span_ft / (math.pi * par.V_fps)
    tau_r = 3.0 * par.span_ft / (math.pi * par.V_fps)
    return {
        "gust_input": tuple(tuple(float(v) for v in row) for row in F),
        "gust_output": tuple(tuple(float(v) for v in row) for row in H),
        "gust_sigma": tuple(float(v) for v in sigma),
        "gust_tau_s": (tau_v, tau_v, tau_v, tau_pq, tau_pq, tau_r),
    }


def diagnoser_config(
    diagnosis: EstimatorDiagnosis, actuators: tuple[Actuator, ...], ac: Aircraft
) -> DiagnosisConfig:
    """The configuration of the scenario's diagnoser on the controller's nominal model.

    It is given the estimator's own tuning section and the controller's own knowledge, not the
    scenario: the plant's mismatch (turbulence, perturbed derivatives, sensors' true errors)
    cannot reach it.

    Parameters
    ----------
    diagnosis : EstimatorDiagnosis
        The scenario's ``diagnosis`` section (its tuning and design turbulence).
    actuators : tuple of Actuator
        The controller's own actuators (travel, rate limits and lags), elevator, aileron, rudder.
    ac : Aircraft
        The nominal aircraft (trim state, span, flight condition, derivatives).

    Returns
    -------
    DiagnosisConfig
        For a :class:`~ftcsim.controllers.diagnosis.SurfaceDiagnoser` on the nominal model.
    """
    d = diagnosis
    x_trim = np.asarray(ac.trim_state, dtype=float)
    U0 = float(x_trim[0])
    half_span_ft = 0.5 * float(ac.data.geometry["span_ft"])
    S = np.zeros((3, 8))
    S[0, 2] = 1.0 / U0  # elevator: α
    S[1, 3] = half_span_ft / U0  # ailerons: p b / (2 U0)
    S[2, 1] = 1.0 / U0  # rudder: β
    acts = actuators
    # the estimator's own design air at the nominal condition, never sc.mismatch (the plant's)
    gusts = design_gusts(
        d.design_turbulence, float(ac.altitude_ft), U0, 2.0 * half_span_ft, ac.derivatives
    )
    return DiagnosisConfig(
        measurement_sigma=d.measurement_sigma.values(),
        process_psd=d.process_psd.values(),
        **servo_model(acts),
        float_regressor=tuple(tuple(r) for r in S),
        x_ref=tuple(x_trim),
        tau_param_s=d.tau_param_s,
        tau_offset_s=d.tau_offset_s,
        sigma_eta0=d.sigma_eta0,
        sigma_offset0_rad=d.sigma_offset0_rad,
        sigma_float0=d.sigma_float0,
        chi2_threshold=d.chi2_threshold,
        persistence_s=d.persistence_s,
        warmup_s=d.warmup_s,
        min_eta_drop=d.min_eta_drop,
        min_offset_rad=d.min_offset_rad,
        min_float_gain=d.min_float_gain,
        max_eta_std=d.max_eta_std,
        eta_stuck_max=d.eta_stuck_max,
        hardover_fraction=d.hardover_fraction,
        eta_floor=d.eta_floor,
        float_z=d.float_z,
        offset_z=d.offset_z,
        eta_change=d.eta_change,
        offset_change_rad=d.offset_change_rad,
        window_s=d.window_s,
        change_persistence_s=d.change_persistence_s,
        redeclare_dwell_s=d.redeclare_dwell_s,
        **gusts,
    )


def floating_regressor(U0_fps: float, model: FloatingModel = DC8_FLOATING) -> np.ndarray:
    """The plant's floating model (:mod:`ftcsim.aircraft.surfaces`) about trim, linearised.

    δ_free = S (x − x_trim), rows elevator, aileron, rudder: −k (W + Q l_h)/U0, +k P y_a/U0,
    +k (V − R l_v)/U0 (α, β small; the trail terms r l_v/U and q l_h/U included). The arms and
    k are the nominal aircraft's estimates, the controller's own knowledge of its surfaces.

    Parameters
    ----------
    U0_fps : float
        The nominal trim speed.
    model : FloatingModel
        The nominal floating-surface constants.

    Returns
    -------
    numpy.ndarray
        S, shape (3, 8).
    """
    k, U0 = model.k_float, float(U0_fps)
    S = np.zeros((3, 8))
    S[0, 2] = -k / U0
    S[0, 4] = -k * model.l_h_ft / U0
    S[1, 3] = k * model.y_a_ft / U0
    S[2, 1] = k / U0
    S[2, 5] = -k * model.l_v_ft / U0
    return S


#: The model's lateral and longitudinal state columns (and rows): V, P, R and U, W, Q.
LATERAL_STATES = (1, 3, 5)
LONGITUDINAL_STATES = (0, 2, 4)


def uncertainty_bounds(
    uncertainty: ModelUncertainty, ac: Aircraft
) -> tuple[tuple[int, int, float], ...]:
    """The GLR threshold's stated model errors: ± a fraction of each nominal derivative.

    The aerodynamic part of the nominal model is minus the gust input matrix
    (:func:`ftcsim.harness.plants.air.gust_input_matrix`: the aerodynamics are linear in the
    air-relative velocity and rates); each of its nonzero entries in the lateral block (rows and
    columns V, P, R) is bounded by ``lateral`` × its magnitude, in the longitudinal block (U, W,
    Q) by ``longitudinal`` ×; each nonzero entry of the control matrix B at trim by ``control``
    × (source n + surface). The nominal aircraft's values only: the controller's knowledge.

    Parameters
    ----------
    uncertainty : ModelUncertainty
        The stated fractions.
    ac : Aircraft
        The nominal aircraft (derivatives, trim, control matrix).

    Returns
    -------
    tuple of (int, int, float)
        :attr:`ftcsim.controllers.residual.ResidualConfig.uncertainty_bounds`.
    """
    A_aero = -gust_input_matrix(ac.derivatives)  # (8, 6): columns U V W P Q R
    x_trim = np.asarray(ac.trim_state, dtype=float)
    B0 = np.asarray(ac.sdc_model("consistent").B(x_trim), dtype=float)
    n = len(x_trim)
    tiny = 1e-12
    out: list[tuple[int, int, float]] = []
    for frac, block in (
        (uncertainty.lateral, LATERAL_STATES),
        (uncertainty.longitudinal, LONGITUDINAL_STATES),
    ):
        if frac <= 0:
            continue
        for r in block:
            for c in block:
                v = abs(float(A_aero[r, c]))
                if v > tiny:
                    out.append((r, c, frac * v))
    if uncertainty.control > 0:
        for r in range(n):
            for j in range(B0.shape[1]):
                v = abs(float(B0[r, j]))
                if v > tiny:
                    out.append((r, n + j, uncertainty.control * v))
    return tuple(out)


def glr_config(
    diagnosis: GLRDiagnosis,
    actuators: tuple[Actuator, ...],
    ac: Aircraft,
    period_s: float,
    substeps: int,
) -> ResidualConfig:
    """The GLR diagnoser's configuration on the controller's nominal model and its declaration.

    Built from the ``diagnosis: {kind: glr}`` section (the sensors' declared grade and delay,
    the design air, the effectiveness, derivative and trim uncertainty it holds) and the
    controller's own knowledge (nominal aircraft, trim, actuators, floating model), never from
    the scenario's ``mismatch``.

    Parameters
    ----------
    diagnosis : GLRDiagnosis
        The scenario's ``diagnosis`` section.
    actuators : tuple of Actuator
        The controller's actuators (elevator, aileron, rudder).
    ac : Aircraft
        The nominal aircraft.
    period_s : float
        The control period, s.
    substeps : int
        Steps of the actuator replica per period (the simulation's servo step).

    Returns
    -------
    ResidualConfig

    Raises
    ------
    InputError
        ``diagnosis.delay_s`` not a whole number of control periods.
    """
    d = diagnosis
    steps = delay_periods(d.delay_s, period_s)
    if steps is None:
        raise InputError.at(
            "diagnosis.delay_s",
            f"{d.delay_s!r}: not a whole number of control periods ({period_s:g} s)",
            d.delay_s,
        )
    x_trim = np.asarray(ac.trim_state, dtype=float)
    U0 = float(x_trim[0])
    span = float(ac.data.geometry["span_ft"])
    gusts: dict[str, tuple] = {}
    if d.design_turbulence is not None:
        par = design_parameters(d.design_turbulence, float(ac.altitude_ft), U0, span)
        forming = DrydenTurbulence(par, period_s, np.random.default_rng(0))  # never stepped
        H = np.zeros((8, 6))
        H[0, 0] = H[1, 1] = H[2, 2] = -1.0
        gusts = {
            "gust_A": _rows(forming.A),
            "gust_B": _rows(forming.B),
            "gust_C": _rows(forming.C),
            "gust_input": _rows(gust_input_matrix(ac.derivatives)),
            "gust_output": _rows(H),
        }
    return ResidualConfig(
        measurement_sigma=d.measurement_sigma.values(),
        process_psd=d.process_psd.values(),
        **servo_model(actuators),
        x_trim=tuple(float(v) for v in x_trim),
        float_regressor=_rows(floating_regressor(U0)),
        float_lag_s=DC8_FLOATING.tau_float_s,
        bias_sigma=() if d.bias_sigma is None else d.bias_sigma.values(),
        uncertainty_bounds=(
            () if d.model_uncertainty is None else uncertainty_bounds(d.model_uncertainty, ac)
        ),
        bias_tau_s=d.bias_tau_s,
        effectiveness_uncertainty=d.effectiveness_uncertainty,
        delay_steps=steps,
        window_s=d.window_s,
        stride_s=d.stride_s,
        false_alarms_per_hour=d.false_alarms_per_hour,
        warmup_s=d.warmup_s,
        isolation_s=d.isolation_s,
        eta_change=d.eta_change,
        actuator_substeps=int(substeps),
        **gusts,
    )


def _rows(M: np.ndarray) -> tuple[tuple[float, ...], ...]:
    return tuple(tuple(float(v) for v in row) for row in np.asarray(M, dtype=float))
