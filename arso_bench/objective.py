"""The objective: the only door from an optimizer to the simulation.

Every method is measured the same way because the objective, not the method, does the
measuring (as scipy's maxfun wrapper and COCO's observer do): it counts every evaluation,
stops the run when the budget is spent, keeps the best so far and records the trace.

Cost accounting: a call is charged once, at the highest derivative order it returns, at the
rates ``costs`` = (value, value and gradient, value, gradient and Hessian). The counted model
(COUNTED_COSTS, ours) is 1, 2 and 2 + N: 2 is the bound of reverse-mode differentiation (a
gradient at a small constant multiple of a value, Griewank and Walther, "Evaluating
Derivatives", 2nd ed., SIAM 2008, section 4.6), not its measured price; the Hessian costs
about N more. The calls are also counted by kind (``calls``), so that a run can be charged
again at other rates (:func:`charge`). The measured model takes the rates timed on the
machine (:mod:`arso_bench.harness.costs`). A call at the lambdas of the call just before it
(a solver asking for the gradient, then the Hessian, of the point it has accepted) is charged
only the difference between the two orders. Trials that a stability screen rejects are
counted apart, in ``screened``; the screen is a heuristic, so each is still simulated, unseen
by the method and uncharged, to count exactly how many would have run (``screened_run``) and
improved the best so far (``screened_better``).

The aborted-trial contract: at a trial whose simulation left the abort bounds the score is
+inf and the gradient and Hessian are zero, the derivatives of the constant that methods see
in its place (:mod:`arso_bench.optimizers.penalty`); they are not computed, and the call is
charged as a value. A method so never receives a value and derivatives that contradict each
other. At a finite trial a non-finite gradient or Hessian is a fault of the symbolic path
(an rhs it cannot evaluate), raised as :class:`DerivativeError`, never passed on as a number.
A candidate that is not finite (NaN or inf) is no trial at all but a fault of the method that
proposed it: refused with a ValueError before it is charged, so the run ends as an error.
"""
from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass

import numpy as np

from .engine.simulation import grid, performance_index
from .family import Family, order_family
from .linear.screen import stability_screen
from .scoring import J_scale, _dominates, score
from .operators import all_finite, non_finite_rows
from .problem import Problem


# Screened candidates allowed per unit of budget before the run is stopped (ours).
SCREEN_LIMIT = 10
# A method's answer must be the best so far or one of the last RECENT candidates answered
# (ours): what ``was_evaluated`` checks, in memory that does not grow with the budget.
RECENT = 1024


# Charge of a value, a value with gradient, and with gradient and Hessian, for N lambdas.
def COUNTED_COSTS(N: int) -> tuple[int, int, int]:
    return (1, 2, 2 + N)


def charge(calls, costs) -> float:
    """What ``calls`` (values, value -> gradient, value -> Hessian, gradient -> Hessian, as
    :attr:`Objective.calls` counts them) are charged at the rates ``costs`` = (value, value
    with gradient, value with gradient and Hessian): the same calls under another model."""
    v, g, h, gh = calls
    c0, c1, c2 = costs
    return v * c0 + g * (c1 - c0) + h * (c2 - c0) + gh * (c2 - c1)


class BudgetExhausted(Exception):
    """Raised by the objective when the budget is spent; the Optimizer base class catches it."""


class DerivativeError(ArithmeticError):
    """A non-finite gradient or Hessian at a trial whose score is finite."""


def _finite(lam: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """``lam``, if finite. A NaN or infinite candidate is no trial that diverged but a fault of
    the method that proposed it, raised before it is charged: kept as the best so far it
    would be the run's answer."""
    if not all_finite(lam):
        first = np.atleast_2d(theta)[non_finite_rows(lam)][0]
        raise ValueError(f"a candidate must be finite: the method proposed parameters "
                         f"{first.tolist()}")
    return lam


@dataclass(frozen=True)
class TracePoint:
    """The best so far at one moment of a run."""

    evaluations: int
    seconds: float
    lambdas: tuple[float, ...]
    J: tuple[float, ...]
    score: float
    calls: tuple[int, int, int, int] = (0, 0, 0, 0)


def _log_marks(budget: int) -> set[int]:
    """Evaluation counts 1, 2, ..., 10, 13, 16, 20, 25, ...: ten per decade, up to the budget."""
    marks = np.unique(np.round(10 ** (np.arange(0, 10 * np.log10(max(budget, 1)) + 1) / 10)))
    return {int(m) for m in marks} | {budget}


class Objective:
    """One problem, N parameters, a budget, bounds and a start.

    Parameters
    ----------
    problem : Problem
    n_params : int
        N, the number of lambdas.
    budget : int
        Evaluations allowed; the call that would exceed it raises BudgetExhausted.
    bounds : array_like (N, 2), optional
        Box for the methods that need one; default [-5, 5]^N (docs/design.md).
    start : array_like (N,), optional
        Common start; default forward difference embedded, (1, 0, ..., 0).
    vector_rule : bool
        Keep the best by the paper's dominance rule (vector-valued methods) instead of by score.
    screen : bool
        Reject candidates that :mod:`arso_bench.linear.screen` predicts unstable before
        the method sees them: J = +inf, no evaluation charged, ``screened`` counts them. So
        that a method proposing only such candidates still ends, at most SCREEN_LIMIT per unit
        of budget are screened, then BudgetExhausted is raised (ours). Each is simulated
        for the audit (see :meth:`_audit`), its time kept apart in ``audit_seconds``.
    family : Family, optional
        The search space, :mod:`arso_bench.family`: every method-facing call takes theta
        (``dim`` values), mapped to lambdas = c + A theta, gradients chained with A^T; the
        bounds are in theta, the start is given as lambdas in the family. Default ``free``.
    costs : sequence of 3 int, optional
        Charge of a value, of a value with gradient and of a value with gradient and Hessian;
        default COUNTED_COSTS(N).
    """

    def __init__(self, problem: Problem, n_params: int, *, budget: int, bounds=None,
                 start=None, vector_rule: bool = False, screen: bool = False,
                 family: Family | None = None, costs=None):
        if not isinstance(n_params, (int, np.integer)) or isinstance(n_params, bool) \
                or n_params < 1:
            raise ValueError(f"n_params must be a positive integer, got {n_params!r}")
        if not isinstance(budget, (int, np.integer)) or isinstance(budget, bool) or budget < 1:
            raise ValueError(f"budget must be a positive integer, got {budget!r}")
        self.problem, self.n_params, self.budget = problem, int(n_params), int(budget)
        self.family = order_family(0, self.n_params) if family is None else family
        if self.family.N != self.n_params or self.family.dim < 1:
            raise ValueError(f"family {self.family.name} for N = {self.family.N} leaves "
                             f"{self.family.dim} parameters to search with N = {self.n_params}")
        N = self.dim = self.family.dim
        self.bounds = np.tile([-5.0, 5.0], (N, 1)) if bounds is None else \
            np.asarray(bounds, dtype=float).reshape(N, 2)
        self.start = self.family.theta(self.family.default_start() if start is None else start)
        if not (np.all(np.isfinite(self.bounds)) and np.all(self.bounds[:, 0] < self.bounds[:, 1])):
            raise ValueError("bounds must be finite with lower < upper")
        if not np.all(np.isfinite(self.start)):
            raise ValueError("start must be finite")
        self.vector_rule = vector_rule
        self.costs = COUNTED_COSTS(self.n_params) if costs is None else tuple(int(c) for c in costs)
        if len(self.costs) != 3 or not 1 == self.costs[0] <= self.costs[1] <= self.costs[2]:
            raise ValueError(f"costs must be 3 integers 1 = value <= gradient <= Hessian, "
                             f"got {costs!r}")
        # (lambdas, J, order paid) of the last call, so that a point is charged once.
        self._last: tuple[bytes, np.ndarray, int] | None = None
        self.scale = J_scale(problem)
        self.evaluations = 0
        self.gradient_evaluations = 0
        # Calls by kind: values, and the derivative orders bought on top of a value already
        # paid (value -> gradient, value -> Hessian, gradient -> Hessian), so that a run can
        # be charged again under another cost model (:func:`charge`).
        self.calls = [0, 0, 0, 0]
        self.screened = self.screened_run = self.screened_better = 0
        self.audit_seconds = self.audit_cpu_seconds = 0.0
        self._screen = None
        if screen:
            self._screen = stability_screen(problem)
        self.best_lambdas: np.ndarray | None = None
        self.best_J: np.ndarray | None = None
        self.best_score = np.inf
        self.trace: list[TracePoint] = []
        self._marks = _log_marks(self.budget)
        self._recent: deque[bytes] = deque(maxlen=RECENT)
        self._t0 = time.perf_counter()
        g = grid(problem)
        # The compiled kernel, called directly: the single-candidate path is the hot one.
        self._J = g.kernels.J
        self._grid_args = (g.x0, g.U, problem.T, g.ref, g.lo, g.hi)

    @property
    def exhausted(self) -> bool:
        return self.evaluations >= self.budget

    def _charge(self, cost: int, kind: int = 0):
        if self.evaluations + cost > self.budget:
            self.evaluations = self.budget
            raise BudgetExhausted(f"budget of {self.budget} evaluations spent")
        self.evaluations += cost
        self.calls[kind] += 1

    def _rejects(self, lam: np.ndarray) -> bool:
        """True (and counted) iff the screen is on and predicts ``lam`` unstable."""
        if self._screen is None or not self._screen(lam):
            return False
        if self.screened >= SCREEN_LIMIT * self.budget:
            raise BudgetExhausted(f"{self.screened} candidates screened as unstable")
        self.screened += 1
        self._audit(lam)
        # The objective did answer it (+inf), so a method may report it.
        self._recent.append(lam.tobytes())
        return True

    def _audit(self, lam: np.ndarray):
        """Simulate a screened candidate to count it exactly: ``screened_run`` if it runs to
        the end, ``screened_better`` if it would also have become the best so far (by the
        method's own rule). The method never sees it and is not charged; the time goes to
        ``audit_seconds`` (wall) and ``audit_cpu_seconds``, which the run's times exclude."""
        t0, c0 = time.perf_counter(), time.process_time()
        J = self._J(lam, *self._grid_args)
        if np.isfinite(J).all():
            self.screened_run += 1
            self.screened_better += bool(
                self.best_J is None or (_dominates(J, self.best_J) if self.vector_rule
                                        else score(J, self.scale) < self.best_score))
        self.audit_seconds += time.perf_counter() - t0
        self.audit_cpu_seconds += time.process_time() - c0

    def _lambdas(self, theta) -> np.ndarray:
        """The lambdas (N,) of a method's parameters theta (dim,): the family's map."""
        theta = np.asarray(theta, dtype=float).reshape(-1)
        if theta.size != self.dim:
            raise ValueError(f"expected {self.dim} parameters, got {theta.size}")
        return _finite(self.family.lambdas(theta), theta)

    def _record(self, lam: np.ndarray, J: np.ndarray):
        self._recent.append(lam.tobytes())
        # The score is computed only where it is needed: the vector rule needs it only for
        # the trace, at improvements (this is the hot path of a random search).
        s = None if self.vector_rule else score(J, self.scale)
        if self.best_J is None:
            better = True
        elif self.vector_rule:
            better = _dominates(J, self.best_J)
        else:
            better = s < self.best_score
        if better:
            self.best_lambdas, self.best_J = lam.copy(), J.copy()
            self.best_score = score(J, self.scale) if s is None else s
        if better or self.evaluations in self._marks:
            self.trace.append(TracePoint(
                self.evaluations, time.perf_counter() - self._t0,
                tuple(self.best_lambdas), tuple(self.best_J), self.best_score,
                tuple(self.calls)))

    def was_evaluated(self, lambdas) -> bool:
        """True iff ``lambdas`` is the best so far or one of the last RECENT answered."""
        key = self._lambdas(lambdas).tobytes()
        return key in self._recent or (self.best_lambdas is not None
                                       and key == self.best_lambdas.tobytes())

    def vector(self, lambdas) -> np.ndarray:
        """J at one candidate, shape (n,); +inf everywhere for an aborted trial."""
        lam = self._lambdas(lambdas)
        if self._rejects(lam):
            return np.full(self.problem.n, np.inf)
        key = lam.tobytes()
        # A value already paid for by a derivative call at this point is part of that call; a
        # value asked for again is a new evaluation (a method repeating a point, e.g. a
        # simplex clipped to its box, pays for each: otherwise it could loop for free).
        if self._last is not None and self._last[0] == key and self._last[2] > 0:
            return self._last[1].copy()
        self._charge(self.costs[0])
        J = self._J(lam, *self._grid_args)
        self._record(lam, J)
        self._last = (key, J, 0)
        return J

    def score(self, lambdas) -> float:
        """The shared scalar score at one candidate (+inf for an aborted trial)."""
        return score(self.vector(lambdas), self.scale)

    def batch(self, lambdas, *, stop=None) -> np.ndarray:
        """J at B candidates, shape (B, n); charged B evaluations, recorded in order.

        If fewer than B evaluations remain, the ones that fit are evaluated and recorded and
        then BudgetExhausted is raised, so no evaluation is lost and none is free.

        With ``stop``, a function mapping J (B, n) to a boolean mask (B,), the candidates are
        a sequence of trials that ends at the first row where the mask is True: only the rows
        up to and including it are charged, recorded and returned, shape (m, n). A
        sequential method whose failures change nothing (a random search) can so draw many
        trials at once and still be charged exactly what it would be one by one; the rows
        after the stop were computed speculatively and are discarded unseen.
        """
        theta = np.asarray(lambdas, dtype=float).reshape(-1, self.dim)
        self._last = None
        lam = _finite(self.family.lambdas(theta), theta)
        if self._screen is not None:
            return self._screened_batch(theta, stop)
        room = min(len(lam), self.budget - self.evaluations)
        J = performance_index(self.problem, lam[:room]) if room > 0 else np.empty((0, self.problem.n))
        m = room
        if stop is not None and room:
            hits = np.asarray(stop(J), dtype=bool)
            m = int(np.argmax(hits)) + 1 if hits.any() else room
        for b in range(m):
            self.evaluations += 1
            self.calls[0] += 1
            self._record(lam[b], J[b])
        if m == room < len(lam):
            self._charge(1)
        return J[:m]

    def _screened_batch(self, theta: np.ndarray, stop) -> np.ndarray:
        """``batch`` with the screen on, one candidate at a time: screened rows are +inf and
        free, and each row's screen is only consulted if the trial is reached."""
        out = []
        for row in theta:
            out.append(self.vector(row))
            if stop is not None and np.asarray(stop(out[-1][None]))[0]:
                break
        return np.array(out).reshape(-1, self.problem.n)

    def score_and_gradient(self, lambdas) -> tuple[float, np.ndarray]:
        """Score and its exact gradient (CasADi), shape (N,); see the module docstring for
        the charge and for aborted trials."""
        s, g, _ = self._derivatives(lambdas, 1)
        return s, g

    def score_gradient_hessian(self, lambdas) -> tuple[float, np.ndarray, np.ndarray]:
        """Score, exact gradient (N,) and Hessian (N, N), from one call."""
        return self._derivatives(lambdas, 2)

    def _derivatives(self, lambdas, order: int):
        from .engine.symbolic import score_gradient, score_hessian

        lam = self._lambdas(lambdas)
        N = self.n_params
        zero = (np.zeros(self.dim), np.zeros((self.dim, self.dim)) if order == 2 else None)
        if self._rejects(lam):
            return (np.inf, *zero)
        key = lam.tobytes()
        if self._last is not None and self._last[0] == key:
            J, paid = self._last[1], self._last[2]
        else:
            self._charge(self.costs[0])
            J, paid = self._J(lam, *self._grid_args), 0
            self._record(lam, J)
            self._last = (key, J, 0)
        s = score(J, self.scale)
        if not np.isfinite(s):
            return (s, *zero)
        if paid < order:
            self._charge(self.costs[order] - self.costs[paid], order + paid)
            self._last = (key, J, order)
            self.gradient_evaluations += 1
        f = (score_gradient if order == 1 else score_hessian)(self.problem, N, self.scale)
        out = [np.asarray(v, dtype=float) for v in f(lam)[1:]]
        if not all(np.all(np.isfinite(v)) for v in out):
            raise DerivativeError(
                f"non-finite {'gradient' if order == 1 else 'gradient or Hessian'} at the "
                f"finite trial {lam.tolist()} (score {s:.6g}): the symbolic path cannot "
                "evaluate this rhs; write it with operations CasADi overloads (numpy ufuncs, "
                "not the math module)")
        g = self.family.gradient(out[0].reshape(N))
        H = self.family.hessian(out[1].reshape(N, N)) if order == 2 else None
        return (s, g, H)
