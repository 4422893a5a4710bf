"""The same specs on a real Dask cluster give the same records as the local executor."""
import pytest
import json
import logging

from distributed import LocalCluster

from arso_bench.harness.executors import DaskExecutor
from arso_bench.harness.store import Store
from arso_bench.harness.sweep import sweep

from sweeps import BAD, comparable, comparable_trace, read_lines, small_plan



@pytest.mark.slow
def test_dask_records_equal_local_ones(local_store, tmp_path):
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=logging.ERROR)
    try:
        with Store(tmp_path / "store", writable=True) as store:
            log = sweep(small_plan() + [BAD], store,
                        DaskExecutor(2, scheduler=cluster.scheduler_address),
                        session={"command": "test"}, quiet=True)
    finally:
        cluster.close()
    assert log["runs_done"] == len(small_plan()) + 1
    by_id = lambda rows, f: {r["run_id"]: f(r) for r in rows}
    dask_runs = read_lines(tmp_path / "store" / "runs.jsonl")
    local_runs = read_lines(local_store / "runs.jsonl")
    assert by_id(dask_runs, comparable) == by_id(local_runs, comparable)
    dask_traces = read_lines(tmp_path / "store" / "traces.jsonl")
    local_traces = read_lines(local_store / "traces.jsonl")
    assert by_id(dask_traces, comparable_trace) == by_id(local_traces, comparable_trace)
    facts = lambda d: json.loads((d / "problems.json").read_text())
    assert facts(tmp_path / "store") == facts(local_store)
