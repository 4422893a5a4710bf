"""The real-time classics: methods whose every input sample is available when it is used.

A real-time method computes x(k+1) by the time t_(k+1) and may use u(t) only at t < t_(k+1)
as time reaches t. Beside Adams-Bashforth (the lambda-operators) these are the usual
comparisons; each is a step with its inputs at fractions ``offsets`` of the period,

    x(k+1) = step(f, x(k), F, T, U),   F = (xdot(k), ..., xdot(k-m+1)),
    U[i] = u(t_k + offsets[i] T),

with xdot(k) = f(x(k), u(kT)) and derivatives before k = 0 equal to xdot(0), as for the
lambda-operators. ``evals`` counts derivative evaluations per step, xdot(k) included.

- ``rtrk-2``: half-step Euler predictor with xdot(k), then the full step with the midpoint
  derivative at u(t_k + T/2) (the explicit midpoint rule). 2 evaluations, order 2.
- ``rtrk-3``: stages at 0, T/3, 2T/3, weights (1/4, 0, 3/4) (Heun's third-order method).
  3 evaluations, order 3.
- ``rtrk-4``: stages at 0, T/4, T/2, 3T/4 with a21 = 1/4, a32 = 1/2, a42 = 1/4, a43 = 1/2 and
  weights (0, 2/3, -1/3, 2/3) (Milne's open quadrature on the stage times). 4 evaluations.
  A four-stage method of order 4 needs c4 = 1, which is not real-time; this one meets every
  order-4 condition of x' = A x + B u(t) (b.c^l = 1/(l+1) for l <= 3, b.Ac = 1/6,
  b.Ac^2 = 1/12, b.A^2c = 1/24) and all of order 3; of order 4 it misses only
  b.(c*Ac) = 1/8 (it has 13/96), so it is order 3 on nonlinear systems.
- ``rtpc-2``: predictor to k + 1/2 by Adams-Bashforth 2 over the half step,
  x(k+1/2) = x(k) + T/8 (5 xdot(k) - xdot(k-1)), corrector x(k+1) = x(k) + T f(x(k+1/2),
  u(t_k + T/2)). 2 evaluations, order 2: the second-order member of Howe's real-time
  Adams-Moulton construction below (derived by us, the same construction).
- ``rtam-4``: Howe's real-time Adams-Moulton 4 (RTAM-4): the cubic through xdot(k), ...,
  xdot(k-3) integrated over the half step, x(k+1/2) = x(k) + T/384 (297 xdot(k) -
  187 xdot(k-1) + 107 xdot(k-2) - 25 xdot(k-3)), then the cubic through xdot(k+1/2) =
  f(x(k+1/2), u(t_k + T/2)), xdot(k), xdot(k-1), xdot(k-2) over the step, x(k+1) = x(k) +
  T/30 (36 xdot(k+1/2) - 10 xdot(k) + 5 xdot(k-1) - xdot(k-2)). 2 evaluations, order 4.
- ``rtpc-233``: Howe's P-2/PC-3/C-3, x(k+1/3) = x(k) + T/18 (7 xdot(k) - xdot(k-1)),
  x(k+2/3) = x(k) + T/54 (39 xdot(k+1/3) - 4 xdot(k) + xdot(k-1)), x(k+1) = x(k) +
  T/4 (xdot(k) + 3 xdot(k+2/3)), the stages at u(t_k + T/3) and u(t_k + 2T/3).
  3 evaluations, order 3.
- ``rk4-stage-u``: classical RK4 with the input at its stage times t_k, t_k + T/2 and t_k + T
  (the last is not available in real time; labelled beside ``rk4``, whose input is held at
  u(kT) over the step). 4 evaluations.

The coefficients of ``rtam-4`` and ``rtpc-233`` are Howe's (1991), as implemented in the
Ascent simulation library (``rtam4.hpp``, ``pc233.hpp``), which cites that report; their
order and leading root-error coefficients (-59/2880 (mu T)^4 and -1/216 (mu T)^3) are
derived independently in tests/test_realtime.py. The real-time RK-3 and RK-4 and
``rtpc-2`` are ours: we could not consult Howe's RTRK tables, so they are real-time
variants in his spirit (stages that use only inputs available at stage time), derived from
the order conditions and checked in the same tests. A stage at t_k + T samples the input
just before t_(k+1), as the reference does (:mod:`.reference`). Howe starts his
predictor-correctors with RK4; here every method starts, as the lambda-operators do, with
the derivatives before k = 0 equal to xdot(0) (ours), so they are compared on equal terms.

References
----------
Howe, R. M., "Dynamics of Real-Time Digital Simulation", Applied Dynamics International
(1995); "A new family of real-time predictor-corrector integration algorithms", The
University of Michigan (September 1991), and Simulation 57(3) (1991).
Ascent, Anyar Inc., include/ascent/integrators/rtam4.hpp and pc233.hpp (Apache-2.0).
Hairer, Norsett, Wanner, Solving Ordinary Differential Equations I, sec. II.1-II.2 (order
conditions; Heun's third-order method).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..operators import REAL_TIME
from ..problem import Problem
from .reference import inside
from .simulation import grid

DESCRIPTIONS = {name: text for name, _, text in REAL_TIME}


@dataclass(frozen=True)
class RealTimeMethod:
    """A one-step rule over a derivative history (see the module docstring).

    Attributes
    ----------
    name : str
    evals : int
        Derivative evaluations per step.
    memory : int
        m, the derivatives xdot(k), ..., xdot(k-m+1) the step reads.
    offsets : tuple of float
        Where in the step the inputs U are sampled, as fractions of T.
    step : callable
        ``step(f, x, F, T, U) -> x(k+1)``; linear in (x, F, U) when f is.
    description : str
    """

    name: str
    evals: int
    memory: int
    offsets: tuple[float, ...]
    step: Callable
    description: str = ""


def explicit_rk(A, b) -> Callable:
    """The step of the explicit Runge-Kutta tableau (A, b); stage 1 is xdot(k) = F[0]. Its
    stage times c are the method's ``offsets``."""
    def step(f, x, F, T, U):
        K = [F[0]]
        for i in range(1, len(b)):
            xi = x + T * sum(A[i][j] * K[j] for j in range(i) if A[i][j])
            K.append(np.asarray(f(xi, U[i])))
        return x + T * sum(bi * Ki for bi, Ki in zip(b, K) if bi)
    return step


def _rtpc2(f, x, F, T, U):
    x_half = x + T / 8 * (5 * F[0] - F[1])
    return x + T * np.asarray(f(x_half, U[0]))


def _rtam4(f, x, F, T, U):
    x_half = x + T / 384 * (297 * F[0] - 187 * F[1] + 107 * F[2] - 25 * F[3])
    return x + T / 30 * (36 * np.asarray(f(x_half, U[0])) - 10 * F[0] + 5 * F[1] - F[2])


def _rtpc233(f, x, F, T, U):
    x_third = x + T / 18 * (7 * F[0] - F[1])
    x_two_thirds = x + T / 54 * (39 * np.asarray(f(x_third, U[0])) - 4 * F[0] + F[1])
    return x + T / 4 * (F[0] + 3 * np.asarray(f(x_two_thirds, U[1])))


def runge_kutta(name: str, c, A, b) -> RealTimeMethod:
    """The method of the tableau (c, A, b), its inputs sampled at the stage times c."""
    return RealTimeMethod(name, len(b), 1, tuple(c), explicit_rk(A, b), DESCRIPTIONS[name])


# Classical RK4 as a tableau: complex-safe, so the dynamic-error analysis reads it too.
RK4 = ((0, 0.5, 0.5, 1.0), ((), (0.5,), (0.0, 0.5), (0.0, 0.0, 1.0)),
       (1 / 6, 1 / 3, 1 / 3, 1 / 6))
# ``rk4`` with the input held at u(kT), the stepper of engine/steppers.py, as the same data.
RK4_HELD = RealTimeMethod("rk4", 4, 1, (0.0,) * 4, explicit_rk(*RK4[1:]),
                          "classical RK4, input held at u(kT) over the step")


METHODS: dict[str, RealTimeMethod] = {m.name: m for m in (
    runge_kutta("rtrk-2", (0, 0.5), ((), (0.5,)), (0.0, 1.0)),
    runge_kutta("rtrk-3", (0, 1 / 3, 2 / 3), ((), (1 / 3,), (0.0, 2 / 3)), (0.25, 0.0, 0.75)),
    runge_kutta("rtrk-4", (0, 0.25, 0.5, 0.75), ((), (0.25,), (0.0, 0.5), (0.0, 0.25, 0.5)),
                (0.0, 2 / 3, -1 / 3, 2 / 3)),
    RealTimeMethod("rtpc-2", 2, 2, (0.5,), _rtpc2, DESCRIPTIONS["rtpc-2"]),
    RealTimeMethod("rtam-4", 2, 4, (0.5,), _rtam4, DESCRIPTIONS["rtam-4"]),
    RealTimeMethod("rtpc-233", 3, 2, (1 / 3, 2 / 3), _rtpc233, DESCRIPTIONS["rtpc-233"]),
    runge_kutta("rk4-stage-u", *RK4),
)}


def stage_inputs(problem: Problem, offsets) -> np.ndarray:
    """u(t_k + offsets T) for k = 0..M-1, shape (M, len(offsets), r); a stage at the end of
    the step samples just before t_(k+1), as the reference does."""
    T, M = problem.T, problem.M
    k = np.arange(M)[:, None]
    t = np.minimum((k + np.asarray(offsets)[None, :]) * T, np.nextafter((k + 1) * T, -np.inf))
    return problem.sample_control(t.reshape(-1)).reshape(M, len(offsets), problem.r)


def trajectory(problem: Problem, method: RealTimeMethod) -> np.ndarray | None:
    """x(kT) for k = 0..M by ``method``, shape (M+1, n); None if the run leaves the bounds."""
    g = grid(problem)
    f, T = g.kernels.rhs, problem.T
    U = stage_inputs(problem, method.offsets)
    x = g.x0.copy()
    F = [np.asarray(f(x, g.U[0]), dtype=float)] * method.memory
    X = [x]
    with np.errstate(all="ignore"):
        for k in range(problem.M):
            x = np.asarray(method.step(f, x, F, T, U[k]), dtype=float)
            if not inside(x, g.lo, g.hi):
                return None
            X.append(x)
            if k + 1 < problem.M:  # xdot(M) would serve no step
                F = [np.asarray(f(x, g.U[k + 1]), dtype=float)] + F[:-1]
    return np.array(X)


def realtime_J(problem: Problem, name: str) -> np.ndarray:
    """J (n,) of the named method on ``problem``; +inf everywhere if the run aborts."""
    X = trajectory(problem, METHODS[name])
    if X is None:
        return np.full(problem.n, np.inf)
    return np.sqrt(np.mean((X[1:] - grid(problem).ref[1:]) ** 2, axis=0))
