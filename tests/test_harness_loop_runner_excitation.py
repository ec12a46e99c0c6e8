"""Active excitation in the loop: off by default, bit for bit; on, it starts where the level says.

The GLR base is scenarios/fdi/glr/rudder-loss.yaml flown with no manoeuvre: an aileron loss at
10 s in light air is the slow passive case (docs/fdi.md "Active excitation").
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import raw_scenario

from ftcsim.harness.loop.runner import run_scenario
from ftcsim.harness.runtime.errors import InputError
from ftcsim.harness.scenario import parse_scenario
from ftcsim.harness.scenario.record import GLR_COLUMNS
from ftcsim.harness.setup import prepare

BASE = Path(__file__).resolve().parents[1] / "scenarios" / "fdi" / "glr" / "rudder-loss.yaml"
QUIET = raw_scenario(
    yaml.safe_load(BASE.read_text()),
    reference={"kind": "constant"},
    mismatch={"turbulence": {"severity": "light"}},
)
QUIET_AILERON = raw_scenario(
    QUIET,
    faults=[{"surface": "aileron", "kind": "loss", "eta": 0.0, "time_s": 10.0}],
    duration_s=16.0,
)


def _run(raw: dict):
    return run_scenario(parse_scenario(raw), progress=False)


def _record(res) -> dict[str, np.ndarray]:
    return res.recorder.columns()


def test_the_excitation_is_off_unless_asked_for():
    sc = parse_scenario(QUIET_AILERON)
    assert sc.diagnosis.excitation is None
    assert prepare(sc).new_exciter() is None
    on = parse_scenario(raw_scenario(QUIET_AILERON, diagnosis={"excitation": {}}))
    ex = on.diagnosis.excitation
    assert (ex.trigger_alarms_per_hour, ex.amplitude_rad, ex.width_s, ex.dwell_s) == (
        1000.0,
        0.02,
        1.0,
        5.0,
    )


def test_an_excitation_that_never_triggers_changes_nothing_bit_for_bit():
    """A fault-free flight: with a trigger no level reaches, the run is the run without it."""
    free = raw_scenario(QUIET, faults=[], duration_s=6.0)
    off = _run(free)
    silent = _run(raw_scenario(free, diagnosis={"excitation": {"trigger_alarms_per_hour": 0.02}}))
    assert not [e for e in silent.events if e["kind"] == "excitation"]
    assert off.events == silent.events
    a, b = _record(off), _record(silent)
    assert a.keys() == b.keys()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


@pytest.fixture(scope="module")
def on_and_off():
    off = _run(QUIET_AILERON)
    on = _run(raw_scenario(QUIET_AILERON, diagnosis={"excitation": {}}))
    return off, on


def test_the_doublet_starts_at_the_first_evaluation_below_the_trigger(on_and_off):
    off, on = on_and_off
    starts = [e for e in on.events if e["kind"] == "excitation"]
    assert starts, "no doublet"
    first = starts[0]
    cols_off, cols_on = _record(off), _record(on)
    t = cols_off["t_s"]
    level = np.column_stack([cols_off[c] for c in GLR_COLUMNS])
    level = np.where(np.isnan(level), np.inf, level)
    # the first sample at which an undeclared surface's level is at or below 1000 per hour
    k = int(np.flatnonzero(level.min(axis=1) <= 1000.0)[0])
    assert first["time_s"] == pytest.approx(t[k])
    assert first["surface"] == ("elevator", "aileron", "rudder")[int(np.argmin(level[k]))]
    assert first["alarm_rate_per_h"] == pytest.approx(level[k].min())
    assert first["alarm_rate_per_h"] <= 1000.0 and first["time_s"] > 10.0
    # until then the two runs are one, bit for bit; at it the command differs by the doublet
    for name in cols_off:
        np.testing.assert_array_equal(cols_on[name][:k], cols_off[name][:k], err_msg=name)
    j = ("elevator", "aileron", "rudder").index(first["surface"])
    cmd = f"{('de', 'da', 'dr')[j]}_cmd_rad"
    assert cols_on[cmd][k] - cols_off[cmd][k] == pytest.approx(0.02, abs=1e-12)
    # later doublets, at least the dwell apart, each where its level is at or below the trigger
    times = [e["time_s"] for e in starts]
    assert all(b - a >= 5.0 - 1e-9 for a, b in itertools.pairwise(times))
    lv_on = np.min([cols_on[c] for c in GLR_COLUMNS], axis=0)
    for e in starts:
        i = int(np.argmin(np.abs(cols_on["t_s"] - e["time_s"])))
        assert lv_on[i] <= 1000.0


def test_the_excitation_declares_the_quiet_aileron_loss_sooner(on_and_off):
    off, on = on_and_off

    def first_declared(res):
        d = [e for e in res.events if e["kind"] == "diagnosis_declared"]
        return d[0] if d else None

    # this seed (merged tree, 2026-12-20): passive nothing in 25 s; excited, the doublet at
    # 13.0 s and the loss declared at 14.5 s
    assert first_declared(off) is None  # the passive test: nothing in 6 s
    d = first_declared(on)
    assert d is not None and d["surface"] == "aileron" and d["fault"] == "loss"
    assert d["time_s"] < 15.5


def test_a_short_dwell_or_a_trigger_not_above_the_stated_rate_is_bad_input():
    raw = raw_scenario(QUIET_AILERON, diagnosis={"excitation": {"width_s": 2.0, "dwell_s": 3.0}})
    with pytest.raises(InputError, match=r"dwell_s = 3\.0"):
        parse_scenario(raw)
    raw = raw_scenario(QUIET_AILERON, diagnosis={"excitation": {"trigger_alarms_per_hour": 0.01}})
    with pytest.raises(InputError, match=r"trigger_alarms_per_hour = 0\.01"):
        parse_scenario(raw)
