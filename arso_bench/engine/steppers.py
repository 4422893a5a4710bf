"""Classical steppers that are not lambda-operators: Milne-Reynolds PECE and RK4 at T.

They are the comparisons of the paper's Table 1b, run once per report, so they are plain
loops over the compiled rhs rather than kernels of their own.

References
----------
Milne, W. E. and Reynolds, R. R., "Stability of a numerical solution of differential
equations", J. ACM 6 (1959) 196-203 and 7 (1960) 46-56.
"""
from __future__ import annotations

import numpy as np

from ..problem import Problem
from .reference import inside, rk4_step
from .simulation import grid


def _J(problem: Problem, X: np.ndarray | None) -> np.ndarray:
    if X is None:
        return np.full(problem.n, np.inf)
    ref = grid(problem).ref
    return np.sqrt(np.mean((X[1:] - ref[1:]) ** 2, axis=0))


def rk4_at_T(problem: Problem) -> np.ndarray:
    """J of classical RK4 with step T (4 derivative evaluations per step).

    Input convention: the sample u(kT) held over each step, every stage; as a sampled-input
    simulator runs it, it needs no sample it would not yet have. RK4 needs no start-up.
    """
    g = grid(problem)
    f, T = g.kernels.rhs, problem.T
    x = g.x0.copy()
    X = [x]
    with np.errstate(all="ignore"):
        for k in range(problem.M):
            x = rk4_step(f, x, T, g.U[k], g.U[k], g.U[k])
            if not inside(x, g.lo, g.hi):
                return _J(problem, None)
            X.append(x)
    return _J(problem, np.array(X))


def milne_reynolds(problem: Problem, m: int = 2) -> np.ndarray:
    """J of Milne's predictor with Simpson's corrector, Newton's 3/8 corrector every m-th step.

    PECE, two derivative evaluations per step:

        p      = x(k-3) + 4T/3 (2 f(k) - f(k-1) + 2 f(k-2))
        x(k+1) = x(k-1) + T/3 (f(p) + 4 f(k) + f(k-1))                    (Simpson)
        x(k+1) = x(k-2) + 3T/8 (f(p) + 3 f(k) + 3 f(k-1) + f(k-2))         (every m-th step)

    Input convention: grid samples only, f(k) = f(x(k), u(kT)), and the corrector's f(p) uses
    u((k+1)T), the sample at the end of the step. A real-time simulator does not have that
    sample yet when it starts the step: the method looks one sample ahead, unlike the
    lambda-operators and :func:`rk4_at_T`.

    Ours: the first three steps are taken by RK4 on the same convention, the input at the
    step's ends u(kT) and u((k+1)T) and their mean at its middle (grid samples only, like the
    corrector; holding u(kT) there instead makes the start-up first-order in the input and the
    whole run second-order on a smooth input), and m = 2 (on the real axis stable for qT in
    (-0.698, 0)).
    """
    g = grid(problem)
    f, T, M = g.kernels.rhs, problem.T, problem.M
    U = np.vstack([g.U, problem.sample_control(np.array([M * T]))])
    X = [g.x0.copy()]
    with np.errstate(all="ignore"):
        for k in range(min(3, M)):
            X.append(rk4_step(f, X[-1], T, U[k], 0.5 * (U[k] + U[k + 1]), U[k + 1]))
        F = [np.array(f(x, U[k])) for k, x in enumerate(X)]
        for k in range(3, M):
            p = X[k - 3] + 4 * T / 3 * (2 * F[k] - F[k - 1] + 2 * F[k - 2])
            fp = np.array(f(p, U[k + 1]))
            if (k - 3) % m == m - 1:
                x = X[k - 2] + 3 * T / 8 * (fp + 3 * F[k] + 3 * F[k - 1] + F[k - 2])
            else:
                x = X[k - 1] + T / 3 * (fp + 4 * F[k] + F[k - 1])
            if not inside(x, g.lo, g.hi):
                return _J(problem, None)
            X.append(x)
            F.append(np.array(f(x, U[k + 1])))
    if not all(inside(x, g.lo, g.hi) for x in X):
        return _J(problem, None)
    return _J(problem, np.array(X))
