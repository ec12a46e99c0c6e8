"""The controller's active excitation: its doublet, its trigger, and nothing when it is off."""

from __future__ import annotations

import numpy as np
import pytest

from ftcsim.controllers.excitation import ActiveExcitation, ExcitationConfig

CFG = ExcitationConfig(trigger_alarms_per_hour=1000.0, amplitude_rad=0.02, width_s=1.0, dwell_s=5.0)
QUIET = np.array([1e6, 1e6, 1e6])


def _fly(levels: dict[float, np.ndarray], t_end: float = 12.0, declared=frozenset()):
    """Commands at 10 Hz; the level changes at the times given and holds."""
    ex = ActiveExcitation(CFG, 3)
    level = QUIET
    out = []
    for k in range(round(t_end * 10) + 1):
        t = k / 10.0
        for t_change, lv in levels.items():
            if abs(t - t_change) < 1e-9:
                level = lv
        out.append(ex.command(t, level, declared))
    return ex, np.array(out)


def test_no_doublet_while_every_level_is_above_the_trigger():
    ex, u = _fly({2.0: np.array([1001.0, 5000.0, np.inf])})
    assert ex.doublets == [] and not u.any()


def test_a_doublet_on_the_surface_whose_level_crossed_the_trigger():
    ex, u = _fly({2.0: np.array([800.0, 50.0, np.inf]), 2.5: QUIET})
    assert len(ex.doublets) == 1
    d = ex.doublets[0]
    assert (d.time_s, d.surface, d.alarm_rate_per_hour) == (2.0, 1, 50.0)  # the lowest level
    t = np.arange(len(u)) / 10.0
    on = (t >= 2.0 - 1e-9) & (t < 3.0 - 1e-9)
    back = (t >= 3.0 - 1e-9) & (t < 4.0 - 1e-9)
    np.testing.assert_array_equal(u[on, 1], 0.02)
    np.testing.assert_array_equal(u[back, 1], -0.02)
    assert not u[~(on | back)].any() and not u[:, [0, 2]].any()
    assert u[:, 1].sum() == pytest.approx(0.0, abs=1e-12)  # zero mean


def test_the_dwell_holds_the_next_doublet_and_declared_surfaces_are_left_alone():
    ex, _ = _fly({2.0: np.array([1e6, 10.0, 1e6])}, t_end=20.0)
    assert [d.time_s for d in ex.doublets] == [2.0, 7.0, 12.0, 17.0]
    ex, u = _fly({2.0: np.array([1e6, 10.0, 1e6])}, declared=frozenset({1}))
    assert ex.doublets == [] and not u.any()
    ex, _ = _fly({2.0: np.array([np.nan, 10.0, 1e6])}, declared=frozenset({1}))
    assert ex.doublets == []  # NaN is no level


@pytest.mark.parametrize(
    ("field", "value"),
    [("amplitude_rad", 0.0), ("width_s", -1.0), ("trigger_alarms_per_hour", np.inf)],
)
def test_a_bad_config_names_its_field(field, value):
    kw = {**CFG.__dict__, field: value}
    with pytest.raises(ValueError, match=rf"ExcitationConfig\.{field}"):
        ExcitationConfig(**kw)
    with pytest.raises(ValueError, match=r"ExcitationConfig\.dwell_s"):
        ExcitationConfig(**{**CFG.__dict__, "dwell_s": 1.5})
