"""Faults in a sweep: an optimizer plugin that raises (in one run, or in all), a Dask worker
killed, a store that can no longer be written; and the same sweep run serially, in parallel
and on a Dask cluster that loses a worker gives the same records."""
import logging
import os
import resource
import shutil
import signal
import subprocess
import sys
import threading
import time
import warnings
from contextlib import contextmanager

import pytest
from distributed import Client, LocalCluster

from arso_bench.cli.main import main
from arso_bench.harness.executors import DaskExecutor, LocalExecutor
from arso_bench.harness.plan import RunSpec
from arso_bench.harness.store import Store, StoreError
from arso_bench.harness.sweep import sweep
from arso_bench.harness.record import failed
from arso_bench.report.build import build

from commands import said
from sweeps import BAD, comparable, comparable_trace, read_lines, small_plan


FLAKY = '''
"""An optimizer that raises after five evaluations at N = 2."""
from arso_bench import Optimizer


class Flaky(Optimizer):
    name = "flaky"

    def _run(self, objective, start, rng):
        for _ in range(5):
            objective.score(start + rng.normal(scale=0.01, size=start.size))
        if start.size == 2:
            raise FloatingPointError("diverged at N = 2")
'''


@pytest.mark.process
@pytest.mark.slow
def test_optimizer_raising_mid_run_is_an_error_record_and_the_sweep_goes_on(tmp_path):
    site = tmp_path / "site"
    info = site / "flaky-0.1.dist-info"
    info.mkdir(parents=True)
    (site / "flaky_optimizer.py").write_text(FLAKY)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: flaky\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[arso_bench.optimizers]\n"
                                           "flaky = flaky_optimizer:Flaky\n")
    path = os.pathsep.join(filter(None, [str(site), os.environ.get("PYTHONPATH")]))
    out = subprocess.run(
        [sys.executable, "-P", "-m", "arso_bench", "run", "--optimizers", "flaky,arso",
         "--problems", "oscillator", "--params", "1,2", "--seeds", "1", "--budget", "100",
         "--jobs", "1", "--out", str(tmp_path / "store")],
        env={**os.environ, "PYTHONPATH": path}, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and said(out.stderr) == [], out.stderr
    assert out.stdout.startswith("4 runs done (1 errors)")
    records = {(r["optimizer"], r["N"]): r for r in read_lines(tmp_path / "store" / "runs.jsonl")}
    assert len(records) == 4
    bad = records.pop(("flaky", 2))
    assert bad["status"] == "error" and bad["message"] == "FloatingPointError: diverged at N = 2"
    assert bad["evaluations"] == 5 and len(bad["lambdas"]) == 2
    assert bad["versions"]["flaky"] == "0.1"
    assert all(r["status"] in ("budget", "done") for r in records.values())
    report = (tmp_path / "store" / "report.md").read_text()
    assert "| flaky | 1 | FloatingPointError: diverged at N = 2 |" in report


@pytest.mark.slow
def test_report_of_a_sweep_whose_every_run_failed_warns_nothing(local_store, tmp_path):
    with Store(tmp_path, writable=True) as store:
        for spec in small_plan():
            store.append(*failed(spec, "RuntimeError: every run fails"))
    shutil.copy(local_store / "problems.json", tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        build(tmp_path)
    assert "| RuntimeError: every run fails |" in (tmp_path / "report.md").read_text()


def by_id(path, f):
    return {r["run_id"]: f(r) for r in read_lines(path)}


def assert_same_sweep(directory, reference):
    assert by_id(directory / "runs.jsonl", comparable) == \
        by_id(reference / "runs.jsonl", comparable)
    assert by_id(directory / "traces.jsonl", comparable_trace) == \
        by_id(reference / "traces.jsonl", comparable_trace)


def test_serial_sweep_equals_the_parallel_one(local_store, tmp_path):
    with Store(tmp_path / "store", writable=True) as store:
        log = sweep(small_plan() + [BAD], store, LocalExecutor(1, ["oscillator"]),
                    session={"command": "test"}, quiet=True)
    assert log["complete"] and log["runs_done"] == len(small_plan()) + 1
    assert_same_sweep(tmp_path / "store", local_store)


def kill_a_busy_worker(client, pids, killed):
    """SIGKILL the first worker seen with a run in flight; its runs go in ``killed``."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        busy = {w: keys for w, keys in client.processing().items() if keys}
        if busy:
            worker = min(busy)
            killed.extend(busy[worker])
            os.kill(pids[worker], signal.SIGKILL)
            return
        time.sleep(0.005)


@pytest.mark.slow
@pytest.mark.alone
def test_dask_worker_killed_mid_sweep_loses_no_run(local_store, tmp_path):
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=logging.CRITICAL)
    killed = []
    try:
        with Client(cluster) as client:
            pids = client.run(os.getpid)
            killer = threading.Thread(target=kill_a_busy_worker, args=(client, pids, killed))
            killer.start()
            with Store(tmp_path / "store", writable=True) as store:
                log = sweep(small_plan() + [BAD], store,
                            DaskExecutor(2, scheduler=cluster.scheduler_address),
                            session={"command": "test"}, quiet=True)
            killer.join()
    finally:
        cluster.close()
    assert killed and all(key.startswith("run-") for key in killed)
    assert log["complete"] and log["runs_done"] == len(small_plan()) + 1
    assert_same_sweep(tmp_path / "store", local_store)


@contextmanager
def disk_that_can_fill():
    """Within, ``fill_the_disk`` works: the signal a write past the limit would send is
    ignored, so the write fails with EFBIG as on a full disk; the limit is lifted after."""
    limits = resource.getrlimit(resource.RLIMIT_FSIZE)
    handler = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, limits)
        signal.signal(signal.SIGXFSZ, handler)


def fill_the_disk(directory, room=0):
    """No write of this process may take a file of the store more than ``room`` bytes
    further (RLIMIT_FSIZE; the workers, forked before, are not limited)."""
    size = min(os.path.getsize(directory / name) for name in ("runs.jsonl", "traces.jsonl"))
    resource.setrlimit(resource.RLIMIT_FSIZE,
                       (size + room, resource.getrlimit(resource.RLIMIT_FSIZE)[1]))


def replace_by_a_file(directory):
    os.rename(directory, directory.with_name("moved"))
    directory.write_text("a file where the store was\n")


@pytest.mark.parametrize("fault, where, says", [
    (replace_by_a_file, "moved", "was moved, removed or replaced during the sweep"),
    (fill_the_disk, "store", "traces.jsonl: File too large"),
], ids=["store-replaced-by-a-file", "disk-full"])
def test_store_that_cannot_be_written_stops_the_sweep_with_one_line(fault, where, says,
                                                                    tmp_path, capsys):
    directory = tmp_path / "store"
    argv = ["run", "--optimizers", "arso", "--problems", "oscillator", "--params", "1,2",
            "--seeds", "2", "--budget", "50000", "--option", "arso:F=1000000", "--jobs", "1",
            "--out", str(directory), "--quiet"]
    runs = directory / "runs.jsonl"

    def after_the_first_run():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if runs.exists() and runs.read_bytes().count(b"\n") >= 1:
                return fault(directory)
            time.sleep(0.002)

    thread = threading.Thread(target=after_the_first_run)
    with disk_that_can_fill():
        thread.start()
        try:
            assert main(argv) == 2
        finally:
            thread.join()
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("arso-bench: error: ") and says in err[0], err
    # What was stored before the fault is whole, and is all that is said to be stored.
    stored = read_lines(tmp_path / where / "runs.jsonl")
    assert 1 <= len(stored) < 4 and f"{len(stored)} runs" in err[0]
    traces = read_lines(tmp_path / where / "traces.jsonl")
    assert [t["run_id"] for t in traces] == [r["run_id"] for r in stored]


def test_short_write_is_an_error_and_its_cut_off_line_is_dropped_later(tmp_path):
    first, second = (failed(RunSpec("oscillator", "arso", (), 1, seed, 10), "placeholder")
                     for seed in (1, 2))
    with Store(tmp_path, writable=True) as store:
        store.append(*first)
        with disk_that_can_fill():
            fill_the_disk(tmp_path, room=10)
            with pytest.raises(StoreError, match="traces.jsonl: short write"):
                store.append(*second)
        assert store.records == [first[0]]
    with pytest.warns(UserWarning, match="traces.jsonl: the last line was cut off"):
        reopened = Store(tmp_path, writable=True)
    with reopened:
        assert reopened.records == [first[0]] and list(reopened.traces) == [first[0]["run_id"]]
