"""A store's runs as best-so-far f against evaluations: what the COCO and IOH writers share.

Choices (ours):

- f = 10**score, the geometric mean over states of J_i / s_i (s_i the state's signal,
  :mod:`arso_bench.scoring`): positive,
  minimised, and a ratio, as both post-processors expect of an objective value; a score
  whose power overflows, or that is null (an aborted best so far), is f = +inf;
- a function is a (problem, instance) of the store, numbered 1, 2, ... in the order of
  :func:`arso_bench.report.cells.order`; its dimension is N;
- an instance is a seed: the store's distinct seeds, sorted, numbered 1, 2, ... (runs of one
  replicate share a seed across optimizers and N, so they share an instance number; both
  formats want small integers, and iohinspector stores them in 16 bits);
- an algorithm is an optimizer label (:func:`arso_bench.report.runtimes.label`), with its
  budget appended where the store holds more than one;
- a run that ended in an error, or made no evaluation, is left out (it has no trace);
- each run's points are its stored trace points, and a last point at the record's own
  evaluation count, where the run stopped, with the best so far it ended on. A run whose
  first point comes after evaluation 1 (a first call charged more than one evaluation) gets a
  point at evaluation 1 with f = +inf: nothing was known yet.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..report.cells import instance, order
from ..report.runtimes import as_arrays, label


@dataclass(frozen=True)
class Run:
    """One run of the store, ready to be written.

    Attributes
    ----------
    record : dict
        The run's record.
    algorithm : str
        The algorithm's name (label, and budget where needed).
    function : int
        The function's number, from 1.
    instance : int
        The instance's number, from 1 (the seed's rank).
    evaluations : ndarray of int, shape (m,)
        Evaluation counts of the points, increasing, the first 1, the last the record's.
    f : ndarray, shape (m,)
        Best-so-far f = 10**score at each point, +inf before the first finite one.
    """

    record: dict
    algorithm: str
    function: int
    instance: int
    evaluations: np.ndarray
    f: np.ndarray

    @property
    def key(self) -> tuple:
        """(problem, instance, N), the key of a reference score."""
        return instance(self.record)

    @property
    def N(self) -> int:
        return self.record["N"]


def f_of(score) -> np.ndarray:
    """10**score, +inf where the score is +inf, NaN or too large for a double."""
    s = np.asarray(score, float)
    with np.errstate(over="ignore", invalid="ignore"):
        f = np.power(10.0, s)
    return np.where(np.isnan(f), np.inf, f)


def kept(records: list[dict]) -> list[dict]:
    """The runs that can be written: no error, at least one evaluation."""
    return [r for r in records if r["status"] != "error" and (r.get("evaluations") or 0) >= 1]


def functions(records: list[dict]) -> dict[tuple, int]:
    """(problem, instance) -> function number, from 1, in the store's cell order."""
    keys = sorted({instance(r)[:2] for r in records}, key=order)
    return {k: i for i, k in enumerate(keys, 1)}


def function_name(key: tuple) -> str:
    """``aircraft6`` or ``aircraft6 #INSTANCE``, as :func:`arso_bench.report.cells.name`."""
    problem, inst = key
    return problem if inst is None else f"{problem} #{inst}"


def instances(records: list[dict]) -> dict[int, int]:
    """seed -> instance number, from 1, in the order of the seeds."""
    return {seed: i for i, seed in enumerate(sorted({r["seed"] for r in records}), 1)}


def algorithms(records: list[dict]) -> dict[int, str]:
    """id(record) -> algorithm name: the label, with ``_budget{B}`` if budgets differ."""
    several = len({r.get("budget") for r in records}) > 1
    return {id(r): label(r) + (f"_budget{r.get('budget')}" if several else "")
            for r in records}


def safe(name: str) -> str:
    """``name`` as one path component: characters other than letters, digits and ``.+=-``
    become ``_``."""
    return re.sub(r"[^\w.+=-]", "_", name)


def points(record: dict, trace: dict | None) -> tuple[np.ndarray, np.ndarray]:
    """(evaluations, f) of one run, with the first and last points described above."""
    t = as_arrays(trace or {"evaluations": [], "score": []})
    e, f = t["evaluations"].astype(np.int64), f_of(t["score"])
    last = int(record["evaluations"])
    end = f[-1] if f.size else math.inf
    if not e.size or e[0] > 1:
        e, f = np.concatenate([[1], e]), np.concatenate([[math.inf], f])
    if e[-1] < last:
        e, f = np.concatenate([e, [last]]), np.concatenate([f, [end]])
    return e, f


def runs(records: list[dict], traces: dict) -> list[Run]:
    """Every run of the store that can be written (:func:`kept`), as :class:`Run`."""
    records = kept(records)
    fid, iid, alg = functions(records), instances(records), algorithms(records)
    out = []
    for r in records:
        e, f = points(r, traces.get(r["run_id"]))
        out.append(Run(r, alg[id(r)], fid[instance(r)[:2]], iid[r["seed"]], e, f))
    return out
