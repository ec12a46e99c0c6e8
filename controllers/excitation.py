"""Active diagnosis: a small doublet on a surface the residual test suspects.

A loss is visible only while its surface is commanded (docs/fdi.md): in quiet flight the law's own
commands are small and the GLR test of :mod:`ftcsim.controllers.residual` may take the next
manoeuvre to declare it. The controller can instead ask the question itself: when one of the
test's statistics is significant at a *suspicion* rate — a stated rate far above the test's own,
where a test would fire though it has not yet at the stated rate — it adds a doublet of a small,
fixed amplitude to that surface's command, so that the surface's authority is excited for one
GLR window. This is the auxiliary-signal form of active fault diagnosis (Zhang, "Auxiliary signal
design in fault detection and diagnosis", Springer 1989; Campbell & Nikoukhah, *Auxiliary Signal
Design for Failure Detection*, Princeton 2004; Heirung & Mesbah, "Input design for active fault
diagnosis", Annual Reviews in Control 47, 2019), with the simplest input of aircraft system
identification, the doublet (Klein & Morelli, *Aircraft System Identification*, AIAA 2006,
ch. 9 on experiment design; Jategaonkar 2006, ch. 2), and a trigger instead of an optimal design.

Only the diagnoser's own statistics decide: its alarm level per surface (the smallest stated rate
at which one of the surface's tests would fire, :attr:`GLRDiagnoser.alarm_rate_per_hour`) and its
own declarations. Nothing of the plant.

The rule, per control step after the law's command:

- a doublet in progress goes on: ``+amplitude_rad`` for ``width_s``, then ``−amplitude_rad`` for
  ``width_s`` (zero mean: no net heading or bank change), on one surface;
- otherwise, at least ``dwell_s`` after the last doublet began, the undeclared surface with the
  lowest level, if that level is at or below ``trigger_alarms_per_hour``, starts one.

The command the excitation adds is the controller's, so the diagnoser's replica sees it (it is the
command it is handed) and the cost J charges it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["ExcitationConfig", "ActiveExcitation", "Doublet"]


@dataclass(frozen=True)
class ExcitationConfig:
    """When and how the controller excites a suspected surface (see the module).

    Attributes
    ----------
    trigger_alarms_per_hour : float
        The suspicion rate: a doublet starts when a surface's alarm level is at or below it.
    amplitude_rad : float
        The doublet's amplitude, added to the surface's command (rad).
    width_s : float
        Each half of the doublet (s): the doublet lasts ``2 width_s``.
    dwell_s : float
        The least time from one doublet's start to the next one's (s).
    """

    trigger_alarms_per_hour: float
    amplitude_rad: float
    width_s: float
    dwell_s: float

    def __post_init__(self) -> None:
        for name in ("trigger_alarms_per_hour", "amplitude_rad", "width_s"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"ExcitationConfig.{name} = {v!r}: expected a finite value > 0")
        if not (math.isfinite(self.dwell_s) and self.dwell_s >= 2.0 * self.width_s):
            raise ValueError(
                f"ExcitationConfig.dwell_s = {self.dwell_s!r}: expected at least the doublet's "
                f"length 2 width_s = {2.0 * self.width_s!r}"
            )


@dataclass(frozen=True)
class Doublet:
    """One doublet the controller flew: when it began, on which surface, at what level."""

    time_s: float
    surface: int
    alarm_rate_per_hour: float


class ActiveExcitation:
    """The excitation of one run (its doublets so far, :attr:`doublets`).

    Parameters
    ----------
    config : ExcitationConfig
        The trigger and the doublet.
    n_surfaces : int
        The controller's surfaces (the command's length).
    """

    def __init__(self, config: ExcitationConfig, n_surfaces: int) -> None:
        self.config = config
        self.m = int(n_surfaces)
        self.doublets: list[Doublet] = []

    def command(
        self, t_s: float, alarm_rate_per_hour: np.ndarray, declared: set[int] | frozenset[int]
    ) -> np.ndarray:
        """The excitation to add to the law's command at ``t_s`` (m,, rad); zeros when idle.

        Parameters
        ----------
        t_s : float
            The control step's time (s).
        alarm_rate_per_hour : numpy.ndarray
            The diagnoser's alarm level per surface at its last evaluation (per hour).
        declared : set of int
            The surfaces the diagnoser has declared (never excited again).

        Returns
        -------
        numpy.ndarray
        """
        cfg = self.config
        out = np.zeros(self.m)
        eps = 1e-9
        last = self.doublets[-1] if self.doublets else None
        if last is None or t_s >= last.time_s + cfg.dwell_s - eps:
            level = np.asarray(alarm_rate_per_hour, dtype=float).reshape(-1)
            watched = [i for i in range(self.m) if i not in declared and level[i] == level[i]]
            if watched:
                i = min(watched, key=lambda j: level[j])
                if level[i] <= cfg.trigger_alarms_per_hour:
                    last = Doublet(float(t_s), i, float(level[i]))
                    self.doublets.append(last)
        if last is not None:
            age = t_s - last.time_s
            if -eps <= age < cfg.width_s - eps:
                out[last.surface] = cfg.amplitude_rad
            elif age < 2.0 * cfg.width_s - eps:
                out[last.surface] = -cfg.amplitude_rad
        return out
