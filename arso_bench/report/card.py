"""The report's "Operator card" section: the card's main figures of the best operator per
(problem, N) of the store, one table per problem.

For each N, the run of lowest final score (of any optimizer and family) gives the lambdas;
beside them stand their order (:func:`arso_bench.family.order_met`), their score on the
problem now and those of AB-N and RK4, their largest stable T and their stability margin along
the run (:mod:`arso_bench.analysis.operator_card`). The figures are computed from the
problem's plugin, which must be installed; the section says so where one is not.

Ours: the exported C's cost per step, which ``operator`` measures
(:func:`arso_bench.export.c_timing.c_timing`), is left out here: it needs a C compiler and
costs about two seconds of compiling and timing per operator the first time on a machine,
minutes for a suite's report, and a lambda-operator of N steps compiles to the code of AB-N
with other constants, so its cost per step is AB-N's to within the timing's noise.
"""
from __future__ import annotations

import math

from ..analysis.operator_card import comparison, largest_stable_T, stability
from ..family import order_met
from ..plugins import PluginError
from ..problem import ProblemError
from ..registry import get_problem
from .tables import decades, markdown, num


def best_per_N(records: list[dict], problem: str) -> dict[int, dict]:
    """The finished run of lowest final score per N of ``problem``, with its lambdas."""
    best: dict[int, dict] = {}
    for r in records:
        if r["problem"] != problem or not r.get("lambdas") or r.get("score") is None \
                or not math.isfinite(r["score"]):
            continue
        if r["N"] not in best or r["score"] < best[r["N"]]["score"]:
            best[r["N"]] = r
    return dict(sorted(best.items()))


def section(records: list[dict]) -> str:
    """The Markdown of the section; "" for a store with no finished run."""
    problems = sorted({r["problem"] for r in records})
    parts = []
    for name in problems:
        best = best_per_N(records, name)
        if not best:
            continue
        try:
            problem = get_problem(name)
        except (PluginError, ProblemError) as exc:
            parts.append(f"### {name}\n\n(no card: {exc})")
            continue
        rows = [_row(problem, r) for r in best.values()]
        parts.append(f"### {name}\n\n" + markdown(
            ["N", "lambdas", "order", "score", "AB-N", "RK4", "largest stable T [s]",
             "margin at T", "run"], rows))
    if not parts:
        return ""
    return ("## Operator card\n\nThe best operator per N (lowest final score of any run), "
            "beside Adams-Bashforth N and RK4 at the problem's T: its score in decades against "
            "forward difference, the order conditions it meets, the largest T at which its run "
            "ends within the bounds with a stable linearised margin (bisection, '>=': stable "
            "up to the largest T tried), and the worst stability margin along the run. "
            "`python -m arso_bench operator --store DIR --params N` prints the whole card, "
            "with the measured cost per step of the exported C beside AB-N's (left out here: "
            "it compiles two programs per operator).\n\n" + "\n\n".join(parts))


def _row(problem, record: dict) -> list:
    lam = tuple(float(v) for v in record["lambdas"])
    this, ab, rk4 = comparison(problem, lam, ("rk4",))
    T = largest_stable_T(problem, lam)
    st = stability(problem, lam)
    margin = "-" if st["verdict"] is None else f"{st['worst_margin']:+.3g} ({st['verdict']})"
    return [record["N"], ", ".join(f"{v:.6g}" for v in lam), order_met(lam).order,
            decades(this["score"]), decades(ab["score"]), decades(rk4["score"]),
            (">= " if T["at_least"] else "") + num(T["T"], 4), margin,
            f"{record['optimizer']} seed {record['seed']}"]
