"""The native plants (sdc: eq (11) itself; nonlinear: eq (9)): faults, engines, integration."""

from __future__ import annotations

import numpy as np
import pytest
from test_harness_plants_jsbsim import _jsbsim_after  # the same JSBSim flight

from ftcsim.aircraft import dc8
from ftcsim.aircraft.engines import trim_thrust_per_engine_lbf
from ftcsim.harness.plants.base import PlantError
from ftcsim.harness.plants.native import NativePlant
from ftcsim.harness.scenario.actuators import IDEAL_ACTUATORS
from ftcsim.harness.scenario.faults import (
    SURFACES,
    EngineOutFault,
    LossFault,
)

ACT = tuple(IDEAL_ACTUATORS[s] for s in SURFACES)


@pytest.fixture(scope="module")
def ac():
    return dc8.cruise()


@pytest.mark.parametrize("kind", ["nonlinear", "sdc"])
def test_native_engine_out_runs_down_and_matches_jsbsim(ac, kind):
    f = ac.exact_model().f if kind == "nonlinear" else ac.sdc_model().f
    p = NativePlant(kind, f, 1.0 / 120.0, aircraft=ac)
    p.initialize(ac.trim_state, np.zeros(3), ACT)
    p.inject_engine_fault(EngineOutFault(engine=1, time_s=0.0))
    # nothing at once: the thrust decays with the spool from the next step
    np.testing.assert_allclose(p.wrench, 0.0, atol=1e-9)
    p.step(np.zeros(3))
    p.step(np.zeros(3))
    e = p.engines
    d = 1.0 - (1.0 - p.dt_s / e.model.spool_time_constant_s) ** 2  # two Euler steps
    assert e.dead[0] == pytest.approx(d, rel=1e-12)
    x = p.x
    qbar = 0.5 * e.cond.rho_slugft3 * float(x[:3] @ x[:3])
    drag = e.model.windmill_drag_area_sqft * qbar  # the default: the model's estimate
    running = e.net_thrust_lbf(*x[:3])[1]  # a healthy engine's thrust at this speed
    assert running == pytest.approx(trim_thrust_per_engine_lbf(ac), rel=1e-4)
    # the symmetric pairs cancel: N = y1·d·(T + D), nose towards the dead engine
    st = ac.data.engines[0]
    assert p.wrench[5] == pytest.approx(st.y_ft * d * (running + drag), rel=1e-9)
    xdot = p.dynamics(x, np.zeros(3))
    # the same yaw acceleration as JSBSim's after the same two steps, up to the trim-thrust
    # difference (JSBSim's drag is at its own q̄ and gravity: 0.6 % less thrust)
    _, out = _jsbsim_after(EngineOutFault(engine=1, time_s=0.0), steps=2)
    assert out["rdot"] == pytest.approx(xdot[5], rel=5e-3)
    # re-initializing clears the fault
    p.initialize(ac.trim_state, np.zeros(3), ACT)
    assert not np.any(p.engines.dead) and not np.any(p.wrench)


def test_engine_number_out_of_range_is_a_plant_error(ac):
    p = NativePlant("nonlinear", ac.exact_model().f, 1.0 / 120.0, aircraft=ac)
    p.initialize(ac.trim_state, np.zeros(3), ACT)
    with pytest.raises(PlantError, match="engines 1 to 4"):
        p.inject_engine_fault(EngineOutFault(engine=5, time_s=0.0))
    bare = NativePlant("nonlinear", ac.exact_model().f, 1.0 / 120.0)
    bare.initialize(ac.trim_state, np.zeros(3), ACT)
    with pytest.raises(PlantError, match="without engines"):
        bare.inject_engine_fault(EngineOutFault(engine=1, time_s=0.0))


@pytest.mark.parametrize("plant_name", ["sdc", "nonlinear"])
def test_rudder_with_eta_zero_has_no_effect_on_plant(ac, plant_name):
    f = ac.sdc_model("consistent").f if plant_name == "sdc" else ac.exact_model().f
    acts = tuple(IDEAL_ACTUATORS[s] for s in SURFACES)
    x0 = ac.trim_state + np.array([2.0, 3.0, 1.0, 0.01, 0.0, 0.01, 0.0, 0.03])
    finals = []
    for dr in (0.3, -0.3, 0.0):
        plant = NativePlant(plant_name, f, 1 / 120)
        plant.initialize(x0, np.zeros(3), acts)
        plant.inject_fault(LossFault(surface="rudder", time_s=0.0, eta=0.0))
        for _ in range(240):
            plant.step(np.array([0.001, -0.002, dr]))
        finals.append(plant.x)
        assert abs(plant.surfaces_rad[2] - dr) < 1e-12  # the surface moved all the same
    assert np.array_equal(finals[0], finals[1]) and np.array_equal(finals[0], finals[2])
    # while with a healthy rudder the command matters
    plant = NativePlant(plant_name, f, 1 / 120)
    plant.initialize(x0, np.zeros(3), acts)
    for _ in range(240):
        plant.step(np.array([0.001, -0.002, 0.3]))
    assert abs(plant.x[5] - finals[2][5]) > 1e-3


def test_a_floating_surface_trails_the_flow_relative_to_the_air_not_the_ground(ac):
    """In a steady crosswind the trimmed aircraft flies with no sideslip relative to the air.

    Its ground-relative side velocity is the wind's (50 ft/s, β_ground ≈ 3.5°): a free rudder
    that trailed it would float to k·β_ground ≈ 0.03 rad. It trails the air-relative flow, as
    the aerodynamics see it, and stays where that flow puts it (β_air = 0: at zero).
    """
    from ftcsim.aircraft.surfaces import floating_position_rad
    from ftcsim.harness.plants.air import native_air
    from ftcsim.harness.scenario.air import Air, WindSection
    from ftcsim.harness.scenario.faults import FloatingFault

    dt = 1.0 / 120.0
    air, F = native_air(Air(wind=WindSection(east_fps=50.0)), ac, ac.altitude_ft, ac.U0_fps, dt)
    p = NativePlant("nonlinear", ac.exact_model().f, dt, aircraft=ac, air=air, gust_matrix=F)
    p.initialize(ac.trim_state, np.zeros(3), ACT)
    assert p._x[1] == pytest.approx(50.0)  # the integrated (ground-relative) side velocity
    p.inject_fault(FloatingFault(surface="rudder", time_s=0.0))
    for _ in range(120):
        p.step(np.zeros(3))
    x_air = p.x
    expected = floating_position_rad("rudder", *x_air[:6])
    assert abs(expected) < 1e-3  # the air-relative flow has (almost) no sideslip
    assert p.surfaces_rad[2] == pytest.approx(expected, abs=2e-3)
