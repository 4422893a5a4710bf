"""Claims 14 and 27 of results/REPRODUCTION.md: evaluations to converge against N, and random
searches against gradient methods above four parameters.

Run ``python scripts/reproduce_claim_14.py --summary A/summary.csv [--summary B/summary.csv]``
on the summaries of one or more stores that together hold N = 1 to 8 (the default sweep, N = 1
to 4, and ``results/n5-8``). Column ``evals_to_0.1`` is the median number of evaluations until
the best so far is within 0.1 decades of the reference (inf where fewer than half the runs got
there), ``share_within_0.1`` the share of runs whose final score is. It prints, and writes to
``results/reproduction/claim_14.txt``:

- claim 14 (convergence time linear in N): per optimizer, the evaluations at each N and the
  exponent k of evals ~ N^k fitted by least squares in log-log over N = 2 to 4 and over every
  N >= 2 the stores hold, where it got there at each of those N ('-' otherwise);
- claim 27 (random search beats gradient methods above four parameters, the paper's Refs. 5
  to 7): at each N above 4, the fastest of the random searches and of the gradient methods
  (fewest evaluations to 0.1 decades), with their shares of runs there.

Which methods count as which is ours: RANDOM are the searches that sample at random (the
paper's ARSO, Schumer-Steiglitz, CRS2, differential evolution, CMA-ES), GRADIENT those that
use the exact gradient (SLSQP, IPOPT, sqpmethod, L-BFGS-B, NLopt's LBFGS and MMA).
"""
import csv
import sys

import numpy as np

from outfile import RESULTS, command_line, tee

RANDOM = ("arso", "schumer-steiglitz", "nlopt-crs2-lm", "differential-evolution", "cma-es")
GRADIENT = ("nlopt-slsqp", "ipopt", "sqpmethod", "lbfgsb", "nlopt-lbfgs", "nlopt-mma")


def read(paths) -> dict[str, dict[int, tuple[float, float]]]:
    """{optimizer: {N: (evals to 0.1, share within 0.1)}} over the summaries."""
    cells = {}
    for path in paths:
        with open(path) as f:
            for r in csv.DictReader(f):
                cells.setdefault(r["optimizer"], {})[int(r["N"])] = (
                    float(r["evals_to_0.1"]), float(r["share_within_0.1"]))
    return cells


def exponent(by_N: dict[int, tuple[float, float]], Ns) -> float | None:
    """k of evals ~ N^k over ``Ns``, or None unless it got there at every one of them."""
    e = [by_N.get(N, (np.inf, 0.0))[0] for N in Ns]
    if len(Ns) < 2 or not np.all(np.isfinite(e)):
        return None
    return float(np.polyfit(np.log(Ns), np.log(e), 1)[0])


def fastest(cells, names, N) -> str:
    """The fastest of ``names`` to 0.1 decades at N, as text."""
    reached = [(cells[n][N][0], n) for n in names if N in cells.get(n, {})
               and np.isfinite(cells[n][N][0])]
    if not reached:
        held = [n for n in names if N in cells.get(n, {})]
        return "none got there (" + ", ".join(held) + ")"
    evals, name = min(reached)
    return f"{name}, {evals:.0f} evaluations, {cells[name][N][1]:.0%} of runs"


def main() -> None:
    parser = command_line(__doc__, RESULTS / "reproduction" / "claim_14.txt")
    parser.add_argument("--summary", action="append", required=True,
                        help="a store's summary.csv; repeatable")
    args = parser.parse_args()
    cells = read(args.summary)
    Ns = sorted({N for by_N in cells.values() for N in by_N})
    above = [N for N in Ns if N >= 2]
    with tee(args.out):
        print("python scripts/reproduce_claim_14.py "
              + " ".join(f"--summary {p}" for p in args.summary))
        print("claim 14: median evaluations to within 0.1 decades of the reference "
              "('-': fewer than half the runs got there), and k of evals ~ N^k")
        print(f"{'optimizer':<24}" + "".join(f"{'N=' + str(N):>9}" for N in Ns)
              + f"{'k(2-4)':>9}{'k(2-' + str(max(Ns)) + ')':>9}")
        for name in sorted(cells):
            e = [cells[name].get(N, (np.inf, 0.0))[0] for N in Ns]
            ks = [exponent(cells[name], [N for N in above if N <= 4]), exponent(cells[name], above)]
            print(f"{name:<24}" + "".join(f"{v:>9.0f}" if np.isfinite(v) else f"{'-':>9}"
                                          for v in e)
                  + "".join(f"{k:>9.2f}" if k is not None else f"{'-':>9}" for k in ks))
        print("claim 27: the fastest to within 0.1 decades above four parameters")
        for N in (N for N in Ns if N > 4):
            print(f"N = {N}: random {fastest(cells, RANDOM, N)}; "
                  f"gradient {fastest(cells, GRADIENT, N)}")


if __name__ == "__main__":
    sys.exit(main())
