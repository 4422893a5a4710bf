"""Operator families: the search space of an optimizer as a linear map theta -> lambdas.

An optimizer searches theta (dim values); the simulation sees

    lambdas = c + A theta,        c (N,), A (N, dim),

so that every point it can propose meets the family's conditions exactly (to rounding).

- ``free``: c = 0, A = I, dim = N. The paper's search over the raw coefficients.
- ``order:P`` (1 <= P <= N): the first P order conditions of the explicit linear multistep
  method x(k+1) = x(k) + T sum_j lambda_j xdot(k-j) hold,

      sum_j lambda_j (-j)^r = 1 / (r + 1),      r = 0, ..., P - 1,

  (exactness on x = t^(r+1)); dim = N - P. ``order:N`` is Adams-Bashforth N, nothing to
  search.
- ``consistent``: ``order:1``, sum(lambdas) = 1. An inconsistent operator makes the error
  grow with t, which is why the score's Hessian at the aircraft6 optimum has condition 3.6e8.

The map (ours; the conditions leave the basis open): theta is the tail of the coefficients,
theta = (lambda_P, ..., lambda_{N-1}), and the head is solved exactly in rationals,

    lambda_head = V_h^{-1} (b - V_t theta),   V = [(-j)^r]_{r < P, j < N} = [V_h | V_t],

so c = (AB-P, 0, ..., 0) and A = [-V_h^{-1} V_t ; I]. theta = 0 is Adams-Bashforth P
embedded, the family's default start; the default box is [-5, 5]^dim on the tail, the
paper's box on the coefficients that remain free (ours).

References
----------
Hairer, Norsett, Wanner, Solving Ordinary Differential Equations I, sec. III.2 (order
conditions of multistep methods).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np


def solve_rational(A: list[list[Fraction]],
                   B: list[list[Fraction]]) -> list[list[Fraction]]:
    """A^{-1} B exactly (A square, nonsingular), by Gauss-Jordan on rationals."""
    n = len(A)
    A = [row[:] for row in A]
    B = [row[:] for row in B]
    for col in range(n):
        pivot = next(i for i in range(col, n) if A[i][col] != 0)
        A[col], A[pivot] = A[pivot], A[col]
        B[col], B[pivot] = B[pivot], B[col]
        for i in range(n):
            if i != col and A[i][col] != 0:
                f = A[i][col] / A[col][col]
                A[i] = [a - f * p for a, p in zip(A[i], A[col])]
                B[i] = [a - f * p for a, p in zip(B[i], B[col])]
    return [[v / A[i][i] for v in B[i]] for i in range(n)]


def order_conditions(P: int, N: int) -> tuple[np.ndarray, np.ndarray]:
    """V (P, N) and b (P,) of the first P order conditions V lambdas = b."""
    V = np.array([[float(Fraction(-j) ** r) for j in range(N)] for r in range(P)]).reshape(P, N)
    b = np.array([1.0 / (r + 1) for r in range(P)])
    return V, b


# Ours: a condition is met when its residual is within rounding of the sum that forms it,
# 1e-12 of (1 + sum_j |lambda_j (-j)^r|): a point the family's map produced always is, a
# coefficient typed to six digits is not.
ORDER_RTOL = 1e-12
ORDER_RULE = ("residual_r = sum_j lambda_j (-j)^r - 1/(r+1), r = 0..N-1; condition r met iff "
              "|residual_r| <= 1e-12 (1 + sum_j |lambda_j (-j)^r|); order = the largest P "
              "with conditions 0..P-1 met")


@dataclass(frozen=True, eq=False)
class OrderMet:
    """The order conditions r = 0, ..., N - 1 of N lambdas, met or not.

    Attributes
    ----------
    residuals : ndarray (N,)
        sum_j lambda_j (-j)^r - 1 / (r + 1).
    tolerances : ndarray (N,)
        ORDER_RTOL (1 + sum_j |lambda_j (-j)^r|): condition r is met iff
        |residual_r| <= tolerance_r.
    """

    residuals: np.ndarray
    tolerances: np.ndarray

    @property
    def order(self) -> int:
        """The largest P with conditions 0, ..., P - 1 all met (0 if r = 0 fails)."""
        # A residual that overflowed is no condition met, whatever its tolerance.
        met = np.isfinite(self.residuals) & (np.abs(self.residuals) <= self.tolerances)
        return int(met.size if met.all() else np.argmin(met))

    def as_dict(self) -> dict:
        """JSON-ready: the order, the residuals and tolerances by r, and the rule."""
        return {"order": self.order, "residuals": self.residuals.tolist(),
                "tolerances": self.tolerances.tolist(), "rule": ORDER_RULE}

    def line(self) -> str:
        """One line of text: the order and the residuals it comes from."""
        shown = ", ".join(f"{v:.3g}" for v in self.residuals)
        return (f"order {self.order}: residuals of sum_j lambda_j (-j)^r = 1/(r+1) for "
                f"r = 0..{self.residuals.size - 1}: {shown} (met within {ORDER_RTOL:g} of "
                "the size of the terms)")


def consistency(lambdas) -> float:
    """sum(lambda) - 1 (0 for a consistent operator): the sum exactly rounded, and +-inf
    where it exceeds the largest float, which ``math.fsum`` raises on."""
    lam = [float(v) for v in lambdas]
    try:
        return math.fsum(lam) - 1.0
    except OverflowError:
        exact = sum(map(Fraction, lam)) - 1
        try:
            return float(exact)
        except OverflowError:
            return math.inf if exact > 0 else -math.inf


def order_met(lambdas) -> OrderMet:
    """The order conditions that ``lambdas`` (N,) meet, see :class:`OrderMet`."""
    lam = np.asarray(lambdas, dtype=float).reshape(-1)
    V, b = order_conditions(lam.size, lam.size)
    with np.errstate(over="ignore", invalid="ignore"):  # an inf residual meets nothing
        return OrderMet(V @ lam - b, ORDER_RTOL * (1.0 + np.abs(V) @ np.abs(lam)))


@dataclass(frozen=True, eq=False)
class Family:
    """lambdas = c + A theta; see the module docstring.

    Attributes
    ----------
    name : str
        ``free``, ``consistent`` or ``order:P``.
    N : int
        Number of lambdas.
    P : int
        Order conditions met exactly (0 for ``free``).
    c : ndarray (N,)
    A : ndarray (N, dim)
    """

    name: str
    N: int
    P: int
    c: np.ndarray
    A: np.ndarray

    @property
    def dim(self) -> int:
        """Number of parameters searched."""
        return self.N - self.P

    def lambdas(self, theta) -> np.ndarray:
        """c + A theta for theta (dim,) -> (N,), or (B, dim) -> (B, N)."""
        theta = np.asarray(theta, dtype=float)
        if self.P == 0:  # the identity, kept exact and off the hot path's cost
            return theta
        return self.c + theta @ self.A.T

    def default_start(self) -> np.ndarray:
        """The start of a search that is given none, in lambdas: the family's
        Adams-Bashforth P, or forward difference embedded for the free family."""
        return self.c.copy() if self.P else np.eye(1, self.N).ravel()

    def residuals(self, lambdas) -> np.ndarray:
        """V lambdas - b of the family's P conditions, shape (P,) or (B, P)."""
        V, b = order_conditions(self.P, self.N)
        return np.asarray(lambdas, dtype=float) @ V.T - b

    def contains(self, lambdas) -> bool:
        """True iff ``lambdas`` (N,) meet the family's P conditions (:func:`order_met`)."""
        lam = np.asarray(lambdas, dtype=float).reshape(-1)
        return lam.size == self.N and order_met(lam).order >= self.P

    def theta(self, lambdas) -> np.ndarray:
        """The theta of lambdas (N,) in the family, or a ValueError saying which condition
        fails (a point outside is not silently projected)."""
        lam = np.asarray(lambdas, dtype=float).reshape(-1)
        if lam.size != self.N:
            raise ValueError(f"expected {self.N} lambdas, got {lam.size}")
        met = order_met(lam)
        if met.order < self.P:
            shown = ", ".join(f"{v:g}" for v in lam)
            raise ValueError(f"lambdas ({shown}) are not in family {self.name}: order "
                             f"condition r = {met.order} fails")
        return lam[self.P:].copy()

    def gradient(self, g) -> np.ndarray:
        """A^T g: the gradient in theta of a function whose gradient in lambdas is g."""
        return self.A.T @ np.asarray(g, dtype=float).reshape(self.N)

    def hessian(self, H) -> np.ndarray:
        """A^T H A: the Hessian in theta (the map is linear, so there is no other term)."""
        return self.A.T @ np.asarray(H, dtype=float).reshape(self.N, self.N) @ self.A


def order_family(P: int, N: int) -> Family:
    """The family meeting the first P order conditions exactly (see the module docstring)."""
    if not 0 <= P <= N:
        raise ValueError(f"order:{P} needs 0 <= P <= N = {N}")
    name = "free" if P == 0 else "consistent" if P == 1 else f"order:{P}"
    if P == 0:
        return Family(name, N, 0, np.zeros(N), np.eye(N))
    V = [[Fraction(-j) ** r for j in range(N)] for r in range(P)]
    Vh = [row[:P] for row in V]
    rhs = [[Fraction(1, r + 1)] + [-v for v in V[r][P:]] for r in range(P)]
    X = solve_rational(Vh, rhs)  # column 0: V_h^{-1} b; the rest: -V_h^{-1} V_t
    c = np.array([float(X[i][0]) for i in range(P)] + [0.0] * (N - P))
    head = np.array([[float(v) for v in X[i][1:]] for i in range(P)]).reshape(P, N - P)
    return Family(name, N, P, c, np.vstack([head, np.eye(N - P)]))


def conditions_of(spec: str) -> int:
    """P of ``free`` (0), ``consistent`` (1) or ``order:P``, or a ValueError in one line."""
    if spec in ("free", "consistent"):
        return int(spec == "consistent")
    head, colon, tail = spec.partition(":")
    if head != "order" or not colon or not tail.isdigit() or int(tail) < 1:
        raise ValueError(f"family must be free, consistent or order:P with P >= 1, got {spec!r}")
    return int(tail)


def get_family(spec: str, N: int) -> Family:
    """``free``, ``consistent`` or ``order:P`` for N lambdas, or a ValueError in one line."""
    if not isinstance(N, (int, np.integer)) or isinstance(N, bool) or N < 1:
        raise ValueError(f"N must be a positive integer, got {N!r}")
    P = conditions_of(spec)
    if P > N:
        raise ValueError(f"family {spec} needs N >= {P}, got N = {N}")
    return order_family(P, N)
