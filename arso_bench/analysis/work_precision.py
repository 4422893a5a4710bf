"""Work-precision: accuracy against derivative evaluations per simulated second, for operators
tuned at N = 1..4 and several sample periods T, beside classical operators at the same T.

The periods follow the problem: T_0 / 4, T_0 / 2, T_0 and 2 T_0 for a problem of period T_0
(for aircraft6, T_0 = 0.5 s, the paper's 0.125 to 1 s), so that every problem is seen at its
own operating point and a factor of two either side.

Cost is what a real-time simulator pays: derivative evaluations per second of simulated
time, evals_per_step / T (1/T for a lambda-operator, 2/T for Milne-Reynolds, 4/T for RK4).
Error is the shared score, mean_i log10(J_i / s_i) (:mod:`arso_bench.scoring`), with ONE
scale for every T: s_i is each state's signal sampled at the problem's own period, so that
points at different T are comparable. Each J_i is kept as well.

Ours:

- Tuning method: ``nelder-mead`` when it is registered (a local method, quick to converge
  from a good start at N <= 4), run to the score's resolution (``xatol = 1e-10``, ``fatol =
  1e-12``: a diagram of tuned operators needs their optimum, and scipy's own 1e-4 stops the
  simplex short at N = 3 on aircraft6), else ``arso``; seed 0 and the given budget per
  (N, T).
- Start at each (N, T): the best-scoring of forward difference embedded, Adams-Bashforth N
  and the operator tuned at N - 1 (embedded with a trailing 0) at the same T. Scoring the
  three candidate starts is not charged to the budget; the tuned operator is therefore never
  worse than Adams-Bashforth N or than the tuned N - 1. When all three abort (aircraft6 at
  T = 1 s), the start is forward difference scaled down, c (1, 0, ..., 0) with the largest
  c in 1, 0.95, ..., 0.05 that the stability screen (:mod:`.screen`) passes: inconsistent,
  but stable, and a local method can move on from there.
- Periods that do not divide the horizon are skipped.
- In an operator family (:mod:`arso_bench.family`) the tuning searches the family, and the
  starts are the three above that lie in it, with the family's own default start (theta = 0,
  Adams-Bashforth P embedded) beside them; when all abort the search starts from that default,
  as no scaled forward difference is consistent. An N <= P is skipped: ``order:P`` leaves
  nothing to search there, and Adams-Bashforth N is among the classical operators already.

References
----------
Hairer, Norsett, Wanner, Solving Ordinary Differential Equations I, sec. II.1 and III.7
(work-precision diagrams).
Beale and Cook, J. Aircraft 15 (1978), Sec. IV ("computation time per second of simulation").
"""
from __future__ import annotations

import csv
from dataclasses import dataclass

import numpy as np

from ..engine.evaluate import at_period, operator_J
from ..engine.simulation import performance_index
from ..family import conditions_of, get_family
from ..scoring import J_scale, score
from ..registry import list_optimizers
from ..operators import REAL_TIME_NAMES, adams_bashforth, get_operator
from ..api import optimize
from ..problem import Problem, ProblemError
from ..linear.screen import stability_screen

PERIOD_FACTORS = (0.25, 0.5, 1.0, 2.0)
PARAMS = (1, 2, 3, 4)
CLASSICAL = ("ab1", "ab2", "ab3", "ab4", "milne-reynolds", "rk4", *REAL_TIME_NAMES)
BUDGET = 2000


@dataclass(frozen=True)
class Point:
    """One operator at one period.

    Attributes
    ----------
    operator : str
        ``"tuned-N<N>"`` or a classical operator's name.
    T : float
    evals_per_second : float
    score : float
        mean_i log10(J_i / s_i) on the common scale; +inf for an aborted run.
    J : tuple of float, length n
    lambdas : tuple of float or None
        For lambda-operators.
    evaluations : int
        Evaluations the tuning spent (0 for a classical operator).
    family : str or None
        The family a tuned operator was searched in; None for a classical operator.
    """

    operator: str
    T: float
    evals_per_second: float
    score: float
    J: tuple[float, ...]
    lambdas: tuple[float, ...] | None = None
    evaluations: int = 0
    family: str | None = None

    @property
    def aborted(self) -> bool:
        return not np.isfinite(self.score)


SIMPLEX_TO_RESOLUTION = dict(xatol=1e-10, fatol=1e-12)


def tuning_method() -> str:
    """``nelder-mead`` if registered, else ``arso``."""
    return "nelder-mead" if "nelder-mead" in list_optimizers() else "arso"


def periods_for(problem: Problem) -> tuple[float, ...]:
    """The problem's own period times PERIOD_FACTORS."""
    return tuple(f * problem.T for f in PERIOD_FACTORS)


def searched_params(params, family: str = "free") -> tuple[list[int], list[int]]:
    """The N of ``params`` that ``family`` leaves something to search, and the others."""
    P = conditions_of(family)
    return [N for N in params if N > P], [N for N in params if N <= P]


def work_precision(problem: Problem, *, budget: int = BUDGET, periods=None, params=PARAMS,
                   method: str | None = None, seed: int = 0,
                   family: str = "free") -> list[Point]:
    """Every tuned and classical operator at every period that divides the horizon.

    Parameters
    ----------
    problem : Problem
        Its own T fixes the scale of the score.
    budget : int
        Evaluations per tuning run.
    periods : sequence of float, optional
        Default :func:`periods_for` the problem.
    params : sequence of int
        The N to tune.
    method : str, optional
        Default :func:`tuning_method`.
    seed : int
    family : str
        ``free``, ``consistent`` or ``order:P``: the search space of every tuning; the N it
        leaves nothing to search (:func:`searched_params`) are not tuned.

    Returns
    -------
    list of Point
        Tuned operators first (by N, then T), then the classical ones.
    """
    method = method or tuning_method()
    periods = periods_for(problem) if periods is None else periods
    scale = J_scale(problem)
    points = []
    for T in usable_periods(problem, periods):
        p = at_period(problem, T)
        previous = None
        for N in searched_params(params, family)[0]:
            fam = get_family(family, N)
            starts = [np.eye(1, N).ravel(), np.array(adams_bashforth(N))]
            if previous is not None and previous.size == N - 1:
                starts.append(np.append(previous, 0.0))
            if fam.P:
                starts = [s for s in starts if fam.contains(s)] + [fam.c]
            s0 = [score(performance_index(p, s), scale) for s in starts]
            start = starts[int(np.argmin(s0))] if np.isfinite(min(s0)) else \
                _stable_start(p, N) if fam.P == 0 else fam.c
            r = optimize(p, method, N, seed=seed, budget=budget, start=start, family=family,
                         options=SIMPLEX_TO_RESOLUTION if method == "nelder-mead" else None)
            lam = np.array(r.lambdas) if r.lambdas is not None else start
            J = performance_index(p, lam)
            previous = lam
            points.append(Point(f"tuned-N{N}", T, 1.0 / T, score(J, scale), tuple(J),
                                tuple(map(float, lam)), r.evaluations, family))
    for name in CLASSICAL:
        op = get_operator(name)
        for T in usable_periods(problem, periods):
            J = operator_J(problem, op, T)
            points.append(Point(name, T, op.evals_per_step / T, score(J, scale), tuple(J),
                                op.lambdas))
    return points


def _stable_start(problem: Problem, N: int) -> np.ndarray:
    """c (1, 0, ..., 0) with the largest c in 1, 0.95, ..., 0.05 predicted stable (else c = 1)."""
    screen, e1 = stability_screen(problem), np.eye(1, N).ravel()
    return next((c * e1 for c in np.arange(20, 0, -1) / 20 if not screen(c * e1)), e1)


def usable_periods(problem: Problem, periods) -> list[float]:
    """The periods that divide the problem's horizon, in order."""
    out = []
    for T in periods:
        try:
            problem.with_T(T)
        except ProblemError:
            continue
        out.append(float(T))
    return out


def front(points: list[Point]) -> list[Point]:
    """The cheapest point for each new best score: who wins at which cost, cheapest first."""
    out, best = [], np.inf
    for pt in sorted(points, key=lambda p: (p.evals_per_second, p.score)):
        if pt.score < best:
            out.append(pt)
            best = pt.score
    return out


def write_csv(points: list[Point], path, state_names) -> None:
    """One row per point: operator, the family it was tuned in (empty for a classical one),
    T, cost, score, aborted, lambdas, J per state."""
    n_lam = max((len(p.lambdas) for p in points if p.lambdas), default=0)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["operator", "family", "T", "evals_per_second", "score", "aborted",
                    "evaluations"]
                   + [f"lambda_{j}" for j in range(n_lam)] + [f"J_{s}" for s in state_names])
        for p in points:
            lam = list(p.lambdas or ()) + [""] * (n_lam - len(p.lambdas or ()))
            w.writerow([p.operator, p.family or "", p.T, p.evals_per_second, p.score,
                        int(p.aborted), p.evaluations] + lam + list(p.J))
