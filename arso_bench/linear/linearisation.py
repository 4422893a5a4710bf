"""A problem's run linearised along its reference: exact Jacobians of rhs and the operator's
transition matrix on state plus derivative history.

Perturbing the discrete run x(k+1) = x(k) + T sum_j lambda_j xdot(k-j) about the reference,
with A_k = d rhs/dx at (x*(kT), u(kT)), gives on z(k) = (dx(k), dxdot(k-1), ..., dxdot(k-N+1))

    dx(k+1)   = (I + T lambda_0 A_k) dx(k) + T sum_{j>=1} lambda_j dxdot(k-j)
    dxdot(k)  = A_k dx(k),

a block-companion matrix Phi_k of size nN. Frozen at one k, det(z I - Phi_k) is the product
over the eigenvalues mu of A_k of z^N - z^(N-1) - mu T sum_j lambda_j z^(N-1-j), so its
eigenvalues are the test equation's roots at q = mu T (see :mod:`.stability`).

The Jacobians are CasADi's exact derivatives of the same rhs the kernels compile, evaluated
at the reference samples k = 0..M-1 (the samples a step starts from).

References
----------
Andersson, Gillis, Horn, Rawlings, Diehl, "CasADi: a software framework for nonlinear
optimization and optimal control", Math. Prog. Comp. 11 (2019).
Hairer, Norsett, Wanner, Solving Ordinary Differential Equations I, sec. III.4.
"""
from __future__ import annotations

import numpy as np

from ..engine.simulation import grid
from ..engine.validate import require_symbolic
from ..problem import Problem


def jacobians(problem: Problem) -> np.ndarray:
    """A_k = d rhs/dx at the reference samples, shape (M, n, n) (read-only, cached)."""
    import casadi as ca

    from ..engine.symbolic import rhs_expression

    cache = problem._cache
    if cache.jacobians is None:
        require_symbolic(problem, "the linearisation (stability, the stability screen)")
        g, n, M = grid(problem), problem.n, problem.M
        x, u = ca.SX.sym("x", n), ca.SX.sym("u", problem.r)
        xdot = rhs_expression(problem, x, u)
        A = ca.Function("A", [x, u], [ca.jacobian(xdot, x)]).map(M)
        # map stacks the M results side by side: column block k is A_k.
        out = np.asarray(A(g.ref[:-1].T, g.U.T), dtype=float).reshape(n, M, n)
        cache.jacobians = np.ascontiguousarray(out.transpose(1, 0, 2))
        cache.jacobians.flags.writeable = False
    return cache.jacobians


def eigenvalues(problem: Problem) -> np.ndarray:
    """Eigenvalues mu of A_k along the run, shape (M, n), complex, 1/s (cached)."""
    cache = problem._cache
    if cache.eigenvalues is None:
        cache.eigenvalues = np.linalg.eigvals(jacobians(problem))
        cache.eigenvalues.flags.writeable = False
    return cache.eigenvalues


def transition_matrix(A: np.ndarray, lambdas, T: float) -> np.ndarray:
    """Phi_k on (dx(k), dxdot(k-1), ..., dxdot(k-N+1)).

    Parameters
    ----------
    A : array (..., n, n)
        Jacobians.
    lambdas : array (N,)
    T : float

    Returns
    -------
    array (..., nN, nN)
    """
    lam = np.asarray(lambdas, dtype=float)
    N, n = lam.size, A.shape[-1]
    I = np.eye(n)
    Phi = np.zeros(A.shape[:-2] + (n * N, n * N))
    # Coefficients near the largest float overflow T lambda A to inf: the eigenvalues then
    # read +inf (stability._eigvals), an unstable operator, with no numpy warning on the way.
    with np.errstate(over="ignore", invalid="ignore"):
        Phi[..., :n, :n] = I + T * lam[0] * A
    for j in range(1, N):
        Phi[..., :n, j * n:(j + 1) * n] = T * lam[j] * I
    if N > 1:
        Phi[..., n:2 * n, :n] = A
        for j in range(2, N):
            Phi[..., j * n:(j + 1) * n, (j - 1) * n:j * n] = I
    return Phi
