"""The estimator's configuration (harness/setup/diagnoser.py): its design air from the nominal aircraft."""

from __future__ import annotations

import numpy as np
import pytest

from ftcsim.aircraft import dc8
from ftcsim.harness.plants.air import (
    dryden_parameters,
    gust_input_matrix,
    turbulence_sigma_fps,
)
from ftcsim.harness.scenario.diagnosis import DesignTurbulence
from ftcsim.harness.setup.diagnoser import design_gusts

AC = dc8.cruise(None)


X_TRIM = np.asarray(AC.trim_state, dtype=float)


SPAN_FT = float(AC.data.geometry["span_ft"])


F_WIND = gust_input_matrix(AC.derivatives)


def test_design_gusts_are_the_dryden_sigma_and_scale_at_the_nominal_condition():
    V = X_TRIM[0]
    g = design_gusts(
        DesignTurbulence(severity="moderate"), AC.altitude_ft, V, SPAN_FT, {**AC.derivatives}
    )
    sigma = turbulence_sigma_fps("moderate", AC.altitude_ft)
    np.testing.assert_allclose(g["gust_sigma"][:3], sigma, rtol=1e-12)
    par = dryden_parameters("moderate", AC.altitude_ft, V, SPAN_FT)
    assert g["gust_sigma"][3] == pytest.approx(par.sigma_p_radps, rel=1e-9)
    np.testing.assert_allclose(g["gust_tau_s"][:3], 1750.0 / V, rtol=1e-12)
    assert g["gust_tau_s"][3] == pytest.approx(4 * SPAN_FT / (np.pi * V))
    np.testing.assert_array_equal(np.array(g["gust_input"]), F_WIND)
    H = np.array(g["gust_output"])
    np.testing.assert_array_equal(H[:3, :3], -np.eye(3))  # air data: relative to the air
    assert np.count_nonzero(H) == 3
    g2 = design_gusts(
        DesignTurbulence(sigma_fps=3.0, length_ft=2500.0), 33000.0, V, SPAN_FT, AC.derivatives
    )
    assert g2["gust_sigma"][0] == 3.0 and g2["gust_tau_s"][0] == pytest.approx(2500.0 / V)
    assert design_gusts(None, 33000.0, V, SPAN_FT, AC.derivatives)["gust_sigma"] == ()


def test_the_diagnoser_knows_the_controllers_own_actuators_with_their_lags():
    from ftcsim.harness.scenario.actuators import TRANSPORT_ACTUATORS
    from ftcsim.harness.scenario.diagnosis import EstimatorDiagnosis
    from ftcsim.harness.setup.diagnoser import diagnoser_config

    acts = tuple(TRANSPORT_ACTUATORS[s] for s in ("elevator", "aileron", "rudder"))
    cfg = diagnoser_config(EstimatorDiagnosis(kind="estimator"), acts, AC)
    assert cfg.lag_s == tuple(a.lag_s for a in acts) == (0.1, 0.1, 0.1)
    assert cfg.rate_limit_radps == tuple(a.rate_limit_radps for a in acts)
    assert cfg.travel_high_rad == (0.35, 0.35, 0.55)


def test_the_glr_diagnoser_floats_a_free_surface_as_the_plant_does():
    """Its floating regressor is the plant's model, trail terms included, linearised at trim."""
    from ftcsim.aircraft.surfaces import floating_position_rad
    from ftcsim.harness.setup.diagnoser import floating_regressor

    ac = dc8.cruise(None)
    x0 = np.asarray(ac.trim_state, dtype=float)
    S = floating_regressor(float(x0[0]))
    for i, surface in enumerate(("elevator", "aileron", "rudder")):
        for j in range(1, 6):  # V W P Q R
            h = 1e-4 * (10.0 if j < 3 else 1e-2)
            xp, xm = x0.copy(), x0.copy()
            xp[j] += h
            xm[j] -= h
            slope = (
                floating_position_rad(surface, *xp[:6]) - floating_position_rad(surface, *xm[:6])
            ) / (2 * h)
            assert S[i, j] == pytest.approx(slope, rel=1e-6, abs=1e-12), (surface, j)
    assert S[2, 5] < 0.0 and S[0, 4] < 0.0  # the trail terms r l_v/U and q l_h/U are there


def test_the_stated_derivative_uncertainty_bounds_each_aerodynamic_and_control_entry():
    """±fraction × |nominal|: lateral on V, P, R rows and columns, longitudinal on U, W, Q,
    control on B at trim (source n + surface); a zero fraction states nothing."""
    from ftcsim.harness.scenario.diagnosis import ModelUncertainty
    from ftcsim.harness.setup.diagnoser import uncertainty_bounds

    A_aero = -F_WIND
    B0 = np.asarray(AC.sdc_model("consistent").B(X_TRIM), dtype=float)
    got = {(r, c): b for r, c, b in uncertainty_bounds(ModelUncertainty(lateral=0.3), AC)}
    assert got and all(r in (1, 3, 5) and c in (1, 3, 5) for r, c in got)
    assert got[(5, 1)] == pytest.approx(0.3 * abs(A_aero[5, 1]))  # N'_v
    assert got[(3, 3)] == pytest.approx(0.3 * abs(A_aero[3, 3]))  # L'_p
    assert len(got) == np.count_nonzero(A_aero[np.ix_((1, 3, 5), (1, 3, 5))])
    lon = {(r, c): b for r, c, b in uncertainty_bounds(ModelUncertainty(longitudinal=0.2), AC)}
    assert lon and all(r in (0, 2, 4) and c in (0, 2, 4) for r, c in lon)
    assert lon[(4, 2)] == pytest.approx(0.2 * abs(A_aero[4, 2]))  # M_w
    ctl = {(r, c): b for r, c, b in uncertainty_bounds(ModelUncertainty(control=0.15), AC)}
    assert ctl[(5, 8 + 2)] == pytest.approx(0.15 * abs(B0[5, 2]))  # N'_δr
    assert ctl[(2, 8 + 0)] == pytest.approx(0.15 * abs(B0[2, 0]))  # Z_δe
    assert len(ctl) == np.count_nonzero(B0)
    assert uncertainty_bounds(ModelUncertainty(), AC) == ()


def test_bias_states_sit_on_the_stated_rows_only():
    from ftcsim.controllers.residual import GLRDiagnoser
    from ftcsim.harness.scenario.actuators import TRANSPORT_ACTUATORS
    from ftcsim.harness.scenario.diagnosis import GLRDiagnosis
    from ftcsim.harness.setup.diagnoser import glr_config

    acts = tuple(TRANSPORT_ACTUATORS[s] for s in ("elevator", "aileron", "rudder"))
    d = GLRDiagnosis(kind="glr", bias_sigma={"W_fps2": 5.0, "Q_radps2": 0.2})
    cfg = glr_config(d, acts, AC, 1.0 / 60.0, 2)
    assert cfg.bias_sigma == (0.0, 0.0, 5.0, 0.0, 0.2, 0.0, 0.0, 0.0)
    diag = GLRDiagnoser(AC.sdc_model("consistent"), cfg, 1.0 / 60.0)
    assert diag._rows_b.tolist() == [2, 4]


def test_the_glr_diagnoser_reads_the_flow_relative_to_the_air():
    """Velocities less the gusts, rates less the rotational gusts, as the plant's aerodynamics
    and free surfaces see them (x̂ is ground-relative); the gusts, laid along the flight path,
    turned into the model's axes with the estimate's attitude and track."""
    from ftcsim.controllers.residual import GLRDiagnoser, path_to_stability
    from ftcsim.harness.scenario.actuators import TRANSPORT_ACTUATORS
    from ftcsim.harness.scenario.diagnosis import GLRDiagnosis
    from ftcsim.harness.setup.diagnoser import glr_config

    acts = tuple(TRANSPORT_ACTUATORS[s] for s in ("elevator", "aileron", "rudder"))
    d = GLRDiagnosis(kind="glr", design_turbulence={"severity": "moderate"})
    cfg = glr_config(d, acts, AC, 1.0 / 60.0, 2)
    diag = GLRDiagnoser(AC.sdc_model("consistent"), cfg, 1.0 / 60.0)
    rng = np.random.default_rng(3)
    s = np.zeros(diag.N)
    s[:8] = X_TRIM + rng.standard_normal(8)
    s[8 : 8 + diag.kg] = rng.standard_normal(diag.kg)
    gust = np.array(cfg.gust_C) @ s[8 : 8 + diag.kg]  # u, v, w, p, q, r gusts, path axes
    R = path_to_stability(s[:8])
    gust = np.concatenate([R @ gust[:3], R @ gust[3:]])
    x_air = diag.air_relative(s)
    np.testing.assert_allclose(x_air[:6], s[:6] - gust, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(x_air[6:], s[6:8])
    assert np.all(np.abs(gust[3:]) > 0)  # the rates' gusts are there to subtract
