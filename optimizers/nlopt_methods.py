"""NLopt's algorithms as optimizer plugins: one table, one class factory.

Each row of ALGORITHMS becomes one registered name. What every row shares:

- Local methods start from the common start and, like the global ones, search the box
  ``objective.bounds`` (the start is clipped into it). Gradient methods get the exact
  gradient from ``objective.score_and_gradient``.
- An aborted trial reaches NLopt as the finite PENALTY (:mod:`optimizers.penalty`): several
  algorithms crash, hang or return NaN on +inf.
- NLopt's random numbers are seeded from the run's generator (``nlopt.srand``; NLopt has only
  the one, process-wide, generator).
- The budget: a Python exception raised in the objective callback comes back from most
  algorithms as itself, but from CRS2 as a SystemError, after ten more calls of the
  callback (NLopt 2.11). So the callback catches BudgetExhausted, calls
  ``opt.force_stop()`` and answers every later call with PENALTY without charging it; once
  NLopt returns (or raises ``nlopt.ForcedStop``) the BudgetExhausted is raised again for the
  Optimizer base class. ``maxeval`` is set to the evaluations left, so a method of
  value-only calls ends exactly at the budget.
- Any NLopt exception after the budget is spent ends the run as "budget" (LBFGS reports a
  forced stop as a generic failure). Before it, the result codes of a search that ended
  without success, ROUNDOFF_LIMITED and FAILURE (e.g. a line search that found no descent
  on the penalty plateau), end the run as "done" with the best so far, as does a
  non-finite point proposed by NLopt (COBYLA's, by roundoff, with its tolerances off);
  NLopt's other exceptions (invalid arguments, out of memory) are errors of the run.

Defaults. NLopt sets no stopping criterion ("all criteria are disabled by default", NLopt
Reference, "Stopping criteria"), so the choice is ours, and the protocol of record makes it
one rule (``docs/benchmarking.md``): the local methods, with and without derivatives, stop
at ``xtol_rel = 1e-4``, the value NLopt's own tutorial sets and the test scipy's Nelder-Mead
and Powell stop at by default, and the sweep restarts them when they stop before the
budget; the global ones (DIRECT-L, CRS2) keep NLopt's none and run to the budget (a
restarted DIRECT-L, deterministic, would only repeat itself). ``xtol_rel``, ``xtol_abs``,
``ftol_rel`` and ``ftol_abs`` are options with NLopt's meaning (0 turns one off; the former
defaults were ``xtol_rel=1e-10, ftol_abs=1e-12`` and a stall rule of ours that ended a local
method gaining less than 1e-4 decades in 500 evaluations). ``initial_step = 0.1`` for the
local derivative-free methods is ours (0 keeps NLopt's own heuristic).

Measured on aircraft6 (budget 10,000, N = 2 and 4), failures that are the methods' own:
COBYLA crawls along the valley floor sum(lambda) = 1, on which the common start lies
(-0.139 after 10,000 evaluations); MMA cannot leave that floor (-0.140); PRAXIS stops by
itself early (-1.14 and -1.02); DIRECT-L searches the box, of which only 4.8 %, 1.1 % and
0.2 % is stable at N = 2, 3 and 4 (-1.16 and -0.71).

References
----------
.. [1] S. G. Johnson, The NLopt nonlinear-optimization package, https://github.com/stevengj/nlopt
   (algorithm references in its documentation, "NLopt Algorithms").
"""
from __future__ import annotations

from dataclasses import dataclass

import nlopt
import numpy as np

from arso_bench.optimizer import Optimizer, Termination

from .penalty import PENALTY, finite


@dataclass(frozen=True)
class Algorithm:
    """One NLopt algorithm as one registered optimizer."""

    name: str        # registered name
    cls_name: str    # module attribute the entry point names
    code: int        # NLopt's algorithm constant
    kind: str        # "local" (derivative-free), "global" or "gradient"
    summary: str


ALGORITHMS = (
    Algorithm("nlopt-bobyqa", "BOBYQA", nlopt.LN_BOBYQA, "local",
              "BOBYQA quadratic-model trust region (Powell 2009), NLopt"),
    Algorithm("nlopt-sbplx", "Sbplx", nlopt.LN_SBPLX, "local",
              "Subplex, Nelder-Mead on subspaces (Rowan 1990), NLopt"),
    Algorithm("nlopt-cobyla", "COBYLA", nlopt.LN_COBYLA, "local",
              "COBYLA linear-model trust region (Powell 1994), NLopt"),
    Algorithm("nlopt-praxis", "PRAXIS", nlopt.LN_PRAXIS, "local",
              "principal-axis method (Brent 1973), NLopt"),
    Algorithm("nlopt-neldermead", "NelderMead", nlopt.LN_NELDERMEAD, "local",
              "Nelder-Mead simplex with box bounds (Box 1965), NLopt"),
    Algorithm("nlopt-direct-l", "DIRECT_L", nlopt.GN_DIRECT_L, "global",
              "locally biased DIRECT (Gablonsky & Kelley 2001), NLopt"),
    Algorithm("nlopt-crs2-lm", "CRS2_LM", nlopt.GN_CRS2_LM, "global",
              "controlled random search with local mutation (Kaelo & Ali 2006), NLopt"),
    Algorithm("nlopt-lbfgs", "LBFGS", nlopt.LD_LBFGS, "gradient",
              "limited-memory BFGS (Nocedal 1980, Liu & Nocedal 1989), NLopt"),
    Algorithm("nlopt-slsqp", "SLSQP", nlopt.LD_SLSQP, "gradient",
              "sequential least-squares quadratic programming (Kraft 1988), NLopt"),
    Algorithm("nlopt-mma", "MMA", nlopt.LD_MMA, "gradient",
              "method of moving asymptotes (Svanberg 2002), NLopt"),
)


# Result codes of a search that ended by itself without success (raised as exceptions).
GAVE_UP = (nlopt.ROUNDOFF_LIMITED, nlopt.FAILURE)
# NLopt's result codes by value, for the run's message.
RESULTS = {getattr(nlopt, name): name for name in (
    "SUCCESS", "STOPVAL_REACHED", "FTOL_REACHED", "XTOL_REACHED", "MAXEVAL_REACHED",
    "MAXTIME_REACHED", "ROUNDOFF_LIMITED", "FAILURE")}


class NLoptOptimizer(Optimizer):
    """Common behaviour of the NLopt plugins; ``algorithm`` is set by :func:`nlopt_class`."""

    algorithm: Algorithm
    defaults = dict(xtol_rel=1e-4, xtol_abs=0.0, ftol_rel=0.0, ftol_abs=0.0, initial_step=0.1)

    def _run(self, objective, start, rng):
        o, algorithm = self.options, self.algorithm
        lo, hi = objective.bounds[:, 0], objective.bounds[:, 1]
        opt = nlopt.opt(algorithm.code, start.size)
        raised: list[Exception] = []

        def f(lam, grad):
            if raised:
                return PENALTY
            if not np.isfinite(lam).all():
                # With its tolerances off, COBYLA's trust region can shrink until its next
                # point is NaN: the method's own end, by roundoff, not an error of the run.
                raised.append(Termination("NLopt proposed a non-finite point (roundoff)"))
                opt.force_stop()
                return PENALTY
            try:
                if grad.size:
                    value, grad[:] = objective.score_and_gradient(lam)
                else:
                    value = objective.score(lam)
            except Exception as exc:  # raised again once NLopt has returned
                raised.append(exc)
                opt.force_stop()
                return PENALTY
            return finite(value)

        opt.set_min_objective(f)
        opt.set_lower_bounds(lo)
        opt.set_upper_bounds(hi)
        opt.set_xtol_rel(o["xtol_rel"])
        opt.set_xtol_abs(o["xtol_abs"])
        opt.set_ftol_abs(o["ftol_abs"])
        opt.set_ftol_rel(o["ftol_rel"])
        opt.set_maxeval(objective.budget - objective.evaluations)
        if algorithm.kind == "local" and o["initial_step"] > 0:
            opt.set_initial_step(o["initial_step"])
        nlopt.srand(int(rng.integers(2**31)))
        try:
            opt.optimize(np.clip(start, lo, hi))
        except nlopt.ForcedStop:
            if not raised:
                raise
        except Exception:
            # A forced stop may come back as ForcedStop or, from the Luksan codes (LBFGS), as
            # a generic failure: the budget decides, not NLopt's report of it.
            if not raised and opt.last_optimize_result() not in GAVE_UP:
                raise
        if raised:
            raise raised[0]
        code = opt.last_optimize_result()
        raise Termination(f"NLopt {RESULTS.get(code, code)}")


def nlopt_class(algorithm: Algorithm) -> type[NLoptOptimizer]:
    """The Optimizer subclass registered as ``algorithm.name``."""
    local = algorithm.kind != "global"
    return type(algorithm.cls_name, (NLoptOptimizer,), dict(
        name=algorithm.name, algorithm=algorithm, summary=algorithm.summary,
        defaults={**NLoptOptimizer.defaults, "xtol_rel": 1e-4 if local else 0.0},
        uses_gradient=algorithm.kind == "gradient", needs_bounds=algorithm.kind == "global",
        __module__=__name__,
        __doc__=f"{algorithm.summary}; see the module docstring for what all rows share."))


# Entry points name module attributes, so each class is bound to its row's cls_name.
globals().update({a.cls_name: nlopt_class(a) for a in ALGORITHMS})
