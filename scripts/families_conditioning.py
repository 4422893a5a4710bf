"""The score's conditioning in each operator family, results/families/conditioning.md.

For aircraft6, the oscillator and vanderpol at N = 2 and 3, in the families free, consistent
and order:2 (those with a free parameter left), Nelder-Mead tunes the operator (seed 0,
budget 3,000, run to xatol = 1e-10 and fatol = 1e-12) and CasADi's exact Hessian of the
score, chained through the family's map, is taken at its optimum; the script prints one
Markdown row per cell: best score, lambdas, the Hessian's eigenvalues in the family's
parameters theta and their ratio. ``--quick`` takes the
oscillator at N = 2 alone.
"""
import numpy as np

from arso_bench import get_family, get_problem, optimize
from arso_bench.objective import Objective
from outfile import RESULTS, command_line, tee

FAMILIES = ("free", "consistent", "order:2")
# Eigenvalues at an optimum: the simplex runs to the score's resolution (scipy's own 1e-4
# stops it at N = 3 a decade short, where the Hessian is indefinite).
CONVERGED = dict(xatol=1e-10, fatol=1e-12)


def row(name: str, N: int, family_name: str) -> str | None:
    """One Markdown row; None where the family leaves no parameter at this N."""
    family = get_family(family_name, N)
    if family.dim < 1:
        return None
    r = optimize(name, "nelder-mead", N, seed=0, budget=3000, family=family_name,
                 options=CONVERGED)
    # A budget of 10: one derivative call is all this objective is asked for.
    objective = Objective(get_problem(name), N, budget=10, family=family)
    s, _, H = objective.score_gradient_hessian(family.theta(r.lambdas))
    ev = np.linalg.eigvalsh(H)
    return (f"| {name} | {N} | {family_name} | {family.dim} | {s:.4f} | "
            + ", ".join(f"{v:.6g}" for v in r.lambdas) + " | "
            + ", ".join(f"{v:.3g}" for v in ev) + f" | {ev.max() / ev.min():.3g} |")


def main() -> None:
    args = command_line(__doc__, RESULTS / "families" / "conditioning.md",
                        quick="the oscillator at N = 2 alone").parse_args()
    cells = ([("oscillator", 2)] if args.quick else
             [(name, N) for name in ("aircraft6", "oscillator", "vanderpol") for N in (2, 3)])
    with tee(args.out):
        print("| problem | N | family | dim | best score | lambdas "
              "| Hessian eigenvalues in theta | condition |")
        print("| --- | ---: | --- | ---: | ---: | --- | --- | ---: |")
        for name, N in cells:
            for family_name in FAMILIES:
                line = row(name, N, family_name)
                if line:
                    print(line)


if __name__ == "__main__":
    main()
