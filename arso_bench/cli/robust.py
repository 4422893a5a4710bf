"""``optimize --train``: robust tuning over an input ensemble, judged on held-out inputs.

Beside the robust operator it tunes the operator of the first training input alone (same
optimizer, N, seed and budget), so that the table shows what robustness costs there. Both
are also scored on the training objective itself, the aggregate the robust run minimised:
``worst`` takes the largest J_i over the inputs per state, which need not be the input with
the worst score of its own. Lambdas are printed in full (shortest round-trip form): on
aircraft6 a change of 1e-6 in sum(lambda) moves the score by hundredths of a decade.

Both tunings start from the same point, by default the named operator of N coefficients with
the best training objective (:mod:`arso_bench.analysis.classical_start`; ours: scored on the
aggregate the robust run minimises, not on the first input). Where the robust operator scores
worse on that objective than the single-input one, the optimizer stopped short of its
objective's optimum (the single-input operator is a point it could have reached), and the
command says so in one line.
"""
from __future__ import annotations

import json

import numpy as np

from ..analysis.classical_start import scorer
from ..analysis.ensemble import EnsembleObjective, robust_tune
from ..engine.simulation import performance_index
from ..scoring import MEANING, J_scale, score
from ..registry import get_problem
from ..api import optimize
from . import parse
from .table import fmt, json_number, render
from .user_start import start_for, start_json, start_line


def run(args, N: int, seed: int, budget: int, given) -> int:
    name = args.problem
    if ":" in name:
        raise parse.UsageError("with --train, --problem is the system alone (no :INPUT)")
    base, at, period = name.partition("@")
    train, tests = args.train, args.test or []
    problems = {v: get_problem(f"{base}:{v}{at}{period}") for v in train + tests}
    start = start_for(given, args.family_object,
                      scorer([problems[v] for v in train], args.aggregate))
    try:
        options = dict(args.option or [])
        robust = robust_tune([problems[v] for v in train], args.optimizer, N,
                             rule=args.aggregate, seed=seed, budget=budget, options=options,
                             start=start.lambdas, family=args.family_object)
    except ValueError as exc:
        raise parse.UsageError(str(exc)) from None
    single = optimize(problems[train[0]], args.optimizer, N, seed=seed, budget=budget,
                      start=start.lambdas, options=options, family=args.family)
    objective = EnsembleObjective([problems[v] for v in train], N, rule=args.aggregate, budget=2)
    trained = {"robust": float(objective.score(np.array(robust.lambdas))),
               "single": float(objective.score(np.array(single.lambdas)))}
    stopped_short = trained["robust"] > trained["single"]
    rows = []
    for v, p in problems.items():
        J_r = performance_index(p, np.array(robust.lambdas))
        J_s = performance_index(p, np.array(single.lambdas))
        s = J_scale(p)
        rows.append({"input": v, "role": "train" if v in train else "held out",
                     "score_robust": float(score(J_r, s)), "score_single": float(score(J_s, s)),
                     "worst_ratio": float(np.max(J_r / J_s))})
    if args.json:
        print(json.dumps({"problem": name, "optimizer": args.optimizer, "N": N, "seed": seed,
                          "train": train, "test": tests, "aggregate": args.aggregate,
                          "family": args.family, "lambdas_robust": robust.lambdas,
                          "lambdas_single": single.lambdas, "status": robust.status,
                          "evaluations": robust.evaluations, "start": start_json(start),
                          "stopped_short": stopped_short,
                          "training_objective": {k: json_number(v) for k, v in trained.items()},
                          "inputs": [{k: json_number(v) if isinstance(v, float) else v
                                      for k, v in r.items()} for r in rows]}))
        return 0
    print(f"{args.optimizer} on {name}, N = {N}, seed {seed}, {args.aggregate} over "
          f"{', '.join(train)}: {robust.status}"
          + (f" ({robust.message})" if robust.message else "")
          + f"; {robust.evaluations} evaluations")
    print(start_line(start, N))
    print("robust lambda = " + ", ".join(repr(float(v)) for v in robust.lambdas))
    print(f"tuned on {train[0]} alone: lambda = "
          + ", ".join(repr(float(v)) for v in single.lambdas))
    print(f"training objective ({args.aggregate} over {', '.join(train)}): robust "
          f"{fmt(trained['robust'], 6)}, tuned on {train[0]} {fmt(trained['single'], 6)}")
    if stopped_short:
        print(f"the robust operator scores worse on its own training objective than the one "
              f"tuned on {train[0]} alone: {args.optimizer} stopped short of the objective's "
              "optimum; try more budget or another optimizer")
    print(render(["input", "role", "score robust", f"score tuned on {train[0]}",
                  "max_i J_i robust / J_i single"],
                 [[r["input"], r["role"], fmt(r["score_robust"], 4), fmt(r["score_single"], 4),
                   fmt(r["worst_ratio"], 3)] for r in rows]))
    print(f"score: {MEANING}, on that input")
    return 0
