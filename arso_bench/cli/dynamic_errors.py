"""``dynamic-errors``: characteristic-root and transfer-function errors of operators."""
from __future__ import annotations

import argparse
import json
import math

from ..analysis.dynamic_errors import (lambda_method, method, mode_errors, problem_modes,
                                       summary)
from ..registry import get_problem
from ..operators import REAL_TIME_NAMES
from . import parse
from .operator_arg import is_card, read_card
from .table import fmt, json_number, render

NAME = "dynamic-errors"
HELP = ("fractional characteristic-root error (order, coefficient) and transfer-function gain "
        "and phase error of operators on x' = mu x + u")
EXAMPLE = ("python -m arso_bench dynamic-errors --operators fd,ab2,rtrk-2,rtpc-2,rk4 "
           "--lambdas 1.50358,-0.503 --problem aircraft6 --plot dyn.png")
DEFAULT = ",".join(("fd", "delayed-tustin", "ab2", "ab3", "ab4", "rk4", *REAL_TIME_NAMES))


@parse.of_kind("real")
def frequency(text: str) -> float:
    """argparse type: omega T in (0, pi), below the Nyquist frequency."""
    value = parse.real(text)
    if not 0 < value < math.pi:
        raise argparse.ArgumentTypeError(f"omega T must lie in (0, pi), got {text!r}")
    return value


@parse.of_kind("names", of="operator", every=None, empty=False)
def methods_arg(text: str) -> list:
    """argparse type: comma-separated operator names this analysis can read, or
    operator.json files (each labelled by its path)."""
    try:
        return [lambda_method(read_card(name)["lambdas"], name) if is_card(name) else
                method(name) for name in parse.names("operator")(text)]
    except ValueError as exc:  # a card's UsageError too
        raise argparse.ArgumentTypeError(str(exc)) from None


@parse.of_kind("floats", most=parse.MAX_PARAMS)
def lambdas_arg(text: str):
    """argparse type: coefficients, newest first."""
    try:
        return lambda_method(parse.lambdas(text), "lambdas")
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_arguments(parser):
    parser.add_argument("--operators", default=methods_arg(DEFAULT), type=methods_arg,
                        help=f"comma-separated operator names or operator.json files, as "
                             f"`export` writes them (default: {DEFAULT})")
    parser.add_argument("--lambdas", type=lambdas_arg, help="also these coefficients, newest first")
    parser.add_argument("--muT", default=-0.2, type=parse.real,
                        help="mu T of the transfer-function test x' = mu x + u "
                             "(default: %(default)s)")
    parser.add_argument("--wT", default=0.2, type=frequency,
                        help="omega T (and -q on the real axis) of the tabulated errors "
                             "(default: %(default)s)")
    parser.add_argument("--problem", type=parse.name("problem"), help="also |e| at the modes mu T of this problem's "
                                          "Jacobian at its first sample")
    parser.add_argument("--plot", metavar="FILE.png", type=parse.figure_to_write, help="write the figure")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    methods = list(args.operators) + ([args.lambdas] if args.lambdas is not None else [])
    rows = [summary(m, args.muT, args.wT) for m in methods]
    modes = None
    if args.problem is not None:
        problem = get_problem(args.problem)
        q = problem_modes(problem)
        modes = {"problem": problem.name, "T": problem.T, "q": q,
                 "errors": {m.name: mode_errors(m, q) for m in methods}}
    if args.plot:
        from ..analysis.dynamic_errors_plot import plot_dynamic_errors

        plot_dynamic_errors(methods, args.muT, args.plot)
    if args.json:
        out = {"muT": args.muT, "wT": args.wT, "methods": [
            {k: json_number(v) if isinstance(v, float) else v for k, v in r.items()}
            for r in rows]}
        if modes is not None:
            out["modes"] = {"problem": modes["problem"], "T": modes["T"],
                            "q": [[float(v.real), float(v.imag)] for v in modes["q"]],
                            "errors": {k: [json_number(float(e)) for e in v]
                                       for k, v in modes["errors"].items()}}
        print(json.dumps(out))
        return 0
    print(table(rows, args.muT, args.wT))
    if modes is not None:
        print()
        print(modes_table(modes))
    if args.plot:
        print(f"figure: {args.plot}")
    return 0


def _term(k: int, c: float, x: str) -> str:
    return f"{c:+.6g} {x}^{k}" if k else f"{c:+.6g}"


def table(rows: list[dict], muT: float, wT: float) -> str:
    """The asymptotes and the errors at wT, one row per method."""
    header = ["method", "evals", "root e ~", "freq e_w ~", "damping zeta* ~",
              f"e(q=-{wT:g})", f"e_w({wT:g})", f"zeta*({wT:g})",
              f"gain err({wT:g})", f"phase err({wT:g}) [rad]"]
    body = [[r["method"], r["evals"], _term(r["root_k"], r["root_c"], "q"),
             _term(r["frequency_k"], r["frequency_c"], "wT"),
             _term(r["damping_k"], r["damping_c"], "wT"),
             fmt(r["e_real"], 3), fmt(r["e_w"], 3), fmt(r["zeta"], 3),
             fmt(r["gain_error"], 3), fmt(r["phase_error"], 3)] for r in rows]
    return (render(header, body) + f"\n(e: fractional error of the equivalent root, "
            f"ln(z1)/q - 1; gain and phase of x' = mu x + u at mu T = {muT:g})")


def modes_table(modes: dict) -> str:
    """|e| of each method at each mode of the problem."""
    q = modes["q"]
    header = ["method"] + [f"q={v.real:.3g}{v.imag:+.3g}i" for v in q]
    body = [[name] + [fmt(float(v), 3) for v in e] for name, e in modes["errors"].items()]
    return (f"{modes['problem']}, T = {modes['T']:g} s: |e| at the modes q = mu T of the "
            "Jacobian at the first sample (modes with mu = 0 omitted: z = 1 is exact there)\n"
            + render(header, body))
