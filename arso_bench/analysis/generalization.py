"""The generalisation test: tune on one input history, judge on others.

The paper (Sec. IV): "The simulations were tested with two other control functions of the same
general type as the first. All errors remained of the same order of magnitude." We make that
checkable: the operator tuned on the training input is evaluated on each test input, beside
the operator tuned on that test input directly (same optimizer, N, seed and budget) and
forward difference. "Same order of magnitude" is read as every J_i within a factor of 10 of
the directly tuned operator's (our reading). Both tunings search the same operator family
(:mod:`arso_bench.family`) from the same start, so that a transfer is judged against the best
of its own kind, found the same way.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..engine.simulation import performance_index
from ..registry import get_problem
from ..api import optimize


@dataclass(frozen=True)
class Transfer:
    """One test input: J of the transferred, the directly tuned and the fd operator."""

    test: str
    lambdas_direct: tuple[float, ...]
    J_transferred: np.ndarray
    J_direct: np.ndarray
    J_fd: np.ndarray

    @property
    def ratio(self) -> np.ndarray:
        """J_transferred / J_direct per state (1 = no loss from transferring)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.J_transferred / self.J_direct

    @property
    def same_order(self) -> bool:
        return bool(np.all(self.ratio < 10.0))


def generalize(problem: str, train: str, tests: list[str], optimizer: str, n_params: int, *,
               seed: int, budget: int, options: dict | None = None, family: str = "free",
               start=None):
    """Tune on ``problem:train``; return (lambdas, [Transfer per test input]).

    ``family`` (``free``, ``consistent``, ``order:P``) is the search space, and ``start``
    (lambdas in it; default the family's, :func:`arso_bench.optimize`) the start, of the
    tuning on ``train`` and of the direct tuning on each test input.
    """
    tuned = optimize(get_problem(f"{problem}:{train}"), optimizer, n_params, seed=seed,
                     budget=budget, options=options, family=family, start=start)
    if tuned.lambdas is None:
        raise RuntimeError(f"tuning on {train} produced no result: {tuned.message}")
    lam = np.array(tuned.lambdas)
    out = []
    for test in tests:
        p = get_problem(f"{problem}:{test}")
        direct = optimize(p, optimizer, n_params, seed=seed, budget=budget, options=options,
                          family=family, start=start)
        out.append(Transfer(test, direct.lambdas, performance_index(p, lam),
                            np.array(direct.J), performance_index(p, np.array([1.0]))))
    return tuned, out
