"""The residual test's pieces: the χ² tails, the counted degrees of freedom, the floating model."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import scipy.stats

from ftcsim.aircraft import dc8
from ftcsim.controllers.model import LTIModel
from ftcsim.controllers.residual import (
    FloatingFaultModel,
    GLRDiagnoser,
    ResidualConfig,
    chi2_logsf,
    path_to_stability,
    threshold,
)
from ftcsim.controllers.residual import tests_per_hour as n_tests_per_hour

AC = dc8.cruise(None)


@pytest.mark.parametrize("dof", [1, 2])
@pytest.mark.parametrize("g", [0.0, 0.5, 10.0, 100.0, 700.0, 1400.0])
def test_the_log_tail_is_the_chi2_one_far_beyond_underflow(g, dof):
    assert chi2_logsf(g, dof) == pytest.approx(scipy.stats.chi2.logsf(g, dof), rel=1e-6, abs=1e-9)


def test_the_threshold_is_the_union_bound_for_the_stated_rate():
    n = n_tests_per_hour(2.0, 0.25, 3)
    assert n == 3600.0 / 0.25 * 8 * 5 * 3
    for dof in (1, 2):
        h = threshold(0.01, dof, n)
        assert scipy.stats.chi2.sf(h, dof) * n == pytest.approx(0.01)


def _lti_diagnoser(**kw) -> GLRDiagnoser:
    A = -np.eye(2)
    B = np.eye(2)
    model = LTIModel(A, B, np.eye(2))
    cfg = dict(
        measurement_sigma=(0.01, 0.01),
        process_psd=(1e-6, 1e-6),
        travel_low_rad=(-0.5, -0.5),
        travel_high_rad=(0.5, 0.5),
        rate_limit_radps=(1e3, 1e3),
        lag_s=(0.0, 0.0),
        x_trim=(0.0, 0.0),
        float_regressor=((0.0, 0.0), (0.0, 0.0)),
        warmup_s=0.0,
    )
    cfg.update(kw)
    return GLRDiagnoser(model, ResidualConfig(**cfg), 0.05)


def test_collinear_regressors_count_as_one_degree_of_freedom():
    """With a constant command −a and 1 are collinear: the stuck hypothesis has rank 1."""
    d = _lti_diagnoser()
    J = np.array([[4.0, -4.0], [-4.0, 4.0]])  # columns −a and 1 with a ≡ 1
    _, r, _ = d._glr(J, np.array([2.0, -2.0]), np.diag(J))
    assert r == 1
    J2 = np.array([[4.0, 1.0], [1.0, 4.0]])
    _, r2, _ = d._glr(J2, np.array([2.0, -2.0]), np.diag(J2))
    assert r2 == 2


def test_the_composite_null_allows_the_stated_effectiveness_error():
    """A loss of ν ≤ ν0 scores nothing; beyond it the statistic is the distance from ν0."""
    d = _lti_diagnoser(effectiveness_uncertainty=0.3)
    J = np.array([[100.0]])
    for nu in (-0.5, 0.0, 0.3):
        assert d._glr(J, J @ np.array([nu]), np.diag(J))[0] == pytest.approx(0.0)
    g, r, _ = d._glr(J, J @ np.array([0.8]), np.diag(J))
    assert r == 1 and g == pytest.approx(100.0 * 0.5**2)


def test_a_lost_surface_of_a_linear_model_is_declared_with_its_effectiveness():
    d = _lti_diagnoser()
    rng = np.random.default_rng(0)
    x = np.zeros(2)
    u = np.zeros(2)
    decl = None
    for k in range(200):
        t = 0.05 * k
        y = x + 0.01 * rng.standard_normal(2)
        new = d.step(t, y, u if k else None)
        decl = decl or new
        u = np.array([0.1 * np.sign(np.sin(t * 3.0)), 0.05 * np.sign(np.sin(t * 2.0))])
        eff = u * np.array([1.0, 0.4 if t >= 4.0 else 1.0])  # the second surface: η 0.4
        for _ in range(
            10
        ):  # the truth, finely integrated (no servo: lag 0, no rate limit to speak of)
            x = x + 0.005 * (-x + eff)
    assert decl is not None and decl.surface == 1 and decl.kind == "loss"
    assert 4.0 < decl.time_s < 8.0 and decl.onset_s >= 4.0  # an onset after the fault
    assert decl.eta == pytest.approx(0.4, abs=0.1)


def test_a_floating_surface_is_handed_over_in_a_of_x():
    model = AC.sdc_model("consistent")
    x0 = np.asarray(AC.trim_state, dtype=float)
    S = np.zeros(8)
    S[1] = 0.5 / x0[0]
    fm = FloatingFaultModel(model, {2: S}, x0)
    x = x0.copy()
    x[1] = 10.0
    lhs = fm.A(x) @ x + fm.d
    rhs = model.A(x) @ x + model.d + model.B(x)[:, 2] * float(S @ (x - x0))
    np.testing.assert_allclose(lhs, rhs, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(fm.B(x), model.B(x))


@pytest.mark.parametrize(
    ("name", "value"),
    [("window_s", 0.1), ("effectiveness_uncertainty", 1.0), ("delay_steps", -1),
     ("false_alarms_per_hour", 0.0), ("eta_change", 0.0),
     ("uncertainty_bounds", ((0, 4, 1.0),)), ("uncertainty_bounds", ((0, 0, -1.0),)),
     ("uncertainty_bounds", ((2, 0, 1.0),))],
)  # fmt: skip
def test_bad_configuration_names_the_field(name, value):
    with pytest.raises(ValueError, match=f"ResidualConfig.{name}"):
        _lti_diagnoser(**{name: value})


def test_the_robust_statistic_is_the_distance_less_the_largest_shift():
    """√g_rob = √g − Σ c_j ‖Λ^-½ Vᵀ J_fu,j‖ (section 4), never below zero."""
    d = _lti_diagnoser(uncertainty_bounds=((0, 0, 1.0), (1, 1, 0.5)))
    J = np.array([[100.0]])
    z = J @ np.array([0.5])  # √g = 5
    Ju = np.array([[20.0, -4.0]])  # whitened shifts 2 and 0.4: β = 1·2 + 0.5·0.4 = 2.2
    g, r, theta = d._glr(J, z, np.diag(J), Ju)
    assert r == 1 and theta[0] == pytest.approx(0.5)
    assert g == pytest.approx((5.0 - 2.2) ** 2)
    assert d._glr(J, z, np.diag(J), 3.0 * Ju)[0] == 0.0  # a shift beyond √g: nothing left
    assert d._glr(J, z, np.diag(J))[0] == pytest.approx(25.0)  # no stated error: g itself


def _fly_lti(d: GLRDiagnoser, A_true: np.ndarray, eta_1_after_s: float = np.inf):
    """A closed loop on a linear plant (u = −2 x + a square wave), the diagnoser watching."""
    rng = np.random.default_rng(1)
    x = np.array([0.3, -0.2])
    u = np.zeros(2)
    out = []
    for k in range(240):
        t = 0.05 * k
        y = x + 0.01 * rng.standard_normal(2)
        new = d.step(t, y, u if k else None)
        if new is not None:
            out.append(new)
        ref = np.array([0.1 * np.sign(np.sin(t * 3.0)), 0.05 * np.sign(np.sin(t * 2.0))])
        u = np.clip(-2.0 * y + ref, -0.5, 0.5)
        eff = u * np.array([1.0, 0.0 if t >= eta_1_after_s else 1.0])
        for _ in range(10):
            x = x + 0.005 * (A_true @ x + eff)
    return out


def test_a_derivative_error_within_the_stated_bound_raises_no_alarm_and_a_loss_is_still_seen():
    """The plant's A[0, 0] is −2 for the model's −1: with no bound stated (or one on another
    entry) the healthy surface 0 is declared faulty; with |ΔA[0, 0]| ≤ 1 stated, nothing is;
    and surface 1's loss at 5 s is still declared, on its surface, as a loss.
    """
    A_true = np.array([[-2.0, 0.0], [0.0, -1.0]])
    for bounds in ((), ((1, 1, 1.0),)):
        plain = _fly_lti(_lti_diagnoser(uncertainty_bounds=bounds), A_true)
        assert plain and plain[0].surface == 0  # the derivative error reads as a fault
    robust = _lti_diagnoser(uncertainty_bounds=((0, 0, 1.0),))
    assert _fly_lti(robust, A_true) == []
    lost = _fly_lti(_lti_diagnoser(uncertainty_bounds=((0, 0, 1.0),)), A_true, 5.0)
    assert lost and (lost[0].surface, lost[0].kind) == (1, "loss") and lost[0].time_s > 5.0


# -- the design turbulence in the filter's model ----------------------------------------------


@pytest.fixture(scope="module")
def severe_filter() -> GLRDiagnoser:
    """The DC-8's GLR diagnoser designed for severe air, as a run builds it."""
    from conftest import scenario
    from test_harness_loop_runner_glr import GLR_AIR

    from ftcsim.harness.setup.build import prepare

    sc = scenario(GLR_AIR, diagnosis={"design_turbulence": {"severity": "severe"}})
    d = prepare(sc).new_diagnoser()
    assert isinstance(d, GLRDiagnoser) and d.kg > 0
    return d


def _gusts_state(d: GLRDiagnoser, seed: int, scale: float) -> np.ndarray:
    """A gust state ξ drawn from the forming filters' stationary covariance, times ``scale``."""
    Ag, Bg = np.array(d.config.gust_A), np.array(d.config.gust_B)
    Pg = scipy.linalg.solve_continuous_lyapunov(Ag, -Bg @ Bg.T)
    lam, V = np.linalg.eigh(0.5 * (Pg + Pg.T))
    root = V * np.sqrt(np.clip(lam, 0.0, None))
    return scale * root @ np.random.default_rng(seed).standard_normal(d.kg)


def _predicted_change(d: GLRDiagnoser, x: np.ndarray, xi: np.ndarray) -> np.ndarray:
    """What the gusts ξ add to the filter's one-period prediction from x (replica at rest)."""
    zeros_n, zeros_m = np.zeros(d.n), np.zeros(d.m)
    d._reset_state()
    with_gusts = d._propagate(x, zeros_m, xi, zeros_n, zeros_m)[0]
    d._reset_state()
    still = d._propagate(x, zeros_m, np.zeros(d.kg), zeros_n, zeros_m)[0]
    return with_gusts - still


def test_the_path_axes_are_the_plants_turned_by_attitude_and_track():
    from ftcsim.harness.plants.air import ned_to_body, path_to_ned, track_azimuth_rad

    rng = np.random.default_rng(4)
    assert np.array_equal(path_to_stability(np.array(AC.trim_state)), np.eye(3))
    for _ in range(20):
        U, V, W = 800.0 + 50.0 * rng.standard_normal(), *(40.0 * rng.standard_normal(2))
        th, ph, psi = rng.uniform(-0.6, 0.6), rng.uniform(-1.0, 1.0), rng.uniform(-3.0, 3.0)
        Tl2b = ned_to_body(th, ph, psi)
        plant = Tl2b @ path_to_ned(track_azimuth_rad(Tl2b.T @ [U, V, W], (0.0, 0.0, 0.0)))
        x = np.array([U, V, W, 0.0, 0.0, 0.0, th, ph])
        np.testing.assert_allclose(path_to_stability(x), plant, rtol=0.0, atol=1e-12)


def test_the_prediction_is_the_filters_own_exact_discretisation_of_the_gusts(severe_filter):
    """At trim, small gusts: the one-period prediction is Φ's, to 1e-3 (the gusts held at ξ̂
    over the period instead of their conditional mean over each substep: 4e-3)."""
    d = severe_filter
    x0 = np.array(AC.trim_state, dtype=float)
    for seed in range(3):
        xi = _gusts_state(d, seed, 1e-3)  # gusts of ~0.02 ft/s: the model linear about trim
        s = np.concatenate([np.zeros(d.n), xi, np.zeros(d.N - d.n - d.kg)])
        exact = (d.Phi @ s)[: d.n]
        got = _predicted_change(d, x0, xi)
        assert np.linalg.norm(got - exact) < 1e-3 * np.linalg.norm(exact), seed


def test_the_filter_turns_the_gusts_with_its_own_attitude(severe_filter):
    """Banked 0.3 rad: the air data it predicts and the gusts' push on the dynamics are the
    path-axis gusts turned into the model's axes (a vertical gust then also pushes sideways)."""
    d = severe_filter
    x = np.array(AC.trim_state, dtype=float)
    x[7] = 0.3
    xi = _gusts_state(d, 5, 1e-3)
    s = np.concatenate([x, xi, np.zeros(d.N - d.n - d.kg)])
    R = path_to_stability(x)
    g = np.array(d.config.gust_C) @ xi
    gb = np.concatenate([R @ g[:3], R @ g[3:]])
    Hg = np.array(d.config.gust_output)
    np.testing.assert_allclose(d.predicted_measurement(s), x + Hg @ gb, rtol=0, atol=1e-12)
    air = x + Hg @ gb
    air[3:6] -= gb[3:6]
    np.testing.assert_allclose(d.air_relative(s), air, rtol=0, atol=1e-12)
    # the push over one period, to first order in T: T F_g g (the model's own response to it
    # over 1/60 s is a few per cent; measured 4 % on the lateral rows, 8 % overall). Unturned,
    # the lateral rows V, P, R would be 150 % off (V of the other sign)
    push = d.T * np.array(d.config.gust_input) @ gb
    got = _predicted_change(d, x, xi)
    assert np.linalg.norm(got - push) < 0.12 * np.linalg.norm(push)
    lat = [1, 3, 5]
    assert np.linalg.norm((got - push)[lat]) < 0.15 * np.linalg.norm(push[lat])
