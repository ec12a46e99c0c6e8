"""The GLR run's ROC read from its alarm level (``metrics.json`` ``roc``), against real runs.

A run at the stated rate λ0 records, at each evaluation, the smallest rate at which a test would
have fired; ``roc.rates`` reads from it when a run set for another rate λ ≥ λ0 would first have
raised an alarm. Here that reading is checked against runs actually set for λ: their first alarm
is at the predicted time, and their first declaration follows it by at least the isolation.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import raw_scenario, whole

from ftcsim.controllers.residual import GLRDiagnoser
from ftcsim.harness.evaluate.diagnosis import roc_metrics
from ftcsim.harness.evaluate.metrics import compute_metrics
from ftcsim.harness.evaluate.results import ROC_RATES_PER_H, metric_paths, roc_rate_key
from ftcsim.harness.loop.runner import run_scenario
from ftcsim.harness.scenario import parse_scenario
from ftcsim.harness.scenario.record import GLR_COLUMNS

BASE = Path(__file__).resolve().parents[1] / "scenarios" / "fdi" / "glr" / "rudder-loss.yaml"
#: The slow passive case: an aileron loss at 10 s in light air with no manoeuvre (19 s).
QUIET_AILERON = raw_scenario(
    yaml.safe_load(BASE.read_text()),
    faults=[{"surface": "aileron", "kind": "loss", "eta": 0.0, "time_s": 10.0}],
    reference={"kind": "constant"},
    duration_s=19.0,
    mismatch={"turbulence": {"severity": "light"}},
)


def _fly(raw: dict):
    """A run, and its GLR diagnoser (kept by a wrapped constructor)."""
    kept: list[GLRDiagnoser] = []
    init = GLRDiagnoser.__init__

    def keep(self, *args):
        kept.append(self)
        init(self, *args)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(GLRDiagnoser, "__init__", keep)
        res = run_scenario(parse_scenario(raw), progress=False)
    return res, kept[0]


@pytest.fixture(scope="module")
def quiet_run():
    return _fly(QUIET_AILERON)


def test_the_roc_of_one_run_is_what_runs_at_other_rates_do(quiet_run):
    res, diag = quiet_run
    roc = compute_metrics(res)["roc"]
    assert roc["stated_per_h"] == 0.01 and roc["fault_s"] == 10.0
    assert diag.alarms == [] and roc["own_alarm_s"] is None  # the slow case: none at 0.01/h
    assert roc["rates"]["at_0p001_per_h"] is None  # below the run's own rate: not read
    # the two rates whose first alarms differ (measured: 18.0 s and 13.0 s)
    for rate in (0.1, 1000.0):
        predicted = roc["rates"][roc_rate_key(rate)]
        assert predicted["first_alarm_s"] is not None
        raw = raw_scenario(QUIET_AILERON, diagnosis={"false_alarms_per_hour": rate})
        other, d = _fly(raw)
        assert d.alarms, rate
        assert d.alarms[0] == pytest.approx(predicted["first_alarm_s"], abs=1e-9), rate
        assert predicted["delay_s"] == pytest.approx(predicted["first_alarm_s"] - 10.0)
        assert not predicted["false_alarm"] and predicted["alarm_surface"] == "aileron"
        decl = [e for e in other.events if e["kind"] == "diagnosis_declared"]
        assert decl and decl[0]["surface"] == "aileron"
        # a declaration follows an alarm by the isolation (0.5 s), if the isolation confirms it
        assert decl[0]["time_s"] >= d.alarms[0] + 0.5 - 1e-9
        if rate == 0.1:  # measured: confirmed, declared at 18.5 s
            assert decl[0]["time_s"] == pytest.approx(d.alarms[0] + 0.5)
    assert (
        roc["rates"]["at_0p1_per_h"]["first_alarm_s"]
        > roc["rates"]["at_1000_per_h"]["first_alarm_s"]
    )


def test_exceedances_count_each_evaluation_once():
    """A fault-free flight in moderate air (seed 2: two evaluations below 1000 per hour)."""
    raw = raw_scenario(QUIET_AILERON, faults=[], duration_s=8.0)
    raw = raw_scenario(raw, mismatch={"turbulence": {"severity": "moderate"}, "seed": 2})
    res, _ = _fly(raw)
    roc = compute_metrics(res)["roc"]
    cols = res.recorder.columns()
    # the evaluations: every 15th sample (0.25 s at 60 Hz), the level held in between
    level = np.min([cols[c] for c in GLR_COLUMNS], axis=0)[15::15]
    for rate in (100.0, 1000.0):
        assert roc["rates"][roc_rate_key(rate)]["exceedances"] == int(np.sum(level < rate))
    assert roc["rates"]["at_1000_per_h"]["exceedances"] > 0
    assert roc["rates"]["at_1000_per_h"]["false_alarm"]


def _cols(levels: dict[int, float], n: int = 40, stride: int = 2) -> dict[str, np.ndarray]:
    """A record of n samples at 1 s whose level is ``levels[k]`` from evaluation k on."""
    level = np.full(n, np.inf)
    for k, v in levels.items():
        level[k : k + stride] = v
    cols = {"t_s": np.arange(n, dtype=float)}
    for j, c in enumerate(GLR_COLUMNS):  # the elevator's level, the others never lower
        cols[c] = level if j == 0 else np.full(n, 1e9)
    return cols


def test_false_alarms_delays_and_exposure_are_read_from_the_level():
    faults = (parse_scenario(QUIET_AILERON).surface_faults()[0],)
    events = [{"kind": "fault_injected", "surface": "aileron", "time_s": 20.0}]
    # 50/h at 6 s (before the fault), 0.5/h at 24 s (after it)
    roc = roc_metrics(_cols({6: 50.0, 24: 0.5}), events, faults, 0.01, 1.0, 2)
    low, high = roc.rates[roc_rate_key(1.0)], roc.rates[roc_rate_key(100.0)]
    assert low.first_alarm_s == 24.0 and low.delay_s == 4.0 and not low.false_alarm
    assert low.at_risk_s == 19.0 and low.exceedances == 0
    assert high.first_alarm_s == 6.0 and high.false_alarm and high.delay_s is None
    assert high.at_risk_s == 5.0 and high.exceedances == 1  # one evaluation, held 2 samples
    assert high.alarm_surface == "elevator"
    assert roc.rates[roc_rate_key(0.1)].first_alarm_s is None
    # fault-free: every alarm is false
    free = roc_metrics(_cols({24: 0.5}), [], faults, 0.01, 1.0, 2)
    assert free.fault_s is None and free.rates[roc_rate_key(1.0)].false_alarm


def test_metric_paths_list_the_roc_of_a_glr_run_only():
    paths = metric_paths(parse_scenario(QUIET_AILERON)).leaves
    for rate in ROC_RATES_PER_H:
        assert f"roc.rates.{roc_rate_key(rate)}.delay_s" in paths
    assert "roc.own_alarm_s" in paths
    est = raw_scenario(QUIET_AILERON, diagnosis=whole({"kind": "assumed"}))
    assert not any(p.startswith("roc") for p in metric_paths(parse_scenario(est)).leaves)
