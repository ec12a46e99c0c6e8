"""The compiled controller step against the scipy reference path: A(x) tables, T, u, fallbacks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from ftcsim.aircraft import dc8
from ftcsim.controllers.accommodation import Accommodation, AccommodationConfig, Diagnosis
from ftcsim.controllers.compiled import STATUS, CompiledFPRELaw
from ftcsim.controllers.fpre import FPRELaw
from ftcsim.controllers.integral import IntegralLaw
from ftcsim.controllers.model import LTIModel
from ftcsim.controllers.polynomial import NotPolynomialError, polynomial_form

AC = dc8.cruise()
ROOT = Path(__file__).resolve().parents[1]
SPREAD = np.array([30.0, 30.0, 30.0, 0.3, 0.3, 0.3, 0.5, 0.5])  # ft/s, rad/s, rad


def assert_law_matches_reference(
    law: CompiledFPRELaw, ref: FPRELaw, x, z, u, T_rtol: float = 1e-9, f=None
) -> None:
    """T to 1e-9 relative, u to 1e-9 of ‖G x‖ (the issue's tolerances); ``f``: the call's own."""
    u_ref = ref.control(x, z, f)
    T, T_ref = law.last_solution.T, ref.last_solution.T
    assert np.linalg.norm(T - T_ref) <= T_rtol * np.linalg.norm(T_ref)
    Gx = np.linalg.norm(ref.G @ x)
    assert np.abs(u - u_ref).max() <= 1e-9 * Gx, (u, u_ref, Gx)
    # G = R⁻¹Bᵀ T: its difference is bounded by ‖R⁻¹Bᵀ‖₂ ‖ΔT‖_F
    bound = np.linalg.norm(ref._RinvBt, 2) * np.linalg.norm(T - T_ref)
    assert np.linalg.norm(law.G - ref.G) <= 1.001 * bound + 1e-15 * np.linalg.norm(ref.G)


# -- the monomial table ---------------------------------------------------------------------------


@pytest.mark.parametrize("variant", ["consistent", "paper"])
def test_polynomial_table_reproduces_the_dc8_sdc_models(variant):
    model = AC.sdc_model(variant)
    poly = polynomial_form(model, AC.trim_state)
    assert 20 <= poly.coef.size <= 80 and poly.powers.max() == 3  # θ³ is the highest power
    rng = np.random.default_rng(3)
    for _ in range(20):
        x = AC.trim_state + rng.uniform(-1, 1, 8) * SPREAD
        A = model.A(x)
        assert np.abs(poly.A(x) - A).max() <= 1e-13 * np.abs(A).max()
    np.testing.assert_array_equal(poly.B, model.B(AC.trim_state))


def test_the_table_is_found_once_per_model_and_centre_and_shared_read_only():
    model = AC.sdc_model("consistent")
    poly = polynomial_form(model, AC.trim_state)
    assert polynomial_form(model, np.array(AC.trim_state)) is poly  # the same table, not a copy
    other = polynomial_form(model, AC.trim_state + 1.0)  # another centre: its own table
    assert other is not poly and not np.array_equal(other.center, poly.center)
    assert polynomial_form(AC.sdc_model("consistent"), AC.trim_state) is not poly  # another model
    with pytest.raises(ValueError, match="read-only"):
        poly.coef[0] = 0.0


def test_polynomial_table_of_an_lti_model_is_constant():
    rng = np.random.default_rng(0)
    model = LTIModel(rng.normal(size=(4, 4)), rng.normal(size=(4, 2)), np.eye(4))
    poly = polynomial_form(model, np.zeros(4))
    assert poly.coef.size == 0
    np.testing.assert_array_equal(poly.A(rng.normal(size=4)), model.A_matrix)


class _SinModel:
    """A(x) with sin(x0): no polynomial of any degree."""

    C = np.eye(2)
    d = np.zeros(2)

    def A(self, x):
        return np.array([[np.sin(x[0]), 1.0], [-1.0, -1.0]])

    def B(self, x):
        return np.array([[0.0], [1.0]])


class _StateDependentB(_SinModel):
    def A(self, x):
        return np.array([[x[0] ** 2, 1.0], [-1.0, -1.0]])

    def B(self, x):
        return np.array([[0.0], [1.0 + x[1]]])


class _HighDegree(_SinModel):
    def A(self, x):
        return np.array([[x[0] ** 6, 1.0], [-1.0, -1.0]])


@pytest.mark.parametrize(
    ("model", "match"),
    [(_SinModel(), "not a polynomial"), (_HighDegree(), "degree <= 4"), (_StateDependentB(), "B")],
)
def test_models_the_table_cannot_take_are_refused_with_the_reason(model, match):
    with pytest.raises(NotPolynomialError, match=match):
        polynomial_form(model, np.zeros(2))
    law = CompiledFPRELaw(model, np.eye(2), np.eye(1))
    assert not law.compiled and match.split()[0] in law.not_compiled_reason


def test_a_model_the_kernel_cannot_take_flies_newton_and_says_so():
    cfg = AccommodationConfig(strategy="none", backend="compiled")
    law = Accommodation(_SinModel(), np.eye(2), np.eye(1), cfg)
    ref = FPRELaw(_SinModel(), np.eye(2), np.eye(1), "scipy")
    x, z = np.array([0.1, -0.2]), np.zeros(2)
    np.testing.assert_allclose(law.control(0.0, x, z), ref.control(x, z), rtol=1e-12)
    (ev,) = [e for e in law.events if e.kind == "backend"]
    assert ev.data["used"] == "newton" and "not a polynomial" in ev.data["reason"]


# -- random aircraft-scaled systems ---------------------------------------------------------------


class _PolyModel:
    """A random SDC model A(x) = A0 + x0 A1 + x3 x7 A2 + x6² A3 on a badly scaled state."""

    def __init__(self, seed: int, unstable: bool) -> None:
        rng = np.random.default_rng(seed)
        n, m = 8, 3
        scale = np.array([1e3, 30.0, 30.0, 0.05, 0.05, 0.05, 0.3, 0.3])  # ft/s … rad: 1e4 apart
        M = rng.normal(size=(n, n))
        shift = np.linalg.eigvals(M).real.max() + (-0.3 if unstable else 0.5)
        Sd = np.diag(scale)
        Si = np.diag(1.0 / scale)
        self.A0 = Sd @ (M - shift * np.eye(n)) @ Si
        self.parts = [Sd @ (0.02 * rng.normal(size=(n, n))) @ Si / s for s in (1e3, 0.015, 0.09)]
        self.Bm = Sd @ rng.normal(size=(n, m)) * 0.3
        self.C = np.eye(n)[[0, 3, 4, 5]]
        self.d = Sd @ rng.normal(size=n) * 0.01
        self.scale = scale

    def A(self, x):
        P1, P2, P3 = self.parts
        return self.A0 + x[0] * P1 + (x[3] * x[7]) * P2 + (x[6] * x[6]) * P3

    def B(self, x):
        return self.Bm


@pytest.mark.parametrize("unstable", [False, True], ids=["stable", "unstable"])
@pytest.mark.parametrize("seed", range(4))
def test_compiled_law_matches_scipy_on_random_badly_scaled_systems(seed, unstable):
    model = _PolyModel(seed, unstable)
    assert (np.linalg.eigvals(model.A(np.zeros(8))).real.max() > 0) == unstable
    rng = np.random.default_rng(100 + seed)
    Q_out = np.diag(10.0 ** rng.uniform(-6, 2, 4))
    R = np.diag(10.0 ** rng.uniform(-1, 1, 3))
    law = CompiledFPRELaw(model, Q_out, R, x_probe=np.zeros(8))
    assert law.compiled, law.not_compiled_reason
    ref = FPRELaw(model, Q_out, R, "scipy")
    z = rng.normal(size=4) * model.scale[[0, 3, 4, 5]] * 0.1
    phase = rng.uniform(0, 2 * np.pi, 8)
    accepted = 0
    for k in range(40):  # a smooth path, as a control loop sees it
        x = 0.3 * model.scale * np.sin(0.05 * k + phase)
        u = law.control(x, z)
        accepted += law.last_solution.method == "compiled"
        assert_law_matches_reference(law, ref, x, z, u)
    assert accepted >= 35  # the kernel answered, not the fallback
    assert law.fallbacks == []


def test_a_per_call_f_reaches_the_kernel_and_is_restored_after():
    model = _PolyModel(2, unstable=False)
    Q_out, R = np.diag([1e-2, 1.0, 1.0, 1.0]), np.eye(3)
    law = CompiledFPRELaw(model, Q_out, R, x_probe=np.zeros(8))
    ref = FPRELaw(model, Q_out, R, "scipy")
    f_own = law.f.copy()
    z = np.zeros(4)
    rng = np.random.default_rng(7)
    for k in range(12):
        x = 0.3 * model.scale * np.sin(0.05 * k + np.arange(8))
        f = f_own + rng.normal(size=8) * 0.01 * model.scale if k % 3 else None
        u = law.control(x, z, f)
        assert law.last_solution.method == ("scipy" if k == 0 else "compiled")
        u_ref = ref.control(x, z, f)
        assert np.abs(u - u_ref).max() <= 1e-9 * np.linalg.norm(ref.G @ x), k
        # the kernel's f is the call's; a call without one gets the law's own back
        np.testing.assert_array_equal(law.plan.f, f_own if f is None else f)
    np.testing.assert_array_equal(law.f, f_own)


@pytest.mark.parametrize(
    "eta", [[1, 1, 1, 0], [1, 0, 1, 0], [0.5, 1, 0, 1]], ids=["slice", "strided", "scattered"]
)
def test_gain_of_a_law_with_failed_inputs_is_the_full_size_reference_gain(eta):
    # four inputs, so that the active rows are a slice, a strided slice, or neither
    model = _PolyModel(1, unstable=False)
    model.Bm = np.hstack([model.Bm, model.Bm[:, :1] * 0.7 + model.Bm[:, 1:2] * 0.2])
    eta = np.array(eta, dtype=float)
    Q_out, R = np.diag([1e-2, 1.0, 1.0, 1.0]), np.eye(4)
    law = CompiledFPRELaw(model, Q_out, R, eta, x_probe=np.zeros(8))
    ref = FPRELaw(model, Q_out, R, "scipy", eta)
    z = np.zeros(4)
    gains = []
    for k in range(6):  # G moves with x: a gain left from an earlier call would show
        x = 0.3 * model.scale * np.sin(0.2 * k + np.arange(8))
        u = law.control(x, z)
        assert law.last_solution.method == ("scipy" if k == 0 else "compiled")  # cold start
        assert law.G.shape == (4, 8) and not law.G[eta == 0].any()
        assert_law_matches_reference(law, ref, x, z, u)
        gains.append(law.G.copy())
    assert not np.array_equal(gains[0], gains[-1])


# -- fallbacks -----------------------------------------------------------------------------------


def test_a_failed_check_falls_back_to_scipy_and_is_an_event():
    model = AC.sdc_model("consistent")
    Q_out, R = np.diag([1e-4, 10.0, 10.0, 100.0]), np.eye(3)
    cfg = AccommodationConfig(strategy="none", backend="compiled")
    acc = Accommodation(model, Q_out, R, cfg, x_trim=AC.trim_state)
    ref = FPRELaw(model, Q_out, R, "scipy")
    z = np.array([AC.U0_fps, 0, 0, 0])
    x = AC.trim_state + np.array([5.0, 5.0, 5.0, 0.02, 0.01, 0.01, 0.0, 0.05])
    acc.control(0.0, x, z)  # cold start: a full solve, not an event
    acc.control(0.1, x, z)
    law = acc._law
    assert isinstance(law, CompiledFPRELaw) and law.last_solution.method == "compiled"
    assert not [e for e in acc.events if e.kind == "fallback"]
    # force the residual check to fail: a tolerance no T can meet
    law.plan.set_tol(0.0)
    u = acc.control(0.2, x, z)
    assert law.last_solution.method == "scipy"
    (ev,) = [e for e in acc.events if e.kind == "fallback"]
    assert ev.time_s == 0.2 and ev.data["reason"] == STATUS[5]
    np.testing.assert_allclose(u, ref.control(x, z), rtol=0, atol=1e-12 * np.abs(u).max())
    # after the full solve the warm start restarts from it and the kernel answers again
    law.plan.set_tol(1e-10)
    acc.control(0.3, x, z)
    assert law.last_solution.method == "compiled"


def test_the_acceptance_residual_is_the_stated_tolerance_within_a_factor_of_ten():
    # One Kleinman step, no refinement, from the exact T perturbed entry by entry: the residual
    # left is quadratic in the perturbation (Newton), 6.5e-10 at 1e-4 and 5.8e-11 at 3e-5. The
    # first must be refused (tol 1e-10) and flown by scipy, the second accepted: a tolerance
    # loosened ten-fold, or tightened two-fold, fails one of them (set_tol(0) tests neither).
    from ftcsim.controllers.riccati import relative_residual

    model = AC.sdc_model("consistent")
    Q_out, R = np.diag([1e-4, 10.0, 10.0, 100.0]), np.eye(3)
    x = AC.trim_state + np.array([5.0, 5.0, 5.0, 0.02, 0.01, 0.01, 0.0, 0.05])
    z = np.array([AC.U0_fps, 0, 0, 0])
    ref = FPRELaw(model, Q_out, R, "scipy")
    u_ref = ref.control(x, z)
    exact = ref.last_solution.T
    P = np.random.default_rng(0).standard_normal((8, 8))
    P = 0.5 * (P + P.T)
    residual = {}
    for eps in (1e-4, 3e-5):
        law = CompiledFPRELaw(model, Q_out, R, x_probe=AC.trim_state, max_steps=1, max_refine=0)
        assert law.plan.tol == 1e-10
        law.control(x, z)
        law.seed(exact * (1.0 + eps * P))
        u = law.control(x, z)
        residual[eps] = law.plan.outputs[0]
        sol = law.last_solution
        if eps == 1e-4:
            assert 1e-10 < residual[eps] < 1e-9
            assert sol.method == "scipy" and law.fallbacks == [STATUS[5]]
            np.testing.assert_allclose(u, u_ref, rtol=0, atol=1e-12 * np.abs(u_ref).max())
        else:
            assert 1e-11 < residual[eps] < 1e-10 and sol.method == "compiled"
            # the residual the kernel reports is the T it returns, by the reference formula
            A = model.A(x)
            E = model.B(x) @ np.linalg.solve(R, model.B(x).T)
            C = np.asarray(model.C)
            true = relative_residual(A, E, C.T @ Q_out @ C, sol.T)
            assert true == pytest.approx(residual[eps], rel=1e-3)
    assert residual[1e-4] / residual[3e-5] == pytest.approx((1e-4 / 3e-5) ** 2, rel=0.05)


def test_a_jump_the_warm_start_cannot_follow_falls_back():
    model = _PolyModel(0, unstable=True)
    Q_out, R = np.eye(4) * 1e-2, np.eye(3)
    law = CompiledFPRELaw(model, Q_out, R, x_probe=np.zeros(8))
    law.control(np.zeros(8), np.zeros(4))
    law.seed(np.zeros((8, 8)))  # T = 0 cannot stabilize an unstable open loop
    law.control(np.zeros(8), np.zeros(4))
    assert law.fallbacks == [STATUS[2]] and law.last_solution.method == "scipy"


def test_non_finite_state_takes_the_reference_path():
    model = AC.sdc_model("consistent")
    law = CompiledFPRELaw(model, np.eye(4), np.eye(3), x_probe=AC.trim_state)
    x = AC.trim_state.copy()
    law.control(x, np.zeros(4))
    x[2] = np.nan
    with pytest.raises(Exception):  # noqa: B017 - the reference path names the failure
        law.solve(x)


# -- every shipped scenario ----------------------------------------------------------------------

# every scenario file we ship (suites and campaign files are not scenarios; a campaign's base is)
SCENARIOS = sorted(
    p
    for p in (ROOT / "scenarios").glob("**/*.yaml")
    if p.parent.name not in ("suites", "campaigns")
)


def _check_scenario(path: Path, duration_s: float, every: int, T_rtol: float = 1e-9) -> None:
    """Fly the scenario's law with the compiled backend on the SDC plant and check each law step.

    At every ``every``-th control call whose law in force is a compiled per-call law, the scipy
    reference law of the same model, weights, effectiveness and f is evaluated at the same
    state: T to 1e-9, u to 1e-9 of ‖G x‖.
    """
    from ftcsim.harness.loop.runner import run_scenario
    from ftcsim.harness.scenario import load_scenario, with_plant
    from ftcsim.harness.setup import prepare

    sc = with_plant(load_scenario(path), "sdc")
    sc = sc.model_copy(update={"duration_s": duration_s})
    sc = sc.model_copy(
        update={"controller": sc.controller.model_copy(update={"backend": "compiled"})}
    )
    flown = prepare(sc).new_law()
    # with integral action the per-call laws fly the augmented model: [x; ξ], [z; 0], f + [0; z]
    integral = flown if isinstance(flown, IntegralLaw) else None
    acc = flown if integral is None else integral.accommodation
    checked = [0]

    class Lockstep:
        def __init__(self) -> None:
            self.k = 0

        def __getattr__(self, name):
            return getattr(flown, name)

        def control(self, t, x, z):
            u = flown.control(t, x, z)
            law = acc._law
            self.k += 1
            if isinstance(law, CompiledFPRELaw) and self.k % every == 0:
                assert law.compiled
                f = None
                if integral is not None:
                    aug = integral.model
                    x, z = aug.augment(x, integral.xi), aug.augment_reference(z)
                    f = law.f + aug.reference_term(z[: -aug.k])
                ref = FPRELaw(
                    law.model, law.Q_out, law.R, "scipy", law.effectiveness, law.f, x_probe=x
                )
                assert_law_matches_reference(law, ref, x, z, u, T_rtol, f)
                checked[0] += 1
            return u

    result = run_scenario(sc, progress=False, law=Lockstep())
    # a run may leave its envelope (the elevator hardover does, by design); no solve may fail
    assert result.status != "failed", result.reason
    steps = result.recorder.n
    assert checked[0] >= steps / every * 0.5
    assert not [e for e in acc.events if e.kind == "backend"]
    # a fallback (logged) is the scipy answer: rare, mostly the steps right after the switch to
    # the faulty-model law (paper-npa: 16, as many as the newton backend's full solves there)
    assert len([e for e in acc.events if e.kind == "fallback"]) <= 0.03 * steps


CI_SCENARIOS = [
    "paper/npa",
    "tuned/ideal",
    "faults/stuck-rudder-ff",
    "faults/elevator-hardover",
    "integral/engine-out-rudder-lost",
]


@pytest.mark.parametrize("name", CI_SCENARIOS)
def test_compiled_law_matches_scipy_through_a_fault(name):
    _check_scenario(ROOT / "scenarios" / f"{name}.yaml", duration_s=13.0, every=10)


@pytest.mark.nightly
@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_compiled_law_matches_scipy_on_every_shipped_scenario_every_step(path):
    # Every step of every run, the tolerances (T to 1e-9, u to 1e-9 of ‖G x‖). scipy's
    # T is the reference because it is accurate to ~1e-15 here (checked against a CARE solution
    # refined with a 40-digit residual); the kernel refines to its residual goal for that reason
    # (with tol alone, T was up to 4e-9 and u up to 1.2e-8 of ‖G x‖ off in turbulence).
    _check_scenario(path, duration_s=60.0, every=1)


def test_diagnosis_switches_to_a_compiled_faulty_model_law():
    model = AC.sdc_model("consistent")
    Q_out, R = np.diag([1e-4, 10.0, 10.0, 100.0]), np.eye(3)
    cfg = AccommodationConfig(strategy="ideal", backend="compiled", t_fdi_s=0.0)
    acc = Accommodation(model, Q_out, R, cfg, x_trim=AC.trim_state)
    z = np.array([AC.U0_fps, 0, 0, 0])
    x = AC.trim_state + np.array([5.0, 5.0, 5.0, 0.02, 0.01, 0.01, 0.0, 0.05])
    acc.control(0.0, x, z)
    acc.notify_fault(0.0, Diagnosis(np.array([1.0, 1.0, 0.0]), disturbance=0.01 * model.B(x)[:, 2]))
    for k in range(1, 5):
        u = acc.control(0.1 * k, x, z)
    law = acc._law
    assert isinstance(law, CompiledFPRELaw) and law.last_solution.method == "compiled"
    assert u[2] == 0.0 and law.G.shape == (3, 8) and not law.G[2].any()
    ref = FPRELaw(model, Q_out, R, "scipy", law.effectiveness, law.f)
    assert_law_matches_reference(law, ref, x, z, u)


# -- the Hurwitz proof ---------------------------------------------------------------------------


def test_verified_positive_definiteness_refuses_what_rounding_cannot_separate_from_zero():
    from ftcsim.controllers.compiled import _verified_pd

    L = np.zeros((3, 3))
    rng = np.random.default_rng(5)
    Qm, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    for lam_min, expected in [(1e-3, True), (1e-12, True), (1e-17, False), (0.0, False)]:
        M = Qm @ np.diag([1.0, 0.5, lam_min]) @ Qm.T
        M = 0.5 * (M + M.T)
        assert _verified_pd(M, L, 0.0) == expected, lam_min
    M = Qm @ np.diag([1.0, 0.5, -1e-3]) @ Qm.T
    assert not _verified_pd(0.5 * (M + M.T), L, 0.0)
    # a margin for an error in M itself: λ_min 1e-3 survives 1e-4, not 1e-2
    M = Qm @ np.diag([1.0, 0.5, 1e-3]) @ Qm.T
    M = 0.5 * (M + M.T)
    assert _verified_pd(M, L, 1e-4) and not _verified_pd(M, L, 1e-2)


@pytest.mark.parametrize("seed", range(4))
def test_lyapunov_certificate_proves_only_hurwitz_closed_loops(seed):
    """Y > 0 from a nearby closed loop certifies K = A − E T only when K is Hurwitz (never wrongly)."""
    from ftcsim.controllers.compiled import _certifies, _verified_pd

    rng = np.random.default_rng(seed)
    n = 8
    scale = np.array([30.0, 3.0, 3.0, 0.1, 0.1, 0.1, 0.3, 0.3])  # ft/s … rad
    D, Di = np.diag(scale), np.diag(1.0 / scale)
    M = rng.normal(size=(n, n))
    E, T, Q, L = (np.zeros((n, n)) for _ in range(4))

    def lyap_certificate(K):
        Y = scipy.linalg.solve_continuous_lyapunov(K.T, -np.eye(n))
        return np.triu(Y) + np.triu(Y, 1).T  # exactly symmetric, as the kernel's

    def proves(Y, K):
        return _verified_pd(Y, L, 0.0) and _certifies(Y, K, E, T, np.ascontiguousarray(K), Q, L)

    margin = 0.05  # the base's rightmost eigenvalue: −0.05
    base = D @ (M - (np.linalg.eigvals(M).real.max() + margin) * np.eye(n)) @ Di
    Y = lyap_certificate(base)
    assert proves(Y, base)
    proved = 0
    for shift in [0.0, 1e-9, 1e-6, 0.5 * margin, 0.999 * margin, 1.001 * margin, 2 * margin, 0.3]:
        for eps in [0.0, 1e-12, 1e-9, 1e-6, 1e-3]:
            K = base + shift * np.eye(n) + eps * D @ rng.normal(size=(n, n)) @ Di
            ok = proves(Y, K)
            assert np.linalg.eigvals(K).real.max() < 0.0 or not ok, (shift, eps)
            proved += ok
    assert proved >= 5  # and it does reach closed loops near the one it was made for
    # the Lyapunov solution of an unstable closed loop is indefinite: no certificate
    unstable = base + 2 * margin * np.eye(n)
    assert not proves(lyap_certificate(unstable), unstable)


# -- the kept Lyapunov factors, the chord steps and the start --------------------------------------


def test_the_lyapunov_operator_inverse_solves_and_refuses_a_singular_operator():
    from ftcsim.controllers.compiled import _lyapunov_factor, _lyapunov_solve

    n, p = 8, 36
    rng = np.random.default_rng(3)
    scale = np.array([30.0, 3.0, 3.0, 0.1, 0.1, 0.1, 0.3, 0.3])
    K = np.diag(scale) @ (rng.normal(size=(n, n)) - 3.0 * np.eye(n)) @ np.diag(1.0 / scale)
    LU, Ji, piv, w, b, d = (
        np.zeros((p, p)),
        np.zeros((p, p)),
        np.zeros(p, np.int32),
        *(np.zeros(p) for _ in range(3)),
    )
    assert _lyapunov_factor(K, LU, piv, Ji, w)
    C = rng.normal(size=(n, n))
    C = C + C.T
    X = np.zeros((n, n))
    _lyapunov_solve(Ji, C, X, b, d)
    ref = scipy.linalg.solve_continuous_lyapunov(K.T, -C)
    assert np.array_equal(X, X.T)
    # backward stable: a residual at rounding level relative to ‖K‖ ‖X‖ (2e-17; scipy's 6e-17),
    # the forward error what this badly scaled K's conditioning leaves (3e-12 from scipy's)
    res = np.linalg.norm(K.T @ X + X @ K + C) / (2.0 * np.linalg.norm(K) * np.linalg.norm(X))
    assert res <= 1e-15
    assert np.linalg.norm(X - ref) <= 1e-10 * np.linalg.norm(ref)
    # eigenvalues ±1 sum to zero: Kᵀ X + X K has a null space, and the factorization says so
    assert not _lyapunov_factor(
        np.diag([1.0, -1.0, -2.0, -3.0, -4.0, -5.0, -6.0, -7.0]), LU, piv, Ji, w
    )


def _flown(law: CompiledFPRELaw, xs, z) -> dict:
    """Per-call counters of the kernel over a state sequence (after its cold start)."""
    law.control(xs[0], z)
    out = {"factorizations": 0, "chords": 0, "extrapolated": 0, "calls": 0}
    for x in xs[1:]:
        law.control(x, z)
        assert law.last_solution.method == "compiled"
        _, f, k, _, _ = law.plan.outputs
        out["factorizations"] += int(f)
        out["chords"] += int(k)
        out["extrapolated"] += law.plan.extrapolated_start
        out["calls"] += 1
    return out


def _closed_loop_states(steps: int, noise: float) -> tuple[list, np.ndarray]:
    """A smooth 100 Hz closed-loop path on the SDC model, with measurement-like noise added."""
    model = AC.sdc_model("consistent")
    law = FPRELaw(model, np.diag([1e-4, 10.0, 10.0, 100.0]), np.eye(3), "scipy")
    B, d = np.asarray(model.B(AC.trim_state)), np.asarray(model.d)
    x = AC.trim_state + np.array([5.0, 5.0, 5.0, 0.02, 0.01, 0.01, 0.0, 0.05])
    z = np.array([AC.U0_fps, 0.0, 0.0, 0.0])
    rng = np.random.default_rng(11)
    sigma = noise * np.array([0.5, 0.8, 0.8, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3])
    xs = []
    for _ in range(steps):
        xs.append(x + sigma * rng.standard_normal(8))
        u = law.control(x, z)
        x = x + 0.01 * (model.A(x) @ x + B @ u + d)  # Euler is enough for a path
    return xs, z


@pytest.mark.parametrize("noise", [0.0, 1.0], ids=["smooth", "noisy"])
def test_chord_steps_on_kept_factors_answer_as_scipy_and_refactor_seldom(noise):
    # The factors of one closed loop serve the calls after it: Newton's corrections become chord
    # steps, and the certificate Y of that closed loop is moved towards each new one. Measured
    # on these 119 calls: smooth 0.008 factorizations and 4.6 chord steps per call, the
    # extrapolated start taken at 99 % of them; noisy (about the sensors' σ of docs/fdi.md)
    # 0.025 and 5.7, the last T taken at 97 % (x is rough, so the extrapolation is the worse).
    # Without the kept factors (or the certificate's updates) a call factors once or more.
    xs, z = _closed_loop_states(120, noise)
    model = AC.sdc_model("consistent")
    Q_out, R = np.diag([1e-4, 10.0, 10.0, 100.0]), np.eye(3)
    law = CompiledFPRELaw(model, Q_out, R, x_probe=AC.trim_state)
    ref = FPRELaw(model, Q_out, R, "scipy")
    counts = _flown(law, xs, z)
    calls = counts["calls"]
    assert counts["factorizations"] <= 0.15 * calls, counts  # one per call without the kept factors
    assert counts["chords"] <= 8 * calls, counts
    if noise == 0.0:
        assert counts["extrapolated"] >= calls - 3, counts
    else:
        assert counts["extrapolated"] <= 0.3 * calls, counts
    # and the answers: the same path again, each call against scipy
    law = CompiledFPRELaw(model, Q_out, R, x_probe=AC.trim_state)
    law.control(xs[0], z)
    for x in xs[1::7]:
        u = law.control(x, z)
        assert_law_matches_reference(law, ref, x, z, u)


def test_the_kernel_residual_is_the_reference_formula():
    # T E T from E's rank-r factor (E = Bh Bhᵀ), on matrices where each of the denominator's
    # terms (‖V‖, 2‖T A‖, ‖T E T‖) dominates in turn
    from ftcsim.controllers.compiled import _input_factor, _residual
    from ftcsim.controllers.riccati import relative_residual

    rng = np.random.default_rng(8)
    n, r = 8, 3
    for weights in [(1e3, 1.0, 1.0), (1.0, 1e3, 1.0), (1.0, 1.0, 1e3)]:
        B = rng.normal(size=(n, r)) * np.sqrt(weights[2])
        E = B @ B.T
        A = rng.normal(size=(n, n)) * weights[1]
        V = rng.normal(size=(n, n))
        V = weights[0] * (V @ V.T)
        T = rng.normal(size=(n, n))
        T = T + T.T
        Bh = _input_factor(E, r)
        Rm, TA, TB = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, r))
        got = _residual(A, Bh, T, V, TA, TB, Rm, float(np.linalg.norm(V)))
        assert got == pytest.approx(relative_residual(A, E, V, T), rel=1e-12)
        np.testing.assert_allclose(
            Rm, A.T @ T + T @ A - T @ E @ T + V, rtol=0, atol=1e-12 * np.abs(Rm).max()
        )


def test_an_accepted_answer_must_stabilize_even_from_a_kept_certificate():
    # The double integrator's antistabilizing CARE solution has a zero residual: the iteration
    # accepts it at once, and only the Hurwitz proof can refuse it. The kept certificate (of the
    # stabilizing closed loop) cannot prove it, nor its updates, nor a fresh factorization's; the
    # eigenvalues are unstable: status 4, and scipy's stabilizing answer is flown.
    from ftcsim.controllers.compiled import _I_HIST

    model = LTIModel(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]), np.eye(2))
    Q_out, R = np.eye(2), np.eye(1)
    law = CompiledFPRELaw(model, Q_out, R, x_probe=np.zeros(2))
    z = np.zeros(2)
    x = np.array([0.3, -0.1])
    law.control(x, z)
    law.control(x, z)
    assert law.last_solution.method == "compiled" and law.plan.outputs[3] == 1
    E = np.array([[0.0, 0.0], [0.0, 1.0]])
    H = np.block([[model.A(x), -E], [-np.eye(2), -model.A(x).T]])
    lam, vec = np.linalg.eig(H)
    U = vec[:, lam.real > 0]  # the antistabilizing invariant subspace (a conjugate pair)
    T_anti = np.real(U[2:] @ np.linalg.inv(U[:2]))
    T_anti = 0.5 * (T_anti + T_anti.T)
    assert np.linalg.eigvals(model.A(x) - E @ T_anti).real.min() > 0.0
    law.plan.T[...] = T_anti  # the history alone: the kept factors and certificate stay
    law.plan.ipar[_I_HIST] = 1  # one accepted T held
    u = law.control(x, z)
    assert law.fallbacks == [STATUS[4]] and law.last_solution.method == "scipy"
    ref = FPRELaw(model, Q_out, R, "scipy")
    np.testing.assert_allclose(u, ref.control(x, z), rtol=0, atol=1e-12)


def test_the_npa_iterates_handed_over_are_followed_without_fallbacks():
    # After each Kleinman iterate is handed over (NPA) the start can be far from this CARE's
    # solution: the Newton step from it need not halve the residual and must not be judged by
    # the chord's rate (it was: the printed-model NPA case fell back 419 times in 60 s, 1 now)
    from ftcsim.harness.loop.runner import run_scenario
    from ftcsim.harness.scenario import load_scenario

    sc = load_scenario(ROOT / "scenarios" / "clearance" / "tuned-npa-printed-model.yaml")
    res = run_scenario(sc.model_copy(update={"duration_s": 25.0}), progress=False)
    assert res.status == "ok"
    assert len([e for e in res.events if e["kind"] == "fallback"]) <= 3
