"""``generalize``: tune on one input, report J on other inputs beside operators tuned there."""
from __future__ import annotations

import json

from ..analysis.classical_start import scorer
from ..analysis.generalization import generalize
from ..registry import get_optimizer, get_problem
from . import parse
from .family_arg import family_for
from .table import fmt, json_number, render
from .user_start import add_start_arguments, start_for, start_json, start_line, user_family

NAME = "generalize"
HELP = "tune on one input history and judge the operator on others (the paper's generalisation test)"
EXAMPLE = ("python -m arso_bench generalize --problem aircraft6 --train input1 "
           "--test input2,input3 --optimizer arso --params 2")


def add_arguments(parser):
    parser.add_argument("--problem", required=True, type=parse.name("problem"),
                        help="problem name")
    parser.add_argument("--train", required=True, type=parse.name("input"),
                        help="input history to tune on")
    parser.add_argument("--test", required=True, type=parse.names("input"),
                        help="comma-separated input histories to judge on")
    parser.add_argument("--optimizer", default="arso", type=parse.name("optimizer"),
                        help="optimizer name (default: arso)")
    parser.add_argument("--params", default="2", type=parse.one_param, help="N (default: 2)")
    parser.add_argument("--seed", default="0", type=parse.integer(0, parse.MAX_SEED),
                        help="seed (default: 0)")
    parser.add_argument("--budget", default="20000", type=parse.integer(1, parse.MAX_BUDGET),
                        help="evaluations per tuning (default: 20000)")
    parser.add_argument("--option", action="append", metavar="KEY=VALUE", type=parse.key_value,
                        help="optimizer option")
    add_start_arguments(parser, "search space of every tuning (P < N)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    N, seed, budget, tests = args.params, args.seed, args.budget, args.test
    args.family = user_family(args.family, N)
    family = family_for(args.family, N)
    get_optimizer(args.optimizer, **dict(args.option or []))  # refused before any run
    for variant in [args.train] + tests:  # an unknown input fails here, before any tuning
        get_problem(f"{args.problem}:{variant}")
    # Ours: every tuning starts where the tuning on the training input does, so that the
    # transferred and the directly tuned operators differ by their input alone.
    start = start_for(args.start, family, scorer([get_problem(f"{args.problem}:{args.train}")]))
    tuned, transfers = generalize(args.problem, args.train, tests, args.optimizer, N,
                                  seed=seed, budget=budget, options=dict(args.option or []),
                                  family=args.family, start=start.lambdas)
    states = get_problem(f"{args.problem}:{args.train}").states
    if args.json:
        print(json.dumps({
            "problem": args.problem, "train": args.train, "optimizer": args.optimizer, "N": N,
            "family": args.family, "start": start_json(start), "lambdas": tuned.lambdas,
            "tests": [{
                "test": t.test, "lambdas_direct": t.lambdas_direct, "same_order": t.same_order,
                "J_transferred": [json_number(v) for v in t.J_transferred],
                "J_direct": [json_number(v) for v in t.J_direct],
                "J_fd": [json_number(v) for v in t.J_fd]} for t in transfers]}))
        return 0
    print(f"{args.optimizer}, N = {N}, family {args.family}, tuned on "
          f"{args.problem}:{args.train}: lambda = " + ", ".join(f"{v:.6g}" for v in tuned.lambdas))
    print(start_line(start, N))
    for t in transfers:
        print(f"\non {t.test}: tuned there directly, lambda = "
              + ", ".join(f"{v:.6g}" for v in t.lambdas_direct)
              + f"; every J_i within 10x of it: {'yes' if t.same_order else 'no'}")
        print(render(["state", f"tuned on {args.train}", f"tuned on {t.test}", "ratio", "fd"],
                     [[f"J{i + 1} {s.name} [{s.unit}]", fmt(t.J_transferred[i]),
                       fmt(t.J_direct[i]), fmt(t.ratio[i]), fmt(t.J_fd[i])]
                      for i, s in enumerate(states)]))
    return 0
