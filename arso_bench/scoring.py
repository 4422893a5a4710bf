"""The vector performance index and the one scalar score every scalar method shares.

Success rule (Beale & Cook 1978, Sec. III): a trial succeeds iff no component of J grows and
at least one shrinks. Scalar methods need one number; ours is

    score(lambda) = mean_i log10(J_i(lambda) / s_i),   s_i = sqrt(1/M sum_k (x*_i(k) - x*_i(0))^2),

each state's RMS error in decades of its own signal s_i, the RMS excursion of the reference
from its initial value over the samples J counts (our choice; the paper uses only the vector
rule). s_i is the error of an operator that does not integrate at all (lambda = 0 holds x at
x(0)), so 0 decades is an error as large as the signal on every system, -2 is 1 % of it,
and a state with J_i > s_i is not integrating (:func:`not_integrating`). Forward difference
is an operator like any other on this scale, not its zero. An aborted trial scores +inf.
"""
from __future__ import annotations

import numpy as np

from .engine import lazy_jit
from .engine.simulation import reference
from .problem import Problem

# The score in words, for the tables and prints that show it.
MEANING = ("mean over states of log10(J_i / s_i), s_i the state's signal (RMS excursion of "
           "its reference from x(0)): 0 is an error as large as the signal, -2 is 1 % of it")

# A component that is exactly zero would score -inf and win every comparison by itself.
_TINY = 1e-300


def J_scale(problem: Problem) -> np.ndarray:
    """Each state's signal s_i, the score's unit (cached on the problem; see the module).

    A state whose reference never leaves x(0) has no signal: it is scaled by 1, its own
    units (ours; no built-in problem has one, ``results/signal_scales.txt``), and
    :func:`still_states` names it, so that ``evaluate`` can say so.
    """
    cache = problem._cache
    if cache.J_scale is None:
        s = _signal(problem)
        cache.J_scale = np.where(s > 0, s, 1.0)
        cache.J_scale.flags.writeable = False
    return cache.J_scale


def _signal(problem: Problem) -> np.ndarray:
    ref = reference(problem)
    return np.sqrt(np.mean((ref[1:] - ref[0]) ** 2, axis=0))


def still_states(problem: Problem) -> list[str]:
    """The names of the states whose reference never moves (no signal to measure against)."""
    return [st.name for st, s in zip(problem.states, _signal(problem)) if not s > 0]


def not_integrating(J: np.ndarray, scale: np.ndarray) -> list[int]:
    """The states (indices) whose error exceeds their signal: the operator does worse there
    than one that holds the state still. All of them for an aborted trial."""
    J = np.asarray(J, dtype=float)
    return [i for i in range(J.size) if not J[i] <= scale[i]]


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
