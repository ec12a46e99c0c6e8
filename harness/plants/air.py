"""The air the plant flies through: steady wind, 1−cos discrete gusts and Dryden turbulence.

Everything here is plant-side. The controller never sees any of it except through its sensors
(:mod:`ftcsim.harness.plants.sensors`).

Frames follow JSBSim's ``FGWinds`` (1.3) where JSBSim is right, so that one scenario means the
same air on every plant:

- Wind is the velocity of the air mass in the local North-East-Down frame, ft/s (a north-flying
  aircraft meets a 50 ft/s headwind as ``north_fps = -50``). The aircraft's air-relative velocity
  is its ground-relative velocity minus the wind, both in body axes.
- Turbulence (MIL-F-8785C, section 3.7.2; the Dryden form) is laid along the flight path, as
  MIL-HDBK-1797 lays its spectra: ``u_g`` along the horizontal track χ of the aircraft through
  the air mass (its ground velocity minus the steady wind, :func:`track_azimuth_rad`), ``v_g`` to
  its right, ``w_g`` down, and p_g, q_g, r_g about those axes (:func:`path_to_ned`), then into
  body axes with the attitude. (JSBSim lays u_g along the steady wind's azimuth ψ_w with a
  transposed rotation, north = cos ψ_w u + sin ψ_w v, so at ψ_w = 45° u_g lands at −45°; that
  is kept only for its own models, ``model: jsbsim-*``.) Above 2,000 ft the scale lengths are
  L_u = L_v = L_w = 1,750 ft and σ_u = σ_v = σ_w = σ from MIL-F-8785C Fig. 7 (probability of
  exceedance against altitude), the table JSBSim carries (:data:`EXCEEDANCE_TABLE_FPS`);
  severity light, moderate, severe are exceedance 10⁻², 10⁻³, 10⁻⁵ (JSBSim's indices 3, 4, 6).
  Below 2,000 ft the model needs the 20-ft wind, which no scenario gives: such a flight condition
  is refused.
- A discrete gust has JSBSim's profile (``FGWinds::CosineGustProfile``): a (1 − cos)/2 rise over
  ``rise_s``, ``hold_s`` at full ``magnitude_fps``, a (1 − cos)/2 decay over ``decay_s``. Its
  direction is given in body, wind or local (NED) axes; body and wind directions are taken at
  the gust's start and then held fixed in NED (as JSBSim does).

One generator flies on every plant (:class:`TurbulenceField`): :class:`DrydenTurbulence`, the
MIL-F-8785C forming filters (u first order; v, w second order; p first order with the
MIL-F-8785C σ_p; q_g = −(s/V)/(1 + 4bs/(πV)) w_g and r_g = +(s/V)/(1 + 3bs/(πV)) v_g),
discretized exactly for the plant step (matrix exponential and the Van Loan covariance), driven
by the scenario's seeded numpy stream. The native plants add it to their wind (:class:`AirMass`),
their integrator holding over each step the mean of the samples at its two ends (centred on the
step) and their measurements taking the sample at the instant; the JSBSim plant writes the
step's end sample into JSBSim each frame, its own turbulence off
(:mod:`ftcsim.harness.plants.jsbsim`). So one seed is one air sample on every plant.

Signs of the rotational gusts. Both plants take the aerodynamic rates as the body rates minus the
gust rates (JSBSim's ``vAeroPQR = vPQR − TurbPQR``; here :func:`gust_input_matrix`). In a frozen
field, w_g(x, t) = w_g,cg(t + x/V) with x forward, a body point at x moves with normal velocity
W − q x and meets the air's w_g0 + x ∂w_g/∂x, so w_rel(x) = (W − w_g0) − x (q + ∂w_g/∂x): the
gradient acts as a pitch rate q + ∂w_g/∂x, i.e. q_g = −∂w_g/∂x = −(s/V) w_g. Laterally the point
moves with V + r x, so v_rel(x) = (V − v_g0) + x (r − ∂v_g/∂x) and r_g = +∂v_g/∂x = +(s/V) v_g.
(The literature's signs for q_g and r_g depend on whether the gust rate is added or subtracted;
under JSBSim's subtraction its own filters' +(s/V) for q_g reverses the correlation of the
tail's load with w_g. Its r_g has the sign derived here.)

σ_p. MIL-F-8785C's Φ_p(ω) = σ_w² 0.8 (πL_w/4b)^(1/3) / (L_w V (1 + (4bω/πV)²)) integrates to
σ_p = σ_w √(0.8 π² (πL_w/4b)^(1/3) / (8 L_w b)) = 2.905·10⁻³ σ_w at b = 142.3 ft, L_w = 1,750 ft;
JSBSim's models use Yeager's σ_p = 1.9 σ_w / √(L_w b) = 3.807·10⁻³ σ_w (NASA CR-1998-206937),
31 % more, with a shorter time constant √(L_w b)/(2.6 V).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
import scipy.linalg

from ftcsim.harness.runtime.errors import InputError
from ftcsim.harness.scenario.air import Air, GustSection

__all__ = [
    "SEVERITY_INDEX",
    "EXCEEDANCE_TABLE_FPS",
    "TURBULENCE_SCALE_FT",
    "AtmosphereError",
    "turbulence_sigma_fps",
    "DrydenParameters",
    "dryden_parameters",
    "DrydenTurbulence",
    "TurbulenceField",
    "principal_sqrt",
    "gust_profile",
    "ned_to_body",
    "wind_azimuth_rad",
    "track_azimuth_rad",
    "path_to_ned",
    "gust_input_matrix",
    "stream",
    "AirMass",
    "native_air",
]

# MIL-F-8785C Fig. 7: σ (ft/s) against altitude (ft) per probability-of-exceedance curve; the
# table JSBSim's FGWinds carries (rows 1..7: exceedance 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6).
_TABLE_ALT_FT = (500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0,
                 65000.0, 75000.0, 80000.0)  # fmt: skip
EXCEEDANCE_TABLE_FPS: dict[int, tuple[float, ...]] = {
    1: (3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    2: (4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    3: (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0),
    4: (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0),
    5: (11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1),
    6: (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1),
    7: (18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2),
}
SEVERITY_INDEX: dict[str, int] = {"light": 3, "moderate": 4, "severe": 6}
TURBULENCE_SCALE_FT = 1750.0  # MIL-F-8785C 3.7.2.1, above 2,000 ft: L_u = L_v = L_w
_MIN_ALTITUDE_FT = 2000.0  # below it the model needs the 20-ft wind speed


class AtmosphereError(InputError):
    """The air cannot be modelled at this flight condition (one line naming the field)."""


def turbulence_sigma_fps(severity: str, altitude_ft: float) -> float:
    """σ_u = σ_v = σ_w of MIL-F-8785C Fig. 7 at ``altitude_ft`` (linear in the table, as JSBSim).

    Parameters
    ----------
    severity : {"light", "moderate", "severe"}
        The exceedance curve.
    altitude_ft : float
        Altitude, ft (at least 2,000 ft).

    Returns
    -------
    float
        The gust velocity's standard deviation, ft/s.

    Raises
    ------
    AtmosphereError
        Below 2,000 ft (the low-altitude model needs the 20-ft wind).
    """
    if altitude_ft < _MIN_ALTITUDE_FT:
        raise AtmosphereError(
            f"mismatch.turbulence: the plant flies at {altitude_ft:.0f} ft; below "
            f"{_MIN_ALTITUDE_FT:.0f} ft MIL-F-8785C turbulence needs the 20-ft wind (not modelled)",
            field="mismatch.turbulence",
        )
    row = EXCEEDANCE_TABLE_FPS[SEVERITY_INDEX[severity]]
    return float(np.interp(altitude_ft, _TABLE_ALT_FT, row))


def gust_profile(spec: GustSection, t_s: float) -> float:
    """JSBSim's 1−cos profile factor (0..1) of ``spec`` at time ``t_s`` (its CosineGustProfile)."""
    e = t_s - spec.time_s
    rise, hold, decay = spec.rise_s, spec.hold_s, spec.decay_s
    if e < 0.0 or e > rise + hold + decay:
        return 0.0
    if e <= rise:
        return 0.5 * (1.0 - math.cos(math.pi * e / rise)) if rise > 0.0 else 1.0
    if e <= rise + hold:
        return 1.0
    return 0.5 * (1.0 - math.cos(math.pi * (1.0 - (e - rise - hold) / decay)))


def ned_to_body(theta_rad: float, phi_rad: float, psi_rad: float) -> np.ndarray:
    """Direction cosine matrix from local NED to body axes (3-2-1 Euler angles ψ, θ, φ)."""
    cth, sth = math.cos(theta_rad), math.sin(theta_rad)
    cph, sph = math.cos(phi_rad), math.sin(phi_rad)
    cps, sps = math.cos(psi_rad), math.sin(psi_rad)
    return np.array(
        [
            [cth * cps, cth * sps, -sth],
            [sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth],
            [cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth],
        ]
    )


def wind_azimuth_rad(wind_ned_fps: tuple[float, float, float]) -> float:
    """ψ_w, the azimuth the turbulence's u_g lies along.

    JSBSim's rule: only a north component sets it; with none it stays 0.
    """
    n, e, _ = wind_ned_fps
    if n == 0.0:
        return 0.0
    psi = math.atan2(e, n)
    return psi + 2.0 * math.pi if psi < 0.0 else psi


def track_azimuth_rad(ground_ned_fps, wind_ned_fps) -> float:
    """χ, the azimuth of the horizontal flight path through the air mass (the u_g axis).

    The horizontal part of the ground velocity minus the steady wind: the velocity with which the
    aircraft moves through the frozen field. Zero when that horizontal velocity is zero.

    Parameters
    ----------
    ground_ned_fps : array_like, shape (3,)
        The aircraft's ground-relative velocity, local NED, ft/s.
    wind_ned_fps : array_like, shape (3,)
        The steady wind (the air mass's mean velocity), local NED, ft/s.

    Returns
    -------
    float
        χ in (−π, π], rad (0 north, π/2 east).
    """
    n = float(ground_ned_fps[0]) - float(wind_ned_fps[0])
    e = float(ground_ned_fps[1]) - float(wind_ned_fps[1])
    return math.atan2(e, n) if (n or e) else 0.0


def path_to_ned(track_rad: float) -> np.ndarray:
    """The rotation from flight-path axes (u_g along the track χ, v_g right, w_g down) to NED.

    Its columns are the axes in NED: (cos χ, sin χ, 0), (−sin χ, cos χ, 0), (0, 0, 1).
    """
    c, s = math.cos(track_rad), math.sin(track_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class DrydenParameters:
    """The MIL-F-8785C Dryden model at one flight condition.

    Attributes
    ----------
    sigma_fps : float
        σ_u = σ_v = σ_w, ft/s.
    L_ft : float
        L_u = L_v = L_w, ft.
    V_fps : float
        True airspeed, ft/s.
    span_ft : float
        Wing span b, ft.
    """

    sigma_fps: float
    L_ft: float
    V_fps: float
    span_ft: float

    @property
    def sigma_p_radps(self) -> float:
        """MIL-F-8785C σ_p: Φ_p = σ_w² 0.8 (πL/4b)^(1/3) / (L V (1 + (4bω/πV)²)), integrated."""
        L, b = self.L_ft, self.span_ft
        return self.sigma_fps * math.sqrt(
            0.8 * math.pi**2 * (math.pi * L / (4.0 * b)) ** (1.0 / 3.0) / (8.0 * L * b)
        )


def dryden_parameters(
    severity: str, altitude_ft: float, V_fps: float, span_ft: float
) -> DrydenParameters:
    """The Dryden parameters of ``severity`` at a flight condition (above 2,000 ft).

    Parameters
    ----------
    severity : {"light", "moderate", "severe"}
    altitude_ft, V_fps, span_ft : float
        Altitude, true airspeed, wing span.

    Returns
    -------
    DrydenParameters
    """
    return DrydenParameters(
        sigma_fps=turbulence_sigma_fps(severity, altitude_ft),
        L_ft=TURBULENCE_SCALE_FT,
        V_fps=float(V_fps),
        span_ft=float(span_ft),
    )


def _dryden_system(par: DrydenParameters) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Continuous forming filters ẋ = A x + B n (n: 4 unit white noises), y = C x.

    States: u_g; v-filter (2); w-filter (2); p_g; m_q, m_r (lags of w_g and v_g). Outputs:
    [u_g, v_g, w_g, p_g, q_g, r_g]. The noise gains are set so that each velocity output's
    stationary σ is ``sigma_fps`` and p_g's is σ_p (the Lyapunov solution checks it in tests).
    """
    V, L, b, s = par.V_fps, par.L_ft, par.span_ft, par.sigma_fps
    a = V / L
    A = np.zeros((8, 8))
    B = np.zeros((8, 4))
    C = np.zeros((6, 8))
    # u: σ √(2L/πV) / (1 + (L/V) s): first-order Gauss–Markov, variance 2a·σ²/(2a) = σ²
    A[0, 0] = -a
    B[0, 0] = s * math.sqrt(2.0 * a)
    C[0, 0] = 1.0
    # v, w: σ √(L/πV) (1 + √3 (L/V) s) / (1 + (L/V) s)², as a² (1 + √3 s/a) / (s + a)² on a
    # controllable pair of states (noise gain scaled to variance σ² below)
    for out, row in ((1, 1), (2, 3)):
        A[row, row + 1] = 1.0
        A[row + 1, row] = -a * a
        A[row + 1, row + 1] = -2.0 * a
        B[row + 1, out] = 1.0
        C[out, row] = a * a
        C[out, row + 1] = math.sqrt(3.0) * a
    # p: first order with time constant 4b/(πV), variance σ_p²
    ap = math.pi * V / (4.0 * b)
    A[5, 5] = -ap
    B[5, 3] = par.sigma_p_radps * math.sqrt(2.0 * ap)
    C[3, 5] = 1.0
    # frozen field, aero rate = body rate − gust rate (module docstring): q_g = −∂w_g/∂x and
    # r_g = +∂v_g/∂x, each lagged over the tail: q_g = −(s/V)/(1 + s/aq) w_g = −(aq/V)(w_g − m_q)
    # with ṁ_q = aq (w_g − m_q); r_g = +(s/V)/(1 + s/ar) v_g = (ar/V)(v_g − m_r) likewise
    aq, ar = math.pi * V / (4.0 * b), math.pi * V / (3.0 * b)
    A[6, :] = aq * C[2, :]
    A[6, 6] -= aq
    A[7, :] = ar * C[1, :]
    A[7, 7] -= ar
    C[4, :] = -(aq / V) * C[2, :]
    C[4, 6] += aq / V
    C[5, :] = (ar / V) * C[1, :]
    C[5, 7] -= ar / V
    # scale the v and w noise inputs so that their outputs have variance σ²
    for out, noise in ((1, 1), (2, 2)):
        Bk = np.zeros_like(B)
        Bk[:, noise] = B[:, noise]
        P = scipy.linalg.solve_continuous_lyapunov(A, -Bk @ Bk.T)
        B[:, noise] *= s / math.sqrt(C[out] @ P @ C[out])
    return A, B, C


def _van_loan(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretization of ẋ = A x + B n (white n): x⁺ = Φ x + w, cov(w) = Q_d."""
    n = A.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = -A
    M[:n, n:] = B @ B.T
    M[n:, n:] = A.T
    E = scipy.linalg.expm(M * dt)
    Phi = E[n:, n:].T
    Qd = Phi @ E[:n, n:]
    return Phi, 0.5 * (Qd + Qd.T)


def principal_sqrt(S: np.ndarray) -> np.ndarray:
    """The principal square root V √Λ Vᵀ of a symmetric positive semidefinite matrix.

    Unique, whatever basis the eigen-solver picks inside a repeated eigenspace: an eigenvector
    factor V √Λ is not. The Dryden noise covariance has both a null space (m_q, m_r are driven
    through w and v) and a repeated eigenvalue (the v and w filters are the same), so with V √Λ
    two machines' LAPACKs drew differently mixed v_g and w_g, mirror-image lateral air, from one
    seed. Tiny negative eigenvalues from rounding are taken as zero; the product is symmetrized
    (it is symmetric but for rounding).
    """
    lam, vec = np.linalg.eigh(S)
    root = (vec * np.sqrt(np.clip(lam, 0.0, None))) @ vec.T
    return 0.5 * (root + root.T)


class DrydenTurbulence:
    """Seeded MIL-F-8785C Dryden turbulence, stepped at a fixed ``dt_s``, starting calm.

    Parameters
    ----------
    par : DrydenParameters
        σ, L, V and b.
    dt_s : float
        Step, s (the plant's).
    rng : numpy.random.Generator
        The stream the white noise comes from.

    Attributes
    ----------
    A, B, C : ndarray
        The continuous forming filters (see :func:`_dryden_system`).
    """

    def __init__(self, par: DrydenParameters, dt_s: float, rng: np.random.Generator) -> None:
        self.par = par
        self.A, self.B, self.C = _dryden_system(par)
        self._Phi, Qd = _van_loan(self.A, self.B, float(dt_s))
        self._G = principal_sqrt(Qd)
        self._rng = rng
        self._x = np.zeros(8)
        # the filter is driven by the noise alone (not by the flight), so its outputs are made
        # _BLOCK steps at a time: the same draws as one per step, a compiled recursion instead of
        # four numpy calls a step (≈ 5 µs of a 120 Hz step's Python)
        self._Y = np.zeros((_BLOCK, 6))
        self._next = _BLOCK
        self._last = np.zeros(6)

    def stationary_covariance(self) -> np.ndarray:
        """Covariance (6, 6) of [u_g, v_g, w_g, p_g, q_g, r_g] in steady state (the model's)."""
        P = scipy.linalg.solve_continuous_lyapunov(self.A, -self.B @ self.B.T)
        return self.C @ P @ self.C.T

    def step(self) -> np.ndarray:
        """Advance one step; return [u_g, v_g, w_g (ft/s), p_g, q_g, r_g (rad/s)] (wind frame)."""
        if self._next == _BLOCK:
            noise = self._rng.standard_normal((_BLOCK, 8))  # the draws of _BLOCK steps, in order
            self._Y = np.empty((_BLOCK, 6))  # a new block: the samples handed out stay valid
            _dryden_block(self._Phi, self._G, self.C, self._x, noise, self._Y)
            self._next = 0
        self._last = self._Y[self._next]
        self._next += 1
        return self._last

    @property
    def output(self) -> np.ndarray:
        """The current [u_g, v_g, w_g, p_g, q_g, r_g]."""
        return self._last.copy()


#: Steps of the Dryden filter made at a time (4.3 s at 120 Hz).
_BLOCK = 512


@numba.njit(cache=True, nogil=True)
def _dryden_block(Phi, G, C, x, noise, Y):  # pragma: no cover - compiled
    """For each row w_k of ``noise`` in order: x ← Φ x + G w_k (in place), Y[k] = C x."""
    n = x.size
    xn = np.empty(n)
    for k in range(noise.shape[0]):
        for i in range(n):
            s = 0.0
            for j in range(n):
                s += Phi[i, j] * x[j]
            for j in range(n):
                s += G[i, j] * noise[k, j]
            xn[i] = s
        for i in range(n):
            x[i] = xn[i]
        for i in range(Y.shape[1]):
            s = 0.0
            for j in range(n):
                s += C[i, j] * x[j]
            Y[k, i] = s


def _lay(y: np.ndarray, track_rad: float) -> tuple[float, float, float, float, float, float]:
    """A flight-path sample [u, v, w, p, q, r] turned into NED along ``track_rad``, as floats."""
    c, s = math.cos(track_rad), math.sin(track_rad)  # path_to_ned(track_rad), written out
    u, v, w, p, q, r = y.tolist()
    return c * u - s * v, s * u + c * v, w, c * p - s * q, s * p + c * q, r


class TurbulenceField:
    """The turbulence of one run, laid along the flight path: the one generator of every plant.

    A :class:`DrydenTurbulence` on the scenario's turbulence stream (:func:`stream`, purpose 1)
    whose samples are flight-path components (MIL-HDBK-1797 lays the spectra along the flight
    path): u_g along the horizontal track χ through the air mass (:func:`track_azimuth_rad`),
    v_g to its right, w_g down, and p_g, q_g, r_g about those axes. Each step turns them into NED
    (:func:`path_to_ned`), and the rotational gusts on into body axes with the attitude.

    Parameters
    ----------
    par : DrydenParameters
        σ, L, V and b at the flight condition.
    dt_s : float
        The plant step.
    seed : int
        The scenario's ``mismatch.seed``.
    """

    def __init__(self, par: DrydenParameters, dt_s: float, seed: int) -> None:
        self.par = par
        self.dt_s = float(dt_s)
        self.seed = int(seed)
        self.reset()

    def reset(self) -> None:
        """Calm air, the stream rewound: the next :meth:`step` repeats the first."""
        self.generator = DrydenTurbulence(self.par, self.dt_s, stream(self.seed, 1))
        self.path_sample = np.zeros(6)  # the air at the last step's end (an instant)
        self.path_mean = np.zeros(6)  # the air the last step's dynamics met (its two ends' mean)

    def _advance(self) -> None:
        """The generator's next sample; the step's mean, the trapezoid of its two ends.

        The samples are exact at the step instants, but the plant's integrator holds the air
        over a step: the mean of the step's ends holds it centred on the step, where the end's
        sample held would lead the air by half a step (docs/fdi.md, "Why severe air raised false
        alarms": in severe air that lead alone left the GLR filter's pitch- and yaw-rate
        innovations coloured).
        """
        y = self.generator.step()
        self.path_mean = 0.5 * (self.path_sample + y)
        self.path_sample = y

    def step(self, Tl2b: np.ndarray, track_rad: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance one step along the track ``track_rad`` at the attitude ``Tl2b`` (NED to body).

        Returns
        -------
        tuple of ndarray
            The gust velocity in NED (3,), ft/s, at the step's end (the air the next measurement
            meets); the step's mean gust velocity in NED (3,), ft/s, and mean rotational gusts
            in body axes (3,), rad/s (aero rate = body rate − gust rate): what the step's
            dynamics meet.
        """
        self._advance()
        un, ue, ud, _, _, _ = _lay(self.path_sample, track_rad)
        mn, me, md, pn, pe, pd = _lay(self.path_mean, track_rad)
        return np.array([un, ue, ud]), np.array([mn, me, md]), Tl2b @ np.array([pn, pe, pd])

    def step_euler(
        self, theta_rad: float, phi_rad: float, psi_rad: float, track_rad: float
    ) -> tuple[float, float, float, float, float, float]:
        """The step's end sample at the attitude (θ, φ, ψ), in plain floats (JSBSim's call).

        Returns the NED gust velocity (ft/s) and the body-axis rotational gusts (rad/s) at the
        step's end as six floats, without building any array. A JSBSim frame meets one air for
        its forces and its air data alike, the sample written at the frame's start (JSBSim's
        frame convention, kept: over the frame it leads the air by half a step, where the native
        plants' integrator holds the step's mean, :meth:`step`).
        """
        self._advance()
        un, ue, ud, pn, pe, pd = _lay(self.path_sample, track_rad)
        cth, sth = math.cos(theta_rad), math.sin(theta_rad)
        cph, sph = math.cos(phi_rad), math.sin(phi_rad)
        cps, sps = math.cos(psi_rad), math.sin(psi_rad)
        pb = cth * cps * pn + cth * sps * pe - sth * pd  # the rows of ned_to_body
        qb = (sph * sth * cps - cph * sps) * pn + (sph * sth * sps + cph * cps) * pe
        qb += sph * cth * pd
        rb = (cph * sth * cps + sph * sps) * pn + (cph * sth * sps - sph * cps) * pe
        rb += cph * cth * pd
        return un, ue, ud, pb, qb, rb


def gust_input_matrix(derivatives: dict[str, float]) -> np.ndarray:
    """How the wind enters the native plants' dynamics: ẋ += F · [u_w, v_w, w_w, p_g, q_g, r_g].

    The aerodynamics of eq (13)-(14) are linear in the velocity and the rates relative to the
    air, (U − u_w, V − v_w, W − w_w) and (P − p_g, Q − q_g, R − r_g), while the inertial terms of
    eq (9) (−RU, QU, gravity, ...) keep the ground-relative state. So the wind adds minus the
    aerodynamic derivative columns; the Ẇ terms (Z_ẇ, X_ẇ, M_ẇ) act on Ẇ as the models solve it,
    the gust's own time derivative ẇ_g left out (as the models' α̇ terms act on the inertial Ẇ).

    Parameters
    ----------
    derivatives : dict
        The dimensional derivatives (:attr:`ftcsim.aircraft.dc8.Aircraft.derivatives`).

    Returns
    -------
    ndarray, shape (8, 6)
        Rows [U V W P Q R θ φ]; columns u_w, v_w, w_w (ft/s), p_g, q_g, r_g (rad/s), body axes.
    """
    d = derivatives
    F = np.zeros((8, 6))
    kW = 1.0 / (1.0 - d["Z_wdot"])
    wdot = -kW * np.array([d["Z_u"], 0.0, d["Z_w"], 0.0, d["Z_q"], 0.0])  # Ẇ per gust input
    F[2] = wdot
    F[0] = -np.array([d["X_u"], 0.0, d["X_w"], 0.0, d["X_q"], 0.0]) + d["X_wdot"] * wdot
    F[4] = -np.array([d["M_u"], 0.0, d["M_w"], 0.0, d["M_q"], 0.0]) + d["M_wdot"] * wdot
    F[1] = -np.array([0.0, d["Y_v"], 0.0, d["Y_p"], 0.0, d["Y_r"]])
    F[3] = -np.array([0.0, d["Lprime_v"], 0.0, d["Lprime_p"], 0.0, d["Lprime_r"]])
    F[5] = -np.array([0.0, d["Nprime_v"], 0.0, d["Nprime_p"], 0.0, d["Nprime_r"]])
    return F


def stream(seed: int, purpose: int) -> np.random.Generator:
    """The scenario's independent random stream ``purpose``.

    1: turbulence; 2: sensors; 3: the surfaces' position transducers.
    """
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence([int(seed), purpose])))


class AirMass:
    """The wind a native plant meets, stepped with the plant (JSBSim's FGWinds, in Python).

    Per plant step, from the state at its start: the turbulence advances one step along the
    flight path (:class:`TurbulenceField`), each gust's 1−cos factor is evaluated (a gust's
    direction is fixed in NED at its first step), and the total NED wind and the rotational
    gusts are turned into body axes with the current attitude. The step's dynamics meet the
    turbulence's mean over the step (:meth:`TurbulenceField.step`); :attr:`wind_ned` is the
    wind at the step's end, the instant the next measurement is taken.

    Parameters
    ----------
    spec : Air
        The air.
    dt_s : float
        The plant step.
    dryden : DrydenParameters or None
        The turbulence parameters at the flight condition (None: no turbulence).
    """

    def __init__(self, spec: Air, dt_s: float, dryden: DrydenParameters | None):
        self.spec = spec
        self.dt_s = float(dt_s)
        self._steady = np.array(spec.wind_ned_fps, dtype=float)
        self.turbulence = None if dryden is None else TurbulenceField(dryden, dt_s, spec.seed)
        self.reset()

    def reset(self) -> None:
        """Calm turbulence, no gust started, the seeded stream rewound."""
        if self.turbulence is not None:
            self.turbulence.reset()
        self._pending = sorted(self.spec.gusts, key=lambda g: g.time_s)
        self._running: list[list] = []  # [spec, NED direction, steps since start]
        self.wind_ned = self._steady.copy()
        self.turb_pqr_body = np.zeros(3)

    def step(
        self,
        t_s: float,
        theta: float,
        phi: float,
        psi: float,
        ground_uvw_body,
        air_uvw_body,
    ) -> np.ndarray:
        """Advance the air one step at time ``t_s``; return [u_w, v_w, w_w, p_g, q_g, r_g] (body).

        The returned wind is what the step's dynamics meet (the turbulence's step mean).

        ``ground_uvw_body`` (the ground-relative velocity at the step's start) sets the track the
        turbulence is laid along; ``air_uvw_body`` (the air-relative one) orients wind-axis gusts.
        """
        Tl2b = ned_to_body(theta, phi, psi)
        wind = self._steady.copy()
        while self._pending and self._pending[0].time_s <= t_s + 1e-9:
            g = self._pending.pop(0)
            self._running.append([g, self._gust_direction_ned(g, Tl2b, air_uvw_body), 0])
        for item in self._running:
            g, direction, j = item
            wind += gust_profile(g, g.time_s + j * self.dt_s) * g.magnitude_fps * direction
            item[2] = j + 1
        self._running = [it for it in self._running if it[2] * self.dt_s <= it[0].length_s]
        pqr = np.zeros(3)
        held = wind
        if self.turbulence is not None:
            track = track_azimuth_rad(Tl2b.T @ np.asarray(ground_uvw_body), self._steady)
            gust_end, gust_mean, pqr = self.turbulence.step(Tl2b, track)
            held = wind + gust_mean
            wind = wind + gust_end
        self.wind_ned = wind
        self.turb_pqr_body = pqr
        return np.concatenate([Tl2b @ held, pqr])

    @staticmethod
    def _gust_direction_ned(g: GustSection, Tl2b: np.ndarray, air_uvw_body) -> np.ndarray:
        d = g.unit_direction
        if g.frame == "ned":
            return d
        if g.frame == "wind":  # wind axes: x along the air-relative velocity
            u, v, w = (float(a) for a in air_uvw_body)
            vt = math.sqrt(u * u + v * v + w * w)
            alpha, beta = math.atan2(w, u), math.asin(v / vt)
            ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
            Tw2b = np.array([[ca * cb, -ca * sb, -sa], [sb, cb, 0.0], [sa * cb, -sa * sb, ca]])
            d = Tw2b @ d
        return Tl2b.T @ d


def native_air(spec: Air, aircraft, altitude_ft: float, V_fps: float, dt_s: float):
    """The :class:`AirMass` and gust input matrix a native plant of ``aircraft`` flies in.

    Parameters
    ----------
    spec : Air
        The air (inactive: returns (None, None)).
    aircraft : ftcsim.aircraft.dc8.Aircraft
        The plant's aircraft (its derivatives and span).
    altitude_ft, V_fps : float
        The plant's flight condition (the Dryden σ, L and time scales).
    dt_s : float
        The plant step.

    Returns
    -------
    tuple
        (AirMass or None, ndarray (8, 6) or None).
    """
    if not spec.active:
        return None, None
    span = float(aircraft.data.geometry["span_ft"])
    dryden = None
    if spec.turbulence is not None:
        dryden = dryden_parameters(spec.turbulence.severity, altitude_ft, V_fps, span)
    return AirMass(spec, dt_s, dryden), gust_input_matrix(aircraft.derivatives)
