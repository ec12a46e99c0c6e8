"""Fault detection by a residual test with a stated false-alarm rate: Kalman innovations and GLR.

The diagnoser of :mod:`ftcsim.controllers.diagnosis` estimates effectiveness and tests the
estimate (a Wald statistic on a long-memory estimate). This module is the other way round, the
classical one: a *fixed* filter on the nominal model makes residuals that are white with a known
covariance while the aircraft is healthy, and a generalized likelihood ratio (GLR) tests them for
the signature each fault hypothesis would leave. Its threshold is then a number with a meaning:
the false-alarm rate per flight hour.

1. Residuals: the innovations of a Kalman filter
-----------------------------------------------
The filter runs on the controller's own model, the SDC model ẋ = A(x) x + d + B(x) δ (eq 11),
propagated over the control period T by Heun's rule with the controller's replica of its actuators
(travel, rate limit, lag; the command held over the period), at the controller's own trim. Its
gain is the steady-state Kalman gain of the model linearised at that trim (the Jacobian of
A(x) x + d) and discretised exactly over T (zero-order hold; Van Loan for the noise), augmented
with

- the design turbulence: the MIL-F-8785C Dryden forming filters (given as a state-space system
  ξ̇ = A_g ξ + B_g w, gusts C_g ξ, unit white w), entering the dynamics as the gusts do
  (ẋ += F_g g) and the air data as air-relative velocities (y = x + H_g g). The spectra are laid
  along the flight path (MIL-HDBK-1797), so the gusts in the model's axes are g = R(x) C_g ξ,
  R the rotation from the path axes by the attitude and the heading off the track
  (:func:`path_to_stability`), evaluated on the filter's own estimate in its prediction (R = I
  at a level trim, where the gain is computed); over each substep the prediction holds the
  gusts' conditional mean over the substep, (1/h) ∫₀ʰ e^{A_g τ} dτ ξ̂, as its exact discretisation
  does, not ξ̂ held. In severe air either approximation, the path axes taken as the model's or
  the gust held at ξ̂ over the period, left the pitch- and yaw-rate innovations coloured enough
  to multiply the false-alarm rate (docs/fdi.md, "Why severe air raised false alarms");
- optional bias states b on chosen rows (ẋ += b), first-order Gauss–Markov with a stated σ and
  correlation time: the slow model error a mismatched trim leaves (a constant moment the model
  does not have);
- white process noise of a stated PSD on every state, and white measurement noise of the
  sensors' declared σ (y = x + …, one channel per state).

With the steady-state gain K and innovation covariance S, the innovations e_k = y_k − H ŝ⁻_k are,
for the linear-Gaussian model, white with covariance S (Anderson & Moore, *Optimal Filtering*,
1979, §5.3; Mehra & Peschon, "An innovations approach to fault detection and diagnosis in dynamic
systems", Automatica 7, 1971). A pure sensor delay of d control periods (every channel) is in the
filter's model exactly: the filter runs d periods behind, on the measurements' own time axis, with
the commands it applied then (a buffer of d commands).

2. Fault signatures and the windowed GLR
----------------------------------------
A surface fault changes the deflection that acts, δ_eff,i = a_i + Δδ_i, a_i the replica's
position. Each hypothesis of surface i is a linear family Δδ_i = φ_iᵀ θ with regressors

==============  ===========================================  =============  ===========
hypothesis      Δδ_i                                         parameters     true values
==============  ===========================================  =============  ===========
loss            −ν a_i                                       ν              1 − η
stuck           −ν a_i + b                                   ν, b           1, δ0
floating        −ν a_i + c f_i(x)                            ν, c           1, 1
hard-over ±     −ν a_i + β r_i^±(t)                          ν, β           1, 1
==============  ===========================================  =============  ===========

f_i is the plant's own floating model (:mod:`ftcsim.aircraft.surfaces`, given by the caller as a
linear form δ_free = S_i (x − x_trim), trail terms r l_v/U and q l_h/U included) through the
floating surface's lag; r_i^± the run from the replica's position at the fault's onset to the ±
stop at the rate limit through the servo (a hard-over); c = 1 and β = 1 are the plant's models.
For a fault from onset k0 the innovations are e_k = ρ_k θ + (white, cov S), with the signature
ρ_k = H M_k, M_{k+1} = Φ (I − K H) M_k + Γ φ_k, M_{k0} = 0 (Γ the input's discretisation): the
filter's error dynamics driven by the fault (Willsky & Jones, "A generalized likelihood ratio
approach to the detection and estimation of jumps in linear systems", IEEE TAC 21(1), 1976;
Basseville & Nikiforov, *Detection of Abrupt Changes*, Prentice Hall 1993, §7.2.1). The regressors
are known before each sample (the commands and the filter's prediction), so for any fixed onset
the GLR statistic

    g = zᵀ J⁺ z,   z = Σ ρ_kᵀ S⁻¹ e_k,   J = Σ ρ_kᵀ S⁻¹ ρ_k   (k from the onset to now)

is χ² with as many degrees of freedom as J has rank — counted, not assumed: with a constant
command a_i and 1 are collinear and the stuck hypothesis has one degree of freedom, not two.
Onsets are tried on a grid of ``stride_s`` over the last ``window_s`` (the window-limited GLR:
Willsky & Jones 1976; Lai, "Sequential changepoint detection in quality control and dynamical
systems", JRSS B 57(4), 1995), the test evaluated every ``stride_s``.

A healthy surface is allowed an effectiveness error: the null hypothesis is ν ≤ ν0
(``effectiveness_uncertainty``; ν < 0 is a surface stronger than the model's), b = c = β = 0. The
statistic is the GLR against that composite null, min over ν ≤ ν0 of (θ̂ − ν e_ν)ᵀ J (θ̂ − ν e_ν),
never larger than the GLR against the true healthy θ, so its tail under any healthy surface within
the bound is at most the χ² tail.

3. Model uncertainty: isolation by direction
--------------------------------------------
Listed entries (r, c) of the model's A are treated as unknown constants within each window: their
signatures (the response to ΔA_rc x_c) are nuisance directions, estimated with θ and projected out
(the GLR with nuisance parameters, Basseville & Nikiforov 1993 §4.2.8 and §7.2.3; Gustafsson,
*Adaptive Filtering and Change Detection*, Wiley 2000, §9.5 on parity/nuisance decoupling). A
derivative error anywhere in those entries, of any size, then leaves the statistic χ² (linear
model); the price is that a fault whose signature lies in the nuisance span cannot be seen: a
floating rudder, to first order a change of N_v and N_r, is then told from a yaw-derivative error
only by its loss of authority, and a loss only through the part of the command that does not
follow the state (the reference, the law's feed-forward). What is left is reported as the rank.

4. Model uncertainty: a threshold that allows for it
---------------------------------------------------
The other way with an uncertain model is to keep every fault direction and raise the threshold
by what the stated model error can do to the statistic — the threshold selector of
Emami-Naeini, Akhter & Rock ("Effect of model uncertainty on failure detection: the threshold
selector", IEEE TAC 33(12), 1988) and the adaptive threshold of observer-based diagnosis (Frank
& Ding, "Survey of robust residual generation and evaluation methods in observer-based fault
detection systems", J. Process Control 7(6), 1997; Ding, *Model-based Fault Diagnosis
Techniques*, Springer 2008, ch. 9–12: the threshold is the bound of the residual's model-error
part over the stated uncertainty, evaluated on the actual input and state). Here in the GLR's
own terms. Each stated error (``uncertainty_bounds``) is a term Δ_j φ_j in one row of ẋ with
|Δ_j| ≤ c_j: φ_j the air-relative state's deviation from trim (a stability derivative), the
model's deflection of a surface (a control derivative). Linear in Δ, it leaves in the
innovations Σ_j ρ^u_j Δ_j, ρ^u_j = H M^u_j with the signature M^u_j from the filter's *start*
(the error acts from the start, not from the onset: what it left in the state estimate before
the onset is in the innovations after it). A hypothesis' score then is z = z₀ + Σ_j J_fu,j Δ_j
(J_fu = Σ ρ_fᵀ S⁻¹ ρ^u, the information across the fault and the error), z₀ the healthy,
error-free score, and in the whitened coordinates of the hypothesis (J = V Λ Vᵀ on its range)
√g moves by at most

    β = Σ_j c_j ‖Λ^-½ Vᵀ J_fu,j‖

(the triangle inequality; √g is a distance from the convex null set in those coordinates, so
1-Lipschitz, the composite null of ν ≤ ν0 included). The test compares the robust statistic
g_rob = (√g − β)₊² with the threshold of section 5: for any error within the bounds,
P(g_rob > h) ≤ P(g₀ > h), so the stated false-alarm rate holds for the linear model. β is
computed on the data (the state and the commands actually flown), so it is large in a
manoeuvre or an initial transient and small in quiet flight; the price is that a fault is seen
only where its signature stands out of the error's by more than β — a loss through the part of
the command that does not follow the state, or once the state is quiet. The constant force and
moments a mismatched trim leaves (mass, c.g.) are not in this bound but in the filter, as bias
states (section 1; Friedland 1969): the filter estimates them, and a fault after that is seen
against the estimate. The same allowance is made when the kind is chosen (section 6): an
offset or a floating gain is claimed only beyond what the stated errors could imitate — a
floating rudder is, to first order, a change of N_v and N_r (k = 0.5 cuts them by 27 and 18 %),
so within ±30 % on the lateral derivatives it is declared lost.

5. The threshold: a false-alarm rate per flight hour
---------------------------------------------------
Per hour the test makes N_tests = (3600 / stride_s) × (window_s / stride_s) × (hypotheses) ×
(surfaces) comparisons. By the union (Bonferroni) bound the expected number of alarms per hour is
at most Σ P(g > h_r) over them, so a threshold h_r = χ²_r⁻¹(1 − λ / N_tests) for a stated rate λ
gives at most λ false alarms per hour whatever the correlation between overlapping windows and
neighbouring onsets (Basseville & Nikiforov 1993, §4.4 on the mean time between false alarms of
window-limited tests; Gustafsson 2000, §3.5 on thresholds). The bound is conservative by at most
about the number of correlated tests that fire together (neighbouring onsets, consecutive
evaluations, nested hypotheses); the harness measures the rate by Monte-Carlo. Each comparison's
smallest rate at which it would have fired, p × N_tests, is reported
(:attr:`GLRDiagnoser.alarm_rate_per_hour`): one fault-free flight gives its alarms at every
stated rate.

6. Decision
-----------
After ``warmup_s``, at each evaluation: of the hypotheses whose statistic exceeds its threshold,
on surfaces not yet declared, the one with the smallest p-value is declared (its surface, kind
and, for a loss, η = 1 − ν̂ clipped to [0, 1]; for a stuck surface its position b̂; for a
hard-over the stop). The filter then takes the declared fault into its model (the surface's
deflection is what the declaration says), the accumulators restart, and the other surfaces are
watched. A declared loss is still tested, on top of its declared η: it may be re-declared as
another kind, or as a loss whose η moved by more than ``eta_change``. A surface declared stuck,
floating or hard-over no longer obeys; its declaration is final. Nothing is withdrawn.

What is handed over is a :class:`~ftcsim.controllers.accommodation.Diagnosis`: the effectiveness
of every declared surface, the disturbance B_i δ0 of the stuck and hard-over ones, and for a
floating surface a faulty model whose A(x) holds the floating surface's effect, A_f = A + B_i S_i
(the surface's deflection S_i (x − x_trim) moves with the flow; with η_i = 0 the law no longer
commands it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.stats

from ftcsim.controllers.accommodation import Diagnosis
from ftcsim.controllers.diagnosis import Declaration, FaultKind, SurfaceEstimate
from ftcsim.controllers.model import SDCModel, model_dimensions

__all__ = [
    "HYPOTHESES",
    "HYPOTHESIS_COLUMNS",
    "COLUMNS_PER_SURFACE",
    "ResidualConfig",
    "GLRDiagnoser",
    "FloatingFaultModel",
    "tests_per_hour",
    "threshold",
    "chi2_logsf",
    "path_to_stability",
]

#: The fault hypotheses tested on each surface.
HYPOTHESES: tuple[str, ...] = ("loss", "stuck", "floating", "hardover+", "hardover-")
#: Regressor columns of each surface: −a (authority), 1 (offset), f (floating), r⁺, r⁻ (runs).
COLUMNS_PER_SURFACE = 5
#: The columns each hypothesis uses (its parameters: ν first).
HYPOTHESIS_COLUMNS: dict[str, tuple[int, ...]] = {
    "loss": (0,),
    "stuck": (0, 1),
    "floating": (0, 2),
    "hardover+": (0, 3),
    "hardover-": (0, 4),
}
_KIND: dict[str, FaultKind] = {
    "loss": "loss",
    "stuck": "stuck",
    "floating": "floating",
    "hardover+": "hardover",
    "hardover-": "hardover",
}
#: What an offset or a floating gain must add to the log-likelihood to be declared: half the
#: χ²₁ 1 % point (a likelihood-ratio test at 1 % against a total loss).
_EXTRA_PARAMETER = 0.5 * float(scipy.stats.chi2.isf(0.01, 1))
#: Relative size below which an eigenvalue of a hypothesis' information is no degree of freedom.
RANK_TOLERANCE = 1e-8


def _bad(name: str, value: object, expected: str) -> ValueError:
    return ValueError(f"ResidualConfig.{name} = {value!r}: expected {expected}")


def _vector(name: str, value: object, n: int, low: float, strict: bool) -> np.ndarray:
    arr = np.array(value, dtype=float).reshape(-1)
    if arr.shape != (n,):
        raise _bad(name, value, f"{n} values")
    ok = np.isfinite(arr) & ((arr > low) if strict else (arr >= low))
    if not ok.all():
        raise _bad(name, value, f"finite values {'>' if strict else '>='} {low:g}")
    return arr


def _matrix(name: str, value: object, shape: tuple[int, int]) -> np.ndarray:
    M = np.array(value, dtype=float)
    if shape[0] * shape[1] == 0 and M.size == 0:
        return np.zeros(shape)
    if M.shape != shape or not np.isfinite(M).all():
        raise _bad(name, value, f"a finite {shape[0]} x {shape[1]} matrix")
    return M


def chi2_logsf(g: float, dof: int) -> float:
    """Log P(χ²_dof > g) for 1 or 2 degrees of freedom, in closed form (scipy is slow per call).

    On the log scale, so that the most significant of several tests is found even where the
    probabilities underflow (χ²₁: log erfc(x), x = √(g/2), by its asymptotic series beyond
    x = 20).
    """
    g = max(float(g), 0.0)
    if dof == 2:
        return -0.5 * g
    if dof == 1:
        x = math.sqrt(0.5 * g)
        if x < 20.0:
            return math.log(math.erfc(x))
        return -x * x - math.log(x * math.sqrt(math.pi)) + math.log1p(-0.5 / (x * x))
    return float(scipy.stats.chi2.logsf(g, dof))


def tests_per_hour(window_s: float, stride_s: float, surfaces: int) -> float:
    """How many GLR comparisons the test makes per flight hour (the union bound's count).

    Parameters
    ----------
    window_s, stride_s : float
        The longest onset tried and the spacing of onsets and evaluations, s.
    surfaces : int
        Number of surfaces watched.

    Returns
    -------
    float
        (3600 / stride) evaluations × (window / stride) onsets × hypotheses × surfaces.
    """
    onsets = max(1, round(window_s / stride_s))
    return 3600.0 / stride_s * onsets * len(HYPOTHESES) * surfaces


def threshold(false_alarms_per_hour: float, dof: int, n_tests_per_hour: float) -> float:
    """The GLR threshold h with P(χ²_dof > h) = λ / N_tests (union bound over the tests).

    Parameters
    ----------
    false_alarms_per_hour : float
        The stated rate λ.
    dof : int
        Degrees of freedom of the statistic (the rank of its information).
    n_tests_per_hour : float
        :func:`tests_per_hour`.

    Returns
    -------
    float
        The threshold on g.
    """
    return float(scipy.stats.chi2.isf(false_alarms_per_hour / n_tests_per_hour, dof))


def path_to_stability(x: np.ndarray) -> np.ndarray:
    """The rotation (3, 3) from the flight-path axes of the turbulence to the model's axes.

    The Dryden spectra are laid along the flight path (MIL-HDBK-1797; the plant lays its air so,
    :mod:`ftcsim.harness.plants.air`): u_g along the horizontal track of the velocity through the
    air mass, v_g to its right, w_g down. From the state's attitude θ, φ (x[6], x[7]) and its
    velocity through the air mass x[0:3], both in the model's (stability) axes: R = T(θ, φ, 0)
    P(χ), T the NED-to-body rotation at zero heading, P(χ) the turn by the track χ found at zero
    heading (only the heading off the track matters). A vector in the path axes is R @ v in the
    model's axes.

    Parameters
    ----------
    x : numpy.ndarray
        The state [U V W P Q R θ φ] (at least 8 entries), stability axes.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
    """
    U, V, W = float(x[0]), float(x[1]), float(x[2])
    cth, sth = math.cos(float(x[6])), math.sin(float(x[6]))
    cph, sph = math.cos(float(x[7])), math.sin(float(x[7]))
    T = np.array(
        [[cth, 0.0, -sth], [sph * sth, cph, sph * cth], [cph * sth, -sph, cph * cth]]
    )  # NED to body at ψ = 0
    north, east = T[:, 0] @ (U, V, W), T[:, 1] @ (U, V, W)
    chi = math.atan2(east, north)
    cc, sc = math.cos(chi), math.sin(chi)
    return T @ np.array([[cc, -sc, 0.0], [sc, cc, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class ResidualConfig:
    """The residual generator and test (module docstring for the semantics).

    Vectors over states have n entries (the model's state order), over surfaces m entries.

    Attributes
    ----------
    measurement_sigma : tuple of float
        The sensors' declared noise σ of each state's measurement (n), in the state's unit.
    process_psd : tuple of float
        White process noise on each state's derivative (n), unit²/s (model error).
    travel_low_rad, travel_high_rad, rate_limit_radps, lag_s : tuple of float
        The controller's actuators (m): stops (from trim), rate limits, servo lags (0: none).
    x_trim : tuple of float
        The controller's trim state (n): the linearisation point and floating reference.
    float_regressor : tuple of tuple of float
        S (m, n): a free surface's zero-hinge-moment deflection δ_free,i = S_i (x − x_trim).
    float_lag_s : float
        The free surface's lag towards δ_free, s.
    gust_A, gust_B, gust_C : tuple of tuple of float
        The design turbulence's forming filters ξ̇ = A_g ξ + B_g w (unit white w), gusts C_g ξ
        (6 outputs: u, v, w, p, q, r gusts along the flight path). Empty: still air.
    gust_input, gust_output : tuple of tuple of float
        F_g, H_g (n, 6): ẋ += F_g g, y = x + H_g g, with g = R(x) C_g ξ the gusts turned from
        the flight-path axes into the model's axes (:func:`path_to_stability`).
    bias_sigma : tuple of float
        Stationary σ of a bias state on each state's derivative (n; 0: none), unit/s.
    bias_tau_s : float
        Correlation time of the bias states, s.
    nuisance : tuple of tuple of int
        Entries (row, column) of A whose errors are projected out (section 3).
    uncertainty_bounds : tuple of tuple (int, int, float)
        Stated model errors the threshold allows for (section 4): (row r, source c, bound),
        a term Δ φ_c in ẋ_r with |Δ| ≤ bound; φ_c is the air-relative state's deviation from
        trim (c < n) or the model's deflection of surface c − n (n ≤ c < n + m), bound in ẋ_r's
        unit per φ_c's. Not with ``nuisance``.
    effectiveness_uncertainty : float
        ν0 ∈ [0, 1): a healthy surface may be this much weaker than the model's.
    delay_steps : int
        The sensors' transport delay, whole control periods.
    window_s, stride_s : float
        The longest onset tried back and the spacing of onsets and evaluations, s.
    false_alarms_per_hour : float
        The stated false-alarm rate λ.
    warmup_s : float
        No decision before this long after the first measurement, s.
    isolation_s : float
        After an alarm, the data gathered this long more before the hypotheses are compared
        and one declared (0: at the alarm), s.
    eta_change : float
        A declared loss is re-declared as a loss only when η moves by more than this.
    actuator_substeps : int
        Steps of the actuator replica per control period.
    """

    measurement_sigma: tuple[float, ...]
    process_psd: tuple[float, ...]
    travel_low_rad: tuple[float, ...]
    travel_high_rad: tuple[float, ...]
    rate_limit_radps: tuple[float, ...]
    lag_s: tuple[float, ...]
    x_trim: tuple[float, ...]
    float_regressor: tuple[tuple[float, ...], ...]
    float_lag_s: float = 0.1
    gust_A: tuple[tuple[float, ...], ...] = ()
    gust_B: tuple[tuple[float, ...], ...] = ()
    gust_C: tuple[tuple[float, ...], ...] = ()
    gust_input: tuple[tuple[float, ...], ...] = ()
    gust_output: tuple[tuple[float, ...], ...] = ()
    bias_sigma: tuple[float, ...] = ()
    bias_tau_s: float = 60.0
    nuisance: tuple[tuple[int, int], ...] = ()
    uncertainty_bounds: tuple[tuple[int, int, float], ...] = ()
    effectiveness_uncertainty: float = 0.0
    delay_steps: int = 0
    window_s: float = 2.0
    stride_s: float = 0.25
    false_alarms_per_hour: float = 0.01
    warmup_s: float = 1.0
    isolation_s: float = 0.5
    eta_change: float = 0.2
    actuator_substeps: int = 1

    def __post_init__(self) -> None:
        n, m = self.n, self.m
        _vector("measurement_sigma", self.measurement_sigma, n, 0.0, strict=True)
        _vector("process_psd", self.process_psd, n, 0.0, strict=False)
        _vector("rate_limit_radps", self.rate_limit_radps, m, 0.0, strict=True)
        _vector("lag_s", self.lag_s, m, 0.0, strict=False)
        _vector("travel_high_rad", self.travel_high_rad, m, 0.0, strict=True)
        lo = _vector("travel_low_rad", self.travel_low_rad, m, -math.inf, strict=True)
        if not (lo < 0).all():
            raise _bad("travel_low_rad", self.travel_low_rad, f"{m} values < 0")
        _vector("x_trim", self.x_trim, n, -math.inf, strict=True)
        _matrix("float_regressor", self.float_regressor, (m, n))
        if self.bias_sigma:
            _vector("bias_sigma", self.bias_sigma, n, 0.0, strict=False)
        k = np.array(self.gust_A, dtype=float).reshape(-1).size
        if k:
            kg = np.array(self.gust_A, dtype=float).shape[0]
            _matrix("gust_A", self.gust_A, (kg, kg))
            w = np.array(self.gust_B, dtype=float).shape[-1] if np.size(self.gust_B) else 0
            _matrix("gust_B", self.gust_B, (kg, w))
            _matrix("gust_C", self.gust_C, (6, kg))
            _matrix("gust_input", self.gust_input, (n, 6))
            _matrix("gust_output", self.gust_output, (n, 6))
        for r, c in self.nuisance:
            if not (0 <= r < n and 0 <= c < n):
                raise _bad("nuisance", self.nuisance, f"entries (row, column) in 0..{n - 1}")
        for item in self.uncertainty_bounds:
            ok = len(item) == 3
            if ok:
                r, c, b = item
                ok = (
                    isinstance(r, int)
                    and isinstance(c, int)
                    and 0 <= r < n
                    and 0 <= c < n + m
                    and math.isfinite(b)
                    and b >= 0
                )
            if not ok:
                raise _bad(
                    "uncertainty_bounds",
                    item,
                    f"(row 0..{n - 1}, source 0..{n + m - 1}, bound >= 0)",
                )
        if self.uncertainty_bounds and self.nuisance:
            raise _bad("uncertainty_bounds", self.uncertainty_bounds, "no nuisance entries too")
        for name in ("float_lag_s", "bias_tau_s", "window_s", "stride_s", "false_alarms_per_hour"):
            v = getattr(self, name)
            if isinstance(v, bool) or not (math.isfinite(v) and v > 0):
                raise _bad(name, v, "a finite number > 0")
        if not 0.0 < self.eta_change < 1.0:
            raise _bad("eta_change", self.eta_change, "in (0, 1)")
        if not 0.0 <= self.effectiveness_uncertainty < 1.0:
            raise _bad("effectiveness_uncertainty", self.effectiveness_uncertainty, "in [0, 1)")
        for name in ("warmup_s", "isolation_s"):
            v = getattr(self, name)
            if isinstance(v, bool) or not (math.isfinite(v) and v >= 0):
                raise _bad(name, v, "a finite number >= 0")
        if self.window_s < self.stride_s:
            raise _bad("window_s", self.window_s, f"at least stride_s = {self.stride_s}")
        for name in ("delay_steps", "actuator_substeps"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < (name == "actuator_substeps"):
                raise _bad(name, v, "a whole number" + (" >= 1" if v != "delay_steps" else ""))

    @property
    def n(self) -> int:
        """State dimension."""
        return len(self.measurement_sigma)

    @property
    def m(self) -> int:
        """Number of surfaces."""
        return len(self.rate_limit_radps)


class FloatingFaultModel:
    """The nominal model with free surfaces trailing their flow: A_f(x) = A(x) + Σ B_i(x) S_i.

    A floating surface's deflection δ_free,i = S_i (x − x_trim) moves with the state, so its
    effect belongs in A(x), not in a disturbance; d changes by −B_i S_i x_trim (zero when the
    trim has no sideslip, pitch or roll-rate terms).

    Parameters
    ----------
    base : SDCModel
        The nominal model.
    rows : dict of int to numpy.ndarray
        The floating surfaces' indices and their S_i (n,).
    x_trim : numpy.ndarray
        The trim the floating regressor is measured from.
    """

    def __init__(self, base: SDCModel, rows: dict[int, np.ndarray], x_trim: np.ndarray) -> None:
        self.base = base
        self.rows = {int(i): np.asarray(s, dtype=float).copy() for i, s in rows.items()}
        self.C = base.C
        x0 = np.asarray(x_trim, dtype=float)
        B0 = np.asarray(base.B(x0), dtype=float)
        shift = sum((B0[:, i] * float(s @ x0) for i, s in self.rows.items()), np.zeros(len(x0)))
        self.d = np.asarray(base.d, dtype=float).reshape(-1) - shift

    def A(self, x: np.ndarray) -> np.ndarray:
        """A(x) + Σ B_i(x) S_i over the floating surfaces."""
        A = np.array(self.base.A(x), dtype=float)
        B = np.asarray(self.base.B(x), dtype=float)
        for i, s in self.rows.items():
            A += np.outer(B[:, i], s)
        return A

    def B(self, x: np.ndarray) -> np.ndarray:
        """The nominal B(x) (the law's effectiveness zeroes the floating columns)."""
        return self.base.B(x)


def _servo(pos: np.ndarray, target: np.ndarray, gain: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """One replica step: first-order lag towards ``target``, then the rate limit."""
    return pos + np.clip((target - pos) * gain, -rate, rate)


class GLRDiagnoser:
    """Kalman innovations on the nominal model, tested by a windowed GLR (module docstring).

    Usage, once per control step in time order (the interface of
    :class:`~ftcsim.controllers.diagnosis.SurfaceDiagnoser`)::

        diag = GLRDiagnoser(model, config, period_s)
        new = diag.step(t_s, x_measured, u_applied)   # u_applied: the command held since last step

    Parameters
    ----------
    model : SDCModel
        The controller's nominal model.
    config : ResidualConfig
        Filter and test.
    period_s : float
        The control period, s.
    """

    def __init__(self, model: SDCModel, config: ResidualConfig, period_s: float) -> None:
        if not (math.isfinite(period_s) and period_s > 0):
            raise ValueError(f"GLRDiagnoser.period_s = {period_s!r}: expected a number > 0")
        self.model = model
        self.config = cfg = config
        self.T = T = float(period_s)
        n, m = cfg.n, cfg.m
        self.n, self.m = n, m
        self.k = 0  # no gust columns are recorded (the interface of SurfaceDiagnoser)
        x0 = np.array(cfg.x_trim, dtype=float)
        model_dimensions(model, x0)
        self._x0 = x0
        self._S = np.array(cfg.float_regressor, dtype=float)
        self._lo = np.array(cfg.travel_low_rad, dtype=float)
        self._hi = np.array(cfg.travel_high_rad, dtype=float)
        sub = cfg.actuator_substeps
        h = T / sub
        self._sub = sub
        self._rate_step = np.array(cfg.rate_limit_radps, dtype=float) * h
        self._lag_gain = np.array(
            [1.0 - math.exp(-h / L) if L > 0 else 1.0 for L in cfg.lag_s], dtype=float
        )
        self._float_sub_gain = 1.0 - math.exp(-h / cfg.float_lag_s)
        self._build_filter()
        self._build_test()
        self._reset_state()

    # -- construction ----------------------------------------------------------------------

    def _jacobian(self) -> np.ndarray:
        x0, n = self._x0, self.n
        J = np.empty((n, n))
        for j in range(n):
            hj = 1e-6 * max(1.0, abs(x0[j]))
            xp, xm = x0.copy(), x0.copy()
            xp[j] += hj
            xm[j] -= hj
            J[:, j] = (self._f(xp, np.zeros(self.m)) - self._f(xm, np.zeros(self.m))) / (2 * hj)
        return J

    def _f(self, x: np.ndarray, delta: np.ndarray) -> np.ndarray:
        mdl = self.model
        return (
            np.asarray(mdl.A(x), dtype=float) @ x
            + np.asarray(mdl.d, dtype=float).reshape(-1)
            + np.asarray(mdl.B(x), dtype=float) @ delta
        )

    def _build_filter(self) -> None:
        cfg, n, T = self.config, self.n, self.T
        Ag = np.array(cfg.gust_A, dtype=float)
        kg = Ag.shape[0] if Ag.size else 0
        bias = np.array(cfg.bias_sigma, dtype=float) if cfg.bias_sigma else np.zeros(n)
        rows_b = np.flatnonzero(bias > 0)
        nb = len(rows_b)
        N = n + kg + nb
        self.N, self.kg, self._rows_b = N, kg, rows_b
        Ac = np.zeros((N, N))
        Qc = np.zeros((N, N))
        Ac[:n, :n] = self._jacobian()
        Qc[:n, :n] = np.diag(np.array(cfg.process_psd, dtype=float))
        H = np.zeros((n, N))
        H[:, :n] = np.eye(n)
        self._Cg = np.zeros((6, kg))
        self._Fg = np.zeros((n, 6))
        self._Hg = np.zeros((n, 6))
        if kg:
            Bg = np.array(cfg.gust_B, dtype=float)
            self._Cg = Cg = np.array(cfg.gust_C, dtype=float)
            self._Fg = np.array(cfg.gust_input, dtype=float)
            self._Hg = np.array(cfg.gust_output, dtype=float)
            R0 = scipy.linalg.block_diag(*(2 * [path_to_stability(self._x0)]))  # at trim
            Ac[:n, n : n + kg] = self._Fg @ R0 @ Cg
            Ac[n : n + kg, n : n + kg] = Ag
            Qc[n : n + kg, n : n + kg] = Bg @ Bg.T
            H[:, n : n + kg] = self._Hg @ R0 @ Cg
        for j, r in enumerate(rows_b):
            Ac[r, n + kg + j] = 1.0
            Ac[n + kg + j, n + kg + j] = -1.0 / cfg.bias_tau_s
            Qc[n + kg + j, n + kg + j] = 2.0 * bias[r] ** 2 / cfg.bias_tau_s
        # exact discretisation: Φ and Q_d (Van Loan), Γ = ∫ e^{Aτ} dτ (zero-order hold)
        V = np.zeros((2 * N, 2 * N))
        V[:N, :N] = -Ac
        V[:N, N:] = Qc
        V[N:, N:] = Ac.T
        E = scipy.linalg.expm(V * T)
        Phi = E[N:, N:].T
        Qd = Phi @ E[:N, N:]
        Qd = 0.5 * (Qd + Qd.T)
        Z = np.zeros((2 * N, 2 * N))
        Z[:N, :N] = Ac
        Z[:N, N:] = np.eye(N)
        Gam = scipy.linalg.expm(Z * T)[:N, N:]
        R = np.diag(np.array(cfg.measurement_sigma, dtype=float) ** 2)
        P = scipy.linalg.solve_discrete_are(Phi.T, H.T, Qd, R)
        S = H @ P @ H.T + R
        S = 0.5 * (S + S.T)
        self.K = P @ H.T @ np.linalg.inv(S)  # the steady state the filter's gain converges to
        self.S = S
        self.Phi, self.H, self.Gamma, self.Q_d, self.R = Phi, H, Gam, Qd, R
        # the initial covariance: x̂ = y at the first measurement (its noise and the gusts'
        # air-relative part), the gusts and biases at their stationary covariance
        P0 = np.zeros((N, N))
        if kg:
            Pg = scipy.linalg.solve_continuous_lyapunov(Ag, -Qc[n : n + kg, n : n + kg])
            P0[n : n + kg, n : n + kg] = Pg
            Hg = H[:, n : n + kg]
            P0[:n, :n] = Hg @ Pg @ Hg.T
            P0[:n, n : n + kg] = -Hg @ Pg
            P0[n : n + kg, :n] = P0[:n, n : n + kg].T
        P0[:n, :n] += R
        for j, r in enumerate(rows_b):
            P0[n + kg + j, n + kg + j] = bias[r] ** 2
        self._P0 = P0
        self._Phi_g = Phi[n : n + kg, n : n + kg]
        self._Phi_b = Phi[n + kg :, n + kg :]
        # per substep h: the gusts' transition and their conditional mean over it, (1/h) ∫ e^{A_g τ}
        h = T / self._sub
        self._Phi_gh, self._mean_gh = np.zeros((kg, kg)), np.zeros((kg, kg))
        if not kg:
            return
        Zg = np.zeros((2 * kg, 2 * kg))
        Zg[:kg, :kg] = Ag
        Zg[:kg, kg:] = np.eye(kg)
        Eg = scipy.linalg.expm(Zg * h)
        self._Phi_gh, self._mean_gh = Eg[:kg, :kg], Eg[:kg, kg:] / h

    def _build_test(self) -> None:
        cfg, m = self.config, self.m
        B0 = np.asarray(self.model.B(self._x0), dtype=float)
        Gx = self.Gamma[:, : self.n]
        self.n_fault = COLUMNS_PER_SURFACE * m
        nu = [(r, c) for r, c in cfg.nuisance]
        self.n_col = self.n_fault + len(nu)
        G = np.zeros((self.N, self.n_col))
        for i in range(m):
            G[:, COLUMNS_PER_SURFACE * i : COLUMNS_PER_SURFACE * (i + 1)] = (Gx @ B0[:, i])[:, None]
        for j, (r, _) in enumerate(nu):
            G[:, self.n_fault + j] = Gx[:, r]
        self._G_in = G
        self._nu_cols = np.array([c for _, c in nu], dtype=int)
        # the stated model errors (section 4): their signatures from the filter's start
        unc = [(int(r), int(c), float(b)) for r, c, b in cfg.uncertainty_bounds if b > 0]
        self.n_unc = len(unc)
        self._G_u = np.zeros((self.N, self.n_unc))
        for j, (r, _, _) in enumerate(unc):
            self._G_u[:, j] = Gx[:, r]
        self._unc_src = np.array([c for _, c, _ in unc], dtype=int)
        self._unc_bound = np.array([b for _, _, b in unc], dtype=float)
        self.n_onsets = max(1, round(cfg.window_s / cfg.stride_s))
        self._stride = max(1, round(cfg.stride_s / self.T))
        self.n_tests_per_hour = tests_per_hour(cfg.window_s, cfg.stride_s, m)
        self.thresholds = {
            r: threshold(cfg.false_alarms_per_hour, r, self.n_tests_per_hour) for r in (1, 2)
        }

    def _reset_state(self) -> None:
        m, n, N = self.m, self.n, self.N
        self._s: np.ndarray | None = None  # filter posterior [x̂, ξ̂, b̂]
        self._act = np.zeros(m)  # replica position (from trim)
        self._float = np.zeros(m)  # the free-surface replica (lagged δ_free)
        self._u_buf: list[np.ndarray] = []  # commands awaiting the delayed measurements
        self._t_first: float | None = None
        self._t_last: float | None = None
        self._j = 0  # filter step (measurement time axis)
        self._declared: dict[int, Declaration] = {}
        self._decl_model: dict[int, tuple[str, float, float | None]] = {}
        self._decl_ramp = np.zeros(m)
        self.declarations: list[Declaration] = []
        self.alarms: list[float] = []  # when a test crossed its threshold
        self.estimate: SurfaceEstimate | None = None
        self.alarm_rate_per_hour = np.full(m, np.inf)
        self.statistic = np.zeros(m)
        self.dof = np.zeros(m, dtype=int)
        self.innovation = np.zeros(n)
        # the time-varying Kalman filter's prior covariance, from the first measurement on
        self._P = self.Phi @ self._P0 @ self.Phi.T + self.Q_d
        self._Phi_e = self.Phi.copy()
        self._converged = False
        self._M_u = np.zeros((N, self.n_unc))  # the stated errors' signatures since the start
        self._clear_onsets()
        del n, N

    def _clear_onsets(self) -> None:
        No, N, C, m = self.n_onsets + 1, self.N, self.n_col, self.m
        self._M = np.zeros((No, N, C))
        self._J = np.zeros((No, C, C))
        self._z = np.zeros((No, C))
        self._J_fu = np.zeros((No, self.n_fault, self.n_unc))  # fault × stated-error information
        self._count = np.zeros(No, dtype=int)
        self._active = np.zeros(No, dtype=bool)
        self._onset_t = np.zeros(No)
        self._ramp = np.zeros((No, m, 2))  # the hard-over runs from each onset
        self._next_slot = 0
        self._alarm_s: float | None = None  # an alarm awaiting its isolation (slot −1)

    # -- public interface ------------------------------------------------------------------

    @property
    def declared(self) -> dict[int, Declaration]:
        """The declaration in force for each diagnosed surface."""
        return dict(self._declared)

    @property
    def gust_estimate(self) -> np.ndarray:
        """No gust columns are recorded for this diagnoser (empty)."""
        return np.zeros(0)

    @property
    def state_estimate(self) -> np.ndarray:
        """The filter's current posterior state x̂ (n; NaN before the first measurement)."""
        return np.full(self.n, np.nan) if self._s is None else self._s[: self.n].copy()

    def step(
        self, t_s: float, x_meas: np.ndarray, u_applied: np.ndarray | None
    ) -> Declaration | None:
        """Take the measurement at ``t_s``; return a new declaration if the test fired.

        Parameters
        ----------
        t_s : float
            Time of the call, s (one control period after the previous one).
        x_meas : numpy.ndarray
            The measured state (n,): the state ``delay_steps`` periods ago.
        u_applied : numpy.ndarray or None
            The command (m,, from trim) held since the previous call; None at the first call.

        Returns
        -------
        Declaration or None
        """
        t_s = float(t_s)
        y = np.asarray(x_meas, dtype=float).reshape(-1)
        if y.shape != (self.n,):
            raise ValueError(f"GLRDiagnoser.step: x_meas has shape {y.shape}")
        if self._t_last is not None and t_s < self._t_last:
            raise ValueError(f"GLRDiagnoser.step: time went backwards ({t_s} < {self._t_last})")
        self._t_last = t_s
        if self._s is None:
            self._t_first = t_s
            self._s = np.zeros(self.N)
            self._s[: self.n] = y
            # the commands before the first call: trim (zero), as many as the delay needs
            self._u_buf = [np.zeros(self.m) for _ in range(self.config.delay_steps)]
            self._start_onset(t_s)
            self.estimate = self._estimate(t_s)
            return None
        if u_applied is None:
            raise ValueError("GLRDiagnoser.step: u_applied is needed after the first call")
        u = np.asarray(u_applied, dtype=float).reshape(-1)
        if u.shape != (self.m,):
            raise ValueError(f"GLRDiagnoser.step: u_applied has shape {u.shape}")
        self._u_buf.append(u)
        u_then = self._u_buf.pop(0)  # the command held over the measured period
        self._filter_step(u_then, y)
        self._j += 1
        t_meas = t_s - self.config.delay_steps * self.T
        decl = None
        if self._j % self._stride == 0:
            decl = self._evaluate(t_s, t_meas)
            self._start_onset(t_meas)
        self.estimate = self._estimate(t_s)
        return decl

    # -- the filter and the signatures --------------------------------------------------------

    def _propagate(
        self, x: np.ndarray, u: np.ndarray, xi: np.ndarray, bias: np.ndarray, free: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """x̂ over one period, with the replica's substeps (servo, then an RK4 step held).

        The controller integrates its own model as the simulation integrates a plant: per
        substep the surfaces move (the replica's servo, the declared faults' surfaces), then
        the state takes one RK4 step with them and the substep's mean gusts held (turned into
        the model's axes at the substep's start), ``bias`` (n) added to ẋ. Returns the predicted
        state and the replica's and the free surface's mean positions over the period (the
        regressors).
        """
        target = np.clip(u, self._lo, self._hi)
        h = self.T / self._sub
        pos, fl = self._act, self._float
        acc_a, acc_f, acc_d = np.zeros(self.m), np.zeros(self.m), np.zeros(self.m)
        for _ in range(self._sub):
            pos = _servo(pos, target, self._lag_gain, self._rate_step)
            fl = fl + (free - fl) * self._float_sub_gain
            for i, (kind, _, p) in self._decl_model.items():
                if kind == "hardover":
                    stop = self._hi[i] if float(p) > 0 else self._lo[i]  # type: ignore[arg-type]
                    self._decl_ramp[i] = self._decl_ramp[i] + np.clip(
                        (stop - self._decl_ramp[i]) * self._lag_gain[i],
                        -self._rate_step[i],
                        self._rate_step[i],
                    )
            delta = self._delta_eff(pos, fl)
            extra = bias
            if self.kg:
                extra = bias + self._Fg @ self._gusts_in_model_axes(x, self._mean_gh @ xi)
                xi = self._Phi_gh @ xi
            k1 = self._f(x, delta) + extra
            k2 = self._f(x + 0.5 * h * k1, delta) + extra
            k3 = self._f(x + 0.5 * h * k2, delta) + extra
            k4 = self._f(x + h * k3, delta) + extra
            x = x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            acc_a += pos
            acc_f += fl
            acc_d += delta
        self._act, self._float = pos, fl
        self._d_model = acc_d / self._sub  # what the model's surfaces did (declared faults in)
        return x, acc_a / self._sub, acc_f / self._sub

    def _delta_eff(self, a: np.ndarray, f: np.ndarray) -> np.ndarray:
        """The deflections the filter's model applies: declared faults in place."""
        delta = a.copy()
        for i, (kind, eta, pos) in self._decl_model.items():
            if kind == "loss":
                delta[i] = eta * a[i]
            elif kind == "floating":
                delta[i] = f[i]
            elif kind == "stuck":
                delta[i] = float(pos)  # type: ignore[arg-type]
            else:  # hard-over: the run to the stop
                delta[i] = self._decl_ramp[i]
        return delta

    def _gusts_in_model_axes(self, x: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """The gusts g = R(x) C_g ξ (6: u, v, w, p, q, r) in the model's axes at state x."""
        R = path_to_stability(x)
        g = self._Cg @ xi
        return np.concatenate([R @ g[:3], R @ g[3:]])

    def predicted_measurement(self, s: np.ndarray) -> np.ndarray:
        """What the sensors would read at the filter state s = [x̂, ξ̂, b̂]: x̂ + H_g g (n,)."""
        s = np.asarray(s, dtype=float)
        x = s[: self.n]
        if not self.kg:
            return x.copy()
        return x + self._Hg @ self._gusts_in_model_axes(x, s[self.n : self.n + self.kg])

    def air_relative(self, s: np.ndarray) -> np.ndarray:
        """The state relative to the air of a filter state s = [x̂, ξ̂, b̂] (n,).

        As the aerodynamics and a free surface see it: the air data's velocities
        (y = x + H_g g: U, V, W less the gusts) and the rates less the rotational gusts
        (P − p_g, Q − q_g, R − r_g); x̂ itself is ground-relative.
        """
        s = np.asarray(s, dtype=float)
        x = s[: self.n]
        if not self.kg:
            return x.copy()
        g = self._gusts_in_model_axes(x, s[self.n : self.n + self.kg])
        x_air = x + self._Hg @ g
        x_air[3:6] -= g[3:6]
        return x_air

    def _filter_step(self, u: np.ndarray, y: np.ndarray) -> None:
        assert self._s is not None
        n, kg = self.n, self.kg
        s = self._s
        x, xi, b = s[:n], s[n : n + kg], s[n + kg :]
        x_air_hat = self.air_relative(s)
        free = self._S @ (x_air_hat - self._x0)  # where a free surface trails to
        bias = np.zeros(n)
        bias[self._rows_b] = b
        s_pred = np.empty_like(s)
        s_pred[:n], _, f = self._propagate(x, u, xi, bias, free)
        s_pred[n : n + kg] = self._Phi_g @ xi
        s_pred[n + kg :] = self._Phi_b @ b
        # the signatures: regressors of the period just flown
        phi = self._regressors(self._d_model, f, x_air_hat)
        act = self._active
        self._M[act] = self.Phi_e_apply(self._M[act]) + self._G_in[None] * phi[act][:, None, :]
        if self.n_unc:
            self._M_u = self.Phi_e_apply(self._M_u) + self._G_u * self._unc_regressors(x_air_hat)
        K, W = self._gain()
        e = y - self.predicted_measurement(s_pred)
        we = W @ e
        WH = W @ self.H
        rho = WH @ self._M[act]  # (onsets, n, C)
        self._J[act] += np.matmul(rho.transpose(0, 2, 1), rho)
        self._z[act] += np.einsum("onc,n->oc", rho, we)
        if self.n_unc:
            rho_u = WH @ self._M_u  # (n, U): the stated errors' innovations per unit error
            self._J_fu[act] += np.einsum("onf,nu->ofu", rho[:, :, : self.n_fault], rho_u)
        self._count[act] += 1
        self._s = s_pred + K @ e
        self.innovation = we

    def _gain(self) -> tuple[np.ndarray, np.ndarray]:
        """The Kalman gain and whitening W (W S Wᵀ = I); the covariance moves on.

        The covariance recursion is the linear model's (at trim), independent of the data; once
        it has converged to the steady state it is no longer stepped.
        """
        P, H = self._P, self.H
        if self._converged:
            return self._K_k, self._W_k
        S = H @ P @ H.T + self.R
        S = 0.5 * (S + S.T)
        K = np.linalg.solve(S, H @ P).T
        IKH = np.eye(self.N) - K @ H
        P_post = IKH @ P @ IKH.T + K @ self.R @ K.T
        P_next = self.Phi @ P_post @ self.Phi.T + self.Q_d
        P_next = 0.5 * (P_next + P_next.T)
        W = np.linalg.inv(np.linalg.cholesky(S))
        self._Phi_e = self.Phi @ IKH  # the error dynamics the next signature step sees
        self._converged = bool(
            np.max(np.abs(P_next - P)) <= 1e-9 * max(float(np.max(np.abs(P))), 1e-300)
        )
        self._P, self._K_k, self._W_k = P_next, K, W
        return K, W

    def Phi_e_apply(self, M: np.ndarray) -> np.ndarray:
        """Φ (I − K H) applied to a stack of signature matrices."""
        return np.matmul(self._Phi_e, M)

    def _regressors(self, a: np.ndarray, f: np.ndarray, x_air: np.ndarray) -> np.ndarray:
        """φ of every active onset (onsets, C): −a, 1, f, r⁺, r⁻ per surface, then Δx_c.

        ``a`` is what the model's surface did over the period: the replica's position, or for a
        declared surface the declared fault's deflection (its hypotheses are tested on top).
        The nuisance regressors are the air-relative state's (the aerodynamics see it).
        """
        No, m = self.n_onsets + 1, self.m
        phi = np.zeros((No, self.n_col))
        act = self._active
        # the hard-over runs: each onset's replica towards either stop
        ramp = self._ramp
        for i in range(m):
            for sgn, stop in ((0, self._hi[i]), (1, self._lo[i])):
                r = ramp[:, i, sgn]
                mid = r.copy()
                acc = np.zeros(No)
                for _ in range(self._sub):
                    mid = mid + np.clip(
                        (stop - mid) * self._lag_gain[i], -self._rate_step[i], self._rate_step[i]
                    )
                    acc += mid
                ramp[act, i, sgn] = mid[act]
                phi[:, COLUMNS_PER_SURFACE * i + 3 + sgn] = acc / self._sub
        for i in range(m):
            c = COLUMNS_PER_SURFACE * i
            phi[:, c] = -a[i]
            phi[:, c + 1] = 1.0
            phi[:, c + 2] = f[i]
        if len(self._nu_cols):
            phi[:, self.n_fault :] = (x_air - self._x0)[self._nu_cols]
        return phi

    def _unc_regressors(self, x_air: np.ndarray) -> np.ndarray:
        """φ of the stated model errors over the period: state deviation or deflection."""
        return np.concatenate([x_air - self._x0, self._d_model])[self._unc_src]

    def _start_onset(self, t_meas: float) -> None:
        """Open a new onset at the current filter step (replacing the oldest)."""
        k = self._next_slot
        self._M[k] = 0.0
        self._J[k] = 0.0
        self._z[k] = 0.0
        self._J_fu[k] = 0.0
        self._count[k] = 0
        self._active[k] = True
        self._onset_t[k] = t_meas
        self._ramp[k] = self._act[:, None]  # the runs start where the replica is
        self._next_slot = (k + 1) % self.n_onsets

    # -- the test ----------------------------------------------------------------------------

    def _projected(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Fault information and score with the nuisance directions projected out, per onset."""
        F = self.n_fault
        J, z = self._J, self._z
        Jff, zf = J[:, :F, :F], z[:, :F]
        if self.n_col == F:
            return Jff, zf, np.einsum("oii->oi", Jff)
        Jfn, Jnn, zn = J[:, :F, F:], J[:, F:, F:], z[:, F:]
        Jnn_p = np.linalg.pinv(Jnn, rcond=1e-10, hermitian=True)
        Jp = Jff - Jfn @ Jnn_p @ Jfn.transpose(0, 2, 1)
        zp = zf - np.einsum("oab,ob->oa", Jfn @ Jnn_p, zn)
        return 0.5 * (Jp + Jp.transpose(0, 2, 1)), zp, np.einsum("oii->oi", Jff)

    def _glr(
        self,
        Js: np.ndarray,
        zs: np.ndarray,
        scale: np.ndarray,
        Ju: np.ndarray | None = None,
    ) -> tuple[float, int, np.ndarray]:
        """Statistic against the composite null (ν ≤ ν0), its rank and the estimate θ̂.

        With stated model errors (``Ju``: the hypothesis' information across them, one column
        per error) the statistic is the robust one of section 4, (√g − β)₊², β the largest
        shift the errors within their bounds can give √g.
        """
        lam, V = np.linalg.eigh(Js)
        tol = RANK_TOLERANCE * max(float(np.max(scale)), 1e-300)
        keep = lam > tol
        r = int(keep.sum())
        if r == 0:
            return 0.0, 0, np.zeros(len(zs))
        Vk = V[:, keep]
        theta = Vk @ ((Vk.T @ zs) / lam[keep])
        shift = 0.0
        if Ju is not None and Ju.size:
            # each error's whitened shift of the estimate, ‖Λ^-½ Vᵀ J_fu e_j‖, times its bound
            Wu = (Vk.T @ Ju) / np.sqrt(lam[keep])[:, None]
            shift = float(np.sqrt(np.sum(Wu * Wu, axis=0)) @ self._unc_bound)
        g = float(zs @ theta)
        # the null: θ = ν e_ν with ν ≤ ν0 (e_ν the authority column, first)
        Je = Js[:, 0]
        ee = float(Je[0])
        if ee > tol:
            nu = min(float(Je @ theta) / ee, self.config.effectiveness_uncertainty)
            d = theta.copy()
            d[0] -= nu
            # the statistic on the hypothesis' range (Js θ̂ = z on it)
            g = float(d @ Js @ d)
        g = max(g, 0.0)
        if shift > 0.0:
            g = max(math.sqrt(g) - shift, 0.0) ** 2
        return g, r, theta

    def _tests(
        self, slots: np.ndarray, Jp: np.ndarray, zp: np.ndarray, diag: np.ndarray
    ) -> tuple[float, int, str, int, np.ndarray] | None:
        """Every hypothesis of every watched surface at the onsets ``slots``; the best alarm.

        Also sets each surface's statistic, rank, fit and alarm rate (the smallest stated rate
        at which it would have fired). With stated model errors the statistic is the robust
        one (section 4), for the alarm and for the choice of onset and surface alike.
        """
        best: tuple[float, int, str, int, np.ndarray] | None = None
        for i in range(self.m):
            if self._decl_model.get(i, ("loss",))[0] != "loss":
                continue  # a surface that no longer obeys: its declaration is final
            base = COLUMNS_PER_SURFACE * i
            p_best = math.inf  # log p
            for hyp in HYPOTHESES:
                cols = [base + c for c in HYPOTHESIS_COLUMNS[hyp]]
                ix = np.ix_(cols, cols)
                for o in slots:
                    Ju = self._J_fu[o][cols] if self.n_unc else None
                    g, r, theta = self._glr(Jp[o][ix], zp[o][cols], diag[o][cols], Ju)
                    if r == 0:
                        continue
                    p = chi2_logsf(g, r)
                    if p < p_best:
                        p_best = p
                        self.statistic[i], self.dof[i] = g, r
                        j_nu = float(Jp[o][cols[0], cols[0]])
                        std = 1.0 / math.sqrt(j_nu) if j_nu > 0 else math.inf
                        self._fit[i] = (hyp, theta, std)
                    if g > self.thresholds[r] and (best is None or p < best[0]):
                        best = (p, i, hyp, int(o), theta)
            level = math.exp(p_best) * self.n_tests_per_hour if p_best < math.inf else math.inf
            self.alarm_rate_per_hour[i] = min(self.alarm_rate_per_hour[i], level)
        return best

    def _classify(
        self, Jp: np.ndarray, zp: np.ndarray, i: int, J_fu: np.ndarray | None = None
    ) -> tuple[str, np.ndarray]:
        """The kind of surface i's fault: the physical hypothesis of largest penalised likelihood.

        Each kind at its physical values — a loss with ν ∈ [0, 1]; stuck, floating and
        hard-over with ν = 1 (the surface no longer obeys), b and c free, β = 1 (a run at the
        rate limit to the stop) — scored by its log-likelihood gain θᵀz − ½ θᵀJθ less one per
        free parameter (Akaike's criterion). The detection test leaves ν free; the kinds differ
        only in what a surface that stopped obeying does instead. With stated model errors
        (``J_fu``, section 4) an offset or floating gain counts only by what they cannot explain:
        its gain over a lost surface, ½ t with √t = |b̂| √J_bb, becomes ½ (√t − β_b)₊², β_b the
        largest shift the errors can give √t. A kind the errors could imitate is not claimed
        (the surface is declared lost).
        """
        base = COLUMNS_PER_SURFACE * i

        def gain(cols: tuple[int, ...], theta: np.ndarray) -> float:
            ix = [base + c for c in cols]
            return float(theta @ zp[ix] - 0.5 * theta @ Jp[np.ix_(ix, ix)] @ theta)

        j00, z0 = float(Jp[base, base]), float(zp[base])
        nu = min(1.0, max(0.0, z0 / j00)) if j00 > 0 else 0.0
        scored: list[tuple[float, str, np.ndarray]] = [
            (gain((0,), np.array([nu])), "loss", np.array([nu]))
        ]
        for hyp, col in (("stuck", 1), ("floating", 2)):
            j11 = float(Jp[base + col, base + col])
            if j11 <= 0:
                continue
            b = (float(zp[base + col]) - float(Jp[base, base + col])) / j11
            theta = np.array([1.0, b])
            extra = 0.5 * j11 * b * b  # what b adds to a surface that no longer obeys: ½ t
            if J_fu is not None and J_fu.size:
                # robust (section 4): only what the stated model errors cannot explain counts
                shift = float(np.abs(J_fu[base + col]) @ self._unc_bound) / math.sqrt(j11)
                extra = 0.5 * max(math.sqrt(2.0 * extra) - shift, 0.0) ** 2
            one = gain((0,), np.array([1.0]))
            scored.append((one + extra - _EXTRA_PARAMETER, hyp, theta))
        for hyp, col in (("hardover+", 3), ("hardover-", 4)):
            theta = np.array([1.0, 1.0])
            scored.append((gain((0, col), theta), hyp, theta))
        _, hyp, theta = max(scored, key=lambda t: t[0])
        return hyp, theta

    def _evaluate(self, t_s: float, t_meas: float) -> Declaration | None:
        """Test at this evaluation; alarm, then declare after ``isolation_s`` (section 6)."""
        cfg = self.config
        self.alarm_rate_per_hour = np.full(self.m, np.inf)
        self.statistic = np.zeros(self.m)
        self.dof = np.zeros(self.m, dtype=int)
        self._fit: dict[int, tuple[str, np.ndarray, float]] = {}
        ready = self._active[: self.n_onsets] & (self._count[: self.n_onsets] > 0)
        warm = t_s >= (self._t_first or 0.0) + cfg.warmup_s - 1e-9
        if not ready.any() or not warm:
            return None
        Jp, zp, diag = self._projected()
        pending = self.n_onsets
        if self._alarm_s is not None:
            if t_s < self._alarm_s + cfg.isolation_s - 1e-9:
                return None
            # isolation: the surface whose test is the most significant on the data since the
            # alarm's onset (still beyond its threshold), then its kind
            self._alarm_s = None
            self._active[pending] = False
            best = self._tests(np.array([pending]), Jp, zp, diag)
            if best is None:
                return None
            i = best[1]
            J_fu = self._J_fu[pending] if self.n_unc else None
            hyp, theta = self._classify(Jp[pending], zp[pending], i, J_fu)
            if hyp == "loss" and float(theta[0]) <= cfg.effectiveness_uncertainty:
                return None  # the surface acts as a healthy one within its uncertainty
            prev = self._decl_model.get(i)
            if prev is not None and hyp == "loss":
                eta_new = prev[1] * (1.0 - float(theta[0]))
                if abs(eta_new - prev[1]) <= cfg.eta_change:
                    return None  # a declared loss is re-declared only when η moved
            return self._declare(t_s, (best[0], i, hyp, pending, theta))
        best = self._tests(np.flatnonzero(ready), Jp, zp, diag)
        if best is None:
            return None
        if cfg.isolation_s <= 0.0:
            return self._declare(t_s, best)
        # the alarm: its onset's accumulators go on in the spare slot until the isolation
        o = best[3]
        for arr in (self._M, self._J, self._z, self._J_fu, self._count, self._onset_t, self._ramp):
            arr[pending] = arr[o]
        self._active[pending] = True
        self._alarm_s = t_s
        self.alarms.append(t_s)
        return None

    def _declare(self, t_s: float, best: tuple[float, int, str, int, np.ndarray]) -> Declaration:
        _, i, hyp, o, theta = best
        kind = _KIND[hyp]
        prev = self._decl_model.get(i)
        prev_kind, prev_eta, prev_pos = prev if prev is not None else ("loss", 1.0, None)
        nu = float(theta[0])
        pos: float | None = None
        eta = 0.0
        if kind == "loss" and prev_kind == "stuck":  # a stuck surface's offset scaled: stuck
            kind, pos = "stuck", float(prev_pos) * (1.0 - nu)  # type: ignore[arg-type]
        elif kind == "loss":
            eta = float(min(1.0, max(0.0, prev_eta * (1.0 - nu))))
        elif kind == "stuck":
            held = float(prev_pos) * (1.0 - nu) if prev_kind == "stuck" else 0.0  # type: ignore[arg-type]
            pos = held + float(theta[1])
        elif kind == "hardover":
            pos = float(self._hi[i] if hyp == "hardover+" else self._lo[i])
        # the state estimate takes the fault's effect so far (Willsky & Jones 1976): the
        # posterior error it left is (I − K H) M θ̂
        cols = [COLUMNS_PER_SURFACE * i + c for c in HYPOTHESIS_COLUMNS[hyp]]
        assert self._s is not None
        IKH = np.eye(self.N) - self._K_k @ self.H
        self._s = self._s + IKH @ (self._M[o][:, cols] @ theta)
        self._decl_model[i] = (kind, eta, pos)
        if kind == "hardover":
            self._decl_ramp[i] = float(self._ramp[o, i, 0 if hyp == "hardover+" else 1])
        est = self._estimate(t_s)
        x = self._s[: self.n]
        decl = Declaration(
            time_s=t_s,
            onset_s=float(self._onset_t[o]),
            surface=i,
            kind=kind,
            eta=eta,
            position_rad=pos,
            changed=prev is not None,
            diagnosis=self._whole_diagnosis(x, (i, eta, pos, kind)),
            estimate=est,
        )
        self._declared[i] = decl
        self.declarations.append(decl)
        self._clear_onsets()  # the model changed: the signatures restart
        return decl

    def _whole_diagnosis(
        self, x: np.ndarray, also: tuple[int, float, float | None, str]
    ) -> Diagnosis:
        acting = {i: (d.eta, d.position_rad, d.kind) for i, d in self._declared.items()}
        acting[also[0]] = (also[1], also[2], also[3])
        eta = np.ones(self.m)
        dist = np.zeros(self.n)
        any_dist = False
        B = np.asarray(self.model.B(x), dtype=float)
        floating: dict[int, np.ndarray] = {}
        for i, (eta_i, pos, kind) in acting.items():
            eta[i] = eta_i
            if pos is not None:
                dist = dist + B[:, i] * pos
                any_dist = True
            if kind == "floating":
                floating[i] = self._S[i]
        model = FloatingFaultModel(self.model, floating, self._x0) if floating else None
        return Diagnosis(
            effectiveness=eta, disturbance=dist if any_dist else None, model=model, whole=True
        )

    def _estimate(self, t_s: float) -> SurfaceEstimate:
        """The most significant fit of each surface at the last evaluation (NaN: none yet)."""
        m = self.m
        eta = np.full(m, np.nan)
        eta_std = np.full(m, np.nan)
        off = np.full(m, np.nan)
        off_std = np.full(m, np.nan)
        fg = np.full(m, np.nan)
        for i, (hyp, theta, nu_std) in getattr(self, "_fit", {}).items():
            eta[i] = 1.0 - theta[0]
            eta_std[i] = nu_std
            if hyp == "stuck":
                off[i] = theta[1]
            elif hyp == "floating":
                fg[i] = theta[1]
        return SurfaceEstimate(
            t_s=t_s,
            eta=eta,
            offset_rad=off,
            float_gain=fg,
            eta_std=eta_std,
            offset_std_rad=off_std,
            float_gain_std=np.full(m, np.nan),
            chi2=self.statistic.copy(),
        )
