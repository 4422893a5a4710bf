"""numba kernels built from a problem's rhs: the single-candidate and batched paths.

One set of kernels per rhs and n, built on first use and kept for the process; compiled once
per machine and loaded from the on-disk cache after that (:mod:`.kernel_cache`). Why numba:
a Python loop of numpy calls spends nearly all of an evaluation on per-call overhead, and a
CasADi call's fixed overhead alone exceeds a numba kernel's whole evaluation (the
documentation's design page, docs/design.md; ``arso_bench bench`` measures the paths on the
machine at hand, with the compile and load times).

The kernels themselves are the source text of :mod:`.kernel_source`.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

_SOURCE = Path(__file__).with_name("kernel_source.py")
# How the rhs itself is compiled (part of the cache key, as the kernel source is).
RHS_JIT = dict(error_model="numpy", nogil=True)
# The kernels whose first compile is announced: each takes seconds; the rhs alone (xdot, for
# the load-time check and the steppers) a fraction of one.
ANNOUNCED = ("J", "J_batch", "trajectory")


class Kernels:
    """Compiled entry points for one rhs with n states, built when one is first asked for.

    Attributes
    ----------
    rhs : callable
        (x (n,), u (r,)) -> xdot (n,), the compiled rhs, for callers in Python.
    J : callable
        (lambdas (N,), x0, U, T, ref, lo, hi) -> J (n,).
    J_batch : callable
        (lambdas (B, N), x0, U, T, ref, lo, hi) -> J (B, n), over numba's threads.
    trajectory : callable
        (lambdas (N,), x0, U, T, lo, hi) -> X (M+1, n), NaN after an abort.
    cached : bool
        Whether the kernels live in the on-disk cache (else compiled in memory).
    key : str
        The digest naming them (:func:`.kernel_cache.digest`).
    """

    def __init__(self, rhs: Callable, n: int, name: str | None = None):
        self._rhs, self.n, self._name = rhs, n, name

    def __getattr__(self, name):
        # Only reached while the attributes are missing: the first use builds them (and
        # imports numba), later uses find them in the instance dict at no cost.
        if name not in ("rhs", "J", "J_batch", "trajectory", "cached", "key"):
            raise AttributeError(name)
        self.__dict__.update(_build(self._rhs, self.n, self._name))
        return self.__dict__[name]


_kernels: dict[str, dict] = {}


def kernels(rhs: Callable, n: int, name: str | None = None) -> Kernels:
    """The kernels for ``rhs`` with n states (built lazily, one set per digest and process).

    ``name``, the problem's, is what stderr names while they compile (silent without one).
    """
    return Kernels(rhs, n, name)


def source(n: int) -> str:
    """The kernel module for n states: :mod:`.kernel_source` and the n-dependent part.

    ``store(d, out)`` is generated with constant indices because the tuple an rhs returns may
    mix types (a literal 0.0 beside an array element), and numba only indexes heterogeneous
    tuples by constants.
    """
    body = "".join(f"    out[{i}] = d[{i}]\n" for i in range(n))
    return (f"{_SOURCE.read_text()}\n\n# For one rhs with n states, by "
            f"arso_bench.engine.compiled.\nn = {n}\n\n\n@numba.njit(**JIT)\n"
            f"def store(d, out):\n{body}")


def _build(rhs: Callable, n: int, name: str | None) -> dict:
    from . import kernel_cache

    try:
        key = kernel_cache.digest(source(n), sorted(RHS_JIT.items()), rhs, kernel_cache.host())
    except kernel_cache.Uncacheable:
        return load(rhs, n, None, name)
    if key not in _kernels:
        _kernels[key] = load(rhs, n, key, name)
    return _kernels[key]


def load(rhs: Callable, n: int, key: str | None, name: str | None = None) -> dict:
    """The entry points, from the cache file named ``key`` (compiled in memory if None);
    their first compile names ``name`` on stderr (if given).

    Not memoised: ``bench`` times a compile into an empty cache and a load from it.
    """
    import numba

    from . import kernel_cache

    f = numba.njit(**RHS_JIT)(rhs)
    module, cached = kernel_cache.load(source(n), key or "uncacheable", {"f": f},
                                       cache=key is not None, label=name, kernels=ANNOUNCED)

    def J_batch(lambdas, x0, U, T, ref, lo, hi):
        # The threads numba runs on now (numba.set_num_threads may change them).
        return module.J_batch(lambdas, x0, U, T, ref, lo, hi, numba.get_num_threads())

    return dict(rhs=module.xdot, J=module.J, J_batch=J_batch,
                trajectory=module.trajectory, cached=cached, key=key)
