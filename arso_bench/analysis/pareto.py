"""The Pareto set of the vector index J over the two coefficients (lambda_0, lambda_1).

The paper judges a trial by dominance on J (Beale & Cook 1978, Sec. III) but shows only the
points its searches reached. Here the whole non-dominated set for N = 2 is computed, as a
reference for what any search could reach; the construction is ours:

1. Survey: a coarse grid over the box [-5, 5]^2 (the shared global bounds) locates the stable
   region, its non-dominated points, and a start for each per-state minimiser of J_i, which
   L-BFGS-B then polishes with the exact CasADi gradient.
2. Dense grid: a ``grid`` x ``grid`` lattice over the bounding box of forward difference
   (1, 0), Adams-Bashforth 2 (3/2, -1/2), the minimisers and the survey's non-dominated
   points, widened by a quarter of its extent on every side.
3. Scalarisation: for weights w on a simplex lattice, L-BFGS-B minimises
   sum_i w_i log10(J_i / J_scale_i) from the best evaluated point for that w. A weighted sum
   reaches only the convex part of the front; the grid supplies the rest.
   The equal weights, the shared score's, are always among them.
4. Classical operators: forward difference and Adams-Bashforth 2 themselves, and from
   Adams-Bashforth 2, which lies at the set's edge, the point that improves every state the
   most at once (:mod:`.improvement`), so that the set holds what dominates it however
   narrow the cone of such moves.
5. Every evaluated point, on the compiled path with its abort bounds, enters one
   non-dominated filter; what survives is the set. It is an inner approximation: the true
   front dominates it, and its hypervolume is a lower bound.

The objectives are f_i = log10(J_i / J_scale_i) (:mod:`.objectives`).

References
----------
Beale, Cook, "Optimal Digital Simulation of Aircraft via Random Search Techniques",
J. Aircraft 15 (1978), Sec. III (the vector success rule).
Das, Dennis, "Normal-boundary intersection", SIAM J. Optim. 8 (1998), the simplex lattice.
Miettinen, Nonlinear Multiobjective Optimization, Kluwer (1999), ch. 3.1 (weighting method).
"""
from __future__ import annotations

import itertools
import time
from dataclasses import dataclass
from math import comb

import numpy as np

from ..engine.simulation import performance_index
from ..scoring import J_scale
from ..problem import Problem
from .improvement import uniform_improvement
from .nondominated import nondominated
from .normalised_objectives import log_J_function, normalised

FORWARD_DIFFERENCE = np.array([1.0, 0.0])
ADAMS_BASHFORTH_2 = np.array([1.5, -0.5])
SURVEY_BOX = np.array([[-5.0, 5.0], [-5.0, 5.0]])
# Returned by the scalarised objective where the unbounded CasADi run overflows: L-BFGS-B
# backtracks from it, as from any bad step.
_OVERFLOW = 1e10


@dataclass(frozen=True)
class ParetoSet:
    """The non-dominated points of J over (lambda_0, lambda_1), and how they were found.

    Attributes
    ----------
    lambdas : ndarray, shape (K, 2)
    J : ndarray, shape (K, n)
    J_scale : ndarray, shape (n,)
        Each state's signal, the unit of f (:func:`arso_bench.scoring.J_scale`).
    source : ndarray of str, shape (K,)
        The stage that found each point: "survey", "minimiser", "grid", "scalarised",
        "classical" (forward difference, Adams-Bashforth 2) or "improvement" (the most
        uniform improvement on Adams-Bashforth 2).
    minimisers : ndarray, shape (n, 2)
        Row i: the evaluated lambdas with the least J_i.
    box : ndarray, shape (2, 2)
        The dense grid's range, rows lambda_0 and lambda_1, columns low and high.
    grid : int
        Dense grid points per axis.
    evaluations : int
        Candidates evaluated on the compiled path.
    seconds : float
    """

    lambdas: np.ndarray
    J: np.ndarray
    J_scale: np.ndarray
    source: np.ndarray
    minimisers: np.ndarray
    box: np.ndarray
    grid: int
    evaluations: int
    seconds: float

    @property
    def f(self) -> np.ndarray:
        """log10(J / J_scale), shape (K, n)."""
        return normalised(self.J, self.J_scale)

    @property
    def on_box_edge(self) -> int:
        """Points on the dense grid's boundary or outside it: 0 when the box holds the set."""
        lo, hi = self.box[:, 0], self.box[:, 1]
        step = (hi - lo) / (self.grid - 1)
        inner = (self.lambdas > lo + step / 2) & (self.lambdas < hi - step / 2)
        return int((~inner.all(axis=1)).sum())


def simplex_lattice(n: int, most: int) -> np.ndarray:
    """The finest Das-Dennis lattice on the n-simplex with at most ``most`` points, (W, n).

    Weights are multiples of 1/H summing to one, H the largest with C(H+n-1, n-1) <= most
    (H >= 1: the n vertices at least).
    """
    H = 1
    while comb(H + n, n - 1) <= most:
        H += 1
    rows = [np.diff([-1, *bars, H + n - 1]) - 1
            for bars in itertools.combinations(range(H + n - 1), n - 1)]
    return np.array(rows, dtype=float) / H


def pareto_set(problem: Problem, *, grid: int = 300, survey: int = 201,
               weights: int = 100) -> ParetoSet:
    """The reference set of ``problem`` for N = 2.

    Parameters
    ----------
    problem : Problem
    grid : int
        Dense grid points per axis (at least 2).
    survey : int
        Survey grid points per axis over [-5, 5]^2.
    weights : int
        At most this many points of the simplex lattice of weights. Its vertices are the
        per-state minimisers, found anyway, and are not repeated; the equal weights are
        added.

    Returns
    -------
    ParetoSet
    """
    start = time.perf_counter()
    unit = J_scale(problem)
    log_J = log_J_function(problem, unit)
    pool = _Pool(problem, unit)

    pool.add(_lattice(SURVEY_BOX, survey), "survey")
    minimisers = [_polish(log_J, np.eye(problem.n)[i], pool.best(np.eye(problem.n)[i]),
                          SURVEY_BOX) for i in range(problem.n)]
    pool.add(np.array(minimisers), "minimiser")

    held = np.vstack([FORWARD_DIFFERENCE, ADAMS_BASHFORTH_2, pool.lambdas[pool.front()]])
    lo, hi = held.min(axis=0), held.max(axis=0)
    pad = np.maximum(0.25 * (hi - lo), 0.05)
    box = np.column_stack([lo - pad, hi + pad])
    pool.add(_lattice(box, grid), "grid")

    W = simplex_lattice(problem.n, weights)
    W = np.vstack([W[W.max(axis=1) < 1.0], np.full(problem.n, 1.0 / problem.n)])
    pool.add(np.array([_polish(log_J, w, pool.best(w), box) for w in W]), "scalarised")

    pool.add(np.vstack([FORWARD_DIFFERENCE, ADAMS_BASHFORTH_2]), "classical")
    pool.add(uniform_improvement(problem, log_J, ADAMS_BASHFORTH_2, unit)[1][None, :],
             "improvement")

    keep = pool.front()
    return ParetoSet(
        lambdas=pool.lambdas[keep], J=pool.J[keep], J_scale=unit, source=pool.source[keep],
        minimisers=pool.lambdas[keep][np.argmin(pool.f[keep], axis=0)], box=box, grid=grid,
        evaluations=len(pool.lambdas), seconds=time.perf_counter() - start)


class _Pool:
    """Every candidate evaluated so far, with its J on the compiled path and its stage."""

    def __init__(self, problem, J_scale):
        self.problem, self.J_scale = problem, J_scale
        self.lambdas = np.empty((0, 2))
        self.J = np.empty((0, problem.n))
        self.f = np.empty((0, problem.n))
        self.source = np.empty(0, dtype=object)

    def add(self, lambdas, source):
        J = performance_index(self.problem, lambdas)
        self.lambdas = np.vstack([self.lambdas, lambdas])
        self.J = np.vstack([self.J, J])
        self.f = np.vstack([self.f, normalised(J, self.J_scale)])
        self.source = np.concatenate([self.source, np.full(len(lambdas), source, dtype=object)])

    def front(self):
        """Indices of the non-dominated candidates; aborted ones never are."""
        finite = np.flatnonzero(np.isfinite(self.f).all(axis=1))
        return finite[nondominated(self.f[finite])]

    def best(self, w):
        """The evaluated lambdas minimising w . f; aborted candidates never are."""
        with np.errstate(invalid="ignore"):
            s = self.f @ w
        return self.lambdas[np.argmin(np.where(np.isnan(s), np.inf, s))]


def _lattice(box, m):
    axes = [np.linspace(lo, hi, m) for lo, hi in box]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)


def _polish(log_J, w, lambdas0, box):
    """L-BFGS-B on w . f from ``lambdas0`` inside ``box``; the lambdas it ends at."""
    from scipy.optimize import minimize

    def fun(lam):
        f, df = log_J(lam)
        value = float(w @ np.asarray(f).ravel())
        if not np.isfinite(value):
            return _OVERFLOW, np.zeros(2)
        return value, np.asarray(df).T @ w

    res = minimize(fun, lambdas0, jac=True, method="L-BFGS-B", bounds=box,
                   options={"ftol": 1e-13, "gtol": 1e-10, "maxiter": 200})
    return res.x
