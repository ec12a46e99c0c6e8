"""The compiled nominal controller step: A(x), warm-started Newton CARE, gain, FPRE feed-forward.

One call of :func:`fpre_step` does what :class:`~ftcsim.controllers.fpre.FPRELaw` with a
:class:`~ftcsim.controllers.riccati.NewtonCARE` backend does per control period, with the same
mathematics and proofs of its answer:

1. A(x) from the model's monomial table (:mod:`ftcsim.controllers.polynomial`), in place;
2. the start T₀: of the last accepted T and its extrapolation 3 T₋₁ − 3 T₋₂ + T₋₃ (linear with
   two), the one of smaller CARE residual at this A(x). In smooth flight the extrapolation wins
   by three orders (5e-7 against 7e-4 on the benchmark's trajectory); with noisy sensors in
   moderate turbulence it loses (median 1.3e-3 against 4.6e-4), because x is rough;
3. Newton's corrections T ← T + D, (A − E T_f)ᵀ D + D (A − E T_f) = −R(T), on the kept
   factorization of the Lyapunov operator of a recent closed loop A_f − E T_f: a Kleinman step
   (eq (6) in correction form) when that closed loop is T's own, a chord step otherwise,
   linearly convergent (measured: the residual falls ≈ 100-fold per step in turbulence whether
   the factors are 1 or 10 periods old). The operator on symmetric matrices is a p × p matrix
   (p = n(n + 1)/2 = 36), factored and inverted once (≈ 12 µs) and kept across calls, so a
   correction costs one p × p product and a residual (≈ 1 µs together) and no Schur form at all.
   The corrections go on while the relative residual is above ``goal`` (1e-14, near the
   rounding floor) and falls by ``rate`` (½) per step; when it falls slower, the best T's closed
   loop is factored afresh. Why so deep: what the feed-forward and x make of T amplifies its
   error; accepted at tol (1e-10), T was up to 4e-9 (relative) and u up to 1.2e-8 of ‖G x‖ from
   the exact solution in moderate turbulence, and at a residual of 1e-12 still 2e-10 and 1.3e-9
   of ‖G x‖ (measured against a CARE solution refined with a 40-digit residual);
4. the acceptance checks of the returned T: relative residual ≤ tol (1e-10), the formula of
   :func:`~ftcsim.controllers.riccati.relative_residual`, and A − E T Hurwitz, proved by a
   Lyapunov certificate (Y > 0 and −(Kᵀ Y + Y K) > 0 verified by Cholesky factorizations with
   rounding-error margins, K the exact A − E T). Y solves A_fᵀ Y + Y A_f = −I on the kept
   factors and is kept too; when it no longer certifies the new K it is moved towards K's own
   by chord steps (at most three), and only if that fails are the eigenvalues of a ``dgees``
   Schur form the proof (none in 119 calls of a smooth, a noisy and a 3× noisier path);
5. the gain G = R⁻¹ Bᵀ T (eq (19)) and the feed-forward g = (T E − Aᵀ)⁻¹ (W z − T f) (eq (23), one
   ``dgesv``), u = R⁻¹ Bᵀ g − G x (eq (18)), scattered to the full input vector.

Any failed check returns a status code instead (:data:`STATUS`) and drops the kept factors; the
caller then takes the scipy reference path for that call (:class:`CompiledFPRELaw` does, and
logs it). The kept factors make a call's arithmetic depend on the calls before it (which
closed loop was factored last), as the warm start already did: a run is still bit-identical to
itself, and every accepted answer meets the same residual and proof.

Why numba, not Cython or a C extension: the kernel is ~400 lines of loops over 8 × 8 and 36 × 36
arrays plus two LAPACK calls, and numba compiles it from Python source at first use with
``cache=True`` (once per machine, ≈ 10 s), so the project keeps a pure-Python wheel with no
compiler in the install path and no per-platform builds; it reaches the very LAPACK scipy ships,
through ``scipy.linalg.cython_lapack`` (symbols bound by name with ``llvmlite.binding.add_symbol``,
so the cached machine code stays valid across processes). A C extension would save only the ≈ 0.5
µs call overhead, at the cost of a build toolchain and a LAPACK link on every platform.

Layout: the kernel stores matrices in C order; LAPACK reads column-major, so a buffer holding M
is seen by LAPACK as Mᵀ. Each call below says which one it passes.

Arguments are packed (a numba call costs ≈ 0.07 µs per argument): ``fpar`` holds every constant
float, ``ipar`` the integers and offsets, ``work`` the workspaces, the warm-start history and the
outputs, all allocated once per law by :class:`StepPlan`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import llvmlite.binding as _llvm
import numba
import numpy as np
from numba import types
from numba.extending import get_cython_function_address

from ftcsim.controllers.fpre import FPREGains, FPRELaw
from ftcsim.controllers.model import SDCModel
from ftcsim.controllers.polynomial import NotPolynomialError, SDCPolynomial, polynomial_form
from ftcsim.controllers.riccati import CareSolution, ScipyCARE

__all__ = [
    "STATUS",
    "StepPlan",
    "fpre_step",
    "CompiledFPRELaw",
    "compile_kernel",
]

# -- LAPACK by symbol name (cacheable), from the LAPACK scipy ships ------------------------------
for _name in ("dgees", "dgesv"):
    _llvm.add_symbol(
        f"ftcsim_{_name}", get_cython_function_address("scipy.linalg.cython_lapack", _name)
    )
_vp = types.voidptr
_dgees = types.ExternalFunction("ftcsim_dgees", types.void(*([_vp] * 15)))
_dgesv = types.ExternalFunction("ftcsim_dgesv", types.void(*([_vp] * 8)))

#: Status codes of :func:`fpre_step` (0: accepted) and the fallback reason each stands for.
STATUS: dict[int, str] = {
    0: "ok",
    1: "cold start",
    2: "warm start not stabilizing",
    3: "singular Lyapunov operator (two closed-loop eigenvalues sum to zero)",
    4: "Newton iterate not stabilizing",
    5: "residual above tolerance after the allowed Newton steps",
    6: "T E - A^T singular (feed-forward)",
}

#: How an accepted call proved its closed loop Hurwitz (``StepPlan.outputs[3]``).
PROOF: dict[int, str] = {
    1: "Lyapunov certificate on the kept factors of a nearby closed loop",
    2: "eigenvalues of the closed loop's real Schur form",
}

# ipar layout (int64): header of sizes and flags, then the active index of each input
(_I_N, _I_MA, _I_M, _I_L, _I_K, _I_DEG, _I_STEPS, _I_EXTRAP, _I_HIST, _I_REFINE,
 _I_LU) = range(11)  # fmt: skip
_I_ACTIVE = 11  # m entries: the active index of each input, −1 for a failed one
# ipar[_I_LU], the kept factors of the Lyapunov operator: 0 none, 1 held (no certificate yet),
# 2 held with a certificate Y verified positive definite, 3 held, their certificate not > 0
# fpar layout: A_const, E, RinvBt, V, W, f, center, inv_scale, coef, tol, goal, renew, rate,
# |V|_F
# work layout: _W_MATS n × n matrices (slots below), G, powers of ξ, wr, wi, LAPACK work, the
# Lyapunov operator's factors (p × p, p = n(n + 1)/2), a p-vector, g, u, outputs; integers for
# LAPACK and the factors' pivots live in iwork (int32)
(_W_A, _W_TE, _W_ACL, _W_S, _W_Z, _W_M1, _W_RES, _W_X, _W_TA, _W_H0, _W_H1, _W_H2, _W_T, _W_TB,
 _W_Y, _W_Q, _W_TB2) = range(17)  # fmt: skip
_W_MATS = 17
_IW_LEN = 16
_Y_UPDATES = 3  # chord steps of the certificate per call before its closed loop is factored
#: outputs: residual, factorizations, chord steps, proof, status, start (1: extrapolated)
_OUT_RES, _OUT_STEPS, _OUT_REFINE, _OUT_PROOF, _OUT_STATUS, _OUT_START = range(6)
_N_OUT = 6
# unit roundoff and γ_k = k u / (1 − k u) of the error bounds in the Hurwitz certificate
_U = 2.0**-53


def _input_factor(E: np.ndarray, rank: int) -> np.ndarray:
    """Bh (n × rank), Bh Bhᵀ = E = B R⁻¹ Bᵀ of ``rank`` active inputs (E's top eigenpairs)."""
    lam, vec = np.linalg.eigh(0.5 * (E + E.T))
    top = np.argsort(lam)[::-1][:rank]
    return np.ascontiguousarray(vec[:, top] * np.sqrt(np.maximum(lam[top], 0.0)))


@dataclass(frozen=True, eq=False)
class StepPlan:
    """The packed arguments of :func:`fpre_step` for one law (allocated once).

    Attributes
    ----------
    fpar, ipar, work, iwork, powers, index : numpy.ndarray
        The packed constants, workspaces and outputs.
    n, m, ma, n_out : int
        States, inputs, active inputs, outputs.
    """

    fpar: np.ndarray
    ipar: np.ndarray
    work: np.ndarray
    iwork: np.ndarray
    powers: np.ndarray
    index: np.ndarray
    n: int
    m: int
    ma: int
    n_out: int

    @classmethod
    def build(
        cls,
        poly: SDCPolynomial,
        E: np.ndarray,
        RinvBt: np.ndarray,
        V: np.ndarray,
        W: np.ndarray,
        f: np.ndarray,
        active: np.ndarray,
        tol: float = 1e-10,
        goal: float = 1e-14,
        renew: float = 1e-13,
        rate: float = 0.5,
        max_steps: int = 2,
        max_refine: int = 6,
        extrapolate: bool = True,
    ) -> StepPlan:
        """Pack one law's constants (E, R⁻¹Bᵀ of its active inputs, V, W, f) and A(x) table."""
        n = poly.center.size
        ma = RinvBt.shape[0]
        m = active.size
        n_out = W.shape[1]
        K = poly.coef.size
        active_idx = np.full(m, -1, dtype=np.int64)
        active_idx[np.flatnonzero(active)] = np.arange(ma)
        header = [n, ma, m, n_out, K, poly.degree, max_steps, int(extrapolate), 0, max_refine, 0]
        ipar = np.concatenate([np.array(header, dtype=np.int64), active_idx])
        fpar = np.concatenate(
            [
                poly.A_const.ravel(),
                E.ravel(),
                RinvBt.ravel(),
                V.ravel(),
                W.ravel(),
                f.ravel(),
                poly.center,
                poly.inv_scale,
                poly.coef,
                _input_factor(E, ma).ravel(),
                [tol, goal, renew, rate, math.sqrt(float(np.sum(V * V)))],
            ]
        ).astype(float)
        p = n * (n + 1) // 2
        size = _W_MATS * n * n + ma * n + n * (poly.degree + 1) + 18 * n + 2 * p * p + 3 * p + n + m
        size += _N_OUT
        return cls(
            fpar=fpar,
            ipar=ipar,
            work=np.zeros(size),
            iwork=np.zeros(_IW_LEN + 2 * n + p, dtype=np.int32),
            powers=np.ascontiguousarray(poly.powers, dtype=np.int64),
            index=np.ascontiguousarray(poly.index, dtype=np.int64),
            n=n,
            m=m,
            ma=ma,
            n_out=n_out,
        )

    def _work_view(self, k: int) -> np.ndarray:
        nn = self.n * self.n
        return self.work[k * nn : (k + 1) * nn].reshape(self.n, self.n)

    @property
    def A(self) -> np.ndarray:
        """A(x) of the last call (view)."""
        return self._work_view(_W_A)

    @property
    def T(self) -> np.ndarray:
        """The last accepted T (view of the newest history slot)."""
        return self._work_view(_W_H0)

    @property
    def G(self) -> np.ndarray:
        """The active-input gain of the last accepted call (view)."""
        at = _W_MATS * self.n * self.n
        return self.work[at : at + self.ma * self.n].reshape(self.ma, self.n)

    @property
    def u(self) -> np.ndarray:
        """The full-size command of the last accepted call (view)."""
        at = self.work.size - _N_OUT - self.m
        return self.work[at : at + self.m]

    @property
    def outputs(self) -> np.ndarray:
        """[residual, factorizations, chord steps, proof (:data:`PROOF`), status] (view)."""
        return self.work[self.work.size - _N_OUT : self.work.size - 1]

    @property
    def extrapolated_start(self) -> bool:
        """Whether the last call started from the extrapolated T (else from the last T)."""
        return bool(self.work[self.work.size - 1] == 1.0)

    @property
    def f(self) -> np.ndarray:
        """The constant term f of eq (16) the feed-forward uses (view into ``fpar``)."""
        n, at = self.n, 3 * self.n * self.n + (self.ma + self.n_out) * self.n
        return self.fpar[at : at + n]

    @property
    def tol(self) -> float:
        """The residual every accepted T must reach."""
        return float(self.fpar[-5])

    def set_tol(self, value: float) -> None:
        """Change the acceptance residual (tests force a failed check with 0)."""
        self.fpar[-5] = value

    @property
    def history(self) -> int:
        """Accepted solutions held for the warm start (0–3)."""
        return int(self.ipar[_I_HIST])

    def seed(self, T: np.ndarray) -> None:
        """Restart the warm start from ``T`` alone (after a full solve or a converged iterate)."""
        self.T[...] = T
        self.ipar[_I_HIST] = 1
        self.ipar[_I_LU] = 0  # a restart: the next call factors its start's closed loop

    def forget(self) -> None:
        """Drop the warm start (the next call is a cold start)."""
        self.ipar[_I_HIST] = 0
        self.ipar[_I_LU] = 0


# -- the kernel --------------------------------------------------------------------------------


@numba.njit(cache=True, nogil=True)
def _mm(A, B, C):  # pragma: no cover - compiled
    """C = A B. The inner loop is an axpy over a row (SIMD); a dot-product inner loop is not."""
    n, p = A.shape
    m = B.shape[1]
    for i in range(n):
        for j in range(m):
            C[i, j] = 0.0
        for k in range(p):
            a = A[i, k]
            for j in range(m):
                C[i, j] += a * B[k, j]


@numba.njit(cache=True, nogil=True)
def _mtm(A, B, C):  # pragma: no cover - compiled
    """C = Aᵀ B (axpy inner loop, as :func:`_mm`)."""
    p, n = A.shape
    m = B.shape[1]
    for i in range(n):
        for j in range(m):
            C[i, j] = 0.0
    for k in range(p):
        for i in range(n):
            a = A[k, i]
            for j in range(m):
                C[i, j] += a * B[k, j]


@numba.njit(cache=True, nogil=True)
def _schur(buf, vs, wr, wi, work, iwork, vectors):  # pragma: no cover - compiled
    """Real Schur form of ``buf`` by dgees (LAPACK sees bufᵀ); returns (info, max Re λ)."""
    n = buf.shape[0]
    iwork[0] = n
    iwork[1] = n  # lda, ldvs
    iwork[2] = 0  # sdim
    iwork[3] = work.size
    iwork[4] = 0  # info
    iwork[5] = 86 if vectors else 78  # 'V' / 'N'
    iwork[6] = 78  # sort 'N'
    _dgees(
        iwork[5:].ctypes,
        iwork[6:].ctypes,
        0,
        iwork[0:].ctypes,
        buf.ctypes,
        iwork[1:].ctypes,
        iwork[2:].ctypes,
        wr.ctypes,
        wi.ctypes,
        vs.ctypes,
        iwork[1:].ctypes,
        work.ctypes,
        iwork[3:].ctypes,
        iwork[_IW_LEN:].ctypes,
        iwork[4:].ctypes,
    )
    mx = -np.inf
    for i in range(n):
        mx = max(mx, wr[i])
        if not math.isfinite(wr[i]):
            return 1, np.nan
    return iwork[4], mx


@numba.njit(cache=True, nogil=True)
def _closed_loop(A, E, T, TE, Acl):  # pragma: no cover - compiled
    """TE = T E; Acl = A − E T (= A − (T E)ᵀ, E and T symmetric)."""
    n = A.shape[0]
    _mm(T, E, TE)
    for i in range(n):
        for j in range(n):
            Acl[i, j] = A[i, j] - TE[j, i]


@numba.njit(cache=True, nogil=True)
def _sym(a, b, n):  # pragma: no cover - compiled
    """Position of entry (a, b) = (b, a) of a symmetric n × n matrix in its packed upper part."""
    if a > b:
        a, b = b, a
    return a * (2 * n - a + 1) // 2 + (b - a)


@numba.njit(cache=True, nogil=True)
def _lyapunov_factor(K, LU, piv, Ji, w):  # pragma: no cover - compiled
    """The inverse of X ↦ Kᵀ X + X K on symmetric X, transposed, into Ji; False if singular.

    The operator acts on the packed upper triangle (p = n(n + 1)/2 unknowns, one equation per
    upper entry): (Kᵀ X + X K)_ij = Σ_k K_ki X_kj + X_ik K_kj. Its transpose J is built in LU,
    factored there (partial pivoting), and inverted into Ji = (J⁻¹)ᵀ... = (Jᵀ)⁻¹ᵀ: a Lyapunov
    solve is then one p × p product (:func:`_lyapunov_solve`, ≈ 0.2 µs against ≈ 1.3 µs for the
    two triangular solves), so the chord corrections, the Hurwitz certificate and later calls
    near the same closed loop share one factorization. Singular exactly when two eigenvalues
    of K sum to zero. w: scratch (p).
    """
    n = K.shape[0]
    p = n * (n + 1) // 2
    for r in range(p):
        for c in range(p):
            LU[r, c] = 0.0
    r = 0
    for i in range(n):
        for j in range(i, n):
            for k in range(n):
                LU[_sym(k, j, n), r] += K[k, i]
                LU[_sym(i, k, n), r] += K[k, j]
            r += 1
    for k in range(p):
        big = abs(LU[k, k])
        at = k
        for i in range(k + 1, p):
            if abs(LU[i, k]) > big:
                big = abs(LU[i, k])
                at = i
        if not big > 0.0 or not math.isfinite(big):
            return False
        piv[k] = at
        if at != k:
            for j in range(p):
                t = LU[k, j]
                LU[k, j] = LU[at, j]
                LU[at, j] = t
        inv = 1.0 / LU[k, k]
        for i in range(k + 1, p):
            lik = LU[i, k] * inv
            LU[i, k] = lik
            if lik != 0.0:
                for j in range(k + 1, p):
                    LU[i, j] -= lik * LU[k, j]
    # Ji = J⁻¹ by J Ji = I (the identity's rows swapped as the factorization's, then the two
    # triangular solves with whole-row axpys); Ji[k, i] = M⁻¹[i, k] is what the solve reads
    for i in range(p):
        for j in range(p):
            Ji[i, j] = 1.0 if i == j else 0.0
    for k in range(p):
        at = piv[k]
        if at != k:
            for j in range(p):
                t = Ji[k, j]
                Ji[k, j] = Ji[at, j]
                Ji[at, j] = t
    for k in range(p):
        for j in range(p):
            w[j] = Ji[k, j]
        for i in range(k + 1, p):
            lik = LU[i, k]
            if lik != 0.0:
                for j in range(p):
                    Ji[i, j] -= lik * w[j]
    for k in range(p - 1, -1, -1):
        d = 1.0 / LU[k, k]
        for j in range(p):
            Ji[k, j] *= d
            w[j] = Ji[k, j]
        for i in range(k):
            uik = LU[i, k]
            if uik != 0.0:
                for j in range(p):
                    Ji[i, j] -= uik * w[j]
    for i in range(p):
        for j in range(p):
            if not math.isfinite(Ji[i, j]):
                return False
    return True


@numba.njit(cache=True, nogil=True)
def _lyapunov_solve(Ji, C, X, b, d):  # pragma: no cover - compiled
    """X (exactly symmetric) with Kᵀ X + X K = −C, C symmetric, from K's inverse Ji; b, d: (p)."""
    n = C.shape[0]
    p = n * (n + 1) // 2
    r = 0
    for i in range(n):
        for j in range(i, n):
            b[r] = -C[i, j]
            r += 1
    for i in range(p):
        d[i] = 0.0
    for k in range(p):  # d = J⁻¹ b as a sum of rows of Ji (axpy: vectorized)
        bk = b[k]
        for i in range(p):
            d[i] += bk * Ji[k, i]
    r = 0
    for i in range(n):
        for j in range(i, n):
            X[i, j] = d[r]
            X[j, i] = d[r]
            r += 1


@numba.njit(cache=True, nogil=True)
def _residual(A, Bh, T, V, TA, TB, Rm, norm_V):  # pragma: no cover - compiled
    """Rm = Aᵀ T + T A − T E T + V (exactly symmetric); returns the relative residual.

    E = Bh Bhᵀ (Bh: n × r, r the active inputs), so T E T = (T Bh)(T Bh)ᵀ costs n²r/2, not 2n³.
    The relative residual is ‖Rm‖_F / (‖V‖_F + 2‖T A‖_F + ‖T E T‖_F), the formula of
    :func:`~ftcsim.controllers.riccati.relative_residual`.
    """
    n = A.shape[0]
    r = Bh.shape[1]
    _mm(T, A, TA)
    _mm(T, Bh, TB)
    r2 = 0.0
    ta2 = 0.0
    tet2 = 0.0
    for i in range(n):
        for j in range(n):
            ta2 += TA[i, j] * TA[i, j]
        for j in range(i, n):
            tet = 0.0
            for k in range(r):
                tet += TB[i, k] * TB[j, k]
            v = TA[j, i] + TA[i, j] - tet + V[i, j]
            Rm[i, j] = v
            Rm[j, i] = v
            w = 1.0 if i == j else 2.0
            r2 += w * v * v
            tet2 += w * tet * tet
    den = norm_V + 2.0 * math.sqrt(ta2) + math.sqrt(tet2)
    res = math.sqrt(r2)
    return res / den if den > 0.0 else res


@numba.njit(cache=True, nogil=True)
def _cholesky_pd(M, shift, L):  # pragma: no cover - compiled
    """Whether the floating-point Cholesky factorization of M − shift·I runs to completion."""
    n = M.shape[0]
    for j in range(n):
        s = M[j, j] - shift
        for k in range(j):
            s -= L[j, k] * L[j, k]
        if not s > 0.0 or not math.isfinite(s):
            return False
        d = math.sqrt(s)
        L[j, j] = d
        for i in range(j + 1, n):
            t = M[i, j]
            for k in range(j):
                t -= L[i, k] * L[j, k]
            L[i, j] = t / d
    return True


@numba.njit(cache=True, nogil=True)
def _verified_pd(M, L, extra):  # pragma: no cover - compiled
    """Proof that M + Δ is positive definite for every symmetric ‖Δ‖₂ ≤ ``extra``.

    M is positive definite if the floating-point Cholesky factorization of M − c I runs to
    completion with c ≥ γ_{n+1}/(1 − γ_{n+1}) tr(M) (S. M. Rump, "Verification of positive
    definiteness", BIT Numer. Math. 46 (2006) 433–452, Cor. 2.4; the underflow term is negligible
    at these magnitudes and covered by the factor 2 below). Shifting by a further ``extra`` covers
    an error ‖Δ‖₂ ≤ extra in M itself (Weyl).
    """
    n = M.shape[0]
    tr = 0.0
    for i in range(n):
        if not M[i, i] > 0.0:
            return False
        tr += M[i, i]
    g = (n + 1) * _U / (1.0 - (n + 1) * _U)
    return _cholesky_pd(M, 2.0 * g / (1.0 - g) * tr + extra + 1e-300, L)


@numba.njit(cache=True, nogil=True)
def _fro(M):  # pragma: no cover - compiled
    s = 0.0
    for i in range(M.shape[0]):
        for j in range(M.shape[1]):
            s += M[i, j] * M[i, j]
    return math.sqrt(s)


@numba.njit(cache=True, nogil=True)
def _certifies(Y, A, E, T, Acl, Q, L):  # pragma: no cover - compiled
    """Whether Y (symmetric, verified positive definite) proves the exact A − E T Hurwitz.

    Lyapunov: Y > 0 and Kᵀ Y + Y K < 0 imply K Hurwitz. ``Acl`` holds the floating-point
    K̂ = fl(A − E T); with ‖K − K̂‖_F ≤ γ_{n+1} (‖A‖_F + ‖E‖_F ‖T‖_F) and the rounding of
    Q̂ = −fl(Y K̂ + (Y K̂)ᵀ), ‖Q − Q̂‖₂ ≤ 2 γ_n ‖Y‖_F ‖K̂‖_F + 2u ‖Q̂‖_F + 2 ‖Y‖_F ‖K − K̂‖_F, and Q̂
    must stay positive definite under that error (:func:`_verified_pd`).
    """
    n = Y.shape[0]
    _mm(Y, Acl, Q)  # then Q ← −(Q + Qᵀ), pair by pair
    for i in range(n):
        for j in range(i, n):
            v = -(Q[i, j] + Q[j, i])
            Q[i, j] = v
            Q[j, i] = v
    gn = n * _U / (1.0 - n * _U)
    gn1 = (n + 1) * _U / (1.0 - (n + 1) * _U)
    nY = _fro(Y)
    dK = gn1 * (_fro(A) + _fro(E) * _fro(T))
    err = 2.0 * gn * nY * _fro(Acl) + 2.0 * _U * _fro(Q) + 2.0 * nY * dK
    return _verified_pd(Q, L, err)


@numba.njit(cache=True, nogil=True)
def _certificate(Ji, Y, X, b, d):  # pragma: no cover - compiled
    """Y with Kᵀ Y + Y K = −I on the factors at hand (K their closed loop); True if Y > 0.

    Y > 0 proves that K is Hurwitz (Lyapunov), and Y then proves every nearby closed loop it
    certifies (:func:`_certifies`), whatever the factors' age. X: scratch for the Cholesky factor.
    """
    n = Y.shape[0]
    for i in range(n):
        for j in range(n):
            X[i, j] = 1.0 if i == j else 0.0
    _lyapunov_solve(Ji, X, Y, b, d)
    return _verified_pd(Y, X, 0.0)


@numba.njit(cache=True, nogil=True)
def _certificate_update(K, Ji, Y, Yn, Rq, X, b, d):  # pragma: no cover - compiled
    """Move the certificate Y towards K's: one chord step on the factors at hand; True if Y > 0.

    Y ← Y + D with K_fᵀ D + D K_f = −(Kᵀ Y + Y K + I), K_f the factors' closed loop: the error
    of Kᵀ Y + Y K ≈ −I falls by the chord's rate. The new Y is kept (it must be verified > 0,
    else the old one stays). Yn, Rq, X: scratch.
    """
    n = Y.shape[0]
    _mtm(K, Y, Rq)  # Kᵀ Y; then Rq ← Kᵀ Y + Y K + I, symmetric
    for i in range(n):
        for j in range(i, n):
            v = Rq[i, j] + Rq[j, i] + (1.0 if i == j else 0.0)
            Rq[i, j] = v
            Rq[j, i] = v
    _lyapunov_solve(Ji, Rq, Yn, b, d)
    for i in range(n):
        for j in range(n):
            Yn[i, j] += Y[i, j]
    if not _verified_pd(Yn, X, 0.0):
        return False
    for i in range(n):
        for j in range(n):
            Y[i, j] = Yn[i, j]
    return True


@numba.njit(cache=True, nogil=True)
def _eigenvalue_proof(Acl, S, Zc, wr, wi, lwork, iwork):  # pragma: no cover - compiled
    """Whether the eigenvalues of Acl's real Schur form (a ``dgees``) all have Re λ < 0."""
    n = Acl.shape[0]
    for i in range(n):  # S = Aclᵀ, so that LAPACK sees Acl
        for j in range(n):
            S[j, i] = Acl[i, j]
    info, mx = _schur(S, Zc, wr, wi, lwork, iwork, False)
    return info == 0 and mx < 0.0


@numba.njit(cache=True, nogil=True)
def _extrapolate(h, H0, H1, H2, T):  # pragma: no cover - compiled
    """T = 3 T₋₁ − 3 T₋₂ + T₋₃ from three accepted solutions, 2 T₋₁ − T₋₂ from two."""
    n = T.shape[0]
    for i in range(n):
        for j in range(n):
            if h == 2:
                T[i, j] = 2.0 * H0[i, j] - H1[i, j]
            else:
                T[i, j] = 3.0 * (H0[i, j] - H1[i, j]) + H2[i, j]


@numba.njit(cache=True, nogil=True)
def fpre_step(x, z, fpar, ipar, work, iwork, powers, index):  # pragma: no cover - compiled
    """One FPRE control step (module docstring); returns the status (0: accepted).

    On status 0 the outputs in ``work`` hold u, G, the accepted T (newest history slot),
    the residual, the factorizations and chord steps and the proof. On any other status the
    history is left as it was, the factors are dropped, and the caller must solve by its
    reference path.
    """
    n = ipar[_I_N]
    ma = ipar[_I_MA]
    m = ipar[_I_M]
    n_out = ipar[_I_L]
    K = ipar[_I_K]
    deg = ipar[_I_DEG]
    max_steps = ipar[_I_STEPS]
    max_refine = ipar[_I_REFINE]
    nn = n * n
    p = n * (n + 1) // 2
    # unpack fpar
    o = nn  # A_const, read flat below
    E = fpar[o : o + nn].reshape(n, n)
    o += nn
    RinvBt = fpar[o : o + ma * n].reshape(ma, n)
    o += ma * n
    V = fpar[o : o + nn].reshape(n, n)
    o += nn
    W = fpar[o : o + n * n_out].reshape(n, n_out)
    o += n * n_out
    f = fpar[o : o + n]
    o += n
    center = fpar[o : o + n]
    o += n
    inv_scale = fpar[o : o + n]
    o += n
    coef = fpar[o : o + K]
    o += K
    Bh = fpar[o : o + n * ma].reshape(n, ma)
    o += n * ma
    tol = fpar[o]
    goal = fpar[o + 1]
    renew = fpar[o + 2]
    rate = fpar[o + 3]
    norm_V = fpar[o + 4]
    # unpack work
    A = work[_W_A * nn : (_W_A + 1) * nn].reshape(n, n)
    TE = work[_W_TE * nn : (_W_TE + 1) * nn].reshape(n, n)
    Acl = work[_W_ACL * nn : (_W_ACL + 1) * nn].reshape(n, n)
    S = work[_W_S * nn : (_W_S + 1) * nn].reshape(n, n)
    Zc = work[_W_Z * nn : (_W_Z + 1) * nn].reshape(n, n)
    M1 = work[_W_M1 * nn : (_W_M1 + 1) * nn].reshape(n, n)
    Rm = work[_W_RES * nn : (_W_RES + 1) * nn].reshape(n, n)
    X = work[_W_X * nn : (_W_X + 1) * nn].reshape(n, n)
    TA = work[_W_TA * nn : (_W_TA + 1) * nn].reshape(n, n)
    H0 = work[_W_H0 * nn : (_W_H0 + 1) * nn].reshape(n, n)
    H1 = work[_W_H1 * nn : (_W_H1 + 1) * nn].reshape(n, n)
    H2 = work[_W_H2 * nn : (_W_H2 + 1) * nn].reshape(n, n)
    T = work[_W_T * nn : (_W_T + 1) * nn].reshape(n, n)
    Tb = work[_W_TB * nn : (_W_TB + 1) * nn].reshape(n, n)
    Y = work[_W_Y * nn : (_W_Y + 1) * nn].reshape(n, n)
    Q = work[_W_Q * nn : (_W_Q + 1) * nn].reshape(n, n)
    TB = work[_W_TB2 * nn : _W_TB2 * nn + n * ma].reshape(n, ma)
    o = _W_MATS * nn
    G = work[o : o + ma * n].reshape(ma, n)
    o += ma * n
    pw = work[o : o + n * (deg + 1)].reshape(n, deg + 1)
    o += n * (deg + 1)
    wr = work[o : o + n]
    wi = work[o + n : o + 2 * n]
    o += 2 * n
    lwork = work[o : o + 16 * n]
    o += 16 * n
    LU = work[o : o + p * p].reshape(p, p)
    o += p * p
    Ji = work[o : o + p * p].reshape(p, p)
    o += p * p
    b = work[o : o + p]
    d = work[o + p : o + 2 * p]
    w = work[o + 2 * p : o + 3 * p]
    o += 3 * p
    g = work[o : o + n]
    o += n
    u = work[o : o + m]
    out = work[o + m : o + m + _N_OUT]
    piv = iwork[_IW_LEN + 2 * n : _IW_LEN + 2 * n + p]
    out[_OUT_STEPS] = 0.0
    out[_OUT_REFINE] = 0.0
    out[_OUT_PROOF] = 0.0
    out[_OUT_RES] = np.nan

    # 1. A(x) in place from the monomial table
    for j in range(n):
        xi = (x[j] - center[j]) * inv_scale[j]
        q = 1.0
        for e in range(deg + 1):
            pw[j, e] = q
            q *= xi
    Af = work[_W_A * nn : (_W_A + 1) * nn]  # flat views: ravel() would copy in numba
    for i in range(nn):
        Af[i] = fpar[i]
    for k in range(K):
        v = coef[k]
        for j in range(n):
            e = powers[k, j]
            if e != 0:
                v *= pw[j, e]
        Af[index[k]] += v

    # 2. the start: of the last accepted T and its extrapolation (3 T₋₁ − 3 T₋₂ + T₋₃, or linear
    # with two), the one of smaller residual at this A(x) (in smooth flight the extrapolation, by
    # orders of magnitude; when noise or turbulence roughens x it is the worse). Without factors
    # of a recent closed loop, the start's closed loop is factored and must be proved Hurwitz by
    # its certificate (the Kleinman step's condition), else the other start is tried; with them,
    # the accepted T's proof below decides.
    h = ipar[_I_HIST]
    if h == 0:
        ipar[_I_LU] = 0
        out[_OUT_STATUS] = 1.0
        return 1
    n_starts = 1 if (h == 1 or ipar[_I_EXTRAP] == 0) else 2
    res_last = _residual(A, Bh, H0, V, TA, TB, Rm, norm_V)
    res = res_last
    use_last = True
    if n_starts == 2:
        _extrapolate(h, H0, H1, H2, T)
        res = _residual(A, Bh, T, V, TA, TB, Rm, norm_V)
        use_last = not res < res_last
    out[_OUT_START] = 0.0 if use_last else 1.0
    factors = 0  # factorizations this call
    for s_i in range(n_starts):
        if use_last:
            for i in range(n):
                for j in range(n):
                    T[i, j] = H0[i, j]
            if n_starts == 2 or s_i > 0:
                res = _residual(A, Bh, T, V, TA, TB, Rm, norm_V)
        elif s_i > 0:  # the extrapolation, after the last T's closed loop failed
            _extrapolate(h, H0, H1, H2, T)
            res = _residual(A, Bh, T, V, TA, TB, Rm, norm_V)
        if ipar[_I_LU] != 0:
            break
        _closed_loop(A, E, T, TE, Acl)
        if not _lyapunov_factor(Acl, LU, piv, Ji, w):
            out[_OUT_STATUS] = 3.0
            return 3
        factors = 1
        if _certificate(Ji, Y, X, b, d):
            ipar[_I_LU] = 2
            break
        use_last = not use_last
        out[_OUT_START] = 0.0 if use_last else 1.0
    if ipar[_I_LU] == 0:
        out[_OUT_STATUS] = 2.0
        return 2

    # 3. Newton's corrections T ← T + D, (A − E T_f)ᵀ D + D (A − E T_f) = −R(T), T_f the
    # closed loop the factors hold: a Kleinman step (eq (6) in correction form) when T_f = T,
    # a chord step otherwise (linearly convergent, at a rate of order ‖E (T − T_f)‖ / sep).
    # While the residual is above ``goal`` and falls by ``rate`` or more per step, the chord
    # goes on (at most ``max_refine`` steps on one factorization); when it falls slower, the
    # best T's closed loop is factored afresh (at most ``max_steps`` per call) unless that T is
    # already within ``renew``. The T of least residual is kept.
    best_res = res
    for i in range(n):
        for j in range(n):
            Tb[i, j] = T[i, j]
    chords = 0  # chord steps on the present factors
    refined = 0
    fresh = factors == 1  # the factors belong to the current T's closed loop
    while res > goal:
        if not fresh:
            if chords >= max_refine:
                if factors >= max_steps or best_res <= renew:
                    break
                for i in range(n):
                    for j in range(n):
                        T[i, j] = Tb[i, j]
                _closed_loop(A, E, T, TE, Acl)
                if not _lyapunov_factor(Acl, LU, piv, Ji, w):
                    ipar[_I_LU] = 0
                    out[_OUT_STATUS] = 3.0
                    return 3
                ipar[_I_LU] = 1
                factors += 1
                chords = 0
                res = _residual(A, Bh, T, V, TA, TB, Rm, norm_V)
                fresh = True
                continue
            chords += 1
            refined += 1
        newton = fresh  # a Newton step is not judged by the rate (from afar it need not halve)
        fresh = False
        _lyapunov_solve(Ji, Rm, X, b, d)
        for i in range(n):
            for j in range(n):
                T[i, j] += X[i, j]
        prev = res
        res = _residual(A, Bh, T, V, TA, TB, Rm, norm_V)
        if res < best_res:
            best_res = res
            for i in range(n):
                for j in range(n):
                    Tb[i, j] = T[i, j]
        if not newton and not res <= rate * prev:  # slower than the rate: stop this chord
            chords = max_refine
    out[_OUT_STEPS] = factors
    out[_OUT_REFINE] = refined
    if not best_res <= tol:
        ipar[_I_LU] = 0
        out[_OUT_STATUS] = 5.0
        out[_OUT_RES] = best_res
        return 5
    for i in range(n):
        for j in range(n):
            T[i, j] = Tb[i, j]
    res = best_res

    # 4. the proof that A − E T is Hurwitz: the certificate of the factors at hand (moved
    # towards this closed loop while it does not reach), else the eigenvalues
    _closed_loop(A, E, T, TE, Acl)
    proof = 0
    if ipar[_I_LU] == 1:
        ipar[_I_LU] = 2 if _certificate(Ji, Y, X, b, d) else 3
    if ipar[_I_LU] == 2:
        # a certificate of an older closed loop, moved towards this one by chord steps while
        # it does not reach (Y is ill-conditioned where the slow modes are: cond ≈ 1e6 here)
        for _ in range(_Y_UPDATES + 1):
            if _certifies(Y, A, E, T, Acl, Q, X):
                proof = 1
                break
            if not _certificate_update(Acl, Ji, Y, M1, Q, X, b, d):
                ipar[_I_LU] = 3
                break
    if proof == 0 and _eigenvalue_proof(Acl, S, Zc, wr, wi, lwork, iwork):
        proof = 2
        ipar[_I_LU] = 0  # factors too far from here to certify: the next call factors afresh
    if proof == 0:
        ipar[_I_LU] = 0
        out[_OUT_STATUS] = 4.0
        return 4
    out[_OUT_PROOF] = proof

    # 5. feed-forward: (T E − Aᵀ) g = W z − T f; LAPACK must see M, so the buffer holds Mᵀ
    for i in range(n):
        s = 0.0
        for k in range(n_out):
            s += W[i, k] * z[k]
        for k in range(n):
            s -= T[i, k] * f[k]
        g[i] = s
        for j in range(n):
            M1[j, i] = TE[i, j] - A[j, i]
    iwork[0] = n
    iwork[1] = 1
    iwork[4] = 0
    _dgesv(
        iwork[0:].ctypes,
        iwork[1:].ctypes,
        M1.ctypes,
        iwork[0:].ctypes,
        iwork[_IW_LEN:].ctypes,
        g.ctypes,
        iwork[0:].ctypes,
        iwork[4:].ctypes,
    )
    if iwork[4] != 0:
        ipar[_I_LU] = 0
        out[_OUT_STATUS] = 6.0
        return 6

    # accepted: history shift, gain (eq (19)), command (eq (18))
    for i in range(n):
        for j in range(n):
            H2[i, j] = H1[i, j]
            H1[i, j] = H0[i, j]
            H0[i, j] = T[i, j]
    ipar[_I_HIST] = min(h + 1, 3)
    _mm(RinvBt, T, G)
    for i in range(m):
        a = ipar[_I_ACTIVE + i]
        if a < 0:
            u[i] = 0.0
        else:
            s = 0.0
            for k in range(n):
                s += RinvBt[a, k] * g[k] - G[a, k] * x[k]
            u[i] = s
    out[_OUT_RES] = res
    out[_OUT_STATUS] = 0.0
    return 0


def compile_kernel() -> float:
    """Compile (or load from numba's cache) :func:`fpre_step`; return the seconds it took."""
    t0 = time.perf_counter()
    from ftcsim.controllers.model import LTIModel

    n = 2
    model = LTIModel(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]), np.eye(n))
    law = CompiledFPRELaw(model, np.eye(n), np.eye(1))
    law.control(np.zeros(n), np.zeros(n))
    law.control(np.zeros(n), np.zeros(n))
    return time.perf_counter() - t0


# -- the law -----------------------------------------------------------------------------------


def _rows_view(full: np.ndarray, rows: np.ndarray) -> np.ndarray | None:
    """The rows of ``full`` selected by the mask ``rows`` as a view, if they form a slice."""
    idx = np.flatnonzero(rows)
    if idx.size == 0:
        return None
    step = int(idx[1] - idx[0]) if idx.size > 1 else 1
    view = full[idx[0] : idx[-1] + 1 : step]
    return view if np.array_equal(np.arange(idx[0], idx[-1] + 1, step), idx) else None


class CompiledFPRELaw(FPRELaw):
    """:class:`~ftcsim.controllers.fpre.FPRELaw` whose per-call work is one :func:`fpre_step`.

    The scipy path of :class:`FPRELaw` is the reference and the fallback: a cold start, a failed
    check (:data:`STATUS`), a model whose A(x) has no verified monomial table (see
    :mod:`ftcsim.controllers.polynomial`) or a non-finite state takes it for that call. Every
    fallback other than the cold start is appended to :attr:`fallbacks` and reported to
    ``on_fallback`` (the accommodation logs it as an event); the full solve then restarts the
    warm start.

    Parameters
    ----------
    model, Q_out, R, effectiveness, f, x_probe
        As for :class:`FPRELaw`; ``x_probe`` (the trim state) also centres the monomial table.
    tol : float
        Relative residual every accepted T must reach (1e-10, as the newton backend).
    goal : float
        A T above this residual is corrected further (chord steps on the factors at hand) while
        its residual falls by ``rate`` per step: T and u then agree with the exact solution to
        ≈ 1e-11 (module docstring) rather than to cond × tol.
    renew : float
        A correction that falls slower than ``rate`` above this residual gets the best T's closed
        loop factored afresh (a Newton step) while ``max_steps`` allows.
    rate : float
        The least fall of the residual per chord step that keeps the present factors.
    max_steps : int
        Factorizations (Newton steps) allowed per call for the iteration.
    max_refine : int
        Chord steps allowed per factorization and call.

    Attributes
    ----------
    compiled : bool
        Whether the kernel can take this model (else :attr:`not_compiled_reason`).
    fallbacks : list of str
        The reasons of the fallbacks met so far (failed checks only).
    """

    def __init__(
        self,
        model: SDCModel,
        Q_out: np.ndarray,
        R: np.ndarray,
        effectiveness: np.ndarray | None = None,
        f: np.ndarray | None = None,
        x_probe: np.ndarray | None = None,
        tol: float = 1e-10,
        goal: float = 1e-14,
        renew: float = 1e-13,
        rate: float = 0.5,
        max_steps: int = 2,
        max_refine: int = 6,
    ) -> None:
        super().__init__(model, Q_out, R, ScipyCARE(), effectiveness, f, x_probe)
        n = self.C.shape[1]
        center = np.zeros(n) if x_probe is None else np.asarray(x_probe, dtype=float)
        self._stale = False
        self._from_kernel = False
        self.fallbacks: list[str] = []
        self.on_fallback = None
        self.not_compiled_reason = ""
        self._plan: StepPlan | None = None
        try:
            poly = polynomial_form(model, center)
        except NotPolynomialError as err:
            self.not_compiled_reason = str(err)
            return
        self._input_terms(poly.B)
        self._plan = StepPlan.build(
            poly,
            self._E,
            self._RinvBt,
            self.V,
            self.W,
            self.f,
            self.active,
            tol=tol,
            goal=goal,
            renew=renew,
            rate=rate,
            max_steps=max_steps,
            max_refine=max_refine,
        )
        p = self._plan
        self._args = (p.fpar, p.ipar, p.work, p.iwork, p.powers, p.index)
        self._u = p.u
        self._G_view = p.G
        self._G_view.flags.writeable = True
        # full-size G with zero rows for failed inputs, filled from the kernel's once per call
        # through a view of the active rows (a slice: 8 times cheaper than a masked assignment)
        self._G_full_kernel = np.zeros((p.m, p.n))
        self._G_active_rows = _rows_view(self._G_full_kernel, self.active)
        self._G_scattered = False
        self._f_given = False  # the kernel's f is a call's own (control(..., f)), not self.f

    @property
    def compiled(self) -> bool:
        """Whether the kernel takes this model."""
        return self._plan is not None

    @property
    def plan(self) -> StepPlan | None:
        """The kernel's packed arguments (None when not compiled)."""
        return self._plan

    def seed(self, T: np.ndarray) -> None:
        """Warm-start the next call from ``T`` (e.g. a converged Kleinman iterate)."""
        if self._plan is not None:
            self._plan.seed(np.asarray(T, dtype=float))

    def _reference(self, x: np.ndarray, status: int) -> CareSolution:
        """The scipy path for this call; a failed check is recorded; the warm start restarts."""
        sol = FPRELaw.solve(self, x)
        reason = STATUS.get(status, f"status {status}")
        if status != 1:
            self.fallbacks.append(reason)
            if self.on_fallback is not None:
                self.on_fallback(reason)
        sol = CareSolution(sol.T, sol.residual, sol.method, 0, reason)
        self._last_solution = sol
        if self._plan is not None:
            self._plan.seed(sol.T)
        self._from_kernel = self._stale = False
        return sol

    def _after_kernel(self) -> None:
        # the reference attributes are rebuilt from the kernel's outputs only when asked for
        self._from_kernel = True
        self._stale = True
        self._gains = None
        self._G_full = None
        self._G_scattered = False

    @property
    def last_solution(self) -> CareSolution | None:
        """The CARE solution of the last call (built from the kernel's outputs on demand)."""
        self._materialize()
        return self._last_solution

    @last_solution.setter
    def last_solution(self, value: CareSolution | None) -> None:
        self._last_solution = value

    def _materialize(self) -> None:
        """Turn the kernel's outputs into the reference attributes (on demand, not per step)."""
        if not getattr(self, "_stale", False):
            return
        p = self._plan
        assert p is not None
        res, steps = p.outputs[:2].tolist()
        self._A = p.A.copy()
        self._G_active = p.G.copy()
        self._last_solution = CareSolution(p.T.copy(), res, "compiled", int(steps))
        self._stale = False

    def solve(self, x: np.ndarray) -> CareSolution:
        """Solve at x (kernel, else the reference path); see :meth:`FPRELaw.solve`."""
        x = np.ascontiguousarray(x, dtype=float)
        if self._plan is None:
            return FPRELaw.solve(self, x)
        n_out = self.W.shape[1]
        status = fpre_step(x, np.zeros(n_out), *self._args) if np.isfinite(x).all() else 3
        if status != 0:
            return self._reference(x, status)
        self._after_kernel()
        self._materialize()
        assert self.last_solution is not None
        return self.last_solution

    def control(self, x: np.ndarray, z: np.ndarray, f: np.ndarray | None = None) -> np.ndarray:
        """Control u (m,) at x for reference z: one kernel call (a new array).

        ``f`` overrides the law's constant term for this call, in the kernel too (its f slot is
        rewritten, and restored at the next call without one).
        """
        if self._plan is None:
            return FPRELaw.control(self, x, z, f)
        self._kernel_f(f)
        status = fpre_step(x, z, *self._args)
        if status == 0:
            self._after_kernel()
            return self._u.copy()
        x = np.ascontiguousarray(x, dtype=float)
        self._reference(x, status)
        return FPRELaw.control_from_last(self, x, z, f)

    def _kernel_f(self, f: np.ndarray | None) -> None:
        """Give the kernel this call's f: ``f`` when given, else the law's own."""
        assert self._plan is not None
        if f is not None:
            self._plan.f[...] = f
            self._f_given = True
        elif self._f_given:
            self._plan.f[...] = self.f
            self._f_given = False

    def control_from_last(
        self, x: np.ndarray, z: np.ndarray, f: np.ndarray | None = None
    ) -> np.ndarray:
        """Control with the last solved T and A (see :meth:`FPRELaw.control_from_last`)."""
        self._materialize()
        return FPRELaw.control_from_last(self, x, z, f)

    @property
    def G(self) -> np.ndarray:
        """The feedback gain of the last call, full size (m, n)."""
        if self._from_kernel:
            if self._all_active:
                return self._G_view
            if not self._G_scattered:  # the recorder asks every period: no materializing
                if self._G_active_rows is not None:
                    self._G_active_rows[...] = self._G_view
                else:
                    self._G_full_kernel[self.active] = self._G_view
                self._G_scattered = True
            return self._G_full_kernel
        return FPRELaw.G.fget(self)  # type: ignore[attr-defined]

    @property
    def gains(self) -> FPREGains:
        """G, K_z, K_f (eq (25)) of the last call (computed on demand by the reference code)."""
        self._materialize()
        return FPRELaw.gains.fget(self)  # type: ignore[attr-defined]
