"""The two native plants: the SDC model itself (eq (11)) and the exact rigid-body model (eq (9)).

Both integrate x' = f(x, u) with classical fourth-order Runge–Kutta at a fixed step, the effective
surface deflections held over the step. Actuators and faults are the :class:`SurfaceLayer`.

In moving air (:class:`~ftcsim.harness.plants.air.AirMass`: steady wind, 1−cos gusts, Dryden
turbulence) the integrated velocity is ground-relative and the aerodynamics see the air-relative
one: x' = f(x, u) + F w, with F from :func:`~ftcsim.harness.plants.air.gust_input_matrix` and w
the body-axis wind and rotational gusts, held over the step as JSBSim holds its wind over a
frame. The heading ψ (which the models do not carry) is integrated beside them, to turn the
NED wind into body axes. The plant reports the air-relative state (what the aerodynamics and the
air-data sensors see) with the inertial rates; a steady wind is trimmed in (the run starts with
ground velocity = air-relative velocity + wind, so in steady air nothing moves).

The engines (:mod:`ftcsim.harness.plants.engines`, the model of docs/engines.md) add their thrust
change at each station as a term of ẋ: on ``nonlinear`` the thrust follows the air-relative Mach
number, on ``sdc`` a running engine's thrust is held (the plant stays the controller's model);
on both a failed engine runs down with the spool's time constant to its windmilling drag.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from ftcsim.aircraft.engines import trim_thrust_per_engine_lbf
from ftcsim.harness.plants.actuators import SurfaceLayer
from ftcsim.harness.plants.air import AirMass, ned_to_body
from ftcsim.harness.plants.base import Plant, PlantError
from ftcsim.harness.plants.engines import NativeEngines
from ftcsim.harness.scenario.actuators import Actuator
from ftcsim.harness.scenario.faults import EngineOutFault, SurfaceFault
from ftcsim.harness.scenario.record import ATMOSPHERE_COLUMNS

if TYPE_CHECKING:  # pragma: no cover
    from ftcsim.aircraft.dc8 import Aircraft

__all__ = ["NativePlant", "rk4_step", "specific_force_fps2"]

Dynamics = Callable[[np.ndarray, np.ndarray], np.ndarray]


def rk4_step(f: Dynamics, x: np.ndarray, u: np.ndarray, dt: float) -> np.ndarray:
    """One classical Runge–Kutta step of x' = f(x, u) with u held.

    Parameters
    ----------
    f : callable
        Dynamics f(x, u) -> x'.
    x : ndarray
        State at the start of the step.
    u : ndarray
        Input held over the step.
    dt : float
        Step, s.

    Returns
    -------
    ndarray
        State at the end of the step.
    """
    k1 = f(x, u)
    k2 = f(x + (0.5 * dt) * k1, u)
    k3 = f(x + (0.5 * dt) * k2, u)
    k4 = f(x + dt * k3, u)
    return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def specific_force_fps2(x, xdot, g_fps2: float) -> list[float]:
    """The specific force at the c.g. from the state and its derivative, body (stability) axes.

    The c.g.'s inertial acceleration in the rotating body frame is V̇ + ω × V (V, ω the inertial
    velocity and rates); the accelerometers read it less gravity, g_b = g (−sin θ,
    cos θ sin φ, cos θ cos φ):

        f_x = U̇ + Q W − R V + g sin θ
        f_y = V̇ + R U − P W − g cos θ sin φ
        f_z = Ẇ + P V − Q U − g cos θ cos φ

    (for eq (9) these are the applied forces per unit mass; level trim gives (0, 0, −g)).

    Parameters
    ----------
    x : sequence of float
        [U V W P Q R θ φ] with the inertial (ground-relative) velocity, ft/s, rad/s, rad.
    xdot : sequence of float
        Its derivative (the first six used).
    g_fps2 : float
        Gravity, ft/s².

    Returns
    -------
    list of float
        [f_x, f_y, f_z], ft/s².
    """
    U, V, W, P, Q, R, th, ph = (float(v) for v in x[:8])
    ud, vd, wd = (float(v) for v in xdot[:3])
    cth = math.cos(th)
    return [
        ud + Q * W - R * V + g_fps2 * math.sin(th),
        vd + R * U - P * W - g_fps2 * cth * math.sin(ph),
        wd + P * V - Q * U - g_fps2 * cth * math.cos(ph),
    ]


class NativePlant(Plant):
    """A plant defined by a Python dynamics function in stability axes.

    Parameters
    ----------
    name : str
        ``"sdc"`` or ``"nonlinear"``.
    f : callable
        f(x, u) -> x', x = [U V W P Q R θ φ] (stability axes), u = effective [δE δA δR] rad.
    dt_s : float
        Integration step, s.
    x_trim : ndarray, shape (8,), optional
        The plant's own trim state (default: the data's reference trim [U0, 0, ...], needed only
        when the plant is not the nominal model).
    u_trim_rad : ndarray, shape (3,), optional
        The plant's own trim deflections (default zeros: the perturbation models trim at u = 0).
    aircraft : Aircraft, optional
        The plant's flight condition: its engine stations, trim thrust and the wrench matrix of
        eq (9) (:func:`ftcsim.aircraft.exact.external_wrench_matrix`). Without it (and without
        ``engines``) the plant models no engines.
    thrust_per_engine_lbf : float, optional
        Each engine's thrust at the plant's trim (default: the model's drag shared equally,
        :func:`ftcsim.aircraft.engines.trim_thrust_per_engine_lbf`); used only to build the
        default engines.
    engines : NativeEngines, optional
        The engines (:mod:`ftcsim.harness.plants.engines`). Default, given ``aircraft``: at its
        altitude and U0, the thrust following the Mach number on ``nonlinear`` and held on
        ``sdc`` (the controller's model itself).
    air : AirMass, optional
        The moving air and ``gust_matrix`` (8, 6), how it enters (None: still air).
    gust_matrix : ndarray, optional
        Required with ``air``.
    """

    def __init__(
        self,
        name: str,
        f: Dynamics,
        dt_s: float,
        x_trim: np.ndarray | None = None,
        u_trim_rad: np.ndarray | None = None,
        aircraft: Aircraft | None = None,
        thrust_per_engine_lbf: float | None = None,
        air: AirMass | None = None,
        gust_matrix: np.ndarray | None = None,
        engines: NativeEngines | None = None,
    ) -> None:
        self.name = name
        self.dt_s = float(dt_s)
        self._aircraft = aircraft  # its g, for the specific force the accelerometers read
        self._f0 = f
        self._f = f
        self._x_trim = None if x_trim is None else np.array(x_trim, dtype=float)
        self._u_trim = np.zeros(3) if u_trim_rad is None else np.array(u_trim_rad, dtype=float)
        if engines is None and aircraft is not None:
            thrust = (
                trim_thrust_per_engine_lbf(aircraft)
                if thrust_per_engine_lbf is None
                else float(thrust_per_engine_lbf)
            )
            engines = NativeEngines(
                aircraft,
                aircraft.altitude_ft,
                aircraft.U0_fps,
                thrust,
                mach_lapse=name != "sdc",
            )
        self.engines = engines
        self._f = self._with_engines(f)
        self._x = np.zeros(8)
        self._surfaces: SurfaceLayer | None = None
        self._air = air
        self._F = None if gust_matrix is None else np.asarray(gust_matrix, dtype=float)
        if air is not None and self._F is None:
            raise ValueError("moving air needs the gust input matrix")
        self._psi = 0.0
        self._k = 0  # steps taken (the air's clock)
        self._wind_body = np.zeros(6)

    def initialize(
        self, x0: np.ndarray, u0_rad: np.ndarray, actuators: tuple[Actuator, ...]
    ) -> None:
        """Set the state, the surfaces and the actuators (see :class:`Plant`)."""
        self._x = np.array(x0, dtype=float)
        if self.engines is not None:
            self.engines.reset()
        self._f = self._with_engines(self._f0)
        self._surfaces = SurfaceLayer(actuators, self.dt_s)
        self._surfaces.reset(u0_rad)
        self._psi, self._k = 0.0, 0
        if self._air is not None:  # x0 is air-relative: start in steady flight in the wind
            self._air.reset()
            self._wind_body = np.concatenate(
                [self._body_wind(self._x, self._air.wind_ned), np.zeros(3)]
            )
            self._x[:3] += self._wind_body[:3]

    def inject_fault(self, fault: SurfaceFault) -> None:
        """Activate ``fault`` in the surface layer."""
        self._layer.inject(fault)

    def inject_engine_fault(self, fault: EngineOutFault) -> None:
        """Fail engine ``fault.engine``: it runs down (spool τ) to its windmilling drag.

        The drag is ``fault.windmill_drag_lbf`` or, when that is None, the model's estimate at the
        current dynamic pressure (:mod:`ftcsim.harness.plants.engines`). The other engines keep
        their throttle.
        """
        if self.engines is None:
            raise PlantError(f"plant {self.name!r} was built without engines")
        try:
            self.engines.fail(fault.engine, fault.windmill_drag_lbf)
        except ValueError as exc:
            raise PlantError(str(exc)) from None
        self._f = self._with_engines(self._f0)

    def _with_engines(self, f0: Dynamics) -> Dynamics:
        """f0 plus the engines' term (f0 itself while they add nothing)."""
        eng = self.engines
        if eng is None or eng.static:
            return f0
        add = eng.add_rates

        def f(x, u, _f0=f0, _add=add):
            xdot = _f0(x, u)
            u_fps, v_fps, w_fps = x[:3].tolist()
            _add(xdot, u_fps, v_fps, w_fps)
            return xdot

        return f

    @property
    def wrench(self) -> np.ndarray:
        """The force and moment the engines add now, [X Y Z L M N] (lbf, lbf·ft), about the c.g."""
        if self.engines is None:
            return np.zeros(6)
        x = self.x
        return self.engines.wrench(x[0], x[1], x[2])

    def step(self, cmd_rad: np.ndarray) -> None:
        """Move the surfaces, then integrate one RK4 step with them held.

        In moving air the wind of the step is drawn first: a free (floating) surface trails the
        flow relative to the air, as the aerodynamics see it (U − u_w, V − v_w, W − w_w,
        P − p_g, Q − q_g, R − r_g), not the ground-relative state that is integrated.
        """
        if self._air is None:
            u_eff = np.array(self._layer.advance(cmd_rad, self._x))
            if self.engines is not None:
                self.engines.advance(self.dt_s)  # before the step, as JSBSim's FCS and turbine
            self._x = rk4_step(self._f, self._x, u_eff, self.dt_s)
            return
        x = self._x  # ground-relative velocity, inertial rates
        air_uvw = x[:3] - self._wind_body[:3]
        w = self._air.step(self._k * self.dt_s, x[6], x[7], self._psi, x[:3], air_uvw)
        self._wind_body = w
        x_air = x.copy()  # what the aerodynamics and a free surface see
        x_air[:6] -= w
        u_eff = np.array(self._layer.advance(cmd_rad, x_air))
        if self.engines is not None:
            self.engines.advance(self.dt_s)  # before the step, as JSBSim's FCS and turbine
        push = self._F @ w
        f = self._f0
        eng = None if self.engines is None or self.engines.static else self.engines.add_rates
        wu, wv, ww = (float(c) for c in w[:3])

        def f9(z: np.ndarray, u: np.ndarray) -> np.ndarray:
            th, ph = z[6], z[7]
            psidot = (z[4] * math.sin(ph) + z[5] * math.cos(ph)) / math.cos(th)
            xdot = f(z[:8], u) + push
            if eng is not None:  # the engines see the air-relative speed
                gu, gv, gw = z[:3].tolist()
                eng(xdot, gu - wu, gv - wv, gw - ww)
            return np.append(xdot, psidot)

        z = rk4_step(f9, np.append(x, self._psi), u_eff, self.dt_s)
        self._x, self._psi = z[:8], float(z[8])
        self._k += 1

    @staticmethod
    def _body_wind_at(x: np.ndarray, psi: float, wind_ned: np.ndarray) -> np.ndarray:
        return ned_to_body(float(x[6]), float(x[7]), psi) @ wind_ned

    def _body_wind(self, x: np.ndarray, wind_ned: np.ndarray) -> np.ndarray:
        return self._body_wind_at(x, self._psi, wind_ned)

    @property
    def _layer(self) -> SurfaceLayer:
        if self._surfaces is None:
            raise RuntimeError("plant used before initialize()")
        return self._surfaces

    @property
    def x(self) -> np.ndarray:
        """Current stability-axis state: velocity relative to the air, inertial rates (a copy)."""
        if self._air is None:
            return self._x.copy()
        x = self._x.copy()
        x[:3] -= self._body_wind(x, self._air.wind_ned)
        return x

    def sample(self) -> list[float]:
        """State, surfaces and extras as plain floats (see :class:`Plant`); still air: no copies."""
        if self._air is not None:
            return super().sample()
        return self._x.tolist() + list(self._layer.position_rad)

    def extra_outputs(self) -> dict[str, float]:
        """In moving air: the ground velocity, the wind and the gust rates (stability axes).

        The gust rates are the rotational gusts the last step's aerodynamics met (held over it).
        """
        if self._air is None:
            return {}
        wind = self._body_wind(self._x, self._air.wind_ned)
        vals = self._x[:3].tolist() + wind.tolist() + self._wind_body[3:].tolist()
        return dict(zip(ATMOSPHERE_COLUMNS, vals, strict=True))

    @property
    def surfaces_rad(self) -> np.ndarray:
        """Actual surface positions, rad."""
        return np.array(self._layer.position_rad)

    def state_derivative(self) -> np.ndarray:
        """ẋ now: the dynamics at the current state, effective surfaces, engines and air.

        What the next step starts from: f(x, η δ) with the failed engines' wrench, plus the air's
        F w held over the last step; x is the integrated state (ground-relative velocity in
        moving air).
        """
        layer = self._layer
        u = np.array([e * p for e, p in zip(layer.eta, layer.position_rad, strict=True)])
        if self._air is None:
            return self._f(self._x, u)
        # as in step: the engines see the air-relative speed, the air pushes by F w
        xdot = self._f0(self._x, u) + self._F @ self._wind_body
        eng = self.engines
        if eng is not None and not eng.static:
            gu, gv, gw = (self._x[:3] - self._wind_body[:3]).tolist()
            eng.add_rates(xdot, gu, gv, gw)
        return xdot

    def accelerations(self) -> list[float]:
        """Specific force at the c.g. and angular acceleration from ẋ (see :class:`Plant`)."""
        if self._aircraft is None:
            raise PlantError(f"plant {self.name!r} was built without its aircraft (gravity)")
        xdot = self.state_derivative()
        return specific_force_fps2(self._x, xdot, self._aircraft.g_fps2) + xdot[3:6].tolist()

    @property
    def dynamics(self) -> Dynamics:
        """The plant's f(x, u) (for linearizing it at its trim), the engines' term included.

        The engines' spool and failure states are held (their thrust still follows the Mach
        number): the spool's τ is seconds, the phugoid's period minutes.
        """
        return self._f

    @property
    def x_trim(self) -> np.ndarray | None:
        """The plant's own trim state (None: the data's reference trim)."""
        return None if self._x_trim is None else self._x_trim.copy()

    @property
    def trim_u_rad(self) -> np.ndarray:
        """The plant's own trim deflections (zeros for the nominal perturbation models)."""
        return self._u_trim.copy()

    @property
    def effectiveness(self) -> np.ndarray:
        """Current effectiveness η of each surface."""
        return np.array(self._layer.eta)
