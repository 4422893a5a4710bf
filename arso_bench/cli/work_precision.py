"""``work-precision``: error against derivative evaluations per simulated second, for tuned
and classical operators at several sample periods; writes a CSV and two PNGs."""
from __future__ import annotations

import json
from pathlib import Path

from ..analysis.work_precision import (BUDGET, PARAMS, front, periods_for, searched_params,
                                       tuning_method, usable_periods, work_precision, write_csv)
from ..registry import get_problem
from . import parse
from .family_arg import add_family_argument
from .table import fmt, json_number, render

NAME = "work-precision"
HELP = ("work-precision diagram: error against derivative evaluations per simulated second, "
        "operators tuned at N = 1..4 beside Adams-Bashforth 1-4, Milne-Reynolds and RK4")
EXAMPLE = "python -m arso_bench work-precision --problem aircraft6 --out results/wp --budget 2000"


def add_arguments(parser):
    parser.add_argument("--problem", required=True, type=parse.name("problem"),
                        help="problem name, optionally NAME:INPUT")
    parser.add_argument("--out", default=".", type=parse.directory_to_write,
                        help="directory for the CSV and PNGs (default: .)")
    parser.add_argument("--budget", default=str(BUDGET), type=parse.integer(1, parse.MAX_BUDGET),
                        help="evaluations per tuning run (default: %(default)s)")
    parser.add_argument("--optimizer", type=parse.name("optimizer"),
                        help="tuning method (default: nelder-mead if registered, else arso)")
    add_family_argument(parser, "search space of the tuned operators (an N <= P is skipped)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    problem = get_problem(args.problem)
    budget = args.budget
    method = args.optimizer or tuning_method()
    from ..registry import get_optimizer

    get_optimizer(method)  # an unknown or broken name is bad input, before any tuning
    family = args.family
    tuned, skipped_N = searched_params(PARAMS, family)
    if not tuned:
        raise parse.UsageError(f"--family {family} leaves nothing to search at N = "
                               f"{PARAMS[0]}-{PARAMS[-1]}: Adams-Bashforth N is among the "
                               "classical operators already")
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise parse.UsageError(f"--out {args.out!r}: {exc.strerror}") from None
    periods = periods_for(problem)
    skipped = [T for T in periods if T not in usable_periods(problem, periods)]
    points = work_precision(problem, budget=budget, method=method, family=family)
    # One file set per family, named without the colon of order:P (not allowed everywhere).
    stem = out / ("_".join(["work_precision", problem.name]
                           + ([] if family == "free" else [family.replace(":", "")])))
    files = [stem.with_suffix(".csv"), stem.with_suffix(".png"),
             stem.with_name(stem.name + "_states.png")]
    from ..analysis.work_precision_plot import plot_work_precision, plot_work_precision_states

    title = (f"{problem.name} ({problem.variant}): work-precision\n"
             f"error scale: each state's signal at T = {problem.T:g} s; tuned by {method} "
             f"in family {family}, budget {budget} per (N, T)")
    try:
        write_csv(points, files[0], problem.state_names)
        plot_work_precision(points, title, files[1])
        plot_work_precision_states(points, title, problem.states, files[2])
    except OSError as exc:
        raise parse.UsageError(f"--out {args.out}: {exc.strerror or exc}") from None
    winners = front(points)
    if args.json:
        print(json.dumps({
            "problem": problem.name, "method": method, "budget": budget, "scale_T": problem.T,
            "family": family, "skipped_periods": skipped, "skipped_params": skipped_N,
            "files": [str(f) for f in files],
            "points": [{"operator": p.operator, "family": p.family, "T": p.T,
                        "evals_per_second": p.evals_per_second, "score": json_number(p.score),
                        "aborted": p.aborted, "lambdas": p.lambdas,
                        "J": dict(zip(problem.state_names, map(json_number, p.J)))}
                       for p in points],
            "front": [{"operator": p.operator, "T": p.T, "evals_per_second": p.evals_per_second,
                       "score": p.score} for p in winners]}))
        return 0
    periods = sorted({p.T for p in points})
    names = list(dict.fromkeys(p.operator for p in points))
    table = {(p.operator, p.T): p for p in points}
    header = ["score at T ="] + [f"{T:g} s" for T in periods]
    rows = [[name] + [("aborted" if table[name, T].aborted else fmt(table[name, T].score))
                      for T in periods] for name in names]
    print(f"{problem.name} ({problem.variant}): score = mean_i log10(J_i / s_i), s_i each "
          f"state's signal at T = {problem.T:g} s, tuned by {method} in family {family} with "
          f"budget {budget}")
    print(render(header, rows))
    print("\nbest at each cost (derivative evaluations per simulated second):")
    print(render(["evals/s", "operator", "T", "score"],
                 [[fmt(p.evals_per_second), p.operator, f"{p.T:g}", fmt(p.score)]
                  for p in winners]))
    if skipped:
        print(f"skipped periods (do not divide the horizon {problem.horizon:g} s): "
              + ", ".join(f"{T:g}" for T in skipped))
    if skipped_N:
        print(f"not tuned at N = {', '.join(map(str, skipped_N))}: family {family} leaves "
              "nothing to search there (Adams-Bashforth N, among the classical operators)")
    print("wrote " + ", ".join(str(f) for f in files))
    return 0
