"""Prepare, before any worker exists, what every worker of a sweep needs.

The local executor's forkserver imports this module once, before it forks a worker, so that
every worker, and every replacement for one that died:

- starts with the numba kernels of the problems named in ``ARSO_BENCH_WARM`` compiled
  (seconds each) instead of compiling them again;
- runs the optimizer plugins as they were when the sweep started, imported here once, not
  whatever their files hold when a replacement worker would import them;
- and the forkserver itself ends when the sweep does, however it does
  (:mod:`arso_bench.harness.lifeline`).

A forkserver can only be given modules to import, hence a module whose import does the work.

Only the single-candidate kernel is compiled here, never the batched one: compiling a
``parallel=True`` kernel loads numba's threading layer (GNU OpenMP on Linux wheels), after
which every fork of the server aborts ("fork() called from a process already using GNU
OpenMP"). Workers compile the batched kernel themselves when a method first asks for it.
"""
import os
import warnings

from ..scoring import J_scale
from ..registry import get_problem
from ..plugins import PluginError, optimizers
from .executors import WARM_VARIABLE
from .lifeline import die_with_parent


def warm(names: str) -> None:
    """Compile the kernels of the comma-separated problem ``names`` and import every
    optimizer plugin; failures only warn (each worker then meets the same error in its
    runs, which records it)."""
    for name in filter(None, names.split(",")):
        try:
            J_scale(get_problem(name))
        except Exception as exc:  # an exception here would take the forkserver down
            warnings.warn(f"could not compile problem {name!r} ahead: {exc}")
    for name in optimizers.names():
        try:
            optimizers.load(name)
        except PluginError:
            pass  # a broken plugin is reported by the run that asks for it


# First, so that a sweep killed while this compiles takes the forkserver with it; if the
# sweep was already gone, the forkserver finds its "alive" pipe closed and stops.
die_with_parent()
warm(os.environ.get(WARM_VARIABLE, ""))
