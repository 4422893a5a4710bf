"""The start of a user's tuning: the best classical operator of that N that runs.

A user tuning their own model should not start where no one would simulate, at forward
difference padded with zeros, when Adams-Bashforth N (or another named operator of N
coefficients) already does better on that model: the optimizer then spends its budget
reaching what is known. Our choice, for the commands that tune for a user (``optimize``,
``generalize``, ``optimize --train``):

- the candidates are the named lambda-operators of :data:`arso_bench.operators.OPERATORS`
  with exactly N coefficients (``fd`` and ``ab1`` at N = 1, ``delayed-tustin`` and ``ab2``
  at N = 2, ``abN`` up to N = 6) that lie in the family searched;
- the start is the one with the lowest score among those whose run ends (finite J), the
  first in the table's order on a tie;
- if none runs (or there is none, N > 6), the start is the family's own default, forward
  difference padded with zeros (or Adams-Bashforth P embedded in ``order:P``), as the
  benchmark's ``--start paper`` is, and the caller says so.

The benchmark sweep (``run``) does not use this: its instances keep their own starts, so that
every optimizer is measured from the same point whatever the classics score.

References
----------
Hairer, Norsett, Wanner, Solving Ordinary Differential Equations I, sec. III.1 (Adams).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..engine.simulation import performance_index
from ..family import Family
from ..operators import OPERATORS
from ..scoring import J_scale, score
from .ensemble import aggregate


@dataclass(frozen=True)
class Start:
    """A start of a tuning, named.

    Attributes
    ----------
    name : str
        The operator's name (``ab2``), ``fd`` for the fallback, or what the user gave.
    lambdas : tuple of float
        The start, N coefficients, newest first.
    score : float
        Its score on the problem (+inf if its run aborts).
    kind : str
        ``classical`` (the best named operator that runs), ``default`` (none ran: the
        family's default start) or ``given`` (by the caller).
    """

    name: str
    lambdas: tuple[float, ...]
    score: float
    kind: str = "classical"


def scorer(problems, rule: str = "worst") -> Callable[[np.ndarray], float]:
    """The score of lambdas on one problem, or on several by the training aggregate ``rule``
    (:func:`arso_bench.analysis.ensemble.aggregate`), as ``optimize --train`` minimises it."""
    problems = list(problems)
    if len(problems) == 1:
        p = problems[0]
        return lambda lam: float(score(performance_index(p, np.asarray(lam, dtype=float)),
                                       J_scale(p)))
    scale = aggregate(np.array([J_scale(p) for p in problems]), rule)

    def ensemble_score(lam) -> float:
        lam = np.asarray(lam, dtype=float)
        J = np.array([performance_index(p, lam) for p in problems])
        return float(score(aggregate(J, rule), scale))
    return ensemble_score


def candidates(family: Family) -> list[tuple[str, tuple[float, ...]]]:
    """(name, lambdas) of the named lambda-operators of N = ``family.N`` coefficients in
    ``family``, in the table's order."""
    return [(op.name, op.lambdas) for op in OPERATORS.values()
            if op.lambdas is not None and len(op.lambdas) == family.N
            and family.contains(op.lambdas)]


def fallback(family: Family) -> tuple[str, tuple[float, ...]]:
    """The family's default start: forward difference padded with zeros (free, consistent),
    or Adams-Bashforth P embedded (``order:P``, P >= 2), as :class:`arso_bench.Objective`
    takes it."""
    if family.P <= 1:
        return "fd", (1.0,) + (0.0,) * (family.N - 1)
    return f"ab{family.P}", tuple(float(v) for v in family.c)


def classical_start(score_of: Callable[[np.ndarray], float], family: Family) -> Start:
    """The named operator of N coefficients in ``family`` with the lowest finite score.

    Parameters
    ----------
    score_of : callable
        lambdas (N,) -> score, +inf for an aborted run (:func:`scorer`).
    family : Family
        The search space; its N is the number of lambdas.

    Returns
    -------
    Start
        Of kind ``default``, the family's default start, where none runs.
    """
    best = None
    for name, lam in candidates(family):
        s = score_of(np.array(lam))
        if math.isfinite(s) and (best is None or s < best.score):
            best = Start(name, lam, s)
    if best is not None:
        return best
    name, lam = fallback(family)
    return Start(name, lam, score_of(np.array(lam)), kind="default")
