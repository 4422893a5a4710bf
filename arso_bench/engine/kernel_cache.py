"""The on-disk cache of compiled kernels: files named by the digest of what they compile from.

numba's own ``cache=True`` cannot serve the kernels directly: they are built per rhs, and its
index is keyed on the source file of the cached function only, so a change to a constant the
rhs reads from its module, or to a function it calls in another file, would load stale code
(numba's "Notes on Caching", cache limitations). So (ours):

- the key is the digest (:mod:`.digest`) of the generated kernel source, of the rhs with
  everything it reads (code, closure cells, module constants, the functions it calls), and
  of :func:`host`: Python, numba, llvmlite, numpy and arso-bench versions, the CPU name and
  features numba compiles for;
- :func:`load` writes the source into ``<directory>/kernels/k<key>.py`` (once, atomically,
  so two processes filling the cache at once each read a whole file), imports it under a
  unique module name with the compiled rhs bound in its namespace, and lets numba cache the
  functions of that real file beside it, in ``__pycache__`` (numba writes atomically too).
  A file's name is its key, so a cached file is never stale;
- a damaged entry (a truncated or foreign numba file, a cut-off source) is compiled again;
- compiling takes seconds, so the first compile of a module's kernels in a process (not a
  load from the cache) says so on stderr, naming the problem, and how long it took.

Beside a module's kernels, :func:`recall` and :func:`remember` keep what a check found of
them (``k<key>.<check>.json``, ours): a check of compiled code at given inputs gives the same
answer as long as the code's key and the check's own digest are the same, so it is made once
per machine (:func:`arso_bench.engine.validate.check_compiled`).

The directory and the off switch (``ARSO_BENCH_CACHE_DIR``, ``ARSO_BENCH_CACHE=0``) are
:mod:`.memo`'s. A directory that cannot be written falls back to compiling in memory, and
to checking again in every process.
"""
from __future__ import annotations

import importlib.util
import itertools
import json
import sys
import time
import types
from collections import Counter
from pathlib import Path

import numba
import numpy as np
from numba.core.caching import FunctionCache, NullCache

from ..version import __version__
from .digest import Uncacheable, digest  # noqa: F401  (re-exported)
from .memo import directory, enabled, write_atomically

# Cache traffic of this process, read by ``bench`` and the tests: "hits" (a kernel loaded
# from disk), "saves" (compiled and written), "recovered" (a damaged entry replaced).
STATS: Counter = Counter()

_loaded = itertools.count()


_host: tuple | None = None


def host() -> tuple:
    """What compiled code depends on besides its source: versions and the target CPU."""
    global _host
    if _host is None:
        import llvmlite
        from llvmlite import binding as ll

        cpu = numba.config.CPU_NAME or ll.get_host_cpu_name()
        features = numba.config.CPU_FEATURES or ll.get_host_cpu_features().flatten()
        _host = (sys.version, numba.__version__, llvmlite.__version__, np.__version__,
                 __version__, cpu, features)
    return _host


class Notice:
    """The lines on stderr while one module's kernels are compiled: the first compile of one
    of them in the process says that it starts and, once that kernel is compiled (with the
    functions it calls), how long it took. Later compiles of the module are silent.

    numba tells a function's cache of each compile (a miss) and of its end (a save), so
    this costs nothing where kernels run.
    """

    def __init__(self, label: str, cached: bool):
        self.label, self.cached = label, cached
        self.first = None  # the cache of the kernel whose compile was announced
        self.started = None

    def compiling(self, cache) -> None:
        if self.started is not None:
            return
        self.first, self.started = cache, time.perf_counter()
        where = "once per machine" if self.cached else "not cached: in every process"
        print(f"arso-bench: compiling the kernels of {self.label} ({where}) ...",
              file=sys.stderr, flush=True)

    def compiled(self, cache) -> None:
        if cache is self.first:
            self.first = None
            print(f"arso-bench: compiled the kernels of {self.label} in "
                  f"{time.perf_counter() - self.started:.1f} s", file=sys.stderr, flush=True)


class _RecoveringCache(FunctionCache):
    """numba's per-function cache, counting its traffic, discarding an entry it cannot read
    (numba raises on a truncated or foreign file) so that the function is compiled and saved
    again, and telling ``notice`` (if any) of each compile."""

    def __init__(self, py_func, notice: Notice | None = None):
        super().__init__(py_func)
        self.notice = notice

    def load_overload(self, sig, target_context):
        try:
            loaded = super().load_overload(sig, target_context)
        except Exception:
            STATS["recovered"] += 1
            self.flush()  # an empty index: the compile that follows saves a whole entry
            loaded = None
        if loaded is not None:
            STATS["hits"] += 1
        elif self.notice is not None:
            self.notice.compiling(self)
        return loaded

    def save_overload(self, sig, data):
        super().save_overload(sig, data)
        STATS["saves"] += 1
        if self.notice is not None:
            self.notice.compiled(self)


class _Uncached(NullCache):
    """numba's absent cache (every call of a new signature compiles), telling ``notice`` of
    each compile."""

    def __init__(self, notice: Notice):
        self.notice = notice

    def load_overload(self, sig, target_context):
        self.notice.compiling(self)

    def save_overload(self, sig, data):
        self.notice.compiled(self)


def load(source: str, key: str, bindings: dict, *, cache: bool, label: str | None = None,
         kernels: tuple[str, ...] = ()) -> tuple[types.ModuleType, bool]:
    """The module of ``source`` with ``bindings`` in its namespace, and whether it is cached.

    With ``cache``, the cache on and its directory writable, the module is the file
    ``k<key>.py`` of the cache and its numba functions are cached by numba; otherwise it is
    compiled from the string, in memory. With a ``label`` (a problem's name), the first
    compile of one of the functions named in ``kernels`` says so on stderr (:class:`Notice`).
    """
    path = _write(source, key) if cache and enabled() else None
    # A cached module's name must be the same in every process: numba's cache entry of a
    # kernel names the module of each function it calls, and a later process that loaded
    # the file under another name could not read the entry back (ModuleNotFoundError), so
    # would compile it again. An in-memory module is private to this process: numbered.
    name = (f"arso_bench_kernels_{key[:32]}" if path is not None
            else f"arso_bench_kernels_{key[:16]}_{next(_loaded)}")
    notice = Notice(label, path is not None) if label is not None else None
    if path is None:
        module = types.ModuleType(name)
        module.__dict__.update(bindings)
        # numba finds a function's module through sys.modules (to rebuild its globals).
        sys.modules[name] = module
        exec(compile(source, f"<arso-bench kernels {key[:12]}>", "exec"), module.__dict__)
        for dispatcher in _own(module):
            if notice is not None and dispatcher.__name__ in kernels:
                dispatcher._cache = _Uncached(notice)
        return module, False
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    module.__dict__.update(bindings)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    for dispatcher in _own(module):
        told = notice if dispatcher.__name__ in kernels else None
        dispatcher._cache = _RecoveringCache(dispatcher.py_func, told)
    return module, True


def _own(module: types.ModuleType) -> list:
    """The numba functions defined by ``module``, not the ones bound into it."""
    return [value for value in list(vars(module).values())
            if isinstance(value, numba.core.dispatcher.Dispatcher)
            and getattr(value.py_func, "__module__", None) == module.__name__]


def _write(source: str, key: str) -> Path | None:
    """The cache file holding ``source`` (written if absent or damaged); None if the cache
    directory cannot be written."""
    path = directory() / "kernels" / f"k{key}.py"
    try:
        # Bytes, not text: a file damaged into invalid UTF-8 is rewritten like any other.
        if not (path.is_file() and path.read_bytes() == source.encode()):
            write_atomically(path, source)
        return path
    except OSError:
        return None


def recall(key: str, check: str) -> float | None:
    """The value :func:`remember` kept for ``check`` of the kernels ``key``; None if the
    cache is off or holds no such value (absent, damaged or foreign: checked again)."""
    if not enabled():
        return None
    try:
        value = json.loads(_verdict(key, check).read_bytes())
    except (OSError, ValueError):
        return None
    return value if isinstance(value, float) else None


def remember(key: str, check: str, value: float) -> None:
    """Keep ``value``, what ``check`` found of the kernels ``key``, for :func:`recall`.

    Nothing is kept when the cache is off, and a directory that cannot be written keeps
    nothing: the check then runs in every process, which costs time, not correctness.
    """
    if enabled():
        try:
            write_atomically(_verdict(key, check), json.dumps(float(value)))
        except OSError:
            pass


def _verdict(key: str, check: str) -> Path:
    return directory() / "kernels" / f"k{key}.{check}.json"
