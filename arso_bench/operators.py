"""Named integration operators, as coefficient data.

Convention, stated once for the whole project: ``lambdas[0]`` multiplies the newest
derivative,

    x(k+1) = x(k) + T * sum_{j=0}^{N-1} lambdas[j] * xdot(k-j).

The paper's Eq. (4) prints the indices the other way round, but its tables use lambda_0 for
the newest derivative (its ARSO-2, (1.50358, -0.503), lies next to Adams-Bashforth 2).
Derivatives before k = 0 are taken equal to xdot(0).

Operators of another form (Milne-Reynolds PECE, RK4) are steppers with their own cost, listed
here by name so that one table can show them all.

References
----------
Beale, G. O. and Cook, G., "Optimal Digital Simulation of Aircraft via Random Search
Techniques", J. Aircraft 15 (1978), Eq. (4) and Table 1b.
Hairer, Norsett, Wanner, Solving Ordinary Differential Equations I, sec. III.1 (Adams).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .family import solve_rational


@dataclass(frozen=True)
class Operator:
    """A named way to advance the simulation.

    Attributes
    ----------
    name : str
        Stable kebab-case name.
    lambdas : tuple of float or None
        Coefficients for a lambda-operator; None for a stepper of its own form.
    evals_per_step : int
        Derivative evaluations per sample period.
    T : float or None
        The period it is run at when it cannot run at the problem's (None: the problem's).
    description : str
    """

    name: str
    lambdas: tuple[float, ...] | None
    evals_per_step: int = 1
    T: float | None = None
    description: str = ""


def adams_bashforth(k: int) -> tuple[float, ...]:
    """Adams-Bashforth k-step coefficients, newest first, from the order conditions.

    They are the unique lambdas with sum_j lambda_j (-j)^r = 1/(r+1) for r = 0..k-1, solved
    exactly in rationals so that AB-6 carries no rounding from a Vandermonde solve.
    """
    A = [[Fraction(-j) ** r for j in range(k)] for r in range(k)]
    b = [[Fraction(1, r + 1)] for r in range(k)]
    return tuple(float(row[0]) for row in solve_rational(A, b))


# The real-time classics of engine/realtime.py: name, derivative evaluations per step, what.
REAL_TIME = (
    ("rtrk-2", 2, "real-time RK2: Euler half step, midpoint derivative at u(t+T/2)"),
    ("rtrk-3", 3, "real-time RK3: stages at T/3, 2T/3 (Heun's third order)"),
    ("rtrk-4", 4, "real-time RK4 (ours): stages at T/4, T/2, 3T/4; order 4 on linear systems"),
    ("rtpc-2", 2, "real-time predictor-corrector: AB2 to k+1/2, midpoint corrector"),
    ("rtam-4", 2, "Howe's real-time Adams-Moulton 4: cubic predictor to k+1/2, corrector"),
    ("rtpc-233", 3, "Howe's P-2/PC-3/C-3 predictor-corrector: stages at T/3, 2T/3"),
    ("rk4-stage-u", 4, "classical RK4, input at stage times t, t+T/2, t+T (not real-time)"))
REAL_TIME_NAMES = tuple(name for name, _, _ in REAL_TIME)

OPERATORS: dict[str, Operator] = {
    "fd": Operator("fd", (1.0,), description="forward difference (explicit Euler)"),
    "delayed-tustin": Operator("delayed-tustin", (0.5, 0.5),
                               description="Tustin's trapezoid delayed one sample (paper Sec. II)"),
    **{f"ab{k}": Operator(f"ab{k}", adams_bashforth(k), description=f"Adams-Bashforth {k}")
       for k in range(1, 7)},
    "milne-reynolds": Operator("milne-reynolds", None, 2,
                               description="Milne predictor, Simpson corrector, Newton 3/8 "
                                           "every 2nd step, PECE (Milne & Reynolds 1960)"),
    "rk4": Operator("rk4", None, 4, description="classical Runge-Kutta 4 at the sample period, "
                                                 "input held at u(kT) over the step"),
    # The real-time classics, engine/realtime.py (their coefficients are documented there).
    **{name: Operator(name, None, evals, description=text) for name, evals, text in REAL_TIME},
}


def get_operator(spec: str) -> Operator:
    """An operator by name, or a ValueError listing the names."""
    try:
        return OPERATORS[spec]
    except KeyError:
        raise ValueError(f"unknown operator {spec!r}; known: {', '.join(OPERATORS)}") from None


def all_finite(a: np.ndarray) -> bool:
    """``np.isfinite(a).all()``; one candidate (1-D) through math, at about 1 us, where numpy's
    two calls cost 5 to 25 us here, up to half an evaluation of J."""
    return all(map(math.isfinite, a.tolist())) if a.ndim == 1 else bool(np.isfinite(a).all())


def non_finite_rows(a: np.ndarray) -> np.ndarray:
    """Which candidates of ``a`` (N,) or (B, N) hold a NaN or inf: a mask of shape (1,) or (B,)."""
    return ~np.isfinite(np.atleast_2d(a)).all(axis=1)


def as_lambdas(lambdas) -> np.ndarray:
    """Finite coefficients as float64 of shape (N,) or (B, N), N >= 1, or a ValueError (a NaN
    operator is no operator whose run diverged: its J would read as an aborted trial)."""
    lam = np.asarray(lambdas, dtype=float)
    if lam.ndim not in (1, 2) or lam.shape[-1] < 1:
        raise ValueError(f"lambdas must have shape (N,) or (B, N) with N >= 1, got {lam.shape}")
    if not all_finite(lam):
        first = np.atleast_2d(lam)[non_finite_rows(lam)][0]
        raise ValueError(f"lambdas must be finite, got {first.tolist()}")
    return lam
