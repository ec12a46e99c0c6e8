"""The moving air: Dryden and JSBSim turbulence statistics, wind trimmed in, 1−cos gusts, seeds."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from ftcsim.aircraft import dc8
from ftcsim.harness.plants.air import (
    AirMass,
    DrydenTurbulence,
    TurbulenceField,
    dryden_parameters,
    gust_input_matrix,
    gust_profile,
    ned_to_body,
    path_to_ned,
    stream,
    turbulence_sigma_fps,
)
from ftcsim.harness.plants.jsbsim import JSBSimPlant, jsbsim_turbulence_seed
from ftcsim.harness.plants.native import NativePlant
from ftcsim.harness.scenario.actuators import IDEAL_ACTUATORS
from ftcsim.harness.scenario.air import Air, GustSection, TurbulenceSection, WindSection
from ftcsim.harness.scenario.faults import SURFACES

ACTS = tuple(IDEAL_ACTUATORS[s] for s in SURFACES)
SPAN_FT = 142.3
H_FT, V_FPS = 33000.0, 824.2


@pytest.fixture(scope="module")
def ac():
    return dc8.cruise()


def test_table_sigma_at_cruise_is_mil_f_8785c_fig7():
    # linear between 25,000 and 35,000 ft of the exceedance curves 1e-2, 1e-3, 1e-5
    assert turbulence_sigma_fps("light", H_FT) == pytest.approx(2.7 + 0.8 * (0.4 - 2.7))
    assert turbulence_sigma_fps("moderate", H_FT) == pytest.approx(6.6 + 0.8 * (5.0 - 6.6))
    assert turbulence_sigma_fps("severe", H_FT) == pytest.approx(20.0 + 0.8 * (16.0 - 20.0))


def test_dryden_filters_have_the_model_sigma_and_spectrum():
    par = dryden_parameters("severe", H_FT, V_FPS, SPAN_FT)
    turb = DrydenTurbulence(par, 1.0 / 120.0, np.random.default_rng(0))
    sig = np.sqrt(np.diag(turb.stationary_covariance()))
    np.testing.assert_allclose(sig[:3], par.sigma_fps, rtol=1e-10)
    assert sig[3] == pytest.approx(par.sigma_p_radps, rel=1e-10)
    # the w filter's frequency response is MIL-F-8785C's Dryden form (one-sided, ω in rad/s):
    # Φ_w(ω) = σ² L/(π V) (1 + 3 (Lω/V)²) / (1 + (Lω/V)²)², = |H(jω)|²/π for unit-intensity noise
    L, V, s = par.L_ft, par.V_fps, par.sigma_fps
    A, B, C = turb.A, turb.B, turb.C
    for w in (0.01, 0.3, 2.0, 20.0):
        H = C[2] @ np.linalg.solve(1j * w * np.eye(8) - A, B[:, 2])
        phi = s**2 * L / (math.pi * V) * (1 + 3 * (L * w / V) ** 2) / (1 + (L * w / V) ** 2) ** 2
        assert abs(H) ** 2 / math.pi == pytest.approx(phi, rel=1e-9)


@pytest.mark.parametrize("severity", ["light", "severe"])
def test_dryden_rotational_gusts_are_frozen_field_kinematics(severity):
    """With aero rate = body rate − gust rate, a frozen field w_g(x) = w_g,cg(t + x/V) (x forward)
    meets the body with w_rel(x) = W − w_g0 − x (q + ∂w_g/∂x), so q_g = −∂w_g/∂x = −(s/V) w_g, and
    v_rel(x) = V − v_g0 + x (r − ∂v_g/∂x), so r_g = +(s/V) v_g; MIL-F-8785C lags each over the
    tail (4b/πV, 3b/πV). q_g and r_g come from w_g's and v_g's noise alone."""
    par = dryden_parameters(severity, H_FT, V_FPS, SPAN_FT)
    turb = DrydenTurbulence(par, 1.0 / 120.0, np.random.default_rng(0))
    V, b = par.V_fps, par.span_ft
    for w in (0.01, 0.3, 1.0, 3.6, 20.0, 200.0):
        H = turb.C @ np.linalg.solve(1j * w * np.eye(8) - turb.A, turb.B)
        q_over_w = -(1j * w / V) / (1.0 + 1j * w * 4.0 * b / (math.pi * V))
        r_over_v = (1j * w / V) / (1.0 + 1j * w * 3.0 * b / (math.pi * V))
        assert H[4, 2] / H[2, 2] == pytest.approx(q_over_w, rel=1e-9), w
        assert H[5, 1] / H[1, 1] == pytest.approx(r_over_v, rel=1e-9), w
        np.testing.assert_array_equal(H[4, [0, 1, 3]], 0.0)
        np.testing.assert_array_equal(H[5, [0, 2, 3]], 0.0)


def test_dryden_first_samples_of_a_seed_are_pinned():
    """The scenario seed 1's stream (purpose 1) at cruise, moderate air, 120 Hz: the first three
    samples [u_g v_g w_g (ft/s), p_g q_g r_g (rad/s)], flight-path axes. A change here changes
    the air of every turbulent run and its baselines: it must be deliberate."""
    par = dryden_parameters("moderate", H_FT, V_FPS, SPAN_FT)
    turb = DrydenTurbulence(par, 1.0 / 120.0, stream(1, 1))
    pinned = [
        [0.25089791461482464, 0.11188377890598446, 0.31974072373075446,
         0.0009719392063758575, -0.0017580191983539927, 0.0007672312456155628],
        [0.5423982133760219, 0.2770121315596073, 0.8749691626401709,
         -0.000806362298831555, -0.004688732662589043, 0.0019246412954890594],
        [0.7467722687083357, -0.7310935814837642, 0.3949387364117241,
         -0.0025138672376461522, -0.0019346524978657222, -0.005443097451558524],
    ]  # fmt: skip
    got = [turb.step() for _ in range(3)]
    np.testing.assert_allclose(got, pinned, rtol=1e-9, atol=0.0)


def test_dryden_noise_factor_is_the_unique_principal_square_root():
    """The step's noise factor G: G Gᵀ = Q_d and G = Gᵀ, the one square root no eigen-solver's
    choice of signs or basis can change (an eigenvector factor V √Λ flipped a column's sign on
    another machine's LAPACK: mirror-image lateral air from the same seed)."""
    from ftcsim.harness.plants.air import _van_loan, principal_sqrt

    par = dryden_parameters("moderate", H_FT, V_FPS, SPAN_FT)
    turb = DrydenTurbulence(par, 1.0 / 120.0, np.random.default_rng(0))
    _, Qd = _van_loan(turb.A, turb.B, 1.0 / 120.0)
    G = turb._G
    np.testing.assert_allclose(G @ G.T, Qd, rtol=0, atol=1e-12 * np.max(Qd))
    np.testing.assert_array_equal(G, G.T)
    # the same matrix from eigenvectors of any sign: the factor does not move
    lam, vec = np.linalg.eigh(Qd)
    flipped = vec * np.where(np.arange(8) % 2, -1.0, 1.0)
    again = (flipped * np.sqrt(np.clip(lam, 0.0, None))) @ flipped.T
    np.testing.assert_allclose(again, principal_sqrt(Qd), rtol=0, atol=1e-15)


def _sigma_tolerance(turb: DrydenTurbulence, k: int, dt: float, n: int) -> float:
    """Standard deviation of the sample σ̂ of output k over n samples (Gaussian, exact ρ)."""
    Phi = scipy.linalg.expm(turb.A * dt)
    P = scipy.linalg.solve_continuous_lyapunov(turb.A, -turb.B @ turb.B.T)
    c = turb.C[k]
    var = c @ P @ c
    rho2, M = 0.0, np.eye(8)
    for lag in range(n):
        r = (c @ M @ P @ c) / var
        rho2 += (1.0 if lag == 0 else 2.0) * r * r
        if abs(r) < 1e-4:
            break
        M = Phi @ M
    return 0.5 * math.sqrt(2.0 * rho2 / n)  # relative std of σ̂ = ½ relative std of σ̂²


def test_dryden_sample_sigma_matches_the_model():
    # exact discretization: the statistics do not depend on the step, so a coarse one samples
    # many correlation times cheaply (80,000 steps of 0.25 s = 5.6 h of flight)
    par = dryden_parameters("moderate", H_FT, V_FPS, SPAN_FT)
    dt, n = 0.25, 80_000
    turb = DrydenTurbulence(par, dt, np.random.default_rng(7))
    y = np.array([turb.step() for _ in range(n)])[200:]  # calm start: drop 50 s
    sig_model = np.sqrt(np.diag(turb.stationary_covariance()))
    for k in range(6):
        tol = 4.0 * _sigma_tolerance(turb, k, dt, len(y))
        assert tol < 0.03  # the test can tell a few percent
        assert y[:, k].std() == pytest.approx(sig_model[k], rel=tol), k


def _frozen_jsbsim(air: Air, dt_s: float = 1.0 / 120.0) -> JSBSimPlant:
    """A trimmed JSBSim plant whose motion is frozen (integrators off): the air keeps moving."""
    p = JSBSimPlant(dt_s=dt_s, atmosphere=air)
    p.initialize(p.x_trim, p.trim_u_rad, ACTS)
    for kind in ("rate/rotational", "rate/translational", "position/rotational",
                 "position/translational"):  # fmt: skip
        p.fdm[f"simulation/integrator/{kind}"] = 0.0
    return p


def test_jsbsim_own_turbulence_sigma_matches_its_table():
    # JSBSim's milspec model: first-order forming filters, time constants L/V (u) and L/(2V)
    # (v, w); the relative std of a sample σ̂ is √(τ/2T): 1,200 s gives 3.0 % (u), 2.1 % (w)
    air = Air(turbulence=TurbulenceSection(severity="moderate", model="jsbsim-milspec"), seed=3)
    p = _frozen_jsbsim(air)
    fdm, n, T = p.fdm, 120 * 1200, 1200.0
    props = ("atmosphere/total-wind-north-fps", "atmosphere/total-wind-east-fps",
             "atmosphere/total-wind-down-fps")  # fmt: skip
    nodes = [fdm.get_property_manager().get_node(q) for q in props]
    y = np.empty((n, 3))
    for k in range(n):
        fdm.run()
        y[k] = [nd.get_double_value() for nd in nodes]
    p.close()
    y = y[120 * 20 :]
    sigma = turbulence_sigma_fps("moderate", H_FT)
    tau = 1750.0 / V_FPS
    for k, tc in ((0, tau), (1, tau / 2), (2, tau / 2)):
        tol = 4.0 * math.sqrt(tc / (2.0 * T))
        assert y[:, k].std() == pytest.approx(sigma, rel=tol), (k, y[:, k].std(), sigma)


@pytest.mark.parametrize("model", ["dryden", "jsbsim-milspec"])
def test_jsbsim_turbulence_same_seed_same_bits_other_seed_differs(model):
    def run(seed: int) -> np.ndarray:
        turb = TurbulenceSection(severity="severe", model=model)
        p = JSBSimPlant(atmosphere=Air(turbulence=turb, seed=seed))
        p.initialize(p.x_trim, p.trim_u_rad, ACTS)
        p.advance(p.trim_u_rad, 240)
        out = np.array(p.sample())
        p.close()
        return out

    # 0 and 1: JSBSim's engine (minstd_rand0) takes a raw seed 0 as 1; mapped, they differ
    a, b, c = run(0), run(0), run(1)
    assert a.tobytes() == b.tobytes()
    assert np.max(np.abs(a[:8] - c[:8])) > 1e-3


def test_jsbsim_turbulence_seed_is_a_nonzero_engine_state():
    seeds = [0, 1, 2, 3, 2**31 - 2, 2**31 - 1]
    mapped = [jsbsim_turbulence_seed(s) for s in seeds]
    assert all(1 <= m <= 2**31 - 2 for m in mapped)  # minstd_rand0's nonzero states
    assert len(set(mapped)) == len(seeds)
    assert mapped == [jsbsim_turbulence_seed(s) for s in seeds]  # a pure function of the seed


def _wind_history(air: Air, steps: int = 60) -> tuple[np.ndarray, JSBSimPlant]:
    """Total wind minus the steady wind (NED, ft/s) over ``steps`` frozen steps."""
    p = _frozen_jsbsim(air)
    names = ("north", "east", "down")
    y = []
    for _ in range(steps):
        p.fdm.run()
        y.append([p.fdm[f"atmosphere/total-wind-{a}-fps"] for a in names])
    return np.array(y) - np.array(air.wind_ned_fps), p


def test_jsbsim_own_turbulence_in_still_air_is_not_turned_by_the_trim_residue():
    # JSBSim's own models (turbulence model jsbsim-*): run_ic leaves FGWinds a roundoff wind (a few ulps of Vt) whose sign used to set ψ_w, the
    # azimuth u_g and v_g are turned by: in still air ψ_w follows the rule (0 without a north
    # component), the same air as in a wind barely blowing north (ψ_w = 0), the mirror image
    # of that in a wind barely blowing south (ψ_w = π), from the first step on
    turb = TurbulenceSection(severity="moderate", model="jsbsim-milspec")
    still, p = _wind_history(Air(turbulence=turb, seed=4))
    residue = (p.fdm["ic/vw-north-fps"], p.fdm["ic/vw-east-fps"])
    # what is overridden: a few ulps, or none (it depends on the trim's last bits: since the
    # engines' Mach lapse, the default trim leaves none)
    assert max(map(abs, residue)) < 1e-9
    assert p.fdm["atmosphere/psiw-rad"] == 0.0
    assert p.fdm["atmosphere/wind-north-fps"] == 0.0  # the scenario's wind, exactly
    with pytest.raises(RuntimeError, match="starts once"):  # JSBSim keeps the filter state
        p.initialize(p.x_trim, p.trim_u_rad, ACTS)
    p.close()
    tiny = 1e-6
    north, p = _wind_history(Air(WindSection(north_fps=tiny), turbulence=turb, seed=4))
    p.close()
    south, p = _wind_history(Air(WindSection(north_fps=-tiny), turbulence=turb, seed=4))
    p.close()
    assert np.max(np.abs(still)) > 0.1
    np.testing.assert_allclose(still, north, rtol=0.0, atol=1e-5)
    np.testing.assert_allclose(still[:, :2], -south[:, :2], rtol=0.0, atol=1e-5)
    np.testing.assert_allclose(still[:, 2], south[:, 2], rtol=0.0, atol=1e-5)


def _native(ac, air: Air | None, kind: str = "nonlinear") -> NativePlant:
    f = ac.exact_model().f if kind == "nonlinear" else ac.sdc_model("consistent").f
    if air is None:
        return NativePlant(kind, f, 1.0 / 120.0)
    dry = None
    if air.turbulence is not None:
        dry = dryden_parameters(air.turbulence.severity, ac.altitude_ft, ac.U0_fps, SPAN_FT)
    return NativePlant(
        kind,
        f,
        1.0 / 120.0,
        air=AirMass(air, 1.0 / 120.0, dry),
        gust_matrix=gust_input_matrix(ac.derivatives),
    )


WIND = WindSection(north_fps=-50.0, east_fps=30.0)


@pytest.mark.parametrize("kind", ["sdc", "nonlinear"])
def test_native_wind_is_trimmed_in(ac, kind):
    p = _native(ac, Air(wind=WIND), kind)
    p.initialize(ac.trim_state, np.zeros(3), ACTS)
    x0, ex0 = p.x, p.extra_outputs()
    assert ex0["U_ground_fps"] == pytest.approx(ac.U0_fps - 50.0, abs=1e-9)
    assert ex0["V_ground_fps"] == pytest.approx(30.0, abs=1e-9)
    np.testing.assert_allclose(x0, ac.trim_state, atol=1e-9)
    p.advance(np.zeros(3), 1200)  # 10 s
    np.testing.assert_allclose(p.x, ac.trim_state, atol=1e-9)  # steady: no transient at all


def test_jsbsim_wind_is_trimmed_in():
    # in still air JSBSim drifts slowly (its altitude-dependent phugoid from the trim residual);
    # in a 58 ft/s wind the air-relative flight is the same within a small fraction of that
    def run(air):
        p = JSBSimPlant(atmosphere=air)
        p.initialize(p.x_trim, p.trim_u_rad, ACTS)
        first = np.array(p.sample())
        p.advance(p.trim_u_rad, 1200)
        out = (first, np.array(p.sample()), p.extra_names)
        p.close()
        return out

    f0, still, _ = run(None)
    f1, windy, names = run(Air(wind=WIND))
    np.testing.assert_allclose(f1[:8], f0[:8], atol=1e-9)  # air-relative start: the trim
    gu = 11 + names.index("U_ground_fps")  # after the 8 states and 3 surfaces
    assert f1[gu] == pytest.approx(f0[0] - 50.0, abs=1e-6)
    assert f1[gu + 1] == pytest.approx(30.0, abs=1e-6)
    drift = still[:8] - f0[:8]
    assert abs(drift[0]) > 0.03  # JSBSim's own drift over 10 s, for scale
    diff = windy[:8] - still[:8]
    # measured: 7e-4, 7e-5, 1.1e-4 ft/s; 3e-6 rad/s; 1.3e-5 rad (Earth rotation on the
    # crosswind ground track); an untrimmed wind would start with a 50 ft/s airspeed error
    assert abs(diff[0]) < 5e-3 and abs(diff[1]) < 5e-4 and abs(diff[2]) < 1e-3  # ft/s
    assert np.max(np.abs(diff[3:6])) < 1e-5 and np.max(np.abs(diff[6:])) < 1e-4  # rad/s, rad


def test_gust_profile_is_jsbsim_one_minus_cosine():
    g = GustSection(time_s=2.0, magnitude_fps=20.0, direction=[0, 1, 0], rise_s=1.5, hold_s=1.0,
                 decay_s=0.5)  # fmt: skip
    assert gust_profile(g, 1.99) == 0.0
    assert gust_profile(g, 2.75) == pytest.approx(0.5)
    assert gust_profile(g, 3.5) == 1.0 and gust_profile(g, 4.5) == 1.0
    assert gust_profile(g, 4.75) == pytest.approx(0.5)
    assert gust_profile(g, 5.01) == 0.0


def test_side_gust_same_on_native_and_jsbsim(ac):
    g = GustSection(time_s=1.0, magnitude_fps=20.0, direction=[0, 1, 0], frame="body", rise_s=1.0,
                 hold_s=0.5, decay_s=1.0)  # fmt: skip
    air = Air(gusts=(g,))
    nat = _native(ac, air)
    nat.initialize(ac.trim_state, np.zeros(3), ACTS)
    js = JSBSimPlant(atmosphere=air)
    js.initialize(js.x_trim, js.trim_u_rad, ACTS)
    k_v = 11 + js.extra_names.index("wind_V_fps")
    for k in range(1, 481):  # 4 s at 120 Hz
        nat.step(np.zeros(3))
        js.step(js.trim_u_rad)
        if k % 12 == 0:
            expected = 20.0 * gust_profile(g, 1.0 + (k - 1 - 120) / 120.0)
            assert nat.extra_outputs()["wind_V_fps"] == pytest.approx(expected, abs=0.05)
            assert js.sample()[k_v] == pytest.approx(expected, abs=0.05)
    js.close()


def test_native_turbulence_seeded(ac):
    def run(seed):
        p = _native(ac, Air(turbulence=TurbulenceSection(severity="severe"), seed=seed))
        p.initialize(ac.trim_state, np.zeros(3), ACTS)
        p.advance(np.zeros(3), 240)
        return p.x

    a, b, c = run(1), run(1), run(2)
    assert a.tobytes() == b.tobytes()
    assert np.max(np.abs(a - c)) > 1e-3


def test_gust_matrix_is_the_aerodynamic_derivative_columns(ac):
    # a wind equal to the velocity perturbation cancels the aerodynamics of that perturbation:
    # f(x + w, u) + F w = f(x, u) up to the inertial terms of w (here: a U gust, no rotation)
    F = gust_input_matrix(ac.derivatives)
    f = ac.exact_model().f
    x = ac.trim_state.copy()
    dx = np.array([3.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    w = np.array([3.0, 0.0, 2.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(f(x + dx, np.zeros(3)) + F @ w, f(x, np.zeros(3)), atol=1e-12)


def test_ned_to_body_is_a_rotation():
    T = ned_to_body(0.1, -0.3, 2.0)
    np.testing.assert_allclose(T @ T.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(T) == pytest.approx(1.0)


# ------------------------------------------------------------ one generator on every plant


def _frozen_native(ac, air: Air, dt_s: float = 1.0 / 120.0) -> NativePlant:
    """A native plant whose aircraft stays on its trim (no dynamics, no gust input): the air moves
    and the plant records it as it would in flight."""
    dry = None
    if air.turbulence is not None:
        dry = dryden_parameters(air.turbulence.severity, ac.altitude_ft, ac.U0_fps, SPAN_FT)
    p = NativePlant(
        "nonlinear",
        lambda x, u: np.zeros(8),
        dt_s,
        air=AirMass(air, dt_s, dry),
        gust_matrix=np.zeros((8, 6)),
    )
    p.initialize(ac.trim_state, np.zeros(3), ACTS)
    return p


_AIR_COLUMNS = ("wind_U_fps", "wind_V_fps", "wind_W_fps", "gust_P_radps", "gust_Q_radps",
                "gust_R_radps")  # fmt: skip


def _recorded_air(p, steps: int, cmd) -> np.ndarray:
    """The plant's recorded wind and gust-rate columns after each of ``steps`` steps."""
    k = [8 + 3 + p.extra_names.index(c) for c in _AIR_COLUMNS]
    out = np.empty((steps, len(k)))
    for i in range(steps):
        p.step(cmd)
        out[i] = np.asarray(p.sample())[k]
    return out


def test_both_plants_meet_the_same_air_for_a_seed(ac):
    """The generator writes its samples into JSBSim (gust-*-fps, aero/gust/*-rad_sec): a frozen
    JSBSim aircraft and a frozen native one record the same wind, step by step, and the native
    plant's gust rates (its step's mean, what its aerodynamics met) are the mean of JSBSim's at
    the step's two ends (JSBSim's frame holds the end's)."""
    air = Air(turbulence=TurbulenceSection(severity="moderate"), seed=5)
    nat = _recorded_air(_frozen_native(ac, air), 600, np.zeros(3))
    p = _frozen_jsbsim(air)
    js = _recorded_air(p, 600, p.trim_u_rad)
    p.close()
    assert np.max(np.abs(nat[:, :3])) > 1.0  # the air moves
    # JSBSim's trim α0 (≈ 3e-4 rad here) turns its body axes against the native plant's
    np.testing.assert_allclose(js[:, :3], nat[:, :3], rtol=0.0, atol=2e-3)
    js[:, 3:] = 0.5 * (np.vstack([np.zeros(3), js[:-1, 3:]]) + js[:, 3:])
    np.testing.assert_allclose(js[:, 3:], nat[:, 3:], rtol=0.0, atol=1e-6)
    assert np.max(np.abs(js - nat) / np.abs(nat).max(axis=0)) < 1e-3


# The discretization is exact: the statistics do not depend on the step, so a coarse one (20 Hz)
# samples 1,200 s of air cheaply.
_SIGMA_DT_S, _SIGMA_T_S = 0.05, 1200.0


def _stationary_sigma(y: np.ndarray, air: Air, ac, rates_step_mean: bool) -> None:
    """σ_u, σ_v, σ_w and σ_p of the recorded air against the Dryden formulas (MIL-F-8785C).

    σ_u = σ_v = σ_w = σ of Fig. 7; σ_p² = ∫ Φ_p dω with Φ_p = σ_w² 0.8 (πL/4b)^(1/3) /
    (L V (1 + (4bω/πV)²)): σ_p = σ_w √(0.8 π² (πL/4b)^(1/3) / (8 L b)). A step's mean of two
    samples ρ apart in correlation has σ √((1 + ρ) / 2) (the native plants record the gust rates
    their step met, the step's mean: at this 0.05 s step ρ_p = 0.80, σ 5 % below σ_p).
    Tolerance: four standard errors of the sample σ from the model's exact autocorrelation.
    """
    par = dryden_parameters(air.turbulence.severity, H_FT, ac.U0_fps, SPAN_FT)
    L, b, sig = par.L_ft, par.span_ft, par.sigma_fps
    sigma_p = sig * math.sqrt(0.8 * math.pi**2 * (math.pi * L / (4 * b)) ** (1 / 3) / (8 * L * b))
    turb = DrydenTurbulence(par, _SIGMA_DT_S, np.random.default_rng(0))
    if rates_step_mean:
        P = scipy.linalg.solve_continuous_lyapunov(turb.A, -turb.B @ turb.B.T)
        c = turb.C[3]
        rho_p = c @ scipy.linalg.expm(turb.A * _SIGMA_DT_S) @ P @ c / (c @ P @ c)
        sigma_p *= math.sqrt(0.5 * (1.0 + rho_p))
    for k, expected in ((0, sig), (1, sig), (2, sig), (3, sigma_p)):
        tol = 4.0 * _sigma_tolerance(turb, k, _SIGMA_DT_S, len(y))
        assert tol < 0.13  # the test can tell σ_u from 1.15 σ_u, σ_p from 1.05 σ_p
        assert y[:, k].std() == pytest.approx(expected, rel=tol), (k, y[:, k].std(), expected)


def test_native_turbulence_sigma_is_dryden(ac):
    air = Air(turbulence=TurbulenceSection(severity="moderate"), seed=3)
    n = round(_SIGMA_T_S / _SIGMA_DT_S)
    y = _recorded_air(_frozen_native(ac, air, _SIGMA_DT_S), n, np.zeros(3))[400:]  # calm start
    _stationary_sigma(y, air, ac, rates_step_mean=True)


def test_jsbsim_turbulence_sigma_is_dryden(ac):
    # the default model on JSBSim: the generator's air, JSBSim's own turbulence off
    air = Air(turbulence=TurbulenceSection(severity="moderate"), seed=3)
    p = _frozen_jsbsim(air, _SIGMA_DT_S)
    assert p.fdm["atmosphere/turb-type"] == 0.0
    y = _recorded_air(p, round(_SIGMA_T_S / _SIGMA_DT_S), p.trim_u_rad)[400:]
    p.close()
    _stationary_sigma(y, air, ac, rates_step_mean=False)


def test_jsbsim_aerodynamics_take_rates_against_the_gust_rates():
    """The generated DC-8 subtracts aero/gust/<axis>-rad_sec from JSBSim's aerodynamic rates:
    a pitch gust q_g moves the pitching moment by −q̄ S c̄ Cm_q (c̄/2V) q_g, a yaw gust the
    yawing moment by −q̄ S b Cn_r (b/2V) r_g (body = the data's stability axes)."""
    from ftcsim.aircraft.data import load_aircraft_data

    c = load_aircraft_data().coefficients
    p = _frozen_jsbsim(Air(turbulence=TurbulenceSection(severity="light"), seed=1))
    fdm = p.fdm

    def moments(qg: float, rg: float) -> tuple[float, float]:
        p.turbulence = None  # hold the generator: the rates below are the only gusts
        fdm["atmosphere/gust-north-fps"] = fdm["atmosphere/gust-east-fps"] = 0.0
        fdm["atmosphere/gust-down-fps"] = 0.0
        fdm["aero/gust/p-rad_sec"], fdm["aero/gust/q-rad_sec"] = 0.0, qg
        fdm["aero/gust/r-rad_sec"] = rg
        fdm.run()
        return fdm["aero/moment/pitch_lbsft"], fdm["aero/moment/yaw_lbsft"]

    m0, n0 = moments(0.0, 0.0)
    m1, n1 = moments(0.01, -0.02)
    qS, V = fdm["aero/qbar-psf"] * fdm["metrics/Sw-sqft"], fdm["velocities/vt-fps"]
    cbar, b = fdm["metrics/cbarw-ft"], fdm["metrics/bw-ft"]
    assert m1 - m0 == pytest.approx(-qS * cbar * c["Cm_q"] * cbar / (2 * V) * 0.01, rel=1e-6)
    assert n1 - n0 == pytest.approx(-qS * b * c["Cn_r"] * b / (2 * V) * -0.02, rel=1e-6)
    p.close()


@pytest.mark.parametrize("wind_ned", [(30.0, 30.0), (0.0, 50.0)])
def test_turbulence_is_laid_along_the_flight_path_and_centred_on_the_step(ac, wind_ned):
    """Heading 45° through the air (ground velocity = the air-relative one along 45° plus the
    wind): u_g lies along that track, v_g to its right, so the body axes meet [u_g, v_g, w_g]
    and [p_g, q_g, r_g] as generated, whatever the wind. (Laid along the wind's azimuth with a
    transposed rotation, as JSBSim does, u_g would land at −45° for the first wind, north for the
    second.) The step's dynamics meet the mean of the generator's samples at the step's two ends
    (held over the step, the end's sample would lead the air by half a step); the wind the next
    measurement meets is the end's."""
    spec = Air(WindSection(north_fps=wind_ned[0], east_fps=wind_ned[1]),
               turbulence=TurbulenceSection(severity="severe"), seed=2)  # fmt: skip
    par = dryden_parameters("severe", H_FT, V_FPS, SPAN_FT)
    air = AirMass(spec, 1.0 / 120.0, par)
    psi = math.radians(45.0)
    Tl2b = ned_to_body(0.0, 0.0, psi)
    ground_body = np.array([V_FPS, 0.0, 0.0]) + Tl2b @ np.array([*wind_ned, 0.0])
    steady_body = Tl2b @ np.array([*wind_ned, 0.0])
    before = np.zeros(6)  # the generator starts calm
    for _ in range(50):
        w = air.step(0.0, 0.0, 0.0, psi, ground_body, ground_body - Tl2b @ air.wind_ned)
        end = air.turbulence.path_sample
        mean = 0.5 * (before + end)
        np.testing.assert_allclose(w[:3] - steady_body, mean[:3], rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(w[3:], mean[3:], rtol=0.0, atol=1e-15)
        np.testing.assert_allclose(Tl2b @ air.wind_ned - steady_body, end[:3], rtol=0.0,
                                   atol=1e-12)  # fmt: skip
        before = end.copy()
    assert np.max(np.abs(air.turbulence.path_sample[:3])) > 1.0


@pytest.mark.parametrize("plant", ["nonlinear", "jsbsim"])
def test_turbulence_in_a_quartering_wind_follows_the_track_not_the_wind(ac, plant):
    """Both plants start heading north in a wind blowing towards 45°: the track through the air
    is north, so u_g is the north component of the turbulence and v_g the east one (JSBSim's own
    rule put u_g at −45°)."""
    spec = Air(WindSection(north_fps=30.0, east_fps=30.0),
               turbulence=TurbulenceSection(severity="severe"), seed=2)  # fmt: skip
    if plant == "jsbsim":
        p = _frozen_jsbsim(spec)
        field, cmd = p.turbulence, p.trim_u_rad
    else:
        p = _frozen_native(ac, spec)
        field, cmd = p._air.turbulence, np.zeros(3)
    k = [8 + 3 + p.extra_names.index(c) for c in ("wind_U_fps", "wind_V_fps", "wind_W_fps")]
    for _ in range(120):
        p.step(cmd)
        turb = np.asarray(p.sample())[k] - np.array([30.0, 30.0, 0.0])
        np.testing.assert_allclose(turb, field.path_sample[:3], rtol=0.0, atol=2e-3)
    assert np.max(np.abs(field.path_sample[:2])) > 1.0
    p.close()


def test_jsbsim_plant_in_the_generators_air_starts_again_with_the_same_air():
    # JSBSim's own models keep their filter state through run_ic (a plant starts once); the
    # generator is rewound at every initialize, so a second start repeats the first (to the
    # ≈ 1e-15 a re-initialized JSBSim repeats still air to: its α̇ after run_ic still carries
    # the previous frame's accelerations, docs/jsbsim-model.md)
    p = JSBSimPlant(atmosphere=Air(turbulence=TurbulenceSection(severity="severe"), seed=8))
    runs = []
    for _ in range(2):
        p.initialize(p.x_trim, p.trim_u_rad, ACTS)
        p.advance(p.trim_u_rad, 240)
        runs.append(np.array(p.sample()))
    p.close()
    np.testing.assert_allclose(runs[1], runs[0], rtol=1e-12, atol=1e-12)
    assert abs(runs[0][0] - p.x_trim[0]) > 1e-2  # the air moved the aircraft


def test_the_turbulence_step_in_floats_is_the_matrix_step():
    # JSBSim's per-frame call builds no arrays; it must be the native plants' step to rounding
    par = dryden_parameters("moderate", H_FT, V_FPS, SPAN_FT)
    a, b = TurbulenceField(par, 1.0 / 120.0, 5), TurbulenceField(par, 1.0 / 120.0, 5)
    rng = np.random.default_rng(2)
    for _ in range(600):  # more than one block of the generator
        th, ph, ps, track = rng.uniform(-1.0, 1.0, 4) * np.array([0.5, 1.0, 3.0, 3.0])
        gust_ned, _, _ = a.step(ned_to_body(th, ph, ps), track)
        floats = b.step_euler(th, ph, ps, track)
        pqr = ned_to_body(th, ph, ps) @ path_to_ned(track) @ a.path_sample[3:]
        np.testing.assert_allclose(floats[:3], gust_ned, rtol=0, atol=1e-13)
        np.testing.assert_allclose(floats[3:], pqr, rtol=0, atol=1e-15)
        assert np.array_equal(a.path_sample, b.path_sample)
        assert np.array_equal(a.path_mean, b.path_mean)
