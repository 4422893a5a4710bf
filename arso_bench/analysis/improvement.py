"""How far a point is from being Pareto-optimal: the uniform improvement on it.

For a point a with objectives f(a), the Pascoletti-Serafini problem with direction
(1, ..., 1),

    minimise t  over (lambda, t)  subject to  f_i(lambda) - f_i(a) <= t  for every i,

finds the lambda that improves every state by the most decades at once. Its value -t is 0
at a Pareto-critical point and positive where some move improves every J_i. Solved locally
from (a, 0) by SLSQP with the exact Jacobian, and judged on the compiled path, where the
abort bounds apply.

References
----------
Pascoletti, Serafini, "Scalarizing vector optimization problems", J. Optim. Theory Appl.
42 (1984).
Zitzler, Thiele, Laumanns, Fonseca, da Fonseca, "Performance assessment of multiobjective
optimizers: an analysis and review", IEEE Trans. Evol. Comp. 7 (2003), the epsilon indicator.
"""
from __future__ import annotations

import numpy as np

from ..engine.simulation import performance_index
from ..problem import Problem
from .normalised_objectives import normalised


def dominance_margin(f, F) -> float:
    """max over rows p of F of min_i (f_i - p_i), in decades.

    Positive: some row of F is better than ``f`` by at least that much in every component;
    zero or negative: no row of F beats it everywhere (the additive epsilon indicator of
    ``f`` against F, with the sign turned round).

    Parameters
    ----------
    f : array_like, shape (n,)
    F : array_like, shape (K, n)
    """
    return float(np.max(np.min(np.asarray(f) - np.asarray(F), axis=1)))


def uniform_improvement(problem: Problem, log_J, lambdas, J_scale) -> tuple[float, np.ndarray]:
    """The largest improvement of every J_i at once found from ``lambdas``.

    Parameters
    ----------
    problem : Problem
    log_J : casadi.Function
        From :func:`arso_bench.analysis.normalised_objectives.log_J_function`.
    lambdas : array_like, shape (N,)
    J_scale : ndarray, shape (n,)

    Returns
    -------
    margin : float
        min_i (f_i(lambdas) - f_i(found)) in decades on the compiled path; positive when the
        found point dominates ``lambdas``.
    found : ndarray, shape (N,)
    """
    from scipy.optimize import minimize

    a = np.asarray(lambdas, dtype=float)
    f_a = np.asarray(log_J(a)[0]).ravel()

    def slack(x):
        return x[-1] - (np.asarray(log_J(x[:-1])[0]).ravel() - f_a)

    def slack_jacobian(x):
        return np.hstack([-np.asarray(log_J(x[:-1])[1]), np.ones((len(f_a), 1))])

    res = minimize(lambda x: x[-1], np.append(a, 0.0), jac=lambda x: np.eye(len(x))[-1],
                   method="SLSQP", options={"ftol": 1e-14, "maxiter": 500},
                   constraints=[{"type": "ineq", "fun": slack, "jac": slack_jacobian}])
    found = res.x[:-1]
    f = normalised(performance_index(problem, np.vstack([a, found])), J_scale)
    return float(np.min(f[0] - f[1])), found
