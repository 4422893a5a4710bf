"""Statistics of a store: best known scores, runtimes to targets, curves, the Pareto front.

Definitions (ours, after COCO's):

- The best known score of a (problem, N) is the lowest final score of any run in the store.
- A run reaches distance d when its best-so-far score is <= best known + d decades; its
  runtime to d is the evaluation count at which that first happened (from its trace), +inf
  if never. Medians of runtimes count the runs that never got there as +inf, so a median is
  finite only when at least half the runs got there.
- A run is on the front if no other final J of the same (problem, N) dominates it (the
  paper's vector rule, :func:`arso_bench.scoring.dominates`).
"""
from __future__ import annotations

import math
from collections import defaultdict

import numpy as np


DISTANCES = (1.0, 0.1, 0.01)
# Targets of the runtime ECDF: ten log-spaced distances from 1 to 0.001 decades.
ECDF_DISTANCES = tuple(np.logspace(0, -3, 10))


def label(record: dict) -> str:
    """The optimizer's name, with its non-default options if any: ``arso[rule=score]``,
    and its family unless free: ``arso@consistent``."""
    options, family = record["options"], record.get("family", "free")
    name = record["optimizer"] + ("" if family == "free" else f"@{family}")
    if not options:
        return name
    return f"{name}[{','.join(f'{k}={v}' for k, v in sorted(options.items()))}]"


def score_of(record_or_value) -> float:
    v = record_or_value["score"] if isinstance(record_or_value, dict) else record_or_value
    return math.inf if v is None else float(v)


def best_known(records: list[dict]) -> dict[tuple[str, int], dict]:
    """The best run (lowest final score) per (problem, N)."""
    best: dict[tuple[str, int], dict] = {}
    for r in records:
        key = (r["problem"], r["N"])
        if key not in best or score_of(r) < score_of(best[key]):
            best[key] = r
    return best


def groups(records: list[dict]) -> dict[tuple[str, str, int], list[dict]]:
    """Runs by (problem, optimizer label, N), sorted by key, each list by seed."""
    out: dict = defaultdict(list)
    for r in records:
        out[(r["problem"], label(r), r["N"])].append(r)
    return {k: sorted(v, key=lambda r: r["seed"]) for k, v in sorted(out.items())}


def as_arrays(trace: dict) -> dict:
    """A stored trace with ``evaluations``, ``score`` (null -> +inf) and ``calls``, where
    recorded, as float arrays."""
    out = {**trace, "evaluations": np.asarray(trace["evaluations"], float),
           "score": np.array([np.inf if s is None else s for s in trace["score"]], float)}
    if "calls" in trace:
        out["calls"] = np.asarray(trace["calls"], float).reshape(-1, 4)
    return out


def runtime(trace: dict | None, target: float) -> float:
    """Evaluations until the best so far first reached ``target``; +inf if never.

    ``trace`` as given by :func:`as_arrays`.
    """
    if trace is None or not math.isfinite(target):
        return math.inf
    reached = trace["score"] <= target
    return float(trace["evaluations"][np.argmax(reached)]) if reached.any() else math.inf


def curve(trace: dict | None, grid: np.ndarray) -> np.ndarray:
    """The best-so-far score at each evaluation count of ``grid`` (NaN before the first).

    After a run's last evaluation its best so far stays where it ended.
    """
    out = np.full(len(grid), np.nan)
    if trace is None or not trace["evaluations"].size:
        return out
    k = np.searchsorted(trace["evaluations"], grid, side="right") - 1
    out[k >= 0] = trace["score"][k[k >= 0]]
    return out


def front(records: list[dict]) -> set[str]:
    """Run ids whose final J no other run of the list dominates (the paper's rule,
    :func:`arso_bench.scoring.dominates`, over every pair at once)."""
    finite = [r for r in records if r["J"] is not None and None not in r["J"]]
    if not finite:
        return set()
    J = np.array([r["J"] for r in finite], float)
    ok = np.isfinite(J).all(axis=1)  # an aborted J dominates nothing
    K, L = J[:, None, :], J[None, :, :]  # K[a] dominates L[b]
    dominated = (ok[:, None] & (K <= L).all(axis=2) & (K < L).any(axis=2)).any(axis=0)
    return {r["run_id"] for r, d in zip(finite, dominated) if not d}


def quartiles(values) -> tuple[float, float, float]:
    """Lower quartile, median and upper quartile (+inf counted as a value)."""
    v = np.asarray(values, float)
    if v.size == 0:
        return (math.nan,) * 3
    with np.errstate(invalid="ignore"):
        return tuple(float(q) for q in np.percentile(v, [25, 50, 75], method="lower"))


def summary(records: list[dict], traces: dict[str, dict],
            bases: dict[tuple[str, int], float] | None = None) -> list[dict]:
    """One row per (problem, optimizer, N): final score, shares within DISTANCES of the target
    base, median runtimes to them, median evaluations, wall and CPU time, share on the front.

    ``traces`` maps run ids to traces as given by :func:`as_arrays`; ``bases`` maps (problem,
    N) to the score the distances are measured from (the report passes the references,
    :func:`arso_bench.report.cells.best_scores`), by default the best known of the store.
    The row's ``best_known`` is the store's best, ``target_base`` the base.
    """
    best = best_known(records)
    on_front = set()
    by_problem_N: dict = defaultdict(list)
    for r in records:
        by_problem_N[(r["problem"], r["N"])].append(r)
    for runs in by_problem_N.values():
        on_front |= front(runs)
    rows = []
    for (problem, name, N), runs in groups(records).items():
        b = score_of(best[(problem, N)]) if bases is None else bases[(problem, N)]
        scores = [score_of(r) for r in runs]
        q25, q50, q75 = quartiles(scores)
        variant = next((r["variant"] for r in runs if r["variant"] is not None), None)
        row = {"problem": problem, "variant": variant, "optimizer": name, "N": N,
               "runs": len(runs), "errors": sum(r["status"] == "error" for r in runs),
               "best_known": score_of(best[(problem, N)]), "target_base": b, "score_q25": q25, "score_median": q50, "score_q75": q75}
        for d in DISTANCES:
            row[f"share_within_{d:g}"] = float(np.mean([math.isfinite(s) and s <= b + d
                                                        for s in scores]))
        for d in DISTANCES:
            row[f"evals_to_{d:g}"] = float(np.median(
                [runtime(traces.get(r["run_id"]), b + d) for r in runs]))
        row["evaluations_median"] = float(np.median([r["evaluations"] for r in runs]))
        row["wall_seconds_median"] = float(np.median([r["wall_seconds"] for r in runs]))
        row["cpu_seconds_median"] = float(np.median([r.get("cpu_seconds", math.nan)
                                                     for r in runs]))
        row["share_on_front"] = float(np.mean([r["run_id"] in on_front for r in runs]))
        # The cell's best operator, in full, for `export --store DIR --run RUN_ID`.
        cell_best = min(runs, key=score_of)
        row["best_run_id"] = cell_best["run_id"]
        row["best_lambdas"] = " ".join(repr(float(v)) for v in cell_best.get("lambdas") or [])
        rows.append(row)
    return rows
