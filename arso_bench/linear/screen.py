"""The stability screen: reject a candidate predicted unstable before simulating it (a heuristic).

Per problem, once: the eigenvalues q = mu T of the exact Jacobians along the reference
(:mod:`.linearisation`), one of each conjugate pair (lambdas are real, so the roots at
conj(q) are the conjugates of those at q), thinned so that no two kept ones are closer than
THIN * max(1, |q|) (ours: 1e-3; on the built-in problems the screen and the full verdict
agree on every candidate we drew). Each kept q carries the radius

    R(q) = max(1, |exp(q)|) (1 + tol),   tol = run_tolerance(M),

and a candidate is rejected iff for some kept q the characteristic polynomial has a root
with |z| >= R(q): the verdict of :func:`.stability.run_stability`, on the thinned set, except
on a mode the physics grows, where the screen also rejects a principal root that outgrows
|exp(q)| by more than tol (stricter than the verdict, which reports that as tracking error).

A heuristic, not a proof: it is a frozen-time linear test. It linearises the model along the
reference, not along the candidate's own run, treats each frozen-time eigenvalue as if it
held for the whole run, and ignores the input and the nonlinearity. A candidate it rejects
may well run to the end with a good J, and one it passes may still abort. Measured (a
grid of step 0.005 and 200,000 uniform draws, seed 0): on aircraft12 it rejects forward
difference itself (the default start, J finite), and at N = 1 every lambda_0 in [0.40, 2],
among them the best one-parameter operator (0.75, score -0.20, against -0.06 for the best it
accepts, 0.395); on aircraft6 at N = 2, of the candidates in
[-5, 5]^2 that run to the end (9,225) it rejects 4,078, and it passes 2 that abort.
:meth:`arso_bench.Optimizer.objective` warns when it rejects the start, the objective
simulates every candidate it rejects (unseen by the method, uncharged) to count exactly how
many would have run and improved the best, a sweep prints those counts per (problem, N), and
``screen_unstable`` is off by default.

The test per q is the Schur-Cohn recursion on p(R w), compiled with numba: N reduction steps
of O(N) complex operations and no root finding, so that screening costs well under one
simulation.

References
----------
Henrici, Applied and Computational Complex Analysis I (1974), sec. 6.8 (the Schur-Cohn test).
Beale and Cook, J. Aircraft 15 (1978), Sec. III: "if a particular perturbation places a value
outside its limit for stability ... another random perturbation may be tried".
"""
from __future__ import annotations

import numpy as np

from ..engine import lazy_jit
from ..problem import Problem
from .linearisation import eigenvalues
from .stability import run_tolerance

THIN = 1e-3


@lazy_jit.njit(nogil=True)
def _unstable(lam, q, R) -> bool:
    """True iff for some k, p(z; q_k) has a root with |z| >= R_k (Schur-Cohn on p(R_k w))."""
    N = lam.size
    a = np.empty(N + 1, dtype=np.complex128)
    b = np.empty(N, dtype=np.complex128)
    for k in range(q.size):
        # a[i] multiplies w^i in p(R w) = sum_i c_i R^i w^i.
        scale = 1.0
        a[N - 1] = -(1.0 + q[k] * lam[0])
        for j in range(1, N):
            a[N - 1 - j] = -q[k] * lam[j]
        for i in range(N + 1):
            if i == N:
                a[N] = scale
            else:
                a[i] *= scale
            scale *= R[k]
        deg = N
        while deg > 0:
            if abs(a[0]) >= abs(a[deg]):
                return True
            lead = a[deg].conjugate()
            for i in range(deg):
                b[i] = lead * a[i + 1] - a[0] * a[deg - 1 - i].conjugate()
            # Normalising by the new leading coefficient (real, positive) keeps the scale.
            norm = b[deg - 1].real
            for i in range(deg):
                a[i] = b[i] / norm
            deg -= 1
    return False


@lazy_jit.njit(nogil=True)
def _unstable_batch(lams, q, R):
    out = np.empty(lams.shape[0], dtype=np.bool_)
    for b in range(lams.shape[0]):
        out[b] = _unstable(lams[b], q, R)
    return out


class StabilityScreen:
    """``screen(lambdas) -> True`` iff the candidate is predicted unstable on ``problem``.

    Parameters
    ----------
    problem : Problem

    Attributes
    ----------
    q : array (K,), complex
        The thinned eigenvalues mu T tested.
    R : array (K,)
        The radius each root must stay below.
    """

    def __init__(self, problem: Problem):
        q = (eigenvalues(problem) * problem.T).reshape(-1)
        q = np.where(q.imag < 0, q.conj(), q)
        kept: list[complex] = []
        # Largest |q| first: the fast modes are the ones an unstable candidate fails on, and
        # the test stops at the first failure.
        for v in q[np.argsort(-np.abs(q))]:
            if all(abs(v - w) > THIN * max(1.0, abs(v)) for w in kept):
                kept.append(complex(v))
        self.q = np.array(kept, dtype=np.complex128)
        self.R = np.maximum(1.0, np.exp(self.q.real)) * (1.0 + run_tolerance(problem.M))

    def __call__(self, lambdas) -> bool:
        return bool(_unstable(np.asarray(lambdas, dtype=float), self.q, self.R))

    def batch(self, lambdas) -> np.ndarray:
        """Rejections for B candidates (B, N), shape (B,) bool."""
        return _unstable_batch(np.ascontiguousarray(lambdas, dtype=float), self.q, self.R)


def stability_screen(problem: Problem) -> StabilityScreen:
    """The problem's screen, built once and cached on the problem."""
    cache = problem._cache
    if cache.stability_screen is None:
        cache.stability_screen = StabilityScreen(problem)
    return cache.stability_screen
