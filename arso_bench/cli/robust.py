"""``optimize --train``: robust tuning over an input ensemble, judged on held-out inputs.

Beside the robust operator it tunes the operator of the first training input alone (same
optimizer, N, seed and budget), so that the table shows what robustness costs there. Both
are also scored on the training objective itself, the aggregate the robust run minimised:
``worst`` takes the largest J_i over the inputs per state, which need not be the input with
the worst score of its own. Lambdas are printed in full (shortest round-trip form): on
aircraft6 a change of 1e-6 in sum(lambda) moves the score by hundredths of a decade.
"""
from __future__ import annotations

import json

import numpy as np

from ..analysis.ensemble import EnsembleObjective, robust_tune
from ..engine.simulation import performance_index
from ..scoring import J_scale, score
from ..registry import get_problem
from ..api import optimize
from . import parse
from .table import fmt, json_number, render


def run(args, N: int, seed: int, budget: int, start) -> int:
    name = args.problem
    if ":" in name:
        raise parse.UsageError("with --train, --problem is the system alone (no :INPUT)")
    base, at, period = name.partition("@")
    train, tests = args.train, args.test or []
    problems = {v: get_problem(f"{base}:{v}{at}{period}") for v in train + tests}
    try:
        options = dict(args.option or [])
        robust = robust_tune([problems[v] for v in train], args.optimizer, N,
                             rule=args.aggregate, seed=seed, budget=budget, options=options,
                             start=start, family=args.family_object)
    except ValueError as exc:
        raise parse.UsageError(str(exc)) from None
    single = optimize(problems[train[0]], args.optimizer, N, seed=seed, budget=budget,
                      start=start, options=options, family=args.family)
    objective = EnsembleObjective([problems[v] for v in train], N, rule=args.aggregate, budget=2)
    trained = {"robust": float(objective.score(np.array(robust.lambdas))),
               "single": float(objective.score(np.array(single.lambdas)))}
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
                          "evaluations": robust.evaluations,
                          "training_objective": {k: json_number(v) for k, v in trained.items()},
                          "inputs": [{k: json_number(v) if isinstance(v, float) else v
                                      for k, v in r.items()} for r in rows]}))
        return 0
    print(f"{args.optimizer} on {name}, N = {N}, seed {seed}, {args.aggregate} over "
          f"{', '.join(train)}: {robust.status}"
          + (f" ({robust.message})" if robust.message else "")
          + f"; {robust.evaluations} evaluations")
    print("robust lambda = " + ", ".join(repr(float(v)) for v in robust.lambdas))
    print(f"tuned on {train[0]} alone: lambda = "
          + ", ".join(repr(float(v)) for v in single.lambdas))
    print(f"training objective ({args.aggregate} over {', '.join(train)}): robust "
          f"{fmt(trained['robust'], 6)}, tuned on {train[0]} {fmt(trained['single'], 6)}")
    print(render(["input", "role", "score robust", f"score tuned on {train[0]}",
                  "max_i J_i robust / J_i single"],
                 [[r["input"], r["role"], fmt(r["score_robust"], 4), fmt(r["score_single"], 4),
                   fmt(r["worst_ratio"], 3)] for r in rows]))
    print("score: mean over states of log10(J_i / J_i(forward difference)) on that input")
    return 0
