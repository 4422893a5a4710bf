"""The normalised objectives f_i = log10(J_i / s_i), compiled and symbolic.

Each state's error in decades of its own signal s_i (0: an error as large as the signal):
the normalisation the shared score uses (:mod:`arso_bench.scoring`), kept as a vector. The
symbolic form gives the exact Jacobian for the gradient-based refinements of the Pareto set.
"""
from __future__ import annotations

import numpy as np

from ..problem import Problem


def normalised(J, J_scale) -> np.ndarray:
    """f = log10(J / J_scale) for J (..., n); +inf for an aborted (inf or missing) J."""
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.log10(np.asarray(J, dtype=float) / J_scale)
    return np.where(np.isnan(f), np.inf, f)


def log_J_function(problem: Problem, J_scale: np.ndarray, N: int = 2) -> ca.Function:
    """``lambdas (N,) -> (f (n,), df/dlambda (n, N))``, exact, without abort bounds.

    Callers judge the points they reach on the compiled path, which applies the bounds.
    """
    import casadi as ca

    from ..engine.symbolic import J_expression

    lam = ca.SX.sym("lambda", N)
    f = ca.log10(J_expression(problem, lam) / ca.DM(J_scale))
    return ca.Function("log_J", [lam], [f, ca.jacobian(f, lam)])
