"""The store: a directory of append-only JSON-lines files, one flat record per run.

Layout of a store ``DIR``::

    runs.jsonl      one record per finished run (see :mod:`arso_bench.harness.record`)
    traces.jsonl    one trace per run, keyed by run_id
                    (either as ``.jsonl.xz`` or ``.jsonl.gz``: the same file compressed for
                    keeping, which a read-only store reads as it is)
    sweep.json      how the sweeps that filled the store were started, and how long they took
    problems.json   per problem: states, units, classical operators' J, the N = 2 landscape
    summary.csv, report.md, figures/   written by ``report`` from the files above

Crash safety: each line is written with a single ``write`` of the whole line and its newline,
then ``fsync``, trace before record, so a killed sweep leaves whole lines, at most a truncated
last one, and a trace without its record only for a run that has to be run again. Readers
repair (writers) or skip (read-only) a truncated last line with a warning, drop such orphan
traces, and refuse a file whose lines are not this store's records.

A run retried after an error (``run --resume --retry-errors``) appends a second record with
the same run_id; the later record supersedes the error, in writers and readers alike.
"""
from __future__ import annotations

import fcntl
import gzip
import json
import lzma
import os
import re
import warnings
import zlib
from pathlib import Path

from .record import RUN_SCHEMA, TRACE_SCHEMA


# What a line must hold to be a record of its schema: what the readers of a store use.
FIELDS = {RUN_SCHEMA: ("run_id", "problem", "optimizer", "N", "seed", "status", "lambdas", "J"),
          TRACE_SCHEMA: ("run_id",)}
# The list each of the store's JSON files must hold, where it has one.
JSON_LISTS = {"sweep.json": "sessions"}


class StoreError(ValueError):
    """The directory holds files that are not a store's, or one that is damaged, or it
    cannot be written."""


def _dumps(obj) -> bytes:
    return (json.dumps(obj, allow_nan=False, separators=(",", ":")) + "\n").encode()


# The compressed forms a kept store's files may take, by suffix, with how each is read.
PACKED = {".xz": lzma.decompress, ".gz": gzip.decompress}


def read_records(path, schema: str = RUN_SCHEMA, repair: bool = False) -> list[dict]:
    """The records in a store's JSON-lines file ``path`` (runs.jsonl by default).

    A cut-off last line (an interrupted write) costs a warning; with ``repair`` it is
    dropped from the file, or its newline completed if the record is whole, else ignored.
    A last line that does not begin as a record of ``schema`` does is no cut-off record
    but a foreign file.

    Raises
    ------
    StoreError
        If the file cannot be read, or a line before the last is not a record of
        ``schema`` with the fields in ``FIELDS``: a foreign or damaged file.
    """
    path = Path(path)
    try:
        data = path.read_bytes() if path.exists() else b""
        if path.suffix in PACKED:
            data = PACKED[path.suffix](data)
    except OSError as exc:  # a directory, no permission, or not gzip data
        raise StoreError(f"cannot read {path}: {exc.strerror or exc}") from None
    except (EOFError, zlib.error, lzma.LZMAError):
        raise StoreError(f"cannot read {path}: the compressed file is damaged") from None
    *lines, tail = data.split(b"\n")
    out = []
    for i, line in enumerate(lines, 1):
        obj = _parse(line, schema)
        if obj is None:
            raise StoreError(f"{path}, line {i}: not an arso-bench record ({schema}); "
                             "refusing a foreign or damaged file")
        out.append(obj)
    if tail and not _begins_record(tail, schema):
        raise StoreError(f"{path}, line {len(lines) + 1}: not an arso-bench record ({schema}); "
                         "refusing a foreign or damaged file")
    if tail:
        obj = _parse(tail, schema)
        if obj is not None:
            out.append(obj)
            fix, what = b"\n", "completed its newline"
        else:
            fix, what = None, "dropped it"
        action = what if repair else "ignored it (read-only)"
        warnings.warn(f"{path}: the last line was cut off (an interrupted write); {action}",
                      stacklevel=2)
        if repair:
            _repair(path, len(data) - len(tail), fix)
    return out


def _begins_record(line: bytes, schema: str) -> bool:
    """Whether ``line`` is the start of a record of ``schema``, as every writer of a store
    writes it: its schema first (spaces aside)."""
    head = _dumps({"schema": schema})[:-2]  # b'{"schema":"..."'
    start = re.sub(rb"\s", b"", line[:len(head) + 16])[:len(head)]
    return head.startswith(start)


def _parse(line: bytes, schema: str) -> dict | None:
    try:
        obj = json.loads(line)
    except ValueError:  # not JSON, or not UTF-8
        return None
    ok = isinstance(obj, dict) and obj.get("schema") == schema and \
        isinstance(obj.get("run_id"), str) and all(k in obj for k in FIELDS[schema])
    return obj if ok else None


def _repair(path: Path, keep: int, newline: bytes | None):
    if newline is None:
        os.truncate(path, keep)
    else:
        with open(path, "ab") as f:
            f.write(newline)
            f.flush()
            os.fsync(f.fileno())


class Store:
    """The store in ``directory``; ``writable`` opens it for appending, one writer at a time.

    Parameters
    ----------
    directory : path
    writable : bool
        Create the directory if needed, lock it against a second writer, repair a truncated
        last line in place and remove orphan traces. A read-only store changes neither
        runs.jsonl nor traces.jsonl.
    """

    def __init__(self, directory, writable: bool = False):
        self.directory = Path(directory)
        self.writable = writable
        self.runs_path = self._file("runs.jsonl")
        self.traces_path = self._file("traces.jsonl")
        if writable:
            try:
                self.directory.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise StoreError(f"cannot create the store {self.directory}: "
                                 f"{exc.strerror}") from None
        elif not self.runs_path.exists():
            raise StoreError(f"{self.directory} holds no runs.jsonl: not a store")
        self._fds: list[int] = []
        if writable:
            self._runs_fd = self._open(self.runs_path)
            try:
                fcntl.flock(self._runs_fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                self.close()
                raise StoreError(f"another sweep is writing to {self.directory}") from None
            self._traces_fd = self._open(self.traces_path)
        self.records = read_records(self.runs_path, RUN_SCHEMA, writable)
        self._dedupe()
        self._errors = {r["run_id"] for r in self.records if r["status"] == "error"}
        known = {r["run_id"] for r in self.records}
        traces = read_records(self.traces_path, TRACE_SCHEMA, writable) \
            if self.traces_path.exists() else []
        kept = [t for t in traces if t["run_id"] in known]
        if writable and len(kept) < len(traces):
            self._rewrite(self.traces_path, kept)
        self.traces = {t["run_id"]: t for t in kept}

    def _file(self, name: str) -> Path:
        """The store's file ``name``, or its compressed copy (``PACKED``) where that is kept,
        read as it is; a StoreError, one line, for a writable store."""
        for suffix in PACKED:
            packed = self.directory / f"{name}{suffix}"
            if packed.exists():
                if self.writable:
                    raise StoreError(f"{packed} is compressed: decompress it to add runs to "
                                     "the store")
                return packed
        return self.directory / name

    def _open(self, path: Path) -> int:
        try:
            fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        except OSError as exc:
            self.close()
            raise StoreError(f"cannot write {path}: {exc.strerror}") from None
        self._fds.append(fd)
        return fd

    def close(self):
        for fd in self._fds:
            os.close(fd)
        self._fds.clear()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _dedupe(self):
        kept: dict[str, dict] = {}
        duplicates = 0
        for r in self.records:
            first = kept.get(r["run_id"])
            if first is None or first["status"] == "error":  # a retry supersedes an error
                kept[r["run_id"]] = r
            else:
                duplicates += 1
        if duplicates:
            warnings.warn(f"{self.runs_path}: {duplicates} duplicate run records ignored",
                          stacklevel=3)
        self.records = list(kept.values())

    def _rewrite(self, path: Path, objs: list[dict]):
        """Replace ``path`` atomically; the open append descriptor follows the new file."""
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_bytes(b"".join(map(_dumps, objs)))
        os.replace(tmp, path)
        self._fds.remove(self._traces_fd)
        os.close(self._traces_fd)
        self._traces_fd = self._open(path)

    @property
    def done(self) -> set[str]:
        """Run ids already recorded."""
        return {r["run_id"] for r in self.records}

    @property
    def errors(self) -> set[str]:
        """Run ids whose record is an error."""
        return set(self._errors)

    def append(self, record: dict, trace: dict):
        """Store one finished run: its trace, then its record, each line in one write.

        Raises StoreError if a write fails (a full disk) or if the files are no longer where
        they were opened (the directory moved, removed or replaced): the runs would be lost
        without a word. The runs stored before stay whole.
        """
        if not self.writable:
            raise StoreError(f"{self.directory} is open read-only")
        written = len(self.records)
        for fd, path in ((self._traces_fd, self.traces_path), (self._runs_fd, self.runs_path)):
            try:
                here = os.path.samestat(os.fstat(fd), os.stat(path))
            except OSError:
                here = False
            if not here:
                raise StoreError(f"{path} was moved, removed or replaced during the sweep; "
                                 f"{written} runs were stored before, in the file opened then")
        # Both lines are made before either is written: one that JSON cannot hold (a NaN)
        # raises with nothing written, never after an orphan trace.
        lines = (_dumps(trace), _dumps(record))
        for fd, path, line in ((self._traces_fd, self.traces_path, lines[0]),
                               (self._runs_fd, self.runs_path, lines[1])):
            try:
                if os.write(fd, line) != len(line):
                    raise OSError(0, "short write (disk full?)")
                os.fsync(fd)
            except OSError as exc:
                raise StoreError(f"cannot write {path}: {exc.strerror}; the {written} runs "
                                 "stored before are whole") from None
        if record["run_id"] in self._errors:  # a retry: the new record supersedes the error
            self.records = [r for r in self.records if r["run_id"] != record["run_id"]]
            self._errors.discard(record["run_id"])
        self.records.append(record)
        if record["status"] == "error":
            self._errors.add(record["run_id"])
        self.traces[record["run_id"]] = trace

    def read_json(self, name: str) -> dict | None:
        """``DIR/name``, a JSON object, or None if it does not exist."""
        path = self.directory / name
        if not path.exists():
            return None
        try:
            obj = json.loads(path.read_bytes())
        except OSError as exc:
            raise StoreError(f"cannot read {path}: {exc.strerror}") from None
        except ValueError:
            raise StoreError(f"{path} is not JSON") from None
        key = JSON_LISTS.get(name)
        if not isinstance(obj, dict) or (key and not isinstance(obj.get(key), list)):
            raise StoreError(f"{path} is not this store's {name}; refusing a foreign or "
                             "damaged file")
        return obj

    def write_json(self, name: str, obj):
        self.write_text(name, json.dumps(obj, indent=1, allow_nan=False) + "\n")

    def write_text(self, name: str, text: str):
        """Write ``DIR/name`` whole or not at all (temporary file, then rename)."""
        path = self.directory / name
        tmp = path.with_name(path.name + ".tmp")
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp.write_text(text)
            os.replace(tmp, path)
        except OSError as exc:
            raise StoreError(f"cannot write {path}: {exc.strerror}") from None
