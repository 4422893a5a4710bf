"""Nelder-Mead simplex search, scipy's implementation, on the shared score."""
from __future__ import annotations

import numpy as np

from arso_bench.optimizer import Optimizer, Termination

from .penalty import finite


class NelderMead(Optimizer):
    """``scipy.optimize.minimize(method="Nelder-Mead")`` from the common start.

    The initial simplex is the start and the start plus ``step`` along each coordinate; the
    simplex stops when both its spread in lambda is below ``xatol`` and in score below
    ``fatol``. scipy's own iteration and evaluation limits are lifted: the objective enforces
    the budget, and its BudgetExhausted passes through scipy unchanged. An aborted trial
    reaches the simplex as the finite PENALTY (:mod:`optimizers.penalty`).

    The search stays in the box ``objective.bounds``: the start is clipped into it, a simplex
    vertex that would leave it steps by ``-step`` instead (ours), and scipy clips every
    later vertex (its ``bounds``).

    Defaults: the stopping tests are scipy's, ``xatol = fatol = 1e-4``, as the protocol of
    record keeps every method's own (``docs/benchmarking.md``): when the simplex stops
    before the budget is spent, the sweep restarts it from the next start. ``step = 0.1`` is
    ours (scipy: 5 % of each nonzero coordinate and 0.00025 for a zero one, a simplex
    almost flat along the zero lambdas of the common start); ``adaptive = False`` as in
    scipy (Gao and Han's dimension-dependent coefficients when True). The former stopping
    tests are ``xatol=1e-10, fatol=1e-12``.

    References
    ----------
    .. [1] J. A. Nelder and R. Mead, "A simplex method for function minimization", The
       Computer Journal 7(4), 1965, pp. 308-313.
    .. [2] F. Gao and L. Han, "Implementing the Nelder-Mead simplex algorithm with adaptive
       parameters", Comput. Optim. Appl. 51(1), 2012, pp. 259-277.
    """

    name = "nelder-mead"
    summary = "Nelder-Mead simplex (scipy)"
    defaults = dict(step=0.1, xatol=1e-4, fatol=1e-4, adaptive=False)

    def _run(self, objective, start, rng):
        from scipy.optimize import minimize

        o = self.options
        lo, hi = objective.bounds[:, 0], objective.bounds[:, 1]
        start = np.clip(start, lo, hi)
        up = start + o["step"] * np.eye(start.size)
        simplex = np.vstack((start, np.where(up <= hi, up, start - o["step"] * np.eye(start.size))))
        result = minimize(lambda lam: finite(objective.score(lam)), start,
                          method="Nelder-Mead", bounds=objective.bounds,
                          options=dict(initial_simplex=simplex, xatol=o["xatol"],
                                       fatol=o["fatol"], adaptive=o["adaptive"],
                                       maxiter=np.inf, maxfev=np.inf))
        raise Termination(result.message, result.x)
