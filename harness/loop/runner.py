"""The fixed-step runner: plant at its dt, controller at its rate with zero-order hold.

Per control period T_c = 1/rate: record the sample, check the envelope, compute the command from the
current state and reference, then advance the plant ``substeps`` steps of ``dt_s`` with the command
held. Everything is scheduled by integer step index (:mod:`ftcsim.controllers.schedule`): a fault
acts on the plant side from the first plant step whose time reaches its ``time_s``, a reference
edge from the first control step that reaches its time, a diagnosis at the first control step at
or after t_f + t_fdi. The controller hears of a fault only through its accommodation schedule. A
NaN or a state outside the scenario's envelope ends the run with status ``diverged``; a numerical
failure the controller cannot handle ends it with status ``failed``. In
both cases everything recorded until then is kept.

The controller receives, each period, only what the sensors measure
(:mod:`ftcsim.harness.plants.sensors`: air data relative to the moving air, inertial rates and
attitudes, with the scenario's delay,
bias, noise and quantization; with no ``mismatch.sensors`` the true state). With a sensor suite
(:mod:`ftcsim.harness.setup.measurement`) the instruments observe every plant step, and the
controller and the diagnoser each receive the state formed from their own channels. Nothing else
of the plant, the air or the mismatch reaches them.

The assumed diagnosis (``diagnosis: {kind: assumed}``, an oracle: docs/oracles.md) is handed to
the law at t_f + t_fdi (the first control step at or after it, and after the fault's period), the
instant the law acts on it: the fault's surface, kind, time and effectiveness from the scenario,
and for a stuck or hard-over surface (with ``disturbance_feedforward``) its position: the one the
scenario declares (``position_rad``; a hard-over's travel stop), or, for a stuck surface the
scenario does not place, the reading of that surface's position transducer at the hand-over
(:mod:`ftcsim.harness.plants.surface_position`; with no ``mismatch.sensors`` a perfect one, as
every channel is then). Never the plant's own record of where the surface is. Each hand-over is
an ``assumed_diagnosis`` event (what was handed over, and where the position came from).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from operator import le as _le

import numpy as np
from tqdm import tqdm

from ftcsim.aircraft import dc8
from ftcsim.aircraft.dc8 import OUTPUT_NAMES
from ftcsim.controllers.errors import ControllerError
from ftcsim.controllers.law import PHASES, ControlLaw, Diagnosis
from ftcsim.controllers.residual import GLRDiagnoser
from ftcsim.controllers.schedule import step_index
from ftcsim.harness.loop.estimates import EstimateHistory, declaration_event
from ftcsim.harness.loop.recorder import Recorder
from ftcsim.harness.plants.base import Plant, PlantError
from ftcsim.harness.runtime.interrupts import check as check_interrupt
from ftcsim.harness.scenario import ENVELOPE_BOUND_OF, Scenario
from ftcsim.harness.scenario.faults import (
    SURFACES,
    EngineOutFault,
    HardoverFault,
    StuckFault,
    SurfaceFault,
)
from ftcsim.harness.setup import RunSetup, prepare

__all__ = [
    "RunResult",
    "LawOutputError",
    "run_scenario",
    "reference_signal",
    "diagnosis_for",
    "handed_position",
    "POSITION_SOURCES",
]

# Progress bars appear only for runs that take longer than this (wall time).
_PROGRESS_DELAY_S = 2.0


@dataclass(frozen=True)
class RunResult:
    """What a run produced.

    Attributes
    ----------
    scenario : Scenario
        The scenario that ran (with the plant actually used).
    status : str
        ``"ok"``, ``"diverged"`` or ``"failed"``.
    reason : str
        Why a run ended early ('' when ok).
    recorder : Recorder
        The recorded time histories.
    events : list of dict
        Fault injections and the controller's event log, in time order.
    U0_fps : float
        Trim speed the errors refer to.
    wall_s : float
        Wall time of the loop (not written to the deterministic outputs).
    surface_trim_rad : tuple of float
        The plant's trim deflections (the recorded surfaces are measured from them; the
        actuators' travel limits are absolute).
    g_fps2 : float
        The data's gravity (the load factor's).
    """

    scenario: Scenario
    status: str
    reason: str
    recorder: Recorder
    events: list[dict] = field(default_factory=list)
    U0_fps: float = 0.0
    wall_s: float = 0.0
    surface_trim_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    g_fps2: float = 32.174


class LawOutputError(ControllerError):
    """A law answered outside the interface: the run ends with status ``failed``.

    A command not of shape (3,), an unknown phase, a gain not (3, 8); everything recorded until
    then is kept.
    """


_PHASE_SET = frozenset(PHASES)


def _checked_output(t: float, u, G, phase) -> np.ndarray:
    """The law's command as an array, after checking the interface's shapes (cheap: attributes)."""
    u = np.asarray(u, dtype=float)
    if u.shape != (3,):
        raise LawOutputError(
            f"t = {t:.3f} s: the law returned a command of shape {u.shape}, not (3,) "
            "[de, da, dr] in rad"
        )
    if G is not None and np.shape(G) != (3, 8):
        raise LawOutputError(f"t = {t:.3f} s: the law's G has shape {np.shape(G)}, not (3, 8)")
    if phase not in _PHASE_SET:
        raise LawOutputError(f"t = {t:.3f} s: the law's phase {phase!r} is not one of {PHASES}")
    return u


def reference_signal(sc: Scenario, x_trim: np.ndarray) -> Callable[[int], np.ndarray]:
    """Return z at control step k for y = [U, P, Q, R]: trim values plus the step or doublet.

    The edges sit on the control grid by integer step index (:func:`step_index`): a step at
    3.7 s acts from the first control step whose time is not before 3.7 s.

    Parameters
    ----------
    sc : Scenario
        The scenario.
    x_trim : ndarray, shape (8,)
        The trim state.

    Returns
    -------
    callable
        ``z(k) -> ndarray (4,)``, k the control step index (time k / rate_hz).
    """
    base = np.array([x_trim[0], 0.0, 0.0, 0.0])
    ref = sc.reference
    idx = OUTPUT_NAMES.index(ref.output)

    if ref.kind == "constant":
        base.setflags(write=False)
        return lambda k: base

    period = sc.control_period_s
    k1 = step_index(ref.time_s, period)
    k2 = step_index(ref.time_s + ref.width_s, period)
    k3 = step_index(ref.time_s + 2.0 * ref.width_s, period)

    def z(k: int) -> np.ndarray:
        out = base.copy()
        if ref.kind == "step" and k >= k1:
            out[idx] += ref.amplitude
        elif ref.kind == "doublet":
            if k1 <= k < k2:
                out[idx] += ref.amplitude
            elif k2 <= k < k3:
                out[idx] -= ref.amplitude
        return out

    return z


#: Where the position an assumed diagnosis hands over comes from (``position_source``).
POSITION_SOURCES = ("declared", "travel_stop", "measured")


def handed_position(
    fault: SurfaceFault, measured_rad: float, limit_rad: float, trim_rad: float = 0.0
) -> tuple[float | None, str | None]:
    """The stuck or hard-over position the assumed diagnosis hands over, and its source.

    Parameters
    ----------
    fault : SurfaceFault
        The fault.
    measured_rad : float
        The surface's position transducer's reading at the hand-over, from trim, rad.
    limit_rad : float
        The surface's travel limit (the scenario's actuator), rad.
    trim_rad : float
        The surface's trim deflection in the controller's frame, rad.

    Returns
    -------
    tuple
        (position from trim, rad, and one of :data:`POSITION_SOURCES`): the scenario's
        ``position_rad`` (``declared``), a hard-over's stop ``direction * limit_rad``
        (``travel_stop``), else the reading (``measured``); (None, None) for a fault with no
        position (loss, floating).
    """
    if isinstance(fault, StuckFault):
        if fault.position_rad is not None:
            return float(fault.position_rad), "declared"
        return float(measured_rad), "measured"
    if isinstance(fault, HardoverFault):
        return float(fault.stop_rad(limit_rad) - trim_rad), "travel_stop"
    return None, None


def diagnosis_for(
    fault: SurfaceFault,
    position_rad: float,
    limit_rad: float,
    previous: np.ndarray,
    B_column: np.ndarray,
    feedforward: bool,
    trim_rad: float = 0.0,
) -> Diagnosis:
    """What a perfect diagnosis module hands the controller about ``fault`` (an oracle).

    The surface's effectiveness becomes the fault's (:attr:`~ftcsim.harness.scenario.faults.
    LossFault.effectiveness`: η for a loss, 0 for a surface that no longer obeys). A stuck or
    hardover surface sits at a deflection δ0, handed over (if ``feedforward``) as the known
    constant disturbance B_i δ0 (the f of eq (16) "can also represent a known disturbance"), so
    that the feed-forward K_f f can cancel it: δ0 as :func:`handed_position` gives it (declared,
    the travel stop, or measured). A floating surface's deflection depends on the state: it is
    handed over as lost, with no disturbance.

    Parameters
    ----------
    fault : SurfaceFault
        The fault.
    position_rad : float
        The surface's position transducer's reading at the hand-over, from trim, rad (used only
        for a stuck fault whose position the scenario does not declare).
    limit_rad : float
        The surface's travel limit, rad.
    previous : ndarray, shape (3,)
        Effectiveness known before this fault (earlier faults).
    B_column : ndarray, shape (n,)
        The model's input column of the faulty surface.
    feedforward : bool
        Whether stuck deflections are handed over as a disturbance.
    trim_rad : float
        The surface's trim deflection, rad. The controller's inputs are measured from it, while
        a hardover drives the surface to the absolute stop ``direction * limit_rad``.

    Returns
    -------
    Diagnosis
        Effectiveness per input and the known disturbance (or None).
    """
    eff = np.array(previous, dtype=float)
    eff[fault.index] = fault.effectiveness
    disturbance = None
    pos, _ = handed_position(fault, position_rad, limit_rad, trim_rad)
    if feedforward and pos is not None:
        disturbance = np.asarray(B_column, dtype=float) * pos
    return Diagnosis(effectiveness=eff, disturbance=disturbance)


class Envelope:
    """The scenario's state envelope around trim; ``violation(x)`` names what left it.

    Parameters
    ----------
    sc : Scenario
        Supplies ``envelope`` (each state's bound named by :data:`ENVELOPE_BOUND_OF`).
    x_trim : ndarray, shape (8,)
        The trim state the bounds are centred on.
    """

    def __init__(self, sc: Scenario, x_trim: np.ndarray) -> None:
        self.x_trim = np.asarray(x_trim, dtype=float)
        self.fields = tuple(ENVELOPE_BOUND_OF[name] for name in dc8.STATE_NAMES)
        self.bounds = np.array([getattr(sc.envelope, f) for f in self.fields])
        # plain lists: eight float comparisons in C (map over operator.le) beat numpy's per-call
        # overhead on eight values; map stops at the bounds' eight, so a whole sample can be
        # passed
        self._lo = (self.x_trim - self.bounds).tolist()
        self._hi = (self.x_trim + self.bounds).tolist()

    def inside(self, values) -> bool:
        """Whether the state, the first 8 of ``values``, is inside (NaN never is): the cheap test.

        Parameters
        ----------
        values : sequence of float
            The stability-axis state, optionally followed by more values (a plant sample).
        """
        return all(map(_le, self._lo, values)) and all(map(_le, values, self._hi))

    def violation(self, x) -> str:
        """'' if ``x`` (8 floats) is inside (NaN never is), else one line naming the state."""
        if self.inside(x):
            return ""
        x = np.asarray(x, dtype=float)
        if not np.all(np.isfinite(x)):
            bad = [n for n, v in zip(dc8.STATE_NAMES, x, strict=True) if not np.isfinite(v)]
            return f"non-finite state ({', '.join(bad)})"
        dev = np.abs(x - self.x_trim)
        k = int(np.argmax(dev / self.bounds))
        what = "|U - U0|" if k == 0 else f"|{dc8.STATE_NAMES[k]}|"
        unit = " ft/s" if k < 3 else ""
        return f"{what} = {dev[k]:.4f}{unit} exceeds envelope.{self.fields[k]} = {self.bounds[k]:g}"


def initial_state(sc: Scenario, x_trim: np.ndarray) -> np.ndarray:
    """Trim state plus the scenario's initial perturbation (stability axes)."""
    return x_trim + np.array(sc.initial.perturbation())


_Fault = SurfaceFault | EngineOutFault


class _FaultSchedule:
    """The scenario's faults by the plant step (integer index) at which each strikes.

    A fault acts from the first plant step whose time reaches its ``time_s``
    (:func:`step_index` on the plant grid); with ``n_sub`` plant steps per control period, that
    step falls in control period ``step // n_sub``.
    """

    def __init__(self, faults: tuple[_Fault, ...], dt_s: float, n_sub: int) -> None:
        self._pending = [(step_index(f.time_s, dt_s), f) for f in faults]
        self._n_sub = n_sub

    def next_period(self) -> float:
        """The control step whose period holds the next fault (inf: none left)."""
        return self._pending[0][0] // self._n_sub if self._pending else math.inf

    def due(self, plant_step: int) -> list[_Fault]:
        """The faults that strike at or before ``plant_step``, taken off the schedule."""
        out = []
        while self._pending and self._pending[0][0] <= plant_step:
            out.append(self._pending.pop(0)[1])
        return out


@dataclass(frozen=True)
class _Handover:
    """An assumed diagnosis waiting for its instant: the fault, its time, its control step."""

    fault: SurfaceFault
    t_f_s: float
    k_due: int


class _Flight:
    """One run in progress: the plant, the law, what was recorded and logged so far.

    Kept as an object so that a run that fails part-way still hands back everything recorded
    until then (:func:`run_scenario` catches the failure, then reads ``rec`` and ``events``).
    """

    def __init__(self, setup: RunSetup, plant: Plant, law: ControlLaw) -> None:
        sc = setup.scenario
        self.sc, self.plant, self.law, self.model = sc, plant, law, setup.model
        self.x_trim = setup.x_trim
        # with a diagnoser the law learns of faults only from it, i.e. from the measurements
        self.diagnoser = setup.new_diagnoser()
        # the controller's active excitation: read from the diagnoser's statistics (None: off)
        self.exciter = setup.new_exciter()
        self.estimates = EstimateHistory(sc.control_steps + 1)
        self.faults = _FaultSchedule(sc.all_faults(), sc.plant.dt_s, sc.substeps)
        self.actuators = setup.actuators
        self.known_eff = np.ones(3)
        # assumed diagnoses not yet handed over (in fault order: their instants are too)
        self.handovers: list[_Handover] = []
        self.events: list[dict] = []
        self.rec = Recorder(0)
        self.status, self.reason = "ok", ""
        self.u_trim = np.zeros(3)
        self.shift = [0.0] * 8
        # the controller's only view of the plant: the sensors (None: it measures the true state)
        self.sensors = setup.new_sensors()

    def start(self) -> None:
        """Initialise the plant at its own trim, choose the controller's, reserve the recorder."""
        # the plant starts at its own trim plus the scenario's perturbation
        x_trim_plant, u_trim_plant = _plant_trim(self.plant, self.x_trim)
        self.plant.initialize(initial_state(self.sc, x_trim_plant), u_trim_plant, self.actuators)
        # commands and surfaces are perturbations from the controller's trim deflections: its
        # model's (zero: the data's reference) or, as an oracle, the plant's own
        oracle = self.sc.controller.trim == "plant"
        self.u_trim = u_trim_plant if oracle else np.zeros(3)
        self.shift = (self.x_trim - x_trim_plant).tolist() if oracle else [0.0] * 8
        # the perturbation models trim at zero deflection: no offset to add or remove
        self.offset = bool(np.any(self.u_trim))
        measured = self.sensors.recorded_names if self.sensors is not None else ()
        self.rec = Recorder(
            self.sc.control_steps + 1,
            extra_names=self.plant.extra_names + measured,
            surf_trim_rad=self.u_trim if self.offset else None,
        )

    def fly(self, progress: bool) -> None:
        """The control loop: sample, check the envelope, command, hold it over the plant steps."""
        sc, plant, law = self.sc, self.plant, self.law
        n_ctrl, n_sub, period = sc.control_steps, sc.substeps, sc.control_period_s
        z_of_k = reference_signal(sc, self.x_trim)
        bar = tqdm(
            total=n_ctrl,
            desc=sc.name,
            unit="step",
            delay=_PROGRESS_DELAY_S,
            disable=None if progress else True,  # None: only on a terminal
            leave=False,
        )
        u = np.zeros(3)
        G = None  # no gain until the first solve
        u_trim_l, offset = self.u_trim.tolist(), self.offset
        shift = self.shift
        shifted = any(shift)
        append, control = self.rec.append, law.control
        envelope = Envelope(sc, self.x_trim)
        inside = envelope.inside
        sample, advance = plant.sample, plant.advance
        measure = None if self.sensors is None else self.sensors.measure
        if getattr(self.sensors, "observe", None) is not None:  # instruments at the plant rate
            advance = self._advance_observed
        # the fault check costs one comparison per period: the period of the next fault's step
        next_fault_k = self.faults.next_period()
        next_handover_k = math.inf  # the step of the next assumed diagnosis's hand-over
        u_trim_surf = u_trim_l if offset else None

        for k in range(n_ctrl + 1):
            t = k * period
            v = sample()  # x (8), surfaces (3), extras: plain floats
            x_meas = x_diag = v[:8]
            surf = v[8:11]  # no sensors: perfect transducers, as every channel is then
            if measure is not None:
                m = measure(x_meas, plant, u, surf)
                x_meas = m.x
                x_diag = x_meas if m.x_diag is None else m.x_diag  # its own channels, if any
                surf = m.surfaces  # the position transducers' readings (absolute)
                measured = m.recorded
                if u_trim_surf is not None:  # recorded from the trim deflections, as de_rad …
                    measured = measured[:-3] + [
                        a - b for a, b in zip(measured[-3:], u_trim_surf, strict=True)
                    ]
                v += measured  # recorded after the plant's extras (the sensors' recorded_names)
            z = z_of_k(k)
            if not inside(v):  # the plant's true state left the envelope (or is not finite)
                append(t, v, u, z, G, law.phase)
                self.status = "diverged"
                self.reason = f"t = {t:.3f} s: {envelope.violation(v[:8])}"
                break
            x = np.array(x_meas)  # what the controller measures, nothing else of the plant
            if shifted:  # the oracle: the plant's trim state seen as the model's
                x += shift
            xd = x if x_diag is x_meas else np.array(x_diag) + shift
            if k == n_ctrl:  # the last sample: recorded, then seen by the diagnoser, no command
                append(t, v, u, z, G, law.phase)
                self._diagnose(t, xd, u, k)
                break
            self._diagnose(t, xd, u, k)  # the diagnoser, too, sees only the measurement
            if k >= next_handover_k:  # the assumed diagnosis, at the instant the law acts on it
                self._hand_over(k, t, x, surf)
                next_handover_k = self._next_handover_k()
            u = control(t, x, z)
            G = law.G  # an open-loop input has no gain (None)
            u = _checked_output(t, u, G, law.phase)
            if self.exciter is not None:  # a doublet on a suspected surface, added to the command
                u = self._excite(t, u)
            append(t, v, u, z, G, law.phase)
            ul = u.tolist()
            if not math.isfinite(sum(ul)):  # NaN or inf in any command
                self.status, self.reason = "diverged", f"t = {t:.3f} s: non-finite control command"
                break
            cmd = [a + b for a, b in zip(ul, u_trim_l, strict=True)] if offset else ul
            if k < next_fault_k:
                advance(cmd, n_sub)  # no fault falls in this period: one call
            else:
                self._advance_through_faults(k, t, cmd)
                next_fault_k = self.faults.next_period()
                next_handover_k = self._next_handover_k()
            bar.update(1)
            check_interrupt()  # a signal whose exception compiled code swallowed still stops
        bar.close()

    def _diagnose(self, t: float, x_meas: np.ndarray, u_held: np.ndarray, k: int) -> None:
        """Feed the diagnoser the measurement and the command held since the last step.

        A declaration goes to the law at once (it acts on it at this step's control call).
        """
        diag = self.diagnoser
        if diag is None:
            return
        decl = diag.step(t, x_meas, u_held if k > 0 else None)
        self.estimates.append(diag)
        if decl is None:
            return
        diagnosis = decl.diagnosis
        if not self.sc.accommodation.disturbance_feedforward:
            diagnosis = replace(diagnosis, disturbance=None)
        self.law.notify_diagnosis(t, diagnosis)
        self.events.append(declaration_event(decl))

    def _excite(self, t: float, u: np.ndarray) -> np.ndarray:
        """The law's command plus the excitation, from the diagnoser's own alarm levels.

        A doublet's start is an ``excitation`` event (its surface and the level that began it).
        """
        exciter, diag = self.exciter, self.diagnoser
        assert exciter is not None and isinstance(diag, GLRDiagnoser)
        started = len(exciter.doublets)
        extra = exciter.command(t, diag.alarm_rate_per_hour, frozenset(diag.declared))
        if len(exciter.doublets) > started:
            d = exciter.doublets[-1]
            self.events.append(
                {
                    "time_s": d.time_s,
                    "kind": "excitation",
                    "surface": SURFACES[d.surface],
                    "alarm_rate_per_h": d.alarm_rate_per_hour,
                    "amplitude_rad": exciter.config.amplitude_rad,
                    "width_s": exciter.config.width_s,
                }
            )
        return u + extra

    def _advance_observed(self, cmd: list[float], n_sub: int) -> None:
        """One control period step by step, the instruments observing each step but the last.

        The last one the next control instant's sample observes.
        """
        plant, observe = self.plant, self.sensors.observe
        for j in range(n_sub):
            plant.step(cmd)
            if j < n_sub - 1:
                observe(plant)

    def _advance_through_faults(self, k: int, t: float, cmd: list[float]) -> None:
        """One control period plant step by plant step, injecting the faults due at each."""
        n_sub, dt = self.sc.substeps, self.sc.plant.dt_s
        observe = getattr(self.sensors, "observe", None)
        for j in range(n_sub):
            for fault in self.faults.due(k * n_sub + j):
                self._inject(fault, t + j * dt, k)
            self.plant.step(cmd)
            if observe is not None and j < n_sub - 1:
                observe(self.plant)

    def _inject(self, fault: _Fault, tp: float, k: int) -> None:
        """Strike the plant with ``fault`` at ``tp`` (in control period ``k``).

        With the assumed diagnosis the law is handed the perfect one at t_f + t_fdi
        (:meth:`_hand_over`); with a diagnoser, nothing: it must find the fault from the
        measurements. An engine failure is never handed over: the controller's model has no
        engine, so it learns of it only through what it measures.
        """
        if isinstance(fault, EngineOutFault):
            self.plant.inject_engine_fault(fault)
            self.events.append(fault.injected_event(tp))
            return
        self.plant.inject_fault(_absolute(fault, self.u_trim))
        self.events.append(fault.injected_event(tp))
        if self.diagnoser is not None:
            return
        # the law acts on it at the first control step at or after t_f + t_fdi (and after this
        # period): handed over then, with what the transducers read then
        k_due = max(step_index(tp + self.sc.accommodation.t_fdi_s, self.sc.control_period_s), k + 1)
        self.handovers.append(_Handover(fault, tp, k_due))

    def _next_handover_k(self) -> float:
        """The control step of the next assumed diagnosis (inf: none waiting)."""
        return self.handovers[0].k_due if self.handovers else math.inf

    def _hand_over(self, k: int, t: float, x: np.ndarray, surfaces: list[float]) -> None:
        """Hand the law every assumed diagnosis due at step ``k`` (before its control call).

        Parameters
        ----------
        k, t : int, float
            The control step and its time.
        x : ndarray
            The controller's measured state (its model's B is evaluated there).
        surfaces : list of float
            The position transducers' readings at this sample, absolute, rad.
        """
        u_trim, ff = self.u_trim, self.sc.accommodation.disturbance_feedforward
        while self.handovers and self.handovers[0].k_due <= k:
            h = self.handovers.pop(0)
            fault, i = h.fault, h.fault.index
            measured = float(surfaces[i] - u_trim[i])  # from the controller's trim
            limit, trim = self.actuators[i].position_limit_rad, float(u_trim[i])
            diag = diagnosis_for(
                fault, measured, limit, self.known_eff, self.model.B(x)[:, i], ff, trim
            )
            self.known_eff = diag.effectiveness
            self.law.notify_fault(h.t_f_s, diag)
            pos, source = handed_position(fault, measured, limit, trim) if ff else (None, None)
            self.events.append(
                {
                    "time_s": t,
                    "kind": "assumed_diagnosis",
                    "surface": fault.surface,
                    "fault": fault.kind,
                    "fault_time_s": h.t_f_s,
                    "effectiveness": diag.effectiveness.tolist(),
                    "position_rad": pos,
                    "position_source": source,
                }
            )


def run_scenario(
    scenario: Scenario | RunSetup,
    progress: bool = True,
    law: ControlLaw | None = None,
    plant: Plant | None = None,
) -> RunResult:
    """Run one scenario to its end (or to divergence) and return what was recorded.

    Parameters
    ----------
    scenario : Scenario or RunSetup
        A validated scenario (its set-up is built here, :func:`ftcsim.harness.setup.prepare`),
        or a set-up already built from one.
    progress : bool
        Show a progress bar on stderr for runs that take longer than a couple of seconds.
    law : ControlLaw, optional
        A control law to fly instead of the scenario's (:class:`ftcsim.controllers.law.ControlLaw`;
        e.g. :class:`ftcsim.harness.studies.openloop.OpenLoopInputs`).
    plant : Plant, optional
        A fresh plant to fly instead of building the scenario's (benchmarks wrap one in a timer).

    Returns
    -------
    RunResult
        Status, recorded histories and events.
    """
    setup = scenario if isinstance(scenario, RunSetup) else prepare(scenario)
    sc = setup.scenario
    # the controller's model, trim and gains come from the nominal data alone; the scenario's
    # mismatch reaches only the plant
    if plant is None:
        plant = setup.new_plant()
    _check_frame(plant, sc)
    if law is None:
        law = setup.new_law()
    flight = _Flight(setup, plant, law)
    wall = 0.0
    try:
        flight.start()
        t0 = time.perf_counter()
        flight.fly(progress)
        wall = time.perf_counter() - t0
    except Exception as exc:  # a controller/plant failure is a run status, not a crash
        if not isinstance(exc, _NUMERICAL_FAILURES):
            raise
        flight.status, flight.reason = "failed", f"{type(exc).__name__}: {exc}"
    finally:
        plant.close()
    if flight.diagnoser is not None:
        flight.rec.attach(flight.estimates.columns(flight.rec.n))
    try:
        # the law's own states, as it declares them (the integral law's ξ, INDI's estimates)
        flight.rec.attach(law.recorded_columns(flight.rec.n))
        law_events = _law_events(law)
    except _NUMERICAL_FAILURES as exc:  # a user's law answering outside the interface
        flight.status, flight.reason = "failed", f"{type(exc).__name__}: {exc}"
        law_events = []
    events = flight.events + law_events
    events.sort(key=lambda e: e["time_s"])
    return RunResult(
        scenario=sc,
        status=flight.status,
        reason=flight.reason,
        recorder=flight.rec,
        events=events,
        U0_fps=float(setup.x_trim[0]),
        wall_s=wall,
        surface_trim_rad=tuple(float(v) for v in flight.u_trim),
        g_fps2=setup.g_fps2,
    )


def _check_frame(plant: Plant, sc: Scenario) -> None:
    """A plant handed in must report the axes the scenario's controller trim expects.

    ``controller.trim: nominal`` measures states in the controller's own (reference) axes; a
    plant reporting them at its own trim α0 would hand the law the plant's trim frame, half of
    the ``plant`` oracle, unannounced.
    """
    frame = getattr(plant, "frame", None)
    if frame is None:  # the native plants: no trim frame of their own, always the reference axes
        return
    want = "trim" if sc.controller.trim == "plant" else "reference"
    if frame != want:
        raise ValueError(
            f"the plant reports stability axes at its {frame!r} frame, but controller.trim "
            f"{sc.controller.trim!r} needs the {want!r} frame (build it with frame={want!r})"
        )


#: What ends a run with status ``failed`` instead of propagating.
_NUMERICAL_FAILURES = (ControllerError, PlantError, FloatingPointError, np.linalg.LinAlgError)


def _plant_trim(plant: Plant, x_nominal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The plant's own trim state and deflections (a nominal native plant's are the model's)."""
    x = getattr(plant, "x_trim", None)
    x = np.array(x_nominal if x is None else x, dtype=float)
    return x, np.asarray(plant.trim_u_rad, dtype=float)


def _absolute(fault: SurfaceFault, u_trim: np.ndarray) -> SurfaceFault:
    """A fault whose stuck position is given from trim, as the plant's absolute deflection."""
    if not isinstance(fault, StuckFault) or fault.position_rad is None:
        return fault
    return fault.model_copy(
        update={"position_rad": fault.position_rad + float(u_trim[fault.index])}
    )


def _law_events(law: ControlLaw) -> list[dict]:
    """The controller's event log as plain dicts (JSON-ready)."""
    out = []
    for ev in law.events:
        d = {"time_s": float(ev.time_s), "kind": ev.kind}
        for key, val in dict(ev.data).items():
            d[key] = _jsonable(val)
        out.append(d)
    return out


def _jsonable(val):
    if isinstance(val, np.ndarray):
        return val.tolist()
    if isinstance(val, np.generic):
        return val.item()
    return val
