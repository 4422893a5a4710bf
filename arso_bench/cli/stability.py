"""``stability``: linear stability of a lambda-operator on a problem, and its picture."""
from __future__ import annotations

import json

import numpy as np

from ..linear.stability import real_axis_limit, root_modulus, run_stability
from ..engine.evaluate import at_period
from ..family import consistency, order_met
from ..registry import get_problem
from .operator_arg import lambda_operator
from . import parse
from .family_arg import add_family_argument, family_for, family_of, in_family
from .table import fmt, json_number, render

NAME = "stability"
HELP = ("linear stability of a lambda-operator: test-equation region, and the margin along a "
        "problem's run from the exact Jacobian")
EXAMPLE = ("python -m arso_bench stability --problem aircraft6 --lambdas 1.5,-0.5 --T 0.25 "
           "--plot ab2.png")


def add_arguments(parser):
    parser.add_argument("--problem", required=True, type=parse.name("problem"),
                        help="problem name, optionally NAME:INPUT")
    parser.add_argument("--lambdas", type=parse.lambdas,
                        help="the operator's coefficients, newest first")
    parser.add_argument("--operator", type=parse.name("operator"),
                        help="a named lambda-operator instead (fd, ab2, ...), or an "
                             "operator.json file as `export` writes it")
    parser.add_argument("--T", type=parse.period, help="sample period (default: the problem's)")
    parser.add_argument("--plot", metavar="FILE.png", type=parse.figure_to_write,
                        help="write the stability-region figure")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--screen-effect", action="store_true",
                        help="also run --optimizer from these lambdas with the stability "
                             "screen off and on, and time one screen against one simulation")
    parser.add_argument("--optimizer", default="arso", type=parse.name("optimizer"),
                        help="optimizer for --screen-effect (default: %(default)s)")
    parser.add_argument("--budget", default="2000", type=parse.integer(1, parse.MAX_BUDGET),
                        help="evaluations per run for --screen-effect (default: %(default)s)")
    parser.add_argument("--seeds", default="5", type=parse.integer(1, parse.MAX_SEEDS),
                        help="runs per arm for --screen-effect (default: %(default)s)")
    add_family_argument(parser, "the operator must lie in it, and --screen-effect searches "
                                "it (P < N there)")


def run(args) -> int:
    from ..registry import get_optimizer

    label, lambdas = _operator(args)
    family = (family_for if args.screen_effect else family_of)(args.family, len(lambdas))
    in_family(family, lambdas, f"--{'lambdas' if args.lambdas is not None else 'operator'}",
              f"give an operator of family {args.family}")
    base = get_problem(args.problem)
    get_optimizer(args.optimizer)  # an unknown name is bad input, --screen-effect or not
    if args.T is not None:
        # A T that does not divide the horizon fails here, as bad input.
        base.with_T(args.T)
        problem = at_period(base, args.T)
    else:
        problem = base
    result = run_stability(problem, lambdas)
    k, i = result.worst
    q = complex(result.q[k, i])
    bad = (result.margin > result.tol).any(axis=1)
    report = {
        "problem": problem.name, "variant": problem.variant, "operator": label,
        "lambdas": list(lambdas), "T": problem.T, "family": args.family,
        "order_conditions": order_met(lambdas).as_dict(),
        "verdict": "stable" if result.stable else "unstable",
        "worst_margin": result.worst_margin, "tolerance": result.tol,
        "worst_t": float(result.t[k]), "worst_mu": [q.real / problem.T, q.imag / problem.T],
        "worst_root_modulus": float(root_modulus(lambdas, q)),
        "worst_physical_growth": float(abs(np.exp(q))),
        "unstable_samples": int(bad.sum()), "samples": problem.M,
        "max_spectral_radius": float(result.spectral_radius.max()),
        "max_physical_growth": float(result.physical_growth.max()),
        "physically_growing_samples": int((result.physical_growth > 1.0).sum()),
        "max_tracking_excess": float(result.tracking.max()),
        "real_axis_limit": json_number(real_axis_limit(lambdas))}
    if args.plot:
        from ..analysis.stability_plot import plot_stability

        try:
            plot_stability(result, f"{problem.name}, {label} "
                           f"({', '.join(f'{v:g}' for v in lambdas)})", args.plot)
        except OSError as exc:
            raise parse.UsageError(f"--plot {args.plot}: {exc.strerror or exc}") from None
    effect = _screen_effect(args, problem, lambdas) if args.screen_effect else None
    if args.json:
        print(json.dumps({**report, **({"screen_effect": effect} if effect else {})}))
        return 0
    _print(report, result)
    if effect:
        _print_effect(effect)
    return 0


def _operator(args) -> tuple[str, tuple[float, ...]]:
    if (args.lambdas is None) == (args.operator is None):
        raise parse.UsageError("give exactly one of --lambdas and --operator")
    if args.lambdas is not None:
        return "lambdas", args.lambdas
    op = lambda_operator(args.operator)
    return op.name, op.lambdas


def _print(r: dict, result) -> None:
    mu = complex(*r["worst_mu"])
    print(f"{r['problem']} ({r['variant']}), {r['operator']} "
          f"{', '.join(repr(v) for v in r['lambdas'])}, T = {r['T']:g} s, "
          f"sum(lambda) - 1 = {consistency(r['lambdas']):.3g}"
          + ("" if r["family"] == "free" else f", in family {r['family']}"))
    print(order_met(r["lambdas"]).line())
    print(f"test equation: stable on the real axis for {fmt(r['real_axis_limit'], 6)} "
          "<= mu T < 0")
    print(f"run linearisation, exact Jacobians at the {r['samples']} reference samples:")
    print(f"  the continuous system's own growth: modes with |exp(mu T)| > 1 at "
          f"{r['physically_growing_samples']} of {r['samples']} samples, at most "
          f"{r['max_physical_growth']:.6g} per step")
    if r["physically_growing_samples"]:
        print(f"  on those the operator tracks the growth within "
              f"{r['max_tracking_excess']:+.3g} per step of |exp(mu T)| (its local error, "
              "not counted as instability)")
    print(f"  growth the operator adds: worst margin {r['worst_margin']:+.4g} at "
          f"t = {r['worst_t']:g} s, mu = {mu.real:.4g}{mu.imag:+.4g}j 1/s")
    print(f"  there: operator root |z| = {r['worst_root_modulus']:.6g}, physical growth "
          f"|exp(mu T)| = {r['worst_physical_growth']:.6g} per step")
    print(f"  spectral radius of the run's transition matrix (state + derivative history): "
          f"max {r['max_spectral_radius']:.6g}")
    print(f"  margin above the tolerance {r['tolerance']:.3g} at {r['unstable_samples']} of "
          f"{r['samples']} samples")
    print(f"verdict: {r['verdict']}")


def _screen_effect(args, problem, lambdas) -> dict:
    from ..linear.screen import stability_screen
    from ..analysis.screen_effect import GAINS, costs, screen_effect

    budget, seeds = args.budget, range(args.seeds)
    rows = screen_effect(problem, args.optimizer, len(lambdas), start=lambdas, budget=budget,
                         seeds=seeds, family=args.family)
    t_screen, t_sim = costs(problem, lambdas)
    arms = {}
    for screen in (False, True):
        mine = [r for r in rows if r.screen == screen]
        arms["on" if screen else "off"] = {
            "evaluations": int(np.median([r.evaluations for r in mine])),
            "screened": int(np.median([r.screened for r in mine])),
            "score": json_number(float(np.median([r.score for r in mine]))),
            "to_target": {f"start-{g:g}": _median_reached([r.to_target[j] for r in mine])
                          for j, g in enumerate(GAINS)}}
    return {"optimizer": args.optimizer, "family": args.family, "budget": budget,
            "seeds": len(seeds),
            "start": list(lambdas), "arms": arms,
            "screen_us": t_screen * 1e6, "simulation_us": t_sim * 1e6,
            "screen_eigenvalues": int(stability_screen(problem).q.size)}


def _median_reached(values) -> dict:
    hit = [v for v in values if v is not None]
    return {"reached": len(hit), "of": len(values),
            "median_evaluations": int(np.median(hit)) if hit else None}


def _print_effect(e: dict) -> None:
    print(f"\nscreen effect: {e['optimizer']} from {tuple(e['start'])}"
          + ("" if e["family"] == "free" else f" in family {e['family']}")
          + f", budget {e['budget']}, "
          f"{e['seeds']} seeds (medians; to start-g: evaluations until the best score is g "
          "decades below the start's, runs reaching it)")
    targets = list(e["arms"]["off"]["to_target"])
    header = ["screen", "evaluations", "screened", "best score"] + \
             [f"to {t}" for t in targets]
    rows = []
    for arm, a in e["arms"].items():
        rows.append([arm, str(a["evaluations"]), str(a["screened"]), fmt(a["score"])] + [
            (f"{v['median_evaluations']} ({v['reached']}/{v['of']})"
             if v["median_evaluations"] is not None else f"- (0/{v['of']})")
            for v in a["to_target"].values()])
    print(render(header, rows))
    print(f"cost: one screen {e['screen_us']:.2f} us ({e['screen_eigenvalues']} eigenvalues), "
          f"one simulation {e['simulation_us']:.2f} us, of these lambdas")
