"""What an operator card says of a lambda-operator on a problem, beside the classical methods.

:func:`card_analysis` gathers, for lambdas (N,) on a problem:

- ``comparison``: J per state and the score of the operator, of Adams-Bashforth N (the
  operator of the same length and cost that meets every order condition) and of the classical
  steppers of :mod:`arso_bench.operators` (``rk4``, the real-time methods, Milne-Reynolds),
  each with its derivative evaluations per step;
- ``largest_stable_T``: :func:`largest_stable_T`, a bisection on the problem's own dynamics;
- ``stability``: the stability margin along the run at the problem's T
  (:func:`arso_bench.linear.stability.run_stability`);
- ``modes``: at each mode q = mu T of the Jacobian at the first sample
  (:func:`arso_bench.analysis.dynamic_errors.problem_modes`), the fractional error of the
  equivalent root and the transfer-function gain and phase error of x' = mu x + u at the
  mode's natural frequency, w = |mu| (ours: where a lightly damped mode's response to the
  input peaks, and a real mode's corner frequency).

A problem whose rhs does not trace symbolically has no linearisation: its margin and modes are
None with the reason, and its largest stable T judges the run alone.

References
----------
Howe, R. M., "Dynamics of Real-Time Digital Simulation", Applied Dynamics International (1995):
gain and phase errors at a system's own frequencies.
Hairer, Wanner, Solving Ordinary Differential Equations II, sec. V.1 (stability regions).
"""
from __future__ import annotations

import math

import numpy as np

from ..engine.evaluate import operator_J
from ..engine.simulation import grid
from ..engine.validate import validate
from ..operators import OPERATORS, Operator, adams_bashforth, all_finite, as_lambdas
from ..problem import Problem
from ..scoring import J_scale, score
from .dynamic_errors import lambda_method, mode_errors, problem_modes, transfer_ratio

# The classical steppers a card sets the operator beside, those of operators.py that exist.
CLASSICS = tuple(name for name in ("rk4", "rtrk-2", "rtrk-3", "rtrk-4", "rtpc-2", "rtam-4",
                                   "milne-reynolds") if name in OPERATORS)
# The bisection's relative tolerance on T, and how far from the problem's T it searches: up
# to UP times T (and never beyond a tenth of the horizon), down to T / DOWN (ours).
T_RTOL, UP, DOWN = 1e-4, 64.0, 1024.0


def number(v) -> float | None:
    """A float for JSON: None where it is not finite."""
    return float(v) if v is not None and math.isfinite(v) else None


def ab_of(N: int) -> Operator:
    """Adams-Bashforth N, the operator of N lambdas that meets all N order conditions."""
    return OPERATORS.get(f"ab{N}") or Operator(f"ab{N}", adams_bashforth(N),
                                               description=f"Adams-Bashforth {N}")


def judged(problem: Problem, op: Operator) -> dict:
    """J per state and score of one operator on ``problem`` at its T (None where aborted)."""
    J = operator_J(problem, op, problem.T)
    return {"operator": op.name, "lambdas": None if op.lambdas is None else list(op.lambdas),
            "evals_per_step": op.evals_per_step,
            "J": {s: number(v) for s, v in zip(problem.state_names, J)},
            "score": number(float(score(J, J_scale(problem))))}


def comparison(problem: Problem, lambdas, names=CLASSICS) -> list[dict]:
    """:func:`judged` of the operator, of AB-N and of the named steppers, in that order."""
    lam = tuple(float(v) for v in lambdas)
    ops = [Operator("this operator", lam), ab_of(len(lam))] + [OPERATORS[n] for n in names]
    return [judged(problem, op) for op in ops]


def stability(problem: Problem, lambdas) -> dict:
    """The worst stability margin along the run at the problem's T, its tolerance, the
    verdict; None and why where the rhs does not trace."""
    v = validate(problem)
    if not v.symbolic:
        return {"worst_margin": None, "verdict": None, "why": v.reason}
    from ..linear.stability import run_stability

    r = run_stability(problem, lambdas)
    return {"worst_margin": r.worst_margin, "tolerance": r.tol,
            "verdict": "stable" if r.stable else "unstable"}


def run_ends(problem: Problem, lambdas, T: float) -> bool:
    """The run of ``lambdas`` at period T, the input sampled at kT over the least whole number
    of periods that covers the horizon, stays within the bounds to its end.

    Ours: the horizon need not be a multiple of T (the run is then up to one period longer),
    nor need T divide the jump times of a step input: stability asks for no reference.
    """
    g = grid(problem)
    U = problem.sample_control(np.arange(math.ceil(problem.horizon / T - 1e-9)) * T)
    return all_finite(g.kernels.trajectory(lambdas, g.x0, U, T, g.lo, g.hi)[-1])


def largest_stable_T(problem: Problem, lambdas) -> dict:
    """The largest period T at which ``lambdas`` runs ``problem`` stably, by bisection.

    The rule (ours): T is stable when the simulation at T runs to its end within the bounds
    (:func:`run_ends`) and, where the rhs traces, the linearised margin at q = mu T is within
    the verdict's tolerance for every eigenvalue mu along the reference at the problem's own
    T: the largest such T is :func:`arso_bench.analysis.abort.largest_stable_T` (eigenvalues
    held fixed while T varies, the tolerance the problem's own, searched up to ``UP`` T).
    From the problem's T the search doubles T while both hold (up to ``UP`` T, and a tenth of
    the horizon) or halves it until they do (down to T / ``DOWN``), then bisects
    geometrically between the last stable and the first unstable T to a relative
    ``T_RTOL``. It assumes stability is lost once as T grows: the answer is the edge of the
    first stable interval that it brackets.

    Returns
    -------
    dict
        ``T`` (s; 0.0 if no T tried is stable), ``ratio`` (T over the problem's T),
        ``at_least`` (True: stable at the largest T tried, so the limit lies beyond),
        ``linearised_T`` (the linearised criterion's limit alone, s; None where the rhs does
        not trace, or beyond ``UP`` T), ``criterion`` and ``rtol``.
    """
    lam = as_lambdas(lambdas)
    T0 = problem.T
    top = max(T0, min(UP * T0, problem.horizon / 10))
    T_lin = _linearised_limit(problem, lam)
    bound = math.inf if T_lin is None else T_lin
    T = _bisect(lambda t: t <= bound and run_ends(problem, lam, t), T0, top)
    return {"T": T, "ratio": T / T0, "at_least": T >= top,
            "linearised_T": None if T_lin is None else number(T_lin),
            "criterion": "run only" if T_lin is None else "run and linearised margin",
            "rtol": T_RTOL}


def _linearised_limit(problem: Problem, lam: np.ndarray) -> float | None:
    if not validate(problem).symbolic:
        return None
    from ..linear.linearisation import eigenvalues
    from ..linear.stability import run_tolerance
    from .abort import largest_stable_T as linearised_T

    mu = eigenvalues(problem)
    # The unique eigenvalues, to 1e-9 relative, as explain_abort searches them.
    scale = max(1.0, float(np.abs(mu).max()))
    mu = np.unique(np.round(mu.ravel() / scale, 9)) * scale
    return linearised_T(lam, mu, run_tolerance(problem.M), UP * problem.T)


def _bisect(stable, T0: float, top: float) -> float:
    if stable(T0):
        lo, hi = T0, None
        while hi is None and lo < top:
            t = min(2 * lo, top)
            lo, hi = (t, None) if stable(t) else (lo, t)
        if hi is None:
            return lo
    else:
        lo, hi = None, T0
        while lo is None and hi > T0 / DOWN:
            t = hi / 2
            lo, hi = (t, hi) if stable(t) else (None, t)
        if lo is None:
            return 0.0
    while hi / lo > 1 + T_RTOL:
        t = math.sqrt(lo * hi)
        lo, hi = (t, hi) if stable(t) else (lo, t)
    return lo


def modes(problem: Problem, lambdas) -> dict:
    """At each mode q = mu T (fastest first), |e| of the equivalent root and the gain and
    phase error of x' = mu x + u at w = |mu|; None and why where the rhs does not trace."""
    v = validate(problem)
    if not v.symbolic:
        return {"q": None, "why": v.reason}
    m = lambda_method(lambdas, "this operator")
    q = problem_modes(problem)
    ratio = np.array([transfer_ratio(m, complex(v), [abs(v)])[0] for v in q])
    return {"q": [[float(v.real), float(v.imag)] for v in q],
            "root_error": [number(float(e)) for e in mode_errors(m, q)],
            "gain_error": [number(float(abs(r) - 1)) for r in ratio],
            "phase_error": [number(float(np.angle(r))) for r in ratio]}


def card_analysis(problem: Problem, lambdas) -> dict:
    """The card's analysis of ``lambdas`` on ``problem``: see the module docstring."""
    lam = tuple(float(v) for v in as_lambdas(lambdas))
    return {"comparison": comparison(problem, lam),
            "largest_stable_T": largest_stable_T(problem, lam),
            "stability": stability(problem, lam),
            "modes": modes(problem, lam)}
