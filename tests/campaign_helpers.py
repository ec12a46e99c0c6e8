"""Small campaign files for the campaign tests: short runs on the SDC plant."""

from __future__ import annotations

import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]

BASE = {
    "name": "short-rudder-loss",
    "plant": {"type": "sdc"},
    "controller": {"Q_outputs": [1.0e-4, 10.0, 10.0, 100.0]},
    "accommodation": {"strategy": "npa", "t_fdi_s": 0.5, "t_e_s": 0.5},
    "faults": [{"surface": "rudder", "kind": "loss", "eta": 0.0, "time_s": 1.0}],
    "initial": {"V_fps": 5.0, "P_radps": 0.02, "phi_rad": 0.05},
    "duration_s": 4.0,
    "output": {"figure": False, "steady_window_s": 1.0},
}


def write_campaign(folder: Path, **overrides) -> Path:
    """Write the base scenario and a campaign over it into ``folder``; return the campaign file."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "base.yaml").write_text(yaml.safe_dump(BASE, sort_keys=False))
    campaign = {
        "name": "short",
        "scenario": "base.yaml",
        "compare": ["none", "npa"],
        "sampling": {"method": "lhs", "n": 4, "seed": 11},
        "vary": [
            {"path": "faults[0].eta", "dist": "uniform", "low": 0.0, "high": 0.6},
            {"path": "initial.phi_rad", "dist": "grid", "values": [0.02, 0.2]},
        ],
        "report": {"worst": 2, "bins": 3},
    }
    campaign.update(overrides)
    path = folder / "campaign.yaml"
    path.write_text(yaml.safe_dump(campaign, sort_keys=False))
    return path


def cli(*args: str) -> list[str]:
    """The command line of ``python -m ftcsim`` run from the repository root."""
    return [sys.executable, "-m", "ftcsim", *args]


class InlinePool:
    """A pool that flies each task at once in this process (so a monkeypatch reaches the runs).

    ``batch_budget_s`` and ``sizes`` make it hand a campaign batches as a Dask cluster does
    (by default one run a task, as local processes); ``tasks`` counts the runs of each task,
    ``priorities`` has the priority each was submitted with.
    """

    description, workers = "this process", 1

    def __init__(self, batch_budget_s: float = 0.0, sizes: list[int] | None = None):
        self.batch_budget_s, self._sizes = batch_budget_s, sizes
        self.tasks, self.priorities = [], []

    def batch_sizes(self, n: int) -> list[int]:
        assert self._sizes is None or sum(self._sizes) == n
        return [1] * n if self._sizes is None else self._sizes

    def submit(self, fn, *args, key=None, priority=0):
        import concurrent.futures as cf

        self.tasks.append(len(args[0]))  # run_records(tasks, budget_s)
        self.priorities.append(priority)
        fut = cf.Future()
        fut.set_result(fn(*args))
        return fut

    def as_completed(self, futures):
        return iter(list(futures))

    def map(self, fn, iterable):
        return [fn(x) for x in iterable]

    def close(self, cancel=False):
        pass
