"""Actuators and the fault layer of the native plants (the JSBSim plant has its own, in its FCS).

Per surface, once per plant step: the command goes through the fault (hardover replaces it; stuck
and floating take the surface away from the actuator), then the actuator (position limit, optional
first-order lag, rate limit). The dynamics see the *effective* deflection η·δ, where η is the
surface's effectiveness (1 unless a ``loss`` fault set it).
"""

from __future__ import annotations

import math

import numpy as np

from ftcsim.aircraft.surfaces import DC8_FLOATING, FloatingModel, floating_position_rad
from ftcsim.harness.scenario.actuators import Actuator
from ftcsim.harness.scenario.faults import SURFACES, SurfaceFault

__all__ = ["SurfaceLayer"]


class SurfaceLayer:
    """Three surfaces (elevator, aileron, rudder) with actuators and faults.

    Parameters
    ----------
    actuators : tuple of Actuator
        Elevator, aileron, rudder.
    dt_s : float
        The plant step the layer advances by.
    floating : FloatingModel
        Constants of the floating-surface model.
    """

    def __init__(
        self,
        actuators: tuple[Actuator, ...],
        dt_s: float,
        floating: FloatingModel = DC8_FLOATING,
    ) -> None:
        if len(actuators) != 3:
            raise ValueError("need three actuator specs (elevator, aileron, rudder)")
        self._limit = [a.position_limit_rad for a in actuators]
        self._rate_step = [a.rate_limit_radps * dt_s for a in actuators]
        # exact discretization of the first-order lag over one step
        self._lag_gain = [
            1.0 - math.exp(-dt_s / a.lag_s) if a.lag_s > 0 else 1.0 for a in actuators
        ]
        self._float_gain = 1.0 - math.exp(-dt_s / floating.tau_float_s)
        self._floating = floating
        self.position_rad = [0.0, 0.0, 0.0]
        self.eta = [1.0, 1.0, 1.0]
        self._mode = ["ok", "ok", "ok"]
        self._hold = [0.0, 0.0, 0.0]
        self._hardover_dir = [0, 0, 0]

    def reset(self, u0_rad: np.ndarray) -> None:
        """Place the surfaces at ``u0_rad`` (clipped to their travel) with no fault."""
        self.position_rad = [
            max(-lim, min(lim, float(v))) for v, lim in zip(u0_rad, self._limit, strict=True)
        ]
        self.eta = [1.0, 1.0, 1.0]
        self._mode = ["ok", "ok", "ok"]

    def inject(self, fault: SurfaceFault) -> None:
        """Activate ``fault`` on its surface from now on."""
        i = SURFACES.index(fault.surface)
        if fault.kind == "loss":
            self.eta[i] = fault.eta
            self._mode[i] = "ok"
        elif fault.kind == "stuck":
            self._mode[i] = "stuck"
            held = fault.position_rad
            self._hold[i] = self.position_rad[i] if held is None else held
        elif fault.kind == "floating":
            self._mode[i] = "floating"
        elif fault.kind == "hardover":
            self._mode[i] = "hardover"
            self._hardover_dir[i] = 1 if fault.direction >= 0 else -1
        else:  # the schema admits no other kind
            raise ValueError(f"unknown fault kind {fault.kind!r}")

    def advance(self, cmd_rad: np.ndarray, x_air: np.ndarray) -> list[float]:
        """Move the surfaces one step towards ``cmd_rad`` and return the effective deflections.

        Parameters
        ----------
        cmd_rad : ndarray, shape (3,)
            Commanded deflections, rad.
        x_air : ndarray, shape (8,)
            Current stability-axis state relative to the air (velocity less the wind, rates less
            the rotational gusts): the flow a floating surface trails. In still air the state.

        Returns
        -------
        list of float
            η·δ for elevator, aileron, rudder, rad.
        """
        out = [0.0, 0.0, 0.0]
        for i in range(3):
            mode = self._mode[i]
            pos = self.position_rad[i]
            lim = self._limit[i]
            if mode == "stuck":
                pos = self._hold[i]
            elif mode == "floating":
                target = floating_position_rad(
                    SURFACES[i], *(float(v) for v in x_air[:6]), self._floating
                )
                pos += (target - pos) * self._float_gain
                pos = max(-lim, min(lim, pos))
            else:
                c = lim * self._hardover_dir[i] if mode == "hardover" else float(cmd_rad[i])
                c = max(-lim, min(lim, c))
                step = (c - pos) * self._lag_gain[i]
                r = self._rate_step[i]
                pos += max(-r, min(r, step))
            self.position_rad[i] = pos
            out[i] = self.eta[i] * pos
        return out
