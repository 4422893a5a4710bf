"""The operator card: everything needed to judge and reuse a tuned operator, as JSON.

Lambdas are written by ``json`` at full (round-trip) precision. The card names the operator
family and gives the order conditions the lambdas meet (:func:`arso_bench.family.order_met`):
the residual of each of the N conditions, the tolerance it is judged by (ours) and the order,
so that whoever puts the operator in a simulator sees its order. Beside the J and score of
the operator it sets those of Adams-Bashforth N and of the classical steppers, the largest
stable T on the problem, the stability margin along the run at the problem's T (worst
per-step growth the operator adds beyond the continuous linearisation's), the errors at the
problem's modes (:mod:`arso_bench.analysis.operator_card`), and the measured cost per step of
the exported C beside AB-N's (:mod:`.c_timing`). A problem whose rhs does not trace
symbolically has no margin, modes or C model, and the card says why.
"""
from __future__ import annotations

import numpy as np

from ..analysis.operator_card import card_analysis, number
from ..engine.simulation import performance_index
from ..family import consistency, order_met
from ..problem import Problem
from ..scoring import J_scale, score
from ..version import __version__
from .c_timing import c_timing


def operator_card(problem: Problem, lambdas, command: str, files: list[str],
                  family: str = "free") -> dict:
    """The card of ``lambdas`` on ``problem``, tuned in ``family``, as a JSON-ready dict."""
    lam = tuple(float(v) for v in lambdas)
    J = performance_index(problem, np.array(lam))
    analysis = card_analysis(problem, lam)
    card = {
        "schema": "arso-bench/operator/1",
        "problem": problem.name, "variant": problem.variant,
        "lambdas": list(lam), "N": len(lam), "T": problem.T, "horizon": problem.horizon,
        "states": [{"name": s.name, "unit": s.unit} for s in problem.states],
        "inputs": list(problem.inputs),
        "J": {s: number(v) for s, v in zip(problem.state_names, J)},
        "score": number(float(score(J, J_scale(problem)))),
        "consistency": number(consistency(lam)),
        "family": family,
        "order_conditions": order_met(lam).as_dict(),
        "stability": analysis["stability"],
        "largest_stable_T": analysis["largest_stable_T"],
        "comparison": analysis["comparison"],
        "modes": analysis["modes"],
        "c_cost": c_timing(problem, lam),
        "arso_bench_version": __version__,
        "command": command,
        "files": files,
    }
    return card
