"""The share of the search box that runs to the end, per suite system, N and family.

Run ``python scripts/box_shares.py``: for each system of the ``standard`` and ``hard`` suites
(``standard`` at its first input) and N = 1 to 8, it draws SAMPLES points uniformly in the
box every method searches, [-5, 5] per parameter (``Objective``'s default bounds), in the
free family (the N lambdas) and in the consistent one (sum lambda = 1, N - 1 parameters, from
N = 2), evaluates each point's J in one batch and writes the share whose run ends within the
problem's bounds to ``results/box_shares.txt``. A method that samples the box (differential
evolution, DIRECT, CRS2, the peers' first populations) meets this share of runs that score at
all; where it is 0, every such sample aborts. Ours: SAMPLES and the seed 1978.
"""
from __future__ import annotations

import numpy as np

from outfile import RESULTS, command_line, tee

from arso_bench import get_family, get_problem, performance_index
from arso_bench.problems.suites import HARD, SYSTEMS

SAMPLES = 2000
NS = range(1, 9)


def share(problem, family, rng) -> float:
    """The share of SAMPLES uniform points of [-5, 5]^dim of ``family`` whose run ends."""
    lambdas = family.lambdas(rng.uniform(-5.0, 5.0, (SAMPLES, family.dim)))
    return float(np.isfinite(performance_index(problem, lambdas)).all(axis=1).mean())


def main():
    parser = command_line(__doc__, RESULTS / "box_shares.txt",
                          quick="every system but the first, aircraft6")
    args = parser.parse_args()
    names = [f"{s}:input1" for s in SYSTEMS] + list(HARD)
    width = max(len(n) for n in names)  # the same columns with --quick
    if args.quick:  # the first rows, drawn from the same seeds
        names = names[:1]
    rows = []
    for name in names:
        problem = get_problem(name)
        for family_name in ("free", "consistent"):
            rng = np.random.default_rng([1978, len(rows)])
            cells = [share(problem, get_family(family_name, N), rng)
                     if family_name == "free" or N >= 2 else None for N in NS]
            rows.append((name, family_name, cells))
    with tee(args.out):
        print("python scripts/box_shares.py" + (" --quick" if args.quick else ""))
        print(f"share of {SAMPLES} uniform points of the box [-5, 5]^dim whose run ends, per "
              "system (standard at input1, hard), family and N")
        print(f"{'system':<{width}}  {'family':<10}  "
              + "  ".join(f"{'N=' + str(N):>6}" for N in NS))
        for name, family_name, cells in rows:
            print(f"{name:<{width}}  {family_name:<10}  " + "  ".join(
                f"{'-':>6}" if c is None else f"{c:6.1%}" for c in cells))


if __name__ == "__main__":
    main()
