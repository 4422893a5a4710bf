"""IPOPT and CasADi's sqpmethod on the shared score, with its exact gradient and Hessian.

Why Callbacks: the score must be evaluated through the Objective, so that each evaluation is
counted, charged and limited by the budget like any other method's. Handing the solver the
symbolic expression would let CasADi evaluate it unseen. So the NLP objective is a
``casadi.Callback`` whose ``eval`` calls ``objective.score``; its Jacobian (``get_jacobian``)
is a Callback calling ``objective.score_and_gradient``, whose Jacobian in turn calls
``objective.score_gradient_hessian``. Both derivatives come from the symbolic build
(:mod:`arso_bench.engine.symbolic`), exact, and are charged at the objective's rates.

The solver asks for value, gradient and Hessian at one point through separate nodes; the
objective charges a point once, at the highest order asked of it (a Hessian after a gradient
at the same point costs only the difference), and a value after a gradient is not asked of
the objective again.

An aborted trial reaches the solver as the finite PENALTY (:mod:`optimizers.penalty`) with
zero derivatives, so that IPOPT does not fail on a start outside the stable set, and a line
search that meets one backtracks. The budget: an exception raised in a Callback would abort
the solver, but CasADi prints its traceback on the way. So a BudgetExhausted, or any other
exception of the objective (a :class:`arso_bench.objective.DerivativeError`), is caught and
kept, every later request is answered with PENALTY and zero derivatives without charging
it, the solver's ``iteration_callback`` asks it to stop at the end of the iteration under
way, and the exception is raised again once it has returned, for the Optimizer base class.

References
----------
.. [1] A. Waechter and L. T. Biegler, "On the implementation of an interior-point filter
   line-search algorithm for large-scale nonlinear programming", Math. Prog. 106, 2006.
.. [2] J. A. E. Andersson, J. Gillis, G. Horn, J. B. Rawlings and M. Diehl, "CasADi: a
   software framework for nonlinear optimization and optimal control", Math. Prog. Comp.
   11, 2019 (``sqpmethod``, ``qrqp``).
"""
from __future__ import annotations

import ctypes
import io
import os
import sys
from contextlib import contextmanager, redirect_stdout

import casadi as ca
import numpy as np

from arso_bench.optimizer import Optimizer, OptionError, Termination

from .penalty import PENALTY, finite


class Point:
    """The objective at the last point asked about: score, gradient, Hessian as far as known."""

    def __init__(self, objective, N: int):
        self.objective = objective
        self.lam: np.ndarray | None = None
        self.known: tuple = ()
        self.raised: Exception | None = None
        self.penalty = (PENALTY, np.zeros(N), np.zeros((N, N)))

    def at(self, lam, order: int) -> tuple:
        """(score,), (score, gradient) or (score, gradient, Hessian) for order 0, 1, 2."""
        if self.raised is not None:
            return self.penalty[:order + 1]
        lam = np.asarray(lam, dtype=float).reshape(-1)
        if self.lam is None or len(self.known) <= order or not np.array_equal(lam, self.lam):
            o = self.objective
            evaluate = (lambda x: (o.score(x),), o.score_and_gradient,
                        o.score_gradient_hessian)[order]
            try:
                s, *derivatives = evaluate(lam)
            except Exception as exc:  # raised again once the solver has returned
                self.raised = exc
                return self.penalty[:order + 1]
            self.lam, self.known = lam, (finite(s), *derivatives)
        return self.known[:order + 1]


class Stop(ca.Callback):
    """The solver's iteration callback: nonzero (stop) once the objective has raised."""

    def __init__(self, point: Point, N: int):
        ca.Callback.__init__(self)
        self.point, self.N = point, N
        self.construct("budget_stop", {})

    def get_n_in(self): return ca.nlpsol_n_out()
    def get_n_out(self): return 1
    def get_name_in(self, i): return ca.nlpsol_out(i)
    def get_name_out(self, i): return "stop"

    def get_sparsity_in(self, i):
        sizes = {"x": (self.N, 1), "f": (1, 1), "lam_x": (self.N, 1)}
        return ca.Sparsity.dense(*sizes.get(ca.nlpsol_out(i), (0, 1)))

    def eval(self, arg):
        return [float(self.point.raised is not None)]


class Score(ca.Callback):
    """lambda (N x 1) -> score (1 x 1); its Jacobian is :class:`Gradient`."""

    def __init__(self, point: Point, N: int):
        ca.Callback.__init__(self)
        self.point, self.N = point, N
        # Built once and kept: CasADi may ask for the Jacobian more than once, and a Callback
        # that Python has collected is a dangling pointer in the solver.
        self.gradient = Gradient(point, N)
        self.construct("score", {})

    def get_n_in(self): return 1
    def get_n_out(self): return 1
    def get_sparsity_in(self, i): return ca.Sparsity.dense(self.N, 1)
    def get_sparsity_out(self, i): return ca.Sparsity.dense(1, 1)
    def has_jacobian(self): return True
    def get_jacobian(self, name, inames, onames, opts): return self.gradient

    def eval(self, arg):
        return [self.point.at(arg[0], 0)[0]]


class Gradient(ca.Callback):
    """(lambda, score) -> d score / d lambda (1 x N); its Jacobian is :class:`Hessian`."""

    def __init__(self, point: Point, N: int):
        ca.Callback.__init__(self)
        self.point, self.N = point, N
        self.hessian = Hessian(point, N)
        self.construct("score_gradient", {})

    def get_n_in(self): return 2
    def get_n_out(self): return 1

    def get_sparsity_in(self, i):
        # Input 1 is the nominal output, on which the gradient does not depend.
        return ca.Sparsity.dense(self.N, 1) if i == 0 else ca.Sparsity(1, 1)

    def get_sparsity_out(self, i): return ca.Sparsity.dense(1, self.N)
    def has_jacobian(self): return True
    def get_jacobian(self, name, inames, onames, opts): return self.hessian

    def eval(self, arg):
        return [ca.DM(self.point.at(arg[0], 1)[1]).T]


class Hessian(ca.Callback):
    """(lambda, score, gradient) -> (d gradient / d lambda (N x N), d gradient / d score = 0)."""

    def __init__(self, point: Point, N: int):
        ca.Callback.__init__(self)
        self.point, self.N = point, N
        self.construct("score_hessian", {})

    def get_n_in(self): return 3
    def get_n_out(self): return 2

    def get_sparsity_in(self, i):
        return (ca.Sparsity.dense(self.N, 1), ca.Sparsity(1, 1), ca.Sparsity(1, self.N))[i]

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(self.N, self.N) if i == 0 else ca.Sparsity(self.N, 1)

    def eval(self, arg):
        return [ca.DM(self.point.at(arg[0], 2)[2]), ca.DM(self.N, 1)]


@contextmanager
def silenced_stdout():
    """File descriptor 1 on /dev/null: qpOASES prints its copyright notice from C++ each
    time a QP solver or its memory is constructed, before its ``printLevel`` option is
    applied. Every print of the solvers is turned off by option, so nothing else is lost."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        # CasADi routes its C++ output stream to Python's sys.stdout.
        with redirect_stdout(io.StringIO()):
            yield
    finally:
        # C's stdio buffer holds what was printed; it must reach /dev/null, not the terminal.
        ctypes.CDLL(None).fflush(None)
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


class CasadiOptimizer(Optimizer):
    """Common behaviour: an NLP in the box ``objective.bounds`` from the (clipped) start."""

    uses_gradient = True
    plugin = ""

    def solver_options(self) -> dict:
        raise NotImplementedError

    def _run(self, objective, start, rng):
        lo, hi = objective.bounds[:, 0], objective.bounds[:, 1]
        N = start.size
        point = Point(objective, N)
        score, stop = Score(point, N), Stop(point, N)
        lam = ca.MX.sym("lambda", N)
        options = dict(self.solver_options(), print_time=False, show_eval_warnings=False,
                       error_on_fail=False, iteration_callback=stop)
        with silenced_stdout():
            solver = ca.nlpsol(self.name, self.plugin, {"x": lam, "f": score(lam)}, options)
            solver(x0=np.clip(start, lo, hi), lbx=lo, ubx=hi)
        if point.raised is not None:
            raise point.raised
        try:
            status = solver.stats().get("return_status", "no status")
        except RuntimeError as e:
            # CasADi's sqpmethod returns without setting its status when a step of its own
            # fails (its convexification's eigenvalue iteration, a QP): the run has ended,
            # by the method, and stats() cannot build the missing string.
            status = ("ended without a return status: a step of its own failed (one is "
                      f"the convexification at max_iter_eig; CasADi: {str(e).splitlines()[-1]})")
        raise Termination(f"{self.plugin}: {status}")


class Ipopt(CasadiOptimizer):
    """IPOPT, interior-point filter line search, with the exact Hessian, through CasADi.

    Defaults: IPOPT's own stopping tests, ``tol = 1e-8`` and ``acceptable_tol = 1e-6``
    (Waechter and Biegler [1]_, sec. 2.1, eq. 6; IPOPT's documentation), as the protocol of
    record keeps every method's own (``docs/benchmarking.md``). On aircraft6 1e-8 is not
    reached: the dual infeasibility stalls near 3e-6 at the minimum (a steep valley,
    |gradient| 1e4 a step away), so a run may spend its budget at its best after 200 to 450
    evaluations. ``max_iter = 100000`` is ours (IPOPT: 3000): the budget, not the iteration
    count, ends a long run. With ``tol=1e-6`` it ends at N = 1 to 4 in 184, 168, 195 and 986
    evaluations with the same scores.
    """

    name = "ipopt"
    plugin = "ipopt"
    summary = "IPOPT with exact gradient and Hessian (CasADi)"
    defaults = dict(tol=1e-8, acceptable_tol=1e-6, max_iter=100000)

    def solver_options(self):
        o = self.options
        return {"ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.tol": o["tol"],
                "ipopt.acceptable_tol": o["acceptable_tol"], "ipopt.max_iter": o["max_iter"]}


class Sqpmethod(CasadiOptimizer):
    """CasADi's sqpmethod, exact Hessian, line search, QP subproblems by qpOASES.

    Defaults: ``qpsol = "qpoases"`` is CasADi's own default QP solver for sqpmethod, an
    active-set solver that handles the indefinite Hessians met away from the minimum;
    ``tol = 1e-6`` is CasADi's (primal and dual). Ours: ``max_iter = 100000`` (CasADi: 50),
    ``max_iter_ls = 30`` (CasADi: 3; on the oscillator three backtracks left the first
    Newton step outside the stable set, where the run ended), ``convexify_strategy =
    "eigen-reflect"`` (CasADi: none; the score is not convex away from its minimum) and,
    for that convexification, ``max_iter_eig = 1000`` (CasADi: 200). Its symmetric QR
    iteration deflates an off-diagonal entry only when it is below 1e-10 times its two
    diagonal neighbours, so a Hessian with eigenvalues near 0 (met at N = 6 to 8 on most
    systems, in either family) can need more than 200 iterations; at the
    limit sqpmethod stops where it is, with no return status (such runs were in the
    ``standard-quick`` and N = 5-8 stores, ``results/README.md``); at 1000 they go on.

    ``qpsol = "qrqp"`` (CasADi's own QP solver, the former default) is kept as an option;
    it fails on this landscape: on aircraft6 at N = 2 it stops at -0.94 with "Convergence
    achieved" where the gradient is about -6300, while with qpOASES sqpmethod reaches -1.2551,
    -1.4254 and -1.5074 at N = 2, 3 and 4 in under 300 evaluations. Measured with qrqp,
    "regularize" corrupts the heap at N = 1 (CasADi 3.8.2 aborts the process with "free():
    invalid next size"). qpOASES is silenced by its own option ``printLevel = "none"``.

    References
    ----------
    .. [1] H. J. Ferreau, C. Kirches, A. Potschka, H. G. Bock and M. Diehl, "qpOASES: a
       parametric active-set algorithm for quadratic programming", Math. Prog. Comp. 6, 2014.
    """

    name = "sqpmethod"
    plugin = "sqpmethod"
    summary = "SQP with exact Hessian and qpOASES (CasADi)"
    defaults = dict(tol=1e-6, max_iter=100000, max_iter_ls=30,
                    convexify_strategy="eigen-reflect", max_iter_eig=1000, qpsol="qpoases")

    # Each QP solver's own options for silence.
    QUIET = {"qpoases": dict(printLevel="none", error_on_fail=False),
             "qrqp": dict(print_iter=False, print_header=False, print_info=False)}

    def __init__(self, **options):
        super().__init__(**options)
        if self.options["qpsol"] not in self.QUIET:
            raise OptionError(f"sqpmethod: option 'qpsol' must be one of "
                              f"{', '.join(self.QUIET)}, got {self.options['qpsol']!r}")

    def solver_options(self):
        o = self.options
        return dict(qpsol=o["qpsol"], qpsol_options=self.QUIET[o["qpsol"]],
                    print_header=False, print_iteration=False, print_status=False,
                    tol_pr=o["tol"], tol_du=o["tol"], max_iter=o["max_iter"],
                    max_iter_ls=o["max_iter_ls"], convexify_strategy=o["convexify_strategy"],
                    max_iter_eig=o["max_iter_eig"])
