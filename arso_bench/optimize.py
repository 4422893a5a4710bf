"""``optimize``: one optimisation run, problem and optimizer by name or as objects."""
from __future__ import annotations

import numpy as np

from .family import get_family
from .lookup import get_optimizer, get_problem
from .optimizer import Result


def optimize(problem, optimizer, n_params: int, *, seed, budget: int, start=None,
             options: dict | None = None, bounds=None, family: str = "free") -> Result:
    """Tune N = ``n_params`` lambdas of ``problem`` with ``optimizer``.

    Parameters
    ----------
    problem : str or Problem
    optimizer : str or Optimizer
        A registered name (configured by ``options``) or an instance.
    n_params : int
    seed : int or numpy.random.SeedSequence
        The run's only source of randomness.
    budget : int
        Evaluations allowed, counted by the objective.
    start, bounds : array_like, optional
        Default forward difference embedded, (1, 0, ..., 0), and the box [-5, 5]^N.
    family : str
        ``free`` (the paper's), ``consistent`` or ``order:P``: the search space,
        :mod:`arso_bench.family`; the start is then lambdas in the family and the bounds
        are on its parameters.
    """
    # None would draw fresh entropy: a run no one could repeat, so it is refused.
    if not (isinstance(seed, np.random.SeedSequence)
            or isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and seed >= 0):
        raise ValueError(f"seed must be a non-negative integer or a numpy.random.SeedSequence, "
                         f"got {seed!r}")
    problem = get_problem(problem)
    method = get_optimizer(optimizer, **(options or {}))
    objective = method.objective(problem, n_params, budget=budget, bounds=bounds, start=start,
                                 family=get_family(family, n_params))
    return method.minimize(objective, rng=np.random.default_rng(seed))
