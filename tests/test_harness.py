"""The harness end to end on a small sweep: plan, local executor, store, resume after a kill,
repair of a cut-off line, and a report rebuilt from the store alone."""
import gzip
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from importlib import metadata

import pytest

from arso_bench.cli.main import main
from arso_bench.harness.executors import LocalExecutor, work
from arso_bench.harness.plan import RunSpec, plan, seeds
from arso_bench.harness.store import Store, StoreError

from sweeps import BAD, BUDGET, OPTIMIZERS, read_lines, small_plan

def test_plan_specs_are_frozen_and_seeded_from_one_tree():
    specs = small_plan()
    assert len(specs) == 2 * 2 * 2 and len({s.run_id for s in specs}) == len(specs)
    assert {s.seed for s in specs} == set(seeds(2))
    assert [s.run_id for s in specs] == [s.run_id for s in small_plan()]
    assert all(RunSpec.from_dict(s.as_dict()) == s for s in specs)
    # More seeds extend the plan without changing the runs it had.
    assert {s.run_id for s in specs} < {s.run_id for s in plan(["oscillator"], OPTIMIZERS,
                                                                [1, 2], 3, BUDGET)}
    with pytest.raises(AttributeError):
        specs[0].seed = 1


def crash_on_seed_7(spec):
    """A worker task that dies, as a crash in compiled code would, on runs with seed 7."""
    if spec.seed == 7:
        os._exit(3)
    return work(spec)


@pytest.mark.slow
def test_worker_death_is_recorded_and_the_sweep_goes_on():
    crasher = RunSpec("oscillator", "arso", (), 2, 7, BUDGET)
    specs = small_plan()[:2] + [crasher] + small_plan()[2:4]
    with LocalExecutor(2, ["oscillator"], task=crash_on_seed_7) as executor:
        out = {spec.run_id: record for spec, record, _ in executor.results(specs)}
    assert set(out) == {s.run_id for s in specs}
    assert out[crasher.run_id]["status"] == "error"
    assert "died" in out[crasher.run_id]["message"]
    assert all(out[s.run_id]["status"] != "error" for s in specs if s != crasher)


def test_local_sweep_records_every_run_and_the_error(local_store):
    records = read_lines(local_store / "runs.jsonl")
    traces = read_lines(local_store / "traces.jsonl")
    assert [r["run_id"] for r in records] == [t["run_id"] for t in traces]
    assert {r["run_id"] for r in records} == {s.run_id for s in small_plan() + [BAD]}
    for r in records:
        assert RunSpec.from_dict(r).run_id == r["run_id"]
        assert r["versions"]["arso-bench"]
        assert {k: r["versions"][k] for k in ("numpy", "scipy", "cma")} == \
            {k: metadata.version(k) for k in ("numpy", "scipy", "cma")}
    bad = next(r for r in records if r["run_id"] == BAD.run_id)
    assert bad["status"] == "error" and "OptionError" in bad["message"]
    good = [r for r in records if r["run_id"] != BAD.run_id]
    assert all(r["status"] in ("budget", "done") and r["evaluations"] <= BUDGET for r in good)
    assert all(len(r["lambdas"]) == r["N"] and r["score"] < 0 for r in good)


@pytest.mark.slow
def test_report_is_rebuilt_identically_from_the_files(local_store, tmp_path):
    copy = tmp_path / local_store.name
    copy.mkdir()
    for name in ("runs.jsonl", "traces.jsonl", "sweep.json", "problems.json"):
        shutil.copy(local_store / name, copy / name)
    assert main(["report", str(copy)]) == 0
    for name in ("summary.csv", "report.md"):
        assert (copy / name).read_text() == (local_store / name).read_text()
    text = (copy / "report.md").read_text()
    assert "Table 1a analog" in text and "Table 1b analog" in text and "## Errors" in text
    pngs = sorted(p.name for p in (copy / "figures").glob("*.png"))
    assert pngs == sorted(p.name for p in (local_store / "figures").glob("*.png"))
    # Five per problem, eight of record (no critical difference: fewer than 3 optimizers).
    assert len([p for p in pngs if not p.startswith("record-")]) == 5
    assert len([p for p in pngs if p.startswith("record-")]) == 8
    assert "## Which method, and how sure" in text and "## Statistics of record" in text


def test_cut_off_last_line_is_repaired(local_store, tmp_path):
    directory = tmp_path / "store"
    shutil.copytree(local_store, directory)
    runs = directory / "runs.jsonl"
    whole = runs.read_bytes()
    with open(runs, "ab") as f:
        f.write(b'{"schema": "arso-bench/run/1", "run_id": "0123')
    with pytest.warns(UserWarning, match="cut off"):
        read_only = Store(directory)
    assert read_only.records == read_lines(local_store / "runs.jsonl")
    assert runs.read_bytes() != whole  # a reader does not touch the file
    with pytest.warns(UserWarning, match="cut off"):
        Store(directory, writable=True).close()
    assert runs.read_bytes() == whole
    # A whole last record that lost only its newline is kept.
    runs.write_bytes(whole[:-1])
    with pytest.warns(UserWarning, match="newline"):
        Store(directory, writable=True).close()
    assert runs.read_bytes() == whole


def test_compressed_traces_are_read_as_they_are(local_store, tmp_path):
    directory = tmp_path / "store"
    shutil.copytree(local_store, directory)
    traces = directory / "traces.jsonl"
    (directory / "traces.jsonl.gz").write_bytes(gzip.compress(traces.read_bytes()))
    traces.unlink()
    assert Store(directory).traces == Store(local_store).traces
    with pytest.raises(StoreError, match="decompress it to add runs"):
        Store(directory, writable=True)


def test_foreign_file_is_refused_with_one_line(tmp_path, capsys):
    (tmp_path / "runs.jsonl").write_text('{"hello": "world"}\n')
    with pytest.raises(StoreError, match="line 1"):
        Store(tmp_path)
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("arso-bench: error:")


def test_existing_store_needs_resume(local_store, tmp_path, capsys):
    directory = tmp_path / "store"
    shutil.copytree(local_store, directory)
    argv = ["run", "--optimizers", "arso", "--problems", "oscillator", "--params", "1",
            "--seeds", "1", "--budget", "10", "--out", str(directory), "--quiet"]
    assert main(argv) == 2
    assert "--resume" in capsys.readouterr().err


@pytest.mark.process
@pytest.mark.slow
def test_resume_after_sigkill_loses_and_duplicates_nothing(tmp_path):
    directory = tmp_path / "store"
    names = ",".join(dict.fromkeys(name for name, _ in OPTIMIZERS))
    argv = [sys.executable, "-P", "-m", "arso_bench", "run", "--optimizers", names,
            "--problems", "oscillator", "--params", "1-2", "--seeds", "4", "--budget", "5000",
            "--option", "arso:F=100000", "--jobs", "2", "--out", str(directory), "--quiet"]
    # A session of its own, so that the workers it leaves behind can be cleaned up by group.
    victim = subprocess.Popen(argv, start_new_session=True, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    runs = directory / "runs.jsonl"
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and victim.poll() is None:
            if runs.exists() and runs.read_bytes().count(b"\n") >= 3:
                break
            time.sleep(0.02)
        assert victim.poll() is None, "the sweep ended before it could be killed"
        victim.send_signal(signal.SIGKILL)
        victim.wait()
    finally:
        try:
            os.killpg(victim.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    expected = {s.run_id for s in plan(["oscillator"], [(n, {"F": 100000} if n == "arso" else {})
                                                         for n in names.split(",")],
                                       [1, 2], 4, 5000)}
    before = runs.read_bytes()
    assert 3 <= before.count(b"\n") < len(expected)
    # Resumed in this process, whose forkserver has the kernels compiled already.
    assert main(argv[4:] + ["--resume"]) == 0
    after = runs.read_bytes()
    assert after.startswith(before.rpartition(b"\n")[0])
    records = read_lines(runs)
    assert len(records) == len(expected) == len({r["run_id"] for r in records})
    assert {r["run_id"] for r in records} == expected
    traces = read_lines(directory / "traces.jsonl")
    assert sorted(t["run_id"] for t in traces) == sorted(expected)
    sessions = json.loads((directory / "sweep.json").read_text())["sessions"]
    assert sessions[-1]["runs_done_before"] + sessions[-1]["runs_done"] == len(expected)
