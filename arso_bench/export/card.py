"""The operator card: everything needed to judge and reuse a tuned operator, as JSON.

Lambdas are written by ``json`` at full (round-trip) precision. The stability margin is the
worst per-step growth the operator adds beyond the continuous linearisation's along the
reference (:func:`arso_bench.linear.stability.run_stability`); a problem whose rhs does not
trace symbolically has none, and the card says why. The card names the operator family and
gives the order conditions the lambdas meet (:func:`arso_bench.family.order_met`): the
residual of each of the N conditions, the tolerance it is judged by (ours) and the order, so
that whoever puts the operator in a simulator sees its order.
"""
from __future__ import annotations

import math

import numpy as np

from ..version import __version__
from ..engine.simulation import performance_index
from ..engine.validate import validate
from ..family import consistency, order_met
from ..scoring import J_scale, score
from ..problem import Problem


def _number(v) -> float | None:
    return float(v) if math.isfinite(v) else None


def operator_card(problem: Problem, lambdas, command: str, files: list[str],
                  family: str = "free") -> dict:
    """The card of ``lambdas`` on ``problem``, tuned in ``family``, as a JSON-ready dict."""
    lam = tuple(float(v) for v in lambdas)
    J = performance_index(problem, np.array(lam))
    card = {
        "schema": "arso-bench/operator/1",
        "problem": problem.name, "variant": problem.variant,
        "lambdas": list(lam), "N": len(lam), "T": problem.T, "horizon": problem.horizon,
        "states": [{"name": s.name, "unit": s.unit} for s in problem.states],
        "inputs": list(problem.inputs),
        "J": {s: _number(v) for s, v in zip(problem.state_names, J)},
        "score": _number(float(score(J, J_scale(problem)))),
        "consistency": _number(consistency(lam)),
        "family": family,
        "order_conditions": order_met(lam).as_dict(),
        "stability": _stability(problem, lam),
        "arso_bench_version": __version__,
        "command": command,
        "files": files,
    }
    return card


def _stability(problem: Problem, lam) -> dict:
    v = validate(problem)
    if not v.symbolic:
        return {"worst_margin": None, "verdict": None, "why": v.reason}
    from ..linear.stability import run_stability

    r = run_stability(problem, lam)
    return {"worst_margin": r.worst_margin, "tolerance": r.tol,
            "verdict": "stable" if r.stable else "unstable"}
