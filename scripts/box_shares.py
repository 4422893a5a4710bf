"""The share of the search box that runs to the end, per suite system, N and family.

Run ``python scripts/box_shares.py``: for each system of the ``standard`` and ``hard`` suites
(``standard`` at its first input) and N = 1 to 8, it draws SAMPLES points uniformly in the
box every method searches, [-5, 5] per parameter (``Objective``'s default bounds), in the
free family (the N lambdas) and in the consistent one (sum lambda = 1, N - 1 parameters, from
N = 2), evaluates each point's J in one batch and writes the share whose run ends within the
problem's bounds to ``results/box_shares.txt``. A method that samples the box (differential
evolution, DIRECT, CRS2, the peers' first populations) meets this share of runs that score at
all; where it is 0, every such sample aborts.

A second table asks whether a smaller box would do: for every cell of a suite that has a
reference (``problems/references.json``, searched in the suite's family), the cube centred on
the start distribution's centre theta0 (the default start, :mod:`arso_bench.harness.instances`)
just large enough to hold the reference, theta0 +- h with h = max_i |theta_ref,i - theta0,i|,
the smallest cube about the start that a fair box must contain, and the share of it that
runs. Where even that share is near 0, no box that holds the best operator known spares a
box-sampling method its aborted samples: the stable set is thin about the optimum itself.
Ours: SAMPLES and the seed 1978.
"""
from __future__ import annotations

import numpy as np

from outfile import RESULTS, command_line, tee

from arso_bench import get_family, get_problem, performance_index
from arso_bench.problems.suites import HARD, SYSTEMS
from arso_bench.references import load

SAMPLES = 2000
NS = range(1, 9)


def share(problem, family, rng, lo=-5.0, hi=5.0) -> float:
    """The share of SAMPLES uniform points of the box [lo, hi] (each of ``family``'s dim
    parameters) whose run ends."""
    theta = rng.uniform(lo, hi, (SAMPLES, family.dim))
    lambdas = family.lambdas(theta)
    return float(np.isfinite(performance_index(problem, lambdas)).all(axis=1).mean())


def reference_cubes(names):
    """(cell, h, share of theta0 +- h) per referenced cell of ``names`` in its suite's family
    (free at N = 1, consistent from N = 2); h near 0 where the reference is the start itself
    (forward difference at N = 1), whose cube then runs wholly."""
    rows = []
    for ref in sorted(load().values(), key=lambda r: (names.index(r.problem), r.N)
                      if r.problem in names else (len(names), 0)):
        if ref.problem not in names or ref.family != ("free" if ref.N == 1 else "consistent"):
            continue
        problem, family = get_problem(ref.problem), get_family(ref.family, ref.N)
        theta0 = family.theta(family.default_start())
        h = float(np.max(np.abs(family.theta(np.array(ref.lambdas)) - theta0)))
        rng = np.random.default_rng([1978, 1000 + len(rows)])
        rows.append((f"{ref.problem} N={ref.N} {ref.family}", h,
                     share(problem, family, rng, theta0 - h, theta0 + h)))
    return rows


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
        cubes = reference_cubes(names)
        print()
        print(f"the smallest cube theta0 +- h about the start that holds the cell's reference, "
              f"and the share of {SAMPLES} uniform points of it whose run ends (the share of "
              "[-5, 5]^dim is above), per referenced cell in its suite's family")
        cell_width = width + len(" N=8 consistent")  # the same columns with --quick
        print(f"{'cell':<{cell_width}}  {'h':>6}  {'cube':>6}")
        for cell, h, inner in cubes:
            print(f"{cell:<{cell_width}}  {h:6.2f}  {inner:6.1%}")


if __name__ == "__main__":
    main()
