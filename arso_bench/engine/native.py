"""A CasADi Function as machine code: its generated C compiled once, cached, called directly.

CasADi writes a Function as C (``casadi.CodeGenerator``, the documentation's "Generating
C-code"), whose entry point ``name(arg, res, iw, w, mem)`` and its ``name_work`` (the sizes of
the work arrays) and ``name_sparsity_out`` are the documented interface of generated code.
What is ours:

- the library is compiled with the machine's C compiler (``$CC``, else ``cc``) and
  ``-fPIC -shared`` into ``<cache>/derivatives/d<key>.so``, the directory of :mod:`.memo`;
  the key is the caller's, who knows what the function was built from, extended here by the
  compiler's path and version and by how the C is written and compiled (``_RECIPE``). One
  process of the machine compiles it, holding the library's lock (:func:`.memo.exclusive`),
  while the others that want it wait and then load it (two workers starting the same cell
  would otherwise each compile it); it is written to a temporary name and renamed, so a
  process never loads half a library;
- CasADi writes an SX Function as one straight-line body over local scalars, many of them
  live across the whole body (the reverse sweep reads the forward one), and GCC's register
  allocation grows faster than linearly in it: an aircraft6 Hessian of 43,000 operations
  takes over four minutes at ``-O1``. So (:func:`scalars_to_work`) the locals become entries
  of the work array ``w``, which that code does not use otherwise, and the passes that walk
  the stores to it (dead-store elimination, dominator optimisations, sinking, modref) are
  turned off (:data:`FLAGS`): the same Hessian compiles in 20-30 seconds and runs
  within a factor of two of the ``-O1`` code of the locals, several times faster than
  CasADi's virtual machine. The growth is only reduced: a Hessian of 93,000 operations
  still takes minutes, so a Function of more than ``LIMIT`` operations is not compiled
  (:func:`load` returns None), and CasADi evaluates it as before;
- the library is called through ctypes, not ``casadi.external``: calling a CasADi Function
  from Python costs tens of microseconds, more than a compiled value of J; a ctypes call
  with its argument arrays built once costs about one;
- without a compiler, or when it fails, :func:`load` returns None and says why once per
  process on stderr; the caller then uses CasADi's own evaluation.

References
----------
Andersson, Gillis, Horn, Rawlings, Diehl, "CasADi: a software framework for nonlinear
optimization and optimal control", Math. Prog. Comp. 11 (2019), sec. 5 (code generation).
"""
from __future__ import annotations

import ctypes
import inspect
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path
from typing import Callable

import numpy as np

from .digest import digest
from .memo import directory, enabled, exclusive

# Library traffic of this process, read by the tests: "hits" (loaded from the cache),
# "saves" (compiled and written).
STATS: Counter = Counter()
# The compiler's flags (ours; see the module docstring and GCC's "Optimize Options").
FLAGS = ("-O1", "-fno-tree-dse", "-fno-dse", "-fno-tree-dominator-opts", "-fno-tree-sink",
         "-fno-ipa-modref", "-fPIC", "-shared")
# The largest Function compiled, in operations (ours: about a minute of compiling here).
LIMIT = 60_000
_DECLARATION = re.compile(r"^ *casadi_real a\d+(?:, a\d+)*;\n", re.M)
_LOCAL = re.compile(r"\ba(\d+)\b")
_WORK_SIZE = re.compile(r"if \(sz_w\) \*sz_w = \d+(\*sizeof\(casadi_real\))?;")
CODEGEN = {"casadi_real": "double", "casadi_int": "long long int"}

_said: set[str] = set()
_compiler: tuple[str, str] | None = None


def _say_once(line: str) -> None:
    if line not in _said:
        _said.add(line)
        print(f"arso-bench: {line}", file=sys.stderr, flush=True)


def compiler() -> tuple[str, str] | None:
    """(path, first line of ``--version``) of the C compiler, or None if there is none."""
    global _compiler
    name = os.environ.get("CC") or "cc"
    path = shutil.which(name)
    if path is None:
        return None
    if _compiler is None or _compiler[0] != path:
        try:
            out = subprocess.run([path, "--version"], capture_output=True, text=True, timeout=60)
            _compiler = (path, out.stdout.partition("\n")[0])
        except (OSError, subprocess.SubprocessError):
            return None
    return _compiler


def scalars_to_work(code: str) -> str:
    """CasADi's C of an SX Function with its local scalars ``a0, a1, ...`` as ``w[0], w[1],
    ...``, and the work size its ``_work`` and ``_work_bytes`` report raised to hold them."""
    if "w[" in code:
        raise ValueError("the generated code uses its work array already")
    code = _DECLARATION.sub("", code)
    count = max((int(m) + 1 for m in _LOCAL.findall(code)), default=0)
    code = _LOCAL.sub(lambda m: f"w[{int(m.group(1))}]", code)
    return _WORK_SIZE.sub(lambda m: f"if (sz_w) *sz_w = {count}{m.group(1) or ''};", code)


class Native:
    """A compiled CasADi Function of one dense vector input: ``f(x) -> [outputs]``.

    Each output is a float array shaped as the Function's (a scalar as a float); every
    thread has its own work arrays, so one Native may be called from several at once.
    """

    def __init__(self, path: Path, name: str):
        self.path, self.name = path, name
        self._lib = ctypes.CDLL(str(path))
        self._f = getattr(self._lib, name)
        self._f.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_int]
        self._f.restype = ctypes.c_int
        sizes = [ctypes.c_longlong() for _ in range(4)]
        work = getattr(self._lib, f"{name}_work")
        work.restype = ctypes.c_int
        work(*(ctypes.byref(s) for s in sizes))
        self._sizes = [max(int(s.value), 1) for s in sizes]
        n_out = getattr(self._lib, f"{name}_n_out")
        n_out.restype = ctypes.c_longlong
        sparsity_in, sparsity_out = (getattr(self._lib, f"{name}_sparsity_{io}")
                                     for io in ("in", "out"))
        for sparsity in (sparsity_in, sparsity_out):
            sparsity.argtypes = [ctypes.c_longlong]
            sparsity.restype = ctypes.POINTER(ctypes.c_longlong)
        self._shapes = [_dense(sparsity_out(i)) for i in range(int(n_out()))]
        self._n_in = _dense(sparsity_in(0))
        self._local = threading.local()

    def _buffers(self):
        b = getattr(self._local, "b", None)
        if b is None:
            sz_arg, sz_res, sz_iw, sz_w = self._sizes
            x = np.zeros(int(np.prod(self._n_in[0])))
            outs = [np.zeros(len(rows)) for _, rows in self._shapes]
            arg = (ctypes.c_void_p * sz_arg)(x.ctypes.data)
            res = (ctypes.c_void_p * sz_res)(*(o.ctypes.data for o in outs))
            iw, w = np.zeros(sz_iw, dtype=np.int64), np.zeros(sz_w)
            b = self._local.b = (x, outs, (arg, res, iw.ctypes.data, w.ctypes.data, 0), iw, w)
        return b

    def __call__(self, x) -> list:
        xb, outs, args, *_ = self._buffers()
        xb[:] = np.asarray(x, dtype=float).reshape(-1)
        if self._f(*args):
            raise ArithmeticError(f"the compiled {self.name} returned an error")
        result = []
        for (shape, rows), o in zip(self._shapes, outs):
            dense = np.zeros(shape[0] * shape[1])
            dense[rows] = o  # column-major positions of the stored entries
            dense = dense.reshape(shape[1], shape[0]).T
            result.append(float(dense[0, 0]) if dense.size == 1 else dense.copy())
        return result


# What a library depends on besides its Function and the compiler: part of its key.
_RECIPE = (FLAGS, sorted(CODEGEN.items()), _DECLARATION.pattern, _LOCAL.pattern,
           _WORK_SIZE.pattern, inspect.getsource(scalars_to_work))


def _dense(p) -> tuple[tuple[int, int], np.ndarray]:
    """(shape, column-major positions of the stored entries) of a CasADi sparsity pattern in
    its compressed form: nrow, ncol, then 1 if dense, else colind[ncol + 1] (from 0), row[nnz]."""
    nrow, ncol = int(p[0]), int(p[1])
    if int(p[2]) == 1:
        return (nrow, ncol), np.arange(nrow * ncol, dtype=np.int64)
    colind = [int(p[2 + j]) for j in range(ncol + 1)]
    rows = [int(p[3 + ncol + k]) for k in range(colind[-1])]
    positions = [j * nrow + rows[k] for j in range(ncol) for k in range(colind[j], colind[j + 1])]
    return (nrow, ncol), np.array(positions, dtype=np.int64)


def load(key: str, build: Callable, *, name: str, label: str) -> Native | None:
    """The compiled library of the Function ``build()`` returns, keyed by ``key``.

    ``build`` is only called when the library is not in the cache; ``name`` is the
    Function's (the name of its entry point in C). Returns None without a C compiler or
    when compiling fails (both said once on stderr), with the cache off or unwritable, or
    for a Function of more than LIMIT operations; ``label`` names it on stderr.
    """
    cc = compiler()
    if cc is None:
        _say_once(f"warning: no C compiler ({os.environ.get('CC') or 'cc'}) found: derivatives "
                  "are evaluated by CasADi's virtual machine, several times slower")
        return None
    if not enabled():
        return None
    path = directory() / "derivatives" / f"d{digest(key, list(cc), _RECIPE)[:40]}.so"
    native = _cached(path, name)
    if native is not None:
        return native
    # One process compiles, the others of the machine wait for it and load its library.
    with exclusive(path):
        native = _cached(path, name)
        if native is not None:
            return native
        function = build()
        if function.n_instructions() > LIMIT:
            return None
        try:
            _compile(function, path, cc[0], label)
        except (OSError, subprocess.CalledProcessError) as e:
            detail = (getattr(e, "stderr", "") or str(e)).strip().splitlines()
            reason = f" ({detail[-1]})" if detail else ""
            _say_once(f"warning: compiling {label} failed{reason}: derivatives are evaluated "
                      "by CasADi's virtual machine")
            return None
    STATS["saves"] += 1
    return Native(path, name)


def _cached(path: Path, name: str) -> Native | None:
    """The library at ``path``, or None if it is absent, damaged or foreign (compiled again)."""
    if not path.is_file():
        return None
    try:
        native = Native(path, name)
    except (OSError, AttributeError):
        return None
    STATS["hits"] += 1
    return native


def _compile(f, path: Path, cc: str, label: str) -> None:
    import casadi as ca

    t0 = time.perf_counter()
    _say_once(f"compiling {label} ({f.n_instructions()} operations, once per machine) ...")
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=path.parent) as folder:
        cg = ca.CodeGenerator("f.c", CODEGEN)  # the file's name; the entry point is f's
        cg.add(f)
        cg.generate(folder + os.sep)
        source = Path(folder) / "f.c"
        source.write_text(scalars_to_work(source.read_text()))
        library = Path(folder) / "f.so"
        subprocess.run([cc, *FLAGS, "f.c", "-o", str(library), "-lm"],
                       cwd=folder, check=True, capture_output=True, text=True)
        os.replace(library, path)
    _say_once(f"compiled {label} in {time.perf_counter() - t0:.1f} s")
