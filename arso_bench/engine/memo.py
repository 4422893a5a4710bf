"""The cache directory, and small values computed once per machine and kept in it.

A problem's set-up computation that every process would repeat (a trim solve, and the
libraries it imports) can be remembered: :func:`remembered` keys the value on the digest of
the function that computes it, and so on everything that function reads (:mod:`.digest`),
with the versions of Python, numpy, scipy and arso-bench, and keeps it as JSON. A damaged or
foreign file is computed again; writes are atomic (a temporary file and ``os.replace``).

The directory is ``$ARSO_BENCH_CACHE_DIR``, else ``$XDG_CACHE_HOME/arso-bench``, else
``~/.cache/arso-bench``; ``ARSO_BENCH_CACHE=0`` turns every cache off.
"""
from __future__ import annotations

import json
import os
import platform
import sys
import tempfile
from contextlib import contextmanager
from importlib import metadata
from pathlib import Path
from typing import Callable

from ..version import __version__
from .digest import Uncacheable, digest


def enabled() -> bool:
    """False iff ``ARSO_BENCH_CACHE=0``."""
    return os.environ.get("ARSO_BENCH_CACHE", "1") != "0"


def directory() -> Path:
    """The cache directory (see the module docstring)."""
    if os.environ.get("ARSO_BENCH_CACHE_DIR"):
        return Path(os.environ["ARSO_BENCH_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "arso-bench"


def remembered(compute: Callable[[], tuple[float, ...]]) -> tuple[float, ...]:
    """``compute()``, a tuple of floats, from the cache when this machine has computed it.

    Falls back to computing it when the cache is off, its directory cannot be written, or
    ``compute`` reads a value the digest cannot represent.
    """
    try:
        versions = [sys.version, platform.machine(), __version__] + [
            metadata.version(name) for name in ("numpy", "scipy")]
        key = digest(compute, versions)
    except (Uncacheable, metadata.PackageNotFoundError):
        return tuple(compute())
    path = directory() / "values" / f"{compute.__qualname__}-{key}.json"
    if enabled():
        try:
            value = json.loads(path.read_text())
            if isinstance(value, list) and all(isinstance(v, float) for v in value):
                return tuple(value)
        except (OSError, ValueError):
            pass  # absent, damaged or foreign: computed again below
    value = tuple(float(v) for v in compute())
    if enabled():
        try:
            write_atomically(path, json.dumps(list(value)))  # floats round-trip exactly
        except OSError:
            pass  # an unwritable cache costs time, not correctness
    return value


@contextmanager
def exclusive(path: Path):
    """The block runs while this process alone holds the lock of ``path``, the file a slow
    computation makes (``path`` with ``.lock`` appended, locked with ``fcntl.flock``).

    Two processes that find the same file missing (two workers starting the same cell of a
    sweep) would otherwise each compute it, for nothing: with the lock the second waits for
    the first and then finds the file made. The lock is the operating system's, so a process
    that dies holding it releases it. Where there is no ``fcntl`` (Windows) or the lock file
    cannot be made, the block runs unlocked, as each process computing its own copy does:
    time lost, not correctness (the file is still written atomically).
    """
    try:
        import fcntl
    except ImportError:
        yield
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle = open(path.with_name(path.name + ".lock"), "a")
    except OSError:
        yield
        return
    with handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def write_atomically(path: Path, text: str):
    """``path`` holds ``text`` whole or not at all, also when processes write it at once."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, temp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem[:16]}", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(temp, path)
    except BaseException:
        os.unlink(temp)
        raise
