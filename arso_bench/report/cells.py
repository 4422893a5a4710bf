"""Cells of a store and the cost of each run in them, read defensively from the records.

A cell is everything that makes runs comparable: the problem (``name`` or ``name:variant``),
its instance if the records name one, N and the budget. Targets are distances above the
committed reference of (problem, N) (:mod:`arso_bench.references`), or, for a problem the
table lacks, above the best final score of the store over every optimizer and budget.

Cost axes: ``evaluations`` (the objective's count, under the sweep's cost model),
``measured`` (the same calls charged at the measured rates each run recorded: both cost models
side by side, whatever model charged the budget) and ``cpu_seconds``. A run's CPU seconds to
a target are its evaluations to the target times the run's CPU seconds per evaluation (ours:
the records hold the CPU time of a whole run, not per trace point, so the cost of an
evaluation is taken as the same throughout a run).
"""
from __future__ import annotations

import json
import math
from collections import defaultdict

import numpy as np

from .runtimes import label, runtime, score_of
from .units import scored_against

AXES = {"evaluations": "evaluations (the objective's count)",
        "measured": "evaluations at the measured cost of a derivative call",
        "cpu_seconds": "CPU seconds"}


def instance(record: dict) -> tuple:
    """(problem, instance, N): what a target and a best known score belong to. A record's
    ``instance`` of True (its seed's own start, the protocol of record) is no instance of
    another problem: its runs share the cell of (problem, N)."""
    inst = record.get("instance")
    if isinstance(inst, bool):
        inst = None
    elif isinstance(inst, (list, dict)):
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
    """The base of the targets per (problem, instance, N): the committed reference of (problem,
    N) (:mod:`arso_bench.references`, free family: it contains every other) where the table
    has a current one, else the lowest final score in the store (see :func:`bases`)."""
    return {k: v[0] for k, v in bases(records).items()}


def bases(records: list[dict]) -> dict[tuple, tuple[float, str]]:
    """(base, where it comes from) per (problem, instance, N): ``reference`` or ``store``
    (no reference, or a stale one: made under another score unit than these runs were
    scored against)."""
    from ..references import reference

    runs: dict = defaultdict(list)
    for r in records:
        runs[instance(r)].append(r)
    out = {}
    for key, rs in runs.items():
        ref = reference(key[0], key[2])
        if ref is not None and all(current(ref, r) for r in rs):
            out[key] = (ref.score, "reference")
        else:
            out[key] = (min(score_of(r) for r in rs), "store")
    return out


def current(ref, record: dict) -> bool:
    """True unless ``record`` was scored against another unit than ``ref`` was made under
    (its score, recomputed from its J against the reference's unit, disagrees)."""
    return scored_against(record, ref.J_scale) is not False


# A run beats its reference when it scores lower by more than this, in decades (ours: the
# traces' resolution, TRACE_STEP of arso_bench.harness.record; closer is rounding).
BEATEN = 1e-6


def beaten(records: list[dict]) -> list[dict]:
    """The runs whose final score is below their cell's reference by more than BEATEN (the
    reference is then not the best known: refresh the table)."""
    base = bases(records)
    return [r for r in records if base[instance(r)][1] == "reference"
            and score_of(r) < base[instance(r)][0] - BEATEN]


def start_floor(runs) -> float:
    """The lowest start score of ``runs`` (records; +inf if none records one): a target at or
    above it is met by a start before any search, so the report sets no such target."""
    scores = [r["start_score"] for r in runs if r.get("start_score") is not None]
    return min(scores, default=math.inf)


def per_evaluation(record: dict, axis: str) -> float:
    """The cost of one evaluation of this run on ``axis``; NaN if the record cannot say."""
    if axis in ("evaluations", "measured"):
        return 1.0
    if axis != "cpu_seconds":
        raise ValueError(f"unknown cost axis {axis!r}; known: {', '.join(AXES)}")
    cpu, n = record.get("cpu_seconds"), record.get("evaluations") or 0
    return cpu / n if cpu and n > 0 else math.nan


def cost_to(record: dict, trace: dict | None, target: float, axis: str) -> tuple[float, float]:
    """(cost until the best so far reached ``target``, +inf if never; cost of the whole run).

    ``trace`` as given by :func:`arso_bench.report.runtimes.as_arrays`.
    """
    if axis == "measured":
        return measured_cost_to(record, trace, target)
    c = per_evaluation(record, axis)
    return runtime(trace, target) * c, (record.get("evaluations") or 0) * c


def measured_cost_to(record: dict, trace: dict | None, target: float) -> tuple[float, float]:
    """:func:`cost_to` with every call charged at the measured rates the run recorded
    (``measured_costs``): a run that made no derivative call costs what it was charged; one
    that did but recorded no rates (a store made before runs recorded them) is NaN."""
    from ..objective import charge

    if not any((record.get("calls") or [0, 0])[1:]):
        return cost_to(record, trace, target, "evaluations")
    rates = record.get("measured_costs")
    if rates is None or trace is None or "calls" not in trace:
        return math.nan, math.nan
    whole = charge(record["calls"], rates)
    reached = trace["score"] <= target
    if not math.isfinite(target) or not reached.any():
        return math.inf, whole
    return charge(trace["calls"][int(np.argmax(reached))], rates), whole
