"""Running a campaign: every missing run on a pool, each record stored as it arrives.

A run is a pure function of its task (the scenario mapping with the sample's values, plant and
strategy written in): :func:`run_record` validates it, flies it and returns its record. The record
never depends on where or when it ran (no wall times, no host names), so local processes, a
LocalCluster and a remote cluster give identical records, whatever the worker count. A run that
raises is a record too (status ``error`` with the exception); one that diverges carries the runner's
status and reason.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ftcsim.harness.campaign.pools import PoolHandle
from ftcsim.harness.campaign.spec import (
    LoadedCampaign,
    RunSpec,
    law_settings,
    scenario_name,
    scenario_raw_for,
)
from ftcsim.harness.campaign.store import CampaignStore
from ftcsim.harness.runtime.interrupts import Interrupted
from ftcsim.harness.runtime.project import code_version  # recorded in the manifest

__all__ = [
    "run_record",
    "run_records",
    "task_for",
    "verdict_of",
    "manifest_of",
    "run_campaign",
    "CampaignOutcome",
    "CampaignInterruptedError",
]


def verdict_of(status: str, reason: str, metrics: dict) -> tuple[str, list[str]]:
    """The run's verdict and its reasons.

    The run's own ``verdict`` and ``reasons`` (metrics.json) when it reports them; otherwise the
    only criterion a run states: it passes when it finished inside its envelope (status ``ok``).
    """
    if isinstance(metrics.get("verdict"), str):
        reasons = metrics.get("reasons") or []
        return metrics["verdict"], [str(r) for r in reasons]
    return ("pass", []) if status == "ok" else ("fail", [reason or status])


def task_for(lc: LoadedCampaign, spec: RunSpec) -> dict:
    """The picklable description of one run that a worker needs (and nothing of the host)."""
    raw = scenario_raw_for(
        lc.base_raw,
        scenario_name(lc.campaign.name, spec.id),
        spec.sample.values,
        spec.plant,
        spec.strategy,
        law_settings(lc.campaign, spec.law),
    )
    task = {
        "id": spec.id,
        "sample": spec.sample.index,
        "plant": spec.plant,
        "strategy": spec.strategy,
        "values": [list(pv) for pv in spec.sample.values],
        "scenario": raw,
        "base_dir": str(lc.base_dir),
    }
    if spec.law:  # a law arm's label (the base law's records have none: as before laws:)
        task["law"] = spec.law
    return task


def run_record(task: dict) -> dict:
    """Fly one run and return its record (top-level: it runs in worker processes).

    Parameters
    ----------
    task : dict
        From :func:`task_for`.

    Returns
    -------
    dict
        ``id``, ``sample``, ``plant``, ``strategy``, (a law arm's) ``law``, ``values`` (path ->
        value), ``status``,
        ``reason``, ``verdict``, ``reasons`` and ``metrics`` (as metrics.json).
    """
    return fly(task)[0]


def run_records(tasks: list[dict], budget_s: float) -> list[dict]:
    """Fly ``tasks`` in order until ``budget_s`` of wall time is spent (top-level: in workers).

    A campaign's task: it returns the records of the runs it flew, at least one, and the caller
    submits the rest again. Batches pay off where a task's round trip is not small beside a run
    (a Dask cluster's); a local pool hands one run a task (budget 0). An interrupted batch loses
    at most about ``budget_s`` of finished runs.
    """
    t0 = time.perf_counter()
    records = []
    for task in tasks:
        records.append(run_record(task))
        if time.perf_counter() - t0 >= budget_s:
            break
    return records


def fly(task: dict) -> tuple[dict, Any]:
    """Fly one run: its record, and its run result (None if it raised)."""
    from ftcsim.harness.evaluate.metrics import compute_metrics
    from ftcsim.harness.loop.runner import run_scenario
    from ftcsim.harness.scenario import parse_scenario

    result = None
    try:
        sc = parse_scenario(task["scenario"], base_dir=task["base_dir"])
        result = run_scenario(sc, progress=False)
        metrics = compute_metrics(result)
        status, reason = result.status, result.reason
    except Exception as exc:  # a run that raises is a record with its reason, not a lost run
        metrics, status, reason = {}, "error", f"{type(exc).__name__}: {exc}"
    verdict, reasons = verdict_of(status, reason, metrics)
    record = {
        "id": task["id"],
        "sample": task["sample"],
        "plant": task["plant"],
        "strategy": task["strategy"],
        **({"law": task["law"]} if task.get("law") else {}),
        "values": {path: value for path, value in task["values"]},
        "status": status,
        "reason": reason,
        "verdict": verdict,
        "reasons": reasons,
        "metrics": metrics,
    }
    return record, result


def manifest_of(lc: LoadedCampaign, campaign_file: Path) -> dict:
    """What ``DIR/campaign.json`` holds: enough to resume, report and replay from ``DIR`` alone."""
    from ftcsim.harness.campaign.store import FORMAT

    return {
        "format": FORMAT,
        "name": lc.campaign.name,
        "digest": lc.digest,
        "campaign_file": str(Path(campaign_file).resolve()),
        "campaign": lc.raw,
        "scenario": lc.base_raw,
        "base_dir": str(lc.base_dir),
        "runs": len(lc.runs),
        "code": code_version(),  # records depend on the code too: a resume says if it changed
    }


#: The rest of a batch whose budget ran out goes ahead of the batches still queued (the tasks'
#: keys share the campaign's digest, one task group, which the scheduler queues by priority, then
#: first come, first served): at the back it would follow the guided schedule's single runs, and
#: the campaign would end on batches again. Measured (the benchmark's campaign of 96 runs of
#: ~0.19 s, 2 Dask workers, batches of 8 and 1 s, 4 rounds each): the cores' share spent in runs
#: 0.923-0.928 at the back, 0.921-0.939 ahead; over local processes' 1.035 and 1.021 (medians).
REST_PRIORITY = 1


class CampaignInterruptedError(Exception):
    """Ctrl-C (or SIGTERM): the pool was stopped; the records stored so far are kept."""


@dataclass
class CampaignOutcome:
    """What one invocation ran."""

    total: int
    already: int  # stored before this invocation
    ran: int = 0  # stored by this invocation
    lost: list[tuple[str, str]] = field(default_factory=list)  # (id, why) never stored
    wall_s: float = 0.0


class _PassRate:
    """The running pass rate shown beside the progress bar."""

    def __init__(self, records: list[dict]) -> None:
        self.n = len(records)
        self.passed = sum(r["verdict"] == "pass" for r in records)

    def add(self, record: dict) -> None:
        self.n += 1
        self.passed += record["verdict"] == "pass"

    def text(self) -> str:
        return f"pass {self.passed}/{self.n} ({self.passed / self.n:.0%})" if self.n else ""


def run_campaign(
    lc: LoadedCampaign,
    store: CampaignStore,
    pools: PoolHandle,
    progress: bool = True,
    on_record: Callable[[dict], None] | None = None,
) -> CampaignOutcome:
    """Run every run of ``lc`` without a stored record and store each as it finishes.

    Parameters
    ----------
    lc : LoadedCampaign
        The validated campaign.
    store : CampaignStore
        Its folder (created, manifest written, by the caller).
    pools : PoolHandle
        The pool (opened only if some run is missing; closed here only on an interrupt or a
        broken pool, otherwise by the caller).
    progress : bool
        Show a progress bar (ETA and running pass rate) on stderr.
    on_record : callable, optional
        Called with each new record after it is stored.

    Returns
    -------
    CampaignOutcome
        Counts, and the runs that could not run (a worker lost, not a run's failure).

    Raises
    ------
    CampaignInterruptedError
        On Ctrl-C, after stopping the pool; the stored records stay.
    """
    from tqdm import tqdm

    done = store.done_ids()
    missing = [r for r in lc.runs if r.id not in done]
    outcome = CampaignOutcome(total=len(lc.runs), already=len(lc.runs) - len(missing))
    if not missing:
        return outcome
    rate = _PassRate(store.read_all())
    t0 = time.perf_counter()
    pool = pools.get()
    bar = tqdm(
        total=len(lc.runs),
        initial=outcome.already,
        desc=lc.campaign.name,
        unit="run",
        disable=None if progress else True,  # None: only on a terminal
        file=sys.stderr,
        dynamic_ncols=True,
    )
    try:
        futures: dict[Any, list[RunSpec]] = {}  # future -> the runs of its batch

        def submit(batch: list[RunSpec], priority: int = 0) -> None:
            tasks = [task_for(lc, spec) for spec in batch]
            key = f"{lc.digest[:8]}-{batch[0].id}"
            budget = pool.batch_budget_s
            futures[pool.submit(run_records, tasks, budget, key=key, priority=priority)] = batch

        start = 0
        for size in pool.batch_sizes(len(missing)):
            submit(missing[start : start + size])
            start += size
        broken = False
        while futures and not broken:  # a pass over the batches in flight; new ones next pass
            for fut in pool.as_completed(list(futures)):
                batch = futures.pop(fut)
                try:
                    records = fut.result()
                except Exception as exc:  # the worker, not the run: nothing stored, rerun retries
                    outcome.lost.extend((s.id, f"{type(exc).__name__}: {exc}") for s in batch)
                    if _pool_broken(exc):
                        outcome.lost.extend(
                            (s.id, "the pool broke") for b in futures.values() for s in b
                        )
                        broken = True
                        break
                    continue
                rest = batch[len(records) :]  # the batch's budget ran out before these
                for i in range(0, len(rest), len(records)):  # batches of what fitted the budget
                    submit(rest[i : i + len(records)], priority=REST_PRIORITY)
                for record in records:
                    store.write(record)
                    outcome.ran += 1
                    rate.add(record)
                    bar.set_postfix_str(rate.text(), refresh=False)
                    bar.update(1)
                    if on_record is not None:
                        on_record(record)
    except (KeyboardInterrupt, Interrupted):  # Ctrl-C, or the CLI's SIGINT/SIGTERM
        bar.close()
        pools.close(cancel=True)
        raise CampaignInterruptedError() from None
    finally:
        bar.close()
        outcome.wall_s = time.perf_counter() - t0
    if outcome.lost:
        pools.close(cancel=True)
    return outcome


def _pool_broken(exc: BaseException) -> bool:
    from concurrent.futures.process import BrokenProcessPool

    return isinstance(exc, BrokenProcessPool)


def replay_task(manifest: dict, record: dict, campaign_name: str) -> dict:
    """The task that produced a stored record, rebuilt from the manifest and its values."""
    values = tuple((path, value) for path, value in record["values"].items())
    label = record.get("law", "")
    raw = scenario_raw_for(
        manifest["scenario"],
        scenario_name(campaign_name, record["id"]),
        values,
        record["plant"],
        record["strategy"],
        law_settings(manifest.get("campaign", {}), label),
    )
    task = {
        "id": record["id"],
        "sample": record["sample"],
        "plant": record["plant"],
        "strategy": record["strategy"],
        "values": [list(pv) for pv in values],
        "scenario": raw,
        "base_dir": manifest["base_dir"],
    }
    if label:
        task["law"] = label
    return task


def record_differences(a: Any, b: Any, path: str = "") -> list[str]:
    """Where two records differ (dotted paths), for a replay that is not bit-identical."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in list(a) + [k for k in b if k not in a]:
            out += record_differences(a.get(k), b.get(k), f"{path}.{k}" if path else str(k))
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        out = []
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            out += record_differences(x, y, f"{path}[{i}]")
        return out
    return [] if a == b and type(a) is type(b) else [f"{path}: {a!r} -> {b!r}"]
