"""The effect of the stability screen on a search: the same runs with the screen off and on.

Each seed runs the optimizer twice from the same start with the same budget, once with the
universal option ``screen_unstable`` and once without. Per run: evaluations spent,
candidates screened, the best score, and the evaluations at which the best so far first
reached each target (None if it never did). A target is a gain on the start: the start's
score less 0.5, 1 or 1.5 decades by default (ours; the score of :mod:`arso_bench.scoring`
is in decades of each state's signal, so a gain is a factor of 10^gain in the geometric
mean error). A start that aborts has no score to gain on, and no target is reached.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np

from ..engine.simulation import performance_index
from ..family import get_family
from ..scoring import J_scale, score
from ..api import optimize
from ..problem import Problem
from ..linear.screen import stability_screen

GAINS = (0.5, 1.0, 1.5)


@dataclass(frozen=True)
class EffectRow:
    """One run of the comparison."""

    screen: bool
    seed: int
    evaluations: int
    screened: int
    score: float
    to_target: tuple[int | None, ...]
    status: str
    lambdas: tuple[float, ...] | None


def screen_effect(problem: Problem, optimizer: str, N: int, *, start=None, budget: int = 2000,
                  seeds=range(5), gains=GAINS, options: dict | None = None,
                  family: str = "free") -> list[EffectRow]:
    """Run ``optimizer`` with the screen off and on for every seed.

    Parameters
    ----------
    problem : Problem
    optimizer : str
        A registered optimizer name.
    N : int
    start : array_like (N,), optional
        Default forward difference embedded.
    budget : int
    seeds : iterable of int
    gains : sequence of float
        Decades below the start's score, the same for both arms (the start is scored here,
        outside the runs: with the screen on, a run never evaluates a start it rejects).
    options : dict, optional
        The optimizer's own options, the same in both arms.
    family : str
        The search space of both arms (:mod:`arso_bench.family`); ``start`` must lie in it.

    Returns
    -------
    list of EffectRow
        Screen off then on, per seed.
    """
    lam0 = get_family(family, N).default_start() if start is None else start
    first = float(score(performance_index(problem, np.asarray(lam0, float)), J_scale(problem)))
    rows = []
    for seed in seeds:
        for screen in (False, True):
            with warnings.catch_warnings():
                # A start the screen rejects is what this experiment measures, not news.
                warnings.filterwarnings("ignore", ".*the stability screen rejects the start",
                                        UserWarning)
                r = optimize(problem, optimizer, N, seed=seed, budget=budget, start=start,
                             options={**(options or {}), "screen_unstable": screen},
                             family=family)
            reached = tuple(next((p.evaluations for p in r.trace if p.score <= first - gain),
                                 None) if np.isfinite(first) else None for gain in gains)
            rows.append(EffectRow(screen, int(seed), r.evaluations, r.screened, r.score,
                                  reached, r.status, r.lambdas))
    return rows


def costs(problem: Problem, lambdas, repeats: int = 2000) -> tuple[float, float]:
    """Seconds per screen and per simulation of ``lambdas`` (N,), best of five blocks.

    The best block is the least disturbed by other load on the machine (ours).
    """
    lam = np.asarray(lambdas, dtype=float)
    screen = stability_screen(problem)
    screen(lam)
    performance_index(problem, lam)
    out = []
    for f in (lambda: screen(lam), lambda: performance_index(problem, lam)):
        blocks = []
        for _ in range(5):
            t0 = time.perf_counter()
            for _ in range(repeats):
                f()
            blocks.append((time.perf_counter() - t0) / repeats)
        out.append(min(blocks))
    return out[0], out[1]
