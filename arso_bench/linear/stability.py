"""Linear stability of a lambda-operator: on the test equation, and along a problem's run.

On x' = mu x with q = mu T the operator x(k+1) = x(k) + T sum_j lambda_j xdot(k-j) is the
linear recurrence with characteristic polynomial

    p(z; q) = rho(z) - q sigma(z),   rho(z) = z^N - z^(N-1),   sigma(z) = sum_j lambda_j z^(N-1-j),

and its absolute stability region is the set of q where every root has |z| <= 1. The
boundary locus q(theta) = rho(e^(i theta)) / sigma(e^(i theta)) traces where a root crosses
the unit circle.

Along a problem's run the same polynomial, at q = mu T for each eigenvalue mu of the exact
Jacobian A_k (:mod:`.linearisation`), gives the frozen-time linearisation's roots. The
physics itself grows a mode by |exp(q)| per step, and a mode with Re(mu) > 0 (aircraft12's
spiral) is no fault of the operator. Ours, therefore:

- margin(q) = max_root |z| / max(1, |exp(q)|) - 1, the operator's growth per step beyond
  what the continuous linearisation allows (beyond 1 for a mode that physics does not grow);
  negative is stable with room to spare.
- On a mode that the physics grows (|exp(q)| > 1, a limit cycle's locally growing phase) the
  principal root, the one nearest exp(q), tracks that growth with the operator's local
  error: its excess |z_1| / |exp(q)| - 1 is reported apart, as ``tracking``, and counts as
  operator-added growth only beyond the physics' own rate, log|z_1| > 2 log|exp(q)| (ours).
  The parasitic roots, and the principal root on a mode that does not grow, are judged by
  ``margin`` as above: that is growth the operator adds (:func:`split_margin`).
- The run's margin is the worst over every eigenvalue at every sample k = 0..M-1, leaving
  out mu T = 0 (|mu T| <= NEUTRAL): there p(1; 0) = 0 for every operator, so a pure
  integrator (range, altitude) has margin 0 whatever the lambdas and says nothing of them.
- The verdict is "unstable" iff that margin exceeds tol = 1.01^(1/M) - 1, the per-step excess
  that, held over the whole run, amplifies a perturbation by 1 %. The tolerance absorbs
  rounding and the slight over-growth of a not quite consistent operator
  (sum_j lambda_j != 1) on a slowly growing mode; the classical operators that are unstable
  on the built-in problems at T = 0.5 s exceed it by two orders of magnitude or more
  (delayed Tustin on aircraft6: 0.079 against 1.7e-4).

References
----------
Hairer, Wanner, Solving Ordinary Differential Equations II, sec. V.1 (root locus, stability
regions of Adams methods).
Beale and Cook, J. Aircraft 15 (1978), Sec. III ("stability considerations may place
constraints on the parameter").
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..operators import as_lambdas
from ..problem import Problem
from .linearisation import eigenvalues, jacobians, transition_matrix

# Growth over the whole run that the verdict forgives (ours, see the module docstring).
RUN_GROWTH_TOLERANCE = 0.01
# |mu T| at or below which a mode counts as a pure integrator, left out of the worst.
NEUTRAL = 1e-12


def characteristic_polynomial(lambdas, q) -> np.ndarray:
    """Coefficients of p(z; q), highest power first, shape q.shape + (N+1,), complex."""
    lam = as_lambdas(lambdas)
    q = np.asarray(q, dtype=complex)[..., None]
    c = np.zeros(q.shape[:-1] + (lam.size + 1,), dtype=complex)
    c[..., 0] = 1.0
    c[..., 1] = -1.0
    with np.errstate(over="ignore", invalid="ignore"):  # overflowed: roots read +inf
        c[..., 1:] -= q * lam
    return c


def roots(lambdas, q) -> np.ndarray:
    """Roots of p(z; q), shape q.shape + (N,), as eigenvalues of the companion matrices."""
    c = characteristic_polynomial(lambdas, q)
    N = c.shape[-1] - 1
    C = np.zeros(c.shape[:-1] + (N, N), dtype=complex)
    C[..., 0, :] = -c[..., 1:]
    C[..., np.arange(1, N), np.arange(N - 1)] = 1.0
    return _eigvals(C)


def _eigvals(M: np.ndarray) -> np.ndarray:
    """Eigenvalues of the matrices M (..., n, n); +inf for a matrix with a non-finite entry,
    which LAPACK refuses: coefficients so large that T lambda mu overflows give roots beyond
    any bound, an unstable operator, not an error."""
    finite = np.isfinite(M).all(axis=(-2, -1))
    if finite.all():
        return np.linalg.eigvals(M)
    out = np.full(M.shape[:-1], np.inf, dtype=complex)
    out[finite] = np.linalg.eigvals(M[finite])
    return out


def root_modulus(lambdas, q) -> np.ndarray:
    """max |z| over the roots of p(z; q), shape q.shape."""
    return np.abs(roots(lambdas, q)).max(axis=-1)


def margin(lambdas, q) -> np.ndarray:
    """max |z| / max(1, |exp(q)|) - 1: growth per step beyond the physics', shape q.shape."""
    q = np.asarray(q, dtype=complex)
    return root_modulus(lambdas, q) / np.maximum(1.0, np.exp(q.real)) - 1.0


def split_margin(lambdas, q) -> tuple[np.ndarray, np.ndarray]:
    """(added, tracking), each shape q.shape: the growth per step the operator adds beyond the
    continuous system's, and the principal root's excess over a growing mode's |exp(q)|.

    ``added`` is :func:`margin` over the parasitic roots everywhere and over the principal
    root where |exp(q)| <= 1 or where it more than doubles the mode's growth rate;
    ``tracking`` is |z_1| / |exp(q)| - 1 on the growing modes (0 elsewhere).
    """
    q = np.asarray(q, dtype=complex)
    z = np.abs(roots(lambdas, q))
    e = np.exp(q)
    g = np.abs(e)
    i1 = np.argmin(np.abs(roots(lambdas, q) - e[..., None]), axis=-1)[..., None]
    z1 = np.take_along_axis(z, i1, axis=-1)[..., 0]
    others = np.where(np.arange(z.shape[-1]) == i1, 0.0, z).max(axis=-1, initial=0.0)
    growing = g > 1.0
    with np.errstate(divide="ignore"):
        runaway = np.log(np.maximum(z1, 1e-300)) > 2.0 * np.log(np.maximum(g, 1e-300))
    counted = np.where(growing & ~runaway, others, np.maximum(z1, others))
    added = counted / np.maximum(1.0, g) - 1.0
    tracking = np.where(growing, z1 / g - 1.0, 0.0)
    return added, tracking


def boundary_locus(lambdas, n_points: int = 1441) -> np.ndarray:
    """q(theta) = rho(e^(i theta)) / sigma(e^(i theta)), theta in [0, 2 pi], shape (n_points,).

    Where sigma vanishes on the unit circle the locus runs off to infinity; those points are
    NaN so that a plotted line breaks there.
    """
    lam = as_lambdas(lambdas)
    N = lam.size
    z = np.exp(1j * np.linspace(0.0, 2.0 * np.pi, n_points))
    sigma = sum(l * z ** (N - 1 - j) for j, l in enumerate(lam))
    with np.errstate(divide="ignore", invalid="ignore"):
        q = (z ** N - z ** (N - 1)) / sigma
    return np.where(np.abs(sigma) > 1e-12, q, np.nan)


def real_axis_limit(lambdas, q_min: float = -1e3, xtol: float = 1e-12) -> float:
    """Left end q* of the stable interval [q*, 0) on the negative real axis.

    The root condition max |z| <= 1 is scanned on a geometric grid from -1e-6 down to q_min
    and the first change to unstable is refined by bisection to ``xtol``. Returns 0 when the
    operator is unstable right left of 0, -inf when no instability is found above q_min.

    Examples
    --------
    Adams-Bashforth 1 to 4 give -2, -1, -6/11 and -3/10.
    """
    lam = as_lambdas(lambdas)
    stable = lambda q: root_modulus(lam, q) <= 1.0 + 1e-13
    grid_q = -np.geomspace(1e-6, -q_min, 4000)
    ok = stable(grid_q)
    if ok.all():
        return -np.inf
    i = int(np.argmin(ok))
    if i == 0:
        return 0.0
    hi, lo = grid_q[i - 1], grid_q[i]
    while hi - lo > xtol:
        mid = 0.5 * (hi + lo)
        hi, lo = (mid, lo) if stable(mid) else (hi, mid)
    return float(hi)


@dataclass(frozen=True)
class RunStability:
    """The linearised stability of one operator along a problem's run.

    Attributes
    ----------
    lambdas : tuple of float
    T : float
    t : array (M,)
        Sample times kT of the linearisations, s.
    q : array (M, n)
        mu T for the eigenvalues mu of A_k.
    margin : array (M, n)
        Growth per step the operator adds, per eigenvalue (:func:`split_margin`).
    tracking : array (M, n)
        On the modes the physics grows, the principal root's excess over |exp(mu T)|.
    spectral_radius : array (M,)
        Spectral radius of the transition matrix Phi_k on state plus derivative history.
    physical_growth : array (M,)
        max over the eigenvalues of |exp(mu T)|, the continuous linearisation's growth per step.
    tol : float
        The verdict's tolerance on the margin.
    """

    lambdas: tuple[float, ...]
    T: float
    t: np.ndarray
    q: np.ndarray
    margin: np.ndarray
    tracking: np.ndarray
    spectral_radius: np.ndarray
    physical_growth: np.ndarray
    tol: float

    @property
    def worst(self) -> tuple[int, int]:
        """(k, i): the sample and eigenvalue of the largest margin, mu = 0 left out."""
        m = np.where(np.abs(self.q) > NEUTRAL, self.margin, -np.inf)
        if not np.isfinite(m).any():
            m = self.margin
        k, i = np.unravel_index(np.argmax(m), m.shape)
        return int(k), int(i)

    @property
    def worst_margin(self) -> float:
        return float(self.margin[self.worst])

    @property
    def stable(self) -> bool:
        return self.worst_margin <= self.tol


def run_tolerance(M: int) -> float:
    """Per-step excess that amplifies by RUN_GROWTH_TOLERANCE over M steps."""
    return float((1.0 + RUN_GROWTH_TOLERANCE) ** (1.0 / M) - 1.0)


def run_stability(problem: Problem, lambdas) -> RunStability:
    """Linearised stability of ``lambdas`` at the problem's T, along its reference.

    Parameters
    ----------
    problem : Problem
    lambdas : array_like (N,)

    Returns
    -------
    RunStability
    """
    lam = as_lambdas(lambdas)
    if lam.ndim != 1:
        raise ValueError("run_stability takes one operator, lambdas of shape (N,)")
    T = problem.T
    q = eigenvalues(problem) * T
    Phi = transition_matrix(jacobians(problem), lam, T)
    added, tracking = split_margin(lam, q)
    return RunStability(
        lambdas=tuple(map(float, lam)), T=T, t=np.arange(problem.M) * T, q=q,
        margin=added, tracking=tracking,
        spectral_radius=np.abs(_eigvals(Phi)).max(axis=-1),
        physical_growth=np.exp(q.real).max(axis=-1),
        tol=run_tolerance(problem.M))
