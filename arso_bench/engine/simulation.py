"""The public simulation functions: reference, simulate and the performance index J.

Conventions (the paper's, where it states them; ours where it is silent, named so):
- The discrete run samples the input on the grid, u(k) = u(kT) (paper Eq. 2).
- The reference is classical RK4 at T / ref_substeps (the paper: RK4 at 0.05 s for T = 0.5 s),
  see :mod:`.reference`.
- J_i = sqrt(1/M sum_{k=1}^{M} (x_i(k) - x*_i(k))^2) over the M samples after the start;
  sample 0 is identical in both runs and is not counted (the paper's sum runs over M samples).
- An aborted trial (a state outside its bounds, or non-finite) has J = +inf in every component.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..operators import as_lambdas
from ..problem import Problem
from .compiled import Kernels, kernels
from .reference import rk4_reference


@dataclass(frozen=True)
class Grid:
    """A problem's sampled inputs, reference and bounds, computed once per problem."""

    U: np.ndarray      # (M, r) input at kT, k = 0..M-1
    ref: np.ndarray    # (M+1, n) RK4 reference on the grid
    x0: np.ndarray     # (n,)
    lo: np.ndarray     # (n,)
    hi: np.ndarray     # (n,)
    kernels: Kernels


def grid(problem: Problem) -> Grid:
    """The problem's grid data, cached on the problem."""
    cache = problem._cache
    if cache.grid is None:
        cache.grid = _build_grid(problem)
    return cache.grid


def _build_grid(problem: Problem) -> Grid:
    U = problem.sample_control(np.arange(problem.M) * problem.T)
    lo, hi = problem.limits
    return Grid(U, rk4_reference(problem), np.array(problem.x0), np.ascontiguousarray(lo),
                np.ascontiguousarray(hi), kernels(problem.rhs, problem.n, problem.name))


def reference(problem: Problem) -> np.ndarray:
    """The RK4 reference sampled on the grid, shape (M+1, n) (read-only, cached)."""
    ref = grid(problem).ref
    ref.flags.writeable = False
    return ref


def simulate(problem: Problem, lambdas) -> np.ndarray:
    """The discrete run x(0..M) under a lambda-operator, shape (M+1, n).

    Rows from an abort onwards are NaN.
    """
    g = grid(problem)
    lam = as_lambdas(lambdas)
    if lam.ndim != 1:
        raise ValueError("simulate takes one candidate, lambdas of shape (N,)")
    return g.kernels.trajectory(lam, g.x0, g.U, problem.T, g.lo, g.hi)


def performance_index(problem: Problem, lambdas) -> np.ndarray:
    """The vector index J: shape (n,) for lambdas (N,), (B, n) for lambdas (B, N).

    Aborted trials give +inf in every component; a NaN or infinite coefficient is refused
    (ValueError), since no run of it could be told from an aborted one.
    """
    g = grid(problem)
    lam = as_lambdas(lambdas)
    if lam.ndim == 1:
        return g.kernels.J(lam, g.x0, g.U, problem.T, g.ref, g.lo, g.hi)
    return g.kernels.J_batch(np.ascontiguousarray(lam), g.x0, g.U, problem.T, g.ref, g.lo, g.hi)
