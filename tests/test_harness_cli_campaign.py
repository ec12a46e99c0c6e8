"""``ftcsim campaign``: bad files, the outputs, resume after SIGKILL, backends, replay, report."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import yaml
from campaign_helpers import ROOT, InlinePool, cli, write_campaign

from ftcsim.harness.cli.main import main

SEARCH = {"metric": "post_fault.cost_J", "strategy": "npa", "budget": 10, "popsize": 2}


def _records(out: Path, sub: str = "records") -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((out / sub).glob("*.json"))}


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """One uninterrupted campaign on two local processes, with a small worst-case search."""
    folder = tmp_path_factory.mktemp("campaign")
    path = write_campaign(folder, search=SEARCH)
    out = folder / "out"
    assert main(["campaign", str(path), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    return out


# ------------------------------------------------------------------ the file


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (
            {"vary": [{"path": "faults[0].eta", "dist": "uniform", "low": 0.0, "high": 1.5}]},
            "vary[0]: run 0000",
        ),
        (
            {
                "vary": [
                    {
                        "path": "mismatch.derivatives.Cn_betta.scale",
                        "dist": "uniform",
                        "low": 0.7,
                        "high": 1.3,
                    }
                ]
            },
            "Cn_betta",
        ),
        (
            {"vary": [{"path": "initial.phi_deg", "dist": "uniform", "low": 0.0, "high": 0.1}]},
            "vary[0].path: 'initial.phi_deg' is not a field of the scenario schema",
        ),
        (
            {"vary": [{"path": "faults[3].eta", "dist": "uniform", "low": 0.0, "high": 0.1}]},
            "vary[0].path: 'faults[3].eta': the base scenario has no faults[3]",
        ),
        (
            {"vary": [{"path": "faults[0].eta", "dist": "unifrm", "low": 0.0, "high": 0.1}]},
            "vary[0].dist: 'unifrm' is not one of",
        ),
        (
            {"vary": [{"path": "faults[0].eta", "dist": "uniform", "low": 0.5, "high": 0.1}]},
            "vary[0]: high 0.1 must exceed low 0.5",
        ),
        ({"sampling": {"method": "sobol", "n": 6}}, "sampling.n: 6 is not a power of 2"),
        ({"sampling": {"method": "lhs", "n": 4.5}}, "sampling.n: input should be a valid integer"),
        ({"compare": ["npa", "nominal"]}, "compare[1]"),
        ({"scenario": "missing.yaml"}, "scenario: 'missing.yaml'"),
        ({"report": {"maps": [["faults[0].eta", "nope"]]}}, "report.maps[0][1]: 'nope'"),
        ({"search": {"budget": 8, "strategy": "ideal"}}, "search.strategy: 'ideal'"),
        ({"report": {"metric": "post_fault.cost_K"}}, "report.metric: 'post_fault.cost_K' is not"),
        ({"search": {"metric": "abs(post_fault.peaks)"}}, "search.metric: 'abs(post_fault.peaks)'"),
        ({"vary": [{"path": "seed", "dist": "uniform", "low": 0.0, "high": 0.1}]}, "seed"),
        ({"set": {"criteria.recovery.window_s": -5.0}}, "set: criteria.recovery.window_s"),
        ({"set": {"faults[3].eta": 0.5}}, "set.faults[3].eta: 'faults[3].eta': the base scenario"),
        ({"set": {"plant.type": "sdc"}}, "set.plant.type: 'plant.type' is set by the campaign"),
        (
            {"set": {"faults[0].eta": 0.5}},
            "vary[0].path: 'faults[0].eta' is also fixed by set:",
        ),
    ],
)
def test_bad_campaign_file_is_one_line_exit_2_nothing_written(tmp_path, capsys, change, expected):
    path = write_campaign(tmp_path, **change)
    out = tmp_path / "out"
    assert main(["campaign", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expected in err, err
    assert not out.exists()


# ------------------------------------------------------------------ running


def test_campaign_outputs(reference):
    manifest = json.loads((reference / "campaign.json").read_text())
    records = _records(reference)
    assert len(records) == manifest["runs"] == 16
    table = pq.read_table(reference / "results.parquet").to_pylist()
    assert [r["id"] for r in table] == sorted(Path(n).stem for n in records)
    first = json.loads(next(iter(records.values())))
    row = next(r for r in table if r["id"] == first["id"])
    assert row["faults[0].eta"] == first["values"]["faults[0].eta"]
    assert row["post_fault.cost_J"] == first["metrics"]["post_fault"]["cost_J"]
    assert row["verdict"] == first["verdict"] and row["strategy"] == first["strategy"]
    csv_lines = (reference / "results.csv").read_text().splitlines()
    assert len(csv_lines) == 17
    report = (reference / "report.md").read_text()
    for part in (
        "Pass rate per strategy",
        "Wilson",
        "Robustness maps",
        "Worst runs",
        "Worst-case search",
        "McNemar",
    ):
        assert part in report
    for fig in ("pass_rate.png", "map_0.png", "cdf.png", "search.png"):
        assert (reference / "figures" / fig).stat().st_size > 10_000
    worst = sorted((reference / "worst").glob("*.yaml"))
    assert len(worst) == 4  # 2 per strategy
    history = json.loads((reference / "search" / "history.json").read_text())
    assert len(history["order"]) == 10 and history["best"] in history["order"]


def test_a_worst_case_file_flies_the_record_again(reference, tmp_path):
    """worst/<id>.yaml is the run's exact scenario: `ftcsim run` of it gives the record's metrics."""
    path = sorted((reference / "worst").glob("*npa.yaml"))[0]
    record = json.loads((reference / "records" / f"{path.stem}.json").read_text())
    assert main(["run", str(path), "--out", str(tmp_path / "run"), "--quiet"]) == 0
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics == record["metrics"]


def test_replay_reproduces_a_record_bit_for_bit(reference, tmp_path, capsys):
    rid = "00005-sdc-npa"
    assert main(["campaign", "replay", str(reference), rid, "--out", str(tmp_path / "r")]) == 0
    assert "bit-identically" in capsys.readouterr().out
    assert (tmp_path / "r" / "metrics.json").is_file()
    best = json.loads((reference / "search" / "history.json").read_text())["best"]
    assert main(["campaign", "replay", str(reference), best]) == 0
    # a record that is not what its run gives is reported as such
    copy = tmp_path / "copy"
    subprocess.run(["cp", "-r", str(reference), str(copy)], check=True)
    rec_path = copy / "records" / f"{rid}.json"
    rec = json.loads(rec_path.read_text())
    rec["metrics"]["post_fault"]["cost_J"] *= 1.0 + 1e-15
    rec_path.write_text(json.dumps(rec, indent=1) + "\n")
    assert main(["campaign", "replay", str(copy), rid]) == 1
    assert "post_fault.cost_J" in capsys.readouterr().err


def test_a_raising_run_fails_in_the_table_and_in_every_pass_rate(monkeypatch, tmp_path, capsys):
    """Error records are rows of the table and failures in the counts, never dropped or passed."""
    from ftcsim.harness.loop import runner

    path = write_campaign(
        tmp_path,
        sampling={"method": "lhs", "n": 3, "seed": 11},
        vary=[{"path": "faults[0].eta", "dist": "uniform", "low": 0.0, "high": 0.6}],
    )
    raising = {"00000-sdc-npa", "00001-sdc-none", "00002-sdc-npa"}
    fly = runner.run_scenario

    def run_scenario(sc, *args, **kwargs):
        if sc.name.removeprefix("short-") in raising:
            raise RuntimeError("the plant fell over")
        return fly(sc, *args, **kwargs)

    monkeypatch.setattr(runner, "run_scenario", run_scenario)
    monkeypatch.setattr("ftcsim.harness.campaign.pools.open_pool", lambda *a: InlinePool())
    out = tmp_path / "out"
    assert main(["campaign", str(path), "--out", str(out), "--quiet"]) == 0
    stdout = capsys.readouterr().out

    records = {p.stem: json.loads(p.read_text()) for p in (out / "records").glob("*.json")}
    assert len(records) == 6
    assert {k for k, r in records.items() if r["status"] == "error"} == raising
    rows = {r["id"]: r for r in pq.read_table(out / "results.parquet").to_pylist()}
    assert set(rows) == set(records)  # the raising runs are rows too
    for rid in raising:
        assert rows[rid]["status"] == "error" and rows[rid]["verdict"] == "fail"
        assert rows[rid]["reasons"] == "RuntimeError: the plant fell over"
    csv_ids = [line.split(",")[0] for line in (out / "results.csv").read_text().splitlines()[1:]]
    assert sorted(csv_ids) == sorted(records)

    report = (out / "report.md").read_text()
    assert "Statuses: error 3, ok 3." in report
    for strategy in ("none", "npa"):
        mine = [r for r in records.values() if r["strategy"] == strategy]
        n = len(mine)
        passed = sum(r["verdict"] == "pass" for r in mine if r["status"] != "error")
        errors = sum(r["status"] == "error" for r in mine)
        assert n == 3 and errors >= 1
        rate = f"{passed / n:.1%}"
        assert f"| {strategy} | {n} | {passed} | {rate} |" in report, report
        assert f"{strategy}: pass {passed}/{n} = {rate}" in stdout
    none_errors = sum(records[r]["strategy"] == "none" for r in raising)
    assert f"| `status error` | {none_errors} | {len(raising) - none_errors} |" in report


def test_rerun_into_another_campaigns_folder_is_bad_input(reference, tmp_path, capsys):
    path = write_campaign(tmp_path, sampling={"method": "lhs", "n": 5, "seed": 11})
    before = _records(reference)
    assert main(["campaign", str(path), "--out", str(reference)]) == 2
    assert "holds campaign 'short' with other settings" in capsys.readouterr().err
    assert _records(reference) == before


def _run_killed(path: Path, out: Path, delay_s: float) -> None:
    proc = subprocess.Popen(
        cli("campaign", str(path), "--out", str(out), "--workers", "2", "--quiet"),
        cwd=ROOT,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    time.sleep(delay_s)
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)  # the campaign and its workers, at once
    proc.wait()


def _kill_and_resume(reference: Path, tmp_path: Path, kills: int) -> None:
    path = write_campaign(tmp_path, search=SEARCH)
    out = tmp_path / "out"
    rng = random.Random(7)
    for _ in range(kills):
        _run_killed(path, out, rng.uniform(2.0, 8.0))
        for p in (out / "records").glob("*.json"):  # whatever is stored is whole
            json.loads(p.read_text())
    res = subprocess.run(
        cli("campaign", str(path), "--out", str(out), "--workers", "2", "--quiet"),
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert res.returncode == 0, res.stderr
    assert _records(out) == _records(reference)  # every id once, each identical
    assert _records(out, "search/records") == _records(reference, "search/records")
    assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()
    assert not list((out / "records").glob(".*"))


def test_sigkill_then_resume_gives_the_uninterrupted_records(reference, tmp_path):
    _kill_and_resume(reference, tmp_path, kills=1)


@pytest.mark.nightly
def test_sigkill_at_random_moments_then_resume(reference, tmp_path):
    _kill_and_resume(reference, tmp_path, kills=4)


def test_unusable_records_are_left_out_of_the_report_then_set_aside_and_flown_again(
    reference, tmp_path, capsys
):
    """Records cut short, emptied, garbled, a folder, another run's: no traceback, one line each."""
    path = write_campaign(tmp_path, search=SEARCH)
    out = tmp_path / "out"
    subprocess.run(["cp", "-r", str(reference), str(out)], check=True)
    best = json.loads((out / "search" / "history.json").read_text())["best"]
    damage = {
        "records/00001-sdc-npa.json": lambda p: p.write_bytes(
            p.read_bytes()[: p.stat().st_size // 2]
        ),
        "records/00002-sdc-none.json": lambda p: p.write_text(""),
        "records/00003-sdc-none.json": lambda p: p.write_text("<html>not a record</html>"),
        "records/00004-sdc-npa.json": lambda p: (p.unlink(), p.mkdir()),
        f"search/records/{best}.json": lambda p: p.write_text('{"id": '),
    }
    for name, spoil in damage.items():
        spoil(out / name)
    other = out / "records" / "00005-sdc-none.json"  # whole, but the record of another run
    rec = json.loads(other.read_text())
    rec["values"]["faults[0].eta"] = 0.5
    other.write_text(json.dumps(rec, indent=1) + "\n")
    kept = {
        n: (out / n).read_bytes()
        for n in [*damage, "records/00005-sdc-none.json"]
        if (out / n).is_file()
    }

    assert main(["campaign", "report", str(out)]) == 0
    err = capsys.readouterr().err
    skipped = [line for line in err.splitlines() if line.startswith("skipped ")]
    assert sorted(line.split(":")[0] for line in skipped) == sorted(f"skipped {n}" for n in damage)
    assert "Traceback" not in err
    report = (out / "report.md").read_text()
    assert "12 of 16 runs stored and 4 unusable record files, left out" in report
    assert "Not shown: the record of its worst case" in report
    assert len((out / "results.csv").read_text().splitlines()) == 1 + 12

    assert main(["campaign", str(path), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    err = capsys.readouterr().err
    set_aside = [line for line in err.splitlines() if line.startswith("set aside ")]
    assert len(set_aside) == len(damage) + 1, err
    assert any(
        "00005-sdc-none.json as records/corrupt/00005-sdc-none.1.json: the record of "
        "another run: its values differ" in line
        for line in set_aside
    )
    assert _records(out) == _records(reference)  # flown again, bit for bit
    assert _records(out, "search/records") == _records(reference, "search/records")
    assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()
    report = (out / "report.md").read_text().replace(str(out), str(reference))
    assert report == (reference / "report.md").read_text()
    for name, data in kept.items():  # each kept as it was
        folder, rid = name.rsplit("/", 1)
        corrupt = out / folder / "corrupt" / rid.replace(".json", ".1.json")
        assert corrupt.read_bytes() == data
    assert (out / "records" / "corrupt" / "00004-sdc-npa.1.json").is_dir()


def _same_tables(reference: Path, tmp_path: Path, runs: list[tuple[str, list[str]]]) -> None:
    path = write_campaign(tmp_path, search=SEARCH)
    for name, where in runs:
        out = tmp_path / name
        assert main(["campaign", str(path), "--out", str(out), "--quiet", *where]) == 0
        assert _records(out) == _records(reference), name
        assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()
        assert (out / "search" / "history.json").read_bytes() == (
            reference / "search" / "history.json"
        ).read_bytes()


def test_a_dask_local_cluster_of_one_worker_gives_the_table_of_two_processes(reference, tmp_path):
    _same_tables(reference, tmp_path, [("dask", ["--dask-local", "1"])])


@pytest.mark.nightly
def test_one_local_process_and_a_dask_local_cluster_give_identical_tables(reference, tmp_path):
    _same_tables(
        reference, tmp_path, [("one", ["--workers", "1"]), ("dask", ["--dask-local", "2"])]
    )


@pytest.mark.nightly
def test_a_real_dask_scheduler_and_worker_on_loopback_give_identical_tables(reference, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    sched_file = tmp_path / "scheduler.json"
    procs = [
        subprocess.Popen(
            [
                "dask",
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(sched_file),
            ],
            env=env,
            cwd=ROOT,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    try:
        for _ in range(300):
            if sched_file.exists() and sched_file.stat().st_size:
                break
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        procs.append(
            subprocess.Popen(
                [
                    "dask",
                    "worker",
                    address,
                    "--nworkers",
                    "2",
                    "--nthreads",
                    "1",
                    "--no-dashboard",
                    "--host",
                    "127.0.0.1",
                ],
                env=env,
                cwd=ROOT,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
        path = write_campaign(tmp_path, search=SEARCH)
        out = tmp_path / "out"
        res = subprocess.run(
            cli("campaign", str(path), "--out", str(out), "--scheduler", address, "--quiet"),
            cwd=ROOT,
            capture_output=True,
            text=True,
            env=env,
            timeout=600,
        )
        assert res.returncode == 0, res.stderr
        assert _records(out) == _records(reference)
        assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(timeout=30)


def test_worst_case_files_are_valid_scenarios(reference):
    for path in (reference / "worst").glob("*.yaml"):
        raw = yaml.safe_load(path.read_text())
        assert raw["name"].startswith("short-")


def test_a_larger_search_budget_reuses_every_record(reference, tmp_path):
    """The search is not in the records' digest: the Monte-Carlo and earlier candidates stay."""
    out = tmp_path / "out"
    subprocess.run(["cp", "-r", str(reference), str(out)], check=True)
    path = write_campaign(tmp_path, search={**SEARCH, "budget": 15})
    assert main(["campaign", str(path), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    assert _records(out) == _records(reference)
    before = _records(reference, "search/records")
    after = _records(out, "search/records")
    assert len(after) == 15 and all(after[k] == v for k, v in before.items())
