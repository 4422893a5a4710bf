"""What a report needs to know about a problem besides the runs, computed once and stored.

States and units for the labels, J of the classical operators (the paper's Table 1b), the
published results, and the score on a grid over (lambda_0, lambda_1) for the N = 2 picture.
Stored in ``problems.json`` so that the report reads files only.
"""
from __future__ import annotations

from dataclasses import asdict

import numpy as np

from ..engine.evaluate import operator_J
from ..engine.simulation import performance_index
from ..scoring import J_scale, score
from ..registry import get_problem
from ..operators import OPERATORS, REAL_TIME_NAMES, Operator, adams_bashforth, get_operator
from .record import number, numbers

# (operator, T) of Table 1b and its neighbours, for a problem that carries the paper's
# published results; T None is the problem's own period.
CLASSICAL = (("fd", None), ("delayed-tustin", 0.25), ("delayed-tustin", None), ("ab2", None),
             ("milne-reynolds", 0.25), ("rk4", None),
             *((name, None) for name in REAL_TIME_NAMES))
# Any other problem: Adams-Bashforth 1 (fd) to AB(N + 1) for N up to 8, delayed Tustin,
# Milne-Reynolds, RK4 and the real-time classics, all at the problem's own T.
MAX_AB = 9


def classical_operators(problem) -> list[tuple[Operator, float | None]]:
    """The operators and periods of a problem's Table 1b analog (see CLASSICAL, MAX_AB)."""
    if problem.published:
        return [(get_operator(name), T) for name, T in CLASSICAL]
    ab = [OPERATORS.get(f"ab{k}") or Operator(f"ab{k}", adams_bashforth(k))
          for k in range(2, MAX_AB + 1)]
    rest = ("milne-reynolds", "rk4", *REAL_TIME_NAMES)
    return [(get_operator(name), None) for name in ("fd", "delayed-tustin")] + \
        [(op, None) for op in ab] + [(get_operator(n), None) for n in rest]
# The operators marked on the N = 2 landscape.
LANDMARKS = ("fd", "delayed-tustin", "ab2")
GRID = 121
# The zoomed landscape shows the finals within this many decades of the best final.
ZOOM = 0.1


def grid(problem, scale: np.ndarray, lo, hi) -> dict:
    """The score on a GRID x GRID grid over the box [lo, hi] in (lambda_0, lambda_1)."""
    l0, l1 = np.linspace(lo[0], hi[0], GRID), np.linspace(lo[1], hi[1], GRID)
    L0, L1 = np.meshgrid(l0, l1)
    # One candidate at a time: ~10 us each, and no compile of the batched kernel (seconds)
    # in a worker that may never have needed it.
    s = score(np.array([performance_index(problem, lam)
                        for lam in np.column_stack([L0.ravel(), L1.ravel()])]), scale)
    # Four decimals of a decade are far below what a contour plot can show.
    return {"lambda0": l0.tolist(), "lambda1": l1.tolist(),
            "score": [[None if not np.isfinite(v) else round(float(v), 4) for v in row]
                      for row in s.reshape(GRID, GRID)]}


def landscape(problem, scale: np.ndarray, points) -> dict:
    """Two score grids: ``view``, a box holding ``points`` and the landmarks; ``zoom``, a box
    around the points within ZOOM decades of the best of them (None if none is finite).

    Parameters
    ----------
    points : array_like (P, 2)
        Lambdas the picture must show (the N = 2 runs' finals).
    """
    points = np.asarray(points, float).reshape(-1, 2)
    marks = np.array([(list(OPERATORS[m].lambdas) + [0.0])[:2] for m in LANDMARKS])
    pts = np.vstack([marks, points])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.15 * np.maximum(hi - lo, 0.5)
    out = {"view": grid(problem, scale, np.maximum(lo - pad, -5.0), np.minimum(hi + pad, 5.0)),
           "zoom": None}
    s = np.array([score(performance_index(problem, p), scale) for p in points])
    if np.isfinite(s).any():
        near = points[s <= s.min() + ZOOM]
        lo, hi = near.min(axis=0), near.max(axis=0)
        pad = np.maximum(0.3 * (hi - lo), 0.01)
        out["zoom"] = grid(problem, scale, lo - pad, hi + pad)
    return out


def problem_facts(name: str, points=()) -> dict:
    """The stored description of problem ``name`` (see the module docstring)."""
    problem = get_problem(name)
    scale = J_scale(problem)
    classical = []
    for op, T in classical_operators(problem):
        J = operator_J(problem, op, T)
        classical.append({"operator": op.name, "T": T or op.T or problem.T,
                          "lambdas": op.lambdas, "evals_per_step": op.evals_per_step,
                          "J": numbers(J), "score": number(score(J, scale))})
    return {
        "problem": name, "name": problem.name, "variant": problem.variant,
        "summary": problem.summary, "citation": problem.citation, "T": problem.T,
        "horizon": problem.horizon,
        "states": [{"name": s.name, "unit": s.unit} for s in problem.states],
        "J_scale": [float(v) for v in scale],
        "classical": classical,
        "published": [asdict(p) for p in problem.published],
        "landscape": landscape(problem, scale, points),
    }
