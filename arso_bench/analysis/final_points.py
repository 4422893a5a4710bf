"""Where the optimizers' runs ended, per optimizer, and the hypervolume they dominate.

Read from a store's ``runs.jsonl``: each record's final ``lambdas`` and ``J``, for one problem
(input history included) and one N. In the normalised space f_i = log10(J_i / s_i), s_i each
state's signal (:func:`arso_bench.scoring.J_scale`), with the reference point f = 0 (every
error as large as its signal), a run's hypervolume is the volume of the box between its
final point and the origin, zero if it does not integrate some state (J_i > s_i), aborted,
or ended without a point (ours). An optimizer's seeds together dominate the
union of their boxes. A run whose recorded J its recorded lambdas no longer reproduce was
made with another version of the problem; it is kept apart as stale and left out of both.

References
----------
Zitzler, Thiele, "Multiobjective evolutionary algorithms: a comparative case study and the
strength Pareto approach", IEEE Trans. Evol. Comp. 3 (1999).
"""
from __future__ import annotations

import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..engine.simulation import performance_index
from ..scoring import J_scale
from ..registry import get_problem
from ..problem import Problem
from .hypervolume import hypervolume
from .normalised_objectives import normalised


REQUIRED = frozenset({"problem", "optimizer", "N", "seed", "status", "lambdas", "J"})


@dataclass(frozen=True)
class FinalPoints:
    """One optimizer's final points on one problem and N, one row per run.

    Attributes
    ----------
    optimizer : str
    seeds : ndarray of int, shape (R,)
    lambdas : ndarray, shape (R, N)
        NaN for a run that ended without a point.
    f : ndarray, shape (R, n)
        log10(J / J_scale); +inf for an aborted run or one without a point.
    status : ndarray of str, shape (R,)
    stale : ndarray of bool, shape (R,)
        The recorded J differs from J of the recorded lambdas on ``problem`` as it is now.
    hypervolume_runs : ndarray, shape (R,)
        Each run's own hypervolume (NaN for a stale run).
    hypervolume_union : float
        The hypervolume of the final points of all runs that are not stale, together.
    """

    optimizer: str
    seeds: np.ndarray
    lambdas: np.ndarray
    f: np.ndarray
    status: np.ndarray
    stale: np.ndarray
    hypervolume_runs: np.ndarray
    hypervolume_union: float

    @property
    def hypervolume_median(self) -> float:
        """Median of the single-run hypervolume over the runs not stale (NaN if none)."""
        fresh = self.hypervolume_runs[~self.stale]
        return float(np.median(fresh)) if fresh.size else float("nan")


def read_runs(path) -> list[dict]:
    """The records of a ``runs.jsonl``; a truncated last line (a killed writer) is skipped.

    Raises
    ------
    ValueError
        If the file is missing, a line before the last is not JSON, or a line is not a run
        record (a JSON object with at least the fields in ``REQUIRED``).
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    lines = path.read_text().splitlines()
    records = []
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            if number == len(lines):
                warnings.warn(f"{path}: skipping a truncated last line", stacklevel=2)
                continue
            raise ValueError(f"{path}, line {number}: not a JSON record") from None
        if not isinstance(record, dict) or not REQUIRED <= record.keys():
            raise ValueError(f"{path}, line {number}: not a run record with the fields "
                             + ", ".join(sorted(REQUIRED)))
        records.append(record)
    return records


def final_points(records: list[dict], problem: Problem, N: int = 2) -> list[FinalPoints]:
    """Group the records of ``problem`` (same input history) and N by optimizer.

    Parameters
    ----------
    records : list of dict
        Run records with at least ``problem``, ``optimizer``, ``N``, ``seed``, ``status``,
        ``lambdas`` and ``J`` (a list, null entries for non-finite values).
    problem : Problem
    N : int

    Returns
    -------
    list of FinalPoints
        One per optimizer, sorted by name; runs sorted by seed.
    """
    unit = J_scale(problem)
    runs: dict[str, list[dict]] = {}
    for record in records:
        if int(record["N"]) == N and _same_problem(record["problem"], problem):
            runs.setdefault(record["optimizer"], []).append(record)
    out = []
    for optimizer in sorted(runs):
        group = sorted(runs[optimizer], key=lambda r: int(r["seed"]))
        lambdas = np.array([_vector(r.get("lambdas"), N, np.nan) for r in group])
        J = np.array([_vector(r.get("J"), problem.n, np.inf) for r in group])
        f = normalised(J, unit)
        stale = _stale(problem, lambdas, J)
        out.append(FinalPoints(
            optimizer=optimizer, seeds=np.array([int(r["seed"]) for r in group]),
            lambdas=lambdas, f=f, status=np.array([str(r["status"]) for r in group]),
            stale=stale,
            hypervolume_runs=np.array([np.nan if old else hypervolume(row)
                                       for row, old in zip(f, stale)]),
            hypervolume_union=hypervolume(f[~stale])))
    return out


def _same_problem(name: str, problem: Problem) -> bool:
    """Whether a record's problem name is ``problem`` with the same input history."""
    if name.partition(":")[0] != problem.name:
        return False
    return get_problem(name).variant == problem.variant


def _stale(problem: Problem, lambdas: np.ndarray, J: np.ndarray) -> np.ndarray:
    """Mask of the runs with a point whose recorded J, J(lambdas) does not reproduce."""
    stale = np.zeros(len(lambdas), dtype=bool)
    has = np.isfinite(lambdas).all(axis=1)
    if has.any():
        now = performance_index(problem, lambdas[has])
        same = np.isclose(now, J[has], rtol=1e-6, atol=0) | (np.isinf(now) & np.isinf(J[has]))
        stale[has] = ~same.all(axis=1)
    return stale


def _vector(values, size: int, missing: float) -> np.ndarray:
    """A record's list as floats, ``missing`` for null entries and throughout if absent."""
    if values is None or len(values) != size:
        return np.full(size, missing)
    return np.array([missing if v is None else float(v) for v in values])
