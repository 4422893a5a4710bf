"""``list``: the installed problems, optimizers and suites, and the plugins that failed to load."""
from __future__ import annotations

from .. import plugins
from ..registry import describe_problem, get_optimizer, get_suite

NAME = "list"
HELP = "list installed problems, optimizers and suites, and plugins that failed to load"
EXAMPLE = "python -m arso_bench list"


def add_arguments(parser):
    pass


def run(args) -> int:
    failed: dict[str, str] = {}
    print("problems:")
    # As each plugin describes itself: its reference and rhs are checked when a command uses it.
    for name in plugins.problems.names():
        try:
            p = describe_problem(name)
            print(f"  {name:22s} n={p.n:<3d} T={p.T:g} s  {p.summary}")
        except Exception as exc:  # any plugin fault is reported by name; the rest still list
            failed[f"problem {name}"] = f"{type(exc).__name__}: {exc}"
    print("optimizers:")
    for name in plugins.optimizers.names():
        try:
            opt = get_optimizer(name)
            flags = [f for f, on in (("vector", opt.vector_valued), ("gradient", opt.uses_gradient),
                                     ("bounds", opt.needs_bounds)) if on]
            print(f"  {name:22s} {','.join(flags):18s} {opt.summary}")
        except Exception as exc:
            failed[f"optimizer {name}"] = f"{type(exc).__name__}: {exc}"
    print("suites:")
    for name in plugins.suites.names():
        try:
            suite = get_suite(name)
            print(f"  {name:22s} {len(suite.cells)} instances, budget {suite.rule()}  "
                  f"{suite.summary}")
        except Exception as exc:
            failed[f"suite {name}"] = f"{type(exc).__name__}: {exc}"
    if failed:
        print("failed to load:")
        for what, why in failed.items():
            print(f"  {what}: {why}")
    return 0
