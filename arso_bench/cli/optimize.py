"""``optimize``: one optimisation run, printed beside the paper's numbers where it has them."""
from __future__ import annotations

import json
import math
import sys

import numpy as np

from ..engine.simulation import performance_index, simulate

from ..analysis.classical_start import scorer
from ..analysis.ensemble import AGGREGATES
from ..family import consistency
from ..operators import OPERATORS
from ..registry import get_optimizer, get_problem
from ..api import optimize
from . import parse
from .family_arg import family_for
from .table import fmt, json_number, render
from .user_start import add_start_arguments, start_for, start_json, start_line, user_family

NAME = "optimize"
HELP = "tune the lambdas of one problem with one optimizer"
EXAMPLE = ("python -m arso_bench optimize --problem aircraft6 --optimizer arso --params 2 "
           "--seed 0 --budget 100000 --option reset_after=200")


def add_arguments(parser):
    parser.add_argument("--problem", required=True, type=parse.name("problem"),
                        help="problem name, optionally NAME:INPUT")
    parser.add_argument("--optimizer", required=True, type=parse.name("optimizer"),
                        help="optimizer name (see `list`)")
    parser.add_argument("--params", default="2", type=parse.one_param,
                        help="N, the number of lambdas (default: 2)")
    parser.add_argument("--seed", default="0", type=parse.integer(0, parse.MAX_SEED),
                        help="seed of the run (default: 0)")
    parser.add_argument("--budget", default="20000", type=parse.integer(1, parse.MAX_BUDGET),
                        help="evaluations allowed (default: 20000)")
    parser.add_argument("--option", action="append", metavar="KEY=VALUE", type=parse.key_value,
                        help="optimizer option; repeatable")
    add_start_arguments(parser, "search space (P < N)")
    parser.add_argument("--train", type=parse.names("input"),
                        help="robust tuning: comma-separated inputs of --problem (its own, "
                             "e.g. input1,input2, random-SEED or scaled-SEED), J aggregated over them")
    parser.add_argument("--aggregate", default="worst", choices=AGGREGATES,
                        help="with --train: per state the worst case, the RMS over inputs, or "
                             "every (state, input) as its own component (default: %(default)s)")
    parser.add_argument("--test", type=parse.names("input"),
                        help="with --train: held-out inputs to judge the operator on")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    N, seed, budget = args.params, args.seed, args.budget
    args.family = user_family(args.family, N)
    family = family_for(args.family, N)
    # An unknown optimizer or option is refused before the start's runs compile anything.
    get_optimizer(args.optimizer, **dict(args.option or []))
    if args.train is not None:
        from . import robust

        args.family_object = family
        return robust.run(args, N, seed, budget, args.start)
    if args.test is not None:
        raise parse.UsageError(f"--test {','.join(args.test)!r} goes with --train")
    problem = get_problem(args.problem)
    score_of = scorer([problem])
    start = start_for(args.start, family, score_of)
    ab = f"ab{N}"
    ab_score = score_of(np.array(OPERATORS[ab].lambdas)) if ab in OPERATORS else math.inf
    result = optimize(problem, args.optimizer, N, seed=seed, budget=budget, start=start.lambdas,
                      options=dict(args.option or []), family=args.family)
    J = result.J or (float("inf"),) * problem.n
    if args.json:
        print(json.dumps({
            "problem": problem.name, "optimizer": args.optimizer, "N": N, "seed": seed,
            "family": args.family,
            "lambdas": result.lambdas,
            "consistency": json_number(consistency(result.lambdas)) if result.lambdas else None,
            "all_aborted": math.isinf(result.score),
            "J": dict(zip(problem.state_names, map(json_number, J))),
            "score": json_number(result.score), "evaluations": result.evaluations,
            "gradient_evaluations": result.gradient_evaluations,
            "wall_seconds": result.wall_seconds, "status": result.status,
            "message": result.message, "start": start_json(start),
            "score_ab": ({"name": ab, "score": ab_score}
                         if math.isfinite(ab_score) else None)}))
        return 0
    paper = [p for p in problem.published if p.lambdas is not None and len(p.lambdas) == N]
    print(f"{args.optimizer} on {problem.name}, N = {N}"
          + ("" if args.family == "free" else f", family {args.family}")
          + f", seed {seed}: {result.status}"
          + (f" ({result.message})" if result.message else ""))
    print(start_line(start, N))
    print("lambda = " + (", ".join(repr(v) for v in result.lambdas) if result.lambdas else "-"))
    if result.lambdas:
        print(f"sum(lambda) - 1 = {consistency(result.lambdas):.3g}")
    for p in paper:
        print(f"paper {p.label}: lambda = {', '.join(repr(v) for v in p.lambdas)} ({p.source})")
    print(render(["state", "J ours"] + [f"paper {p.label}" for p in paper],
                 [[f"J{i + 1} {s.name} [{s.unit}]", fmt(J[i])] +
                  [fmt(p.J[i] if i < len(p.J) else None) for p in paper]
                  for i, s in enumerate(problem.states)]))
    cost = (f"{result.evaluations} evaluations, {result.gradient_evaluations} gradient "
            f"evaluations, {result.wall_seconds:.2f} s")
    beside = (f" (start {start.name} " + (fmt(start.score, 4) if math.isfinite(start.score)
                                          else "aborts")
              + (f", {ab.upper()} {fmt(ab_score, 4)}" if math.isfinite(ab_score) else "") + ")")
    if math.isinf(result.score):
        print(f"{cost}; every trial aborted, none has a score")
    else:
        print(f"score {fmt(result.score, 4)} decades of signal{beside}; {cost}")
    if math.isinf(result.score):
        _explain_start(problem, start.lambdas)
    return 0


def _explain_start(problem, start) -> None:
    """Every trial aborted: say why the start did, and at which T named operators would not."""
    from ..analysis.abort import explain_abort

    why = explain_abort(problem, start, simulate(problem, start))
    print(f"arso-bench: warning: {problem.name}: every trial aborted", file=sys.stderr)
    if why is not None:
        print(f"the start {', '.join(repr(float(v)) for v in start)} aborted: "
              + "\n  ".join(why.lines()))
