"""Resume: a plan may grow what is stored but never change it; error records can be retried;
both executors retry a run whose worker died by the same rule."""
import pytest
import json
import os
import tempfile
import warnings

from arso_bench.cli.main import main
from arso_bench.harness.executors import DaskExecutor, LocalExecutor, WORKER_DIED, WORKER_RETRIES
from arso_bench.harness.plan import plan
from arso_bench.harness.store import Store
from arso_bench.harness.record import failed


def _argv(directory, *, budget="30", seeds="2"):
    return ["run", "--optimizers", "arso", "--problems", "oscillator", "--params", "1",
            "--seeds", seeds, "--budget", budget, "--jobs", "1", "--out", str(directory),
            "--quiet"]


def _records(directory):
    return [json.loads(line) for line in (directory / "runs.jsonl").read_text().splitlines()]


@pytest.mark.slow
def test_resume_with_another_plan_is_refused_in_one_line(tmp_path, capsys):
    directory = tmp_path / "store"
    assert main(_argv(directory)) == 0
    before = (directory / "runs.jsonl").read_bytes()
    capsys.readouterr()
    assert main(_argv(directory, budget="3000") + ["--resume"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("arso-bench: error: ")
    assert "holds 2 runs this plan does not have (budget 30 where this plan has 3000)" in err
    assert "--budget 30" in err  # the stored plan's own command
    assert (directory / "runs.jsonl").read_bytes() == before


@pytest.mark.slow
def test_resume_may_add_seeds(tmp_path):
    directory = tmp_path / "store"
    assert main(_argv(directory)) == 0
    assert main(_argv(directory, seeds="3") + ["--resume"]) == 0
    records = _records(directory)
    assert len(records) == 3 and len({r["seed"] for r in records}) == 3
    assert {r["budget"] for r in records} == {30}


def _store_with_one_error(directory):
    """The two-run plan of _argv stored, the first as an error (as a transient cause would)."""
    specs = list(plan(["oscillator"], [("arso", {})], [1], 2, 30))
    with Store(directory, writable=True) as store:
        store.append(*failed(specs[0], "OSError: a transient cause"))
    return specs


@pytest.mark.slow
def test_retry_errors_runs_them_again_and_the_new_record_supersedes(tmp_path):
    directory = tmp_path / "store"
    specs = _store_with_one_error(directory)
    assert main(_argv(directory) + ["--resume"]) == 0
    assert Store(directory).errors == {specs[0].run_id}  # kept without --retry-errors
    assert main(_argv(directory) + ["--resume", "--retry-errors"]) == 0
    lines = _records(directory)
    assert [r["run_id"] for r in lines] == [specs[0].run_id, specs[1].run_id, specs[0].run_id]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a retry is not a duplicate
        store = Store(directory)
    assert not store.errors and len(store.records) == 2
    assert all(r["status"] in ("budget", "done") for r in store.records)
    sessions = json.loads((directory / "sweep.json").read_text())["sessions"]
    assert sessions[-1]["retried"] == 1 and sessions[-1]["runs_done"] == 1


def test_retry_errors_goes_with_resume(tmp_path, capsys):
    assert main(_argv(tmp_path / "store") + ["--retry-errors"]) == 2
    assert "--retry-errors goes with --resume" in capsys.readouterr().err


def _attempts(spec):
    # Workers fork from a forkserver that may predate the test: no environment, a fixed name.
    return os.path.join(tempfile.gettempdir(), f"arso-bench-test-attempts-{spec.run_id}")


def die_and_count(spec):
    """A worker task that notes each attempt, then dies as a crash in compiled code would."""
    with open(_attempts(spec), "a") as f:
        f.write("attempt\n")
    os._exit(3)


def test_local_executor_retries_a_dying_run_by_the_shared_rule():
    spec = list(plan(["oscillator"], [("arso", {})], [1], 1, 30, entropy=os.getpid()))[0]
    attempts = _attempts(spec)
    try:
        with LocalExecutor(1, [], task=die_and_count) as executor:
            [(_, record, _)] = list(executor.results([spec]))
        assert record["status"] == "error" and record["message"] == WORKER_DIED
        with open(attempts) as f:
            assert f.read().count("attempt") == 1 + WORKER_RETRIES
    finally:
        os.remove(attempts)


def test_dask_cluster_applies_the_same_rule():
    with DaskExecutor(1) as executor:
        allowed = executor._client.run_on_scheduler(
            lambda dask_scheduler: dask_scheduler.allowed_failures)
    assert allowed == WORKER_RETRIES
