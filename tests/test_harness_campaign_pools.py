"""The pools: a LocalCluster started here runs its workers without the dashboard's samplers."""

from __future__ import annotations

import itertools

import pytest
from campaign_helpers import InlinePool, write_campaign

pytest.importorskip("distributed")


def _worker_settings(_: int) -> dict:
    """What the worker this runs in was configured with, and which periodic callbacks it runs."""
    import dask
    from distributed import get_worker

    return {
        "profile": dask.config.get("distributed.worker.profile.enabled"),
        "tick": dask.config.get("distributed.admin.tick.interval"),
        "callbacks": sorted(get_worker().periodic_callbacks),
    }


def test_a_local_cluster_started_here_has_no_profiler_and_slow_ticks_in_its_workers():
    """The statistical profiler (every 10 ms) and the 20 ms tick take the GIL from the runs."""
    from ftcsim.harness.campaign.pools import LOCAL_CLUSTER_CONFIG, DaskPool

    pool = DaskPool(local_workers=1)
    try:
        (got,) = pool.map(_worker_settings, [0])
    finally:
        pool.close()
    assert got["profile"] is False
    assert got["tick"] == LOCAL_CLUSTER_CONFIG["distributed.admin.tick.interval"]
    assert "profile" not in got["callbacks"] and "profile-cycle" not in got["callbacks"]
    assert "heartbeat" in got["callbacks"]  # the worker still reports to its scheduler


def _started_at(_: int) -> float:
    import time

    start = time.monotonic()  # one clock for the machine's processes (CLOCK_MONOTONIC)
    time.sleep(0.05)
    return start


def test_a_clusters_higher_priority_starts_ahead_of_queued_tasks():
    """What the campaign's rests rely on: the pool hands ``priority`` to the scheduler."""
    from ftcsim.harness.campaign.pools import DaskPool

    pool = DaskPool(local_workers=1)  # one thread: every task but the first waits its turn
    try:
        # one task group (the key's prefix), as a campaign's batches: queued at the scheduler in
        # order of priority, then of submission (a group of its own would skip the queue)
        queued = [pool.submit(_started_at, i, key=f"started-{i}") for i in range(6)]
        ahead = pool.submit(_started_at, 9, key="started-9", priority=1)
        starts = [f.result() for f in queued]
        start = ahead.result()
    finally:
        pool.close()
    # the scheduler may have handed the worker a task or two before the later submission came;
    # the one submitted last with priority still starts before the queue's last three
    assert start < min(starts[3:])


def test_the_settings_stay_with_the_local_cluster():
    """The submitting process's own dask configuration is left as it was."""
    import dask

    from ftcsim.harness.campaign.pools import DaskPool

    before = dask.config.get("distributed.worker.profile.enabled")
    pool = DaskPool(local_workers=1)
    pool.close()
    assert dask.config.get("distributed.worker.profile.enabled") == before


@pytest.mark.parametrize("n", [1, 2, 3, 7, 24, 96, 1000])
@pytest.mark.parametrize("workers", [1, 2, 5])
def test_a_clusters_batches_cover_the_runs_once_and_shrink_to_single_runs(n, workers):
    """Guided self-scheduling: each batch 1/(2w) of what is left, capped; the tail single runs."""
    from ftcsim.harness.campaign.pools import MAX_BATCH, DaskPool

    pool = DaskPool.__new__(DaskPool)  # the sizes need only the worker count
    pool.workers = workers
    sizes = pool.batch_sizes(n)
    assert sum(sizes) == n and min(sizes) >= 1 and max(sizes) <= MAX_BATCH
    assert all(a >= b for a, b in itertools.pairwise(sizes))  # never growing
    left = n
    for size in sizes:  # each the guided share of what was left when it was given out
        assert size == min(MAX_BATCH, -(-left // (2 * workers)))
        left -= size
    assert sizes.count(1) >= min(n, workers)  # the last round: a single run for every worker


def _records(folder):
    return {p.name: p.read_bytes() for p in sorted((folder / "records").glob("*.json"))}


@pytest.fixture(scope="module")
def one_a_task(tmp_path_factory):
    """The campaign's records flown one run a task, and its loaded campaign."""
    from ftcsim.harness.campaign.execute import manifest_of, run_campaign
    from ftcsim.harness.campaign.pools import LocalPool, PoolHandle
    from ftcsim.harness.campaign.spec import load_campaign
    from ftcsim.harness.campaign.store import CampaignStore

    folder = tmp_path_factory.mktemp("batches")
    path = write_campaign(folder, sampling={"method": "lhs", "n": 3, "seed": 11},
                          vary=[{"path": "faults[0].eta", "dist": "uniform", "low": 0.0, "high": 0.6}])  # fmt: skip
    lc = load_campaign(path)
    store = CampaignStore(folder / "one")
    store.create(manifest_of(lc, path))
    inline = InlinePool(LocalPool.batch_budget_s)  # local processes' batching: one a task
    outcome = run_campaign(lc, store, PoolHandle(lambda: inline), progress=False)
    assert outcome.ran == len(lc.runs) == 6 and inline.tasks == [1] * 6
    return lc, path, _records(folder / "one")


@pytest.mark.parametrize(
    ("budget_s", "sizes", "tasks", "ahead"),
    [
        (1e9, [4, 2], [4, 2], []),  # each batch flown whole
        (0.0, [4, 2], [4, 2, 1, 1, 1, 1], [2, 3, 4, 5]),  # one run each: the rest again, one a task
        (0.0, [6], [6, 1, 1, 1, 1, 1], [1, 2, 3, 4, 5]),
    ],
)
def test_batched_runs_store_each_record_once_as_flown_one_a_task(
    one_a_task, tmp_path, budget_s, sizes, tasks, ahead
):
    """A batch whose budget runs out gives back the rest, batched by what fitted, ahead of the
    queued batches (else the campaign ends on one worker's batch); the records are the same."""
    from ftcsim.harness.campaign.execute import manifest_of, run_campaign
    from ftcsim.harness.campaign.pools import PoolHandle
    from ftcsim.harness.campaign.store import CampaignStore

    lc, path, reference = one_a_task
    store = CampaignStore(tmp_path / "batched")
    store.create(manifest_of(lc, path))
    pool = InlinePool(budget_s, sizes)
    outcome = run_campaign(lc, store, PoolHandle(lambda: pool), progress=False)
    assert outcome.ran == 6 and not outcome.lost
    assert pool.tasks == tasks
    assert [i for i, p in enumerate(pool.priorities) if p > 0] == ahead
    assert _records(tmp_path / "batched") == reference
