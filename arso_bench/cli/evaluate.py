"""``evaluate``: the J vector of named operators or given lambdas, beside published values.

Each operator's score is taken against the signal of the problem at its own period, whatever
``--T`` (ours, as the work-precision table: one scale, so that scores at different T
compare); a state whose error exceeds its signal is named as not integrated.
"""
from __future__ import annotations

import json

import numpy as np

from ..engine.evaluate import operator_J
from ..engine.validate import check_compiled
from ..registry import get_problem
from ..scoring import MEANING, J_scale, not_integrating, score, still_states
from ..operators import Operator, get_operator
from . import parse
from .operator_arg import is_card, read_card
from .table import fmt, json_number, render

NAME = "evaluate"
HELP = "J of integration operators on a problem, beside the paper's numbers where it has them"
EXAMPLE = ("python -m arso_bench evaluate --problem aircraft6 "
           "--operators fd,delayed-tustin,ab2,milne-reynolds --lambdas 1.5,-0.5 --T 0.25")


def add_arguments(parser):
    parser.add_argument("--problem", required=True, type=parse.name("problem"),
                        help="problem name, optionally NAME:INPUT")
    parser.add_argument("--operators", default="fd,delayed-tustin,ab2,milne-reynolds",
                        type=parse.names("operator", empty=True),
                        help="comma-separated operator names or operator.json files (as "
                             "`export` writes them), empty for none "
                             "(default: %(default)s)")
    parser.add_argument("--lambdas", type=parse.lambdas,
                        help="also evaluate these coefficients, newest first")
    parser.add_argument("--T", type=parse.period,
                        help="sample period for every operator (default: the problem's)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    problem = get_problem(args.problem)
    T = args.T
    operators = [_operator(name) for name in args.operators or []]
    if args.lambdas is not None:
        operators.append(Operator("lambdas", args.lambdas))
    if not operators:
        raise parse.UsageError("nothing to evaluate: give --operators or --lambdas")
    if T is not None:
        problem.with_T(T)  # a T that does not divide the horizon fails here, as bad input
    check_compiled(problem)
    results, explained = [], []
    signal = J_scale(problem)
    for op in operators:
        J = operator_J(problem, op, T)
        period = T or op.T or problem.T
        why = _explain(problem, op, period) if not np.isfinite(J).all() else None
        if why is not None:
            explained.append((op.name, why))
        results.append({
            "operator": op.name, "lambdas": list(op.lambdas) if op.lambdas else None, "T": period,
            "J": {s: json_number(v) for s, v in zip(problem.state_names, J)},
            "aborted": bool(not np.isfinite(J).all()),
            "score": json_number(score(J, signal)),
            "not_integrating": [problem.state_names[i] for i in not_integrating(J, signal)],
            "derivative_evals_per_second": op.evals_per_step / period,
            "abort": None if why is None else _abort_json(why)})
    if args.json:
        print(json.dumps({"problem": problem.name, "variant": problem.variant,
                          "signal": {s: float(v) for s, v in zip(problem.state_names, signal)},
                          "no_signal": still_states(problem),
                          "score": MEANING, "results": results, "published": [
                              {"label": p.label, "source": p.source, "T": p.T,
                               "lambdas": p.lambdas, "operator": p.operator,
                               "J": dict(zip(problem.state_names, p.J))}
                              for p in problem.published]}))
        return 0
    header = ["state", "signal"] + [f"{r['operator']} T={r['T']:g}" for r in results] + \
             [f"paper {p.label}" + (f" T={p.T:g}" if p.T else "") for p in problem.published]
    rows = []
    for i, s in enumerate(problem.states):
        rows.append([f"J{i + 1} {s.name} [{s.unit}]", fmt(signal[i])] +
                    [fmt(r["J"][s.name]) if not r["aborted"] else "aborted" for r in results] +
                    [fmt(p.J[i] if i < len(p.J) else None) for p in problem.published])
    # No score for the paper's columns: its J may be in other units than the model's (the
    # aircraft12 rebuild is in SI, the paper most likely in ft).
    rows.append(["score [decades]", ""] + [fmt(r["score"], 4) for r in results]
                + [""] * len(problem.published))
    rows.append(["derivative evals / s", ""]
                + [fmt(r["derivative_evals_per_second"]) for r in results]
                + [""] * len(problem.published))
    print(f"{problem.name} ({problem.variant}), horizon {problem.horizon:g} s")
    print(render(header, rows))
    print(f"score: {MEANING}")
    for r in results:
        if r["not_integrating"] and not r["aborted"]:
            print(f"{r['operator']} does not integrate {', '.join(r['not_integrating'])}: "
                  "its error there exceeds the signal")
    for name in still_states(problem):
        print(f"{name} never leaves x(0) in the reference: no signal, scored in its own units")
    for p in problem.published:
        print(f"  paper {p.label}: {p.source}")
    for name, why in explained:
        print(f"{name} aborted: " + "\n  ".join(why.lines()))
    return 0


def _explain(problem, op: Operator, T: float):
    """Why a lambda-operator's run aborted (None for a stepper of its own form)."""
    if op.lambdas is None:
        return None
    from ..analysis.abort import explain_abort
    from ..engine.evaluate import at_period
    from ..engine.simulation import simulate

    p = at_period(problem, T)
    return explain_abort(p, op.lambdas, simulate(p, op.lambdas))


def _abort_json(a) -> dict:
    return {"t": a.t, "state": a.state, "value": json_number(a.value), "bound": list(a.bound),
            "mu": None if a.mu is None else [a.mu.real, a.mu.imag], "t_mu": a.t_mu,
            "root_modulus": a.z, "physical_growth": a.physical,
            "largest_stable_T": {k: json_number(v) if v != float("inf") else "any"
                                 for k, v in a.largest_T.items()},
            "why_no_eigenvalues": a.why or None}


def _operator(name: str) -> Operator:
    if is_card(name):
        return Operator(name, tuple(read_card(name)["lambdas"]))
    try:
        return get_operator(name)
    except ValueError as exc:
        raise parse.UsageError(str(exc)) from None
