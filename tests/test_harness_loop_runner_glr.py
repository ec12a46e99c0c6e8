"""The runner with the GLR residual test (``diagnosis.kind: glr``): kinds, false alarms, truth.

Each fault kind the test claims is declared on the exact plant with noisy sensors (the
hard-over with the stop on its side); a fault-free flight in the design air raises no alarm at
the stated rate, and the alarms it would raise at any rate stay within the union bound (a
Poisson test at 99.9 %); the diagnoser is handed the measurements only, with sensors on.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.stats
from conftest import raw_scenario, scenario

from ftcsim.aircraft import dc8
from ftcsim.controllers.residual import GLRDiagnoser
from ftcsim.harness.loop.runner import run_scenario
from ftcsim.harness.plants.native import NativePlant
from ftcsim.harness.scenario import parse_scenario
from ftcsim.harness.setup import build as setup_build

AC = dc8.cruise(None)
MODEL = AC.sdc_model("consistent")

_SIGMA = {"U_fps": 0.5, "V_fps": 0.82, "W_fps": 0.82, "P_radps": 0.001, "Q_radps": 0.001,
          "R_radps": 0.001, "theta_rad": 0.001, "phi_rad": 0.001}  # fmt: skip
_NOISE = {"P_radps": {"noise_sigma": 0.001}, "Q_radps": {"noise_sigma": 0.001},
          "R_radps": {"noise_sigma": 0.001}, "beta_rad": {"noise_sigma": 0.001},
          "dalpha_rad": {"noise_sigma": 0.001}, "phi_rad": {"noise_sigma": 0.001},
          "theta_rad": {"noise_sigma": 0.001}, "airspeed_fps": {"noise_sigma": 0.5}}  # fmt: skip

#: 7 s of the exact plant with the fdi sensors' noise, a fault at 3 s, a yaw doublet from 3.5 s.
GLR_SHORT = {
    "name": "glr-short",
    "plant": {"type": "nonlinear"},
    "controller": {"Q_outputs": [1.0e-4, 10.0, 10.0, 100.0], "backend": "compiled"},
    "accommodation": {"strategy": "npa", "t_e_s": 0.5},
    "diagnosis": {"kind": "glr", "false_alarms_per_hour": 0.01, "measurement_sigma": _SIGMA},
    "faults": [{"surface": "rudder", "kind": "loss", "eta": 0.0, "time_s": 3.0}],
    "initial": {"dU_fps": 5.0, "V_fps": 5.0, "W_fps": 5.0, "P_radps": 0.02, "phi_rad": 0.05},
    "reference": {"kind": "doublet", "output": "R_radps", "amplitude": 0.02, "time_s": 3.5,
                  "width_s": 2.0},
    "duration_s": 7.0,
    "mismatch": {"sensors": _NOISE, "seed": 1},
    "output": {"steady_window_s": 2.0, "figure": False},
}  # fmt: skip
#: The same in the design air (moderate turbulence, the filter designed for it).
GLR_AIR = raw_scenario(
    GLR_SHORT,
    diagnosis={"design_turbulence": {"severity": "moderate"}},
    mismatch={"turbulence": {"severity": "moderate"}},
)


#: The robust configuration: the diagnoser's stated model uncertainty (docs/fdi.md), never the
#: plant's mismatch: ±30 % lateral, ±35 % longitudinal, ±15 % control derivatives in the
#: threshold, bias states for the trim's constant force and moment.
ROBUST = {
    "model_uncertainty": {"lateral": 0.3, "longitudinal": 0.35, "control": 0.15},
    "bias_sigma": {"U_fps2": 0.5, "W_fps2": 5.0, "Q_radps2": 0.2},
    "bias_tau_s": 600.0,
}
LATERAL = ("CY_beta", "Cl_beta", "Cl_p", "Cl_r", "Cn_beta", "Cn_p", "Cn_r")


def _declared(res):
    return [e for e in res.events if e["kind"] == "diagnosis_declared"]


@pytest.mark.parametrize(
    ("fault", "kind", "check"),
    [
        ({"surface": "rudder", "kind": "loss", "eta": 0.0}, "loss", lambda e: e["eta"] < 0.1),
        ({"surface": "aileron", "kind": "loss", "eta": 0.5}, "loss",
         lambda e: abs(e["eta"] - 0.5) < 0.2),
        ({"surface": "rudder", "kind": "stuck", "position_rad": 0.05}, "stuck",
         lambda e: abs(e["position_rad"] - 0.05) < 0.005),
        ({"surface": "elevator", "kind": "hardover", "direction": 1}, "hardover",
         lambda e: e["position_rad"] > 0.3),
        ({"surface": "rudder", "kind": "hardover", "direction": -1}, "hardover",
         lambda e: e["position_rad"] < -0.3),
    ],
)  # fmt: skip
def test_each_fault_kind_is_declared_first_time_on_its_surface(fault, kind, check):
    # still air: the plant's free surface trails the ground-relative flow (docs/fdi.md)
    sc = scenario(GLR_SHORT, faults=[{**fault, "time_s": 3.0}])
    res = run_scenario(sc, progress=False)
    decl = _declared(res)
    assert decl, "nothing declared"
    first = decl[0]
    assert (first["surface"], first["fault"]) == (fault["surface"], kind)
    assert 3.0 < first["time_s"] <= 4.5  # within 1.5 s of the fault
    assert check(first)


def test_a_floating_rudder_is_declared_floating():
    """Still air (the plant's free surface trails the ground-relative flow, docs/fdi.md).

    Until its trail is significant a free rudder acts as a lost one: it may first be declared a
    loss, then floating (a loss is re-declared when another kind fits), within 2 s.
    """
    sc = scenario(GLR_SHORT, faults=[{"surface": "rudder", "kind": "floating", "time_s": 3.0}])
    res = run_scenario(sc, progress=False)
    decl = _declared(res)
    assert all(e["surface"] == "rudder" for e in decl)
    floating = [e for e in decl if e["fault"] == "floating"]
    assert floating and floating[0]["time_s"] <= 5.0 and floating[0]["eta"] == 0.0
    assert decl[-1]["fault"] == "floating"  # final: a surface that no longer obeys
    law = [e for e in res.events if e["kind"] == "diagnosis"]
    assert law  # the law was handed the floating surface's model


def test_a_fault_free_flight_in_the_design_air_raises_no_alarm_and_keeps_the_bound():
    """No alarm at 0.01 per hour; the alarms at any stated rate stay within the union bound.

    The recorded alarm level (the smallest stated rate at which a test would have fired, set at
    each evaluation, every 0.25 s = 15 samples) gives, from one flight, the alarms at every
    rate: the evaluations below a rate λ may not exceed the 99.9 % Poisson quantile of
    λ × the flight time (the union bound's mean number of exceeding comparisons).
    """
    levels = []
    flown_h = 0.0
    for seed in (1, 2):
        sc = scenario(GLR_AIR, faults=[], mismatch={"seed": seed}, duration_s=15.0)
        res = run_scenario(sc, progress=False)
        assert res.status == "ok" and not _declared(res)
        cols = res.recorder.columns()
        t = cols["t_s"]
        level = np.min([cols[f"alarm_rate_{s}_per_h"] for s in ("de", "da", "dr")], axis=0)
        at_evaluations = level[15::15]  # the level is set every 15th sample
        levels.append(at_evaluations[t[15::15] >= sc.diagnosis.warmup_s])
        flown_h += (sc.duration_s - sc.diagnosis.warmup_s) / 3600.0
    level = np.concatenate(levels)
    for rate in (360.0, 3600.0, 36000.0):
        alarms = int(np.sum(level < rate))
        bound = scipy.stats.poisson.ppf(0.999, rate * flown_h)
        assert alarms <= bound, (rate, alarms, bound)


def test_the_test_counts_its_degrees_of_freedom_and_uses_their_thresholds(monkeypatch):
    diagnosers = []
    init = GLRDiagnoser.__init__

    def keep(self, *args):
        diagnosers.append(self)
        init(self, *args)

    monkeypatch.setattr(GLRDiagnoser, "__init__", keep)
    res = run_scenario(scenario(GLR_SHORT, duration_s=4.0), progress=False)
    assert res.status == "ok"
    d = diagnosers[0]
    n_tests = 3600.0 / 0.25 * 8 * 5 * 3  # evaluations × onsets × hypotheses × surfaces
    assert d.n_tests_per_hour == pytest.approx(n_tests)
    for r in (1, 2):
        assert scipy.stats.chi2.sf(d.thresholds[r], r) == pytest.approx(0.01 / n_tests)
    # the loss hypothesis has one parameter, the others two: the ranks the test used
    assert set(d.dof.tolist()) <= {1, 2} and d.dof.max() == 2


class SealedPlant(NativePlant):
    """A native plant whose fault state and surface truth raise when anyone reads them."""

    def sample(self) -> list[float]:
        return self._x.tolist() + list(self._layer.position_rad)

    @property
    def surfaces_rad(self) -> np.ndarray:
        raise AssertionError("the runner read the plant's surface positions")

    @property
    def effectiveness(self) -> np.ndarray:
        raise AssertionError("the runner read the plant's fault state")


def test_the_glr_diagnoser_sees_the_sensors_only_and_its_own_declaration(monkeypatch):
    seen = []
    step = GLRDiagnoser.step

    def spy(self, t_s, x_meas, u_applied):
        seen.append(np.array(x_meas))
        return step(self, t_s, x_meas, u_applied)

    monkeypatch.setattr(GLRDiagnoser, "step", spy)
    built = []
    real = setup_build.glr_config

    def spy_config(*args, **kwargs):
        built.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(setup_build, "glr_config", spy_config)
    raw = raw_scenario(GLR_SHORT, plant={"type": "sdc"})
    sc = parse_scenario(raw)
    plant = SealedPlant("sdc", MODEL.f, sc.plant.dt_s)
    res = run_scenario(sc, progress=False, plant=plant)  # raises had it read the plant's truth
    assert res.status == "ok"
    cols = res.recorder.columns()
    meas = np.column_stack([cols[f"meas_{s}"] for s in dc8.STATE_NAMES])
    truth = res.recorder.x
    assert len(seen) == res.recorder.n
    np.testing.assert_array_equal(np.array(seen), meas)  # the sensors' state, nothing else
    assert not np.allclose(meas, truth)  # the sensors are on: it is not the truth
    # built from its own section, the actuators and the nominal aircraft, never the mismatch
    args = built[-1]
    assert args[0] is sc.diagnosis and all(not hasattr(a, "mismatch") for a in args)
    assert args[2].derivatives == AC.derivatives
    decl = _declared(res)
    assert decl and (decl[0]["surface"], decl[0]["fault"]) == ("rudder", "loss")


def test_a_sensor_delay_that_is_not_whole_periods_is_named(tmp_path):
    from ftcsim.harness.runtime.errors import InputError

    sc = scenario(GLR_SHORT, diagnosis={"delay_s": 0.01})
    with pytest.raises(InputError, match=r"diagnosis\.delay_s: 0\.01"):
        setup_build.check(sc)
    assert math.isclose(1.0 / 60.0 * 3, 0.05)


def test_a_fault_free_flight_with_the_lateral_derivatives_x07_raises_no_alarm_when_robust():
    """Exact plant, lateral derivatives ×0.7, moderate air, noisy sensors, no fault, 8 s.

    The plain test declares a fault within 3 s (docs/fdi.md's table: 2.5 s, seed 1); with the
    stated ±30 % lateral uncertainty in its threshold nothing is declared, and no comparison
    comes near firing at the stated rate.
    """
    mm = {"derivatives": {k: {"scale": 0.7} for k in LATERAL}}
    plain = run_scenario(scenario(GLR_AIR, faults=[], mismatch=mm, duration_s=8.0), progress=False)
    assert _declared(plain)  # the mismatch reads as a fault to the plain test
    sc = scenario(GLR_AIR, faults=[], mismatch=mm, duration_s=8.0, diagnosis=ROBUST)
    res = run_scenario(sc, progress=False)
    assert res.status == "ok" and not _declared(res)
    cols = res.recorder.columns()
    level = np.min([cols[f"alarm_rate_{s}_per_h"] for s in ("de", "da", "dr")], axis=0)
    assert level[cols["t_s"] >= sc.diagnosis.warmup_s].min() > 1.0  # per hour: far from 0.01


def test_a_floating_rudder_in_moderate_air_is_declared_on_its_surface_only_when_robust():
    """The plant's free rudder trails the air-relative flow, as the diagnoser's model does.

    Moderate air, the robust configuration: the rudder is declared within 1.5 s of the fault
    and no other surface is declared. Its kind is a loss: a free rudder's trail is, to first
    order, a change of N_v and N_r smaller than the stated ±30 % (controllers/residual.py,
    section 4), so the robust classification does not claim it (still air, plain: floating,
    the test above).
    """
    sc = scenario(
        GLR_AIR,
        faults=[{"surface": "rudder", "kind": "floating", "time_s": 3.0}],
        diagnosis=ROBUST,
    )
    res = run_scenario(sc, progress=False)
    decl = _declared(res)
    assert decl and all(e["surface"] == "rudder" for e in decl)
    assert 3.0 < decl[0]["time_s"] <= 4.5 and decl[0]["eta"] < 0.1
    assert decl[0]["fault"] == "loss"  # the floating gain is within what the errors imitate


@pytest.mark.parametrize(
    ("diagnosis", "field"),
    [
        ({"model_uncertainty": {"lateral": 1.5}}, "diagnosis.model_uncertainty.lateral"),
        ({"model_uncertainty": {"yaw": 0.3}}, "diagnosis.model_uncertainty.yaw"),
        ({"bias_sigma": {"W_fps": 5.0}}, "diagnosis.bias_sigma.W_fps"),  # a state, not a rate
        ({"bias_sigma": {"Q_radps2": -0.1}}, "diagnosis.bias_sigma.Q_radps2"),
    ],
)
def test_bad_model_uncertainty_is_one_line_naming_the_field_exit_2(
    tmp_path, capsys, diagnosis, field
):
    import yaml

    from ftcsim.harness.cli.main import main

    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw_scenario(GLR_SHORT, diagnosis=diagnosis)))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and field in err, err
    assert not (tmp_path / "out").exists()


def test_in_severe_air_the_filter_designed_for_it_leaves_white_innovations(monkeypatch):
    """150 s of fault-free severe air on the SDC plant (the filter's own model), seed 7.

    Each whitened innovation channel has unit variance (the two-sided 99.9 % χ² interval of
    its N samples, Bonferroni over the 8 channels) and no autocorrelation over lags 1–10 (the
    Ljung–Box statistic below its χ²₁₀ 99.9 % point, Bonferroni likewise). With the turbulence
    held at its step's end on the plant, the gusts held at ξ̂ over the period in the filter's
    prediction and the path axes taken as the model's (the code before), the pitch- and
    yaw-rate channels' statistics were 171 and 122 against 35 and the pitch rate's variance
    1.063 against 1.059; now 4.2 and 7.5, 1.003 (docs/fdi.md, "Why severe air raised false
    alarms").
    """
    got: list[np.ndarray] = []
    step = GLRDiagnoser.step

    def keep(self, t_s, x_meas, u_applied):
        out = step(self, t_s, x_meas, u_applied)
        if t_s > 5.0:  # after the filter's start-up transient
            got.append(self.innovation.copy())
        return out

    monkeypatch.setattr(GLRDiagnoser, "step", keep)
    sc = scenario(
        GLR_AIR,
        plant={"type": "sdc"},
        faults=[],
        reference={"kind": "constant"},
        duration_s=150.0,
        mismatch={"turbulence": {"severity": "severe"}, "seed": 7},
        diagnosis={"design_turbulence": {"severity": "severe"}},
    )
    res = run_scenario(sc, progress=False)
    assert res.status == "ok" and not _declared(res)
    E = np.array(got)
    N, lags = E.shape[0], np.arange(1, 11)
    alpha = 0.001 / E.shape[1]
    lo, hi = scipy.stats.chi2.ppf([alpha / 2, 1 - alpha / 2], N) / N
    for c in range(E.shape[1]):
        e = E[:, c]
        assert lo < float(e @ e) / N < hi, (c, float(e @ e) / N)
        e = e - e.mean()
        r = np.array([e[:-k] @ e[k:] for k in lags]) / (e @ e)
        ljung_box = N * (N + 2) * float(np.sum(r**2 / (N - lags)))
        assert ljung_box < scipy.stats.chi2.isf(alpha, lags.size), (c, ljung_box)
