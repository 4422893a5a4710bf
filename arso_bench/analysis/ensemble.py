"""Robust tuning over an input ensemble: one system, several input histories, one operator.

The paper tunes on one input and checks two others ("errors remained of the same order").
Here the training set is several inputs at once: J is computed on each, giving J_(p,i) for
input p and state i, and the optimizer sees

- ``worst``: J_i = max_p J_(p,i), the worst case per state;
- ``rms``:   J_i = sqrt(mean_p J_(p,i)^2), the RMS over inputs per state;
- ``stack``: the n P components J_(p,i) themselves (input-major), so that the paper's
  vector rule accepts a trial only if no state on no input gets worse.

The shared score uses the same aggregate of each input's signal as its unit. Held-out
inputs are judged as ``generalize`` does.

Inputs are any variant of the problem (:mod:`arso_bench.registry`): its own (``input2``), a
seeded random history (``random-SEED``) or its default input warped by seeded factors
(``scaled-SEED``, :mod:`arso_bench.inputs`).

Ours: an ensemble run evaluates one candidate at a time (``batch`` charges and stops as
one-by-one calls would); gradient methods and the stability screen are refused, since the
exact gradient and the screen are per problem.
"""
from __future__ import annotations

import numpy as np

from ..engine.simulation import grid
from ..scoring import J_scale
from ..registry import get_optimizer, get_problem
from ..objective import Objective

AGGREGATES = ("worst", "rms", "stack")


def aggregate(J: np.ndarray, rule: str) -> np.ndarray:
    """J (P, n) over P inputs -> (n,) by ``worst`` or ``rms``, or (P n,) by ``stack``."""
    if rule == "worst":
        return J.max(axis=0)
    if rule == "rms":
        return np.sqrt(np.mean(J * J, axis=0))
    if rule == "stack":
        return J.reshape(-1)
    raise ValueError(f"aggregate must be one of {', '.join(AGGREGATES)}, got {rule!r}")


class EnsembleObjective(Objective):
    """An :class:`~arso_bench.objective.Objective` whose J is aggregated over ``problems``.

    Parameters
    ----------
    problems : sequence of Problem
        The same system under P input histories (same states, T and horizon).
    rule : str
        ``worst``, ``rms`` or ``stack``.
    **kwargs
        As for Objective (``screen`` is refused).
    """

    def __init__(self, problems, n_params: int, *, rule: str, **kwargs):
        if kwargs.get("screen"):
            raise ValueError("the stability screen is per problem; drop screen_unstable "
                             "for an ensemble")
        aggregate(np.zeros((1, 1)), rule)
        super().__init__(problems[0], n_params, **kwargs)
        self.problems, self.rule = list(problems), rule
        self._kernels = []
        for p in self.problems:
            g = grid(p)
            self._kernels.append((g.kernels.J, (g.x0, g.U, p.T, g.ref, g.lo, g.hi)))
        # The base class's evaluation path calls self._J(lam, *self._grid_args).
        self._J, self._grid_args = self._ensemble_J, ()
        self.scale = aggregate(np.array([J_scale(p) for p in self.problems]), rule)

    def _ensemble_J(self, lam: np.ndarray) -> np.ndarray:
        return aggregate(np.array([J(lam, *args) for J, args in self._kernels]), self.rule)

    def batch(self, lambdas, *, stop=None) -> np.ndarray:
        """As Objective.batch, one candidate at a time; rows have len(scale) components."""
        out = []
        for row in np.asarray(lambdas, dtype=float).reshape(-1, self.dim):
            out.append(self.vector(row))
            if stop is not None and np.asarray(stop(out[-1][None]))[0]:
                break
        return np.array(out) if out else np.empty((0, self.scale.size))

    def score_and_gradient(self, lambdas):
        raise ValueError("robust tuning has no exact gradient; use a derivative-free method")

    score_gradient_hessian = score_and_gradient


def robust_tune(problems, optimizer: str, n_params: int, *, rule: str, seed: int,
                budget: int, options: dict | None = None, family=None, start=None):
    """Tune N lambdas on ``problems`` (one system under several inputs, as Problems or
    instance names such as ``aircraft6:scaled-1``) with J aggregated by ``rule``.

    Returns
    -------
    Result
        The optimizer's result; its J is the aggregate.
    """
    method = get_optimizer(optimizer, **(options or {}))
    if method.uses_gradient:
        raise ValueError(f"{optimizer} uses exact gradients, which robust tuning does not "
                         "have; pick a derivative-free optimizer")
    problems = [get_problem(p) for p in problems]
    objective = EnsembleObjective(problems, n_params, rule=rule, budget=budget, start=start,
                                  vector_rule=method.vector_valued,
                                  screen=method.screen_unstable, family=family)
    return method.minimize(objective, rng=np.random.default_rng(seed))
