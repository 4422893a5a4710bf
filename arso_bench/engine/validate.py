"""The load-time check of a problem's rhs: do its evaluation paths agree?

One ``rhs`` serves three paths (:mod:`arso_bench.problem`): plain Python on floats (the
reference), numba-compiled (every J), and CasADi symbols (exact gradients, the run's
linearisation). A model written with ``math.sin``, ``max(x, 0.0)`` or an ``if`` on a state
runs on floats and compiles, but on symbols it raises or, worse, folds to a constant
(``math.sin`` of a symbol is a float NaN), so that a gradient or a Jacobian would be silently
wrong. So when a problem loads, at POINTS samples along its reference:

1. the rhs is called once on numpy arrays of shape (POINTS,), the batched form of the
   contract, and must equal the pointwise values;
2. the rhs is traced on SX symbols; its values must equal the Python ones and its Jacobian
   the central differences of the Python rhs (JACOBIAN_RTOL).

A problem failing 1 or 2 still loads: the methods that need only values work, and
:func:`require_symbolic` refuses gradient methods and linearisation with the one line of
:attr:`Validation.reason`, which says what failed and how to write the rhs instead. The
point count, the tolerances and the central-difference steps are ours. What the check found
is kept in the cache directory (``values/validation-<digest>.json``, ours), keyed on the rhs
with everything it reads, the points and the Python values there, the check's own code and
constants, :mod:`.symbolic`'s source and the versions of Python, numpy and CasADi: a
problem is so checked once per machine, and CasADi is not imported to read the verdict.
An rhs that can never trace, as an FMU's (:mod:`arso_bench.fmu`), gives the advice that
ends the line as its attribute ``advice`` (ours).

:func:`check_compiled`, at the same points, requires the numba-compiled rhs to equal the
Python one (VALUE_RTOL), since every J comes from it; it runs before the first J of a run,
an ``evaluate``, an ``export`` or a ``simulate`` rather than at load, because compiling costs
seconds that a command which never evaluates J (``list``, ``stability``) should not pay.
Its verdict is kept with the kernels (:func:`.kernel_cache.remember`, ours), keyed on their
digest and on the check's: the points, the Python values there and this module's source.
An unchanged problem is so checked once per machine, without loading the compiled rhs,
and one whose rhs, parameters, input or period changed is checked again; a refusal is never
kept, and without a writable cache every process checks.
"""
from __future__ import annotations

import json
import re
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..problem import Problem, ProblemError
from .compiled import kernels
from .digest import Uncacheable, digest
from .memo import directory, enabled, write_atomically
from .simulation import grid

POINTS = 5
VALUE_RTOL = 1e-9
JACOBIAN_RTOL = 1e-5
ONE_SIDED_RTOL = 1e-3
FIX = ("write rhs with numpy/CasADi-compatible functions on the elements (np.sin, not "
       "math.sin; np.maximum, not max) and branch with np.where(cond, a, b) or casadi.if_else, "
       "not a Python if")
# The functions of the symbolic and batched checks: their code is part of the verdict's key
# (looked up by name when asked, so that a replaced one is another key).
CHECKS = ("_validate", "_batched", "_symbolic", "_jacobian_error", "_differences",
          "_relative", "_call", "_first_line")


@dataclass(frozen=True)
class Validation:
    """What the load-time check found.

    Attributes
    ----------
    symbolic : bool
        The rhs traces on CasADi symbols, with the Python rhs's values and a Jacobian that
        agrees with central differences: gradients and linearisation are available.
    batched : bool
        The rhs runs on numpy arrays of shape (B,) with the pointwise values.
    reason : str
        One line: why ``symbolic`` or ``batched`` is False and how to fix it ("" if both hold).
    value_error : float
        Largest relative difference of the symbolic values from the Python ones (0 when the
        rhs does not trace).
    jacobian_error : float
        Largest difference of the symbolic Jacobian from central differences, relative to
        the tolerance's scale (<= 1 passes); NaN when the rhs does not trace.
    t : tuple of float
        Sample times of the points checked, s.
    seconds : float
        Wall time of the check in this process (of reading it back, where it was kept).
    """

    symbolic: bool
    batched: bool
    reason: str
    value_error: float
    jacobian_error: float
    t: tuple[float, ...]
    seconds: float


def validate(problem: Problem) -> Validation:
    """Check the rhs's batched and symbolic paths against the Python one (cached)."""
    cache = problem._cache
    if cache.validation is None:
        t0 = time.perf_counter()
        X, U, F, t = _points(problem)
        path = _kept_at(problem, X, U, F)
        found = _read(path, t) if path else None
        if found is None:
            found = _validate(problem, X, U, F, t)
            if path:
                try:
                    write_atomically(path, json.dumps(
                        {name: getattr(found, name) for name in _KEPT}))
                except OSError:
                    pass  # an unwritable cache costs time, not correctness
        cache.validation = replace(found, seconds=time.perf_counter() - t0)
    return cache.validation


def check_compiled(problem: Problem) -> float:
    """The compiled rhs's largest relative difference from the Python one at the check's
    points (cached); a ProblemError above VALUE_RTOL."""
    cache = problem._cache
    if cache.compiled_error is None:
        from . import kernel_cache

        X, U, F, t = _points(problem)
        key = grid(problem).kernels.key  # None: the rhs cannot be digested, nothing is kept
        # The check's own digest: what it compares and how (this file's source).
        check = digest(X, U, F, Path(__file__).read_bytes()) if key else None
        error = kernel_cache.recall(key, check) if key else None
        if error is None or not error <= VALUE_RTOL:
            with np.errstate(all="ignore"):
                error = _compiled_error(problem, X, U, F, t)
            if key:
                kernel_cache.remember(key, check, error)
        cache.compiled_error = error
    return cache.compiled_error


def require_symbolic(problem: Problem, what: str) -> None:
    """A ProblemError naming ``what`` if the problem's rhs cannot be traced symbolically."""
    v = validate(problem)
    if not v.symbolic:
        raise ProblemError(f"{what} is unavailable: {v.reason}")


def _points(problem: Problem):
    """States X, inputs U, Python derivatives F and times t at the check's samples."""
    g = grid(problem)
    k = np.linspace(0, problem.M - 1, POINTS).round().astype(int)
    # Non-decreasing, so unique where it grows; np.unique would import numpy.ma (tens of
    # milliseconds at every start).
    k = k[np.diff(k, prepend=-1) > 0]
    X, U = np.ascontiguousarray(g.ref[k]), np.ascontiguousarray(g.U[k])
    with np.errstate(all="ignore"):
        F = np.array([_call(problem.rhs, x, u) for x, u in zip(X, U)])
    return X, U, F, tuple(float(v) for v in k * problem.T)


_KEPT = {"symbolic": bool, "batched": bool, "reason": str, "value_error": float,
         "jacobian_error": float}


def _kept_at(problem: Problem, X, U, F) -> Path | None:
    """Where the verdict of ``problem`` at these points is kept; None if nothing may be
    kept (the cache off, an rhs the digest cannot represent, a version not found)."""
    from importlib import metadata

    if not enabled():
        return None
    own = vars(sys.modules[__name__])
    try:
        key = digest(problem.name, problem.rhs, X, U, F,
                     [(own[name].__code__, own[name].__defaults__) for name in CHECKS],
                     [POINTS, VALUE_RTOL, JACOBIAN_RTOL, ONE_SIDED_RTOL, FIX],
                     Path(__file__).with_name("symbolic.py").read_bytes(),
                     [sys.version] + [metadata.version(name) for name in ("numpy", "casadi")])
    except (Uncacheable, metadata.PackageNotFoundError, OSError):
        return None
    return directory() / "values" / f"validation-{key}.json"


def _read(path: Path, t) -> Validation | None:
    """The verdict kept at ``path``; None if absent, damaged or foreign."""
    try:
        kept = json.loads(path.read_bytes())
    except (OSError, ValueError):
        return None
    if not (isinstance(kept, dict) and kept.keys() == _KEPT.keys() and
            all(type(kept[name]) is kind for name, kind in _KEPT.items())):
        return None
    return Validation(**kept, t=t, seconds=0.0)


def _validate(problem: Problem, X, U, F, t) -> Validation:
    t0 = time.perf_counter()
    with np.errstate(all="ignore"):
        batched, batch_reason = _batched(problem, X, U, F)
        symbolic, sym_reason, sym_error, jac_error = _symbolic(problem, X, U, F, t)
    reason = sym_reason or batch_reason  # the first names the graver loss
    if reason:
        reason = f"{problem.name}: {reason}; {getattr(problem.rhs, 'advice', FIX)}"
    return Validation(symbolic, batched, reason, sym_error, jac_error, t,
                      time.perf_counter() - t0)


def _call(f, x, u) -> np.ndarray:
    return np.array([float(v) for v in f(x, u)])


def _relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|a - b| / max(|b|, 1e-300), with agreeing non-finite values counted as 0."""
    with np.errstate(all="ignore"):
        d = np.abs(a - b) / np.maximum(np.abs(b), 1e-300)
    d[(a == b)] = 0.0
    return np.where(np.isnan(d), np.inf, d)


def _compiled_error(problem, X, U, F, t) -> float:
    f = kernels(problem.rhs, problem.n, problem.name).rhs
    try:
        C = np.array([_call(f, x, u) for x, u in zip(X, U)])
    except Exception as exc:
        raise ProblemError(f"{problem.name}: rhs does not compile with numba "
                           f"({type(exc).__name__}: {_first_line(exc)}); {FIX}") from None
    d = _relative(C, F)
    if d.max() > VALUE_RTOL:
        p, i = np.unravel_index(np.argmax(d), d.shape)
        raise ProblemError(
            f"{problem.name}: the compiled rhs gives xdot[{i}] = {float(C[p, i])!r} where "
            f"Python gives {float(F[p, i])!r} at t = {t[p]:g} s; every J would be wrong. numba "
            "freezes globals when it compiles: pass constants through a closure made per "
            "problem, and keep rhs free of state that changes between calls")
    return float(d.max())


def _batched(problem, X, U, F) -> tuple[bool, str]:
    P = len(X)
    try:
        out = problem.rhs(tuple(X.T), tuple(U.T))
        B = np.array([np.broadcast_to(np.asarray(v, dtype=float), (P,)) for v in out])
    except Exception as exc:
        return False, (f"rhs fails on numpy arrays of shape (B,) "
                       f"({type(exc).__name__}: {_first_line(exc)})")
    if B.shape != (problem.n, P) or _relative(B.T, F).max() > VALUE_RTOL:
        return False, "rhs on numpy arrays of shape (B,) differs from rhs on each point"
    return True, ""


def _symbolic(problem, X, U, F, t) -> tuple[bool, str, float, float]:
    import casadi as ca

    from .symbolic import rhs_expression

    n, r = problem.n, problem.r
    x, u = ca.SX.sym("x", n), ca.SX.sym("u", r)
    try:
        xdot = rhs_expression(problem, x, u)
    except Exception as exc:
        return False, (f"rhs cannot be traced on CasADi symbols ({type(exc).__name__}: "
                       f"{_first_line(exc)}), so exact gradients and the linearisation are "
                       "unavailable"), 0.0, float("nan")
    if xdot.numel() != n:
        return False, (f"rhs traced on CasADi symbols returns {xdot.numel()} values for {n} "
                       "states, so exact gradients and the linearisation are unavailable"), \
            0.0, float("nan")
    f = ca.Function("f", [x, u], [xdot, ca.jacobian(xdot, x)])
    S, A = zip(*(f(xp, up) for xp, up in zip(X, U)))
    S = np.array([np.asarray(s, dtype=float).reshape(-1) for s in S])
    A = np.array([np.asarray(a, dtype=float).reshape(n, n) for a in A])
    d = _relative(S, F)
    if d.max() > VALUE_RTOL:
        p, i = np.unravel_index(np.argmax(d), d.shape)
        return False, (f"rhs traced on CasADi symbols gives xdot[{i}] = {S[p, i]:g} where the "
                       f"compiled rhs gives {F[p, i]:g} at t = {t[p]:g} s (a math.* function "
                       "or a float() of a state folds to a constant), so exact gradients and "
                       "the linearisation are unavailable"), float(d.max()), float("nan")
    e = _jacobian_error(problem, X, U, F, A)
    if e.max() > 1.0:
        p, i, j = np.unravel_index(np.argmax(e), e.shape)
        D = _differences(problem.rhs, X[p], U[p])[0]
        # Nine digits: the two differ from the sixth on at the tolerance.
        return False, (f"the symbolic Jacobian d xdot[{i}]/d x[{j}] = {A[p, i, j]:.9g} differs "
                       f"from central differences {D[i, j]:.9g} at t = {t[p]:g} s, so exact "
                       "gradients and the linearisation are unavailable"), \
            float(d.max()), float(e.max())
    return True, "", float(d.max()), float(e.max())


def _differences(f, x, u) -> np.ndarray:
    """Central, forward and backward differences of f in x, shape (3, n, n), and the steps.

    Step cbrt(eps) max(1, |x_j|); the one-sided ones serve where rhs jumps or kinks at the
    point (an np.where at its threshold), where the central one has nothing to approach.
    """
    n = x.size
    f0 = _call(f, x, u)
    D = np.empty((3, n, n))
    for j in range(n):
        h = 6e-6 * max(1.0, abs(x[j]))
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        fp, fm = _call(f, xp, u), _call(f, xm, u)
        D[0, :, j] = (fp - fm) / (xp[j] - xm[j])
        D[1, :, j] = (fp - f0) / (xp[j] - x[j])
        D[2, :, j] = (f0 - fm) / (x[j] - xm[j])
    return D


def _jacobian_error(problem, X, U, F, A) -> np.ndarray:
    """|A - D| over its tolerance, shape (P, n, n): <= 1 passes.

    The tolerance is JACOBIAN_RTOL of the entry plus the central differences' own error,
    rounding eps |f_i| / h_j and truncation, bounded by JACOBIAN_RTOL times the row's size.
    A one-sided difference, accurate to O(h) only, passes within ONE_SIDED_RTOL.
    """
    out = np.empty_like(A)
    for p, (x, u) in enumerate(zip(X, U)):
        D = _differences(problem.rhs, x, u)
        scale = np.maximum(1.0, np.abs(x))
        row = (np.abs(D[0]) * scale).sum(axis=1, keepdims=True) + np.abs(F[p])[:, None]
        tol = np.abs(D[0]) + row / scale + 1e-300
        d = np.abs(A[p] - D) / tol
        out[p] = np.minimum(d[0] / JACOBIAN_RTOL, d[1:].min(axis=0) / ONE_SIDED_RTOL)
    return np.where(np.isnan(out), np.inf, out)


def _first_line(exc: Exception) -> str:
    text = str(exc).strip().splitlines()
    # CasADi prefixes its messages with the C++ source file and line.
    return re.sub(r"^\S*\.cpp:\d+: ", "", text[0]) if text else ""
