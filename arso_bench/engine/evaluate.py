"""J of any named operator or coefficient vector, at the problem's period or another."""
from __future__ import annotations

import numpy as np

from ..operators import Operator
from ..problem import Problem
from .simulation import performance_index
from .realtime import METHODS as REALTIME, realtime_J
from .steppers import milne_reynolds, rk4_at_T

STEPPERS = {"milne-reynolds": milne_reynolds, "rk4": rk4_at_T,
            **{name: lambda p, name=name: realtime_J(p, name) for name in REALTIME}}


def at_period(problem: Problem, T: float | None) -> Problem:
    """``problem`` sampled at T (the same object when T is None or equal), cached."""
    if T is None or T == problem.T:
        return problem
    T, periods = float(T), problem._cache.at_period
    if T not in periods:
        periods[T] = problem.with_T(T)
    return periods[T]


def operator_J(problem: Problem, operator: Operator, T: float | None = None) -> np.ndarray:
    """J (n,) of ``operator`` on ``problem`` at period T (default: the operator's, else the
    problem's); +inf everywhere if the run aborts."""
    p = at_period(problem, T if T is not None else operator.T)
    if operator.lambdas is None:
        return STEPPERS[operator.name](p)
    return performance_index(p, np.array(operator.lambdas))
