"""Each robust operator under each training objective, results/robust/training_objective.md.

For aircraft6, vanderpol and dc-motor, Nelder-Mead (N = 2, seed 0, budget 3,000) tunes an
operator on input1 alone and one per aggregate worst, rms and stack on the training inputs
input1, input2 and scaled-1; the script prints each of those operators' score under each
aggregate (``EnsembleObjective(...).score``, the aggregate of J over the inputs scored
against the same aggregate of each input's signal), lambdas at full precision.
``--quick`` takes aircraft6 alone.
"""
import numpy as np

from arso_bench import get_problem, optimize
from arso_bench.analysis.ensemble import EnsembleObjective, robust_tune
from outfile import RESULTS, command_line, tee

RULES = ("worst", "rms", "stack")
# The table compares optima: the simplex runs to the score's resolution, not to scipy's 1e-4.
CONVERGED = dict(xatol=1e-10, fatol=1e-12)
TRAINING = ("input1", "input2", "scaled-1")

HEADING = """\
# Robust tuning: each operator under each training objective

The score each robust run minimises, on the training inputs input1, input2, scaled-1
(`EnsembleObjective(...).score`, the aggregate of J over the inputs scored against the same
aggregate of each input's signal), for the operator tuned on input1 alone and for the
worst, rms and stack operators of `aircraft6.txt`, `vanderpol.txt` and `dc-motor.txt`
(Nelder-Mead run to xatol = 1e-10 and fatol = 1e-12, N = 2, seed 0, budget 3,000), lambdas at
full precision. Written by
`scripts/robust_training_objective.py`.
"""


def rows(name: str):
    """The Markdown rows of one system: each operator, its lambdas and its three scores."""
    problems = [get_problem(f"{name}:{v}") for v in TRAINING]
    operators = {"input1 alone": optimize(problems[0], "nelder-mead", 2, seed=0, budget=3000,
                                          options=CONVERGED).lambdas}
    for rule in RULES:
        operators[rule] = robust_tune(problems, "nelder-mead", 2, rule=rule, seed=0,
                                      budget=3000, options=CONVERGED).lambdas
    for label, lam in operators.items():
        lam = np.array(lam)
        # A budget of 10: each objective is asked for one score.
        s = [EnsembleObjective(problems, 2, rule=r, budget=10).score(lam) for r in RULES]
        yield (f"| {name} | {label} | " + ", ".join(f"{v:.10f}" for v in lam)
               + f" | {lam.sum() - 1:+.2e} | " + " | ".join(f"{v:.5f}" for v in s) + " |")


def main() -> None:
    args = command_line(__doc__, RESULTS / "robust" / "training_objective.md",
                        quick="aircraft6 alone").parse_args()
    systems = ("aircraft6",) if args.quick else ("aircraft6", "vanderpol", "dc-motor")
    with tee(args.out):
        print(HEADING)
        print("| problem | operator | lambdas | sum - 1 | worst | rms | stack |")
        print("| --- | --- | --- | ---: | ---: | ---: | ---: |")
        for name in systems:
            for line in rows(name):
                print(line)


if __name__ == "__main__":
    main()
