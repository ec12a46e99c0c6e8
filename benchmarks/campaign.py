"""Campaign throughput: one local process, two local processes, and a two-worker Dask LocalCluster.

In one invocation the same campaign (the base scenario of ``scenarios/campaigns/base/`` on the SDC
plant, 20 s, the rudder lost at 10 s; ``--samples`` Latin-hypercube samples of η, the diagnosis
delay and the initial bank angle, flown by none and NPA) runs three times into fresh folders
through :func:`ftcsim.harness.campaign.execute.run_campaign`, the code path of ``ftcsim campaign``:

- ``local_1_s``, ``local_2_s``: one and two local worker processes;
- ``dask_2_s``: a LocalCluster of two single-threaded workers;
- ``speedup_2_workers = local_1_s / local_2_s`` (target ≥ 1.8 on two free cores);
- ``dask_over_local = dask_2_s / local_2_s`` (best of each) and ``dask_over_local_median`` (the
  median of each round's ratio);
- ``run_share_*``: the part of the pool's cores that went into runs, ``Σ CPU time of each worker's
  run thread / (workers × wall)`` (the kernel's per-thread clock, ``/proc/<pid>/task/<tid>/
  schedstat``; medians over the rounds), and ``dask_over_local_run_share = run_share_local_2 /
  run_share_dask_2`` (median of each round's ratio; target ≤ 1.05, issue 18). Dask's costs are
  all in it (its scheduler, client and event loops taking the cores from the runs, workers
  waiting for tasks, an uneven end); the speed of the machine is not, which on the shared 2-core
  VM wanders from one second to the next (the same pure-CPU loop's work per CPU second, in 1 s
  windows of two processes over 30 s: 0.81-1.66 of its median, with no steal time) and moved
  the wall-time ratio from 0.74 to 1.37 between rounds of one invocation;
- ``runs_per_s``: runs per second with two local processes;
- ``identical``: the three campaigns stored byte-identical records.

What two processes can gain on this machine, at its present load, is measured beside it: the same
number of items of a pure-CPU task (numpy and Python arithmetic, no I/O, deterministic), each item
calibrated to the campaign's mean run time, is submitted to the very same pools right after their
campaign:

- ``ceiling_2_workers = cpu_local_1_s / cpu_local_2_s``: the speed-up two local processes reach
  on work that shares nothing;
- ``speedup_fraction_of_ceiling = speedup_2_workers / ceiling_2_workers`` (local processes) and
  ``dask_speedup_fraction_of_ceiling = (local_1_s / dask_2_s) / ceiling_2_workers`` (Dask):
  how much of what the machine allows the campaign obtains;
- ``cpu_dask_over_local = cpu_dask_2_s / cpu_local_2_s``: Dask's own overhead on that task;
- ``cpu_run_share_*``: the pure-CPU task's share of the pool's cores (as ``run_share_*``), and
  ``run_share_fraction_of_ceiling = run_share_local_2 / cpu_run_share_local_2`` (median of each
  round's; target ≥ 0.95, issue 18), ``dask_run_share_fraction_of_ceiling`` the same for the
  LocalCluster's campaign against the local ceiling: the fractions of the ceiling again, with
  the machine's speed left out.

After each round's campaign and task, the first 8 runs are flown once more on each pool, each
timed inside its worker (``run_in_*_ms``, ``run_cpu_in_*_ms``: medians over all rounds of the
wall and of the run's own thread's CPU time): ``dask_run_over_local_run`` (wall) and
``dask_run_cpu_over_local_run`` (CPU) say how much slower the same run is inside a Dask worker
than inside a process-pool worker, apart from scheduling and transfers.

With ``--thousand N`` (default 40; 0 skips it) the two-process pool flies N 60 s JSBSim runs of
the hard case (the base scenario in light turbulence, engine 1 out and the rudder lost at 10 s,
NPA, η drawn): ``jsbsim_hard_60s_s_per_1000_runs_2_workers`` is what 1,000 of them cost a user on
two cores (issue 23: ≤ 240 s), from the wall time (warm workers, records written, as
``ftcsim campaign`` does).

With ``--plant-runs N`` (default 6; 0 skips it) the one-process pool also flies two campaigns of
N 60 s runs of the shipped base scenario (NPA, η drawn), one on the exact nonlinear plant and one
on JSBSim: ``runs_per_core_s_nonlinear_60s`` and ``runs_per_core_s_jsbsim_60s`` are their runs per
CPU second of that one worker process (its ``time.process_time``, which other work on the machine
disturbs far less than the wall time; ``plant_runs`` also has the wall-time rate).

Each time runs from the first submission to the last result. The three pools are opened and
warmed (every worker has imported the code and flown one whole NPA run of the campaign, so the
first-call costs of the fault and the accommodation are paid) before any clock starts, and their
start-up is reported apart (``startup_*_s``). With ``--repeat R`` the pools take turns R times,
so that a change of the machine's load hits all of them: in each round the three campaigns back
to back, then the three pure-CPU tasks, then the probes, the pools in turn forwards and backwards
(ABBA: a steady drift cancels over two rounds; local_2 and dask_2 always adjacent); each time
reported is the best of its R (``rounds`` has them all, and each round's own ratios). BLAS is
pinned to one thread in every worker (``OMP_NUM_THREADS=1`` and friends, inherited), as the
benchmarks do. Times are context only; the ratios are the result, each measured within this one
invocation. The script runs the code of the tree it lies in, or of the checkout ``--tree DIR``
(its root goes first on ``sys.path``, ahead of any installed ftcsim; ``code`` reports the harness
the workers imported, and the script fails if it is another tree's).

Usage: ``python benchmarks/campaign.py [--samples N] [--repeat R] [--plant-runs N] [--tree DIR]
[--json]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
BASE = ROOT / "scenarios/campaigns/base/rudder-loss.yaml"


def _campaign(folder: Path, samples: int) -> Path:
    base = yaml.safe_load(BASE.read_text())
    base["plant"] = {"type": "sdc"}
    base["duration_s"] = 20.0
    (folder / "base.yaml").write_text(yaml.safe_dump(base, sort_keys=False))
    campaign = {
        "name": "bench",
        "scenario": "base.yaml",
        "compare": ["none", "npa"],
        "sampling": {"method": "lhs", "n": samples, "seed": 5},
        "vary": [
            {"path": "faults[0].eta", "dist": "uniform", "low": 0.0, "high": 0.8},
            {"path": "accommodation.t_fdi_s", "dist": "uniform", "low": 0.2, "high": 3.0},
            {"path": "initial.phi_rad", "dist": "uniform", "low": -0.1, "high": 0.1},
        ],
    }
    path = folder / "campaign.yaml"
    path.write_text(yaml.safe_dump(campaign, sort_keys=False))
    return path


def _plant_campaign(folder: Path, plant: str, runs: int, hard: bool = False) -> Path:
    """``runs`` 60 s runs of the shipped base scenario (NPA) on ``plant``, η drawn.

    ``hard``: the issue-23 case, in light turbulence with engine 1 out as well at the fault time.
    """
    folder.mkdir()
    base = yaml.safe_load(BASE.read_text())
    base["duration_s"] = 60.0
    if hard:
        base["faults"].append({"kind": "engine_out", "engine": 1, "time_s": 10.0})
        base["mismatch"] = {"turbulence": {"severity": "light"}, "seed": 7}
    (folder / "base.yaml").write_text(yaml.safe_dump(base, sort_keys=False))
    campaign = {
        "name": f"bench-{plant}",
        "scenario": "base.yaml",
        "plants": [plant],
        "sampling": {"method": "lhs", "n": runs, "seed": 23},
        "vary": [{"path": "faults[0].eta", "dist": "uniform", "low": 0.0, "high": 0.8}],
    }
    path = folder / "campaign.yaml"
    path.write_text(yaml.safe_dump(campaign, sort_keys=False))
    return path


def _cpu_item(units: int, seed: int) -> float:
    """A pure-CPU item (top-level: it runs in workers): ``units`` small state updates, no I/O."""
    import numpy as np

    rng = np.random.default_rng(seed)
    a = 0.3 * rng.standard_normal((9, 9))
    x = rng.standard_normal(9)
    acc = 0.0
    for _ in range(units):
        x = np.tanh(a @ x + 0.01)
        acc = math.fsum((acc, 0.5 * float(x[0]), 1e-3 * math.sin(acc)))
    return acc


def _units_for(seconds: float) -> int:
    """The item size whose duration on this process is ``seconds`` (calibrated here, now)."""
    units = 1000
    while True:
        t0 = time.perf_counter()
        _cpu_item(units, 0)
        took = time.perf_counter() - t0
        if took > 0.05:
            return max(1, round(units * seconds / took))
        units *= 4


def _timed_run(task: dict) -> tuple[float, float]:
    """One run inside the worker: its wall and its own thread's CPU time (top-level: in workers).

    The thread's CPU leaves out the worker's other threads (a Dask worker's event loop); the wall
    counts the time they, and other processes, take the core or the GIL from it.
    """
    from ftcsim.harness.campaign.execute import run_record

    t0, c0 = time.perf_counter(), time.thread_time()
    run_record(task)
    return time.perf_counter() - t0, time.thread_time() - c0


def _code_of(_: int) -> str:
    """The folder of the harness a worker imported (top-level: it runs in workers)."""
    import ftcsim.harness

    return str(Path(ftcsim.harness.__file__).resolve().parent)


class _Pool:
    """A pool opened and warmed up, the campaign path's handle on it, and its start-up time."""

    def __init__(self, lc, open_pool) -> None:
        from ftcsim.harness.campaign.execute import run_record, task_for
        from ftcsim.harness.campaign.pools import PoolHandle

        before = _descendants()
        t0 = time.perf_counter()
        self.pool = open_pool()
        warm = task_for(lc, lc.runs[-1])  # a whole run (NPA): imports and first-call costs
        records = self.pool.map(run_record, [warm] * 2 * max(self.pool.workers, 1))
        assert all(r["status"] == "ok" for r in records), records[0]["reason"]
        self.startup_s = time.perf_counter() - t0
        self.pids = _descendants() - before  # its worker processes (started by the warm-up)
        self.code = sorted(set(self.pool.map(_code_of, range(2 * max(self.pool.workers, 1)))))
        self.handle = PoolHandle(lambda: self.pool)

    def campaign(self, lc, folder: Path, campaign_file: Path) -> tuple[float, dict, float | None]:
        """The campaign's wall time into ``folder``, its records' bytes by file name, run share.

        The run share is the CPU time of the thread flying the runs in each worker (its busiest),
        summed, over ``workers × wall``: the part of the pool's cores that went into runs. Where
        the scheduler's clock is not readable (no ``/proc/<pid>/task/<tid>/schedstat``): None.
        """
        from ftcsim.harness.campaign.execute import manifest_of, run_campaign
        from ftcsim.harness.campaign.store import CampaignStore

        store = CampaignStore(folder)
        store.create(manifest_of(lc, campaign_file))
        cpu_0 = _thread_cpu_s(self.pids)
        t0 = time.perf_counter()
        outcome = run_campaign(lc, store, self.handle, progress=False)
        wall = time.perf_counter() - t0
        share = self._share(cpu_0, _thread_cpu_s(self.pids), wall)
        assert outcome.ran == len(lc.runs) and not outcome.lost
        return wall, {p.name: p.read_bytes() for p in sorted(store.records.glob("*.json"))}, share

    def cpu(self, units: int, items: int) -> tuple[float, list[float], float | None]:
        """The pure-CPU task's wall time (one item a task), its results, and its run share."""
        cpu_0 = _thread_cpu_s(self.pids)
        t0 = time.perf_counter()
        futures = {self.pool.submit(_cpu_item, units, i, key=f"cpu-{i}"): i for i in range(items)}
        results = {futures[f]: f.result() for f in self.pool.as_completed(futures)}
        wall = time.perf_counter() - t0
        share = self._share(cpu_0, _thread_cpu_s(self.pids), wall)
        return wall, [results[i] for i in range(items)], share

    def _share(self, cpu_0: dict, cpu_1: dict, wall: float) -> float | None:
        """Σ over workers of their busiest thread's CPU between the readings / (workers × wall)."""
        if not (cpu_0 and cpu_1):
            return None
        busiest = {}  # pid -> CPU of its busiest thread between the readings
        for (pid, tid), c in cpu_1.items():
            busiest[pid] = max(busiest.get(pid, 0.0), c - cpu_0.get((pid, tid), 0.0))
        return sum(busiest.values()) / (self.pool.workers * wall)

    def run_times(self, tasks: list[dict]) -> list[tuple[float, float]]:
        """Each task's (wall, thread CPU) inside a worker, submitted as the campaign submits."""
        submit = self.pool.submit
        futures = {submit(_timed_run, t, key=f"timed-{i}"): i for i, t in enumerate(tasks)}
        times = {futures[f]: f.result() for f in self.pool.as_completed(futures)}
        return [times[i] for i in range(len(tasks))]

    def close(self) -> None:
        self.handle.close()


def _runs_per_core_s(pool: _Pool, folder: Path, plant: str, runs: int) -> dict:
    """Runs per CPU second of the one process of ``pool`` flying ``runs`` 60 s runs on ``plant``."""
    from ftcsim.harness.campaign.execute import run_record, task_for
    from ftcsim.harness.campaign.spec import load_campaign

    assert pool.pool.workers == 1
    path = _plant_campaign(folder, plant, runs)
    lc = load_campaign(path)
    warm = task_for(lc, lc.runs[0])  # the plant's first-call costs (a JSBSim model's build)
    assert pool.pool.map(run_record, [warm])[0]["status"] == "ok"
    cpu_0 = pool.pool.map(_process_time, [0])[0]
    wall, records, _ = pool.campaign(lc, folder / "store", path)
    cpu = pool.pool.map(_process_time, [0])[0] - cpu_0
    statuses = [json.loads(b)["status"] for b in records.values()]
    return {
        "runs": runs,
        "worker_cpu_s": cpu,
        "wall_s": wall,
        "runs_per_core_s": runs / cpu,
        "runs_per_wall_s": runs / wall,
        "not_ok": sum(s != "ok" for s in statuses),
    }


def _per_thousand(pool: _Pool, folder: Path, runs: int) -> dict:
    """Seconds per 1,000 hard 60 s JSBSim runs on ``pool`` (two processes), from ``runs``."""
    from ftcsim.harness.campaign.execute import run_record, task_for
    from ftcsim.harness.campaign.spec import load_campaign

    path = _plant_campaign(folder, "jsbsim", runs, hard=True)
    lc = load_campaign(path)
    warm = task_for(lc, lc.runs[0])  # each worker's JSBSim model built before the clock starts
    assert all(r["status"] == "ok" for r in pool.pool.map(run_record, [warm] * 4))
    wall, records, _ = pool.campaign(lc, folder / "store", path)
    statuses = [json.loads(b)["status"] for b in records.values()]
    return {
        "runs": runs,
        "wall_s": wall,
        "runs_per_s": runs / wall,
        "s_per_1000_runs": 1000.0 * wall / runs,
        "not_ok": sum(s != "ok" for s in statuses),
    }


def _process_time(_: int) -> float:
    """The CPU time of the worker it runs in (top-level: it runs in workers)."""
    return time.process_time()


def _descendants() -> set[int]:
    """The process ids below this one (Linux ``/proc``; empty elsewhere)."""
    children = {}
    for entry in Path("/proc").glob("[0-9]*/stat"):
        try:
            text = entry.read_text()
        except OSError:
            continue
        ppid = int(text.rsplit(")", 1)[1].split()[1])  # after the command name, which may hold ")"
        children.setdefault(ppid, []).append(int(entry.parent.name))
    found, todo = set(), [os.getpid()]
    while todo:
        for child in children.get(todo.pop(), []):
            found.add(child)
            todo.append(child)
    return found


def _thread_cpu_s(pids: set[int]) -> dict[tuple[int, int], float]:
    """Each thread's time on a CPU (s) from the kernel's scheduler statistics (ns resolution)."""
    out = {}
    for pid in pids:
        for stat in Path(f"/proc/{pid}/task").glob("*/schedstat"):
            try:
                out[(pid, int(stat.parent.name))] = int(stat.read_text().split()[0]) * 1e-9
            except (OSError, ValueError, IndexError):
                continue
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=16, help="samples (runs = 2 x samples)")
    ap.add_argument("--repeat", type=int, default=1, help="rounds over the three pools; best kept")
    ap.add_argument("--plant-runs", type=int, default=6, help="60 s runs per plant (0: none)")
    ap.add_argument(
        "--thousand", type=int, default=40, help="hard 60 s JSBSim runs on 2 workers (0: none)"
    )
    ap.add_argument("--tree", type=Path, default=ROOT, help="the checkout whose code is measured")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"  # before numpy loads, here and in the workers started below
    tree = args.tree.resolve()
    sys.path.insert(0, str(tree))  # that tree's code (the workers inherit sys.path)
    from ftcsim.harness.campaign.pools import DaskPool, LocalPool
    from ftcsim.harness.campaign.spec import load_campaign

    names = ("local_1", "local_2", "dask_2")
    wall = {n: [] for n in names}
    share = {n: [] for n in names}  # the part of the pool's cores spent flying runs
    cpu = {n: [] for n in names}
    cpu_share = {n: [] for n in names}  # the same for the pure-CPU task
    inside = {n: [] for n in names}  # (wall, thread CPU) of probe runs timed inside the workers
    loads, orders = [], []  # the 1-min load average after each round; each round's order
    records, results, plants = [], [], {}  # records and results: one per pool and round
    thousand: dict = {}
    with tempfile.TemporaryDirectory(prefix="ftcsim-bench-campaign-") as tmp:
        tmp = Path(tmp)
        path = _campaign(tmp, args.samples)
        lc = load_campaign(path)
        items = len(lc.runs)
        from ftcsim.harness.campaign.execute import task_for

        probe = [task_for(lc, spec) for spec in lc.runs[:8]]  # timed inside workers each round
        openers = (lambda: LocalPool(1), lambda: LocalPool(2), lambda: DaskPool(local_workers=2))
        pools = dict(zip(names, (_Pool(lc, o) for o in openers), strict=True))
        units = None
        try:
            for r in range(args.repeat):  # the pools take turns: a change of load hits all
                # back to back, in turn forwards and backwards (ABBA: a steady drift of the
                # machine's speed cancels over two rounds); local_2 and dask_2 always adjacent
                order = names if r % 2 == 0 else names[::-1]
                orders.append(list(order))
                for name in order:
                    w, rec, sh = pools[name].campaign(lc, tmp / f"{name}-{r}", path)
                    if units is None:  # one item lasts as long as a mean run of one process
                        units = _units_for(w / items)
                    wall[name].append(w)
                    share[name].append(sh)
                    records.append(rec)
                for name in order:
                    c, res, sh = pools[name].cpu(units, items)
                    cpu[name].append(c)
                    cpu_share[name].append(sh)
                    results.append(res)
                for name in order:
                    inside[name].extend(pools[name].run_times(probe))
                loads.append(os.getloadavg()[0])
            for plant in ("nonlinear", "jsbsim") if args.plant_runs > 0 else ():
                plants[plant] = _runs_per_core_s(
                    pools["local_1"], tmp / f"core-{plant}", plant, args.plant_runs
                )
            if args.thousand > 0:
                thousand = _per_thousand(pools["local_2"], tmp / "thousand", args.thousand)
        finally:
            for pool in pools.values():
                pool.close()

    best = {n: min(wall[n]) for n in names}
    best_cpu = {n: min(cpu[n]) for n in names}
    speedup = best["local_1"] / best["local_2"]
    ceiling = best_cpu["local_1"] / best_cpu["local_2"]
    code = sorted({c for pool in pools.values() for c in pool.code})
    ratios = _round_ratios(wall, cpu, share, cpu_share)
    out = {
        "runs": items,
        "repeat": args.repeat,
        "local_1_s": best["local_1"],
        "local_2_s": best["local_2"],
        "dask_2_s": best["dask_2"],
        "speedup_2_workers": speedup,
        "dask_over_local": best["dask_2"] / best["local_2"],
        "dask_over_local_median": statistics.median(ratios["dask_over_local"]),
        **{f"run_share_{n}": _median_or_none(share[n]) for n in names},
        **{f"cpu_run_share_{n}": _median_or_none(cpu_share[n]) for n in names},
        **{k: _median_or_none(ratios[k]) for k in _SHARE_RATIOS},
        "runs_per_s": items / best["local_2"],
        "cpu_item_s": wall["local_1"][0] / items,
        "cpu_units": units,
        "cpu_local_1_s": best_cpu["local_1"],
        "cpu_local_2_s": best_cpu["local_2"],
        "cpu_dask_2_s": best_cpu["dask_2"],
        "ceiling_2_workers": ceiling,
        "speedup_fraction_of_ceiling": speedup / ceiling,
        "dask_speedup_fraction_of_ceiling": (best["local_1"] / best["dask_2"]) / ceiling,
        "cpu_dask_over_local": best_cpu["dask_2"] / best_cpu["local_2"],
        **{f"run_in_{n}_ms": 1e3 * statistics.median(w for w, _ in inside[n]) for n in names},
        **{f"run_cpu_in_{n}_ms": 1e3 * statistics.median(c for _, c in inside[n]) for n in names},
        "dask_run_over_local_run": _median_ratio(inside["dask_2"], inside["local_2"], 0),
        "dask_run_cpu_over_local_run": _median_ratio(inside["dask_2"], inside["local_2"], 1),
        **{f"runs_per_core_s_{p}_60s": r["runs_per_core_s"] for p, r in plants.items()},
        "plant_runs": plants,
        "jsbsim_hard_60s_s_per_1000_runs_2_workers": thousand.get("s_per_1000_runs"),
        "thousand": thousand,
        "rounds": {
            "order": orders,
            "wall_s": wall,
            "run_share": share,
            "cpu_s": cpu,
            "cpu_run_share": cpu_share,
            **ratios,
            "load_1min": loads,
        },
        "startup_local_1_s": pools["local_1"].startup_s,
        "startup_local_2_s": pools["local_2"].startup_s,
        "startup_dask_2_s": pools["dask_2"].startup_s,
        "identical": _all_equal(records) and _all_equal(results),
        "code": code,
        "cpus": os.cpu_count(),
        "load_average_1min": os.getloadavg()[0],
    }
    if args.json:
        print(json.dumps(out))
    else:
        _show(out)
    if not out["identical"] or out["code"] != [str(tree / "harness")]:
        sys.exit(1)


#: The run-share ratios of :func:`_round_ratios`, reported as medians over the rounds.
_SHARE_RATIOS = (
    "dask_over_local_run_share",
    "run_share_fraction_of_ceiling",
    "dask_run_share_fraction_of_ceiling",
)


def _round_ratios(wall: dict, cpu: dict, share: dict, cpu_share: dict) -> dict:
    """Each round's own ratios (the load may differ between rounds)."""
    speedup = _over(wall["local_1"], wall["local_2"])
    ceiling = _over(cpu["local_1"], cpu["local_2"])
    return {
        "speedup_2_workers": speedup,
        "ceiling_2_workers": ceiling,
        "speedup_fraction_of_ceiling": _over(speedup, ceiling),
        "dask_over_local": _over(wall["dask_2"], wall["local_2"]),
        "dask_over_local_run_share": _over(share["local_2"], share["dask_2"]),
        "run_share_fraction_of_ceiling": _over(share["local_2"], cpu_share["local_2"]),
        "dask_run_share_fraction_of_ceiling": _over(share["dask_2"], cpu_share["local_2"]),
    }


def _over(a: list, b: list) -> list[float | None]:
    """Round by round ``a / b`` (None where either was not readable)."""
    return [x / y if x and y else None for x, y in zip(a, b, strict=True)]


def _median_or_none(values: list) -> float | None:
    known = [v for v in values if v is not None]
    return statistics.median(known) if known else None


def _median_ratio(a: list, b: list, k: int) -> float:
    """The median of ``a``'s k-th times over the median of ``b``'s (the same probe tasks)."""
    return statistics.median(x[k] for x in a) / statistics.median(x[k] for x in b)


def _all_equal(items: list) -> bool:
    return all(x == items[0] for x in items)


def _show(out: dict) -> None:
    print(f"campaign of {out['runs']} runs (SDC plant, 20 s each), best of {out['repeat']}, "
          f"{out['cpus']} CPUs, load average {out['load_average_1min']:.2f}")  # fmt: skip
    print(f"  code: {', '.join(out['code'])}")
    for name, key in (("1 local process  ", "local_1"), ("2 local processes", "local_2"),
                      ("Dask LocalCluster", "dask_2")):  # fmt: skip
        print(f"  {name} {out[key + '_s']:7.2f} s   pure-CPU task {out['cpu_' + key + '_s']:7.2f} s"
              f"   (start-up {out['startup_' + key + '_s']:.2f} s)")  # fmt: skip
    print(f"  speedup_2_workers   = {out['speedup_2_workers']:.3f}  (target >= 1.8)")
    print(f"  ceiling_2_workers   = {out['ceiling_2_workers']:.3f}  (pure-CPU task)")
    print(f"  speedup_fraction_of_ceiling      = {out['speedup_fraction_of_ceiling']:.3f}")
    print(f"  dask_speedup_fraction_of_ceiling = {out['dask_speedup_fraction_of_ceiling']:.3f}")
    rounds = out["rounds"]
    print(f"  dask_over_local     = {out['dask_over_local']:.3f}  (best of each; per round "
          f"{', '.join(f'{x:.3f}' for x in rounds['dask_over_local'])}; median "
          f"{out['dask_over_local_median']:.3f})")  # fmt: skip
    if out["dask_over_local_run_share"] is not None:
        print(f"  run share of the cores: local {out['run_share_local_2']:.3f}, Dask "
              f"{out['run_share_dask_2']:.3f} (medians); dask_over_local_run_share = "
              f"{out['dask_over_local_run_share']:.3f}  (target <= 1.05; per round "
              f"{', '.join(f'{x:.3f}' for x in rounds['dask_over_local_run_share'] if x)})"
              )  # fmt: skip
    if out["run_share_fraction_of_ceiling"] is not None:
        print(f"  pure-CPU task's run share on 2 local processes {out['cpu_run_share_local_2']:.3f}"
              f": run_share_fraction_of_ceiling = {out['run_share_fraction_of_ceiling']:.3f} "
              f"(target >= 0.95), Dask {out['dask_run_share_fraction_of_ceiling']:.3f}"
              )  # fmt: skip
    print(f"  cpu_dask_over_local = {out['cpu_dask_over_local']:.3f}")
    print(f"  a run inside a worker (median of {len(out['rounds']['wall_s']['local_1']) * 8}): "
          f"local {out['run_in_local_2_ms']:.1f} ms, Dask {out['run_in_dask_2_ms']:.1f} ms; "
          f"dask_run_over_local_run = {out['dask_run_over_local_run']:.3f} (wall), "
          f"{out['dask_run_cpu_over_local_run']:.3f} (its thread's CPU)")  # fmt: skip
    print(f"  runs_per_s          = {out['runs_per_s']:.2f}")
    for plant, r in out["plant_runs"].items():
        print(f"  runs_per_core_s_{plant}_60s = {r['runs_per_core_s']:.2f}  ({r['runs']} runs, "
              f"{r['not_ok']} not ok)")  # fmt: skip
    if out["thousand"]:
        t = out["thousand"]
        print(f"  1,000 hard 60 s JSBSim runs on 2 workers: {t['s_per_1000_runs']:.0f} s  "
              f"(from {t['runs']} runs, {t['runs_per_s']:.2f} runs/s, {t['not_ok']} not ok; "
              "target <= 240 s)")  # fmt: skip
    print(f"  identical records and results: {out['identical']}")


if __name__ == "__main__":
    main()
