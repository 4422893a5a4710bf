"""The vector performance index and the one scalar score every scalar method shares.

Success rule (Beale & Cook 1978, Sec. III): a trial succeeds iff no component of J grows and
at least one shrinks. Scalar methods need one number; ours is

    score(lambda) = mean_i log10(J_i(lambda) / J_i(forward difference)),

decades better (negative) or worse than forward difference, scale-free per state (our choice;
the paper uses only the vector rule). An aborted trial scores +inf.
"""
from __future__ import annotations

import numpy as np

from .engine import lazy_jit
from .engine.simulation import performance_index
from .problem import Problem

# A component that is exactly zero would score -inf and win every comparison by itself.
_TINY = 1e-300


def J_scale(problem: Problem) -> np.ndarray:
    """J of forward difference, the score's unit per state (cached on the problem).

    Where forward difference aborts (on ``dc-motor-stiff`` and ``spring-chain`` at their own
    T) it gives no unit, and a state is scaled by 1, its own units: scores there add decades
    of different units, and compare operators of that problem with each other only.
    ``results/signal_scales.txt`` gives each suite system's error against its own signal,
    a unit that exists everywhere.
    """
    cache = problem._cache
    if cache.J_scale is None:
        J = performance_index(problem, np.array([1.0]))
        cache.J_scale = np.where(np.isfinite(J) & (J > 0), J, 1.0)
    return cache.J_scale


@lazy_jit.njit(nogil=True)
def _score1(J, scale):
    total = 0.0
    for i in range(J.size):
        if not J[i] < np.inf:  # +inf or NaN: an aborted trial
            return np.inf
        total += np.log10(max(J[i], _TINY) / scale[i])
    return total / J.size


@lazy_jit.njit(nogil=True)
def _dominates(J, J_best):
    strict = False
    for i in range(J.size):
        if not (J[i] < np.inf and J[i] <= J_best[i]):  # an aborted J dominates nothing
            return False
        strict = strict or J[i] < J_best[i]
    return strict


def score(J: np.ndarray, scale: np.ndarray) -> np.ndarray | float:
    """Mean over states of log10(J_i / scale_i); J of shape (n,) gives a float, (B, n) (B,).

    An aborted trial (any J_i infinite or NaN) scores +inf. Small compiled loops, because a
    random search calls this once per trial and numpy's per-call overhead on six numbers is
    larger than the simulation's.
    """
    J = np.asarray(J, dtype=float)
    if J.ndim == 1:
        return _score1(J, scale)
    s = (np.log10(np.maximum(J, _TINY)) - np.log10(scale)).sum(axis=-1) / J.shape[-1]
    return np.where(s < np.inf, s, np.inf)


def dominates(J: np.ndarray, J_best: np.ndarray) -> bool:
    """The paper's success rule: every J_i <= J_best_i and at least one J_i < J_best_i.

    A J with any component infinite or NaN is an aborted trial and dominates nothing (a
    finite J dominates an aborted one by the same rule).
    """
    return _dominates(np.asarray(J, dtype=float), np.asarray(J_best, dtype=float))
