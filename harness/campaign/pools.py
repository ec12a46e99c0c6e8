"""Where a campaign's runs execute: local processes or a dask.distributed cluster, one interface.

The campaign code sees only :class:`Pool`: ``submit`` a function, iterate ``as_completed`` over
futures, ``map`` a function in order (what :func:`scipy.optimize.differential_evolution` takes as
``workers``), ``close``. :class:`LocalPool` wraps :class:`concurrent.futures.ProcessPoolExecutor`;
:class:`DaskPool` wraps :class:`distributed.Client`, connected to a running scheduler or to a
:class:`distributed.LocalCluster` it starts. Both run the same picklable top-level functions, which
build every plant inside the worker (a JSBSim instance cannot be pickled). Nothing is distributed
by hand: scheduling, retries of lost workers and transfers are the executor's.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
from collections.abc import Callable, Iterable, Iterator
from typing import Any, Protocol

from ftcsim.harness.runtime.errors import InputError
from ftcsim.harness.runtime.workers import _call, _init_worker, _stop

__all__ = ["Pool", "LocalPool", "DaskPool", "PoolHandle", "open_pool", "LOCAL_CLUSTER_CONFIG"]


class Pool(Protocol):
    """What a campaign needs of an executor."""

    description: str
    workers: int
    #: A campaign's task flies its batch (:meth:`batch_sizes`) until this much wall time is spent
    #: (:func:`ftcsim.harness.campaign.execute.run_records`; 0: one run, whatever the batch)
    batch_budget_s: float

    def batch_sizes(self, n: int) -> list[int]:
        """The sizes of the batches in which a campaign first submits ``n`` runs."""
        ...

    def submit(
        self, fn: Callable[..., Any], *args: Any, key: str | None = None, priority: int = 0
    ) -> Any:
        """Start ``fn(*args)``; return a future (higher ``priority``: ahead of queued work)."""
        ...

    def as_completed(self, futures: Iterable[Any]) -> Iterator[Any]:
        """Yield ``futures`` as they finish."""
        ...

    def map(self, fn: Callable[[Any], Any], iterable: Iterable[Any]) -> list[Any]:
        """``[fn(x) for x in iterable]``, computed by the workers, in order."""
        ...

    def close(self, cancel: bool = False) -> None:
        """Release the workers; with ``cancel``, drop pending work and stop runs in flight."""
        ...


class LocalPool:
    """Worker processes on this machine.

    Parameters
    ----------
    workers : int
        Number of processes.
    """

    batch_budget_s = 0.0  # a process pool's round trip is ~0.1 ms: one run a task

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self.description = f"{workers} local process{'es' if workers != 1 else ''}"
        # the workers of harness.workers: they ignore Ctrl-C (the campaign decides), unwind a
        # run on SIGTERM, and die with the campaign if it is killed (no orphans)
        self._ex = cf.ProcessPoolExecutor(
            max_workers=workers, initializer=_init_worker, initargs=(os.getpid(),)
        )

    def batch_sizes(self, n: int) -> list[int]:
        """One run a task."""
        return [1] * n

    def submit(
        self, fn: Callable[..., Any], *args: Any, key: str | None = None, priority: int = 0
    ) -> cf.Future:
        """Start ``fn(*args)`` in a worker process (first come, first served: no ``priority``)."""
        return self._ex.submit(_call, fn, args)

    def as_completed(self, futures: Iterable[cf.Future]) -> Iterator[cf.Future]:
        """Yield ``futures`` as they finish."""
        return cf.as_completed(list(futures))

    def map(self, fn: Callable[[Any], Any], iterable: Iterable[Any]) -> list[Any]:
        """``[fn(x) for x in iterable]`` in the worker processes, in order."""
        items = [(x,) for x in iterable]
        return list(self._ex.map(_call, [fn] * len(items), items))

    def close(self, cancel: bool = False) -> None:
        """Shut the processes down; with ``cancel``, stop the runs in flight too."""
        if cancel:
            _stop(self._ex)  # cancel what has not started, SIGTERM then SIGKILL, reap
        else:
            self._ex.shutdown(wait=True)


#: What a LocalCluster started here changes of dask.distributed's defaults. A worker runs its
#: task in a thread beside its event loop, and every periodic callback of that loop takes the GIL
#: from the run, a pure-Python loop: the statistical profiler walks the run's stack every 10 ms
#: (for the dashboard's profile page, and this cluster has no dashboard), the tick that watches
#: the loop's own latency fires every 20 ms, the system monitor every 0.5 s and the nanny's
#: memory monitor every 0.1 s. Measured on the 2-core VM (48 runs of 0.12 s, each timed inside
#: its worker as ``benchmarks/campaign.py``'s ``run_in_*`` are): in a default worker the run's
#: own thread spent ~10 % more CPU time than in a process-pool worker, and the worker's other
#: threads another ~5 %; with these settings the other threads took ~2-3 %, and the run 0.97-1.01
#: of its process-pool time in two benchmark invocations (1.16 and 1.28 in two others: time off
#: the CPU when both workers are busy, see the README). A cluster the user starts
#: (``--scheduler``) keeps its own settings: the README ("Running, interrupting, resuming") says
#: which to set there.
LOCAL_CLUSTER_CONFIG: dict[str, Any] = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "500ms",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
}


#: A Dask task's round trip costs the submitting process about 4 ms of CPU and the worker's event
#: loop another 3-4 ms on the 2-core VM (scheduler, client and comms; 40 tasks of 0.2 s on two
#: workers, beyond the idle cluster's 12 and 4-5 ms a second), where they take the cores from
#: the runs: a campaign hands a cluster up to MAX_BATCH runs a task, each batch flown until
#: BATCH_BUDGET_S of wall time is spent. Measured (``benchmarks/campaign.py``'s campaign of 96
#: runs of ~0.19 s, 2 workers, eight alternating rounds in one invocation, rests ahead): the
#: cores' share spent in runs 0.909-0.939 with 8 runs and 1 s, 0.928-0.951 with 16 and 2.5 s,
#: local processes 0.946-0.960 (a ratio of 1.032 and 1.014 to local, medians). Longer runs go
#: one a task; an interrupt loses at most about a budget's worth of finished runs per worker.
MAX_BATCH = 16
BATCH_BUDGET_S = 2.5


class DaskPool:
    """A dask.distributed cluster: a running scheduler, or a LocalCluster started here.

    Parameters
    ----------
    address : str, optional
        The scheduler's address (``tcp://host:8786``).
    local_workers : int, optional
        Start a LocalCluster of this many single-threaded worker processes instead.
    """

    def __init__(self, address: str | None = None, local_workers: int | None = None) -> None:
        import dask
        from distributed import Client, LocalCluster

        self._cluster = None
        if local_workers is not None:
            with dask.config.set(LOCAL_CLUSTER_CONFIG):  # the nannies hand it to their workers
                self._cluster = LocalCluster(
                    n_workers=local_workers,
                    threads_per_worker=1,  # the runs are CPU-bound Python: one per process
                    processes=True,
                    dashboard_address=None,
                    silence_logs=40,  # logging.ERROR
                )
            self._client = Client(self._cluster)
            self.description = f"a Dask LocalCluster of {local_workers} workers"
        else:
            try:
                self._client = Client(address, timeout=30)
            except (OSError, TimeoutError, ValueError, TypeError) as exc:
                raise InputError(f"--scheduler: cannot connect to {address!r} ({exc})") from None
            self.description = f"the Dask scheduler at {address}"
        info = self._client.scheduler_info(n_workers=-1)
        self.workers = sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()) or 1

    batch_budget_s = BATCH_BUDGET_S

    def batch_sizes(self, n: int) -> list[int]:
        """Guided self-scheduling (Polychronopoulos & Kuck 1987), at most :data:`MAX_BATCH`.

        Each batch takes 1/(2 × workers) of the runs not yet given out, so the batches shrink
        towards the end and the last ones, single runs, even out the workers' finishing times.
        """
        sizes, left = [], n
        while left:
            size = min(MAX_BATCH, max(1, math.ceil(left / (2 * self.workers))))
            sizes.append(size)
            left -= size
        return sizes

    def submit(
        self, fn: Callable[..., Any], *args: Any, key: str | None = None, priority: int = 0
    ) -> Any:
        """Start ``fn(*args)`` on the cluster (``key`` names the task on the dashboard)."""
        return self._client.submit(fn, *args, key=key, pure=False, priority=priority)

    def as_completed(self, futures: Iterable[Any]) -> Iterator[Any]:
        """Yield ``futures`` as they finish."""
        from distributed import as_completed

        return iter(as_completed(list(futures)))

    def map(self, fn: Callable[[Any], Any], iterable: Iterable[Any]) -> list[Any]:
        """``[fn(x) for x in iterable]`` on the cluster, in order."""
        futures = self._client.map(fn, list(iterable), pure=False)
        return self._client.gather(futures)

    def close(self, cancel: bool = False) -> None:
        """Disconnect; stop the LocalCluster if this pool started it."""
        try:
            self._client.close()
        finally:
            if self._cluster is not None:
                self._cluster.close()


def open_pool(
    workers: int | None = None, scheduler: str | None = None, dask_local: int | None = None
) -> Pool:
    """The pool the CLI options ask for: ``--scheduler``, ``--dask-local`` or ``--workers``."""
    if scheduler is not None:
        return DaskPool(address=scheduler)
    if dask_local is not None:
        return DaskPool(local_workers=dask_local)
    return LocalPool(workers or os.cpu_count() or 1)


class PoolHandle:
    """One pool opened on first use and shared by the campaign's runs and its search.

    Parameters
    ----------
    factory : callable
        Opens the pool.
    """

    def __init__(self, factory: Callable[[], Pool]) -> None:
        self._factory = factory
        self._pool: Pool | None = None

    def get(self) -> Pool:
        """The pool, opened now if it is not yet."""
        if self._pool is None:
            self._pool = self._factory()
        return self._pool

    def close(self, cancel: bool = False) -> None:
        """Close the pool if it was opened (``cancel``: stop the runs in flight)."""
        pool, self._pool = self._pool, None
        if pool is not None:
            pool.close(cancel=cancel)
