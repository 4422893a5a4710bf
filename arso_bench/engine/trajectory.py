"""A discrete run under any input history and horizon, beside its RK4 reference.

:func:`arso_bench.engine.simulation.simulate` runs the problem's own input over its own
horizon. :func:`run` runs any: the problem's control function over another horizon, or given
input samples u(kT). Samples have no values between the grid points, so the reference holds
each u(kT) over [kT, (k+1)T) (ours: a sampled input is all there is to integrate). The same
compiled kernels run it, so it matches ``simulate`` bit for bit on the problem's own input.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..operators import as_lambdas
from ..problem import Problem, ProblemError
from .simulation import grid
from .validate import check_compiled


@dataclass(frozen=True)
class Trajectory:
    """One discrete run and its reference.

    Attributes
    ----------
    t : array (M+1,)
        Sample times kT, s.
    U : array (M, r)
        Input at kT, k = 0..M-1.
    x : array (M+1, n)
        The operator's run; NaN from an abort onwards.
    ref : array (M+1, n)
        RK4 at T / ref_substeps under the same input.
    """

    problem: Problem
    lambdas: tuple[float, ...]
    t: np.ndarray
    U: np.ndarray
    x: np.ndarray
    ref: np.ndarray

    @property
    def aborted_at(self) -> float | None:
        """Time of the first sample outside the bounds or non-finite, or None."""
        bad = ~np.isfinite(self.x).all(axis=1)
        return float(self.t[np.argmax(bad)]) if bad.any() else None

    @property
    def J(self) -> np.ndarray:
        """J (n,) over the whole run, +inf if it aborted (the performance index's rule)."""
        if self.aborted_at is not None:
            return np.full(self.x.shape[1], np.inf)
        return np.sqrt(np.mean((self.x[1:] - self.ref[1:]) ** 2, axis=0))


def with_input(problem: Problem, horizon: float | None = None, U=None) -> Problem:
    """``problem`` over ``horizon`` (default: the problem's, or len(U) T), driven by its own
    control or by the samples U (M, r) held over each period."""
    T = problem.T
    if U is not None:
        U = np.array(U, dtype=float)
        if U.ndim == 0 or len(U) < 1 or not np.isfinite(U).all():
            raise ProblemError(f"{problem.name}: the input must be finite, one row or more")
        U = U.reshape(len(U), -1)
        if U.shape[1] != problem.r:
            raise ProblemError(f"{problem.name}: the input has {U.shape[1]} columns for "
                               f"{problem.r} inputs ({', '.join(problem.inputs)})")
        if horizon is None:
            horizon = len(U) * T
        if round(horizon / T) > len(U):
            raise ProblemError(f"{problem.name}: {len(U)} input samples cover "
                               f"{len(U) * T:g} s, less than the horizon {horizon:g} s")
        samples = U

        def control(t):
            return samples[min(_period(t, T), len(samples) - 1)]
    else:
        control = problem.control
    if horizon is None and U is None:
        return problem
    return dataclasses.replace(problem, control=control, horizon=float(horizon))


def _period(t: float, T: float) -> int:
    """The k with t in [kT, (k+1)T): a t within rounding of a grid point kT counts as kT,
    except the float just below it, which the reference uses to mean "just before the
    jump" (:mod:`.reference`)."""
    j = round(t / T)
    if abs(t - j * T) <= 1e-9 * T:
        return j - 1 if t == np.nextafter(j * T, -np.inf) else j
    return math.floor(t / T)


def run(problem: Problem, lambdas, U=None, horizon: float | None = None) -> Trajectory:
    """The run of ``lambdas`` under U (default the problem's control) over ``horizon``."""
    lam = as_lambdas(lambdas)
    if lam.ndim != 1:
        raise ValueError("run takes one candidate, lambdas of shape (N,)")
    check_compiled(problem)
    p = with_input(problem, horizon, U)
    g = grid(p)
    x = g.kernels.trajectory(lam, g.x0, g.U, p.T, g.lo, g.hi)
    return Trajectory(p, tuple(map(float, lam)), np.arange(p.M + 1) * p.T, g.U, x, g.ref)
