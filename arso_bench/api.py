"""The public functions that take a problem (and an optimizer) by registered name or as an
object: ``optimize``, one optimisation run, and ``performance_index``, ``simulate`` and
``reference``, the engine's functions of a :class:`~arso_bench.problem.Problem`."""
from __future__ import annotations

import numpy as np

from .engine import simulation
from .family import get_family
from .optimizer import Result
from .problem import Problem
from .registry import get_optimizer, get_problem


def _problem(problem) -> Problem:
    """A Problem, or the one registered under a name; a TypeError for anything else."""
    if isinstance(problem, str):
        return get_problem(problem)
    if not isinstance(problem, Problem):
        raise TypeError(f"problem must be a Problem or a registered name, "
                        f"got {type(problem).__name__}")
    return problem


def performance_index(problem: Problem | str, lambdas) -> np.ndarray:
    """The vector index J: shape (n,) for lambdas (N,), (B, n) for lambdas (B, N).

    Aborted trials give +inf in every component; a NaN or infinite coefficient is refused
    (ValueError), since no run of it could be told from an aborted one.
    """
    return simulation.performance_index(_problem(problem), lambdas)


def simulate(problem: Problem | str, lambdas) -> np.ndarray:
    """The discrete run x(0..M) under a lambda-operator, shape (M+1, n); rows from an abort
    onwards are NaN."""
    return simulation.simulate(_problem(problem), lambdas)


def reference(problem: Problem | str) -> np.ndarray:
    """The RK4 reference sampled on the grid, shape (M+1, n) (read-only, cached)."""
    return simulation.reference(_problem(problem))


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
    problem = _problem(problem)
    method = get_optimizer(optimizer, **(options or {}))
    objective = method.objective(problem, n_params, budget=budget, bounds=bounds, start=start,
                                 family=get_family(family, n_params))
    return method.minimize(objective, rng=np.random.default_rng(seed))
