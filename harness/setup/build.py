"""A run's set-up: everything a checked scenario needs to fly, built once, before the loop.

:func:`prepare` turns a validated :class:`~ftcsim.harness.scenario.schema.Scenario` into a
:class:`RunSetup`:

- the controller's side, from the nominal data alone: the nominal aircraft, the SDC model the law
  runs on, its trim, the law's and the diagnoser's configurations;
- the plant's side: the plant's truth (the perturbed aircraft, :mod:`ftcsim.aircraft.perturbed`),
  the perturbed native model and its own trim, the air, the sensors, the actuators, the faults.

The loop asks it for fresh stateful pieces — :meth:`RunSetup.new_plant`, :meth:`RunSetup.new_law`,
:meth:`RunSetup.new_diagnoser`, :meth:`RunSetup.new_sensors` — and hands each only what it may
know: the law and the diagnoser are built from the controller's side, never from the plant's.

:func:`check` is the part of :func:`prepare` that can find bad input (an engine the aircraft does
not have, inertias no aircraft has, a data file that is not one, turbulence below 2,000 ft), without
the plant's trim: a campaign checks every run with it before flying any.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from ftcsim.aircraft.data import DataFileError
from ftcsim.aircraft.dc8 import OUTPUT_NAMES, Aircraft
from ftcsim.aircraft.engines import trim_thrust_per_engine_lbf
from ftcsim.aircraft.perturbed import (
    NativeTruth,
    NonPhysicalError,
    NoTrimError,
    PlantTruth,
    native_dynamics,
    plant_truth,
)
from ftcsim.aircraft.sdc import SDCModel
from ftcsim.controllers.accommodation import Accommodation, AccommodationConfig
from ftcsim.controllers.diagnosis import DiagnosisConfig, SurfaceDiagnoser
from ftcsim.controllers.excitation import ActiveExcitation, ExcitationConfig
from ftcsim.controllers.integral import IntegralLaw
from ftcsim.controllers.law import ControlLaw, LawContext
from ftcsim.controllers.residual import GLRDiagnoser, ResidualConfig
from ftcsim.harness.plants.air import native_air, turbulence_sigma_fps
from ftcsim.harness.plants.base import Plant, PlantError
from ftcsim.harness.plants.engines import EngineTrimError, NativeEngines
from ftcsim.harness.plants.native import NativePlant
from ftcsim.harness.plants.sensors import SensorLayer
from ftcsim.harness.runtime.errors import InputError
from ftcsim.harness.scenario import Scenario, load_scenario
from ftcsim.harness.scenario.actuators import Actuator
from ftcsim.harness.scenario.air import Air
from ftcsim.harness.scenario.faults import EngineOutFault
from ftcsim.harness.scenario.sensor_suite import SensorSuite
from ftcsim.harness.scenario.sensors import delay_periods
from ftcsim.harness.setup.diagnoser import diagnoser_config, glr_config
from ftcsim.harness.setup.laws import (
    UserLaw,
    build_python_law,
    check_python_law,
    indi_config,
    law_context,
)
from ftcsim.harness.setup.measurement import MeasurementChain
from ftcsim.harness.setup.nominal import controller_model, nominal_aircraft

__all__ = ["RunSetup", "MismatchError", "prepare", "check", "load_checked", "law_config"]


class MismatchError(PlantError):
    """A perturbed native plant has no trim (a run that cannot start, like a failed JSBSim trim)."""


@dataclass(frozen=True)
class RunSetup:
    """What one run of a scenario flies with, built once by :func:`prepare`.

    Attributes
    ----------
    scenario : Scenario
        The checked scenario.
    aircraft : Aircraft
        The nominal aircraft (the controller's).
    model : SDCModel
        The SDC model the law runs on.
    x_trim : ndarray, shape (8,)
        The controller's trim state (read-only).
    truth : PlantTruth
        The plant's aircraft (never handed to the controller).
    native : NativeTruth or None
        The perturbed native model and its own trim (native plants with a mismatch only).
    air : Air
        The moving air.
    actuators : tuple of Actuator
        Elevator, aileron, rudder.
    law : AccommodationConfig
        The law's configuration.
    diagnoser : DiagnosisConfig, ResidualConfig or None
        The estimator's or the GLR diagnoser's configuration (None: the assumed diagnosis).
    """

    scenario: Scenario
    aircraft: Aircraft
    model: SDCModel
    x_trim: np.ndarray
    truth: PlantTruth
    native: NativeTruth | None
    air: Air
    actuators: tuple[Actuator, Actuator, Actuator]
    law: AccommodationConfig
    diagnoser: DiagnosisConfig | ResidualConfig | None

    @property
    def g_fps2(self) -> float:
        """Gravity of the data (the load factor's)."""
        return float(self.aircraft.data.mass["g_fps2"])

    def law_context(self) -> LawContext:
        """What every law is built from: the nominal model, the controller's trim and servos."""
        return law_context(self.scenario, self.model, self.x_trim, self.actuators, self.g_fps2)

    def new_law(self) -> ControlLaw:
        """A fresh control law on the nominal model, at the controller's own trim.

        ``controller.law``: ``sdre`` (or ``fpre``) the paper's law (:class:`Accommodation`), or
        with ``controller.integral`` the law with integral action (:class:`IntegralLaw`), whose
        anti-windup knows the controller's own actuator travels (as the diagnoser does), nothing
        of the plant's surfaces; ``indi`` :class:`~ftcsim.controllers.indi.INDILaw` (with
        ``accommodation.strategy: none`` it keeps its nominal G after a diagnosis); ``python``
        the user's class in its :class:`~ftcsim.harness.setup.laws.UserLaw` adapter.
        """
        sc = self.scenario
        name = sc.controller.law_name
        if name == "indi":
            from ftcsim.controllers.indi import INDILaw

            return INDILaw(
                self.law_context(),
                indi_config(sc.controller.indi_section),
                ignore_diagnosis=sc.accommodation.strategy == "none",
            )
        if name == "python":
            law: UserLaw = build_python_law(sc, self.law_context())
            return law
        Q_out, R = np.diag(sc.controller.Q_outputs), np.diag(sc.controller.R)
        integral = sc.controller.integral
        if integral is None:
            return Accommodation(self.model, Q_out, R, self.law, x_trim=self.x_trim)
        return IntegralLaw(
            self.model,
            Q_out,
            R,
            rows=[OUTPUT_NAMES.index(y) for y in integral.outputs],
            weights=integral.weights,
            config=self.law,
            x_trim=self.x_trim,
            limits_rad=[a.position_limit_rad for a in self.actuators],
            anti_windup=integral.anti_windup,
        )

    def new_diagnoser(self) -> SurfaceDiagnoser | GLRDiagnoser | None:
        """A fresh diagnoser on the nominal model (None with the assumed diagnosis)."""
        if self.diagnoser is None:
            return None
        if isinstance(self.diagnoser, ResidualConfig):
            return GLRDiagnoser(self.model, self.diagnoser, self.scenario.control_period_s)
        return SurfaceDiagnoser(self.model, self.diagnoser, self.scenario.control_period_s)

    def new_exciter(self) -> ActiveExcitation | None:
        """The controller's active excitation (None unless ``diagnosis.excitation`` is given).

        Built from the diagnosis section alone; it reads the GLR diagnoser's statistics only.
        """
        ex = getattr(self.scenario.diagnosis, "excitation", None)
        if ex is None:
            return None
        cfg = ExcitationConfig(
            trigger_alarms_per_hour=ex.trigger_alarms_per_hour,
            amplitude_rad=ex.amplitude_rad,
            width_s=ex.width_s,
            dwell_s=ex.dwell_s,
        )
        return ActiveExcitation(cfg, len(self.scenario.actuator_list()))

    def new_sensors(self) -> SensorLayer | MeasurementChain | None:
        """The sensors between the plant and the controller (None: it measures the true state).

        A suite (:class:`~ftcsim.harness.scenario.sensor_suite.SensorSuite`) gives the chain of
        instruments and the consumers' state formers, these on the nominal aircraft.
        """
        sc = self.scenario
        mm, period = sc.mismatch, sc.control_period_s
        if isinstance(mm.sensors, SensorSuite):
            return MeasurementChain(
                mm.sensors, mm.seed, period, sc.plant.dt_s, self.aircraft, self.actuators
            )
        return None if mm.sensors is None else SensorLayer(mm.sensors, mm.seed, period)

    def new_plant(self, frame: Literal["trim", "reference"] | None = None) -> Plant:
        """A fresh, uninitialized plant with the scenario's mismatch applied to it alone.

        Parameters
        ----------
        frame : {"trim", "reference"}, optional
            JSBSim only: report stability axes at the data's reference condition, the
            controller's axes (``"reference"``), or at JSBSim's own trim α0 (``"trim"``: the
            oracle of ``controller.trim: plant``). Default: the one the scenario's controller
            asks for. The native plants are always in the reference axes.
        """
        sc = self.scenario
        if frame is None:
            frame = "trim" if sc.controller.trim == "plant" else "reference"
        if sc.plant.type == "jsbsim":
            from ftcsim.harness.plants.jsbsim import JSBSimPlant  # JSBSim only where it flies

            return JSBSimPlant(
                dt_s=sc.plant.dt_s,
                aircraft=self.aircraft,
                truth=self.truth,
                frame=frame,
                atmosphere=self.air,
            )
        return self._native_plant()

    def _native_plant(self) -> NativePlant:
        sc, ac, dt = self.scenario, self.aircraft, self.scenario.plant.dt_s
        kind = sc.plant.type
        if self.native is None:
            f = ac.sdc_model(sc.model.sdc_variant).f if kind == "sdc" else ac.exact_model().f
            mass, F = native_air(self.air, ac, ac.altitude_ft, ac.U0_fps, dt)
            return NativePlant(kind, f, dt, aircraft=ac, air=mass, gust_matrix=F)
        nt, truth = self.native, self.truth
        mass, F = native_air(self.air, nt.aircraft, truth.altitude_ft, truth.vt_fps, dt)
        return NativePlant(
            kind,
            nt.f,
            dt,
            x_trim=nt.x_trim,
            u_trim_rad=nt.u_trim_rad,
            aircraft=nt.aircraft,
            air=mass,
            gust_matrix=F,
            engines=_native_engines(kind, nt, truth),
        )


def _native_engines(kind: str, nt: NativeTruth, truth: PlantTruth) -> NativeEngines:
    """The perturbed native plant's engines, at its trim altitude, speed, air and thrust.

    Raises
    ------
    MismatchError
        If the engines cannot give the trim's thrust (the plant cannot hold that condition).
    """
    # the perturbed trim's thrust: the plant model's drag (its X0 = 0) plus the trim's extra
    thrust = trim_thrust_per_engine_lbf(nt.aircraft) + (
        nt.aircraft.mass_slug * nt.thrust_per_mass_fps2 / len(nt.aircraft.data.engines)
    )
    try:
        return NativeEngines(
            nt.aircraft,
            truth.altitude_ft,
            truth.vt_fps,
            thrust,
            delta_T_R=truth.delta_T_R,
            mach_lapse=kind != "sdc",
        )
    except EngineTrimError as exc:
        raise MismatchError(f"mismatch: the {kind} plant has no level trim: {exc}") from None


def law_config(sc: Scenario) -> AccommodationConfig:
    """The scenario's accommodation schedule and Riccati backend, as the law takes them."""
    acc = sc.accommodation
    return AccommodationConfig(
        strategy=acc.strategy,
        t_fdi_s=acc.t_fdi_s,
        t_e_s=acc.t_e_s,
        tol=acc.tolerance,
        max_iter=acc.max_iter,
        kleinman_model=acc.kleinman_model,
        line_search=acc.line_search,
        backend=sc.controller.backend,
        period_s=sc.control_period_s,
    )


def _aircraft_of(sc: Scenario) -> Aircraft:
    """The nominal aircraft; a broken data file named as the scenario's field."""
    path = sc.aircraft_path()
    try:
        return nominal_aircraft(path)
    except DataFileError as exc:
        if path is None:  # the shipped file: its own error, not the user's field
            raise
        raise InputError.at("model.aircraft_file", str(exc)) from None


def _check_engines(sc: Scenario, ac: Aircraft) -> None:
    n = len(ac.data.engines)
    for i, f in enumerate(sc.faults):
        if isinstance(f, EngineOutFault) and f.engine > n:
            raise InputError.at(
                f"faults[{i}].engine", f"{f.engine!r}: the aircraft has engines 1 to {n}", f.engine
            )


def _truth_of(sc: Scenario, ac: Aircraft) -> PlantTruth:
    """The plant's aircraft; inertias no aircraft has named as ``mismatch.mass``."""
    mm = sc.mismatch
    ms, fc = mm.mass, mm.flight_condition
    try:
        return plant_truth(
            ac.data,
            ac.U0_fps,
            coefficient_changes=mm.coefficient_changes(),
            mass_scale=ms.mass_scale,
            inertia_scales={a: getattr(ms, f"{a}_scale") for a in ("Ixx", "Iyy", "Izz", "Ixz")},
            cg_shift_mac=ms.cg_shift_mac,
            weight_lbf=fc.weight_lbf,
            altitude_ft=fc.altitude_ft,
            mach=fc.mach,
            true_airspeed_fps=fc.true_airspeed_fps,
            delta_T_K=mm.atmosphere.delta_T_K,
            aerodynamics=mm.aerodynamics.model,
        )
    except NonPhysicalError as exc:
        raise InputError.at("mismatch.mass", str(exc)) from None


def _check_air(sc: Scenario, truth: PlantTruth) -> None:
    """Turbulence needs the plant above 2,000 ft (:func:`turbulence_sigma_fps` says why not)."""
    turb = sc.mismatch.turbulence
    if turb is not None:
        turbulence_sigma_fps(turb.severity, truth.altitude_ft)


def _check_law(sc: Scenario, ac: Aircraft) -> None:
    """A user's law is imported, built and probed at the trim (:func:`check_python_law`)."""
    ctl = sc.controller
    if ctl.law_name == "indi":
        nyquist_radps = math.pi / sc.control_period_s
        w = ctl.indi_section.filter_omega_radps
        if w >= nyquist_radps:
            raise InputError.at(
                "controller.indi.filter_omega_radps",
                f"{w!r} rad/s is not below the control rate's Nyquist frequency "
                f"{nyquist_radps:.6g} rad/s",
                w,
            )
    if ctl.law_name != "python":
        return
    model = controller_model(sc.aircraft_path(), sc.model.sdc_variant)
    x_trim = np.array(ac.trim_state, dtype=float)
    g = float(ac.data.mass["g_fps2"])
    check_python_law(sc, law_context(sc, model, x_trim, sc.actuator_list(), g))


def check(sc: Scenario) -> PlantTruth:
    """Find the bad input a scenario can hold beyond its schema, without flying or trimming.

    Reads the aircraft data (once per process and file) and builds the plant's truth. A user's
    law (``controller.law: python``) is imported, built and called once at the trim.

    Returns
    -------
    PlantTruth
        The plant's aircraft.

    Raises
    ------
    InputError
        One line naming the field and the value.
    """
    ac = _aircraft_of(sc)
    _check_engines(sc, ac)
    truth = _truth_of(sc, ac)
    _check_air(sc, truth)
    _check_diagnosis(sc)
    _check_law(sc, ac)
    return truth


def _check_diagnosis(sc: Scenario) -> None:
    """A GLR diagnoser's declared sensor delay must be whole control periods."""
    d = sc.diagnosis
    if d.kind == "glr" and delay_periods(d.delay_s, sc.control_period_s) is None:
        raise InputError.at(
            "diagnosis.delay_s",
            f"{d.delay_s!r}: not a whole number of control periods ({sc.control_period_s:g} s)",
            d.delay_s,
        )


def load_checked(path: str | Path) -> Scenario:
    """Read a scenario file and :func:`check` it; every problem names the file first.

    Raises
    ------
    InputError
        One line: the file, the field path and the value.
    """
    sc = load_scenario(path)
    try:
        check(sc)
    except InputError as exc:
        raise exc.within(str(path)) from None
    return sc


def prepare(sc: Scenario) -> RunSetup:
    """Build the run's set-up from a validated scenario.

    Raises
    ------
    InputError
        Bad input the schema alone cannot see (:func:`check`).
    MismatchError
        If a perturbed native plant has no level trim.
    """
    truth = check(sc)
    ac = _aircraft_of(sc)
    native = None
    if sc.plant.type != "jsbsim" and not truth.nominal:
        try:
            native = native_dynamics(sc.plant.type, truth, ac, sc.model.sdc_variant)
        except NoTrimError as exc:
            raise MismatchError(str(exc)) from None
        _native_engines(sc.plant.type, native, truth)  # the engines can hold that trim
    x_trim = np.array(ac.trim_state, dtype=float)
    x_trim.setflags(write=False)
    actuators = sc.actuator_list()
    diagnoser: DiagnosisConfig | ResidualConfig | None = None
    if sc.diagnosis.kind == "estimator":  # its own tuning and the nominal aircraft, no mismatch
        diagnoser = diagnoser_config(sc.diagnosis, actuators, ac)
    elif sc.diagnosis.kind == "glr":  # its own declaration and the nominal aircraft, no mismatch
        diagnoser = glr_config(sc.diagnosis, actuators, ac, sc.control_period_s, sc.substeps)
    return RunSetup(
        scenario=sc,
        aircraft=ac,
        model=controller_model(sc.aircraft_path(), sc.model.sdc_variant),
        x_trim=x_trim,
        truth=truth,
        native=native,
        air=sc.mismatch.air(),
        actuators=actuators,
        law=law_config(sc),
        diagnoser=diagnoser,
    )
