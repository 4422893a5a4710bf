"""Why a run aborted, and which operators would not: the explanation behind J = +inf.

For a lambda-operator whose run leaves the bounds, :func:`explain_abort` names the state, the
time and the value (the step that left is recomputed from the last samples in range, since
the kernels keep NaN from there on), and, where the rhs traces symbolically, the eigenvalue
mu of the Jacobian along the reference where the operator adds the most growth, with |z| of
the operator there against |exp(mu T)|. :func:`largest_stable_T` turns the same eigenvalues
into the largest period at which an operator adds no growth anywhere along the run.

Ours: the eigenvalues are those along the reference at the problem's own period, held fixed
while T varies (a linearisation's answer, not a simulation's).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..engine.validate import validate
from ..operators import OPERATORS
from ..problem import Problem
from ..linear.stability import run_tolerance, split_margin

# The named lambda-operators whose largest stable T is reported.
NAMED = ("fd", "delayed-tustin", "ab2", "ab3", "ab4")


@dataclass(frozen=True)
class Abort:
    """Where and why one run left its bounds.

    Attributes
    ----------
    t : float
        Time of the first sample out of bounds, s.
    state : str
    value : float
        Its value there (possibly non-finite).
    bound : (float, float)
    mu : complex or None
        Eigenvalue of the Jacobian along the reference where the operator adds the most
        growth per step, 1/s; None where the rhs does not trace.
    t_mu : float or None
        Its sample time, s.
    z : float or None
        max |z| of the operator's roots at mu T.
    physical : float or None
        |exp(mu T)|, the continuous system's growth per step there.
    largest_T : dict of str to float
        Largest stable T along the run per named operator, and for the operator explained
        ("this operator").
    why : str
        Why mu and largest_T are missing ("" when present).
    """

    t: float
    state: str
    value: float
    bound: tuple[float, float]
    mu: complex | None
    t_mu: float | None
    z: float | None
    physical: float | None
    largest_T: dict
    why: str

    def lines(self) -> list[str]:
        """The explanation, a few lines of plain text."""
        lo, hi = self.bound
        out = [f"{self.state} left its bounds [{lo:g}, {hi:g}] at t = {self.t:g} s "
               f"(value {self.value:.4g})"]
        if self.mu is None:
            out.append(f"no eigenvalue analysis: {self.why}")
            return out
        mu = self.mu
        out.append(f"dominant eigenvalue along the run: mu = {mu.real:.4g}{mu.imag:+.4g}j 1/s "
                   f"at t = {self.t_mu:g} s; the operator's |z| there is {self.z:.4g} "
                   f"against the continuous system's |exp(mu T)| = {self.physical:.4g}")
        out.append("largest stable T along the run: " + ", ".join(
            f"{name} {_fmt_T(T)}" for name, T in self.largest_T.items()))
        return out


def _fmt_T(T: float) -> str:
    if T == 0.0:
        return "none"
    return f"{T:.3g} s" if np.isfinite(T) else "any T"


def first_exit(problem: Problem, lambdas, X: np.ndarray) -> tuple[int, int, float] | None:
    """(k, i, value) of the first sample k whose state i leaves the bounds, or None.

    ``X`` is the kernels' trajectory, NaN from the abort on; the step into sample k is
    recomputed here, in the kernels' order of operations, from the rows before it.
    """
    bad = ~np.isfinite(X).all(axis=1)
    if not bad.any():
        return None
    k = int(np.argmax(bad))
    lam = np.asarray(lambdas, dtype=float)
    T = problem.T
    U = problem.sample_control(np.arange(k) * T)
    with np.errstate(all="ignore"):
        xdot = [np.array(problem.rhs(X[j], U[j]), dtype=float) for j in range(k)]
        x = X[k - 1].copy()
        acc = np.zeros(problem.n)
        for j, l in enumerate(lam):
            acc = acc + l * xdot[max(k - 1 - j, 0)]
        x = x + T * acc
    lo, hi = problem.limits
    out = ~(np.isfinite(x) & (x >= lo) & (x <= hi))  # inf <= +inf: finite first
    i = int(np.argmax(out)) if out.any() else 0
    return k, i, float(x[i])


def largest_stable_T(lambdas, mu: np.ndarray, tol: float, T_hi: float) -> float:
    """The largest T <= T_hi (searched down to T_hi / 1e6) at which ``lambdas`` adds no more
    than tol growth per step at any mu T; 0.0 if none, inf if stable at T_hi.

    The first unstable T on a geometric grid from the bottom is refined by bisection.
    """
    mu = mu[np.abs(mu) > 0]
    if mu.size == 0:
        return float("inf")

    def stable(T):
        return bool((split_margin(lambdas, mu * T)[0] <= tol).all())

    if stable(T_hi):
        return float("inf")
    grid = np.geomspace(T_hi * 1e-6, T_hi, 61)
    ok = [stable(T) for T in grid]
    if not ok[0]:
        return 0.0
    i = ok.index(False)
    lo, hi = grid[i - 1], grid[i]
    for _ in range(40):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return float(lo)


def explain_abort(problem: Problem, lambdas, X: np.ndarray) -> Abort | None:
    """Why the run X of ``lambdas`` on ``problem`` aborted; None if it did not."""
    exit_ = first_exit(problem, lambdas, X)
    if exit_ is None:
        return None
    k, i, value = exit_
    bound = tuple(float(b) for b in problem.limits[:, i])
    v = validate(problem)
    if not v.symbolic:
        return Abort(k * problem.T, problem.state_names[i], value, bound, None, None, None,
                     None, {}, v.reason)
    from ..linear.linearisation import eigenvalues
    from ..linear.stability import root_modulus, run_stability

    r = run_stability(problem, lambdas)
    kw, iw = r.worst
    q = complex(r.q[kw, iw])
    mu = eigenvalues(problem)
    # The unique eigenvalues, to 1e-9 relative, are enough for the search.
    scale = max(1.0, float(np.abs(mu).max()))
    mu = np.unique(np.round(mu.ravel() / scale, 9)) * scale
    tol = run_tolerance(problem.M)
    T_hi = 10.0 * problem.T
    named = {name: largest_stable_T(OPERATORS[name].lambdas, mu, tol, T_hi) for name in NAMED}
    named["this operator"] = largest_stable_T(np.asarray(lambdas, dtype=float), mu, tol, T_hi)
    return Abort(k * problem.T, problem.state_names[i], value, bound, q / problem.T,
                 float(r.t[kw]), float(root_modulus(lambdas, q)), float(abs(np.exp(q))),
                 named, "")
