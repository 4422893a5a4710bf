"""Cells of a store and the cost of each run in them, read defensively from the records.

A cell is everything that makes runs comparable: the problem (``name`` or ``name:variant``),
its instance if the records name one, N and the budget. Targets are distances above the best
final score known for (problem, instance, N), over every optimizer and budget of the store.

Cost axes: ``evaluations`` (the objective's count) and ``cpu_seconds``. A run's CPU seconds to
a target are its evaluations to the target times the run's CPU seconds per evaluation (ours:
the records hold the CPU time of a whole run, not per trace point, so the cost of an
evaluation is taken as the same throughout a run).
"""
from __future__ import annotations

import json
import math
from collections import defaultdict

from .runtimes import label, runtime, score_of

AXES = {"evaluations": "evaluations (the objective's count)",
        "cpu_seconds": "CPU seconds"}


def instance(record: dict) -> tuple:
    """(problem, instance, N): what a target and a best known score belong to."""
    inst = record.get("instance")
    if isinstance(inst, (list, dict)):
        inst = json.dumps(inst, sort_keys=True)
    return (record["problem"], inst, record["N"])


def order(key: tuple) -> tuple:
    """Sort key of a cell or an instance: by problem, instance, then N as a number."""
    return tuple("" if v is None else str(v) if i == 1 else v for i, v in enumerate(key))


def cell(record: dict) -> tuple:
    """(problem, instance, N, budget): the runs of different optimizers that are compared."""
    return instance(record) + (record.get("budget"),)


def name(key: tuple) -> str:
    """A cell or an instance as text: ``aircraft6 N=2 budget 10000``."""
    problem, inst, N = key[:3]
    text = problem + ("" if inst is None else f" #{inst}") + f" N={N}"
    return text + (f" budget {key[3]}" if len(key) > 3 and key[3] is not None else "")


def by_cell(records: list[dict]) -> dict[tuple, dict[str, list[dict]]]:
    """Runs by cell, then by optimizer label (sorted; each list by seed)."""
    out: dict = defaultdict(lambda: defaultdict(list))
    for r in records:
        out[cell(r)][label(r)].append(r)
    return {k: {o: sorted(rs, key=lambda r: r["seed"]) for o, rs in sorted(v.items())}
            for k, v in sorted(out.items(), key=lambda kv: order(kv[0]))}


def best_scores(records: list[dict]) -> dict[tuple, float]:
    """The lowest final score per (problem, instance, N)."""
    best: dict = {}
    for r in records:
        s = score_of(r)
        best[instance(r)] = min(best.get(instance(r), math.inf), s)
    return best


def per_evaluation(record: dict, axis: str) -> float:
    """The cost of one evaluation of this run on ``axis``; NaN if the record cannot say."""
    if axis == "evaluations":
        return 1.0
    if axis != "cpu_seconds":
        raise ValueError(f"unknown cost axis {axis!r}; known: {', '.join(AXES)}")
    cpu, n = record.get("cpu_seconds"), record.get("evaluations") or 0
    return cpu / n if cpu and n > 0 else math.nan


def cost_to(record: dict, trace: dict | None, target: float, axis: str) -> tuple[float, float]:
    """(cost until the best so far reached ``target``, +inf if never; cost of the whole run).

    ``trace`` as given by :func:`arso_bench.report.runtimes.as_arrays`.
    """
    c = per_evaluation(record, axis)
    return runtime(trace, target) * c, (record.get("evaluations") or 0) * c
