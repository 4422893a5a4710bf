"""The store's files directly, without a sweep: what a line must be, the repair of a cut-off
last line, superseded errors, orphan traces, the lock, and the JSON files beside the runs."""
import gzip
import lzma
import json
import os
import resource
import signal
import warnings

import pytest

from arso_bench.harness.plan import RunSpec
from arso_bench.harness.store import read_records, Store, StoreError
from arso_bench.harness.record import RUN_SCHEMA, TRACE_SCHEMA, failed


def run(seed, status="error"):
    """A (record, trace) pair of the store's schemas, without running anything."""
    record, trace = failed(RunSpec("oscillator", "arso", (), 1, seed, 10), "placeholder")
    return {**record, "status": status}, trace


def line(obj) -> bytes:
    return (json.dumps(obj, separators=(",", ":")) + "\n").encode()


def write_store(directory, records, traces=()):
    directory.mkdir(exist_ok=True)
    (directory / "runs.jsonl").write_bytes(b"".join(map(line, records)))
    (directory / "traces.jsonl").write_bytes(b"".join(map(line, traces)))


def quietly(make):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return make()


def test_append_writes_compact_lines_trace_first_and_files_of_mode_644(tmp_path):
    (r1, t1), (r2, t2) = run(1), run(2, "done")
    umask = os.umask(0o022)
    try:
        with quietly(lambda: Store(tmp_path / "a" / "b", writable=True)) as store:
            store.append(r1, t1)
            store.append(r2, t2)
            assert store.records == [r1, r2] and store.traces == {r1["run_id"]: t1,
                                                                  r2["run_id"]: t2}
            assert store.done == {r1["run_id"], r2["run_id"]} and store.errors == {r1["run_id"]}
    finally:
        os.umask(umask)
    directory = tmp_path / "a" / "b"
    assert (directory / "runs.jsonl").read_bytes() == line(r1) + line(r2)
    assert (directory / "traces.jsonl").read_bytes() == line(t1) + line(t2)
    for name in ("runs.jsonl", "traces.jsonl"):
        assert (directory / name).stat().st_mode & 0o777 == 0o644
    reread = quietly(lambda: Store(directory))
    assert reread.records == [r1, r2] and reread.errors == {r1["run_id"]}


def test_a_retry_supersedes_its_error_on_append_and_on_reading(tmp_path):
    error, trace = run(1)
    retry = {**error, "status": "done", "message": None}
    with quietly(lambda: Store(tmp_path, writable=True)) as store:
        store.append(error, trace)
        assert store.errors == {error["run_id"]}
        store.errors.clear()  # a copy: the store's own set is untouched
        assert store.errors == {error["run_id"]}
        store.append(retry, trace)
        assert store.records == [retry] and store.errors == set()
        # An error again after the retry is an error again.
        store.append(error, trace)
        assert store.errors == {error["run_id"]}
    # Reading: the later record supersedes the error, and an error never supersedes.
    write_store(tmp_path, [error, retry])
    assert quietly(lambda: Store(tmp_path)).records == [retry]
    assert quietly(lambda: Store(tmp_path)).errors == set()
    write_store(tmp_path, [error, error, retry])
    store = quietly(lambda: Store(tmp_path))
    assert store.records == [retry] and store.errors == set()


def test_duplicate_records_are_counted_and_the_first_is_kept(tmp_path):
    (r1, _), (r2, _) = run(1, "done"), run(2, "budget")
    later = {**r1, "J": [0.5]}
    write_store(tmp_path, [r1, r2, later, later])
    with pytest.warns(UserWarning, match=r"runs.jsonl: 2 duplicate run records ignored$") as w:
        store = Store(tmp_path)
    assert store.records == [r1, r2]
    assert w[0].filename == __file__  # told where the store was opened


def test_orphan_traces_are_dropped_by_a_writer_only(tmp_path):
    (r1, t1), (_, t2) = run(1, "done"), run(2, "done")
    write_store(tmp_path, [r1], [t2, t1])
    traces = tmp_path / "traces.jsonl"
    before = traces.read_bytes()
    assert quietly(lambda: Store(tmp_path)).traces == {r1["run_id"]: t1}
    assert traces.read_bytes() == before
    with quietly(lambda: Store(tmp_path, writable=True)) as store:
        assert store.traces == {r1["run_id"]: t1}
        assert traces.read_bytes() == line(t1)
        # The append descriptor follows the rewritten file.
        r3, t3 = run(3, "done")
        store.append(r3, t3)
    assert traces.read_bytes() == line(t1) + line(t3)
    assert not traces.with_suffix(".jsonl.tmp").exists()
    # With no orphan the file is left as it is (same inode).
    inode = traces.stat().st_ino
    quietly(lambda: Store(tmp_path, writable=True)).close()
    assert traces.stat().st_ino == inode


def test_a_cut_off_last_line_is_dropped_or_completed_by_a_writer(tmp_path):
    (r1, _), (r2, _) = run(1, "done"), run(2, "done")
    runs = tmp_path / "runs.jsonl"
    write_store(tmp_path, [r1])
    whole = runs.read_bytes()
    runs.write_bytes(whole + line(r2)[:30])
    with pytest.warns(UserWarning, match=r"runs.jsonl: the last line was cut off \(an "
                      r"interrupted write\); ignored it \(read-only\)$") as w:
        assert read_records(runs) == [r1]
    assert w[0].filename == __file__  # told where the file was read
    assert runs.read_bytes() == whole + line(r2)[:30]
    with pytest.warns(UserWarning, match=r"cut off \(an interrupted write\); dropped it$"):
        assert read_records(runs, repair=True) == [r1]
    assert runs.read_bytes() == whole
    runs.write_bytes(whole + line(r2)[:-1])
    with pytest.warns(UserWarning, match=r"ignored it \(read-only\)$"):
        assert read_records(runs) == [r1, r2]
    with pytest.warns(UserWarning, match=r"cut off \(an interrupted write\); completed its "
                      r"newline$"):
        assert read_records(runs, repair=True) == [r1, r2]
    assert runs.read_bytes() == whole + line(r2)
    assert quietly(lambda: read_records(runs)) == [r1, r2]


def test_lines_that_are_not_records_of_the_schema_are_refused_with_their_number(tmp_path):
    (r1, t1) = run(1, "done")
    path = tmp_path / "runs.jsonl"
    no_J = {k: v for k, v in r1.items() if k != "J"}
    for bad in (t1, no_J, {**r1, "run_id": 7}, [r1], b"\xff\n", b"not json\n"):
        path.write_bytes(line(r1) + (bad if isinstance(bad, bytes) else line(bad)))
        with pytest.raises(StoreError, match=rf"^{path}, line 2: not an arso-bench record "
                           rf"\({RUN_SCHEMA}\); refusing a foreign or damaged file$"):
            read_records(path)
    # A trace is a record of the trace schema, which needs only its run_id.
    path.write_bytes(line({"schema": TRACE_SCHEMA, "run_id": "x"}))
    assert read_records(path, TRACE_SCHEMA) == [{"schema": TRACE_SCHEMA, "run_id": "x"}]
    path.write_bytes(line(r1))
    with pytest.raises(StoreError, match="line 1"):
        read_records(path, TRACE_SCHEMA)


def test_a_last_line_is_a_cut_off_record_only_if_it_begins_as_one(tmp_path):
    path = tmp_path / "runs.jsonl"
    head = f'{{"schema":"{RUN_SCHEMA}"'
    # Spaces a writer might put aside, up to sixteen within the head, still begin a record.
    spaced = '{ "schema" :  "' + RUN_SCHEMA + '"'
    for tail in ("{", head[:5], head, head + ',"run_id":"01', '{  "sch',
                 " " * 16 + head[:-1]):
        path.write_text(tail)
        with pytest.warns(UserWarning, match="cut off"):
            assert read_records(path) == []
    path.write_text(spaced + ', "run_id": "0')
    with pytest.warns(UserWarning, match="cut off"):
        assert read_records(path) == []
    # Beyond those sixteen the head is not looked at.
    path.write_text(" " * 17 + head[:-1] + "X")
    with pytest.warns(UserWarning, match="cut off"):
        assert read_records(path) == []
    for tail in ('{"hello"', f'{{"schema":"{TRACE_SCHEMA}"', "x", " " * 16 + head[:-1] + "X",
                 '{"schema":"arso-bench/run/12"'):
        path.write_text(tail)
        with pytest.raises(StoreError, match=r", line 1: not an arso-bench record"):
            read_records(path)
    path.write_text(f'{{"schema":"{TRACE_SCHEMA}"')
    with pytest.warns(UserWarning, match="cut off"):
        assert read_records(path, TRACE_SCHEMA) == []


def test_files_that_cannot_be_read_are_one_store_error(tmp_path):
    assert read_records(tmp_path / "absent.jsonl") == []
    with pytest.raises(StoreError, match=r"^cannot read .*: Is a directory$"):
        read_records(tmp_path)
    (tmp_path / "t.jsonl.gz").write_bytes(b"not gzip at all")
    with pytest.raises(StoreError, match="cannot read .*t.jsonl.gz: Not a gzipped file"):
        read_records(tmp_path / "t.jsonl.gz")
    (tmp_path / "t.jsonl.gz").write_bytes(gzip.compress(b"x" * 100)[:-12])
    with pytest.raises(StoreError, match="the compressed file is damaged$"):
        read_records(tmp_path / "t.jsonl.gz")


def test_compressed_traces_are_read_and_refused_for_writing(tmp_path):
    r1, t1 = run(1, "done")
    write_store(tmp_path, [r1])
    (tmp_path / "traces.jsonl").unlink()
    (tmp_path / "traces.jsonl.gz").write_bytes(gzip.compress(line(t1)))
    store = quietly(lambda: Store(tmp_path))
    assert store.traces_path.name == "traces.jsonl.gz" and store.traces == {r1["run_id"]: t1}
    with pytest.raises(StoreError, match=r"traces.jsonl.gz is compressed: decompress it to "
                       r"add runs to the store$"):
        Store(tmp_path, writable=True)
    # No traces file at all: no traces.
    (tmp_path / "traces.jsonl.gz").unlink()
    assert quietly(lambda: Store(tmp_path)).traces == {}


@pytest.mark.parametrize("suffix, pack", [(".gz", gzip.compress), (".xz", lzma.compress)])
def test_compressed_records_are_read_and_refused_for_writing(tmp_path, suffix, pack):
    r1, t1 = run(1, "done")
    r2, _ = run(2, "budget")
    write_store(tmp_path, [r1, r2], [t1])
    plain = quietly(lambda: Store(tmp_path)).records
    for name in ("runs.jsonl", "traces.jsonl"):
        (tmp_path / f"{name}{suffix}").write_bytes(pack((tmp_path / name).read_bytes()))
        (tmp_path / name).unlink()
    store = quietly(lambda: Store(tmp_path))
    assert store.runs_path.name == f"runs.jsonl{suffix}" and store.records == plain
    assert store.traces_path.name == f"traces.jsonl{suffix}"
    assert store.traces == {r1["run_id"]: t1}
    with pytest.raises(StoreError, match=rf"runs.jsonl\{suffix} is compressed: decompress it "
                       r"to add runs to the store$"):
        Store(tmp_path, writable=True)
    (tmp_path / f"t.jsonl{suffix}").write_bytes(pack(b"x" * 100)[:-12])
    with pytest.raises(StoreError, match="the compressed file is damaged$"):
        read_records(tmp_path / f"t.jsonl{suffix}")


def test_opening_refuses_a_directory_that_is_no_store_or_is_locked(tmp_path):
    with pytest.raises(StoreError, match=r"holds no runs.jsonl: not a store$"):
        Store(tmp_path)
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(StoreError, match=r"^cannot create the store .*file/store: Not a "
                       r"directory$"):
        Store(blocker / "store", writable=True)
    with Store(tmp_path / "s", writable=True) as first:
        with pytest.raises(StoreError, match=r"^another sweep is writing to .*s$"):
            Store(tmp_path / "s", writable=True)
        assert first._fds == [first._runs_fd, first._traces_fd]
    assert first._fds == []
    # After close the lock is free again.
    Store(tmp_path / "s", writable=True).close()
    (tmp_path / "ro").mkdir()
    (tmp_path / "ro" / "runs.jsonl").write_bytes(b"")
    os.chmod(tmp_path / "ro" / "runs.jsonl", 0o444)
    if os.access(tmp_path / "ro" / "runs.jsonl", os.W_OK):  # root writes anyway
        return
    with pytest.raises(StoreError, match=r"^cannot write .*runs.jsonl: Permission denied$"):
        Store(tmp_path / "ro", writable=True)


def test_append_refuses_a_read_only_store_and_a_moved_file(tmp_path):
    r1, t1 = run(1)
    write_store(tmp_path / "s", [r1], [t1])
    with pytest.raises(StoreError, match=r"s is open read-only$"):
        quietly(lambda: Store(tmp_path / "s")).append(*run(2))
    for moved in ("traces.jsonl", "runs.jsonl"):
        with quietly(lambda: Store(tmp_path / "s", writable=True)) as store:
            os.rename(tmp_path / "s" / moved, tmp_path / "elsewhere")
            with pytest.raises(StoreError, match=rf"{moved} was moved, removed or replaced "
                               r"during the sweep; 1 runs were stored before"):
                store.append(*run(2))
            os.rename(tmp_path / "elsewhere", tmp_path / "s" / moved)
            assert store.records == [r1]


def test_json_files_beside_the_runs(tmp_path):
    store = Store(tmp_path / "s", writable=True)
    with store:
        assert store.read_json("sweep.json") is None
        store.write_json("sweep.json", {"sessions": [{"x": 1.5}]})
        assert (tmp_path / "s" / "sweep.json").read_text() == \
            '{\n "sessions": [\n  {\n   "x": 1.5\n  }\n ]\n}\n'
        assert store.read_json("sweep.json") == {"sessions": [{"x": 1.5}]}
        store.write_text("figures/a.txt", "text")
        assert (tmp_path / "s" / "figures" / "a.txt").read_text() == "text"
        assert sorted(p.name for p in (tmp_path / "s").rglob("*.tmp")) == []
        # Any object for other names; sweep.json must hold its list of sessions.
        store.write_json("problems.json", {"oscillator": {}})
        assert store.read_json("problems.json") == {"oscillator": {}}
        for text in ('{"sessions": {}}', "[]", '{"other": []}'):
            (tmp_path / "s" / "sweep.json").write_text(text)
            with pytest.raises(StoreError, match=r"sweep.json is not this store's sweep.json; "
                               r"refusing a foreign or damaged file$"):
                store.read_json("sweep.json")
        (tmp_path / "s" / "problems.json").write_text("[]")
        with pytest.raises(StoreError, match="problems.json is not this store's"):
            store.read_json("problems.json")
        (tmp_path / "s" / "sweep.json").write_text("{")
        with pytest.raises(StoreError, match=r"sweep.json is not JSON$"):
            store.read_json("sweep.json")
        (tmp_path / "s" / "dir.json").mkdir()
        with pytest.raises(StoreError, match=r"^cannot read .*dir.json: Is a directory$"):
            store.read_json("dir.json")
        with pytest.raises(StoreError, match=r"^cannot write .*dir.json: Is a directory$"):
            store.write_text("dir.json", "x")
        with pytest.raises(ValueError):
            store.write_json("nan.json", float("nan"))


def test_a_short_or_failed_write_is_one_store_error_and_the_runs_before_stay_whole(tmp_path):
    r1, t1 = run(1)
    limits = resource.getrlimit(resource.RLIMIT_FSIZE)
    handler = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # EFBIG, as on a full disk
    try:
        with Store(tmp_path, writable=True) as store:
            store.append(r1, t1)
            size = (tmp_path / "traces.jsonl").stat().st_size
            for room, says in ((10, "short write \\(disk full\\?\\)"), (0, "File too large")):
                resource.setrlimit(resource.RLIMIT_FSIZE, (size + room, limits[1]))
                with pytest.raises(StoreError, match=rf"^cannot write .*traces.jsonl: {says}; "
                                   r"the 1 runs stored before are whole$"):
                    store.append(*run(2))
                resource.setrlimit(resource.RLIMIT_FSIZE, limits)
                size = (tmp_path / "traces.jsonl").stat().st_size
            assert store.records == [r1] and list(store.traces) == [r1["run_id"]]
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, limits)
        signal.signal(signal.SIGXFSZ, handler)


def test_a_record_or_trace_that_is_not_json_is_refused_with_nothing_written(tmp_path):
    r1, t1 = run(1)
    with Store(tmp_path, writable=True) as store:
        for record, trace in (({**r1, "J": [float("nan")]}, t1), (r1, {**t1, "J": [[1e999]]})):
            with pytest.raises(ValueError, match="JSON compliant"):
                store.append(record, trace)
            assert store.records == [] and store.traces == {}
            assert (tmp_path / "traces.jsonl").read_bytes() == b""  # no orphan trace
            assert (tmp_path / "runs.jsonl").read_bytes() == b""
        store.append(r1, t1)
    assert Store(tmp_path).records == [r1]


def test_a_file_of_another_name_or_schema_version_is_read_by_the_same_rules(tmp_path):
    r1, _ = run(1, "done")
    kept = tmp_path / "runs.jsonl.bak"  # not compressed, whatever its suffix
    kept.write_bytes(line(r1))
    assert read_records(kept) == [r1]
    newer = {**r1, "schema": "arso-bench/run/2"}
    kept.write_bytes(line(newer) + line(r1))
    with pytest.raises(StoreError, match="line 1: not an arso-bench record"):
        read_records(kept)


def test_a_retry_replaces_only_its_own_error(tmp_path):
    records = sorted((run(seed) for seed in range(1, 4)), key=lambda rt: rt[0]["run_id"])
    (low, t_low), (mid, t_mid), (high, t_high) = records
    with quietly(lambda: Store(tmp_path, writable=True)) as store:
        for record, trace in records:
            store.append(record, trace)
        retry = {**mid, "status": "done"}
        store.append(retry, t_mid)
        assert store.records == [low, high, retry]
        assert store.errors == {low["run_id"], high["run_id"]}


def test_a_store_file_that_cannot_be_opened_for_writing_is_one_store_error(tmp_path):
    for name in ("runs.jsonl", "traces.jsonl"):
        directory = tmp_path / name.split(".")[0]
        (directory / name).mkdir(parents=True)
        with pytest.raises(StoreError, match=rf"^cannot write .*{name}: Is a directory$"):
            Store(directory, writable=True)
    # The lock taken before the traces failed to open is given back.
    (tmp_path / "traces" / "traces.jsonl").rmdir()
    Store(tmp_path / "traces", writable=True).close()


def test_write_text_creates_the_directories_it_needs(tmp_path):
    with Store(tmp_path, writable=True) as store:
        store.write_text("figures/record/a.txt", "text")
    assert (tmp_path / "figures" / "record" / "a.txt").read_text() == "text"
