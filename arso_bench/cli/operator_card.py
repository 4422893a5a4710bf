"""``operator``: the operator card of given lambdas, a named operator or a store's best run."""
from __future__ import annotations

import json
import shlex
import sys

from ..engine.validate import check_compiled
from ..family import order_met
from ..registry import get_problem
from ..scoring import MEANING
from .operator_arg import add_operator_arguments, operator_in_family
from .table import fmt, render

NAME = "operator"
HELP = ("the operator card: lambdas, order, J and score beside AB-N, RK4 and the real-time "
        "classics, largest stable T, stability margin, errors at the problem's modes and the "
        "exported C's cost per step")
EXAMPLE = "python -m arso_bench operator --problem aircraft6 --lambdas 1.50358,-0.503"


def add_arguments(parser):
    add_operator_arguments(parser)
    parser.add_argument("--json", action="store_true",
                        help="print the card as one JSON object (that of export's operator.json)")


def run(args) -> int:
    from ..export.card import operator_card

    problem_name, label, lambdas = operator_in_family(args)
    problem = get_problem(problem_name)
    check_compiled(problem)
    command = shlex.join(["python", "-m", "arso_bench", *sys.argv[1:]]) \
        if sys.argv[0].endswith("__main__.py") else shlex.join(sys.argv)
    card = operator_card(problem, lambdas, command, [], args.family)
    if args.json:
        print(json.dumps(card))
    else:
        print(text(card, label))
    return 0


def text(card: dict, label: str) -> str:
    """The card as plain text: a head, the comparison table and one line per figure."""
    states = list(card["J"])
    lines = [f"{card['problem']} ({card['variant']}), {label}, T = {card['T']:g} s, "
             f"N = {card['N']}, family {card['family']}",
             "lambda = " + ", ".join(repr(v) for v in card["lambdas"]),
             order_met(card["lambdas"]).line(), ""]
    rows = [[c["operator"], c["evals_per_step"], fmt(c["score"], 4)]
            + [fmt(c["J"][s], 4) for s in states] for c in card["comparison"]]
    lines += [render(["operator", "evals/step", "score"] + [f"J {s}" for s in states], rows),
              f"(score: {MEANING}; 'inf': the run left its bounds)", ""]
    lines += [_largest_T(card["largest_stable_T"], card["T"]), _margin(card["stability"]),
              _cost(card["c_cost"])]
    m = card["modes"]
    if m["q"] is None:
        lines.append(f"errors at the modes: not computed ({m['why']})")
    else:
        rows = [[f"{re:.4g}{im:+.4g}i", fmt(e, 3), fmt(g, 3), fmt(p, 3)] for (re, im), e, g, p
                in zip(m["q"], m["root_error"], m["gain_error"], m["phase_error"])]
        lines += ["", "errors at the modes q = mu T of the Jacobian at the first sample "
                      "(gain and phase of x' = mu x + u at w = |mu|):",
                  render(["q", "|e| root", "gain err", "phase err [rad]"], rows)]
    return "\n".join(lines)


def _largest_T(r: dict, T: float) -> str:
    bound = "at least " if r["at_least"] else ""
    lin = "" if r["linearised_T"] is None else \
        f"; the linearised margin alone allows {r['linearised_T']:.4g} s"
    return (f"largest stable T: {bound}{r['T']:.4g} s, {r['ratio']:.3g} times the problem's "
            f"{T:g} s ({r['criterion']}, bisection to {r['rtol']:g}{lin})")


def _margin(st: dict) -> str:
    if st["verdict"] is None:
        return f"stability margin: not computed ({st['why']})"
    return (f"stability margin along the reference at T: worst {st['worst_margin']:+.3g} "
            f"(tolerance {st['tolerance']:.3g}), {st['verdict']}")


def _cost(c: dict) -> str:
    if c["ns_per_step"] is None:
        return f"C cost per step: not measured ({c['why']})"
    return (f"C cost per step: {c['ns_per_step']:.4g} ns, {c['ab']} {c['ab_ns_per_step']:.4g} "
            f"ns, ratio {c['ratio_to_ab']:.3f} ({c['compiler']} -O2, least of "
            f"{c['steps']:,} steps in rounds" + (", kept from an earlier measurement)"
                                                 if c["cached"] else ")"))
