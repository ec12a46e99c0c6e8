"""Median time of one controller step on the consistent DC-8 SDC model, per Riccati backend.

One step is what the runner pays at every control call: build A(x) and B(x), solve the CARE with
the backend, form the FPRE law (eq (18) with g from eq (23)) and return u — ``FPRELaw.control``; for
``compiled``, :class:`ftcsim.controllers.compiled.CompiledFPRELaw.control`, one numba call doing
all of it (its first-call cost, compiling or loading numba's cache, is ``compile_s``, paid before
any timing). The
states are a 100 Hz closed-loop sequence flown on the SDC model from a perturbed state (ΔU = 5 ft/s,
V = W = 5 ft/s, P = 0.02, Q = R = 0.01 rad/s, φ = 0.05 rad), so the warm-started Newton backend
sees the state change it would see in a run. One scipy CARE call at the perturbed state is timed in
the same run (in blocks between the backends), and each backend's step is reported as a ratio to
it.

BLAS threads are pinned to one (threadpoolctl) because threading only adds jitter at 8 × 8.

Usage: ``python benchmarks/controller_step.py [--json] [--weights paper|tuned] [--steps N]
[--breakdown]``. ``--breakdown`` also times the compiled step's parts alone
(:func:`breakdown`) and adds ``breakdown`` to the JSON.
``--json`` prints exactly one object:
``{"care_us": …, "compile_s": …, "backends": {NAME: {"step_us": …, "ratio_to_care": …,
"residual": …, "fallbacks_per_step": …}}}`` where residual is the largest relative CARE residual
over the timed steps and fallbacks_per_step the share of steps answered by a full solve; the
compiled backend adds ``refinements_per_step`` (chord steps on the kept factors of the Lyapunov
operator), ``factorizations_per_step`` (fresh factorizations of it) and
``eigenvalue_proofs_per_step`` (the share of Hurwitz proofs that needed a ``dgees`` because the
Lyapunov certificate did not reach).
Targets: issue 12, the fastest backend ≤ 0.04 × one scipy CARE; issue 23, ≤ 0.03 (the median
of three runs).
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import sys
import time

import numpy as np
import scipy.linalg as sla
from threadpoolctl import threadpool_limits

from ftcsim.aircraft import dc8
from ftcsim.controllers.compiled import CompiledFPRELaw, compile_kernel
from ftcsim.controllers.fpre import FPRELaw, output_weight_from_state_weight
from ftcsim.controllers.riccati import NewtonCARE, make_backend

DT_S = 0.01
PERTURBATION = np.array([5.0, 5.0, 5.0, 0.02, 0.01, 0.01, 0.0, 0.05])


def trajectory(model, Q_out, R, x0, z, steps):
    """States of a closed-loop run on the SDC model (RK4, control held over DT_S)."""
    law = FPRELaw(model, Q_out, R, "scipy")
    B, d = np.asarray(model.B(x0)), np.asarray(model.d)
    xs, x = [], x0.copy()
    for _ in range(steps):
        xs.append(x.copy())
        u = law.control(x, z)

        def f(xx, u=u):
            return model.A(xx) @ xx + B @ u + d

        k1 = f(x)
        k2 = f(x + 0.5 * DT_S * k1)
        k3 = f(x + 0.5 * DT_S * k2)
        k4 = f(x + DT_S * k3)
        x = x + DT_S / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return xs


def make_law(name, model, Q_out, R, x_trim):
    if name == "compiled":
        law = CompiledFPRELaw(model, Q_out, R, x_probe=x_trim)
        if not law.compiled:
            raise RuntimeError(f"compiled kernel cannot take the model: {law.not_compiled_reason}")
        return law
    backend = NewtonCARE() if name == "newton" else make_backend(name)
    return FPRELaw(model, Q_out, R, backend)


def time_backend(name, model, Q_out, R, xs, z, passes, x_trim):
    times, residual, full, steps, refine, eig, factors = [], 0.0, 0, 0, 0, 0, 0
    for _ in range(passes):
        law = make_law(name, model, Q_out, R, x_trim)
        law.control(xs[0], z)  # cold start, not timed
        for x in xs[1:]:
            t0 = time.perf_counter_ns()
            law.control(x, z)
            times.append(time.perf_counter_ns() - t0)
            residual = max(residual, law.last_solution.residual)
            steps += law.last_solution.newton_steps
            full += law.last_solution.method not in ("newton", "compiled")
            if name == "compiled":  # [residual, factorizations, chord steps, proof, status]
                _, f, k, proof, _ = law.plan.outputs
                refine += int(k)
                factors += int(f)
                eig += proof == 2
    n = len(times)
    extra = {
        "refinements_per_step": refine / n,
        "factorizations_per_step": factors / n,
        "eigenvalue_proofs_per_step": eig / n,
    }
    return float(np.median(times)) / 1e3, residual, full / n, steps / n, extra


def breakdown(law: CompiledFPRELaw, x, z, extra: dict, repeat: int = 20000) -> dict:
    """Where a compiled step's time goes: each part timed alone on the last call's matrices.

    The parts are the kernel's own functions, each called ``repeat`` times in one compiled loop
    on the matrices the law's last call left; a step's estimate weighs each by how often a step
    of the timed run did it (``extra``). ``call`` is the whole :meth:`CompiledFPRELaw.control`
    on a restarted copy of that call's state, the rest of it (A(x), the feed-forward's
    ``dgesv``, the gain, the Python call) by difference.
    """
    import numba

    from ftcsim.controllers import compiled as ck

    p = law.plan
    n, ma, nn, pp = p.n, p.ma, p.n * p.n, p.n * (p.n + 1) // 2
    A, T = p.A.copy(), p.T.copy()
    E = p.fpar[nn : 2 * nn].reshape(n, n).copy()
    Bh = ck._input_factor(E, ma)
    V = np.asarray(law.V, dtype=float)
    K = A - E @ T
    Rm, TA, X, Y, Yn, Q, L = (np.zeros((n, n)) for _ in range(7))
    TB = np.zeros((n, ma))
    LU, Ji = np.zeros((pp, pp)), np.zeros((pp, pp))
    piv = np.zeros(pp, np.int32)
    b, d, w = (np.zeros(pp) for _ in range(3))
    S, Zc, wr, wi = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n), np.zeros(n)
    lwork = np.zeros(16 * n)
    iwork = np.zeros(ck._IW_LEN + 2 * n, np.int32)
    ck._lyapunov_factor(K, LU, piv, Ji, w)
    ck._certificate(Ji, Y, X, b, d)

    @numba.njit
    def t_factor(k, K, LU, piv, Ji, w):
        for _ in range(k):
            ck._lyapunov_factor(K, LU, piv, Ji, w)

    @numba.njit
    def t_solve(k, Ji, C, X, b, d):
        for _ in range(k):
            ck._lyapunov_solve(Ji, C, X, b, d)

    @numba.njit
    def t_residual(k, A, Bh, T, V, TA, TB, Rm):
        for _ in range(k):
            ck._residual(A, Bh, T, V, TA, TB, Rm, 1.0)

    @numba.njit
    def t_certifies(k, Y, A, E, T, K, Q, L):
        for _ in range(k):
            ck._certifies(Y, A, E, T, K, Q, L)

    @numba.njit
    def t_update(k, K, Ji, Y, Yn, Q, X, b, d):
        for _ in range(k):
            Y0 = Y.copy()
            ck._certificate_update(K, Ji, Y, Yn, Q, X, b, d)
            Y[:] = Y0

    @numba.njit
    def t_eig(k, K, S, Zc, wr, wi, lwork, iwork):
        for _ in range(k):
            ck._eigenvalue_proof(K, S, Zc, wr, wi, lwork, iwork)

    def timed(f, *a, k=repeat):
        f(2, *a)
        best = math.inf
        for _ in range(3):
            t0 = time.perf_counter_ns()
            f(k, *a)
            best = min(best, (time.perf_counter_ns() - t0) / k / 1e3)
        return best

    part = {
        "factor_and_invert_us": timed(t_factor, K, LU, piv, Ji, w, k=repeat // 10),
        "chord_solve_us": timed(t_solve, Ji, Rm, X, b, d),
        "residual_us": timed(t_residual, A, Bh, T, V, TA, TB, Rm),
        "certificate_check_us": timed(t_certifies, Y, A, E, T, K, Q, L),
        "certificate_update_us": timed(t_update, K, Ji, Y, Yn, Q, X, b, d),
        "eigenvalue_proof_us": timed(t_eig, K, S, Zc, wr, wi, lwork, iwork, k=repeat // 10),
    }
    work, ipar = p.work.copy(), p.ipar.copy()
    calls = []
    for _ in range(repeat // 10):
        p.work[...] = work
        p.ipar[...] = ipar
        t0 = time.perf_counter_ns()
        law.control(x, z)
        calls.append(time.perf_counter_ns() - t0)
    part["call_us"] = float(np.median(calls)) / 1e3
    per_step = {
        "factorizations": extra["factorizations_per_step"] * part["factor_and_invert_us"],
        "chord steps": extra["refinements_per_step"]
        * (part["chord_solve_us"] + part["residual_us"]),
        "start residuals (2)": 2.0 * part["residual_us"],
        "certificate check": part["certificate_check_us"],
        "eigenvalue proofs": extra["eigenvalue_proofs_per_step"] * part["eigenvalue_proof_us"],
    }
    return {"parts_us": part, "per_step_us": per_step}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object only")
    ap.add_argument("--weights", choices=("paper", "tuned"), default="paper")
    ap.add_argument("--steps", type=int, default=200, help="states per pass (100 Hz)")
    ap.add_argument("--passes", type=int, default=5)
    ap.add_argument(
        "--breakdown", action="store_true", help="also time the compiled step's parts alone"
    )
    args = ap.parse_args(argv)

    ac = dc8.cruise()
    model = ac.sdc_model("consistent")
    C = np.asarray(model.C)
    if args.weights == "paper":  # eq (27) restricted to the outputs, see controllers.fpre
        Q_out = output_weight_from_state_weight(np.array([1e-6] + [1e-10] * 7), C)
    else:
        Q_out = np.diag([1e-4, 10.0, 10.0, 100.0])
    R = np.eye(3)
    z = np.array([ac.U0_fps, 0.0, 0.0, 0.0])
    x0 = ac.trim_state + PERTURBATION

    compile_s = compile_kernel()  # compile or load numba's cache: never inside a timing
    backends = ["scipy", "newton", "compiled"]
    try:
        make_backend("slycot")
        backends.insert(1, "slycot")
    except ImportError:
        pass

    with threadpool_limits(limits=1):
        xs = trajectory(model, Q_out, R, x0, z, args.steps)
        A, B, V = model.A(x0), np.asarray(model.B(x0)), C.T @ Q_out @ C
        care: list[int] = []

        def time_care(k: int) -> None:
            for _ in range(k):
                t0 = time.perf_counter_ns()
                sla.solve_continuous_are(A, B, V, R)
                care.append(time.perf_counter_ns() - t0)

        gc.disable()
        try:
            # CARE blocks interleaved with the backends, so that a change of machine load during
            # the run shifts both sides of each ratio alike.
            results = {}
            time_care(100)
            for name in backends:
                results[name] = time_backend(
                    name, model, Q_out, R, xs, z, args.passes, ac.trim_state
                )
                time_care(100)
        finally:
            gc.enable()
        care_us = float(np.median(care)) / 1e3
        parts = None
        if args.breakdown:  # a law flown to the path's middle, its next call taken apart
            law = make_law("compiled", model, Q_out, R, ac.trim_state)
            mid = len(xs) // 2
            for x in xs[:mid]:
                law.control(x, z)
            parts = breakdown(law, xs[mid], z, results["compiled"][4])

    out = {
        "care_us": care_us,
        "compile_s": compile_s,
        "backends": {
            name: {
                "step_us": s,
                "ratio_to_care": s / care_us,
                "residual": r,
                "fallbacks_per_step": full,
                **(extra if name == "compiled" else {}),
            }
            for name, (s, r, full, _, extra) in results.items()
        },
    }
    if parts is not None:
        out["breakdown"] = parts
    if args.json:
        print(json.dumps(out))
        return 0
    print(
        f"DC-8 consistent SDC model, {args.weights} weights, {len(xs) - 1} steps x "
        f"{args.passes} passes at 100 Hz, BLAS pinned to 1 thread"
    )
    print(f"scipy solve_continuous_are: {care_us:8.1f} us (median)")
    print(f"compiled kernel: {compile_s:.2f} s to compile or load from numba's cache (not timed)")
    print(
        f"{'backend':<8} {'step us':>9} {'/ CARE':>8} {'max resid':>10} {'full/step':>10} "
        f"{'Newton/step':>12}"
    )
    for name, (s, r, full, newton, _) in results.items():
        print(f"{name:<8} {s:9.1f} {s / care_us:8.3f} {r:10.2e} {full:10.3f} {newton:12.2f}")
    extra = results["compiled"][4]
    print(
        f"compiled: {extra['refinements_per_step']:.2f} chord steps and "
        f"{extra['factorizations_per_step']:.3f} factorizations per step, "
        f"{extra['eigenvalue_proofs_per_step']:.3f} of the Hurwitz proofs by eigenvalues "
        "(the rest by the Lyapunov certificate)"
    )
    if parts is not None:
        print("compiled step, its parts alone (us):")
        for key, val in parts["parts_us"].items():
            print(f"  {key:<24} {val:8.2f}")
        print("  per step, weighed by how often a step did each:")
        for key, val in parts["per_step_us"].items():
            print(f"  {key:<24} {val:8.2f}")
        rest = parts["parts_us"]["call_us"] - sum(parts["per_step_us"].values())
        print(f"  {'the rest (by difference)':<24} {rest:8.2f}  (A(x), dgesv, gain, the call)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
